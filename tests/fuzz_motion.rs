//! Mutation fuzzing of the motion readers inside `cargo test` (the space the cargo-fuzz target
//! `fuzz/fuzz_targets/motion_readers.rs` explores with coverage guidance): valid CSV, OpenSim
//! `.mot`/`.sto` and column-map texts are mutated (numbers replaced by hostile text, ranges
//! deleted or duplicated, separators, line ends, header keys and unit suffixes inserted, lines
//! swapped) and every reader must return either a table that keeps its invariants (finite,
//! strictly increasing times; every column as long, finite and uniquely named) and survives a
//! write-and-read round trip, or an error with a message. Never a panic.
//!
//! Cases: 5,000 per reader by default; set `GAIT_DYN_FUZZ_CASES` for more (or fewer).

mod common;

use common::{mutate, Rng};
use gait_dyn::io::{self, MotionTable, OutputColumn, ReadOptions};
use proptest::prelude::*;

/// A CSV motion with the header forms the reader interprets: a unit in brackets, a `_deg`
/// suffix (converted to radians), parentheses, spaces and quotes.
const CSV: &str = "time,hip_flexion_r_deg,knee_angle_r [rad],\"ankle (deg)\", pelvis_tx\n\
0,10,0.1,5,0.5\n\
0.01,11,0.12,5.5,0.51\n\
0.02,12.5,0.15,6,0.52\n\
0.03,13,0.16,6.25,0.53\n\
0.04,12,0.14,6.5,0.54\n\
0.05,11.5,0.13,6,0.55\n";

/// An OpenSim coordinates file in degrees.
const MOT: &str = "Coordinates\n\
version=1\n\
nRows=5\n\
nColumns=4\n\
inDegrees=yes\n\
\n\
Units are S.I. units (second, meters, Newtons, ...)\n\
endheader\n\
time\thip_flexion_r\tknee_angle_r\tpelvis_ty\n\
0.000\t10.0\t-5.0\t0.95\n\
0.010\t10.5\t-5.5\t0.951\n\
0.020\t11.0\t-6.0\t0.952\n\
0.030\t11.5\t-6.5\t0.953\n\
0.040\t12.0\t-7.0\t0.954\n";

/// A column map.
const MAP: &str = "file_column,joint_name\n\
hip_flexion_r,hip\n\
knee_angle_r_deg,knee\n\
# a comment\n\
ankle,ankle\n";

/// Text a mutated number may become.
const HOSTILE_NUMBERS: &[&str] = &[
    "nan",
    "NaN",
    "inf",
    "-inf",
    "infinity",
    "1e309",
    "-1e309",
    "1e-320",
    "1e-300",
    "1e308",
    "-0",
    "0",
    "",
    " ",
    "1 2",
    "1,2",
    "\"1\"",
    "0x10",
    "1e",
    "--1",
    "+",
    "1_000",
    "٣",
    "99999999999999999999999999999999999999999999999999999999999999999999999999999999999",
];

/// Text a mutation may insert.
const SNIPPETS: &[&str] = &[
    ",",
    ",,",
    "\t",
    "\n",
    "\r",
    "\r\n",
    "\n\n",
    " ",
    "\"",
    "#",
    "\u{0}",
    "\u{FEFF}",
    "é",
    "endheader\n",
    "inDegrees=yes\n",
    "inDegrees=no\n",
    "inDegrees=maybe\n",
    "nRows=1000000000\n",
    "nRows=-1\n",
    "nColumns=0\n",
    "nColumns=99999999999999999999\n",
    "time",
    "time,",
    "time_s",
    "Time",
    "_deg",
    " [deg]",
    "(rad)",
    "[",
    "]",
    "file_column,joint_name\n",
    "hip,hip\n",
    "0,1,2,3,4\n",
    "0.005,1,1,1,1\n",
    "1e-300,0,0,0,0\n",
];

/// One random mutation of `s`, driven by `r`.
fn mutate(s: &str, op: u8, r: &mut Rng) -> String {
    let b = s.as_bytes();
    let out: Vec<u8>;
    match op % 7 {
        0 | 1 => match mutate::replace_number(b, HOSTILE_NUMBERS, r) {
            Some(v) => out = v,
            None => return s.to_string(),
        },
        2 => out = mutate::delete_range(b, 40, r),
        3 => out = mutate::duplicate_range(b, 120, r),
        4 => out = mutate::insert_snippet(b, SNIPPETS, r),
        5 => {
            // Swap two lines (rows out of order, the header after data).
            let mut lines: Vec<&str> = s.split('\n').collect();
            if lines.len() < 2 {
                return s.to_string();
            }
            let (i, j) = (r.below(lines.len()), r.below(lines.len()));
            lines.swap(i, j);
            return lines.join("\n");
        }
        _ => out = mutate::overwrite_byte(b, b",\t\n\r \"=#[]()_-+.e0123456789abcdxyz", r),
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// The invariants every table a reader returns keeps.
fn check_table(t: &MotionTable) -> Result<(), String> {
    if t.names.len() != t.columns.len() {
        return Err(format!(
            "{} names for {} columns",
            t.names.len(),
            t.columns.len()
        ));
    }
    if let Some(k) = t.time.iter().position(|x| !x.is_finite()) {
        return Err(format!("time[{k}] = {} is not finite", t.time[k]));
    }
    if let Some(k) = t.time.windows(2).position(|w| w[1] <= w[0]) {
        return Err(format!("times do not increase at row {}", k + 1));
    }
    for (j, (name, c)) in t.names.iter().zip(&t.columns).enumerate() {
        if c.len() != t.time.len() {
            return Err(format!(
                "column `{name}` has {} of {} rows",
                c.len(),
                t.len()
            ));
        }
        if let Some(k) = c.iter().position(|x| !x.is_finite()) {
            return Err(format!("column `{name}` row {k} is {}", c[k]));
        }
        if name.trim().is_empty() {
            return Err(format!("column {j} has an empty name"));
        }
        if t.names[..j].contains(name) {
            return Err(format!("two columns named `{name}`"));
        }
    }
    Ok(())
}

/// A table written as CSV (when the writer accepts its names) reads back to itself.
fn round_trip(t: &MotionTable) -> Result<(), String> {
    let mut columns = vec![OutputColumn {
        name: "time",
        unit: "s",
        values: &t.time,
    }];
    for (name, c) in t.names.iter().zip(&t.columns) {
        columns.push(OutputColumn {
            name,
            unit: "",
            values: c,
        });
    }
    let mut buf = Vec::new();
    if io::write_csv(&mut buf, &columns).is_err() {
        return Ok(()); // A name the CSV writer refuses (comma, quote, bracket): refused, fine.
    }
    let text = String::from_utf8(buf).map_err(|e| format!("writer wrote non-UTF-8: {e}"))?;
    // The writer's own names may read differently (a name with a unit-like suffix, or one
    // equal to `time`); what must hold is no panic and, when read, the same numbers.
    match io::parse_csv(&text, "round-trip.csv", &ReadOptions::default()) {
        Ok(back) => {
            check_table(&back)?;
            if back.time != t.time {
                return Err("times changed in the round trip".into());
            }
            for (name, c) in t.names.iter().zip(&t.columns) {
                if let Some(b) = back.column(name) {
                    // A `_deg` name is read back as degrees: scaled, not lost.
                    if b != &c[..] && !name.ends_with("_deg") {
                        return Err(format!("column `{name}` changed in the round trip"));
                    }
                }
            }
            Ok(())
        }
        Err(e) if e.to_string().trim().is_empty() => Err("error without a message".into()),
        Err(_) => Ok(()),
    }
}

/// The readers' contract on any text: a table keeping its invariants, or a named error.
fn check(kind: usize, text: &str) -> Result<(), String> {
    let opts = ReadOptions::default();
    let named = |e: &dyn std::fmt::Display| {
        if e.to_string().trim().is_empty() {
            Err("error without a message".to_string())
        } else {
            Ok(())
        }
    };
    match kind {
        0 => match io::parse_csv(text, "m.csv", &opts) {
            Ok(t) => check_table(&t).and_then(|()| round_trip(&t)),
            Err(e) => named(&e),
        },
        1 => match io::parse_mot(text, "m.mot", &opts) {
            Ok(t) => check_table(&t).and_then(|()| round_trip(&t)),
            Err(e) => named(&e),
        },
        2 => match io::parse_map(text, "map.csv") {
            Ok(map) => {
                // A map applied to a valid table: a table keeping its invariants, or an error.
                let base = io::parse_csv(CSV, "m.csv", &opts).map_err(|e| e.to_string())?;
                match base.apply_map(&map) {
                    Ok(t) => check_table(&t),
                    Err(e) => named(&e),
                }
            }
            Err(e) => named(&e),
        },
        _ => match io::parse_csv_raw(text, "m.csv") {
            Ok(raw) => {
                for (line, row) in &raw.rows {
                    if row.len() != raw.header.len() {
                        return Err(format!(
                            "line {line}: {} fields for the header's {}",
                            row.len(),
                            raw.header.len()
                        ));
                    }
                    if row.iter().any(|x| !x.is_finite()) {
                        return Err(format!("line {line}: a non-finite number"));
                    }
                }
                Ok(())
            }
            Err(e) => named(&e),
        },
    }
}

fn base(kind: usize) -> &'static str {
    match kind {
        1 => MOT,
        2 => MAP,
        _ => CSV,
    }
}

fn cases() -> u32 {
    std::env::var("GAIT_DYN_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(5_000)
}

#[test]
fn every_base_text_reads() {
    let opts = ReadOptions::default();
    let csv = io::parse_csv(CSV, "m.csv", &opts).expect("base CSV");
    assert_eq!(csv.len(), 6);
    assert_eq!(
        csv.names,
        ["hip_flexion_r", "knee_angle_r", "ankle", "pelvis_tx"]
    );
    // Degrees converted by the `_deg` suffix and the `(deg)` unit, radians kept.
    assert!((csv.columns[0][0] - 10f64.to_radians()).abs() < 1e-15);
    assert!((csv.columns[2][0] - 5f64.to_radians()).abs() < 1e-15);
    assert_eq!(csv.columns[1][0], 0.1);
    let mot = io::parse_mot(MOT, "m.mot", &opts).expect("base .mot");
    assert_eq!(mot.len(), 5);
    assert!((mot.columns[0][4] - 12f64.to_radians()).abs() < 1e-15);
    io::parse_map(MAP, "map.csv").expect("base map");
    for kind in 0..4 {
        check(kind, base(kind)).expect("base text passes the checks");
    }
}

/// The mutations reach both outcomes for each reader (otherwise the fuzzing proves little).
#[test]
fn mutations_reach_tables_and_errors() {
    let opts = ReadOptions::default();
    let mut r = Rng::new(11);
    for kind in 0..3 {
        let (mut ok, mut err) = (0, 0);
        for i in 0..1_000u64 {
            let text = mutate(base(kind), (i % 7) as u8, &mut r);
            let good = match kind {
                0 => io::parse_csv(&text, "m.csv", &opts).is_ok(),
                1 => io::parse_mot(&text, "m.mot", &opts).is_ok(),
                _ => io::parse_map(&text, "map.csv").is_ok(),
            };
            if good {
                ok += 1;
            } else {
                err += 1;
            }
        }
        assert!(ok > 50 && err > 50, "reader {kind}: ok {ok}, err {err}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mutated_motion_files_never_panic(
        kind in 0usize..4,
        ops in prop::collection::vec((any::<u8>(), any::<u64>()), 1..5),
    ) {
        let mut text = base(kind).to_string();
        for (op, seed) in ops {
            text = mutate(&text, op, &mut Rng::new(seed));
        }
        if let Err(why) = check(kind, &text) {
            prop_assert!(false, "reader {kind}: {why}\n--- input ---\n{text:?}");
        }
    }
}
