//! Frames: encoding a message, and the byte-at-a-time [`Decoder`].

use crate::cobs;
use crate::crc::crc16;
use core::marker::PhantomData;

/// The protocol version in every frame (2: the `Chip` frame carries the whole tick, its
/// overruns and missed ticks, and the frames the chip dropped; 5: `SetProfile`, and `Gains`
/// carries the acceleration, braking and turn duty).
pub const VERSION: u8 = 5;
/// The longest frame before COBS: version, seq, kind, the longest body (33 bytes), CRC.
pub const MAX_PAYLOAD: usize = 40;
/// The longest frame on the wire: COBS adds one byte, then the `0x00` delimiter.
pub const MAX_FRAME: usize = MAX_PAYLOAD + 2;

/// Why a frame was dropped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FrameError {
    /// Not a COBS frame.
    Cobs,
    /// Longer than [`MAX_FRAME`] before its delimiter.
    Overflow,
    /// Shorter than a header and a CRC.
    Short,
    /// The CRC does not match.
    Crc,
    /// Another protocol version.
    Version,
    /// No message has this kind.
    UnknownKind,
    /// The body is shorter or longer than its kind's.
    Length,
    /// A field holds a value its type does not have.
    BadField,
}

/// A message type that travels in frames.
pub trait Wire: Sized {
    /// Its kind byte.
    fn kind(&self) -> u8;
    /// Writes its fields.
    fn write_body(&self, w: &mut Writer<'_>);
    /// Reads a message of `kind` from its body.
    ///
    /// # Errors
    ///
    /// [`FrameError`] if the body is not one.
    fn read(kind: u8, r: &mut Reader<'_>) -> Result<Self, FrameError>;
}

/// Writes little-endian fields into a buffer (large enough by construction: every body is
/// at most 33 bytes).
pub struct Writer<'a> {
    buf: &'a mut [u8],
    n: usize,
}

impl Writer<'_> {
    /// One byte.
    pub fn u8(&mut self, v: u8) {
        if let Some(b) = self.buf.get_mut(self.n) {
            *b = v;
        }
        self.n += 1;
    }
    /// A bool as 0 or 1.
    pub fn bool(&mut self, v: bool) {
        self.u8(v as u8);
    }
    /// Two bytes, little-endian.
    pub fn u16(&mut self, v: u16) {
        self.bytes(&v.to_le_bytes());
    }
    /// Two bytes, little-endian.
    pub fn i16(&mut self, v: i16) {
        self.bytes(&v.to_le_bytes());
    }
    /// Four bytes, little-endian.
    pub fn u32(&mut self, v: u32) {
        self.bytes(&v.to_le_bytes());
    }
    /// Raw bytes.
    pub fn bytes(&mut self, v: &[u8]) {
        for &b in v {
            self.u8(b);
        }
    }
}

/// Reads little-endian fields from a body.
pub struct Reader<'a> {
    buf: &'a [u8],
    n: usize,
}

impl Reader<'_> {
    /// One byte.
    ///
    /// # Errors
    ///
    /// [`FrameError::Length`] past the end.
    pub fn u8(&mut self) -> Result<u8, FrameError> {
        let b = *self.buf.get(self.n).ok_or(FrameError::Length)?;
        self.n += 1;
        Ok(b)
    }
    /// A bool: 0 or 1, anything else is [`FrameError::BadField`].
    ///
    /// # Errors
    ///
    /// As [`Reader::u8`], or a byte other than 0 and 1.
    pub fn bool(&mut self) -> Result<bool, FrameError> {
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            _ => Err(FrameError::BadField),
        }
    }
    /// Two bytes, little-endian.
    ///
    /// # Errors
    ///
    /// As [`Reader::u8`].
    pub fn u16(&mut self) -> Result<u16, FrameError> {
        Ok(u16::from_le_bytes([self.u8()?, self.u8()?]))
    }
    /// Two bytes, little-endian.
    ///
    /// # Errors
    ///
    /// As [`Reader::u8`].
    pub fn i16(&mut self) -> Result<i16, FrameError> {
        Ok(self.u16()? as i16)
    }
    /// Four bytes, little-endian.
    ///
    /// # Errors
    ///
    /// As [`Reader::u8`].
    pub fn u32(&mut self) -> Result<u32, FrameError> {
        Ok(u32::from_le_bytes([
            self.u8()?,
            self.u8()?,
            self.u8()?,
            self.u8()?,
        ]))
    }
    /// Fills `out`.
    ///
    /// # Errors
    ///
    /// As [`Reader::u8`].
    pub fn fill(&mut self, out: &mut [u8]) -> Result<(), FrameError> {
        for b in out {
            *b = self.u8()?;
        }
        Ok(())
    }
}

/// Encodes `msg` with sequence number `seq` into `out`: the whole frame, delimiter included.
/// Returns its length.
pub fn encode<M: Wire>(msg: &M, seq: u8, out: &mut [u8; MAX_FRAME]) -> usize {
    let mut raw = [0u8; MAX_PAYLOAD];
    raw[0] = VERSION;
    raw[1] = seq;
    raw[2] = msg.kind();
    let mut w = Writer {
        buf: &mut raw[3..MAX_PAYLOAD - 2],
        n: 0,
    };
    msg.write_body(&mut w);
    let n = 3 + w.n.min(MAX_PAYLOAD - 5);
    let crc = crc16(&raw[..n]);
    raw[n..n + 2].copy_from_slice(&crc.to_be_bytes());
    // MAX_FRAME leaves room for COBS's one byte of overhead and the delimiter.
    let len = cobs::encode(&raw[..n + 2], &mut out[..MAX_FRAME - 1]).unwrap_or(0);
    out[len] = 0;
    len + 1
}

/// A decoded frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Packet<M> {
    /// Its sequence number.
    pub seq: u8,
    /// Its message.
    pub msg: M,
}

/// What a [`Decoder`] has seen.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Stats {
    /// Frames decoded.
    pub ok: u32,
    /// Dropped: not COBS.
    pub cobs: u32,
    /// Dropped: too long.
    pub overflow: u32,
    /// Dropped: too short.
    pub short: u32,
    /// Dropped: CRC mismatch.
    pub crc: u32,
    /// Dropped: other protocol version.
    pub version: u32,
    /// Dropped: unknown kind.
    pub kind: u32,
    /// Dropped: wrong body length.
    pub length: u32,
    /// Dropped: a field out of range.
    pub field: u32,
    /// Frames missing between good ones, by their sequence numbers.
    pub seq_gaps: u32,
}

impl Stats {
    /// All frames dropped.
    pub fn dropped(&self) -> u32 {
        self.cobs
            + self.overflow
            + self.short
            + self.crc
            + self.version
            + self.kind
            + self.length
            + self.field
    }

    fn count(&mut self, e: FrameError) {
        let c = match e {
            FrameError::Cobs => &mut self.cobs,
            FrameError::Overflow => &mut self.overflow,
            FrameError::Short => &mut self.short,
            FrameError::Crc => &mut self.crc,
            FrameError::Version => &mut self.version,
            FrameError::UnknownKind => &mut self.kind,
            FrameError::Length => &mut self.length,
            FrameError::BadField => &mut self.field,
        };
        *c = c.saturating_add(1);
    }
}

/// Takes the byte stream one byte at a time and gives back the messages of good frames.
pub struct Decoder<M> {
    buf: [u8; MAX_FRAME],
    len: usize,
    overflow: bool,
    last_seq: Option<u8>,
    stats: Stats,
    _msg: PhantomData<M>,
}

impl<M: Wire> Default for Decoder<M> {
    fn default() -> Self {
        Decoder::new()
    }
}

impl<M: Wire> Decoder<M> {
    /// A decoder waiting for the first delimiter-ended frame.
    pub const fn new() -> Decoder<M> {
        Decoder {
            buf: [0; MAX_FRAME],
            len: 0,
            overflow: false,
            last_seq: None,
            stats: Stats {
                ok: 0,
                cobs: 0,
                overflow: 0,
                short: 0,
                crc: 0,
                version: 0,
                kind: 0,
                length: 0,
                field: 0,
                seq_gaps: 0,
            },
            _msg: PhantomData,
        }
    }

    /// What it has seen so far.
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// One byte in; a message out when the byte ended a good frame. A bad frame is counted
    /// in [`Decoder::stats`] and dropped; the next one is read from its first byte on.
    pub fn push(&mut self, byte: u8) -> Option<Packet<M>> {
        if byte != 0 {
            if self.len < self.buf.len() {
                self.buf[self.len] = byte;
                self.len += 1;
            } else {
                self.overflow = true;
            }
            return None;
        }
        let (len, overflow) = (self.len, self.overflow);
        self.len = 0;
        self.overflow = false;
        if len == 0 && !overflow {
            return None; // Two delimiters in a row: an empty frame, as after a line reset.
        }
        let result = if overflow {
            Err(FrameError::Overflow)
        } else {
            Self::parse(&self.buf[..len])
        };
        match result {
            Ok(p) => {
                self.stats.ok = self.stats.ok.saturating_add(1);
                if let Some(last) = self.last_seq {
                    let gap = p.seq.wrapping_sub(last).wrapping_sub(1);
                    self.stats.seq_gaps = self.stats.seq_gaps.saturating_add(gap as u32);
                }
                self.last_seq = Some(p.seq);
                Some(p)
            }
            Err(e) => {
                self.stats.count(e);
                None
            }
        }
    }

    fn parse(frame: &[u8]) -> Result<Packet<M>, FrameError> {
        let mut raw = [0u8; MAX_FRAME];
        let n = cobs::decode(frame, &mut raw).map_err(|_| FrameError::Cobs)?;
        if n < 5 {
            return Err(FrameError::Short);
        }
        let (data, crc) = raw[..n].split_at(n - 2);
        if crc16(data) != u16::from_be_bytes([crc[0], crc[1]]) {
            return Err(FrameError::Crc);
        }
        if data[0] != VERSION {
            return Err(FrameError::Version);
        }
        let mut r = Reader {
            buf: &data[3..],
            n: 0,
        };
        let msg = M::read(data[2], &mut r)?;
        if r.n != r.buf.len() {
            return Err(FrameError::Length);
        }
        Ok(Packet { seq: data[1], msg })
    }
}
