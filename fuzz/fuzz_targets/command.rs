//! The command parser (thesis Fig. 3.10) on any bytes: it must not panic, and what it accepts
//! must format to a packet it accepts again, stable after one rounding, also through the
//! domain's `CommandList`.
#![no_main]

use agv_supervisor::proto::command::CommandPacket;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(packet) = CommandPacket::parse_bytes(data) {
        let once = CommandPacket::parse(&packet.to_string()).expect("formatted packet parses");
        let twice = CommandPacket::parse(&once.to_string()).expect("formatted packet parses");
        assert_eq!(once, twice, "formatting is stable after one rounding");
        let list = once.to_list();
        assert_eq!(
            CommandPacket::from_list(once.robot, once.priority, &list),
            once
        );
    }
});
