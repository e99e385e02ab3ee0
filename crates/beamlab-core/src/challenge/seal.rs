//! The keys and seals of a class. The class's key is 32 bytes from the
//! operating system's random source and lives only in the teacher's
//! folder; from it, by HMAC-SHA-256, each exam file's identifier and each
//! practice challenge's signing key (so a class's files agree with each
//! other, and none can be derived without the key). A practice
//! challenge's hidden part is encrypted and authenticated with
//! ChaCha20-Poly1305 under beamlab's own key, a fresh random nonce per
//! seal, its public part bound to it as associated data.
//!
//! beamlab's own key is in this file: a practice seal keeps a student with
//! a text editor or a beamlab command from reading or changing a beam, not
//! someone who reads this source. An exam file holds no beam to open.

use base64::Engine as _;
use chacha20poly1305::aead::{Aead, KeyInit, Payload};
use chacha20poly1305::{ChaCha20Poly1305, Key, Nonce};
use hmac::{Hmac, Mac};
use sha2::{Digest, Sha256};

use super::ChallengeError;

/// beamlab's key for practice challenges' hidden parts (see the module's
/// note).
const APP_KEY: [u8; 32] = *b"beamlab mystery beams, seal v2 ;";

/// A ChaCha20-Poly1305 nonce's length (bytes).
const NONCE_BYTES: usize = 12;

/// A key: 32 bytes, as hex in the teacher's class file.
pub type ClassKey = [u8; 32];

/// `N` bytes from the operating system's random source.
pub fn random_bytes<const N: usize>() -> Result<[u8; N], ChallengeError> {
    let mut b = [0u8; N];
    getrandom::fill(&mut b).map_err(|e| {
        ChallengeError::File(format!(
            "the operating system's random source failed ({e}): no key can be made"
        ))
    })?;
    Ok(b)
}

/// A new class key, from the operating system's random source.
pub fn class_key() -> Result<ClassKey, ChallengeError> {
    random_bytes()
}

/// Practice challenge `id`'s signing key in the class of `key`: it signs
/// the challenge's experiment links and its submission.
pub fn practice_signing_key(key: &ClassKey, id: &str) -> ClassKey {
    derive(key, "practice signing key", id)
}

/// A key derived from the class key for one purpose (`label`) and one
/// challenge (`id`): HMAC-SHA-256.
pub fn derive(key: &ClassKey, label: &str, id: &str) -> ClassKey {
    let mut mac =
        <Hmac<Sha256> as Mac>::new_from_slice(key).expect("HMAC takes a key of any length");
    mac.update(format!("beamlab {label} v2 {id}").as_bytes());
    mac.finalize().into_bytes().into()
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

/// Seals `plain`, bound to `public`: base64 of a fresh random nonce and
/// the ciphertext.
pub fn seal(public: &str, plain: &[u8]) -> Result<String, ChallengeError> {
    let cipher = ChaCha20Poly1305::new(Key::from_slice(&APP_KEY));
    let nonce: [u8; NONCE_BYTES] = random_bytes()?;
    let sealed = cipher
        .encrypt(
            Nonce::from_slice(&nonce),
            Payload {
                msg: plain,
                aad: public.as_bytes(),
            },
        )
        .expect("ChaCha20-Poly1305 encrypts any message");
    let mut out = nonce.to_vec();
    out.extend(sealed);
    Ok(base64::engine::general_purpose::STANDARD.encode(out))
}

/// Opens what `seal` sealed, or says the file was changed.
pub fn open(public: &str, sealed: &str, path: &str) -> Result<Vec<u8>, ChallengeError> {
    let edited = || {
        ChallengeError::Refused(format!(
            "{path}: the challenge was edited (its seal does not match its text): ask your teacher for the file as it was handed out"
        ))
    };
    let bytes = base64::engine::general_purpose::STANDARD
        .decode(sealed.trim())
        .map_err(|_| edited())?;
    if bytes.len() <= NONCE_BYTES {
        return Err(edited());
    }
    let (nonce, msg) = bytes.split_at(NONCE_BYTES);
    let cipher = ChaCha20Poly1305::new(Key::from_slice(&APP_KEY));
    cipher
        .decrypt(
            Nonce::from_slice(nonce),
            Payload {
                msg,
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
    /// does not; two seals of the same text differ (fresh nonces); a
    /// signature checks, a changed text's does not; two class keys differ,
    /// and so do the keys derived from one for two challenges.
    #[test]
    fn a_seal_opens_only_unchanged_and_a_signature_only_checks_its_text() {
        let s = seal("level = easy", b"the beam").unwrap();
        assert_eq!(open("level = easy", &s, "f").unwrap(), b"the beam");
        assert_ne!(s, seal("level = easy", b"the beam").unwrap());
        assert!(open("level = hard", &s, "f").is_err());
        let mut t = s.clone().into_bytes();
        t[20] = if t[20] == b'A' { b'B' } else { b'A' };
        assert!(open("level = easy", std::str::from_utf8(&t).unwrap(), "f").is_err());
        assert!(open("level = easy", "AAAA", "f").is_err());
        let (k, other) = (class_key().unwrap(), class_key().unwrap());
        assert_ne!(k, other);
        assert_ne!(derive(&k, "exam", "c-1"), derive(&k, "exam", "c-2"));
        assert_ne!(derive(&k, "exam", "c-1"), derive(&other, "exam", "c-1"));
        let sig = sign(&k, "score 2.1");
        assert!(verify(&k, "score 2.1", &sig));
        assert!(!verify(&k, "score 1.2", &sig));
        assert!(!verify(&other, "score 2.1", &sig));
    }
}
