//! Coverage-guided fuzzing of the motion readers: any bytes → `parse_csv`, `parse_mot`,
//! `parse_map`, `parse_csv_raw` (the first byte picks the reader, as `read_motion` picks by
//! extension; the second the time-column option) must return a table that keeps its invariants
//! — finite, strictly increasing times; every column as long as the time column, finite and
//! uniquely named — or an error with a message; never panic. A parsed map is applied to a valid
//! table under the same contract. Run: `cargo fuzz run -s none motion_readers` (docs/fuzzing.md).
#![no_main]

use gait_dyn::io::{self, MotionTable, ReadOptions};
use libfuzzer_sys::fuzz_target;

const BASE_CSV: &str = "time,hip_flexion_r_deg,knee_angle_r\n0,10,0.1\n0.01,11,0.12\n0.02,12,0.15\n";

fn check_table(t: &MotionTable) {
    assert_eq!(t.names.len(), t.columns.len(), "names and columns");
    assert!(t.time.iter().all(|x| x.is_finite()), "non-finite time");
    assert!(t.time.windows(2).all(|w| w[1] > w[0]), "times not increasing");
    for (j, (name, c)) in t.names.iter().zip(&t.columns).enumerate() {
        assert_eq!(c.len(), t.time.len(), "column `{name}` length");
        assert!(c.iter().all(|x| x.is_finite()), "column `{name}` not finite");
        assert!(!name.trim().is_empty(), "empty column name");
        assert!(!t.names[..j].contains(name), "duplicate column `{name}`");
    }
}

fn named(e: &dyn std::fmt::Display) {
    assert!(!e.to_string().trim().is_empty(), "error without a message");
}

fuzz_target!(|data: &[u8]| {
    let [kind, time, rest @ ..] = data else {
        return;
    };
    let text = String::from_utf8_lossy(rest);
    let opts = ReadOptions {
        time_column: match time % 4 {
            0 => None,
            1 => Some("time".into()),
            2 => Some("t".into()),
            _ => Some("time [s]".into()),
        },
    };
    match kind % 4 {
        0 => match io::parse_csv(&text, "fuzz.csv", &opts) {
            Ok(t) => check_table(&t),
            Err(e) => named(&e),
        },
        1 => match io::parse_mot(&text, "fuzz.mot", &opts) {
            Ok(t) => check_table(&t),
            Err(e) => named(&e),
        },
        2 => match io::parse_map(&text, "fuzz_map.csv") {
            Ok(map) => {
                let base = io::parse_csv(BASE_CSV, "base.csv", &ReadOptions::default())
                    .expect("the base table reads");
                match base.apply_map(&map) {
                    Ok(t) => check_table(&t),
                    Err(e) => named(&e),
                }
            }
            Err(e) => named(&e),
        },
        _ => match io::parse_csv_raw(&text, "fuzz.csv") {
            Ok(raw) => {
                for (_, row) in &raw.rows {
                    assert_eq!(row.len(), raw.header.len(), "row length");
                    assert!(row.iter().all(|x| x.is_finite()), "non-finite field");
                }
            }
            Err(e) => named(&e),
        },
    }
});
