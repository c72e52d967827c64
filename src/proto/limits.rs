//! The caps every parser in `proto` enforces, so that a hostile or broken datagram costs a
//! bounded amount of work and memory (STYLE.md: a bound on everything). They are limits on what
//! is accepted, not on what is sent: a sender keeps its packets inside them (the command packet's
//! formatter does, see [`super::command::CommandPacket::from_list`]).

/// The longest datagram any parser reads, envelope included. A command list of
/// [`MAX_STEPS`] steps of realistic width (`I65535X-99.999Y-99.999D7`, 24 bytes) is about 6.2 kB
/// with its header and envelope, so 8 kB holds it. Datagrams above 1,400 bytes are fragmented by
/// IP on an Ethernet-sized MTU, which multiplies their loss on a lossy radio: a sender that cares
/// keeps lists short (the central resends every 80 ms cycle, thesis 3.4.2).
pub const MAX_DATAGRAM_BYTES: usize = 8192;

/// Markers in one localisation packet (thesis Fig. 3.8); far above any fleet the camera sees.
pub const MAX_MARKERS: usize = 64;

/// Steps in one command packet (thesis Fig. 3.10): at the thesis's 5 s offline step time,
/// over 20 minutes of plan.
pub const MAX_STEPS: usize = 256;

/// Characters of one decimal number, sign and point included (`-12345678901.234` is 16).
pub const MAX_DECIMAL_CHARS: usize = 16;

/// The largest magnitude of a decimal number. Below 2^40 an `f64` is finer than 0.0001, so a
/// value parsed from at most 16 characters formats back, at any precision this module writes (3
/// decimals at most), to at most as many characters that parse to the same value; and the bound
/// is itself a round number, so rounding never carries a value past it. Without it the
/// fuzzer found `X9900449891850.2` (a 16-character number) written back as
/// `9900449891850.199`, 17 characters, which no receiver accepts. 10^12 cm or mm is more than
/// any floor, speed or wheel will reach.
pub const MAX_DECIMAL_ABS: f64 = 1e12;

/// Digits of one unsigned integer: enough for any `u64`.
pub const MAX_INTEGER_CHARS: usize = 20;
