//! Walk an MCAP file record by record and keep every record that is whole and checks out,
//! saying what was skipped and why.
//!
//! Why not `mcap`'s own readers: they stop at the first error, so a recording cut short by a
//! crash (no summary, no footer, half a chunk at the end) or with one damaged chunk would
//! give nothing. Here a damaged region is skipped and the walk picks up at the next record
//! that can be verified: a chunk whose CRC matches (`ChunkReader` checks the CRC of the
//! decompressed contents), the data-end record, or the footer at the very end. Records found
//! by that search are only ever chunks (verified) or the structural records of the file's
//! end, so garbage cannot pass as a channel or as metadata.

use mcap::records::{Record, op};
use std::collections::BTreeMap;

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
    /// A chunk that carries no CRC (this writer always writes one, so it cannot be checked).
    ChunkWithoutCrc,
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
            Self::ChunkWithoutCrc => write!(f, "a chunk without a CRC"),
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

/// One message as found.
pub(crate) struct RawMessage {
    pub channel_id: u16,
    pub log_time: u64,
    pub data: Vec<u8>,
}

/// What the walk kept.
#[derive(Default)]
pub(crate) struct Walk {
    /// Channel id → topic (from channel records in chunks, outside them, or in the summary).
    pub channels: BTreeMap<u16, String>,
    /// The metadata records, in file order: name → map.
    pub metadata: Vec<(String, BTreeMap<String, String>)>,
    /// The messages of every verified chunk, in file order.
    pub messages: Vec<RawMessage>,
    /// What was skipped, in file order.
    pub skipped: Vec<Skipped>,
    /// The file ends with its footer and the closing magic (it was finished).
    pub finished: bool,
}

/// A known opcode (private records, ≥ 0x80, are skipped like known ones).
fn known_op(o: u8) -> bool {
    (op::HEADER..=op::DATA_END).contains(&o) || o >= 0x80
}

/// The record at `pos`: its opcode and body, if its header fits and its length does.
fn record_at(b: &[u8], pos: usize) -> Option<(u8, &[u8])> {
    let head = b.get(pos..pos.checked_add(9)?)?;
    let len = u64::from_le_bytes(head[1..9].try_into().ok()?);
    let start = pos + 9;
    let end = start.checked_add(usize::try_from(len).ok()?)?;
    Some((head[0], b.get(start..end)?))
}

/// The records of a chunk, if it decompresses, parses and its CRC matches.
fn open_chunk(body: &[u8]) -> Result<Vec<Record<'static>>, SkipReason> {
    let (header, data) = match mcap::read::parse_record(op::CHUNK, body) {
        Ok(Record::Chunk { header, data }) => (header, data),
        Ok(_) => return Err(SkipReason::BadChunk("not a chunk".into())),
        Err(e) => return Err(SkipReason::BadChunk(e.to_string())),
    };
    if header.uncompressed_crc == 0 {
        return Err(SkipReason::ChunkWithoutCrc);
    }
    let reader = mcap::read::ChunkReader::new(header, &data)
        .map_err(|e| SkipReason::BadChunk(e.to_string()))?;
    let mut out = Vec::new();
    for r in reader {
        match r {
            Ok(r) => out.push(r.into_owned()),
            Err(mcap::McapError::BadChunkCrc { saved, calculated }) => {
                return Err(SkipReason::ChunkCrc { saved, calculated });
            }
            Err(e) => return Err(SkipReason::BadChunk(e.to_string())),
        }
    }
    Ok(out)
}

impl Walk {
    fn keep(&mut self, r: Record<'_>) {
        match r {
            Record::Channel(c) => {
                self.channels.entry(c.id).or_insert(c.topic);
            }
            Record::Message { header, data } => self.messages.push(RawMessage {
                channel_id: header.channel_id,
                log_time: header.log_time,
                data: data.into_owned(),
            }),
            Record::Metadata(m) => self.metadata.push((m.name, m.metadata)),
            _ => {}
        }
    }

    fn skip(&mut self, offset: usize, end: usize, reason: SkipReason) {
        self.skipped.push(Skipped {
            offset: offset as u64,
            length: (end - offset) as u64,
            reason,
        });
    }
}

/// Whether the walk can resume at `pos`: a verified chunk, the data-end record, or the
/// footer with the closing magic right after it at the end of the file.
fn resumes_at(b: &[u8], pos: usize) -> bool {
    match record_at(b, pos) {
        Some((op::CHUNK, body)) => open_chunk(body).is_ok(),
        Some((op::DATA_END, body)) => body.len() == 4,
        Some((op::FOOTER, body)) => {
            body.len() == 20 && b.len() == pos + 9 + 20 + 8 && b.ends_with(mcap::MAGIC)
        }
        _ => false,
    }
}

/// Walk `b` (the whole file, its leading magic already checked).
pub(crate) fn walk(b: &[u8]) -> Walk {
    let mut w = Walk::default();
    let mut pos = mcap::MAGIC.len();
    while pos < b.len() {
        let Some((o, body)) = record_at(b, pos).filter(|(o, _)| known_op(*o)) else {
            // A damaged header, a record cut short, or garbage: resume at the next record
            // that can be verified, or give up on the rest of the file.
            let next = (pos + 1..b.len()).find(|&q| resumes_at(b, q));
            let reason = match (next, b.get(pos..pos + 9)) {
                (None, Some(head)) if known_op(head[0]) => SkipReason::CutShort {
                    declared_bytes: u64::from_le_bytes(head[1..9].try_into().unwrap_or_default()),
                    available_bytes: (b.len() - pos - 9) as u64,
                },
                (None, None) => SkipReason::CutShort {
                    declared_bytes: 9,
                    available_bytes: (b.len() - pos) as u64,
                },
                _ => SkipReason::NotARecord,
            };
            let end = next.unwrap_or(b.len());
            w.skip(pos, end, reason);
            pos = end;
            continue;
        };
        let end = pos + 9 + body.len();
        match o {
            op::CHUNK => match open_chunk(body) {
                Ok(records) => records.into_iter().for_each(|r| w.keep(r)),
                Err(reason) => w.skip(pos, end, reason),
            },
            op::FOOTER => {
                let after = end + mcap::MAGIC.len();
                if b[end..].starts_with(mcap::MAGIC) {
                    w.finished = true;
                    if after < b.len() {
                        w.skip(after, b.len(), SkipReason::NotARecord);
                    }
                } else {
                    w.skip(end, b.len(), SkipReason::NotARecord);
                }
                return w;
            }
            op::CHANNEL | op::METADATA | op::MESSAGE => match mcap::read::parse_record(o, body) {
                Ok(r) => w.keep(r),
                Err(e) => w.skip(pos, end, SkipReason::BadRecord(e.to_string())),
            },
            _ => {}
        }
        pos = end;
    }
    w
}
