//! The wheel-command parser on any bytes: it must not panic, and what it accepts must format to
//! a packet it accepts again, stable after one rounding.
#![no_main]

use agv_supervisor::proto::wheels::WheelCommand;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(packet) = WheelCommand::parse_bytes(data) {
        let once = WheelCommand::parse(&packet.to_string()).expect("formatted packet parses");
        let twice = WheelCommand::parse(&once.to_string()).expect("formatted packet parses");
        assert_eq!(once, twice, "formatting is stable after one rounding");
    }
});
