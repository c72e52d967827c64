//! The envelope every datagram of our processes travels in, and the filter that drops the stale
//! and the replayed. The thesis's packets (Figs. 3.8, 3.10) carry no sequence number: UDP may
//! reorder or duplicate them, and a command list that arrives after a newer one would send a
//! robot back along an old plan. Layout, one line, no spaces:
//!
//! ```text
//! E<epoch>Q<counter>|<body>|H<64 lowercase hex digits>
//! E1767225600000Q42|N1P1S0T1F|H3f...
//! ```
//!
//! The body is one packet of this module (`N..F`, `i..;`, `W..F`, `O..F`), none of which
//! contains `|`. The prefix `E..Q..|` is the sequence number; the suffix `|H..` is the
//! HMAC-SHA256 of every byte before it (prefix and body, see [`super::auth`]). Both are
//! optional, so a bare thesis packet is still a valid datagram (interop with the thesis's own
//! camera and robots); a receiver with a key rejects what is not sealed, sequenced and
//! authentic. No body starts with `E`, so the prefix is unambiguous.
//!
//! The sequence number is the pair (epoch, counter), compared epoch first. The counter counts
//! datagrams from 0 at each process start; the epoch is any number that grows from one process
//! start to the next: the wall clock in ms at start for a process that has one (the shell reads
//! it, as the core reads no clock), a boot count kept in flash for a board that has none. So a
//! restarted central, whose counter is back at 0, is newer than everything it sent before, and
//! no receiver has to forget anything for it to be heard; a counter alone would be dropped until
//! it climbed past its old value.
//!
//! Stale command lists after a reconnect are dropped: a robot keeps one [`SeqFilter`] for its
//! central across radio outages, so when it comes back online it ignores every command datagram
//! whose sequence number is not newer than the newest it has accepted (the radio delivers
//! late what it queued while the link was down). [`SeqFilter::reset`] is for a new peer, not a
//! reconnect: the operator pairs the robot with another central, or a peer's epoch went
//! backwards (its clock was set back, its flash wiped) and it must be heard again.

use super::auth::{AuthError, AuthKey, MAC_BYTES};
use super::lex::{self, Cursor, ParseError};

/// A datagram's sequence number: epoch first, then counter (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Seq {
    pub epoch: u64,
    pub counter: u64,
}

/// A sender's sequence numbers for one process start: `epoch`, counter 0, 1, 2, ...
#[derive(Clone, Debug)]
pub struct SeqCounter {
    epoch: u64,
    next_counter: u64,
}

impl SeqCounter {
    /// A counter for a process started at `epoch` (wall clock ms, or a boot count).
    pub fn new(epoch: u64) -> Self {
        Self {
            epoch,
            next_counter: 0,
        }
    }

    /// The sequence number of the next datagram. The counter saturates at `u64::MAX` (2^64
    /// datagrams, never reached), after which receivers drop repeats: safe, not silent.
    pub fn next_seq(&mut self) -> Seq {
        let seq = Seq {
            epoch: self.epoch,
            counter: self.next_counter,
        };
        self.next_counter = self.next_counter.saturating_add(1);
        seq
    }
}

/// One peer's newest accepted sequence number. Keep one per peer and direction (per robot at
/// the central, one for the central at each robot): peers do not share counters.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct SeqFilter {
    newest: Option<Seq>,
}

impl SeqFilter {
    pub fn new() -> Self {
        Self::default()
    }

    /// Accepts `seq`, and remembers it, only if it is strictly newer than every sequence number
    /// accepted before: a duplicate, a replay or a datagram overtaken by a newer one is refused.
    pub fn accept(&mut self, seq: Seq) -> bool {
        if self.newest.is_some_and(|newest| seq <= newest) {
            return false;
        }
        self.newest = Some(seq);
        true
    }

    /// The newest sequence number accepted, if any.
    pub fn newest(&self) -> Option<Seq> {
        self.newest
    }

    /// Forgets the peer: the next sequence number is accepted whatever it is. For a new peer
    /// (re-pairing) or one whose epoch went backwards, not for a radio reconnect (module doc).
    pub fn reset(&mut self) {
        self.newest = None;
    }
}

/// A datagram split into its parts, before any MAC is checked.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Envelope<'a> {
    pub seq: Option<Seq>,
    pub body: &'a str,
    /// Where the body starts in the datagram, to place a body parser's error offsets.
    pub body_offset: usize,
    pub mac: Option<[u8; MAC_BYTES]>,
    /// The bytes the MAC covers: the datagram up to the `|H` suffix.
    pub signed: &'a str,
}

impl<'a> Envelope<'a> {
    /// Splits a datagram; the body itself is not parsed (that is its packet's parser's job).
    pub fn parse(datagram: &'a str) -> Result<Self, ParseError> {
        let mut cursor = Cursor::new(datagram)?;
        let seq = if cursor.eat(b'E') {
            let epoch = cursor.unsigned("an epoch after 'E'")?;
            cursor.expect(b'Q', "'Q'")?;
            let counter = cursor.unsigned("a counter after 'Q'")?;
            cursor.expect(b'|', "'|' after the sequence number")?;
            Some(Seq { epoch, counter })
        } else {
            None
        };
        let body_offset = cursor.offset();
        let body_len = cursor.rest().find('|').unwrap_or(cursor.rest().len());
        let body = &cursor.rest()[..body_len];
        cursor.advance(body_len);
        let signed = &datagram[..cursor.offset()];
        let mac = if cursor.eat(b'|') {
            cursor.expect(b'H', "'H' after '|'")?;
            let mut mac = [0u8; MAC_BYTES];
            for byte in &mut mac {
                *byte = hex_digit(&mut cursor)? << 4 | hex_digit(&mut cursor)?;
            }
            cursor.finish()?;
            Some(mac)
        } else {
            None
        };
        Ok(Self {
            seq,
            body,
            body_offset,
            mac,
            signed,
        })
    }
}

fn hex_digit(cursor: &mut Cursor<'_>) -> Result<u8, ParseError> {
    let value = match cursor.peek() {
        Some(b @ b'0'..=b'9') => b - b'0',
        Some(b @ b'a'..=b'f') => b - b'a' + 10,
        _ => return Err(cursor.error("a lowercase hex digit of the 64-digit MAC")),
    };
    cursor.advance(1);
    Ok(value)
}

/// A datagram that passed [`open`]: its body, to hand to the body's packet parser.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Opened<'a> {
    /// `None` for a bare thesis packet (accepted only without a key).
    pub seq: Option<Seq>,
    pub body: &'a str,
    /// Where the body starts in the datagram ([`ParseError::shifted`]).
    pub body_offset: usize,
    /// The MAC was checked against the key (always, when a key is given).
    pub authenticated: bool,
}

/// Why [`open`] refused a datagram.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum OpenError {
    #[error("malformed datagram: {0}")]
    Parse(#[from] ParseError),
    #[error("unauthenticated datagram: {0}")]
    Auth(#[from] AuthError),
}

/// The datagram for `body` with sequence number `seq`, and with its MAC when a key is given.
/// `body` is one packet of this module (none contains `|`).
pub fn seal(seq: Seq, body: &str, key: Option<&AuthKey>) -> String {
    let mut datagram = format!("E{}Q{}|{body}", seq.epoch, seq.counter);
    if let Some(key) = key {
        let mac = key.mac(datagram.as_bytes());
        datagram.push_str("|H");
        for byte in mac {
            datagram.push(char::from(HEX[usize::from(byte >> 4)]));
            datagram.push(char::from(HEX[usize::from(byte & 0x0f)]));
        }
    }
    datagram
}

const HEX: &[u8; 16] = b"0123456789abcdef";

/// Splits a datagram and, with a key, insists that it is sealed, authentic and sequenced
/// (module doc); without a key any MAC is ignored and a bare thesis packet is accepted. The
/// sequence number is not judged here: hand it to the peer's [`SeqFilter`].
pub fn open<'a>(datagram: &'a str, key: Option<&AuthKey>) -> Result<Opened<'a>, OpenError> {
    let envelope = Envelope::parse(datagram)?;
    let authenticated = match key {
        None => false,
        Some(key) => {
            let mac = envelope.mac.ok_or(AuthError::Unsealed)?;
            key.verify(envelope.signed.as_bytes(), &mac)?;
            if envelope.seq.is_none() {
                return Err(AuthError::Unsequenced.into());
            }
            true
        }
    };
    Ok(Opened {
        seq: envelope.seq,
        body: envelope.body,
        body_offset: envelope.body_offset,
        authenticated,
    })
}

/// [`open`] on a datagram's bytes; non-UTF-8 is an error.
pub fn open_bytes<'a>(datagram: &'a [u8], key: Option<&AuthKey>) -> Result<Opened<'a>, OpenError> {
    open(lex::utf8(datagram)?, key)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::proto::command::CommandPacket;

    const FIG_3_10: &str = "N1P1S3I1X0.2Y0.5D2I2X0.2Y0.65D2I3X0.2Y0.8D2T0F";

    fn key() -> AuthKey {
        AuthKey::new(b"a shared key of thirty-two bytes").unwrap()
    }

    fn seq(epoch: u64, counter: u64) -> Seq {
        Seq { epoch, counter }
    }

    #[test]
    fn a_bare_thesis_packet_opens_without_a_key() {
        let opened = open(FIG_3_10, None).unwrap();
        assert_eq!(
            opened,
            Opened {
                seq: None,
                body: FIG_3_10,
                body_offset: 0,
                authenticated: false
            }
        );
        assert!(CommandPacket::parse(opened.body).is_ok());
        assert_eq!(open("", None).unwrap().body, "");
    }

    #[test]
    fn sealed_datagrams_open_to_their_body() {
        let datagram = seal(seq(1_767_225_600_000, 42), FIG_3_10, None);
        assert_eq!(datagram, format!("E1767225600000Q42|{FIG_3_10}"));
        let opened = open(&datagram, None).unwrap();
        assert_eq!(opened.seq, Some(seq(1_767_225_600_000, 42)));
        assert_eq!((opened.body, opened.body_offset), (FIG_3_10, 18));

        let signed = seal(seq(7, 0), FIG_3_10, Some(&key()));
        let (head, hex) = signed.rsplit_once("|H").unwrap();
        assert_eq!(head, format!("E7Q0|{FIG_3_10}"));
        assert!(
            hex.len() == 64 && hex.bytes().all(|b| HEX.contains(&b)),
            "{hex}"
        );
        let opened = open_bytes(signed.as_bytes(), Some(&key())).unwrap();
        assert!(opened.authenticated);
        assert_eq!(opened.body, FIG_3_10);
        // A receiver without a key takes the body and says it did not check.
        assert!(!open(&signed, None).unwrap().authenticated);
    }

    #[test]
    fn with_a_key_forged_unsealed_and_unsequenced_datagrams_are_refused() {
        let key = key();
        let auth = |datagram: &str| match open(datagram, Some(&key)) {
            Err(OpenError::Auth(e)) => Some(e),
            Ok(_) => None,
            Err(e) => panic!("{datagram}: {e}"),
        };
        assert_eq!(auth(FIG_3_10), Some(AuthError::Unsealed));
        assert_eq!(
            auth(&seal(seq(1, 1), FIG_3_10, None)),
            Some(AuthError::Unsealed)
        );
        let signed = seal(seq(1, 1), FIG_3_10, Some(&key));
        assert_eq!(auth(&signed), None);
        // Another key, an edited body, an edited sequence number, a flipped MAC bit.
        let other = AuthKey::new(b"another key, also thirty-two b..").unwrap();
        assert_eq!(
            auth(&seal(seq(1, 1), FIG_3_10, Some(&other))),
            Some(AuthError::Mismatch)
        );
        assert_eq!(
            auth(&signed.replacen("T0F", "T1F", 1)),
            Some(AuthError::Mismatch)
        );
        assert_eq!(
            auth(&signed.replacen("Q1|", "Q2|", 1)),
            Some(AuthError::Mismatch)
        );
        let last = signed.len() - 1;
        let flipped = format!(
            "{}{}",
            &signed[..last],
            if signed.ends_with('0') { '1' } else { '0' }
        );
        assert_eq!(auth(&flipped), Some(AuthError::Mismatch));
        // An authentic MAC over a bare packet still allows replay: refused.
        let mut mac_only = FIG_3_10.to_owned();
        let tag = key.mac(FIG_3_10.as_bytes());
        mac_only.push_str("|H");
        for b in tag {
            mac_only.push_str(&format!("{b:02x}"));
        }
        assert_eq!(auth(&mac_only), Some(AuthError::Unsequenced));
    }

    #[test]
    fn envelope_errors_name_the_offset() {
        let hex64 = "ab".repeat(32);
        for (text, offset, expected) in [
            ("E1|N1P1S0T1F", 2, "'Q'"),
            ("EQ1|", 1, "an epoch after 'E'"),
            ("E1Q|", 3, "a counter after 'Q'"),
            ("E1Q2N1P1S0T1F", 4, "'|' after the sequence number"),
            ("E1Q2|N1P1S0T1F|X", 15, "'H' after '|'"),
            (
                "E1Q2|N1P1S0T1F|Habc",
                19,
                "a lowercase hex digit of the 64-digit MAC",
            ),
            (
                &format!("N1P1S0T1F|H{}", hex64.to_uppercase()),
                11,
                "a lowercase hex digit of the 64-digit MAC",
            ),
            (&format!("N1P1S0T1F|H{hex64}0"), 75, "end of packet"),
            (&format!("N1P1S0T1F|H{hex64}|H{hex64}"), 75, "end of packet"),
        ] {
            let err = Envelope::parse(text).unwrap_err();
            assert_eq!(
                (err.offset, err.expected),
                (offset, expected),
                "{text}: {err}"
            );
        }
        // A body parser's error, placed in the datagram.
        let datagram = "E1Q2|N1P1S0T2F";
        let opened = open(datagram, None).unwrap();
        let err = CommandPacket::parse(opened.body)
            .unwrap_err()
            .shifted(opened.body_offset);
        assert_eq!(
            err.to_string(),
            "at byte 12: expected 0 or 1 after 'T', found '2'"
        );
    }

    #[test]
    fn the_filter_drops_stale_duplicate_and_replayed_datagrams() {
        let mut filter = SeqFilter::new();
        assert!(filter.accept(seq(5, 0)));
        assert!(filter.accept(seq(5, 2)));
        assert!(!filter.accept(seq(5, 2)), "duplicate");
        assert!(!filter.accept(seq(5, 1)), "overtaken");
        assert_eq!(filter.newest(), Some(seq(5, 2)));
    }

    #[test]
    fn stale_lists_after_a_reconnect_are_dropped() {
        // The robot's filter lives across the outage: lists the radio queued while the link was
        // down arrive late and are refused; the central's next list is accepted.
        let mut central = SeqCounter::new(1_000);
        let mut robot = SeqFilter::new();
        let queued: Vec<Seq> = (0..3).map(|_| central.next_seq()).collect();
        let fresh = central.next_seq();
        assert!(robot.accept(fresh));
        assert!(queued.iter().all(|&s| !robot.accept(s)));
        assert!(robot.accept(central.next_seq()));
    }

    #[test]
    fn a_restarted_central_is_heard_at_once() {
        let mut first_run = SeqCounter::new(1_000);
        let mut robot = SeqFilter::new();
        for _ in 0..10_000 {
            assert!(robot.accept(first_run.next_seq()));
        }
        // Restarted later: a larger epoch, the counter back at 0, accepted without a reset.
        let mut second_run = SeqCounter::new(2_000);
        assert!(robot.accept(second_run.next_seq()));
        // A replay of the first run is now stale.
        assert!(!robot.accept(seq(1_000, 9_999)));
        // A peer whose epoch went backwards is heard again only after a reset.
        let mut clock_set_back = SeqCounter::new(500);
        let s = clock_set_back.next_seq();
        assert!(!robot.accept(s));
        robot.reset();
        assert!(robot.accept(s));
    }
}
