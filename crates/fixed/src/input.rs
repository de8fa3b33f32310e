//! Reading a file that an input names: the one rule every reader keeps (a scene, a mesh, an
//! MTL file, a profile, a stream, a shade document). A named file must be a regular file of
//! bounded size; anything else — a directory, a FIFO (which would block forever), a device
//! such as `/dev/zero` (which never ends), a file larger than the reader's bound — is refused
//! with a message that says what the path is, before a byte is read.

use std::fs::File;
use std::io::{self, Read};
use std::path::Path;

/// The bound for text inputs: scenes, profiles, MTL files, shade documents.
pub const MAX_TEXT_BYTES: u64 = 64 << 20;
/// The bound for meshes and recorded streams.
pub const MAX_DATA_BYTES: u64 = 4 << 30;

/// What a path that is not a regular file is, in words.
fn kind(ft: std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if ft.is_dir() {
        "a directory"
    } else if ft.is_fifo() {
        "a FIFO"
    } else if ft.is_char_device() {
        "a character device"
    } else if ft.is_block_device() {
        "a block device"
    } else if ft.is_socket() {
        "a socket"
    } else {
        "not a regular file"
    }
}

fn refuse(what: String) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidInput, what)
}

/// Open `path` for reading if it is a regular file (symbolic links followed) of at most `max`
/// bytes. The type is checked before opening (opening a FIFO blocks) and again on the opened
/// file (the path may have changed in between); the open itself does not block.
pub fn open_regular(path: &Path, max: u64) -> io::Result<File> {
    let check = |m: std::fs::Metadata| -> io::Result<()> {
        if !m.file_type().is_file() {
            return Err(refuse(format!(
                "not a regular file ({})",
                kind(m.file_type())
            )));
        }
        if m.len() > max {
            return Err(refuse(format!(
                "the file has {} bytes, more than the {max} this input may have",
                m.len()
            )));
        }
        Ok(())
    };
    check(std::fs::metadata(path)?)?;
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(target_os = "linux")]
    {
        use std::os::unix::fs::OpenOptionsExt;
        // O_NONBLOCK: should the path have become a FIFO since the check, do not wait for a
        // writer (the check below then refuses it). No effect on regular files.
        options.custom_flags(0o4000);
    }
    let file = options.open(path)?;
    check(file.metadata()?)?;
    Ok(file)
}

/// Read the whole of a regular file of at most `max` bytes ([`open_regular`]); a file that
/// grows past `max` while it is read is refused too.
pub fn read_regular(path: &Path, max: u64) -> io::Result<Vec<u8>> {
    let file = open_regular(path, max)?;
    let mut bytes = Vec::new();
    file.take(max + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max {
        return Err(refuse(format!(
            "the file grew past {max} bytes while it was read"
        )));
    }
    Ok(bytes)
}

/// [`read_regular`] as UTF-8 text.
pub fn read_regular_text(path: &Path, max: u64) -> io::Result<String> {
    let bytes = read_regular(path, max)?;
    String::from_utf8(bytes).map_err(|e| {
        io::Error::new(
            io::ErrorKind::InvalidData,
            format!(
                "not UTF-8 text (an invalid byte at offset {})",
                e.utf8_error().valid_up_to()
            ),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn directories_devices_and_fifos_are_refused_without_blocking() {
        let e = read_regular(Path::new("/"), 100).unwrap_err();
        assert!(e.to_string().contains("a directory"), "{e}");
        let e = read_regular(Path::new("/dev/zero"), 100).unwrap_err();
        assert!(e.to_string().contains("a character device"), "{e}");
        let dir = std::env::temp_dir().join(format!("proof-input-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let fifo = dir.join("fifo");
        let _ = std::fs::remove_file(&fifo);
        let ok = std::process::Command::new("mkfifo").arg(&fifo).status();
        if ok.is_ok_and(|s| s.success()) {
            let e = read_regular(&fifo, 100).unwrap_err();
            assert!(e.to_string().contains("a FIFO"), "{e}");
        }
        let big = dir.join("big");
        std::fs::write(&big, [0u8; 101]).unwrap();
        let e = read_regular(&big, 100).unwrap_err();
        assert!(e.to_string().contains("101 bytes"), "{e}");
        assert_eq!(read_regular(&big, 101).unwrap().len(), 101);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
