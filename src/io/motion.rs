//! Motion-file input and CSV table output for the command-line tool.
//!
//! # Reading
//!
//! [`read_motion`] reads a file into a [`MotionTable`] (`names`, `time`, `columns`), choosing the
//! format by extension: `.mot` and `.sto` are OpenSim storage files, anything else is CSV.
//!
//! **CSV** ([`parse_csv`]): the first non-blank, non-`#` line is the header; fields are separated
//! by commas (surrounding spaces and double quotes are trimmed; quoted commas are not supported).
//! A column header may carry a unit, either as a suffix `_deg`/`_rad` (`hip_flexion_r_deg`) or in
//! brackets (`hip_flexion_r [deg]`): the unit is removed from the name, and columns in degrees are
//! converted to radians. Other units are removed from the name and the values kept. The time
//! column is the one named `time` (after unit removal, case-insensitive; so `time_s` and
//! `time [s]` count), else the first column, unless [`ReadOptions::time_column`] names it.
//! Joint columns are in radians (after the conversion above).
//!
//! **OpenSim `.mot`/`.sto`** ([`parse_mot`]): header lines up to a line `endheader`; of them only
//! `inDegrees=yes|no` is interpreted (absent means `no`). The next line holds the column labels
//! (tab-separated if it contains a tab, else whitespace-separated); data rows are separated by
//! tabs or spaces. The time column is `time` (case-insensitive). With `inDegrees=yes`, every
//! column except time is converted to radians **except** columns whose names end in `_tx`, `_ty`
//! or `_tz`, OpenSim's names for translational coordinates (in metres). Without a model to say
//! which coordinates rotate, this naming rule is the only information available.
//!
//! Both readers skip blank lines, require at least one data row, strictly increasing time,
//! finite numbers and rows as long as the header, and report the file, the 1-based line and the
//! 1-based column at fault.
//!
//! **Column map** ([`parse_map`]): a CSV of `file_column,joint_name` lines (an optional header
//! line `file_column,joint_name`, blank and `#` lines skipped). [`MotionTable::apply_map`] keeps
//! the mapped columns, renamed, in the map's order, and drops the others.
//!
//! # Writing
//!
//! [`write_csv`] writes columns under a header `name [unit]` (for example `time [s]`,
//! `st_knee [N·m]`), which [`parse_csv`] reads back; numbers are written so that they parse back
//! to the same `f64`.

use super::error::{excerpt, short};
use std::fmt::Write as _;
use std::io::Write;
use std::path::Path;
use thiserror::Error;

/// Largest motion file read, in bytes (counted while reading, so a device such as `/dev/zero`
/// is refused here too): about 200,000 rows of 25 columns, read in about a second.
pub const MAX_MOTION_BYTES: usize = 64 * 1024 * 1024;

/// Smallest time step between two rows accepted, in seconds (a 1 GHz sample rate: far above
/// any motion capture or simulation output). Below it the differences that velocities and
/// accelerations are taken from overflow (1/Δt² for Δt = 1e-300 is infinite).
pub const MIN_TIME_STEP: f64 = 1e-9;

/// Errors of motion-file reading and table writing. `path` is the file (or the name given to
/// the `parse_*` functions); `line` and `column` are 1-based.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum IoError {
    /// The file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// File.
        path: String,
        /// Underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The file is larger than [`MAX_MOTION_BYTES`].
    #[error("{path}: too large: more than {max} bytes")]
    TooLarge {
        /// File.
        path: String,
        /// The bound.
        max: usize,
    },
    /// Two rows closer in time than [`MIN_TIME_STEP`].
    #[error("{path}:{line}: column {column} (time): the step from the previous row ({} s) is {step:e} s, below the {min:e} s the readers accept (derivatives of the motion would overflow)", short(*.previous))]
    TimeStep {
        /// File.
        path: String,
        /// Line.
        line: usize,
        /// Column of the time.
        column: usize,
        /// The step.
        step: f64,
        /// The time on the previous data row.
        previous: f64,
        /// [`MIN_TIME_STEP`].
        min: f64,
    },
    /// No header, or a header but no data row.
    #[error("{path}: no data ({what})")]
    Empty {
        /// File.
        path: String,
        /// What is missing.
        what: String,
    },
    /// A field is not a number.
    #[error("{path}:{line}: column {column} (`{name}`): `{text}` is not a number")]
    BadNumber {
        /// File.
        path: String,
        /// Line.
        line: usize,
        /// Column (field index).
        column: usize,
        /// Column name.
        name: String,
        /// The field (shortened to 40 characters, line breaks shown as `\n`).
        text: String,
    },
    /// A field is NaN or infinite.
    #[error("{path}:{line}: column {column} (`{name}`): `{text}` is not finite")]
    NonFinite {
        /// File.
        path: String,
        /// Line.
        line: usize,
        /// Column (field index).
        column: usize,
        /// Column name.
        name: String,
        /// The field (shortened to 40 characters, line breaks shown as `\n`).
        text: String,
    },
    /// A row has a different number of fields than the header.
    #[error("{path}:{line}: the row has {found} fields but the header (line {header_line}) has {expected}")]
    Ragged {
        /// File.
        path: String,
        /// Line.
        line: usize,
        /// Fields in the header.
        expected: usize,
        /// Fields in the row.
        found: usize,
        /// Line of the header.
        header_line: usize,
    },
    /// The time column is not there.
    #[error("{path}:{line}: no time column named `{wanted}` (columns: {columns})")]
    MissingTime {
        /// File.
        path: String,
        /// Line of the column header.
        line: usize,
        /// The name looked for.
        wanted: String,
        /// The columns present, comma-separated.
        columns: String,
    },
    /// Time does not increase strictly.
    #[error("{path}:{line}: column {column} (time): {} does not increase (previous row: {})", short(*.time), short(*.previous))]
    NonIncreasingTime {
        /// File.
        path: String,
        /// Line.
        line: usize,
        /// Column of the time.
        column: usize,
        /// The time on this line.
        time: f64,
        /// The time on the previous data row.
        previous: f64,
    },
    /// A malformed header (missing `endheader`, bad `inDegrees`, empty or duplicate name).
    #[error("{path}:{line}: {message}")]
    Header {
        /// File.
        path: String,
        /// Line.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A malformed column-map file, or a map that does not fit the table.
    #[error("{path}:{line}: {message}")]
    Map {
        /// Map file.
        path: String,
        /// Line.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A table that cannot be written (lengths differ, bad column name).
    #[error("cannot write table: {0}")]
    InvalidTable(String),
}

/// A motion: one time column and one column per named coordinate.
#[derive(Debug, Clone, PartialEq)]
pub struct MotionTable {
    /// Column names (without unit suffixes), one per entry of `columns`.
    pub names: Vec<String>,
    /// Time, s, strictly increasing.
    pub time: Vec<f64>,
    /// `columns[j][i]`: column `names[j]` at `time[i]` (radians for angles).
    pub columns: Vec<Vec<f64>>,
}

impl MotionTable {
    /// Number of rows (time samples).
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// Whether there are no rows.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// The column named `name`.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|j| &self.columns[j][..])
    }

    /// Keeps the columns named in `map`, renamed to their joint names, in the map's order.
    /// A map entry's file column matches a table column by its name with or without a unit
    /// suffix (`hip_flexion_r_deg` and `hip_flexion_r` both match the column `hip_flexion_r`).
    ///
    /// # Errors
    ///
    /// [`IoError`] when a mapped column is missing from the table (named with the map's line).
    pub fn apply_map(&self, map: &ColumnMap) -> Result<MotionTable, IoError> {
        let mut names = Vec::with_capacity(map.entries.len());
        let mut columns = Vec::with_capacity(map.entries.len());
        for e in &map.entries {
            let stripped = split_unit(&e.file_column).0;
            let j = self
                .names
                .iter()
                .position(|n| *n == e.file_column || *n == stripped)
                .ok_or_else(|| IoError::Map {
                    path: map.path.clone(),
                    line: e.line,
                    message: format!(
                        "column `{}` is not in the motion table (columns: {})",
                        e.file_column,
                        self.names.join(", ")
                    ),
                })?;
            names.push(e.joint_name.clone());
            columns.push(self.columns[j].clone());
        }
        Ok(MotionTable {
            names,
            time: self.time.clone(),
            columns,
        })
    }

    /// Writes the table as CSV: `time [s]` then every column with unit `rad`.
    ///
    /// # Errors
    ///
    /// [`IoError`] when the writer fails.
    pub fn write_csv<W: Write>(&self, out: W) -> Result<(), IoError> {
        let mut cols = vec![OutputColumn {
            name: "time",
            unit: "s",
            values: &self.time,
        }];
        for (n, c) in self.names.iter().zip(&self.columns) {
            cols.push(OutputColumn {
                name: n,
                unit: "rad",
                values: c,
            });
        }
        write_csv(out, &cols)
    }
}

/// Options of the readers.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ReadOptions {
    /// Name of the time column (compared after unit removal, case-insensitive). `None`: `time`,
    /// else (CSV only) the first column.
    pub time_column: Option<String>,
}

/// One line of a column map.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MapEntry {
    /// Column name in the motion file.
    pub file_column: String,
    /// Joint (coordinate) name in the model.
    pub joint_name: String,
    /// Line of the map file.
    pub line: usize,
}

/// A `--map` file: motion-file column → joint name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ColumnMap {
    /// The map file (for error messages).
    pub path: String,
    /// The entries, in file order.
    pub entries: Vec<MapEntry>,
}

/// One column to write: header `name [unit]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutputColumn<'a> {
    /// Column name.
    pub name: &'a str,
    /// Unit (written in brackets; empty for none).
    pub unit: &'a str,
    /// Values, one per row.
    pub values: &'a [f64],
}

/// Reads a text file of at most [`MAX_MOTION_BYTES`] (the bound counts the bytes read, so a
/// device such as `/dev/zero` is refused at the bound instead of read until memory runs out).
///
/// # Errors
/// [`IoError::Io`] when the file cannot be opened or read or is not UTF-8 text;
/// [`IoError::TooLarge`] past the bound.
pub fn read_text(path: &Path) -> Result<String, IoError> {
    use std::io::Read;
    let io = |source| IoError::Io {
        path: path.display().to_string(),
        source,
    };
    let f = std::fs::File::open(path).map_err(io)?;
    let mut bytes = Vec::new();
    f.take(MAX_MOTION_BYTES as u64 + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() > MAX_MOTION_BYTES {
        return Err(IoError::TooLarge {
            path: path.display().to_string(),
            max: MAX_MOTION_BYTES,
        });
    }
    String::from_utf8(bytes).map_err(|e| {
        io(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to()),
        ))
    })
}

/// Reads a motion file: `.mot`/`.sto` (case-insensitive) as OpenSim storage, else CSV.
///
/// # Errors
///
/// [`IoError`] when the file cannot be read or is malformed (file, line and column named).
pub fn read_motion(path: &Path, opts: &ReadOptions) -> Result<MotionTable, IoError> {
    let text = read_text(path)?;
    let name = path.display().to_string();
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase());
    match ext.as_deref() {
        Some("mot") | Some("sto") => parse_mot(&text, &name, opts),
        _ => parse_csv(&text, &name, opts),
    }
}

/// Reads a column-map file.
///
/// # Errors
///
/// [`IoError`] when the file cannot be read or a line is malformed (file and line named).
pub fn read_map(path: &Path) -> Result<ColumnMap, IoError> {
    let text = read_text(path)?;
    parse_map(&text, &path.display().to_string())
}

/// Splits a column header into (name, unit): `x [u]`, `x (u)` → (`x`, `u`); `x_deg`, `x_rad`,
/// `time_s` → (`x`, `deg`), (`x`, `rad`), (`time`, `s`); otherwise (`x`, ``).
fn split_unit(header: &str) -> (String, String) {
    let h = header.trim();
    for (open, close) in [('[', ']'), ('(', ')')] {
        if let Some(stripped) = h.strip_suffix(close) {
            if let Some(i) = stripped.rfind(open) {
                return (
                    stripped[..i].trim().to_string(),
                    stripped[i + 1..].trim().to_string(),
                );
            }
        }
    }
    for unit in ["deg", "rad"] {
        if let Some(n) = h.strip_suffix(&format!("_{unit}")) {
            if !n.is_empty() {
                return (n.to_string(), unit.to_string());
            }
        }
    }
    if h.eq_ignore_ascii_case("time_s") {
        return (h[..4].to_string(), "s".to_string());
    }
    (h.to_string(), String::new())
}

fn is_degrees(unit: &str) -> bool {
    matches!(
        unit.to_ascii_lowercase().as_str(),
        "deg" | "degree" | "degrees" | "°"
    )
}

/// Lines with their 1-based numbers, BOM and line ends removed. A line ends at `\n`, `\r\n`
/// or a lone `\r` (classic Mac OS line ends: without it such a file is one line whose "header"
/// holds every row).
fn numbered_lines(text: &str) -> Lines<'_> {
    Lines {
        rest: Some(text.strip_prefix('\u{feff}').unwrap_or(text)),
        line: 0,
    }
}

/// The iterator of [`numbered_lines`], which also gives the text not yet read.
struct Lines<'a> {
    /// The text after the last line returned (`None` at the end).
    rest: Option<&'a str>,
    /// The number of the last line returned.
    line: usize,
}

impl<'a> Iterator for Lines<'a> {
    type Item = (usize, &'a str);

    fn next(&mut self) -> Option<(usize, &'a str)> {
        let t = self.rest?;
        let l = match line_end(t) {
            Some(i) => {
                let skip = if t[i..].starts_with("\r\n") { 2 } else { 1 };
                self.rest = Some(&t[i + skip..]);
                &t[..i]
            }
            None => {
                self.rest = None;
                if t.is_empty() {
                    return None;
                }
                t
            }
        };
        self.line += 1;
        Some((self.line, l.trim_end()))
    }
}

/// The byte offset of the first `\n` or `\r` in `t`. Two single-byte searches (std's `memchr`
/// for one ASCII character) instead of one search for either character, which decodes `t`
/// character by character: on a 1501-row GRF file this was a tenth of the whole tool's run.
fn line_end(t: &str) -> Option<usize> {
    let newline = t.find('\n');
    let upto = newline.unwrap_or(t.len());
    t[..upto].find('\r').or(newline)
}

fn skip_line(l: &str) -> bool {
    let t = l.trim();
    t.is_empty() || t.starts_with('#')
}

/// 10^k for k = 0 … 22, each exact in binary64.
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// `text.parse::<f64>()` for the plain decimals motion files hold (`[+-]digits[.digits]`, at
/// most 19 digits), `None` for any other text (exponents, more digits, `inf`, `NaN`,
/// surrounding spaces, non-numbers: those go to std's parser). The digits as an integer
/// m ≤ 2⁵³ and 10^k with k ≤ 22 are exact doubles, so their IEEE quotient is the correctly
/// rounded value of the decimal, which is what std's parser returns (Clinger's fast path,
/// *PLDI* 1990), without std's general scanning.
fn fast_decimal(b: &[u8]) -> Option<f64> {
    decimal_prefix(b, 0).and_then(|(v, end)| (end == b.len()).then_some(v))
}

/// The plain decimal `[+-]digits[.digits]` starting at `b[i]` (see [`fast_decimal`]) and the
/// index just past it; `None` when there is none or it is outside the fast path's bounds.
fn decimal_prefix(b: &[u8], mut i: usize) -> Option<(f64, usize)> {
    let negative = b.get(i) == Some(&b'-');
    if negative || b.get(i) == Some(&b'+') {
        i += 1;
    }
    let start = i;
    let (mut i, mut m) = accumulate_digits(b, i, 0);
    let mut digits = i - start;
    let mut fraction = 0;
    if i < b.len() && b[i] == b'.' {
        let from = i + 1;
        (i, m) = accumulate_digits(b, from, m);
        fraction = i - from;
        digits += fraction;
    }
    if digits == 0 || digits > 19 || m > 1 << 53 || fraction >= POW10.len() {
        return None;
    }
    let v = m as f64 / POW10[fraction];
    Some((if negative { -v } else { v }, i))
}

/// Appends the ASCII digits from `b[i]` on to `m` (wrapping: the caller bounds the count);
/// the index past them and the new `m`.
#[inline(always)]
fn accumulate_digits(b: &[u8], mut i: usize, mut m: u64) -> (usize, u64) {
    while i < b.len() {
        let d = b[i].wrapping_sub(b'0');
        if d > 9 {
            break;
        }
        m = m.wrapping_mul(10).wrapping_add(u64::from(d));
        i += 1;
    }
    (i, m)
}

/// Shared body: given the header line and data lines, builds the table.
struct TableSpec<'a> {
    path: &'a str,
    header_line: usize,
    labels: Vec<String>,
    /// Per column: multiply by this (π/180 for degrees, else 1).
    scale: Vec<f64>,
    time_col: usize,
    /// Rows to reserve room for (a storage file's `nRows`, bounded by the text's size).
    rows_hint: usize,
}

/// How the fields of a data row are separated.
#[derive(Clone, Copy)]
enum Separator {
    /// Runs of ASCII whitespace (`str::split_ascii_whitespace`): OpenSim storage.
    Whitespace,
    /// Commas, each field trimmed: CSV.
    Comma,
}

/// Calls `each` with every field of `l` as `sep` splits it; returns the number of fields.
/// Byte loops, not `str` iterators: the whitespace split of a GRF file's 28 000 fields was a
/// fifth of the reading.
fn for_each_field<'a>(l: &'a str, sep: Separator, mut each: impl FnMut(&'a str)) -> usize {
    let b = l.as_bytes();
    let mut count = 0;
    match sep {
        Separator::Whitespace => {
            let mut i = 0;
            loop {
                while i < b.len() && b[i].is_ascii_whitespace() {
                    i += 1;
                }
                if i == b.len() {
                    return count;
                }
                let start = i;
                while i < b.len() && !b[i].is_ascii_whitespace() {
                    i += 1;
                }
                // Both ends are ASCII bytes or the ends of `l`: character boundaries.
                each(&l[start..i]);
                count += 1;
            }
        }
        Separator::Comma => {
            for f in l.split(',') {
                each(f);
                count += 1;
            }
            count
        }
    }
}

/// Data rows under a header of `labels` (on line `header_line`): blank and `#` lines skipped,
/// each row split as `sep` says and every field parsed as a finite number, then handed to
/// `each` as `(line, values)`, in file order; the one row parser of every table reader here.
/// A row with the wrong number of fields is refused as such before its numbers are judged.
///
/// Whitespace-separated rows of plain decimals (every storage file OpenSim writes) are split
/// and parsed in one pass over their bytes ([`fast_row`]); any other row (exponents, `#`,
/// non-ASCII bytes, …) goes through [`row_values`], which defines what a row means.
fn number_rows(
    path: &str,
    header_line: usize,
    labels: &[String],
    mut rows: Lines<'_>,
    sep: Separator,
    mut each: impl FnMut(usize, &[f64]) -> Result<(), IoError>,
) -> Result<(), IoError> {
    let ncol = labels.len();
    // One buffer of values for all rows (GRF files have thousands).
    let mut values = Vec::with_capacity(ncol);
    loop {
        if let (Separator::Whitespace, Some(text)) = (sep, rows.rest) {
            values.clear();
            if let Some((fields, used)) = fast_row(text.as_bytes(), &mut values) {
                rows.line += 1;
                rows.rest = (used < text.len()).then(|| &text[used..]);
                if fields == 0 {
                    continue; // a blank line
                }
                if fields != ncol {
                    return Err(IoError::Ragged {
                        path: path.into(),
                        line: rows.line,
                        expected: ncol,
                        found: fields,
                        header_line,
                    });
                }
                each(rows.line, &values)?;
                continue;
            }
        }
        let Some((line, l)) = rows.next() else {
            return Ok(());
        };
        if row_values(path, header_line, labels, line, l, sep, &mut values)? {
            each(line, &values)?;
        }
    }
}

/// One row of `text`'s start when it is ASCII spaces, tabs and form feeds around plain
/// decimals (as [`fast_decimal`] reads them) up to its line end: its values appended to
/// `values`, the number of fields and the bytes used (line end included). `None` for any
/// other row, left to [`row_values`].
fn fast_row(b: &[u8], values: &mut Vec<f64>) -> Option<(usize, usize)> {
    let mut i = 0;
    let mut fields = 0;
    loop {
        while i < b.len() && matches!(b[i], b' ' | b'\t' | b'\x0C') {
            i += 1;
        }
        match b.get(i) {
            None => return Some((fields, i)),
            Some(b'\n') => return Some((fields, i + 1)),
            Some(b'\r') => {
                let end = if b.get(i + 1) == Some(&b'\n') { 2 } else { 1 };
                return Some((fields, i + end));
            }
            _ => {}
        }
        let (v, end) = decimal_prefix(b, i)?;
        values.push(v);
        i = end;
        fields += 1;
        if !matches!(
            b.get(i),
            None | Some(b' ' | b'\t' | b'\x0C' | b'\n' | b'\r')
        ) {
            return None;
        }
    }
}

/// Parses one (trimmed) data line `l` into `values` as `sep` splits it; `false` for a line
/// to skip (blank or `#`).
///
/// # Errors
/// [`IoError::Ragged`] for a field count other than the header's, else
/// [`IoError::BadNumber`] or [`IoError::NonFinite`] for the first field that is not a finite
/// number.
fn row_values(
    path: &str,
    header_line: usize,
    labels: &[String],
    line: usize,
    l: &str,
    sep: Separator,
    values: &mut Vec<f64>,
) -> Result<bool, IoError> {
    if skip_line(l) {
        return Ok(false);
    }
    values.clear();
    // The first field that is not a finite number: its index, text, and whether it parsed.
    let mut bad: Option<(usize, &str, bool)> = None;
    let found = for_each_field(l, sep, |f| {
        let j = values.len();
        let v = fast_decimal(f.as_bytes()).or_else(|| {
            let text = f.trim();
            match text.parse::<f64>() {
                Ok(v) if v.is_finite() => Some(v),
                parsed => {
                    if bad.is_none() {
                        bad = Some((j, text, parsed.is_ok()));
                    }
                    None
                }
            }
        });
        values.push(v.unwrap_or(f64::NAN));
    });
    if found != labels.len() {
        return Err(IoError::Ragged {
            path: path.into(),
            line,
            expected: labels.len(),
            found,
            header_line,
        });
    }
    if let Some((j, text, parsed)) = bad {
        let (path, column, name, text) = (path.into(), j + 1, labels[j].clone(), excerpt(text));
        return Err(if parsed {
            IoError::NonFinite {
                path,
                line,
                column,
                name,
                text,
            }
        } else {
            IoError::BadNumber {
                path,
                line,
                column,
                name,
                text,
            }
        });
    }
    Ok(true)
}

fn parse_rows(
    spec: TableSpec<'_>,
    rows: Lines<'_>,
    sep: Separator,
) -> Result<MotionTable, IoError> {
    let path = spec.path;
    let ncol = spec.labels.len();
    let mut time: Vec<f64> = Vec::with_capacity(spec.rows_hint);
    let mut columns: Vec<Vec<f64>> = (0..ncol)
        .map(|_| Vec::with_capacity(spec.rows_hint))
        .collect();
    number_rows(
        path,
        spec.header_line,
        &spec.labels,
        rows,
        sep,
        |line, values| {
            let t = values[spec.time_col];
            if let Some(&previous) = time.last() {
                if t <= previous {
                    return Err(IoError::NonIncreasingTime {
                        path: path.into(),
                        line,
                        column: spec.time_col + 1,
                        time: t,
                        previous,
                    });
                }
                if t - previous < MIN_TIME_STEP {
                    return Err(IoError::TimeStep {
                        path: path.into(),
                        line,
                        column: spec.time_col + 1,
                        step: t - previous,
                        previous,
                        min: MIN_TIME_STEP,
                    });
                }
            }
            time.push(t);
            for ((c, v), s) in columns.iter_mut().zip(values).zip(&spec.scale) {
                c.push(v * s);
            }
            Ok(())
        },
    )?;
    if time.is_empty() {
        return Err(IoError::Empty {
            path: path.into(),
            what: format!("a header on line {} but no data rows", spec.header_line),
        });
    }
    let mut names = Vec::with_capacity(ncol - 1);
    let mut cols = Vec::with_capacity(ncol - 1);
    for (j, (n, c)) in spec.labels.into_iter().zip(columns).enumerate() {
        if j != spec.time_col {
            names.push(n);
            cols.push(c);
        }
    }
    Ok(MotionTable {
        names,
        time,
        columns: cols,
    })
}

/// Checks labels (non-empty, unique) and finds the time column.
fn check_labels(
    path: &str,
    line: usize,
    labels: &[String],
    opts: &ReadOptions,
    first_is_default: bool,
) -> Result<usize, IoError> {
    // Hashed: a header of a million columns is checked in linear time.
    let mut seen: std::collections::HashMap<&str, usize> = std::collections::HashMap::new();
    for (j, l) in labels.iter().enumerate() {
        if l.is_empty() {
            return Err(IoError::Header {
                path: path.into(),
                line,
                message: format!("column {} has an empty name", j + 1),
            });
        }
        if let Some(k) = seen.insert(l.as_str(), j) {
            return Err(IoError::Header {
                path: path.into(),
                line,
                message: format!("columns {} and {} are both named `{l}`", k + 1, j + 1),
            });
        }
    }
    let wanted = opts.time_column.as_deref().unwrap_or("time");
    let wanted_stripped = split_unit(wanted).0;
    if let Some(j) = labels
        .iter()
        .position(|l| l.eq_ignore_ascii_case(&wanted_stripped) || l.eq_ignore_ascii_case(wanted))
    {
        return Ok(j);
    }
    if opts.time_column.is_none() && first_is_default {
        return Ok(0);
    }
    Err(IoError::MissingTime {
        path: path.into(),
        line,
        wanted: wanted.into(),
        columns: labels.join(", "),
    })
}

/// A CSV table as written, before units or a time column are interpreted (see
/// [`parse_csv_raw`]).
#[derive(Debug, Clone, PartialEq)]
pub struct RawTable {
    /// 1-based line of the header.
    pub header_line: usize,
    /// The header's fields, trimmed of spaces and double quotes, units kept
    /// (`hip_flexion_r_deg`).
    pub header: Vec<String>,
    /// The data rows: 1-based line and one finite number per header field, as written (no
    /// unit conversion). May be empty.
    pub rows: Vec<(usize, Vec<f64>)>,
}

/// The CSV header read from `lines` (which are left after it): its line and its fields
/// (trimmed of spaces and double quotes).
fn csv_header<'a>(
    lines: &mut impl Iterator<Item = (usize, &'a str)>,
    path: &str,
) -> Result<(usize, Vec<String>), IoError> {
    let (header_line, header) =
        lines
            .by_ref()
            .find(|(_, l)| !skip_line(l))
            .ok_or_else(|| IoError::Empty {
                path: path.into(),
                what: "no header line".into(),
            })?;
    let fields = header
        .split(',')
        .map(|f| f.trim().trim_matches('"').to_string())
        .collect();
    Ok((header_line, fields))
}

/// Reads CSV text as a header and rows of numbers, with the CSV rules of [`parse_csv`]
/// (blank and `#` lines skipped, the first other line is the header, rows as long as the
/// header, finite numbers) but without units, a time column or a minimum number of rows or
/// columns. `path` names the source in errors.
///
/// # Errors
/// [`IoError`] for a missing or bad header, a row with the wrong field count or a field that is
/// not a finite number (line and column named).
pub fn parse_csv_raw(text: &str, path: &str) -> Result<RawTable, IoError> {
    let mut lines = numbered_lines(text);
    let (header_line, header) = csv_header(&mut lines, path)?;
    let mut rows = Vec::new();
    number_rows(
        path,
        header_line,
        &header,
        lines,
        Separator::Comma,
        |line, values| {
            rows.push((line, values.to_vec()));
            Ok(())
        },
    )?;
    Ok(RawTable {
        header_line,
        header,
        rows,
    })
}

/// Parses CSV text (see the module docs); `path` names the source in errors.
///
/// # Errors
/// [`IoError`] for a missing or bad header, a missing time column, a row with the wrong field
/// count, a field that is not a finite number, or times that do not increase (line and column
/// named).
pub fn parse_csv(text: &str, path: &str, opts: &ReadOptions) -> Result<MotionTable, IoError> {
    let mut lines = numbered_lines(text);
    let (header_line, fields) = csv_header(&mut lines, path)?;
    let mut labels = Vec::new();
    let mut scale = Vec::new();
    for field in &fields {
        let (name, unit) = split_unit(field);
        scale.push(if is_degrees(&unit) {
            std::f64::consts::PI / 180.0
        } else {
            1.0
        });
        labels.push(name);
    }
    if labels.len() < 2 {
        return Err(IoError::Header {
            path: path.into(),
            line: header_line,
            message: format!(
                "the header has {} column(s); a time column and at least one joint column are needed",
                labels.len()
            ),
        });
    }
    let time_col = check_labels(path, header_line, &labels, opts, true)?;
    scale[time_col] = 1.0;
    let spec = TableSpec {
        path,
        header_line,
        labels,
        scale,
        time_col,
        rows_hint: 0,
    };
    parse_rows(spec, lines, Separator::Comma)
}

/// Parses OpenSim `.mot`/`.sto` text (see the module docs); `path` names the source in errors.
///
/// # Errors
///
/// [`IoError`] for a missing `endheader`, a bad column header, a row with the wrong field
/// count, a field that is not a finite number, or times that do not increase (line and column
/// named).
pub fn parse_mot(text: &str, path: &str, opts: &ReadOptions) -> Result<MotionTable, IoError> {
    parse_storage_with(text, path, opts, true).map(|s| s.table)
}

/// An OpenSim storage file as OpenSim's `Storage` holds it: the numbers as written (no unit
/// conversion), with the header's title and `inDegrees` flag.
#[derive(Debug, Clone, PartialEq)]
pub struct StorageFile {
    /// The first header line (OpenSim's storage name).
    pub title: String,
    /// The header's `inDegrees=yes` (absent: `false`).
    pub in_degrees: bool,
    /// Time and columns, unconverted.
    pub table: MotionTable,
}

/// Parses OpenSim `.mot`/`.sto` text keeping the values as written (see [`StorageFile`]); the
/// layout rules and errors are [`parse_mot`]'s.
///
/// # Errors
/// Those of [`parse_mot`].
pub fn parse_storage(text: &str, path: &str) -> Result<StorageFile, IoError> {
    parse_storage_with(text, path, &ReadOptions::default(), false)
}

/// Reads an OpenSim `.mot`/`.sto` file keeping the values as written ([`parse_storage`]).
///
/// # Errors
/// [`IoError::Io`] when the file cannot be read, [`IoError::TooLarge`] above
/// [`MAX_MOTION_BYTES`], and those of [`parse_mot`].
pub fn read_storage(path: &Path) -> Result<StorageFile, IoError> {
    parse_storage(&read_text(path)?, &path.display().to_string())
}

fn parse_storage_with(
    text: &str,
    path: &str,
    opts: &ReadOptions,
    convert: bool,
) -> Result<StorageFile, IoError> {
    let mut lines = numbered_lines(text);
    let mut in_degrees = false;
    let mut title: Option<String> = None;
    // `nRows=` and `nColumns=` as declared, with their lines (checked against the data).
    let mut declared_rows: Option<(usize, usize)> = None;
    let mut declared_columns: Option<(usize, usize)> = None;
    let mut last_line = 0;
    let mut found_end = false;
    for (line, l) in lines.by_ref() {
        last_line = line;
        let t = l.trim();
        if title.is_none() {
            title = Some(t.to_string());
        }
        if t.eq_ignore_ascii_case("endheader") {
            found_end = true;
            break;
        }
        if let Some((k, v)) = t.split_once('=') {
            let count = |what: &str| -> Result<usize, IoError> {
                v.trim().parse().map_err(|_| IoError::Header {
                    path: path.into(),
                    line,
                    message: format!("{what} must be a count, not `{}`", v.trim()),
                })
            };
            if k.trim().eq_ignore_ascii_case("nRows") {
                declared_rows = Some((count("nRows")?, line));
            } else if k.trim().eq_ignore_ascii_case("nColumns") {
                declared_columns = Some((count("nColumns")?, line));
            }
            if k.trim().eq_ignore_ascii_case("inDegrees") {
                in_degrees = match v.trim().to_ascii_lowercase().as_str() {
                    "yes" | "true" => true,
                    "no" | "false" => false,
                    other => {
                        return Err(IoError::Header {
                            path: path.into(),
                            line,
                            message: format!("inDegrees must be `yes` or `no`, not `{other}`"),
                        })
                    }
                };
            }
        }
    }
    if !found_end {
        if last_line == 0 {
            return Err(IoError::Empty {
                path: path.into(),
                what: "the file is empty".into(),
            });
        }
        return Err(IoError::Header {
            path: path.into(),
            line: last_line,
            message: "no `endheader` line: not an OpenSim .mot/.sto file".into(),
        });
    }
    let (header_line, header) = lines
        .by_ref()
        .find(|(_, l)| !l.trim().is_empty())
        .ok_or_else(|| IoError::Empty {
            path: path.into(),
            what: format!("no column labels after `endheader` (line {last_line})"),
        })?;
    let labels: Vec<String> = if header.contains('\t') {
        header
            .trim()
            .split('\t')
            .map(|s| s.trim().to_string())
            .collect()
    } else {
        header.split_whitespace().map(str::to_string).collect()
    };
    if labels.len() < 2 {
        return Err(IoError::Header {
            path: path.into(),
            line: header_line,
            message: format!(
                "{} column label(s); `time` and at least one data column are needed",
                labels.len()
            ),
        });
    }
    if let Some((n, line)) = declared_columns {
        if n != labels.len() {
            return Err(IoError::Header {
                path: path.into(),
                line,
                message: format!(
                    "nColumns={n}, but the column labels (line {header_line}) name {}",
                    labels.len()
                ),
            });
        }
    }
    let time_col = check_labels(path, header_line, &labels, opts, false)?;
    let scale = labels
        .iter()
        .enumerate()
        .map(|(j, l)| {
            let translation = l.ends_with("_tx") || l.ends_with("_ty") || l.ends_with("_tz");
            if convert && in_degrees && j != time_col && !translation {
                std::f64::consts::PI / 180.0
            } else {
                1.0
            }
        })
        .collect();
    // A row holds at least two bytes per field, so a false `nRows` cannot reserve more than
    // the text could fill.
    let rows_hint = declared_rows.map_or(0, |(n, _)| n.min(text.len() / (2 * labels.len())));
    let spec = TableSpec {
        path,
        header_line,
        labels,
        scale,
        time_col,
        rows_hint,
    };
    let table = parse_rows(spec, lines, Separator::Whitespace)?;
    if let Some((n, line)) = declared_rows {
        if n != table.len() {
            return Err(IoError::Header {
                path: path.into(),
                line,
                message: format!("nRows={n}, but the file has {} data rows", table.len()),
            });
        }
    }
    Ok(StorageFile {
        title: title.unwrap_or_default(),
        in_degrees,
        table,
    })
}

/// Parses a column map (`file_column,joint_name` per line); `path` names the source in errors.
///
/// # Errors
///
/// [`IoError`] for a line that is not `file_column joint_name` or a column mapped twice (line
/// named).
pub fn parse_map(text: &str, path: &str) -> Result<ColumnMap, IoError> {
    let mut entries: Vec<MapEntry> = Vec::new();
    // Lines of the columns and joints mapped so far (hashed: linear in the file).
    let mut columns_at: std::collections::HashMap<String, usize> = Default::default();
    let mut joints_at: std::collections::HashMap<String, usize> = Default::default();
    let mut first = true;
    for (line, l) in numbered_lines(text) {
        if skip_line(l) {
            continue;
        }
        let fields: Vec<&str> = l.split(',').map(|f| f.trim().trim_matches('"')).collect();
        let is_first = std::mem::replace(&mut first, false);
        if is_first
            && fields.len() == 2
            && fields[0].eq_ignore_ascii_case("file_column")
            && fields[1].eq_ignore_ascii_case("joint_name")
        {
            continue;
        }
        let err = |message: String| IoError::Map {
            path: path.into(),
            line,
            message,
        };
        if fields.len() != 2 {
            return Err(err(format!(
                "expected 2 fields `file_column,joint_name`, found {}",
                fields.len()
            )));
        }
        if fields[0].is_empty() || fields[1].is_empty() {
            return Err(err("empty column or joint name".into()));
        }
        if let Some(p) = columns_at.get(fields[0]) {
            return Err(err(format!(
                "column `{}` is already mapped on line {p}",
                fields[0]
            )));
        }
        if let Some(p) = joints_at.get(fields[1]) {
            return Err(err(format!(
                "joint `{}` is already mapped on line {p}",
                fields[1]
            )));
        }
        columns_at.insert(fields[0].to_string(), line);
        joints_at.insert(fields[1].to_string(), line);
        entries.push(MapEntry {
            file_column: fields[0].into(),
            joint_name: fields[1].into(),
            line,
        });
    }
    if entries.is_empty() {
        return Err(IoError::Empty {
            path: path.into(),
            what: "the column map has no entries".into(),
        });
    }
    Ok(ColumnMap {
        path: path.into(),
        entries,
    })
}

/// Formats `v` so that it parses back to the same `f64`, without exponents for ordinary sizes.
fn push_number(s: &mut String, v: f64) {
    let a = v.abs();
    if v == 0.0 || (1e-4..1e15).contains(&a) || !v.is_finite() {
        let _ = write!(s, "{v}");
    } else {
        let _ = write!(s, "{v:e}");
    }
}

/// Writes columns as CSV with a header `name [unit]` (just `name` for an empty unit). All
/// columns must have the same length; names must not contain commas, quotes or line breaks.
///
/// # Errors
///
/// [`IoError`] when the writer fails.
pub fn write_csv<W: Write>(mut out: W, columns: &[OutputColumn<'_>]) -> Result<(), IoError> {
    let rows = columns.first().map_or(0, |c| c.values.len());
    for c in columns {
        if c.values.len() != rows {
            return Err(IoError::InvalidTable(format!(
                "column `{}` has {} values but `{}` has {rows}",
                c.name,
                c.values.len(),
                columns[0].name
            )));
        }
        if c.name.is_empty()
            || c.name.contains([',', '"', '\n', '\r'])
            || c.unit.contains([',', '"', '\n', '\r', '[', ']'])
        {
            return Err(IoError::InvalidTable(format!(
                "column name `{}` or unit `{}` is empty or contains a comma, quote, bracket or line break",
                c.name, c.unit
            )));
        }
    }
    let mut s = String::new();
    for (j, c) in columns.iter().enumerate() {
        if j > 0 {
            s.push(',');
        }
        s.push_str(c.name);
        if !c.unit.is_empty() {
            let _ = write!(s, " [{}]", c.unit);
        }
    }
    s.push('\n');
    for i in 0..rows {
        for (j, c) in columns.iter().enumerate() {
            if j > 0 {
                s.push(',');
            }
            push_number(&mut s, c.values[i]);
        }
        s.push('\n');
    }
    let io = |source| IoError::Io {
        path: "<output>".into(),
        source,
    };
    out.write_all(s.as_bytes()).map_err(io)?;
    out.flush().map_err(io)
}

/// [`write_csv`] to a file (created or truncated).
///
/// # Errors
///
/// [`IoError`] when the file cannot be created or written, or the columns' lengths differ.
pub fn write_csv_file(path: &Path, columns: &[OutputColumn<'_>]) -> Result<(), IoError> {
    let file = std::fs::File::create(path).map_err(|source| IoError::Io {
        path: path.display().to_string(),
        source,
    })?;
    write_csv(std::io::BufWriter::new(file), columns).map_err(|e| match e {
        IoError::Io { source, .. } => IoError::Io {
            path: path.display().to_string(),
            source,
        },
        other => other,
    })
}

/// Writes a table as an OpenSim storage file (`.sto`/`.mot`, version 1, tab-separated):
/// `time` then the table's columns. With `in_degrees` every column except `time` and the
/// translations (`*_tx`, `*_ty`, `*_tz`) is converted from radians to degrees and the header says
/// `inDegrees=yes`, which is the convention [`parse_mot`] reads back. Column names must not
/// contain tabs or line breaks.
///
/// # Errors
/// [`IoError::InvalidTable`] for a table that cannot be written (ragged or non-finite),
/// [`IoError::Io`] when writing fails.
pub fn write_sto<W: Write>(
    mut out: W,
    table: &MotionTable,
    name: &str,
    in_degrees: bool,
) -> Result<(), IoError> {
    let rows = table.time.len();
    if table.names.len() != table.columns.len() {
        return Err(IoError::InvalidTable(format!(
            "{} names for {} columns",
            table.names.len(),
            table.columns.len()
        )));
    }
    for (n, c) in table.names.iter().zip(&table.columns) {
        if n.is_empty() || n.contains(['\t', '\n', '\r', ' ']) {
            return Err(IoError::InvalidTable(format!(
                "column name `{n}` is empty or contains whitespace"
            )));
        }
        if c.len() != rows {
            return Err(IoError::InvalidTable(format!(
                "column `{n}` has {} values but time has {rows}",
                c.len()
            )));
        }
    }
    let title = if name.trim().is_empty() {
        "motion"
    } else {
        name.trim()
    };
    let mut s = String::new();
    let _ = write!(
        s,
        "{title}\nversion=1\nnRows={rows}\nnColumns={}\ninDegrees={}\nendheader\ntime",
        table.names.len() + 1,
        if in_degrees { "yes" } else { "no" }
    );
    let scale: Vec<f64> = table
        .names
        .iter()
        .map(|n| {
            let translation = n.ends_with("_tx") || n.ends_with("_ty") || n.ends_with("_tz");
            if in_degrees && !translation {
                180.0 / std::f64::consts::PI
            } else {
                1.0
            }
        })
        .collect();
    for n in &table.names {
        s.push('\t');
        s.push_str(n);
    }
    s.push('\n');
    for i in 0..rows {
        push_number(&mut s, table.time[i]);
        for (c, k) in table.columns.iter().zip(&scale) {
            s.push('\t');
            push_number(&mut s, c[i] * k);
        }
        s.push('\n');
    }
    let io = |source| IoError::Io {
        path: "<output>".into(),
        source,
    };
    out.write_all(s.as_bytes()).map_err(io)?;
    out.flush().map_err(io)
}

/// Writes a table to a file: `.sto`/`.mot` (case-insensitive) as OpenSim storage
/// ([`write_sto`]), anything else as CSV ([`MotionTable::write_csv`]).
///
/// # Errors
/// [`IoError::Io`] when the file cannot be created or written, and those of the format's
/// writer.
pub fn write_motion(path: &Path, table: &MotionTable, in_degrees: bool) -> Result<(), IoError> {
    let file = std::fs::File::create(path).map_err(|source| IoError::Io {
        path: path.display().to_string(),
        source,
    })?;
    let out = std::io::BufWriter::new(file);
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase());
    let stem = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("motion");
    let r = match ext.as_deref() {
        Some("mot") | Some("sto") => write_sto(out, table, stem, in_degrees),
        _ => table.write_csv(out),
    };
    r.map_err(|e| match e {
        IoError::Io { source, .. } => IoError::Io {
            path: path.display().to_string(),
            source,
        },
        other => other,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_suffixes() {
        assert_eq!(
            split_unit("hip_flexion_r_deg"),
            ("hip_flexion_r".into(), "deg".into())
        );
        assert_eq!(split_unit("knee [rad]"), ("knee".into(), "rad".into()));
        assert_eq!(split_unit("time_s"), ("time".into(), "s".into()));
        assert_eq!(split_unit("tau (N·m)"), ("tau".into(), "N·m".into()));
        assert_eq!(split_unit("pelvis_tx_m"), ("pelvis_tx_m".into(), "".into()));
    }

    #[test]
    fn numbers_round_trip() {
        for v in [0.1, 1e-7, -3.25e20, 123456.789, 0.0, -1.0 / 3.0, 5e-324] {
            let mut s = String::new();
            push_number(&mut s, v);
            assert_eq!(s.parse::<f64>().ok(), Some(v), "{s}");
        }
    }

    /// The fast decimal path returns std's value bit for bit where it applies (every other
    /// text goes to std's parser).
    #[test]
    fn fast_number_parse_is_std_parse() {
        let mut texts: Vec<String> = [
            "0",
            "-0",
            "+0",
            "-0.00000000",
            "0.0017",
            "101.5119767",
            "-47.44870554",
            ".5",
            "5.",
            "-.5",
            ".",
            "-",
            "+",
            "",
            "1.2.3",
            "1e5",
            "1E-5",
            "inf",
            "-infinity",
            "NaN",
            " 1.0",
            "1.0 ",
            "1,0",
            "9007199254740992",
            "9007199254740993",
            "18446744073709551615",
            "1234567890123456789",
            "12345678901234567890",
            "0.0000000000000000000001",
            "0.00000000000000000000001",
            "1.7976931348623157",
            "00000000000000000001.5",
            "0x10",
            "1_000",
            "٣",
            "1.0\u{a0}",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        // Pseudo-random decimals of 1..=20 digits, the point anywhere (a fixed LCG: reproducible).
        let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
        for _ in 0..20_000 {
            x = x.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            let digits = 1 + (x >> 59) as usize % 20;
            let mut s = String::new();
            if x & 1 == 1 {
                s.push('-');
            }
            let point = (x >> 40) as usize % (digits + 1);
            let mut y = x;
            for k in 0..digits {
                if k == point {
                    s.push('.');
                }
                y = y
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1442695040888963407);
                s.push(char::from(b'0' + (y >> 60) as u8 % 10));
            }
            texts.push(s);
        }
        let mut fast = 0;
        for t in &texts {
            if let Some(a) = fast_decimal(t.as_bytes()) {
                let b = t
                    .parse::<f64>()
                    .expect("std parses what the fast path parses");
                assert_eq!(a.to_bits(), b.to_bits(), "{t}: {a} vs {b}");
                fast += 1;
            }
        }
        assert!(fast > 10_000, "the fast path took only {fast} texts");
        for t in ["101.5119767", "-0.00000000", "0.0017", ".5", "5."] {
            assert!(fast_decimal(t.as_bytes()).is_some(), "{t}");
        }
    }

    /// Rows of plain decimals (the fused scanner) read as the same rows written with exponents
    /// (which go through the general row reader): same tables, same errors on the same lines.
    #[test]
    fn fast_rows_read_as_general_rows() {
        let header = "trial\nversion=1\ninDegrees=no\nendheader\ntime\ta\tb\n";
        let bodies = [
            "0.0\t1.5\t-2\n0.1\t.25\t3.\n",
            "0.0 1.5 -2\r\n\r\n  0.1 \t 0.25 3\r\n",
            "0.0\t1.5\t-2\r0.1\t0.25\t3\r",
            "0.0\t1.5\t-2\n# note\n\n   \n0.1\t0.25\t3",
            "0.0\t1.5\t-2\n0.1\t0.25\n",
            "0.0\t1.5\t-2\n0.1\t0.25\t3\t4\n",
            "0.0\t1.5\t-2\n0.1\t0.2.5\t3\n",
            "0.0\t1.5\t-2\n0.1\t-\t3\n",
            "0.1\t1.5\t-2\n0.0\t0.25\t3\n",
            "0.0\t1.5\t-2\n0.1\t0.25\t3\x0C\n",
        ];
        let with_exponents = |body: &str| -> String {
            body.split_inclusive(|c: char| c.is_ascii_whitespace())
                .map(|f| {
                    let t = f.trim_end_matches(|c: char| c.is_ascii_whitespace());
                    let end = &f[t.len()..];
                    if t.parse::<f64>().is_ok() {
                        format!("{t}e0{end}")
                    } else {
                        f.to_string()
                    }
                })
                .collect()
        };
        for body in bodies {
            let slow = with_exponents(body);
            assert_ne!(slow, body);
            let a = parse_storage(&format!("{header}{body}"), "f.sto");
            let b = parse_storage(&format!("{header}{slow}"), "f.sto");
            match (a, b) {
                (Ok(a), Ok(b)) => assert_eq!(a, b, "{body:?}"),
                (Err(a), Err(b)) => assert_eq!(
                    a.to_string().replace("e0", ""),
                    b.to_string().replace("e0", ""),
                    "{body:?}"
                ),
                (a, b) => panic!("{body:?}: {a:?} vs {b:?}"),
            }
        }
    }

    #[test]
    fn sto_round_trip() {
        let table = MotionTable {
            names: vec!["hip_flexion_r".into(), "pelvis_tx".into()],
            time: vec![0.0, 0.01, 0.02],
            columns: vec![vec![0.1, -0.25, 1.0 / 3.0], vec![0.5, 0.51, 0.52]],
        };
        for deg in [false, true] {
            let mut buf = Vec::new();
            write_sto(&mut buf, &table, "trial", deg).expect("write");
            let text = String::from_utf8(buf).expect("utf8");
            let back = parse_mot(&text, "trial.sto", &ReadOptions::default()).expect("read");
            assert_eq!(back.names, table.names);
            assert_eq!(back.time, table.time);
            for (a, b) in back
                .columns
                .iter()
                .flatten()
                .zip(table.columns.iter().flatten())
            {
                // Radians are exact; degrees go through one multiplication and one division.
                assert!((a - b).abs() <= 4.0 * f64::EPSILON * b.abs(), "{a} vs {b}");
            }
        }
    }
}
