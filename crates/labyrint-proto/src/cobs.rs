//! Consistent Overhead Byte Stuffing: a frame with no zero byte in it, one byte longer than
//! its data (for data up to 254 bytes).
//!
//! Each zero of the data is replaced by the distance to the next zero (or to the end), and a
//! first such byte leads: `[0x11, 0x00, 0x22]` becomes `[0x02, 0x11, 0x02, 0x22]`.

/// Why bytes are not a COBS frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CobsError {
    /// A zero byte inside the frame.
    Zero,
    /// A code byte points past the end.
    Truncated,
    /// The output does not fit.
    TooLong,
}

/// Encodes `data` into `out`; returns the length written (no trailing zero).
///
/// # Errors
///
/// [`CobsError::TooLong`] if `out` is shorter than `data.len() + data.len() / 254 + 1`.
pub fn encode(data: &[u8], out: &mut [u8]) -> Result<usize, CobsError> {
    let mut code_at = 0;
    let mut n = 1;
    let mut code: u8 = 1;
    for &b in data {
        if b == 0 {
            *out.get_mut(code_at).ok_or(CobsError::TooLong)? = code;
            code_at = n;
            n += 1;
            code = 1;
        } else {
            *out.get_mut(n).ok_or(CobsError::TooLong)? = b;
            n += 1;
            code += 1;
            if code == 0xFF {
                *out.get_mut(code_at).ok_or(CobsError::TooLong)? = code;
                code_at = n;
                n += 1;
                code = 1;
            }
        }
    }
    *out.get_mut(code_at).ok_or(CobsError::TooLong)? = code;
    Ok(n)
}

/// Decodes the frame `data` (without its trailing zero) into `out`; returns the length.
///
/// # Errors
///
/// [`CobsError`] if `data` is not a COBS frame or `out` is too short.
pub fn decode(data: &[u8], out: &mut [u8]) -> Result<usize, CobsError> {
    let mut i = 0;
    let mut n = 0;
    while i < data.len() {
        let code = data[i];
        if code == 0 {
            return Err(CobsError::Zero);
        }
        let end = i + code as usize;
        if end > data.len() {
            return Err(CobsError::Truncated);
        }
        for &b in &data[i + 1..end] {
            if b == 0 {
                return Err(CobsError::Zero);
            }
            *out.get_mut(n).ok_or(CobsError::TooLong)? = b;
            n += 1;
        }
        i = end;
        if code != 0xFF && i < data.len() {
            *out.get_mut(n).ok_or(CobsError::TooLong)? = 0;
            n += 1;
        }
    }
    Ok(n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_vectors() {
        let mut out = [0u8; 16];
        let n = encode(&[0x11, 0x00, 0x22], &mut out).unwrap();
        assert_eq!(&out[..n], &[0x02, 0x11, 0x02, 0x22]);
        let n = encode(&[0x00], &mut out).unwrap();
        assert_eq!(&out[..n], &[0x01, 0x01]);
        let n = encode(&[], &mut out).unwrap();
        assert_eq!(&out[..n], &[0x01]);
        let mut back = [0u8; 16];
        let m = decode(&[0x02, 0x11, 0x02, 0x22], &mut back).unwrap();
        assert_eq!(&back[..m], &[0x11, 0x00, 0x22]);
        assert_eq!(decode(&[0x05, 0x11], &mut back), Err(CobsError::Truncated));
        assert_eq!(decode(&[0x02, 0x00], &mut back), Err(CobsError::Zero));
    }
}
