//! The byte layer of the checkpoint format: little-endian scalars, length-prefixed strings and
//! arrays, and an FNV-1a checksum over everything before it, so that a file that was cut short
//! or damaged is refused instead of resumed into garbage. Written by hand: the format is a dozen
//! fixed records and a few arrays, and a self-describing serializer would have to be trusted
//! to round-trip every f32 bit pattern (NaN payloads included) across its versions.

use glam::Vec3;

/// FNV-1a, 64 bit.
pub fn checksum(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3))
}

/// A value that has a fixed little-endian encoding.
pub trait Scalar: Sized + Copy {
    /// Bytes in the encoding.
    const SIZE: usize;
    /// Appends the encoding.
    fn put(self, out: &mut Vec<u8>);
    /// Decodes from exactly [`Scalar::SIZE`] bytes.
    fn get(bytes: &[u8]) -> Self;
}

macro_rules! scalar {
    ($($t:ty),*) => {$(
        impl Scalar for $t {
            const SIZE: usize = std::mem::size_of::<$t>();
            fn put(self, out: &mut Vec<u8>) {
                out.extend_from_slice(&self.to_le_bytes());
            }
            fn get(bytes: &[u8]) -> Self {
                <$t>::from_le_bytes(bytes.try_into().expect("sized by SIZE"))
            }
        }
    )*};
}
scalar!(u16, u32, u64, f32, f64);

impl Scalar for bool {
    const SIZE: usize = 1;
    fn put(self, out: &mut Vec<u8>) {
        out.push(self as u8);
    }
    fn get(bytes: &[u8]) -> Self {
        bytes[0] != 0
    }
}

impl Scalar for Vec3 {
    const SIZE: usize = 12;
    fn put(self, out: &mut Vec<u8>) {
        self.to_array().into_iter().for_each(|c| c.put(out));
    }
    fn get(bytes: &[u8]) -> Self {
        Vec3::new(f32::get(&bytes[0..4]), f32::get(&bytes[4..8]), f32::get(&bytes[8..12]))
    }
}

/// Builds an encoding.
#[derive(Default)]
pub struct Encoder {
    bytes: Vec<u8>,
}

impl Encoder {
    /// Appends one scalar.
    pub fn put<T: Scalar>(&mut self, value: T) {
        value.put(&mut self.bytes);
    }

    /// Appends raw bytes (the magic).
    pub fn put_raw(&mut self, bytes: &[u8]) {
        self.bytes.extend_from_slice(bytes);
    }

    /// Appends a UTF-8 string with its length.
    pub fn put_str(&mut self, s: &str) {
        self.put(s.len() as u64);
        self.put_raw(s.as_bytes());
    }

    /// Appends an array with its length.
    pub fn put_slice<T: Scalar>(&mut self, values: &[T]) {
        self.put(values.len() as u64);
        self.bytes.reserve(values.len() * T::SIZE);
        values.iter().for_each(|&v| v.put(&mut self.bytes));
    }

    /// The encoding with its checksum appended.
    pub fn finish(mut self) -> Vec<u8> {
        let sum = checksum(&self.bytes);
        self.put(sum);
        self.bytes
    }
}

/// Why bytes could not be decoded.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum DecodeError {
    /// The data ended before `what` at byte `at`.
    Truncated { what: &'static str, at: usize },
    /// A string is not UTF-8, or a length or value is out of range.
    Invalid { what: &'static str, at: usize },
}

/// Reads an encoding front to back.
pub struct Decoder<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Decoder<'a> {
    /// Reads `bytes`.
    pub fn new(bytes: &'a [u8]) -> Self {
        Self { bytes, at: 0 }
    }

    /// The offset of the next byte.
    pub fn position(&self) -> usize {
        self.at
    }

    /// The next `n` raw bytes.
    pub fn raw(&mut self, n: usize, what: &'static str) -> Result<&'a [u8], DecodeError> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len());
        let end = end.ok_or(DecodeError::Truncated { what, at: self.at })?;
        let out = &self.bytes[self.at..end];
        self.at = end;
        Ok(out)
    }

    /// The next scalar.
    pub fn get<T: Scalar>(&mut self, what: &'static str) -> Result<T, DecodeError> {
        self.raw(T::SIZE, what).map(T::get)
    }

    /// A count of items of at least `element` bytes each, which must fit in what is left of the
    /// data, so that a damaged count cannot ask for an unbounded allocation.
    pub fn count(&mut self, element: usize, what: &'static str) -> Result<usize, DecodeError> {
        let at = self.at;
        let n = self.get::<u64>(what)?;
        let left = (self.bytes.len() - self.at) as u64;
        if n.checked_mul(element.max(1) as u64).is_none_or(|b| b > left) {
            return Err(DecodeError::Truncated { what, at });
        }
        Ok(n as usize)
    }

    /// The next length-prefixed string.
    pub fn get_str(&mut self, what: &'static str) -> Result<String, DecodeError> {
        let n = self.count(1, what)?;
        let at = self.at;
        let bytes = self.raw(n, what)?;
        String::from_utf8(bytes.to_vec()).map_err(|_| DecodeError::Invalid { what, at })
    }

    /// The next length-prefixed array.
    pub fn get_vec<T: Scalar>(&mut self, what: &'static str) -> Result<Vec<T>, DecodeError> {
        let n = self.count(T::SIZE, what)?;
        let bytes = self.raw(n * T::SIZE, what)?;
        Ok(bytes.chunks_exact(T::SIZE).map(T::get).collect())
    }

    /// The next array, which must hold `n` items.
    pub fn get_vec_of<T: Scalar>(&mut self, n: usize, what: &'static str) -> Result<Vec<T>, DecodeError> {
        let at = self.at;
        let v = self.get_vec(what)?;
        if v.len() != n {
            return Err(DecodeError::Invalid { what, at });
        }
        Ok(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_round_trip_bit_for_bit() {
        let mut e = Encoder::default();
        let floats = [0.1f32, -0.0, f32::from_bits(0x7fc0_1234), f32::MIN_POSITIVE / 4.0];
        e.put(u64::MAX);
        e.put(std::f64::consts::PI);
        e.put_str("white → yolk");
        e.put_slice(&floats);
        e.put_slice(&[Vec3::new(1.0, -2.5, 1e-30)]);
        e.put(true);
        let bytes = e.finish();
        let body = &bytes[..bytes.len() - 8];
        assert_eq!(u64::get(&bytes[bytes.len() - 8..]), checksum(body));
        let mut d = Decoder::new(body);
        assert_eq!(d.get::<u64>("a").unwrap(), u64::MAX);
        assert_eq!(d.get::<f64>("b").unwrap().to_bits(), std::f64::consts::PI.to_bits());
        assert_eq!(d.get_str("c").unwrap(), "white → yolk");
        let back: Vec<f32> = d.get_vec("d").unwrap();
        assert_eq!(back.iter().map(|f| f.to_bits()).collect::<Vec<_>>(), floats.map(f32::to_bits));
        assert_eq!(d.get_vec::<Vec3>("e").unwrap(), vec![Vec3::new(1.0, -2.5, 1e-30)]);
        assert!(d.get::<bool>("f").unwrap());
        assert_eq!(d.get::<u32>("g"), Err(DecodeError::Truncated { what: "g", at: body.len() }));
    }

    #[test]
    fn a_damaged_length_is_refused_without_allocating_it() {
        let mut e = Encoder::default();
        e.put(u64::MAX / 2);
        let bytes = e.finish();
        assert!(matches!(Decoder::new(&bytes).get_vec::<f32>("x"), Err(DecodeError::Truncated { .. })));
        assert!(matches!(Decoder::new(&bytes).get_str("x"), Err(DecodeError::Truncated { .. })));
    }
}
