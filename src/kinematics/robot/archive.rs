//! A robot description folder sent as an archive (`.tar.gz`, `.tar` or `.zip`), unpacked in
//! memory into [`RobotFiles`]: no file is written. Bounded in unpacked size, file count, each
//! file's size and the compression ratio; `..`, absolute paths, links and duplicate names are
//! refused, each refusal naming the entry.

use std::cell::Cell;
use std::io::Read;
use std::rc::Rc;

pub use super::package::{MAX_ARCHIVE_ENTRIES, MAX_ARCHIVE_FILE_BYTES, MAX_UNPACKED_BYTES};
use super::package::{RobotFiles, normalise};
use crate::kinematics::KinematicsError;

/// Largest ratio of unpacked to sent bytes (beyond 1 MiB): real meshes compress 2 to 10 times.
pub const MAX_COMPRESSION_RATIO: u64 = 100;

/// How an archive body is packed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ArchiveFormat {
    /// A gzip-compressed tar (`application/gzip`, `application/x-tar+gzip`).
    TarGz,
    /// A plain tar (`application/x-tar`).
    Tar,
    /// A zip (`application/zip`).
    Zip,
}

impl ArchiveFormat {
    /// The format of a `Content-Type` essence, `None` when it is not an archive type.
    pub fn from_media_type(essence: &str) -> Option<Self> {
        match essence {
            "application/gzip" | "application/x-gzip" | "application/x-tar+gzip" | "application/x-gtar" => {
                Some(Self::TarGz)
            }
            "application/x-tar" => Some(Self::Tar),
            "application/zip" | "application/x-zip-compressed" => Some(Self::Zip),
            _ => None,
        }
    }

    /// The format of a file name (`.tar.gz`, `.tgz`, `.tar`, `.zip`).
    pub fn from_file_name(name: &str) -> Option<Self> {
        let lower = name.to_ascii_lowercase();
        if lower.ends_with(".tar.gz") || lower.ends_with(".tgz") {
            Some(Self::TarGz)
        } else if lower.ends_with(".tar") {
            Some(Self::Tar)
        } else if lower.ends_with(".zip") {
            Some(Self::Zip)
        } else {
            None
        }
    }
}

fn refuse(field: &str, message: impl Into<String>) -> KinematicsError {
    KinematicsError::field(field, message)
}

/// The most bytes an archive of `sent` bytes may unpack to.
pub fn unpacked_bound(sent: usize) -> u64 {
    (sent as u64).saturating_mul(MAX_COMPRESSION_RATIO).saturating_add(1 << 20).min(MAX_UNPACKED_BYTES)
}

fn bound_message(bound: u64) -> String {
    format!(
        "unpacks to more than {bound} bytes: at most {MAX_UNPACKED_BYTES} bytes, and at most \
         {MAX_COMPRESSION_RATIO} times the bytes sent (plus 1 MiB)"
    )
}

/// A reader that fails once more than `limit` bytes came through; `count` is shared.
struct Bounded<R> {
    inner: R,
    count: Rc<Cell<u64>>,
    limit: u64,
}

impl<R: Read> Read for Bounded<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.count.set(self.count.get() + n as u64);
        if self.count.get() > self.limit {
            return Err(std::io::Error::other("unpacked bound passed"));
        }
        Ok(n)
    }
}

/// Unpacks `bytes` (in `format`) into memory; `field` names the body in errors.
pub fn unpack(bytes: &[u8], format: ArchiveFormat, field: &str) -> Result<RobotFiles, KinematicsError> {
    match format {
        ArchiveFormat::TarGz => unpack_tar(flate2::read::MultiGzDecoder::new(bytes), bytes.len(), field, true),
        ArchiveFormat::Tar => unpack_tar(bytes, bytes.len(), field, false),
        ArchiveFormat::Zip => unpack_zip(bytes, field),
    }
}

/// Reads one entry's bytes: at most [`MAX_ARCHIVE_FILE_BYTES`], and exactly `declared`.
fn read_entry(reader: impl Read, declared: u64, at: &str) -> Result<Vec<u8>, KinematicsError> {
    if declared > MAX_ARCHIVE_FILE_BYTES {
        return Err(refuse(
            at,
            format!("is {declared} bytes, more than the {MAX_ARCHIVE_FILE_BYTES} allowed per file"),
        ));
    }
    let mut data = Vec::with_capacity(declared.min(1 << 20) as usize);
    let read = reader.take(declared + 1).read_to_end(&mut data);
    read.map_err(|e| refuse(at, format!("cannot be read ({e}); the archive is truncated or corrupt")))?;
    if data.len() as u64 != declared {
        return Err(refuse(
            at,
            format!(
                "declares {declared} bytes but holds {}{}",
                data.len(),
                if data.len() as u64 > declared { "+" } else { "" }
            ),
        ));
    }
    Ok(data)
}

fn unpack_tar(reader: impl Read, sent: usize, field: &str, compressed: bool) -> Result<RobotFiles, KinematicsError> {
    let count = Rc::new(Cell::new(0));
    let limit = if compressed { unpacked_bound(sent) } else { MAX_UNPACKED_BYTES };
    let mut archive = tar::Archive::new(Bounded { inner: reader, count: count.clone(), limit });
    let bomb = |count: &Rc<Cell<u64>>| count.get() > limit;
    let corrupt = |e: std::io::Error, count: &Rc<Cell<u64>>| {
        if bomb(count) {
            refuse(field, bound_message(limit))
        } else if compressed {
            refuse(field, format!("is not a readable .tar.gz: {e}"))
        } else {
            refuse(field, format!("is not a readable tar: {e}"))
        }
    };
    let mut files = RobotFiles::default();
    let mut entries = 0;
    for entry in archive.entries().map_err(|e| corrupt(e, &count))? {
        let entry = entry.map_err(|e| corrupt(e, &count))?;
        entries += 1;
        if entries > MAX_ARCHIVE_ENTRIES {
            return Err(refuse(field, format!("has more than {MAX_ARCHIVE_ENTRIES} entries")));
        }
        let raw = String::from_utf8_lossy(&entry.path_bytes()).into_owned();
        let at = format!("{field}[\"{raw}\"]");
        let kind = entry.header().entry_type();
        if kind.is_dir() {
            normalise(&raw, &at)?;
            continue;
        }
        if kind.is_symlink() || kind.is_hard_link() {
            return Err(refuse(&at, "is a link; an archive of a robot holds plain files and folders only"));
        }
        if !kind.is_file() && kind != tar::EntryType::Continuous {
            return Err(refuse(&at, format!("is a {kind:?} entry; only plain files and folders are read")));
        }
        let path = normalise(&raw, &at)?;
        let declared = entry.header().size().map_err(|e| refuse(&at, format!("has a bad size field: {e}")))?;
        let data = read_entry(entry, declared, &at)
            .map_err(|e| if bomb(&count) { refuse(field, bound_message(limit)) } else { e })?;
        files.insert(path, data, &at)?;
    }
    Ok(files)
}

fn unpack_zip(bytes: &[u8], field: &str) -> Result<RobotFiles, KinematicsError> {
    let mut archive = zip::ZipArchive::new(std::io::Cursor::new(bytes))
        .map_err(|e| refuse(field, format!("is not a readable zip: {e}")))?;
    if archive.len() > MAX_ARCHIVE_ENTRIES {
        return Err(refuse(
            field,
            format!("has {} entries, more than the {MAX_ARCHIVE_ENTRIES} allowed", archive.len()),
        ));
    }
    let limit = unpacked_bound(bytes.len());
    let mut total: u64 = 0;
    let mut files = RobotFiles::default();
    for k in 0..archive.len() {
        let entry =
            archive.by_index(k).map_err(|e| refuse(&format!("{field}[{k}]"), format!("cannot be read: {e}")))?;
        let raw = entry.name().map(|n| n.into_owned()).unwrap_or_else(|_| format!("entry {k}"));
        let at = format!("{field}[\"{raw}\"]");
        if entry.is_symlink() {
            return Err(refuse(&at, "is a link; an archive of a robot holds plain files and folders only"));
        }
        if entry.is_dir() {
            normalise(&raw, &at)?;
            continue;
        }
        let path = normalise(&raw, &at)?;
        let declared = entry.size();
        total = total.saturating_add(declared);
        if total > limit {
            return Err(refuse(field, bound_message(limit)));
        }
        let data = read_entry(entry, declared, &at)?;
        files.insert(path, data, &at)?;
    }
    Ok(files)
}
