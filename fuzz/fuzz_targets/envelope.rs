//! The envelope on any bytes, with and without a key: it must not panic; a datagram it opens
//! with a sequence number must reseal and reopen to the same sequence number and body; and with
//! a key it must open only what the key sealed.
#![no_main]

use agv_supervisor::proto::auth::AuthKey;
use agv_supervisor::proto::sequence::{open, open_bytes, seal};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let key = AuthKey::new(&[0x5a; 32]).expect("a 32-byte key");
    for key in [None, Some(&key)] {
        if let Ok(opened) = open_bytes(data, key) {
            if let Some(seq) = opened.seq {
                let resealed = seal(seq, opened.body, key);
                let again = open(&resealed, key).expect("a resealed datagram opens");
                assert_eq!((again.seq, again.body), (Some(seq), opened.body));
            }
            if key.is_some() {
                // Only what the key sealed opens: the datagram is exactly its reseal.
                let seq = opened.seq.expect("a keyed datagram is sequenced");
                assert_eq!(seal(seq, opened.body, key).as_bytes(), data);
            }
        }
    }
});
