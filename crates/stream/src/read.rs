//! Reading a stream in either form, told apart by its first bytes.

use crate::binary::{self, MAGIC};
use crate::command::Stream;
use crate::error::{Location, StreamError};
use crate::text;
use proof_fixed::Profile;
use std::io::{self, Read};
use std::path::Path;

/// The first word of a text stream.
const TEXT_MAGIC: &str = "proof-stream";

/// Read a whole stream, binary (starts with `PROOFSTM`) or text (its first line that is not
/// blank or a comment starts with `proof-stream`), with the profile its header names.
pub fn read_any(bytes: &[u8], source: &str) -> Result<(Stream, Profile), StreamError> {
    if bytes.starts_with(MAGIC) {
        return binary::read(bytes, source);
    }
    if looks_like_text(bytes) {
        return match std::str::from_utf8(bytes) {
            Ok(t) => text::parse(t, source),
            Err(e) => {
                let good = &bytes[..e.valid_up_to()];
                let line = good.iter().filter(|b| **b == b'\n').count() + 1;
                Err(StreamError::at_line(
                    source,
                    line,
                    "the text is not valid UTF-8",
                ))
            }
        };
    }
    let head = &bytes[..bytes.len().min(12)];
    Err(StreamError::at_offset(
        source,
        0,
        format!(
            "not a PROOF stream: it starts with \"{}\", neither the binary magic \"PROOFSTM\" nor the text header `proof-stream VERSION`",
            head.escape_ascii()
        ),
    ))
}

/// Whether the first line that is not blank or a comment starts with `proof-stream`.
fn looks_like_text(bytes: &[u8]) -> bool {
    for line in bytes.split(|b| *b == b'\n') {
        let line = line.trim_ascii();
        if line.is_empty() || line.starts_with(b"#") {
            continue;
        }
        return line.starts_with(TEXT_MAGIC.as_bytes());
    }
    false
}

/// Read a whole stream file in either form; errors name the file. A binary file is decoded as
/// it is read, so its bytes and its commands are never in memory together.
pub fn read_file(path: &Path) -> Result<(Stream, Profile), StreamError> {
    let source = path.display().to_string();
    let cannot = |e: io::Error| {
        StreamError::new(
            &source,
            Location::File,
            format!("cannot read the stream: {e}"),
        )
    };
    let mut file = proof_fixed::input::open_regular(path, proof_fixed::input::MAX_DATA_BYTES)
        .map_err(cannot)?;
    // Peek at the magic, then hand the reader those bytes followed by the rest of the file.
    let mut head = Vec::with_capacity(MAGIC.len());
    (&mut file)
        .take(MAGIC.len() as u64)
        .read_to_end(&mut head)
        .map_err(cannot)?;
    if head == MAGIC {
        return binary::read(io::Cursor::new(head).chain(file), &source);
    }
    let mut bytes = head;
    file.read_to_end(&mut bytes).map_err(cannot)?;
    read_any(&bytes, &source)
}
