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

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use serde::Deserialize;

    use super::*;

    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    enum Door {
        Left,
        Right { open: bool },
        Numbered(u16),
    }

    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    struct Value {
        position: (i32, i32),
        doors: Vec<Door>,
        held: Option<u64>,
        notes: BTreeMap<String, i8>,
        reward: f64,
    }

    fn sample() -> Value {
        Value {
            position: (-3, 70_000),
            doors: vec![Door::Left, Door::Right { open: true }, Door::Numbered(513)],
            held: Some(u64::MAX),
            notes: [("b".to_string(), -1), ("a".to_string(), 127)].into(),
            reward: -0.5,
        }
    }

    #[test]
    fn values_round_trip_through_encode_and_decode() {
        let value = sample();
        assert_eq!(decode::<Value>(&encode(&value)), Ok(value));
        let empty = Value {
            doors: vec![],
            held: None,
            notes: BTreeMap::new(),
            ..sample()
        };
        assert_eq!(decode::<Value>(&encode(&empty)), Ok(empty));
        assert_eq!(
            decode::<(f64, bool)>(&encode(&(1.5, true))),
            Ok((1.5, true))
        );
    }

    #[test]
    fn equal_values_give_equal_bytes_and_different_values_different_bytes() {
        // A map built in another order is the same value: the same bytes.
        let mut other = sample();
        other.notes = [("a".to_string(), 127), ("b".to_string(), -1)].into();
        assert_eq!(encode(&sample()), encode(&other));
        other.doors[1] = Door::Right { open: false };
        assert_ne!(encode(&sample()), encode(&other));
        // The documented caveat: floats compare bitwise.
        assert_ne!(encode(&0.0f64), encode(&-0.0f64));
    }

    #[test]
    fn encode_into_appends_the_same_bytes_as_encode() {
        // Short values take the byte-by-byte path, a long string the copy.
        let long = "x".repeat(100);
        let mut out = vec![0xAA, 0xBB];
        encode_into(&sample(), &mut out);
        encode_into(&long, &mut out);
        encode_into(&7u8, &mut out);
        let mut expected = vec![0xAA, 0xBB];
        expected.extend(encode(&sample()));
        expected.extend(encode(&long));
        expected.extend(encode(&7u8));
        assert_eq!(out, expected);
    }

    #[test]
    fn take_reads_the_parts_of_a_condition_one_after_another() {
        let mut condition = encode(&sample());
        condition.extend(encode(&Door::Numbered(2)));
        condition.extend(encode(&sample()));
        let mut rest = condition.as_slice();
        assert_eq!(take::<Value>(&mut rest), Ok(sample()));
        assert_eq!(take::<Door>(&mut rest), Ok(Door::Numbered(2)));
        assert_eq!(take::<Value>(&mut rest), Ok(sample()));
        assert!(rest.is_empty());
        // Nothing left: an error, and the input stays where it was.
        assert!(take::<u8>(&mut rest).is_err());
    }

    #[test]
    fn a_value_that_does_not_decode_is_an_error_and_consumes_nothing() {
        let bytes = encode(&sample());
        let mut truncated = &bytes[..bytes.len() - 1];
        let before = truncated;
        assert!(take_raw::<Value>(&mut truncated).is_err());
        assert_eq!(truncated, before);
        // An enum variant that does not exist, a bool that is neither 0 nor 1, bad UTF-8.
        assert!(decode::<Door>(&[3]).is_err());
        assert!(decode::<bool>(&[2]).is_err());
        assert!(decode::<String>(&[2, 0xC3, 0x28]).is_err());
        assert!(decode::<u32>(&[]).is_err());
        // A varint longer than its type allows.
        assert!(decode::<u16>(&[0xFF, 0xFF, 0xFF, 0x01]).is_err());
    }

    #[test]
    fn decode_refuses_trailing_bytes_and_counts_them() {
        let mut bytes = encode(&Door::Left);
        bytes.extend([1, 2, 3]);
        assert_eq!(
            decode::<Door>(&bytes),
            Err("3 trailing bytes after the value".to_string())
        );
        // `take` reads the front and leaves the rest.
        let mut rest = bytes.as_slice();
        assert_eq!(take::<Door>(&mut rest), Ok(Door::Left));
        assert_eq!(rest, &[1, 2, 3]);
    }

    #[test]
    fn json_and_wire_convert_both_ways() {
        let json = serde_json::to_vec(&sample()).unwrap();
        let wire = json_to_wire::<Value>(&json).unwrap();
        assert_eq!(wire, encode(&sample()));
        let back = wire_to_json::<Value>(&wire).unwrap();
        assert_eq!(serde_json::from_slice::<Value>(&back).unwrap(), sample());
        assert_eq!(json_to_wire::<Door>(br#""Left""#), Ok(encode(&Door::Left)));
    }

    #[test]
    fn json_that_does_not_fit_the_type_names_what_is_wrong() {
        let error = json_to_wire::<Door>(br#""Middle""#).unwrap_err();
        assert!(error.contains("Middle"), "{error}");
        let error = json_to_wire::<(f64, bool)>(b"[1.0]").unwrap_err();
        assert!(error.contains("length 1"), "{error}");
        assert!(json_to_wire::<Value>(b"{not json").is_err());
        let mut wire = encode(&Door::Left);
        wire.push(0);
        assert_eq!(
            wire_to_json::<Door>(&wire),
            Err("1 trailing bytes after the value".to_string())
        );
    }
}
