//! The few MCAP records a recording is read from, parsed here with typed errors of one
//! bounded line.
//!
//! Why not `mcap`'s parser: its error is `binrw`'s, whose text is a multi-line backtrace
//! with terminal colour codes and the build machine's source paths — not a message for a
//! user whose file is damaged. And only these records are needed: a chunk's header, a
//! channel's id and topic, a metadata map, a message's header. Field order and types as
//! in the MCAP specification (little-endian; a string is a `u32` byte length and UTF-8; a
//! map is a `u32` byte length and key-value pairs).

use std::collections::BTreeMap;
use std::ops::Range;

/// A record whose fields do not fit it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct ParseError {
    /// The field (the specification's name).
    pub field: &'static str,
    /// What is wrong with it.
    pub why: Why,
}

/// What is wrong with a field.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Why {
    /// It runs past the end of its record (or of its map).
    Cut,
    /// A string that is not UTF-8.
    NotUtf8,
    /// A key of a map given twice (shown escaped and cut).
    Twice(String),
}

impl std::fmt::Display for ParseError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.why {
            Why::Cut => write!(f, "its `{}` field runs past the record's end", self.field),
            Why::NotUtf8 => write!(f, "its `{}` field is not UTF-8", self.field),
            Why::Twice(k) => write!(f, "its `{}` holds the key {k} twice", self.field),
        }
    }
}

/// A string from the file as it may be shown: escaped (control, bidi and invisible
/// characters as `\u{…}`) and cut to 40 characters.
pub(crate) fn shown(s: &str) -> String {
    const KEPT: usize = 40;
    let n = s.chars().count();
    let head: String = s.chars().take(KEPT).collect();
    if n > KEPT {
        format!("{:?}… ({n} characters)", head)
    } else {
        format!("{head:?}")
    }
}

/// Reads fields off the front of a record's body.
struct Fields<'a> {
    b: &'a [u8],
    at: usize,
}

impl<'a> Fields<'a> {
    fn new(b: &'a [u8]) -> Self {
        Self { b, at: 0 }
    }

    fn take(&mut self, n: usize, field: &'static str) -> Result<&'a [u8], ParseError> {
        let end = self
            .at
            .checked_add(n)
            .filter(|&e| e <= self.b.len())
            .ok_or(ParseError {
                field,
                why: Why::Cut,
            })?;
        let s = &self.b[self.at..end];
        self.at = end;
        Ok(s)
    }

    fn array<const N: usize>(&mut self, field: &'static str) -> Result<[u8; N], ParseError> {
        let s = self.take(N, field)?;
        let mut a = [0u8; N];
        a.copy_from_slice(s);
        Ok(a)
    }

    fn u16(&mut self, field: &'static str) -> Result<u16, ParseError> {
        self.array(field).map(u16::from_le_bytes)
    }

    fn u32(&mut self, field: &'static str) -> Result<u32, ParseError> {
        self.array(field).map(u32::from_le_bytes)
    }

    fn u64(&mut self, field: &'static str) -> Result<u64, ParseError> {
        self.array(field).map(u64::from_le_bytes)
    }

    fn len(&mut self, field: &'static str) -> Result<usize, ParseError> {
        // A length that does not fit the address space cannot fit the record either.
        usize::try_from(self.u32(field)?).map_err(|_| ParseError {
            field,
            why: Why::Cut,
        })
    }

    fn string(&mut self, field: &'static str) -> Result<String, ParseError> {
        let n = self.len(field)?;
        let s = self.take(n, field)?;
        String::from_utf8(s.to_vec()).map_err(|_| ParseError {
            field,
            why: Why::NotUtf8,
        })
    }

    /// A `Map<string, string>`; a key given twice is refused (the last would win unseen).
    fn map(&mut self, field: &'static str) -> Result<BTreeMap<String, String>, ParseError> {
        let n = self.len(field)?;
        let mut inner = Fields::new(self.take(n, field)?);
        let mut m = BTreeMap::new();
        while inner.at < inner.b.len() {
            let k = inner.string(field)?;
            let v = inner.string(field)?;
            if m.contains_key(&k) {
                return Err(ParseError {
                    field,
                    why: Why::Twice(shown(&k)),
                });
            }
            m.insert(k, v);
        }
        Ok(m)
    }
}

/// A Channel record: its id and topic.
pub(crate) fn channel(b: &[u8]) -> Result<(u16, String), ParseError> {
    let mut f = Fields::new(b);
    let id = f.u16("id")?;
    let _schema_id = f.u16("schema_id")?;
    let topic = f.string("topic")?;
    Ok((id, topic))
}

/// A Metadata record: its name and map.
pub(crate) fn metadata(b: &[u8]) -> Result<(String, BTreeMap<String, String>), ParseError> {
    let mut f = Fields::new(b);
    let name = f.string("name")?;
    let map = f.map("metadata")?;
    Ok((name, map))
}

/// A Message record's header: its channel, its log time and where its data starts.
pub(crate) fn message(b: &[u8]) -> Result<(u16, u64, usize), ParseError> {
    let mut f = Fields::new(b);
    let channel = f.u16("channel_id")?;
    let _sequence = f.u32("sequence")?;
    let log_time = f.u64("log_time")?;
    let _publish_time = f.u64("publish_time")?;
    Ok((channel, log_time, f.at))
}

/// A Chunk record's header.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct ChunkHeader {
    /// The size of its records once decompressed \[bytes\].
    pub uncompressed_size: u64,
    /// The CRC-32 of its decompressed records (0: none computed).
    pub uncompressed_crc: u32,
    /// `""` (none), `"zstd"`, `"lz4"`.
    pub compression: String,
    /// Where its compressed records are in the record's body.
    pub records: Range<usize>,
}

/// A Chunk record's header, from the record's body.
pub(crate) fn chunk_header(b: &[u8]) -> Result<ChunkHeader, ParseError> {
    let mut f = Fields::new(b);
    let _start = f.u64("message_start_time")?;
    let _end = f.u64("message_end_time")?;
    let uncompressed_size = f.u64("uncompressed_size")?;
    let uncompressed_crc = f.u32("uncompressed_crc")?;
    let compression = f.string("compression")?;
    let compressed_size = f.u64("compressed_size")?;
    let n = usize::try_from(compressed_size).map_err(|_| ParseError {
        field: "records",
        why: Why::Cut,
    })?;
    let start = f.at;
    f.take(n, "records")?;
    Ok(ChunkHeader {
        uncompressed_size,
        uncompressed_crc,
        compression,
        records: start..start + n,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn string(s: &[u8]) -> Vec<u8> {
        let mut v = (s.len() as u32).to_le_bytes().to_vec();
        v.extend_from_slice(s);
        v
    }

    #[test]
    fn records_parse_as_the_specification_lays_them_out() {
        let mut ch = vec![7, 0, 1, 0];
        ch.extend(string(b"/sdu/inputs"));
        ch.extend(string(b"json"));
        ch.extend(0u32.to_le_bytes());
        assert_eq!(channel(&ch), Ok((7, "/sdu/inputs".into())));
        let mut pairs = string(b"k");
        pairs.extend(string(b"v"));
        let mut md = string(b"sdu");
        md.extend((pairs.len() as u32).to_le_bytes());
        md.extend(&pairs);
        let (name, map) = metadata(&md).expect("metadata");
        assert_eq!(
            (name.as_str(), map.get("k").map(String::as_str)),
            ("sdu", Some("v"))
        );
        let mut msg = vec![3, 0];
        msg.extend(9u32.to_le_bytes());
        msg.extend(42u64.to_le_bytes());
        msg.extend(43u64.to_le_bytes());
        msg.extend(b"{}");
        assert_eq!(message(&msg), Ok((3, 42, 22)));
        let mut chunk = Vec::new();
        for v in [1u64, 2, 5] {
            chunk.extend(v.to_le_bytes());
        }
        chunk.extend(0xdead_beefu32.to_le_bytes());
        chunk.extend(string(b"zstd"));
        chunk.extend(3u64.to_le_bytes());
        chunk.extend(b"abc");
        let h = chunk_header(&chunk).expect("chunk");
        assert_eq!(
            h,
            ChunkHeader {
                uncompressed_size: 5,
                uncompressed_crc: 0xdead_beef,
                compression: "zstd".into(),
                records: 44..47,
            }
        );
    }

    #[test]
    fn a_damaged_record_is_one_line_naming_its_field() {
        // A string length past the record's end, cut fields, a string that is not UTF-8,
        // a key twice: each a line naming the field, no backtrace, no colour.
        let mut ch = vec![7, 0, 1, 0];
        ch.extend(0xffff_fff0u32.to_le_bytes());
        let e = channel(&ch).expect_err("cut");
        assert_eq!(
            e.to_string(),
            "its `topic` field runs past the record's end"
        );
        assert_eq!(
            message(&[1, 2, 3]).expect_err("cut").to_string(),
            "its `sequence` field runs past the record's end"
        );
        let mut md = string(b"\xff\xfe");
        md.extend(0u32.to_le_bytes());
        assert_eq!(
            metadata(&md).expect_err("utf-8").to_string(),
            "its `name` field is not UTF-8"
        );
        let mut pairs = string(b"k\x1b]0;x\x07");
        pairs.extend(string(b"1"));
        pairs.extend(pairs.clone());
        let mut md = string(b"sdu");
        md.extend((pairs.len() as u32).to_le_bytes());
        md.extend(&pairs);
        let e = metadata(&md).expect_err("twice").to_string();
        assert_eq!(
            e,
            r#"its `metadata` holds the key "k\u{1b}]0;x\u{7}" twice"#
        );
        let mut chunk = vec![0u8; 28];
        chunk.extend(string(b""));
        chunk.extend(u64::MAX.to_le_bytes());
        assert_eq!(
            chunk_header(&chunk).expect_err("cut").to_string(),
            "its `records` field runs past the record's end"
        );
        for e in [
            channel(&[]).expect_err("empty"),
            chunk_header(&[0; 10]).expect_err("cut"),
        ] {
            let t = e.to_string();
            assert!(
                !t.contains('\n') && !t.contains('\x1b') && t.len() < 80,
                "{t}"
            );
        }
    }

    #[test]
    fn strings_from_the_file_are_shown_escaped_and_cut() {
        assert_eq!(shown("zstd"), "\"zstd\"");
        assert_eq!(shown("a\u{202e}b"), "\"a\\u{202e}b\"");
        let long = "x".repeat(100);
        assert_eq!(
            shown(&long),
            format!("\"{}\"… (100 characters)", "x".repeat(40))
        );
    }
}
