//! The seal: a challenge's hidden part encrypted and authenticated with
//! ChaCha20-Poly1305 under beamlab's own key, its public part bound to it
//! as associated data (an edited line of either is refused); the class's
//! key derived from the class's seed; a submission signed with HMAC-SHA-256
//! under the class's key.
//!
//! The key that opens every challenge is in this file: the seal keeps a
//! student with a text editor or a beamlab command from reading or
//! changing a beam, not someone who reads this source.

use base64::Engine as _;
use chacha20poly1305::aead::{Aead, KeyInit, Payload};
use chacha20poly1305::{ChaCha20Poly1305, Key, Nonce};
use hmac::{Hmac, Mac};
use sha2::{Digest, Sha256};

use super::ChallengeError;

/// beamlab's key for challenges' hidden parts (see the module's note).
const APP_KEY: [u8; 32] = *b"beamlab mystery beams, seal v1 ;";

/// A class's key: 32 bytes, as hex in the teacher's key file.
pub type ClassKey = [u8; 32];

/// The class key of a class made with `seed` (the same seed, the same
/// class): SHA-256 of a label and the seed.
pub fn class_key(seed: u64) -> ClassKey {
    let mut h = Sha256::new();
    h.update(b"beamlab class key v1");
    h.update(seed.to_le_bytes());
    h.finalize().into()
}

/// A class's name: the first bytes of its key's hash, so a key file and
/// a challenge can be matched without the key.
pub fn class_id(key: &ClassKey) -> String {
    let d = Sha256::digest(key);
    format!("class-{}", hex(&d[..4]))
}

/// Bytes as lowercase hex.
pub fn hex(b: &[u8]) -> String {
    b.iter().map(|x| format!("{x:02x}")).collect()
}

/// Hex back to bytes.
pub fn unhex(s: &str) -> Option<Vec<u8>> {
    let s = s.trim();
    s.len()
        .is_multiple_of(2)
        .then(|| {
            (0..s.len())
                .step_by(2)
                .map(|i| u8::from_str_radix(s.get(i..i + 2)?, 16).ok())
                .collect()
        })
        .flatten()
}

/// The nonce of challenge `id` (unique per challenge of beamlab's key).
fn nonce(id: &str) -> [u8; 12] {
    let d = Sha256::digest(format!("beamlab challenge nonce v1 {id}"));
    let mut n = [0u8; 12];
    n.copy_from_slice(&d[..12]);
    n
}

/// Seals `plain` for challenge `id`, bound to `public`: base64 text.
pub fn seal(id: &str, public: &str, plain: &[u8]) -> String {
    let cipher = ChaCha20Poly1305::new(Key::from_slice(&APP_KEY));
    let sealed = cipher
        .encrypt(
            Nonce::from_slice(&nonce(id)),
            Payload {
                msg: plain,
                aad: public.as_bytes(),
            },
        )
        .expect("ChaCha20-Poly1305 encrypts any message");
    base64::engine::general_purpose::STANDARD.encode(sealed)
}

/// Opens what `seal` sealed, or says the file was changed.
pub fn open(id: &str, public: &str, sealed: &str, path: &str) -> Result<Vec<u8>, ChallengeError> {
    let edited = || {
        ChallengeError::Refused(format!(
            "{path}: the challenge was edited (its seal does not match its text): ask your teacher for the file as it was handed out"
        ))
    };
    let bytes = base64::engine::general_purpose::STANDARD
        .decode(sealed.trim())
        .map_err(|_| edited())?;
    let cipher = ChaCha20Poly1305::new(Key::from_slice(&APP_KEY));
    cipher
        .decrypt(
            Nonce::from_slice(&nonce(id)),
            Payload {
                msg: &bytes,
                aad: public.as_bytes(),
            },
        )
        .map_err(|_| edited())
}

/// The signature of `text` under `key` (hex).
pub fn sign(key: &ClassKey, text: &str) -> String {
    let mut mac =
        <Hmac<Sha256> as Mac>::new_from_slice(key).expect("HMAC takes a key of any length");
    mac.update(text.as_bytes());
    hex(&mac.finalize().into_bytes())
}

/// Whether `signature` is `text`'s under `key`.
pub fn verify(key: &ClassKey, text: &str, signature: &str) -> bool {
    let Some(sig) = unhex(signature) else {
        return false;
    };
    let mut mac =
        <Hmac<Sha256> as Mac>::new_from_slice(key).expect("HMAC takes a key of any length");
    mac.update(text.as_bytes());
    mac.verify_slice(&sig).is_ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What is sealed opens, and a changed public line or sealed byte
    /// does not; a signature checks, a changed text's does not.
    #[test]
    fn a_seal_opens_only_unchanged_and_a_signature_only_checks_its_text() {
        let s = seal("c-1", "level = easy", b"the beam");
        assert_eq!(open("c-1", "level = easy", &s, "f").unwrap(), b"the beam");
        assert!(open("c-1", "level = hard", &s, "f").is_err());
        assert!(open("c-2", "level = easy", &s, "f").is_err());
        let mut t = s.clone().into_bytes();
        t[5] = if t[5] == b'A' { b'B' } else { b'A' };
        assert!(open("c-1", "level = easy", std::str::from_utf8(&t).unwrap(), "f").is_err());
        let k = class_key(7);
        assert_ne!(k, class_key(8));
        let sig = sign(&k, "score 2.1");
        assert!(verify(&k, "score 2.1", &sig));
        assert!(!verify(&k, "score 1.2", &sig));
        assert!(!verify(&class_key(8), "score 2.1", &sig));
    }
}
