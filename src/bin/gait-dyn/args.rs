//! The command line: exit codes, [`CliError`], and the hand-written argument parser (no dependency).

use nalgebra::Vector3;
use std::collections::HashMap;

/// Bad command line.
pub const EXIT_USAGE: i32 = 2;

/// An input file is unreadable or malformed.
pub const EXIT_INPUT: i32 = 3;

/// The computation failed numerically.
pub const EXIT_NUMERIC: i32 = 4;

/// The output could not be written.
pub const EXIT_OUTPUT: i32 = 5;

/// An error with its exit code.
#[derive(Debug)]
pub struct CliError {
    /// Exit code (one of the `EXIT_*` constants).
    pub code: i32,
    /// Message for stderr.
    pub message: String,
}

pub(crate) fn usage(message: impl Into<String>) -> CliError {
    CliError {
        code: EXIT_USAGE,
        message: format!("{} (see gait-dyn --help)", message.into()),
    }
}

pub(crate) fn input(message: impl Into<String>) -> CliError {
    CliError {
        code: EXIT_INPUT,
        message: message.into(),
    }
}

pub(crate) fn numeric(message: impl Into<String>) -> CliError {
    CliError {
        code: EXIT_NUMERIC,
        message: message.into(),
    }
}

/// Writes `text` to standard output, flushed; a closed pipe or a full disk is
/// [`EXIT_OUTPUT`], never a panic (`print!` panics on a write error).
pub(crate) fn emit(text: &str) -> Result<(), CliError> {
    use std::io::Write as _;
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(|e| CliError {
            code: EXIT_OUTPUT,
            message: format!("cannot write output: {e}"),
        })
}

/// Options that may be given more than once (each occurrence adds one); any other option given
/// twice is refused, naming it, rather than one value being silently dropped.
const REPEATABLE: &[&str] = &["force", "lock"];

/// Parsed options of one subcommand.
pub(crate) struct Args {
    pub(crate) positional: Vec<String>,
    values: HashMap<&'static str, Vec<String>>,
    flags: Vec<&'static str>,
}

impl Args {
    pub(crate) fn one(&self, name: &str) -> Option<&str> {
        self.values
            .get(name)
            .and_then(|v| v.last())
            .map(String::as_str)
    }
    pub(crate) fn all(&self, name: &str) -> &[String] {
        self.values.get(name).map_or(&[], |v| v.as_slice())
    }
    pub(crate) fn flag(&self, name: &str) -> bool {
        self.flags.contains(&name)
    }
}

/// Parses `args` for a subcommand accepting `valued` options (which take a value, as
/// `--opt v` or `--opt=v`) and `flags`. `-o` is `--output`.
pub(crate) fn parse(
    command: &str,
    args: &[String],
    valued: &[&'static str],
    flags: &[&'static str],
) -> Result<Args, CliError> {
    let mut out = Args {
        positional: Vec::new(),
        values: HashMap::new(),
        flags: Vec::new(),
    };
    let mut i = 0;
    let mut only_positional = false;
    while i < args.len() {
        let a = &args[i];
        i += 1;
        if only_positional || !a.starts_with('-') || a == "-" || is_number(a) {
            out.positional.push(a.clone());
            continue;
        }
        if a == "--" {
            only_positional = true;
            continue;
        }
        let (key, inline) = match a.split_once('=') {
            Some((k, v)) => (k, Some(v.to_string())),
            None => (a.as_str(), None),
        };
        let key = if key == "-o" { "--output" } else { key };
        let name = key.trim_start_matches('-');
        if let Some(&v) = valued.iter().find(|&&v| v == name) {
            let value = match inline {
                Some(x) => x,
                None => {
                    let Some(x) = args.get(i) else {
                        return Err(usage(format!("{command}: option {key} needs a value")));
                    };
                    i += 1;
                    x.clone()
                }
            };
            let given = out.values.entry(v).or_default();
            if !given.is_empty() && !REPEATABLE.contains(&v) {
                return Err(usage(format!(
                    "{command}: option --{v} given twice (`{}` and `{value}`); give it once",
                    given[0]
                )));
            }
            given.push(value);
        } else if let Some(&f) = flags.iter().find(|&&f| f == name) {
            if inline.is_some() {
                return Err(usage(format!("{command}: option {key} takes no value")));
            }
            if out.flags.contains(&f) {
                return Err(usage(format!("{command}: option --{f} given twice")));
            }
            out.flags.push(f);
        } else {
            return Err(usage(format!("{command}: unknown option {a}")));
        }
    }
    Ok(out)
}

pub(crate) fn is_number(s: &str) -> bool {
    s.parse::<f64>().is_ok()
}

pub(crate) fn wants_help(args: &[String]) -> bool {
    args.iter()
        .take_while(|a| *a != "--")
        .any(|a| a == "-h" || a == "--help")
}

pub(crate) fn parse_vec3(what: &str, text: &str) -> Result<Vector3<f64>, CliError> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(usage(format!(
            "{what} `{text}` needs three comma-separated numbers"
        )));
    }
    let mut v = Vector3::zeros();
    for (k, p) in parts.iter().enumerate() {
        v[k] = parse_finite(what, p)?;
    }
    Ok(v)
}

pub(crate) fn parse_finite(what: &str, text: &str) -> Result<f64, CliError> {
    match text.trim().parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        _ => Err(usage(format!("{what}: `{text}` is not a finite number"))),
    }
}
