//! Walk an MCAP file record by record and keep every record that is whole and checks out,
//! saying what was skipped and why — one chunk at a time, so that the memory a walk takes
//! is one chunk's, whatever the file's size.
//!
//! Why not `mcap`'s own readers: they stop at the first error, so a recording cut short by a
//! crash (no summary, no footer, half a chunk at the end) or with one damaged chunk would
//! give nothing; their errors are `binrw`'s backtraces (`crate::parse`); and a chunk's
//! records are trusted for their lengths (a record inside a small chunk that declares a
//! gigabyte is allocated whole). Here a damaged region is skipped and the walk picks up at
//! the next record that can be verified: a chunk whose CRC matches (the CRC of its
//! decompressed records), the data-end record, or the footer at the very end. Records found
//! by that search are only ever chunks (verified) or the structural records of the file's
//! end, so garbage cannot pass as a channel or as metadata. A chunk reached in sequence
//! (after a whole record) with no CRC (0: "none computed", as the specification allows) is
//! read unverified; one found by the search must carry a CRC that matches.
//!
//! The file is read where the walk is ([`Source`]: positional reads of a file, or a slice),
//! never whole. A chunk is read and decompressed whole (its CRC covers all of it) only if
//! it declares at most [`crate::MAX_CHUNK_READ_BYTES`]; a larger one ends the walk with
//! [`WalkError::TooLarge`] (a decompression bomb — a few kilobytes that declare gigabytes
//! of zeros — or a damaged header), as does a record outside chunks over that size.

use crate::parse;
use mcap::records::op;

/// Why a region of the file was skipped.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SkipReason {
    /// The file ends inside this record (a recording that was not finished: the process
    /// was killed, or the disk filled while its last chunk was written).
    CutShort {
        /// The length the record's header gives \[bytes\].
        declared_bytes: u64,
        /// What is left of the file after the header \[bytes\].
        available_bytes: u64,
    },
    /// A chunk whose CRC does not match its decompressed contents.
    ChunkCrc {
        /// The CRC in the chunk's header.
        saved: u32,
        /// The CRC of what it decompresses to.
        calculated: u32,
    },
    /// A chunk that does not decompress or whose records do not parse.
    BadChunk(String),
    /// A record outside chunks that does not parse.
    BadRecord(String),
    /// Bytes that are no MCAP record: garbage, or a record whose header is damaged (the walk
    /// resumes at the next record it can verify).
    NotARecord,
}

impl std::fmt::Display for SkipReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::CutShort {
                declared_bytes,
                available_bytes,
            } => write!(
                f,
                "the file ends inside a record ({declared_bytes} bytes declared, {available_bytes} left): a recording that was not finished"
            ),
            Self::ChunkCrc { saved, calculated } => write!(
                f,
                "a chunk whose CRC fails (stored {saved:#010x}, computed {calculated:#010x})"
            ),
            Self::BadChunk(e) => write!(f, "a chunk that does not decompress or parse ({e})"),
            Self::BadRecord(e) => write!(f, "a record that does not parse ({e})"),
            Self::NotARecord => write!(
                f,
                "bytes that are no MCAP record (garbage or a damaged record header)"
            ),
        }
    }
}

/// A region of the file that was skipped.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Skipped {
    /// Where it starts \[byte offset in the file\].
    pub offset: u64,
    /// Its length \[bytes\].
    pub length: u64,
    /// Why.
    pub reason: SkipReason,
}

impl std::fmt::Display for Skipped {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "bytes {}..{} ({} bytes): {}",
            self.offset,
            self.offset + self.length,
            self.length,
            self.reason
        )
    }
}

/// Where a walk reads: a file by positional reads, or bytes in memory.
pub trait Source {
    /// Its length \[bytes\].
    fn size(&self) -> u64;
    /// Fill `buf` from byte `pos` (`pos + buf.len()` at most [`Source::size`]).
    fn read_at(&self, pos: u64, buf: &mut [u8]) -> std::io::Result<()>;
}

impl Source for &[u8] {
    fn size(&self) -> u64 {
        <[u8]>::len(self) as u64
    }

    fn read_at(&self, pos: u64, buf: &mut [u8]) -> std::io::Result<()> {
        let at = usize::try_from(pos).map_err(std::io::Error::other)?;
        let s = at
            .checked_add(buf.len())
            .and_then(|end| self.get(at..end))
            .ok_or_else(|| std::io::Error::from(std::io::ErrorKind::UnexpectedEof))?;
        buf.copy_from_slice(s);
        Ok(())
    }
}

/// A regular file, read where the walk is (`pread`), its length taken when it was opened.
pub struct FileSource {
    file: std::fs::File,
    len: u64,
}

impl FileSource {
    /// `file`, whose length is its length now.
    pub fn new(file: std::fs::File) -> std::io::Result<Self> {
        let len = file.metadata()?.len();
        Ok(Self { file, len })
    }
}

impl Source for FileSource {
    fn size(&self) -> u64 {
        self.len
    }

    fn read_at(&self, pos: u64, buf: &mut [u8]) -> std::io::Result<()> {
        std::os::unix::fs::FileExt::read_exact_at(&self.file, buf, pos)
    }
}

/// A record of a verified chunk.
pub(crate) enum InChunk {
    /// A channel: its id and topic.
    Channel(u16, String),
    /// A message: its channel, its log time and where its data is in [`Chunk::data`].
    Message {
        channel_id: u16,
        log_time: u64,
        data: std::ops::Range<usize>,
    },
}

/// A verified (or, in sequence, CRC-less) chunk: its decompressed records and what they hold.
pub(crate) struct Chunk {
    /// The decompressed records.
    pub data: Vec<u8>,
    /// Its channels and messages, in order.
    pub records: Vec<InChunk>,
}

/// What a walk finds, in file order.
pub(crate) enum Item {
    /// A channel outside chunks: its id and topic.
    Channel(u16, String),
    /// A metadata record: its name and map.
    Metadata(String, std::collections::BTreeMap<String, String>),
    /// A message outside chunks: its channel, log time and data.
    Message(u16, u64, Vec<u8>),
    /// A chunk's records.
    Chunk(Chunk),
    /// A region that was skipped.
    Skipped(Skipped),
}

/// What ends a walk early.
#[derive(Debug)]
pub(crate) enum WalkError {
    /// The file could not be read.
    Io(std::io::Error),
    /// A chunk or record larger than this build reads ([`crate::MAX_CHUNK_READ_BYTES`]).
    TooLarge {
        /// Where the record starts \[byte offset\].
        offset: u64,
        /// `"chunk"` or `"record"`.
        what: &'static str,
        /// `declared` is the size of its records once decompressed (else its own length).
        decompressed: bool,
        /// The bytes it declares.
        declared: u64,
    },
}

impl From<std::io::Error> for WalkError {
    fn from(e: std::io::Error) -> Self {
        Self::Io(e)
    }
}

/// A known opcode (private records, ≥ 0x80, are skipped like known ones).
fn known_op(o: u8) -> bool {
    (op::HEADER..=op::DATA_END).contains(&o) || o >= 0x80
}

/// The largest chunk record read: its records at the bound, and a header.
const MAX_CHUNK_RECORD_BYTES: u64 = crate::MAX_CHUNK_READ_BYTES + 4096;

/// The chunk in `body` (a chunk record's body) with its records, if it decompresses to
/// what its header declares, its CRC (if it has one) matches, and its records fit it.
/// `header` is its parsed header, its size already checked against the bound.
fn open_chunk(header: &parse::ChunkHeader, body: &[u8]) -> Result<Chunk, SkipReason> {
    let compressed = &body[header.records.clone()];
    let size = usize::try_from(header.uncompressed_size)
        .map_err(|_| SkipReason::BadChunk("its size does not fit this machine".into()))?;
    let data = match header.compression.as_str() {
        "" => compressed.to_vec(),
        // At most the declared size is decompressed (a larger output is an error).
        "zstd" => zstd::bulk::decompress(compressed, size)
            .map_err(|e| SkipReason::BadChunk(format!("zstd: {e}")))?,
        other => {
            return Err(SkipReason::BadChunk(format!(
                "compression {} is not read by this build (zstd, or none)",
                parse::shown(other)
            )));
        }
    };
    if data.len() != size {
        return Err(SkipReason::BadChunk(format!(
            "it decompresses to {} bytes, its header says {size}",
            data.len()
        )));
    }
    if header.uncompressed_crc != 0 {
        let calculated = crc32fast::hash(&data);
        if calculated != header.uncompressed_crc {
            return Err(SkipReason::ChunkCrc {
                saved: header.uncompressed_crc,
                calculated,
            });
        }
    }
    let mut records = Vec::new();
    let mut at = 0usize;
    while at < data.len() {
        let bad = |what: String| SkipReason::BadChunk(format!("its record at byte {at}: {what}"));
        let head = data
            .get(at..at + 9)
            .ok_or_else(|| bad("cut short".into()))?;
        let o = head[0];
        let mut len = [0u8; 8];
        len.copy_from_slice(&head[1..9]);
        let len = u64::from_le_bytes(len);
        let start = at + 9;
        let end = usize::try_from(len)
            .ok()
            .and_then(|n| start.checked_add(n))
            .filter(|&e| e <= data.len())
            .ok_or_else(|| bad(format!("declares {len} bytes, the chunk holds fewer")))?;
        let rec = &data[start..end];
        match o {
            op::CHANNEL => {
                let (id, topic) = parse::channel(rec).map_err(|e| bad(e.to_string()))?;
                records.push(InChunk::Channel(id, topic));
            }
            op::MESSAGE => {
                let (channel_id, log_time, from) =
                    parse::message(rec).map_err(|e| bad(e.to_string()))?;
                records.push(InChunk::Message {
                    channel_id,
                    log_time,
                    data: start + from..end,
                });
            }
            _ => {}
        }
        at = end;
    }
    Ok(Chunk { data, records })
}

/// Walks a [`Source`] record by record (module docs).
pub(crate) struct Walker<S> {
    src: S,
    len: u64,
    pos: u64,
    /// The file ends with its footer and the closing magic (it was finished).
    pub finished: bool,
}

impl<S: Source> Walker<S> {
    /// A walk of `src` from just after its leading magic (already checked).
    pub fn new(src: S) -> Self {
        let len = src.size();
        Self {
            src,
            len,
            pos: mcap::MAGIC.len() as u64,
            finished: false,
        }
    }

    fn read(&self, pos: u64, n: u64) -> Result<Vec<u8>, WalkError> {
        let n = usize::try_from(n).map_err(std::io::Error::other)?;
        let mut buf = vec![0u8; n];
        self.src.read_at(pos, &mut buf)?;
        Ok(buf)
    }

    /// The opcode and length at `pos` (9 bytes there at least).
    fn header_at(&self, pos: u64) -> Result<(u8, u64), WalkError> {
        let mut h = [0u8; 9];
        self.src.read_at(pos, &mut h)?;
        let mut len = [0u8; 8];
        len.copy_from_slice(&h[1..9]);
        Ok((h[0], u64::from_le_bytes(len)))
    }

    fn magic_at(&self, pos: u64) -> Result<bool, WalkError> {
        let n = mcap::MAGIC.len() as u64;
        if pos.checked_add(n).is_none_or(|e| e > self.len) {
            return Ok(false);
        }
        Ok(self.read(pos, n)? == mcap::MAGIC)
    }

    /// The next item, or none at the end of the file (or after its footer).
    pub fn next(&mut self) -> Result<Option<Item>, WalkError> {
        loop {
            if self.pos >= self.len {
                return Ok(None);
            }
            let pos = self.pos;
            let left = self.len - pos;
            let head = if left >= 9 {
                Some(self.header_at(pos)?)
            } else {
                None
            };
            let Some((o, rlen)) = head.filter(|&(o, rlen)| known_op(o) && rlen <= left - 9) else {
                // A damaged header, a record cut short, or garbage: resume at the next record
                // that can be verified, or give up on the rest of the file.
                let next = self.resume_after(pos)?;
                let reason = match (next, head) {
                    (None, Some((o, declared_bytes))) if known_op(o) => SkipReason::CutShort {
                        declared_bytes,
                        available_bytes: left - 9,
                    },
                    (None, None) => SkipReason::CutShort {
                        declared_bytes: 9,
                        available_bytes: left,
                    },
                    _ => SkipReason::NotARecord,
                };
                let end = next.unwrap_or(self.len);
                self.pos = end;
                return Ok(Some(skipped(pos, end, reason)));
            };
            let body = pos + 9;
            let end = body + rlen;
            match o {
                op::CHUNK => {
                    let too_large = |decompressed, declared| WalkError::TooLarge {
                        offset: pos,
                        what: "chunk",
                        decompressed,
                        declared,
                    };
                    if rlen > MAX_CHUNK_RECORD_BYTES {
                        return Err(too_large(false, rlen));
                    }
                    let bytes = self.read(body, rlen)?;
                    self.pos = end;
                    let header = match parse::chunk_header(&bytes) {
                        Ok(h) => h,
                        Err(e) => {
                            let reason = SkipReason::BadChunk(e.to_string());
                            return Ok(Some(skipped(pos, end, reason)));
                        }
                    };
                    if header.uncompressed_size > crate::MAX_CHUNK_READ_BYTES {
                        return Err(too_large(true, header.uncompressed_size));
                    }
                    return Ok(Some(match open_chunk(&header, &bytes) {
                        Ok(c) => Item::Chunk(c),
                        Err(reason) => skipped(pos, end, reason),
                    }));
                }
                op::FOOTER => {
                    // The end: whatever follows the closing magic is not the recording's.
                    self.pos = self.len;
                    let after = end + mcap::MAGIC.len() as u64;
                    if self.magic_at(end)? {
                        self.finished = true;
                        if after < self.len {
                            return Ok(Some(skipped(after, self.len, SkipReason::NotARecord)));
                        }
                        return Ok(None);
                    }
                    return Ok(Some(skipped(end, self.len, SkipReason::NotARecord)));
                }
                op::CHANNEL | op::METADATA | op::MESSAGE => {
                    if rlen > crate::MAX_CHUNK_READ_BYTES {
                        return Err(WalkError::TooLarge {
                            offset: pos,
                            what: "record",
                            decompressed: false,
                            declared: rlen,
                        });
                    }
                    let bytes = self.read(body, rlen)?;
                    self.pos = end;
                    let bad = |e: parse::ParseError| {
                        skipped(pos, end, SkipReason::BadRecord(e.to_string()))
                    };
                    return Ok(Some(match o {
                        op::CHANNEL => parse::channel(&bytes)
                            .map_or_else(bad, |(id, topic)| Item::Channel(id, topic)),
                        op::METADATA => parse::metadata(&bytes)
                            .map_or_else(bad, |(name, map)| Item::Metadata(name, map)),
                        _ => parse::message(&bytes).map_or_else(bad, |(ch, t, from)| {
                            Item::Message(ch, t, bytes[from..].to_vec())
                        }),
                    }));
                }
                _ => self.pos = end,
            }
        }
    }

    /// Whether the walk can resume at `pos`: a verified chunk (one with a CRC that matches,
    /// within the bound), the data-end record, or the footer with the closing magic right
    /// after it at the end of the file.
    fn resumes_at(&self, pos: u64) -> Result<bool, WalkError> {
        let left = self.len - pos;
        if left < 9 {
            return Ok(false);
        }
        let (o, rlen) = self.header_at(pos)?;
        if rlen > left - 9 {
            return Ok(false);
        }
        Ok(match o {
            op::CHUNK if rlen <= MAX_CHUNK_RECORD_BYTES => {
                let bytes = self.read(pos + 9, rlen)?;
                parse::chunk_header(&bytes).is_ok_and(|h| {
                    h.uncompressed_crc != 0
                        && h.uncompressed_size <= crate::MAX_CHUNK_READ_BYTES
                        && open_chunk(&h, &bytes).is_ok()
                })
            }
            op::DATA_END => rlen == 4,
            op::FOOTER => {
                rlen == 20
                    && pos + 9 + 20 + mcap::MAGIC.len() as u64 == self.len
                    && self.magic_at(pos + 9 + 20)?
            }
            _ => false,
        })
    }

    /// The first position after `from` where the walk can resume, read a window at a time.
    fn resume_after(&self, from: u64) -> Result<Option<u64>, WalkError> {
        const WINDOW: u64 = 1 << 16;
        let mut buf = vec![0u8; WINDOW as usize];
        let mut q = from + 1;
        while q < self.len {
            let n = WINDOW.min(self.len - q);
            let window = &mut buf[..n as usize];
            self.src.read_at(q, window)?;
            for (i, &o) in window.iter().enumerate() {
                if matches!(o, op::CHUNK | op::DATA_END | op::FOOTER)
                    && self.resumes_at(q + i as u64)?
                {
                    return Ok(Some(q + i as u64));
                }
            }
            q += n;
        }
        Ok(None)
    }
}

fn skipped(offset: u64, end: u64, reason: SkipReason) -> Item {
    Item::Skipped(Skipped {
        offset,
        length: end - offset,
        reason,
    })
}
