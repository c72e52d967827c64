//! HMAC-SHA256 over our datagrams, with a key shared by the central and the robots (from
//! config). The threat it answers: the thesis's packets travel as plain UDP over the plant's
//! network and radio (thesis 3.1, 3.4.2), so anyone who can reach that network can forge a
//! command list (Fig. 3.10) that drives a robot anywhere, or record a real one and replay it
//! later to send a robot back along an old plan. A MAC under a shared key stops the forgery;
//! the MAC also covers the envelope's sequence number ([`super::sequence`]), so a replay is an
//! old sequence number and the receiver's `SeqFilter` drops it. It gives no confidentiality:
//! anyone on the network still reads every pose and plan. Nor does it help against a holder of
//! the key (every robot holds it), or against jamming, which the thesis's offline mode answers.
//!
//! Verification is constant-time (`Mac::verify_slice`), so the time a refusal takes tells a
//! forger nothing about how many bytes of its guess were right.

use hmac::{Hmac, Mac};
use sha2::Sha256;
use std::fmt;

type HmacSha256 = Hmac<Sha256>;

/// Bytes of an HMAC-SHA256 tag (64 hex digits on the wire).
pub const MAC_BYTES: usize = 32;

/// The shortest key accepted: 128 bits, so the key cannot be guessed; 32 random bytes are
/// better (HMAC-SHA256 gains nothing past 64).
pub const MIN_KEY_BYTES: usize = 16;

/// The longest key accepted; a longer one would be hashed down by HMAC anyway.
pub const MAX_KEY_BYTES: usize = 64;

/// A shared key, checked and prepared once (when the config is read).
#[derive(Clone)]
pub struct AuthKey {
    prepared: HmacSha256,
}

impl AuthKey {
    /// A key of [`MIN_KEY_BYTES`] to [`MAX_KEY_BYTES`] bytes.
    pub fn new(key: &[u8]) -> Result<Self, KeyError> {
        if !(MIN_KEY_BYTES..=MAX_KEY_BYTES).contains(&key.len()) {
            return Err(KeyError::Length(key.len()));
        }
        let prepared = HmacSha256::new_from_slice(key).map_err(|_| KeyError::Length(key.len()))?;
        Ok(Self { prepared })
    }

    /// A key written in config as hex digits (either case), e.g. 64 digits for 32 bytes.
    pub fn from_hex(text: &str) -> Result<Self, KeyError> {
        let text = text.trim();
        if text.len() % 2 != 0 || text.len() > 2 * MAX_KEY_BYTES {
            return Err(KeyError::Hex);
        }
        let mut key = Vec::with_capacity(text.len() / 2);
        for pair in text.as_bytes().chunks(2) {
            // Checked digit by digit: `from_str_radix` would also take a sign.
            if !pair.iter().all(u8::is_ascii_hexdigit) {
                return Err(KeyError::Hex);
            }
            let pair = std::str::from_utf8(pair).map_err(|_| KeyError::Hex)?;
            key.push(u8::from_str_radix(pair, 16).map_err(|_| KeyError::Hex)?);
        }
        Self::new(&key)
    }

    /// The tag of `message`.
    pub fn mac(&self, message: &[u8]) -> [u8; MAC_BYTES] {
        let mut mac = self.prepared.clone();
        mac.update(message);
        mac.finalize().into_bytes().into()
    }

    /// Checks `tag` against `message` in constant time.
    pub fn verify(&self, message: &[u8], tag: &[u8]) -> Result<(), AuthError> {
        let mut mac = self.prepared.clone();
        mac.update(message);
        mac.verify_slice(tag).map_err(|_| AuthError::Mismatch)
    }
}

impl fmt::Debug for AuthKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("AuthKey(..)")
    }
}

/// Why a key from config was refused.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum KeyError {
    #[error("the key has {0} bytes; it needs 16 to 64 (32 random bytes are best)")]
    Length(usize),
    #[error("the key is not an even number of hex digits (at most 128)")]
    Hex,
}

/// Why a datagram was refused by a receiver that holds a key.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum AuthError {
    #[error("it carries no MAC ('|H...')")]
    Unsealed,
    #[error("its MAC does not match")]
    Mismatch,
    #[error("it carries no sequence number ('E..Q..|'), so it could be a replay")]
    Unsequenced,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_rfc_4231_test_case_2() {
        // RFC 4231 4.3: the primitive is HMAC-SHA256. Its 4-byte key "Jefe" is too short for
        // our key rule, so the primitive is checked directly.
        let mut mac = HmacSha256::new_from_slice(b"Jefe").unwrap();
        mac.update(b"what do ya want for nothing?");
        let hex: String = mac
            .finalize()
            .into_bytes()
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect();
        assert_eq!(
            hex,
            "5bdcc146bf60754e6a042426089575c75a003f089d2739839dec58b964ec3843"
        );
        assert_eq!(AuthKey::new(b"Jefe").unwrap_err(), KeyError::Length(4));
    }

    #[test]
    fn keys_from_config() {
        let key = AuthKey::from_hex(&"0f".repeat(32)).unwrap();
        let same = AuthKey::new(&[0x0f; 32]).unwrap();
        assert_eq!(key.mac(b"N1P1S0T1F"), same.mac(b"N1P1S0T1F"));
        assert!(key.verify(b"N1P1S0T1F", &same.mac(b"N1P1S0T1F")).is_ok());
        assert_eq!(
            key.verify(b"N1P1S0T0F", &same.mac(b"N1P1S0T1F")),
            Err(AuthError::Mismatch)
        );
        assert_eq!(key.verify(b"x", &[0; 5]), Err(AuthError::Mismatch));
        assert_eq!(AuthKey::from_hex("0g").unwrap_err(), KeyError::Hex);
        assert_eq!(AuthKey::from_hex("abc").unwrap_err(), KeyError::Hex);
        assert_eq!(AuthKey::from_hex("é0").unwrap_err(), KeyError::Hex);
        assert_eq!(
            AuthKey::from_hex(&"+f".repeat(16)).unwrap_err(),
            KeyError::Hex
        );
        assert_eq!(
            format!("{key:?}"),
            "AuthKey(..)",
            "the key never reaches a log"
        );
    }
}
