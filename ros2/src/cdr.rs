//! ROS 2's CDR encoding (XCDR1, `PLAIN_CDR`, little endian), for the few
//! message types quadleg writes.
//!
//! - A 4-byte encapsulation header, `00 01 00 00` (CDR_LE, no options).
//! - A value of size n (1, 2, 4 or 8 bytes) starts at a multiple of n, counted
//!   from the first byte *after* the header; 8-byte values align to 8 (XCDR1).
//! - `string`: a u32 length that counts the terminating NUL, the bytes, the NUL.
//! - `T[]`: a u32 count, then the elements; `T[N]`: the elements only.
//! - A nested message is its fields inline, with no padding of its own.
//!
//! `tests/python/test_mcap.py` checks these bytes against rosbags' own
//! serializer for the stock ROS 2 types.

/// The encapsulation header: CDR, little endian.
pub const HEADER: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

/// A CDR message being written into a reusable buffer.
pub struct Cdr<'a> {
    buf: &'a mut Vec<u8>,
}

impl<'a> Cdr<'a> {
    /// Starts a message in `buf`, which is cleared first (its capacity is kept).
    pub fn new(buf: &'a mut Vec<u8>) -> Self {
        buf.clear();
        buf.extend_from_slice(&HEADER);
        Self { buf }
    }

    fn align(&mut self, n: usize) {
        let body = self.buf.len() - HEADER.len();
        let pad = (n - body % n) % n;
        self.buf.resize(self.buf.len() + pad, 0);
    }

    pub fn u8(&mut self, v: u8) {
        self.buf.push(v);
    }

    pub fn u32(&mut self, v: u32) {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    pub fn i32(&mut self, v: i32) {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    pub fn u64(&mut self, v: u64) {
        self.align(8);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    pub fn f64(&mut self, v: f64) {
        self.align(8);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    /// A `string`. Its length must fit a u32, as every string quadleg writes does
    /// (names, frame ids, the URDF).
    pub fn string(&mut self, s: &str) {
        let len = u32::try_from(s.len() + 1).expect("a CDR string longer than 4 GiB");
        self.u32(len);
        self.buf.extend_from_slice(s.as_bytes());
        self.buf.push(0);
    }

    /// A sequence count (`T[]`).
    pub fn count(&mut self, n: usize) {
        self.u32(u32::try_from(n).expect("a CDR sequence longer than u32::MAX"));
    }

    /// `float64[]`.
    pub fn f64_seq(&mut self, v: &[f64]) {
        self.count(v.len());
        self.f64_array(v);
    }

    /// `float64[N]`: no count.
    pub fn f64_array(&mut self, v: &[f64]) {
        for &x in v {
            self.f64(x);
        }
    }

    /// `string[]`.
    pub fn string_seq(&mut self, v: &[&str]) {
        self.count(v.len());
        for s in v {
            self.string(s);
        }
    }

    /// `std_msgs/Header`: `builtin_interfaces/Time stamp` (int32 sec, uint32
    /// nanosec) and `string frame_id`.
    pub fn header(&mut self, stamp_ns: u64, frame_id: &str) {
        let (sec, nanosec) = stamp(stamp_ns);
        self.i32(sec);
        self.u32(nanosec);
        self.string(frame_id);
    }
}

/// A time in nanoseconds as `builtin_interfaces/Time` (sec, nanosec). Seconds
/// past `i32::MAX` (the year 2038) saturate.
pub fn stamp(ns: u64) -> (i32, u32) {
    let sec = i32::try_from(ns / 1_000_000_000).unwrap_or(i32::MAX);
    (sec, (ns % 1_000_000_000) as u32)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 164-byte JointState of the research notes, byte for byte as rosbags
    /// and the `cdr` crate write it.
    #[test]
    fn joint_state_bytes() {
        let mut buf = Vec::new();
        let mut c = Cdr::new(&mut buf);
        c.header(1_700_000_000_000_000_000, "");
        c.string_seq(&["hip_roll", "hip_pitch", "knee"]);
        c.f64_seq(&[0.0, -3.4, 0.84]);
        c.f64_seq(&[0.0; 3]);
        c.f64_seq(&[1.0, 2.0, 3.0]);
        assert_eq!(buf.len(), 164);
        assert_eq!(
            &buf[..16],
            &[0, 1, 0, 0, 0, 0xf1, 0x53, 0x65, 0, 0, 0, 0, 1, 0, 0, 0]
        );
        // The first position is at body offset 72: 8-aligned after the header.
        assert_eq!(&buf[76..84], &0.0f64.to_le_bytes());
        assert_eq!(&buf[84..92], &(-3.4f64).to_le_bytes());
        assert_eq!(&buf[156..164], &3.0f64.to_le_bytes());
    }

    #[test]
    fn reuses_the_buffer() {
        let mut buf = vec![9; 100];
        Cdr::new(&mut buf).u8(7);
        assert_eq!(buf, [0, 1, 0, 0, 7]);
    }

    #[test]
    fn stamps() {
        assert_eq!(stamp(1_500_000_000), (1, 500_000_000));
        assert_eq!(stamp(u64::MAX), (i32::MAX, 709_551_615));
    }
}
