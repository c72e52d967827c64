//! The odometry parser on any bytes: it must not panic, and what it accepts must format to a
//! packet it accepts again, stable after one rounding.
#![no_main]

use agv_supervisor::proto::odometry::Odometry;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(packet) = Odometry::parse_bytes(data) {
        let once = Odometry::parse(&packet.to_string()).expect("formatted packet parses");
        let twice = Odometry::parse(&once.to_string()).expect("formatted packet parses");
        assert_eq!(once, twice, "formatting is stable after one rounding");
    }
});
