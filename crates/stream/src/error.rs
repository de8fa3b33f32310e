//! The one error type of every stream reader: which file, where in it, and what is wrong.

use std::fmt;

/// Where in a stream an error lies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Location {
    /// A byte offset into a binary stream (of the command, or of the header field, at fault).
    Offset(u64),
    /// A 1-based line number of a text stream.
    Line(usize),
    /// The header as a whole (for instance the profile it names does not exist).
    Header,
    /// The file as a whole: it could not be opened or read.
    File,
    /// The 0-based index of a command of a stream made in memory ([`crate::Stream::check`]).
    Command(usize),
}

/// A stream that cannot be read: malformed, truncated, invalid for its header, or out of order.
///
/// Displays as `FILE: byte offset 1234: MESSAGE`, `FILE:12: MESSAGE`, `FILE: header: MESSAGE` or
/// `FILE: MESSAGE`.
///
/// `Display` and `Error` are written by hand: thiserror takes a field named `source` to be the
/// underlying error, and here it is the file name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StreamError {
    /// The file name, or `<stdin>`.
    pub source: String,
    pub location: Location,
    pub message: String,
}

impl StreamError {
    pub fn new(source: &str, location: Location, message: impl Into<String>) -> StreamError {
        StreamError {
            source: source.to_string(),
            location,
            message: message.into(),
        }
    }
    pub fn at_offset(source: &str, offset: u64, message: impl Into<String>) -> StreamError {
        StreamError::new(source, Location::Offset(offset), message)
    }
    pub fn at_line(source: &str, line: usize, message: impl Into<String>) -> StreamError {
        StreamError::new(source, Location::Line(line), message)
    }
    pub fn in_header(source: &str, message: impl Into<String>) -> StreamError {
        StreamError::new(source, Location::Header, message)
    }
}

impl fmt::Display for StreamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.location {
            Location::Offset(o) => write!(f, "{}: byte offset {o}: {}", self.source, self.message),
            Location::Line(l) => write!(f, "{}:{l}: {}", self.source, self.message),
            Location::Header => write!(f, "{}: header: {}", self.source, self.message),
            Location::File => write!(f, "{}: {}", self.source, self.message),
            Location::Command(i) => write!(f, "{}: command {i}: {}", self.source, self.message),
        }
    }
}

impl std::error::Error for StreamError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_forms() {
        let e = StreamError::at_offset("a.pst", 1234, "truncated surface: needs 53 bytes, 17 left");
        assert_eq!(
            e.to_string(),
            "a.pst: byte offset 1234: truncated surface: needs 53 bytes, 17 left"
        );
        let e = StreamError::at_line("a.txt", 12, "unknown command \"surfce\"");
        assert_eq!(e.to_string(), "a.txt:12: unknown command \"surfce\"");
        let e = StreamError::in_header("<stdin>", "unknown profile");
        assert_eq!(e.to_string(), "<stdin>: header: unknown profile");
    }
}
