//! File formats, read and written in one place: each format in a file of its own.
//!
//! | file | what |
//! |---|---|
//! | [`urdf`](crate::model::Model::from_urdf) | URDF → the model description that `model::build` turns into a [`Model`](crate::model::Model) |
//! | `motion` (re-exported here) | motion tables: CSV, OpenSim `.mot`/`.sto` (read and write) |
//! | [`external_loads`] | OpenSim ExternalLoads (`.xml` + its data file) → [`ExternalLoads`], applied as engine forces |
//! | [`osim`] | OpenSim model files (`.osim`) → [`osim::OsimModel`] |
//! | [`osim_model`](crate::model::Model::from_osim) | [`osim::OsimModel`] → the model description → [`Model`](crate::model::Model) |

mod error;
pub mod external_loads;
mod motion;
pub mod osim;
mod osim_model;
pub(crate) mod urdf;
mod urdf_scan;

pub use error::{AxisProblem, LinkRole, LoadError, Position};
pub use external_loads::{ExternalLoads, ExternalLoadsError};
pub use motion::*;

use error::excerpt;
use quick_xml::events::BytesStart;
use std::borrow::Cow;
use std::io::Read;
use std::path::Path;

/// Reads at most `max` bytes of a file as text: the bound counts the bytes actually read
/// (`Read::take`), so a device or pipe that reports size 0 (`/dev/zero`) is refused at the
/// bound instead of read until memory runs out.
#[allow(clippy::result_large_err)] // the loaders' error, once per file
pub(crate) fn read_bounded(path: &Path, file: &str, max: usize) -> Result<String, LoadError> {
    let io = |source| LoadError::Io {
        file: file.to_string(),
        source,
    };
    let f = std::fs::File::open(path).map_err(io)?;
    let mut bytes = Vec::new();
    f.take(max as u64 + 1).read_to_end(&mut bytes).map_err(io)?;
    if bytes.len() > max {
        return Err(LoadError::TooLarge {
            file: file.to_string(),
            line: 1,
            column: 1,
            what: format!("more than the {max} byte bound"),
        });
    }
    String::from_utf8(bytes).map_err(|e| {
        io(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to()),
        ))
    })
}

/// Byte offset → line and column, counted forward from the last position asked for (the
/// pass asks in increasing order, so each byte is counted once: linear in the file, also for
/// a one-line file of millions of elements).
pub(crate) struct Cursor<'a> {
    text: &'a str,
    offset: usize,
    line: usize,
    column: usize,
}

impl<'a> Cursor<'a> {
    pub(crate) fn new(text: &'a str) -> Self {
        Cursor {
            text,
            offset: 0,
            line: 1,
            column: 1,
        }
    }
    pub(crate) fn pos(&mut self, offset: usize) -> Position {
        let offset = offset.min(self.text.len());
        if offset < self.offset {
            // Backwards (only for an error position): count again from the start.
            *self = Cursor::new(self.text);
        }
        let piece = &self.text.as_bytes()[self.offset..offset];
        for &b in piece {
            if b == b'\n' {
                self.line += 1;
                self.column = 1;
            } else if b & 0xC0 != 0x80 {
                // Columns count characters: skip UTF-8 continuation bytes.
                self.column += 1;
            }
        }
        self.offset = offset;
        Position {
            line: self.line,
            column: self.column,
        }
    }
}

/// An attribute: name and unescaped value, borrowed from the text where no escape was
/// written.
pub(crate) type Attr<'a> = (Cow<'a, str>, Cow<'a, str>);

/// An element's attributes read with checks: unique keys (sorted, not compared pairwise as
/// quick-xml's own check does, which is quadratic), unescaped values; nothing is copied that
/// the text already holds. The error is a one-line message.
pub(crate) fn read_attributes<'a>(e: &'a BytesStart<'a>) -> Result<Vec<Attr<'a>>, String> {
    let mut out: Vec<Attr<'a>> = Vec::new();
    for a in e.attributes().with_checks(false) {
        let a = a.map_err(|err| excerpt(&err.to_string()))?;
        let value = a
            .unescape_value()
            .map_err(|err| excerpt(&format!("attribute value: {err}")))?;
        let key = String::from_utf8_lossy(a.key.into_inner());
        out.push((key, value));
    }
    if out.len() > 1 {
        let mut keys: Vec<&str> = out.iter().map(|(k, _)| k.as_ref()).collect();
        keys.sort_unstable();
        if let Some(w) = keys.windows(2).find(|w| w[0] == w[1]) {
            return Err(format!("attribute {} appears twice", excerpt(w[0])));
        }
    }
    Ok(out)
}
