//! File formats, read and written in one place: each format in a file of its own.
//!
//! | file | what |
//! |---|---|
//! | [`urdf`](crate::model::Model::from_urdf) | URDF → the model description that `model::build` turns into a [`Model`](crate::model::Model) |
//! | `motion` (re-exported here) | motion tables: CSV, OpenSim `.mot`/`.sto` (read and write) |
//! | [`osim`] | OpenSim model files (`.osim`) → [`osim::OsimModel`] |
//! | [`osim_model`](crate::model::Model::from_osim) | [`osim::OsimModel`] → the model description → [`Model`](crate::model::Model) |

mod error;
mod motion;
pub mod osim;
mod osim_model;
pub(crate) mod urdf;
mod urdf_scan;

pub use error::{AxisProblem, LinkRole, LoadError, Position};
pub use motion::*;

use std::io::Read;
use std::path::Path;

/// Reads at most `max` bytes of a file as text: the bound counts the bytes actually read
/// (`Read::take`), so a device or pipe that reports size 0 (`/dev/zero`) is refused at the
/// bound instead of read until memory runs out.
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
            what: format!("more than {max} bytes, above the {max} byte bound"),
        });
    }
    String::from_utf8(bytes).map_err(|e| {
        io(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to()),
        ))
    })
}
