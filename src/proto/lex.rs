//! The one cursor every wire parser reads with, so the number and field grammar of the text
//! packets (thesis Figs. 3.8 and 3.10, and ours) is written once. A packet is a run of fields,
//! each a letter tag and a value (`X0.65`, `i23`); the cursor walks the text byte by byte and every
//! failure becomes a [`ParseError`] naming the byte offset, what was expected there and what was
//! found. Parsing is total: no input makes it panic, and every loop is bounded by the text length
//! or by a cap from [`super::limits`].

use super::limits::{MAX_DATAGRAM_BYTES, MAX_DECIMAL_ABS, MAX_DECIMAL_CHARS, MAX_INTEGER_CHARS};

/// Why a packet was rejected: at which byte, what the grammar wanted there, what was there.
/// Displays as "at byte 17: expected a number after 'X', found 'a'".
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("at byte {offset}: expected {expected}, found {found}")]
pub struct ParseError {
    /// Byte offset into the text handed to the parser.
    pub offset: usize,
    pub expected: &'static str,
    /// The byte or token found there (quoted), or "end of input".
    pub found: String,
}

impl ParseError {
    /// The same error with its offset moved by `by` bytes, for a body parsed out of an envelope
    /// (see [`super::sequence::Opened::body_offset`]).
    pub fn shifted(mut self, by: usize) -> Self {
        self.offset = self.offset.saturating_add(by);
        self
    }
}

/// The longest token quoted back in an error, so a megabyte of digits yields a short message.
const MAX_QUOTED_CHARS: usize = 24;

fn quote(token: &str) -> String {
    if token.is_empty() {
        return "end of input".to_owned();
    }
    let mut shown: String = token.chars().take(MAX_QUOTED_CHARS).collect();
    if shown.len() < token.len() {
        shown.push_str("...");
    }
    format!("'{}'", shown.escape_debug())
}

/// The text of a datagram that arrived as bytes; non-UTF-8 is rejected at the first bad byte.
pub fn utf8(bytes: &[u8]) -> Result<&str, ParseError> {
    check_datagram_len(bytes.len())?;
    std::str::from_utf8(bytes).map_err(|e| {
        let offset = e.valid_up_to();
        ParseError {
            offset,
            expected: "UTF-8 text",
            found: format!("byte 0x{:02x}", bytes.get(offset).copied().unwrap_or(0)),
        }
    })
}

/// Rejects a datagram longer than [`MAX_DATAGRAM_BYTES`] before any parsing.
pub fn check_datagram_len(len: usize) -> Result<(), ParseError> {
    if len > MAX_DATAGRAM_BYTES {
        return Err(ParseError {
            offset: MAX_DATAGRAM_BYTES,
            expected: "a datagram of at most 8192 bytes",
            found: format!("{len} bytes"),
        });
    }
    Ok(())
}

/// A position in a packet's text.
#[derive(Clone, Debug)]
pub struct Cursor<'a> {
    text: &'a str,
    offset: usize,
}

impl<'a> Cursor<'a> {
    /// A cursor at the start of `text`, which must be at most [`MAX_DATAGRAM_BYTES`] long.
    pub fn new(text: &'a str) -> Result<Self, ParseError> {
        check_datagram_len(text.len())?;
        Ok(Self { text, offset: 0 })
    }

    pub fn offset(&self) -> usize {
        self.offset
    }

    pub fn is_at_end(&self) -> bool {
        self.offset >= self.text.len()
    }

    pub fn peek(&self) -> Option<u8> {
        self.text.as_bytes().get(self.offset).copied()
    }

    /// An error at the cursor: `expected`, and the character found there.
    pub fn error(&self, expected: &'static str) -> ParseError {
        self.error_at(self.offset, expected)
    }

    /// An error at `offset`, quoting the character there.
    pub fn error_at(&self, offset: usize, expected: &'static str) -> ParseError {
        let rest = self.text.get(offset..).unwrap_or("");
        let found = rest.chars().next().map_or(String::new(), String::from);
        ParseError {
            offset,
            expected,
            found: quote(&found),
        }
    }

    /// Steps over `tag` if it is next; `false` (and no move) otherwise.
    pub fn eat(&mut self, tag: u8) -> bool {
        if self.peek() == Some(tag) {
            self.offset += 1;
            true
        } else {
            false
        }
    }

    /// Steps over `tag`, or fails with `expected` (written as the tag quoted: "'X'").
    pub fn expect(&mut self, tag: u8, expected: &'static str) -> Result<(), ParseError> {
        if self.eat(tag) {
            Ok(())
        } else {
            Err(self.error(expected))
        }
    }

    /// Fails unless the whole text has been read: trailing garbage is an error.
    pub fn finish(&self) -> Result<(), ParseError> {
        if self.is_at_end() {
            Ok(())
        } else {
            Err(self.error("end of packet"))
        }
    }

    /// The rest of the text from the cursor, without moving it.
    pub fn rest(&self) -> &'a str {
        self.text.get(self.offset..).unwrap_or("")
    }

    /// Moves the cursor `len` bytes on (clamped to the end).
    pub fn advance(&mut self, len: usize) {
        self.offset = self.offset.saturating_add(len).min(self.text.len());
    }

    /// The run of ASCII digits at the cursor (possibly empty), consumed.
    fn digits(&mut self) -> &'a str {
        let start = self.offset;
        let len = self.rest().bytes().take_while(u8::is_ascii_digit).count();
        self.offset += len;
        &self.text[start..self.offset]
    }

    /// An unsigned integer: one or more ASCII digits, at most [`MAX_INTEGER_CHARS`], that fit
    /// in a `u64`. `expected` names the field ("a number after 'N'").
    pub fn unsigned(&mut self, expected: &'static str) -> Result<u64, ParseError> {
        let start = self.offset;
        let digits = self.digits();
        if digits.is_empty() {
            return Err(self.error_at(start, expected));
        }
        if digits.len() > MAX_INTEGER_CHARS {
            return Err(self.token_error(start, digits, "an integer of at most 20 digits"));
        }
        digits
            .parse::<u64>()
            .map_err(|_| self.token_error(start, digits, "an integer below 2^64"))
    }

    /// An unsigned integer that fits in a `u32` (ids, priorities, step numbers).
    pub fn unsigned_u32(&mut self, expected: &'static str) -> Result<u32, ParseError> {
        let start = self.offset;
        let value = self.unsigned(expected)?;
        u32::try_from(value).map_err(|_| {
            let token = &self.text[start..self.offset];
            self.token_error(start, token, "an integer below 2^32")
        })
    }

    /// A decimal number as the thesis writes them (`-76`, `0.65`): an optional `-`, one or more
    /// digits, optionally `.` and one or more digits; at most [`MAX_DECIMAL_CHARS`] characters
    /// in all, and at most [`MAX_DECIMAL_ABS`] in magnitude. No exponent, no `+`, no `inf` or
    /// `NaN`, so the value is always finite.
    pub fn decimal(&mut self, expected: &'static str) -> Result<f64, ParseError> {
        let start = self.offset;
        self.eat(b'-');
        if self.digits().is_empty() {
            return Err(self.error(expected));
        }
        if self.eat(b'.') && self.digits().is_empty() {
            return Err(self.error("a digit after the decimal point"));
        }
        let token = &self.text[start..self.offset];
        if token.len() > MAX_DECIMAL_CHARS {
            return Err(self.token_error(start, token, "a number of at most 16 characters"));
        }
        // The grammar above is a subset of what `f64::from_str` accepts and is at most 16
        // characters long, so this parse succeeds and is finite; the check keeps it total.
        match token.parse::<f64>() {
            Ok(value) if value.abs() <= MAX_DECIMAL_ABS => Ok(value),
            _ => Err(self.token_error(start, token, "a number within +-10^12")),
        }
    }

    /// A tag letter followed by an unsigned `u32`: `N1`, `I12`.
    pub fn field_u32(
        &mut self,
        tag: u8,
        expected_tag: &'static str,
        expected_value: &'static str,
    ) -> Result<u32, ParseError> {
        self.expect(tag, expected_tag)?;
        self.unsigned_u32(expected_value)
    }

    /// A tag letter followed by a decimal: `X0.2`, `t-76`.
    pub fn field_decimal(
        &mut self,
        tag: u8,
        expected_tag: &'static str,
        expected_value: &'static str,
    ) -> Result<f64, ParseError> {
        self.expect(tag, expected_tag)?;
        self.decimal(expected_value)
    }

    fn token_error(&self, start: usize, token: &str, expected: &'static str) -> ParseError {
        ParseError {
            offset: start,
            expected,
            found: quote(token),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimals_follow_the_thesis_grammar() {
        for (text, value) in [
            ("0", 0.0),
            ("-76", -76.0),
            ("0.65", 0.65),
            ("007.50", 7.5),
            ("-1000000000000", -1e12),
        ] {
            let mut c = Cursor::new(text).unwrap();
            assert_eq!(c.decimal("a number").unwrap(), value, "{text}");
            assert!(c.is_at_end());
        }
        for (text, offset, expected) in [
            ("", 0, "a number"),
            ("-", 1, "a number"),
            ("+1", 0, "a number"),
            (".5", 0, "a number"),
            ("1.", 2, "a digit after the decimal point"),
            ("12345678901234567", 0, "a number of at most 16 characters"),
            ("1000000000000.01", 0, "a number within +-10^12"),
            ("9999999999999999", 0, "a number within +-10^12"),
        ] {
            let err = Cursor::new(text).unwrap().decimal("a number").unwrap_err();
            assert_eq!((err.offset, err.expected), (offset, expected), "{text}");
        }
        // An exponent or `inf` is not a number here: the cursor stops before it.
        let mut c = Cursor::new("1e5").unwrap();
        assert_eq!(c.decimal("a number").unwrap(), 1.0);
        assert_eq!(
            c.finish().unwrap_err().to_string(),
            "at byte 1: expected end of packet, found 'e'"
        );
    }

    #[test]
    fn integers_are_capped_and_checked_for_overflow() {
        let mut c = Cursor::new("18446744073709551615").unwrap();
        assert_eq!(c.unsigned("a number").unwrap(), u64::MAX);
        let err = Cursor::new("18446744073709551616")
            .unwrap()
            .unsigned("a number")
            .unwrap_err();
        assert_eq!(err.expected, "an integer below 2^64");
        let err = Cursor::new("4294967296")
            .unwrap()
            .unsigned_u32("a number")
            .unwrap_err();
        assert_eq!((err.offset, err.expected), (0, "an integer below 2^32"));
        let long = "1".repeat(500);
        let err = Cursor::new(&long)
            .unwrap()
            .unsigned("a number")
            .unwrap_err();
        assert_eq!(err.expected, "an integer of at most 20 digits");
        assert!(err.found.len() < 40, "the quote is short: {}", err.found);
    }

    #[test]
    fn errors_say_where_and_what() {
        let mut c = Cursor::new("Xa").unwrap();
        let err = c
            .field_decimal(b'X', "'X'", "a number after 'X'")
            .unwrap_err();
        assert_eq!(
            err.to_string(),
            "at byte 1: expected a number after 'X', found 'a'"
        );
        let err = Cursor::new("").unwrap().expect(b'F', "'F'").unwrap_err();
        assert_eq!(
            err.to_string(),
            "at byte 0: expected 'F', found end of input"
        );
        // A multi-byte character is quoted whole, not cut inside.
        let err = Cursor::new("é").unwrap().expect(b'F', "'F'").unwrap_err();
        assert_eq!(err.found, "'é'");
    }

    #[test]
    fn non_utf8_and_oversized_datagrams_are_rejected() {
        let err = utf8(b"N1\xffP").unwrap_err();
        assert_eq!(
            err.to_string(),
            "at byte 2: expected UTF-8 text, found byte 0xff"
        );
        let big = vec![b'0'; MAX_DATAGRAM_BYTES + 1];
        assert_eq!(utf8(&big).unwrap_err().offset, MAX_DATAGRAM_BYTES);
        assert!(Cursor::new(std::str::from_utf8(&big).unwrap()).is_err());
    }
}
