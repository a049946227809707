//! The canonical wire encoding of values: postcard over the values' serde derives.
//!
//! Postcard is deterministic for the plain data the domain APIs use (structs, enums, integers,
//! booleans, vectors, options, tuples): equal values give equal bytes, so the host compares
//! states, actions and observations by their bytes without knowing their types. Two caveats,
//! documented for domain authors: a `HashMap` has no canonical order (use `Vec` or `BTreeMap`), and
//! floats compare bitwise (`0.0` and `-0.0` differ).
//!
//! A condition is the concatenation of its parts' encodings, so parts are read with [`take`].

use serde::{de::DeserializeOwned, Serialize};

/// Encodes a value canonically.
pub fn encode<T: Serialize + ?Sized>(value: &T) -> Vec<u8> {
    // Serializing plain data into a growable buffer cannot fail.
    postcard::to_allocvec(value).expect("postcard encoding of plain data")
}

/// Appends the canonical encoding of a value to `out` (a buffer kept from call to call, so that
/// encoding allocates nothing once it is large enough).
#[inline]
pub fn encode_into<T: Serialize + ?Sized>(value: &T, out: &mut Vec<u8>) {
    // Serializing plain data into a growable buffer cannot fail.
    postcard::serialize_with_flavor::<T, _, _>(value, AppendTo(out))
        .expect("postcard encoding of plain data")
}

/// Postcard's output into a borrowed, growable buffer.
struct AppendTo<'a>(&'a mut Vec<u8>);

impl postcard::ser_flavors::Flavor for AppendTo<'_> {
    type Output = ();

    #[inline]
    fn try_push(&mut self, byte: u8) -> postcard::Result<()> {
        self.0.push(byte);
        Ok(())
    }

    #[inline]
    fn try_extend(&mut self, bytes: &[u8]) -> postcard::Result<()> {
        // A varint's few bytes one by one: on wasm a copy of unknown length is a call out of the
        // guest (`memory.copy`), dearer than the bytes it copies.
        if bytes.len() <= 16 {
            for &byte in bytes {
                self.0.push(byte);
            }
        } else {
            self.0.extend_from_slice(bytes);
        }
        Ok(())
    }

    #[inline]
    fn finalize(self) -> postcard::Result<()> {
        Ok(())
    }
}

/// Decodes a value that must fill the whole buffer.
pub fn decode<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, String> {
    let mut rest = bytes;
    let value = take(&mut rest)?;
    if rest.is_empty() {
        Ok(value)
    } else {
        Err(format!("{} trailing bytes after the value", rest.len()))
    }
}

/// Decodes one value from the front of `input` and advances it past that value.
pub fn take<T: DeserializeOwned>(input: &mut &[u8]) -> Result<T, String> {
    take_raw(input).map_err(|e| e.to_string())
}

/// Why bytes did not decode as a value.
pub type DecodeError = postcard::Error;

/// [`take`], with postcard's error (a small value: the guest's decoding returns it without
/// building a message).
#[inline]
pub fn take_raw<T: DeserializeOwned>(input: &mut &[u8]) -> Result<T, DecodeError> {
    let (value, rest) = postcard::take_from_bytes(input)?;
    *input = rest;
    Ok(value)
}

/// Converts JSON text to the canonical encoding of a `T`, naming what did not fit.
pub fn json_to_wire<T: DeserializeOwned + Serialize>(json: &[u8]) -> Result<Vec<u8>, String> {
    let value: T = serde_json::from_slice(json).map_err(|e| e.to_string())?;
    Ok(encode(&value))
}

/// Converts the canonical encoding of a `T` to JSON text.
pub fn wire_to_json<T: DeserializeOwned + Serialize>(bytes: &[u8]) -> Result<Vec<u8>, String> {
    let value: T = decode(bytes)?;
    serde_json::to_vec(&value).map_err(|e| e.to_string())
}
