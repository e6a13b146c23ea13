//! Motion-file reading (CSV, OpenSim .mot/.sto), column maps and CSV writing, including bad
//! files with the exact line and column at fault.

use gait_dyn::io::{
    parse_csv, parse_map, parse_mot, read_map, read_motion, write_csv, IoError, MotionTable,
    OutputColumn, ReadOptions,
};
use std::f64::consts::PI;

fn opts() -> ReadOptions {
    ReadOptions::default()
}

const DEG: f64 = PI / 180.0;

#[test]
fn csv_with_time_s_and_degree_suffix() {
    // The first rows of data/normal_gait_angles.csv's layout: `cycle` first, then `time_s`.
    let text = "cycle,time_s,hip_flexion_r_deg,knee [rad],pelvis_tx_m\n\
                -0.012151,0.583333,17.74747004,0.5,0.58396944\n\
                \n\
                0.001380,0.600000,17.96969242,0.25,0.58464548\r\n";
    let t = parse_csv(text, "gait.csv", &opts()).unwrap();
    assert_eq!(t.names, ["cycle", "hip_flexion_r", "knee", "pelvis_tx_m"]);
    assert_eq!(t.time, [0.583333, 0.6]);
    assert!((t.column("hip_flexion_r").unwrap()[1] - 17.96969242 * DEG).abs() < 1e-15);
    assert_eq!(t.column("knee").unwrap(), [0.5, 0.25]);
    assert_eq!(t.column("pelvis_tx_m").unwrap()[0], 0.58396944);
}

#[test]
fn csv_time_defaults_to_first_column_or_named() {
    let text = "t,q1\n0,1\n0.5,2\n";
    let t = parse_csv(text, "a.csv", &opts()).unwrap();
    assert_eq!(
        (t.time.clone(), t.names.clone()),
        (vec![0.0, 0.5], vec!["q1".to_string()])
    );
    let o = ReadOptions {
        time_column: Some("q1".into()),
    };
    let t = parse_csv(text, "a.csv", &o).unwrap();
    assert_eq!(t.time, [1.0, 2.0]);
    let o = ReadOptions {
        time_column: Some("seconds".into()),
    };
    match parse_csv(text, "a.csv", &o).unwrap_err() {
        IoError::MissingTime {
            path,
            line,
            wanted,
            columns,
        } => {
            assert_eq!(
                (path.as_str(), line, wanted.as_str()),
                ("a.csv", 1, "seconds")
            );
            assert_eq!(columns, "t, q1");
        }
        e => panic!("{e}"),
    }
}

#[test]
fn csv_bad_number_names_line_and_column() {
    let text = "# comment\ntime,a,b\n0,1,2\n0.1,1,x2\n";
    let e = parse_csv(text, "bad.csv", &opts()).unwrap_err();
    assert_eq!(
        e.to_string(),
        "bad.csv:4: column 3 (`b`): `x2` is not a number"
    );
    match e {
        IoError::BadNumber {
            line,
            column,
            name,
            text,
            ..
        } => {
            assert_eq!(
                (line, column, name.as_str(), text.as_str()),
                (4, 3, "b", "x2")
            )
        }
        e => panic!("{e}"),
    }
}

#[test]
fn csv_ragged_row() {
    let text = "time,a,b\n0,1,2\n\n0.1,1\n";
    match parse_csv(text, "r.csv", &opts()).unwrap_err() {
        IoError::Ragged {
            line,
            expected,
            found,
            header_line,
            ..
        } => {
            assert_eq!((line, expected, found, header_line), (4, 3, 2, 1))
        }
        e => panic!("{e}"),
    }
}

#[test]
fn csv_nan_and_infinity() {
    let text = "time,a\n0,1\n0.1,NaN\n";
    match parse_csv(text, "n.csv", &opts()).unwrap_err() {
        IoError::NonFinite {
            line, column, name, ..
        } => {
            assert_eq!((line, column, name.as_str()), (3, 2, "a"))
        }
        e => panic!("{e}"),
    }
    let text = "time,a\n0,1\ninf,2\n";
    assert!(matches!(
        parse_csv(text, "n.csv", &opts()).unwrap_err(),
        IoError::NonFinite {
            line: 3,
            column: 1,
            ..
        }
    ));
}

#[test]
fn csv_non_increasing_time() {
    let text = "a,time\n1,0\n2,0.1\n3,0.1\n";
    match parse_csv(text, "t.csv", &opts()).unwrap_err() {
        IoError::NonIncreasingTime {
            line,
            column,
            time,
            previous,
            ..
        } => {
            assert_eq!((line, column, time, previous), (4, 2, 0.1, 0.1))
        }
        e => panic!("{e}"),
    }
}

#[test]
fn csv_empty_and_header_only() {
    assert!(matches!(
        parse_csv("", "e.csv", &opts()).unwrap_err(),
        IoError::Empty { .. }
    ));
    assert!(matches!(
        parse_csv("\n# nothing\n\n", "e.csv", &opts()).unwrap_err(),
        IoError::Empty { .. }
    ));
    assert!(matches!(
        parse_csv("time,a\n\n", "e.csv", &opts()).unwrap_err(),
        IoError::Empty { .. }
    ));
    assert!(matches!(
        parse_csv("time\n0\n", "e.csv", &opts()).unwrap_err(),
        IoError::Header { line: 1, .. }
    ));
    assert!(matches!(
        parse_csv("time,a,a\n0,1,2\n", "e.csv", &opts()).unwrap_err(),
        IoError::Header { line: 1, .. }
    ));
}

/// An OpenSim IK output header (as written by OpenSim 4: `inDegrees=yes`, tab-separated).
const MOT: &str = "Coordinates\nversion=1\nnRows=3\nnColumns=4\ninDegrees=yes\n\n\
Units are S.I. units (second, meters, Newtons, ...)\n\
If the header above contains a line with 'inDegrees', this indicates whether rotational values are in degrees (yes) or radians (no).\n\n\
endheader\n\
time\tpelvis_tilt\tpelvis_tx\tknee_angle_r\n\
      0.40000000\t     -6.00000000\t      0.50000000\t     10.00000000\n\
      0.41666667\t     -5.50000000\t      0.51000000\t     12.00000000\n\
      0.43333333\t     -5.00000000\t      0.52000000\t     14.00000000\n";

#[test]
fn mot_in_degrees_converts_rotations_only() {
    let t = parse_mot(MOT, "ik.mot", &opts()).unwrap();
    assert_eq!(t.names, ["pelvis_tilt", "pelvis_tx", "knee_angle_r"]);
    assert_eq!(t.len(), 3);
    assert!((t.time[1] - 0.41666667).abs() < 1e-15);
    assert!((t.column("pelvis_tilt").unwrap()[0] + 6.0 * DEG).abs() < 1e-15);
    assert!((t.column("knee_angle_r").unwrap()[2] - 14.0 * DEG).abs() < 1e-15);
    // Translations stay in metres.
    assert_eq!(t.column("pelvis_tx").unwrap(), [0.5, 0.51, 0.52]);
}

#[test]
fn sto_in_radians_space_separated() {
    let text = "inverse_dynamics\nversion=1\nnRows=2\nnColumns=3\ninDegrees=no\nendheader\n\
                time hip_flexion_r_moment knee_angle_r_moment\n0 1.5 -2\n0.01 1.25 -2.5\n";
    let t = parse_mot(text, "id.sto", &opts()).unwrap();
    assert_eq!(t.names, ["hip_flexion_r_moment", "knee_angle_r_moment"]);
    assert_eq!(t.columns, vec![vec![1.5, 1.25], vec![-2.0, -2.5]]);
}

#[test]
fn mot_bad_files() {
    // Bad number: line 13 is the second data row, column 3 is pelvis_tx.
    let bad = MOT.replace("0.51000000", "0.5l000000");
    match parse_mot(&bad, "ik.mot", &opts()).unwrap_err() {
        IoError::BadNumber {
            line, column, name, ..
        } => {
            assert_eq!((line, column, name.as_str()), (13, 3, "pelvis_tx"))
        }
        e => panic!("{e}"),
    }
    // Ragged row.
    let bad = MOT.replace("\t     14.00000000", "");
    assert!(matches!(
        parse_mot(&bad, "ik.mot", &opts()).unwrap_err(),
        IoError::Ragged {
            line: 14,
            expected: 4,
            found: 3,
            header_line: 11,
            ..
        }
    ));
    // No endheader.
    let bad = MOT.replace("endheader", "end");
    assert!(matches!(
        parse_mot(&bad, "ik.mot", &opts()).unwrap_err(),
        IoError::Header { .. }
    ));
    // Bad inDegrees on line 5.
    let bad = MOT.replace("inDegrees=yes", "inDegrees=maybe");
    assert!(matches!(
        parse_mot(&bad, "ik.mot", &opts()).unwrap_err(),
        IoError::Header { line: 5, .. }
    ));
    // Missing time column (the labels are on line 11).
    let bad = MOT.replace("time\tpelvis", "Time_x\tpelvis");
    assert!(matches!(
        parse_mot(&bad, "ik.mot", &opts()).unwrap_err(),
        IoError::MissingTime { line: 11, .. }
    ));
    // Non-increasing time on line 14.
    let bad = MOT.replace("0.43333333", "0.41666667");
    assert!(matches!(
        parse_mot(&bad, "ik.mot", &opts()).unwrap_err(),
        IoError::NonIncreasingTime {
            line: 14,
            column: 1,
            ..
        }
    ));
    // NaN.
    let bad = MOT.replace("-5.00000000", "nan");
    assert!(matches!(
        parse_mot(&bad, "ik.mot", &opts()).unwrap_err(),
        IoError::NonFinite {
            line: 14,
            column: 2,
            ..
        }
    ));
    assert!(matches!(
        parse_mot("", "e.mot", &opts()).unwrap_err(),
        IoError::Empty { .. }
    ));
}

#[test]
fn column_map_selects_and_renames() {
    let text = "cycle,time_s,hip_flexion_r_deg,knee_angle_r_deg\n0,0,10,20\n0.1,0.1,11,21\n";
    let t = parse_csv(text, "g.csv", &opts()).unwrap();
    let map = parse_map(
        "file_column,joint_name\n# stance knee\nknee_angle_r_deg,st_knee\nhip_flexion_r,st_hip_flex\n",
        "map.csv",
    )
    .unwrap();
    let m = t.apply_map(&map).unwrap();
    assert_eq!(m.names, ["st_knee", "st_hip_flex"]);
    assert!((m.columns[0][1] - 21.0 * DEG).abs() < 1e-15);
    assert_eq!(m.time, t.time);
    // A map naming a column that is not there: the map's line is reported.
    let map = parse_map("knee_angle_r,st_knee\nankle_angle_r,st_ankle\n", "map.csv").unwrap();
    match t.apply_map(&map).unwrap_err() {
        IoError::Map { path, line, .. } => assert_eq!((path.as_str(), line), ("map.csv", 2)),
        e => panic!("{e}"),
    }
    assert!(matches!(
        parse_map("a,b\nc,b\n", "m.csv").unwrap_err(),
        IoError::Map { line: 2, .. }
    ));
    assert!(matches!(
        parse_map("a,b\n\nc\n", "m.csv").unwrap_err(),
        IoError::Map { line: 3, .. }
    ));
}

#[test]
fn write_then_read_round_trips() {
    let table = MotionTable {
        names: vec!["st_knee".into(), "sw_hip".into()],
        time: vec![0.0, 0.1, 0.2],
        columns: vec![vec![0.1, -1e-7, 3.5e20], vec![1.0 / 3.0, 0.0, -2.0]],
    };
    let mut buf = Vec::new();
    table.write_csv(&mut buf).unwrap();
    let text = String::from_utf8(buf).unwrap();
    assert!(text.starts_with("time [s],st_knee [rad],sw_hip [rad]\n"));
    let back = parse_csv(&text, "out.csv", &opts()).unwrap();
    assert_eq!(back, table);
    // Units in degrees are read back in radians.
    let mut buf = Vec::new();
    write_csv(
        &mut buf,
        &[
            OutputColumn {
                name: "time",
                unit: "s",
                values: &[0.0, 1.0],
            },
            OutputColumn {
                name: "hip",
                unit: "deg",
                values: &[90.0, 180.0],
            },
            OutputColumn {
                name: "tau",
                unit: "N·m",
                values: &[1.5, 2.5],
            },
        ],
    )
    .unwrap();
    let back = parse_csv(std::str::from_utf8(&buf).unwrap(), "o.csv", &opts()).unwrap();
    assert_eq!(back.names, ["hip", "tau"]);
    assert!((back.columns[0][1] - PI).abs() < 1e-15);
    assert_eq!(back.columns[1], [1.5, 2.5]);
    // Unequal lengths are refused.
    assert!(matches!(
        write_csv(
            Vec::new(),
            &[
                OutputColumn {
                    name: "time",
                    unit: "s",
                    values: &[0.0, 1.0]
                },
                OutputColumn {
                    name: "q",
                    unit: "rad",
                    values: &[0.0]
                },
            ],
        ),
        Err(IoError::InvalidTable(_))
    ));
}

#[test]
fn files_on_disk_by_extension() {
    let dir = std::env::temp_dir().join(format!("gait_dyn_io_test_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mot = dir.join("walk.MOT");
    std::fs::write(&mot, MOT).unwrap();
    let t = read_motion(&mot, &opts()).unwrap();
    assert_eq!(t.names.len(), 3);
    let csv = dir.join("walk.csv");
    std::fs::write(&csv, "time,q\n0,1\n1,2\n").unwrap();
    assert_eq!(
        read_motion(&csv, &opts()).unwrap().columns,
        vec![vec![1.0, 2.0]]
    );
    let map = dir.join("map.csv");
    std::fs::write(&map, "q,st_knee\n").unwrap();
    assert_eq!(read_map(&map).unwrap().entries[0].joint_name, "st_knee");
    let missing = dir.join("nope.csv");
    match read_motion(&missing, &opts()).unwrap_err() {
        IoError::Io { path, .. } => assert!(path.ends_with("nope.csv")),
        e => panic!("{e}"),
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

// ------------------------------------------------- hostile motion files (issue 10, B and E)

#[test]
fn tiny_time_steps_are_named_as_such() {
    // 1e-300 s steps: the derivatives would overflow; the reader names the step, not a NaN later.
    let text = "time,q\n0,0\n1e-300,1\n2e-300,0\n";
    match parse_csv(text, "tiny.csv", &opts()).unwrap_err() {
        IoError::TimeStep {
            line, step, min, ..
        } => {
            assert_eq!(line, 3);
            assert_eq!(step, 1e-300);
            assert_eq!(min, gait_dyn::io::MIN_TIME_STEP);
        }
        e => panic!("{e}"),
    }
    let e = parse_csv(text, "tiny.csv", &opts())
        .unwrap_err()
        .to_string();
    assert!(e.contains("tiny.csv:3") && e.contains("step"), "{e}");
    // 10 kHz sampling is fine.
    assert!(parse_csv("time,q\n0,0\n0.0001,1\n", "ok.csv", &opts()).is_ok());
}

#[test]
fn cr_only_line_ends_are_lines() {
    let text = "time,q\r0,1\r0.5,1\r1,1\r";
    let t = parse_csv(text, "mac.csv", &opts()).unwrap();
    assert_eq!(t.time, [0.0, 0.5, 1.0]);
    assert_eq!(t.column("q").unwrap(), [1.0, 1.0, 1.0]);
    // Errors count lone CRs as line ends too; CRLF is one line end.
    let e = parse_csv("time,q\r0,1\r0.5,x\r", "mac.csv", &opts()).unwrap_err();
    assert!(matches!(e, IoError::BadNumber { line: 3, .. }), "{e}");
    let e = parse_csv("time,q\r\n0,1\r\n0.5,x\r\n", "dos.csv", &opts()).unwrap_err();
    assert!(matches!(e, IoError::BadNumber { line: 3, .. }), "{e}");
    let mot = MOT.replace('\n', "\r");
    assert_eq!(parse_mot(&mot, "ik.mot", &opts()).unwrap().len(), 3);
}

#[test]
fn mot_row_and_column_counts_are_checked() {
    let e = parse_mot(&MOT.replace("nRows=3", "nRows=4"), "ik.mot", &opts()).unwrap_err();
    assert!(matches!(e, IoError::Header { line: 3, .. }), "{e}");
    assert!(
        e.to_string().contains("nRows=4") && e.to_string().contains("3 data rows"),
        "{e}"
    );
    let e = parse_mot(&MOT.replace("nColumns=4", "nColumns=5"), "ik.mot", &opts()).unwrap_err();
    assert!(matches!(e, IoError::Header { line: 4, .. }), "{e}");
    assert!(e.to_string().contains("nColumns=5"), "{e}");
    let e = parse_mot(&MOT.replace("nRows=3", "nRows=three"), "ik.mot", &opts()).unwrap_err();
    assert!(matches!(e, IoError::Header { line: 3, .. }), "{e}");
    // Without the counts (hand-written files) nothing is checked.
    let bare = MOT.replace("nRows=3\n", "").replace("nColumns=4\n", "");
    assert_eq!(parse_mot(&bare, "ik.mot", &opts()).unwrap().len(), 3);
}

#[test]
fn wide_headers_and_long_maps_are_checked_in_linear_time() {
    // 100,000 columns, the last a duplicate of the first: found, named by both positions.
    let mut header: Vec<String> = (0..100_000).map(|i| format!("c{i}")).collect();
    header[0] = "time".into();
    header.push("c1".into());
    let text = format!("{}\n", header.join(","));
    let e = parse_csv(&text, "wide.csv", &opts()).unwrap_err();
    assert!(e.to_string().contains("columns 2 and 100001"), "{e}");
    // A map of 100,000 lines with a repeated joint at the end.
    let mut map: String = (0..100_000).map(|i| format!("c{i},j{i}\n")).collect();
    map.push_str("x,j5\n");
    let e = parse_map(&map, "map.csv").unwrap_err();
    assert!(matches!(e, IoError::Map { line: 100_001, .. }), "{e}");
}

#[cfg(unix)]
#[test]
fn unbounded_motion_files_are_refused_at_the_size_bound() {
    let e = read_motion(std::path::Path::new("/dev/zero"), &opts()).unwrap_err();
    assert!(matches!(e, IoError::TooLarge { .. }), "{e}");
}

#[test]
fn messages_print_fields_and_times_shortly() {
    let long = format!("1{}x", "0".repeat(300));
    let e = parse_csv(&format!("time,q\n0,{long}\n"), "a.csv", &opts()).unwrap_err();
    assert!(
        e.to_string().len() < 200 && e.to_string().contains('…'),
        "{e}"
    );
    let e = parse_csv("time,q\n1e300,0\n1e299,0\n", "a.csv", &opts()).unwrap_err();
    assert!(matches!(e, IoError::NonIncreasingTime { .. }), "{e}");
    assert!(e.to_string().len() < 200, "{e}");
}
