//! A plain-CDR reader over one message: the encapsulation header's byte order, primitives
//! aligned to their size, strings and sequence lengths.

/// A plain-CDR reader over one message.
pub(super) struct Cdr<'a> {
    buf: &'a [u8],
    pub(super) pos: usize,
    big_endian: bool,
}

impl<'a> Cdr<'a> {
    pub(super) fn new(data: &'a [u8]) -> Result<Self, String> {
        let (head, buf) = data
            .split_first_chunk::<4>()
            .ok_or_else(|| "it is shorter than the 4-byte CDR header".to_string())?;
        let big_endian = match (head[0], head[1]) {
            (0, 0) => true,
            (0, 1) => false,
            (a, b) => {
                return Err(format!(
                    "its CDR header {a:02x}{b:02x} is not plain CDR (0000 big-endian, 0001 \
                     little-endian)"
                ))
            }
        };
        Ok(Self {
            buf,
            pos: 0,
            big_endian,
        })
    }

    pub(super) fn align(&mut self, n: usize) {
        let r = self.pos % n;
        if r != 0 {
            self.pos = self.pos.saturating_add(n - r);
        }
    }

    fn take<const N: usize>(&mut self, what: &str) -> Result<[u8; N], String> {
        self.align(N);
        let bytes = self
            .buf
            .get(self.pos..)
            .and_then(|rest| rest.first_chunk::<N>())
            .ok_or_else(|| format!("it ends inside `{what}`"))?;
        self.pos += N;
        Ok(*bytes)
    }

    /// A number of `N` bytes in the message's byte order.
    fn number<const N: usize, T>(
        &mut self,
        what: &str,
        from_be: fn([u8; N]) -> T,
        from_le: fn([u8; N]) -> T,
    ) -> Result<T, String> {
        let b = self.take::<N>(what)?;
        Ok(if self.big_endian {
            from_be(b)
        } else {
            from_le(b)
        })
    }

    pub(super) fn u32(&mut self, what: &str) -> Result<u32, String> {
        self.number(what, u32::from_be_bytes, u32::from_le_bytes)
    }

    pub(super) fn i32(&mut self, what: &str) -> Result<i32, String> {
        self.number(what, i32::from_be_bytes, i32::from_le_bytes)
    }

    pub(super) fn f64(&mut self, what: &str) -> Result<f64, String> {
        self.number(what, f64::from_be_bytes, f64::from_le_bytes)
    }

    /// A string: `u32` length counting the terminating NUL, then the bytes.
    pub(super) fn string(&mut self, what: &str) -> Result<&'a str, String> {
        let len = self.u32(what)? as usize;
        let bytes = self
            .buf
            .get(self.pos..)
            .and_then(|rest| rest.get(..len))
            .ok_or_else(|| format!("it ends inside `{what}`"))?;
        self.pos += len;
        let bytes = match bytes.split_last() {
            None => bytes,
            Some((0, body)) => body,
            Some(_) => return Err(format!("`{what}` does not end with a NUL")),
        };
        std::str::from_utf8(bytes).map_err(|_| format!("`{what}` is not UTF-8"))
    }

    /// A sequence length whose elements take at least `min_size` bytes each.
    pub(super) fn count(&mut self, what: &str, min_size: usize) -> Result<usize, String> {
        let n = self.u32(what)? as usize;
        let left = self.buf.len().saturating_sub(self.pos);
        if n.saturating_mul(min_size) > left {
            return Err(format!(
                "`{what}` claims {n} elements, more than the {left} bytes left hold"
            ));
        }
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cdr_reads_aligned_little_and_big_endian() {
        // sec, nanosec, "ab\0", pad to 16, one f64.
        let mut le = vec![0, 1, 0, 0];
        le.extend(7i32.to_le_bytes());
        le.extend(9u32.to_le_bytes());
        le.extend(3u32.to_le_bytes());
        le.extend(b"ab\0");
        le.extend([0; 1]);
        le.extend(1.5f64.to_le_bytes());
        let mut c = Cdr::new(&le).unwrap();
        assert_eq!(c.i32("a").unwrap(), 7);
        assert_eq!(c.u32("b").unwrap(), 9);
        assert_eq!(c.string("s").unwrap(), "ab");
        assert_eq!(c.f64("x").unwrap(), 1.5);
        assert!(c.f64("y").is_err());

        let mut be = vec![0, 0, 0, 0];
        be.extend(7i32.to_be_bytes());
        be.extend([0; 4]);
        be.extend(2.5f64.to_be_bytes());
        let mut c = Cdr::new(&be).unwrap();
        assert_eq!(c.i32("a").unwrap(), 7);
        assert_eq!(c.f64("x").unwrap(), 2.5);
    }

    #[test]
    fn cdr_refuses_bad_headers_and_overlong_sequences() {
        assert!(Cdr::new(&[0, 1]).is_err());
        assert!(Cdr::new(&[0, 7, 0, 0]).is_err());
        let mut data = vec![0, 1, 0, 0];
        data.extend(u32::MAX.to_le_bytes());
        let mut c = Cdr::new(&data).unwrap();
        assert!(c.count("name", 4).is_err());
        let mut c = Cdr::new(&data).unwrap();
        assert!(c.string("s").is_err());
    }
}
