//! ROS 2's CDR encoding of messages: XCDR1, little-endian, as rmw's Fast DDS and Cyclone DDS
//! write it into a bag. A message is the 4-byte encapsulation header `00 01 00 00` (CDR_LE)
//! and then its fields in order, each primitive aligned to its own size counted from the
//! first byte after the header; a string is a `u32` length that counts its closing NUL, the
//! bytes and the NUL; a sequence is a `u32` count and its elements.

/// The encapsulation header of a little-endian CDR message.
pub const CDR_LE: [u8; 4] = [0, 1, 0, 0];

/// Builds one CDR message.
#[derive(Debug)]
pub struct CdrWriter {
    buf: Vec<u8>,
}

impl Default for CdrWriter {
    fn default() -> Self {
        Self::new()
    }
}

impl CdrWriter {
    /// An empty message: the encapsulation header alone.
    pub fn new() -> Self {
        CdrWriter {
            buf: CDR_LE.to_vec(),
        }
    }

    fn align(&mut self, n: usize) {
        while !(self.buf.len() - 4).is_multiple_of(n) {
            self.buf.push(0);
        }
    }

    /// A `uint8` (or `byte`, `char`).
    pub fn u8(&mut self, v: u8) {
        self.buf.push(v);
    }

    /// A `bool`.
    pub fn bool(&mut self, v: bool) {
        self.buf.push(v as u8);
    }

    /// An `int16`.
    pub fn i16(&mut self, v: i16) {
        self.align(2);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    /// An `int32`.
    pub fn i32(&mut self, v: i32) {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    /// A `uint32` (also a sequence's or a string's length).
    pub fn u32(&mut self, v: u32) {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    /// A `float32`.
    pub fn f32(&mut self, v: f32) {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    /// A `float64`.
    pub fn f64(&mut self, v: f64) {
        self.align(8);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    /// A `string`: length with its NUL, bytes, NUL.
    pub fn string(&mut self, s: &str) {
        self.u32(s.len() as u32 + 1);
        self.buf.extend_from_slice(s.as_bytes());
        self.buf.push(0);
    }

    /// A `uint8[]`: count, bytes.
    pub fn bytes(&mut self, b: &[u8]) {
        self.u32(b.len() as u32);
        self.buf.extend_from_slice(b);
    }

    /// The message's bytes, header included.
    pub fn finish(self) -> Vec<u8> {
        self.buf
    }
}

/// Reads one CDR message; every read names what ran short in its error.
#[derive(Debug)]
pub struct CdrReader<'a> {
    buf: &'a [u8],
    pos: usize,
}

impl<'a> CdrReader<'a> {
    /// Starts after the encapsulation header, which must be little-endian CDR.
    pub fn new(buf: &'a [u8]) -> Result<Self, String> {
        if buf.len() < 4 {
            return Err(format!(
                "is {} bytes, shorter than CDR's 4-byte header",
                buf.len()
            ));
        }
        if buf[..2] != CDR_LE[..2] {
            return Err(format!(
                "is not little-endian CDR (encapsulation {:02x} {:02x}; wivi reads 00 01)",
                buf[0], buf[1]
            ));
        }
        Ok(CdrReader { buf, pos: 4 })
    }

    fn take(&mut self, align: usize, n: usize, what: &str) -> Result<&'a [u8], String> {
        let mut at = self.pos;
        while !(at - 4).is_multiple_of(align) {
            at += 1;
        }
        let end = at.checked_add(n).filter(|&e| e <= self.buf.len());
        let Some(end) = end else {
            return Err(format!(
                "ends early: {what} needs {n} bytes at byte {at} of {}",
                self.buf.len()
            ));
        };
        self.pos = end;
        Ok(&self.buf[at..end])
    }

    /// A `uint8`.
    pub fn u8(&mut self, what: &str) -> Result<u8, String> {
        Ok(self.take(1, 1, what)?[0])
    }

    /// An `int16`.
    pub fn i16(&mut self, what: &str) -> Result<i16, String> {
        Ok(i16::from_le_bytes(
            self.take(2, 2, what)?.try_into().unwrap(),
        ))
    }

    /// An `int32`.
    pub fn i32(&mut self, what: &str) -> Result<i32, String> {
        Ok(i32::from_le_bytes(
            self.take(4, 4, what)?.try_into().unwrap(),
        ))
    }

    /// A `uint32`.
    pub fn u32(&mut self, what: &str) -> Result<u32, String> {
        Ok(u32::from_le_bytes(
            self.take(4, 4, what)?.try_into().unwrap(),
        ))
    }

    /// A `float64`.
    pub fn f64(&mut self, what: &str) -> Result<f64, String> {
        Ok(f64::from_le_bytes(
            self.take(8, 8, what)?.try_into().unwrap(),
        ))
    }

    /// A `string` (its closing NUL dropped).
    pub fn string(&mut self, what: &str) -> Result<String, String> {
        let n = self.u32(what)? as usize;
        let b = self.take(1, n, what)?;
        let b = b.strip_suffix(&[0]).unwrap_or(b);
        String::from_utf8(b.to_vec()).map_err(|_| format!("{what} is not UTF-8"))
    }

    /// A `uint8[]`, borrowed.
    pub fn bytes(&mut self, what: &str) -> Result<&'a [u8], String> {
        let n = self.u32(what)? as usize;
        self.take(1, n, what)
    }

    /// A sequence's element count, checked against the bytes left (each element at least
    /// `min_elem` bytes), so a damaged count is refused before anything is allocated.
    pub fn count(&mut self, min_elem: usize, what: &str) -> Result<usize, String> {
        let n = self.u32(what)? as usize;
        let left = self.buf.len() - self.pos;
        if n.saturating_mul(min_elem) > left {
            return Err(format!(
                "ends early: {what} counts {n} elements where {left} bytes are left"
            ));
        }
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn alignment_counts_from_after_the_header() {
        let mut w = CdrWriter::new();
        w.u8(7);
        w.f64(1.5);
        w.string("ab");
        w.i16(-3);
        let b = w.finish();
        // u8 at 0, 7 pad bytes, f64 at 8..16, len 3 at 16..20, "ab\0" 20..23, pad, i16 at 24.
        assert_eq!(&b[..5], &[0, 1, 0, 0, 7]);
        assert_eq!(&b[12..20], &1.5f64.to_le_bytes());
        assert_eq!(&b[20..24], &3u32.to_le_bytes());
        assert_eq!(&b[24..27], b"ab\0");
        assert_eq!(&b[28..30], &(-3i16).to_le_bytes());
        let mut r = CdrReader::new(&b).unwrap();
        assert_eq!(r.u8("a").unwrap(), 7);
        assert_eq!(r.f64("b").unwrap(), 1.5);
        assert_eq!(r.string("c").unwrap(), "ab");
        assert_eq!(r.i16("d").unwrap(), -3);
        assert!(r.i16("e").unwrap_err().contains("ends early: e"));
    }

    #[test]
    fn a_damaged_sequence_count_is_refused() {
        let mut w = CdrWriter::new();
        w.u32(1 << 30);
        let b = w.finish();
        let err = CdrReader::new(&b)
            .unwrap()
            .count(2, "rssi_dbm")
            .unwrap_err();
        assert!(err.contains("rssi_dbm counts 1073741824"), "{err}");
    }
}
