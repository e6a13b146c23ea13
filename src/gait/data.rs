//! The normal-gait reference stride (OpenSim `subject01_walk1`, `data/README.md`) and the ONE
//! place that converts OpenSim's sign conventions and angle zeros to the skeleton's.
//!
//! # Data
//!
//! [`NormalGait::embedded`] parses `data/normal_gait_angles.csv` and
//! `data/normal_gait_moments.csv`, embedded with `include_str!` (works from any working
//! directory); [`NormalGait::from_paths`] reads files of the same layout from a user path. Every
//! column is a named field of [`OpenSimAngles`] / [`OpenSimMoments`] (one per sample), in the
//! files' units (degrees, metres, N·m/kg). A bad file is a [`DataError`] naming file, line and
//! column. [`Sagittal2d::embedded`] parses `data/normal_gait_sagittal_2d.csv` (the planar model).
//!
//! One subject, one stride, the right leg's cycle: `cycle = (t − 0.5983 s)/1.2317 s`. The
//! thesis's single support is the **right** leg's: from left toe-off (cycle 0.176) to left heel
//! strike (0.509). So the **stance leg is the right leg** and the **swing leg the left**
//! ([`GaitEvents`]).
//!
//! # OpenSim → skeleton
//!
//! Frames: OpenSim ground X forward, Y up, Z right; skeleton world X forward, Y from the stance
//! (right) hip toward the swing (left) hip, Z up. So a vector maps as
//! `skeleton = (X, −Z, Y)_OpenSim`, the proper rotation `P = R_x(90°)`, and a rotation about
//! OpenSim's +Z is a rotation about the skeleton's −Y, about +X is about +x, about +Y is about +z.
//! Every OpenSim body frame (pelvis, femur, tibia, torso) maps with the same `P`, so an OpenSim
//! relative rotation `R` becomes `P R Pᵀ`:
//!
//! | OpenSim (degrees) | skeleton clinical angle ([`ClinicalAngles`], radians) |
//! |---|---|
//! | `pelvis_tilt` (about Z; + = posterior) | `pelvis_tilt = −pelvis_tilt` (about y; + = anterior) |
//! | `pelvis_list` (about X; + = right side down) | `pelvis_obliquity = +pelvis_list` (+ = swing side up) |
//! | `pelvis_rotation` (about Y; + = right side forward) | `pelvis_rotation = +pelvis_rotation` |
//! | `hip_flexion_r`, `hip_adduction_r`, `hip_rotation_r` | `st_hip_flexion`, `st_hip_adduction`, `st_hip_rotation` (same anatomical signs) |
//! | `hip_flexion_l`, `hip_adduction_l`, `hip_rotation_l` | `sw_hip_flexion`, `sw_hip_adduction`, `sw_hip_rotation` (same anatomical signs; OpenSim's left axes are mirrored and so are the skeleton's swing-hip sequences) |
//! | `knee_angle_r/l` (+ = extension) | `st_knee_flexion`/`sw_knee_flexion = −knee_angle` |
//! | `ankle_angle_r/l` (+ = dorsiflexion) | `st_ankle_flexion`/`sw_ankle_flexion` (not used: no foot) |
//! | `lumbar_extension` (about Z) | `trunk_flexion = −lumbar_extension` |
//! | `lumbar_bending` (about X; + = toward the right) | `trunk_lateral_bend = +lumbar_bending` (toward the stance side) |
//! | `lumbar_rotation` (about Y) | `trunk_rotation = +lumbar_rotation` (no skeleton joint) |
//!
//! The rotation sequences are the same as OpenSim's (pelvis Z-X-Y → y-x-z; hip Z-X-Y → y-x-z;
//! lumbar Z-X-Y → y-x-z), so this is exact, not small-angle.
//!
//! **Angle zeros.** The skeleton's zero pose (all segments vertical, pelvis level) is identified
//! with the OpenSim model's default pose (all body frames aligned with ground), i.e. a segment's
//! skeleton line (ankle → knee, knee → hip, hip → hip, pelvis → shoulders) is taken along the
//! OpenSim body frame's axis. This is not the clinical zero (`data/README.md` §3: hip flexion
//! −22°…+21.5°, pelvis tilt +3.6°…+6.2°, lumbar extension about −19°). [`OpenSimToSkeleton`]
//! holds constant offsets (default 0) subtracted after the sign conversion, for a user who wants a
//! different zero (e.g. an upright torso: offset `trunk_flexion` by its mean).
//!
//! **Moments** ("positive acts to increase the coordinate", N·m/kg). They are generalized forces
//! of OpenSim's Cardan coordinates, which are the clinical angles above up to sign, so the
//! clinical generalized forces follow by the same signs (knee: `Q_flexion = −knee_angle_moment`;
//! trunk: `Q_flexion = −lumbar_extension_moment`). Each 3-axis group is turned into its moment
//! vector `M` (world) by virtual power, `Q_k = e_k·M` for the clinical axes `e_k`, and projected on
//! the skeleton joint axes `a_k`: `τ_k = a_k·M`, with the sign of which body is the joint's child
//! (the stance hip's child is the pelvis, so `τ = a_k·(−M)`). See [`OpenSimToSkeleton::moments`].
//!
//! # What the skeleton cannot take from the data
//!
//! - No foot: the stance "ankle" joints are the shank's orientation in the world, computed from
//!   the pelvis, hip and knee (`gait::clinical`, rule 3); OpenSim's `ankle_angle_r` (relative to
//!   the foot) is not used for them. The ankle moments are mapped with the foot taken as the
//!   ground: `st_ankle_flex ← ankle_angle_r_moment` (OpenSim's talocrural axis is oblique, not
//!   along Z; not corrected for), `st_ankle_add ← −subtalar_angle_r_moment` (the subtalar axis is far from
//!   the skeleton's x axis, and the subtalar angle is held at 0 by IK: an approximation).
//! - Subtalar and mtp angles are held at 0 by OpenSim's IK: they carry no information.
//! - Lumbar rotation has no skeleton joint: the torso's long axis is kept, its twist dropped; its
//!   moment has no joint to act on.
//! - The swing ankle and foot have no skeleton joint; the swing shank ends at the "toe".
//! - The pelvis translations and the pelvis residuals have no skeleton counterpart (the skeleton
//!   is pinned at the stance ankle).

use std::fmt;
use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::gait::clinical::{
    clinical_axes_world, clinical_to_joints, joint_axes_world, ClinicalAngles, ClinicalError,
    SkeletonJoints,
};

/// The thesis's time shift of the stance-side curves on the 1 s normalised cycle (Appendix C:
/// `HAST = HA /. t -> t + 0.1`), for [`FourierSeries::shifted`](crate::signal::FourierSeries::shifted).
pub const STANCE_SHIFT: f64 = 0.1;
/// The thesis's time shift of the swing-side curves (Appendix C: `HASW = HA /. t -> t + 0.6`).
pub const SWING_SHIFT: f64 = 0.6;
/// The thesis's number of harmonics (`CurveParams` has `sin`/`cos` of `2πkt`, `k = 1..5`).
pub const THESIS_HARMONICS: usize = 5;

/// The time base of single support: which events and which cycle the normal-gait curves are
/// read on (the forward and the inverse studies share it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Timing {
    /// The data's own events: the subject's 1.2317 s cycle; single support from opposite toe-off
    /// (0.176) to opposite heel strike (0.509), ≈ 0.41 s; each leg's curves from its own data
    /// (the swing leg is the left leg at the same instant).
    #[default]
    #[serde(alias = "SubjectEvents")]
    DataEvents,
    /// The thesis's timing (Appendix C): a 1 s normalised cycle, stance curves at `t + 0.1`,
    /// swing curves at `t + 0.6`, single support `0 ≤ t ≤ 0.4`; the swing leg is the stance
    /// (right) leg's curve half a cycle later, as the thesis had one leg's curves.
    Thesis,
}

impl Timing {
    /// Short name for tables.
    pub fn label(self) -> &'static str {
        match self {
            Timing::DataEvents => "data events",
            Timing::Thesis => "thesis timing",
        }
    }
}

/// A data file's text, bounded like the motion files ([`crate::io::read_text`]).
fn read_data_file(path: &Path) -> Result<String, DataError> {
    crate::io::read_text(path).map_err(|e| DataError::Io {
        file: path.display().to_string(),
        source: match e {
            crate::io::IoError::Io { source, .. } => source,
            _ => std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!("larger than {} bytes", crate::io::MAX_MOTION_BYTES),
            ),
        },
    })
}

/// Errors of loading and converting the normal-gait data.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DataError {
    /// The file could not be read.
    #[error("{file}: cannot read: {source}")]
    Io {
        /// File name.
        file: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file is empty or has only a header.
    #[error("{file}: no data rows (line {line})")]
    Empty {
        /// File name.
        file: String,
        /// The last line read.
        line: usize,
    },
    /// A required column is missing from the header (line 1).
    #[error("{file}: line 1: missing column `{column}`")]
    MissingColumn {
        /// File name.
        file: String,
        /// The missing header.
        column: &'static str,
    },
    /// A header appears twice.
    #[error("{file}: line 1, column {index}: duplicate column `{column}`")]
    DuplicateColumn {
        /// File name.
        file: String,
        /// 1-based column index of the second occurrence.
        index: usize,
        /// The header.
        column: String,
    },
    /// A row has a different number of fields than the header.
    #[error("{file}: line {line}: {found} fields, the header has {expected}")]
    FieldCount {
        /// File name.
        file: String,
        /// 1-based line number.
        line: usize,
        /// Header field count.
        expected: usize,
        /// This row's field count.
        found: usize,
    },
    /// A field is not a finite number.
    #[error("{file}: line {line}, column {index} (`{column}`): `{text}` is not a finite number")]
    BadNumber {
        /// File name.
        file: String,
        /// 1-based line number.
        line: usize,
        /// 1-based column index.
        index: usize,
        /// The column's header.
        column: String,
        /// The offending text.
        text: String,
    },
    /// The angle and moment files do not describe the same samples.
    #[error("{file}: line {line}, column `{column}`: {value} does not match {other_file} ({other_value})")]
    RowMismatch {
        /// File name.
        file: String,
        /// 1-based line number.
        line: usize,
        /// The column compared (`cycle` or `time_s`).
        column: &'static str,
        /// Its value here.
        value: f64,
        /// The other file.
        other_file: String,
        /// Its value there.
        other_value: f64,
    },
    /// The angle and moment files have different row counts.
    #[error("{file} has {rows} data rows but {other_file} has {other_rows}")]
    RowCount {
        /// File name.
        file: String,
        /// Its row count.
        rows: usize,
        /// The other file.
        other_file: String,
        /// Its row count.
        other_rows: usize,
    },
    /// A sample cannot be converted to skeleton coordinates.
    #[error("sample {index} (cycle {cycle:.4}): {source}")]
    Clinical {
        /// 0-based sample index.
        index: usize,
        /// Its cycle fraction.
        cycle: f64,
        /// The conversion error.
        source: ClinicalError,
    },
    /// Any other error of the table reader ([`crate::io::parse_csv_raw`]).
    #[error(transparent)]
    Table(crate::io::IoError),
    /// A sample index past the end.
    #[error("sample {index} is out of range ({len} samples)")]
    OutOfRange {
        /// The index asked for.
        index: usize,
        /// The number of samples.
        len: usize,
    },
}

/// A parsed CSV: header names and rows of finite numbers.
type Table = crate::io::RawTable;

/// Reads `text` with the motion-table reader ([`crate::io::parse_csv_raw`]), keeping this
/// module's errors: at least one data row, no duplicate header.
fn parse_table(text: &str, file: &str) -> Result<Table, DataError> {
    use crate::io::IoError;
    let table = crate::io::parse_csv_raw(text, file).map_err(|e| match e {
        IoError::Ragged {
            line,
            expected,
            found,
            ..
        } => DataError::FieldCount {
            file: file.into(),
            line,
            expected,
            found,
        },
        IoError::BadNumber {
            line,
            column,
            name,
            text,
            ..
        }
        | IoError::NonFinite {
            line,
            column,
            name,
            text,
            ..
        } => DataError::BadNumber {
            file: file.into(),
            line,
            index: column,
            column: name,
            text,
        },
        IoError::Empty { .. } => DataError::Empty {
            file: file.into(),
            line: 0,
        },
        other => DataError::Table(other),
    })?;
    for (i, h) in table.header.iter().enumerate() {
        if table.header[..i].contains(h) {
            return Err(DataError::DuplicateColumn {
                file: file.into(),
                index: i + 1,
                column: h.clone(),
            });
        }
    }
    if table.rows.is_empty() {
        return Err(DataError::Empty {
            file: file.into(),
            line: text.lines().count(),
        });
    }
    Ok(table)
}

macro_rules! csv_row {
    (
        $(#[$m:meta])*
        $name:ident { $( $(#[$fm:meta])* $f:ident => $h:literal ),* $(,)? }
    ) => {
        $(#[$m])*
        #[derive(Debug, Clone, Copy, PartialEq, Default)]
        pub struct $name {
            $( $(#[$fm])* pub $f: f64, )*
        }

        impl $name {
            /// `(field name, CSV header)` of every column, in file order.
            pub const COLUMNS: &'static [(&'static str, &'static str)] = &[$((stringify!($f), $h)),*];

            /// The field called `name` (the field name, not the CSV header), if there is one.
            pub fn get(&self, name: &str) -> Option<f64> {
                match name {
                    $(stringify!($f) => Some(self.$f),)*
                    _ => None,
                }
            }

            fn from_table(t: &Table, file: &str) -> Result<Vec<(usize, Self)>, DataError> {
                let idx = |h: &'static str| {
                    t.header.iter().position(|x| x == h).ok_or_else(|| DataError::MissingColumn {
                        file: file.into(),
                        column: h,
                    })
                };
                let cols = [$(idx($h)?),*];
                Ok(t.rows
                    .iter()
                    .map(|(line, r)| {
                        let [$($f),*] = cols.map(|c| r[c]);
                        (*line, Self { $($f),* })
                    })
                    .collect())
            }
        }
    };
}

csv_row! {
    /// One sample of `normal_gait_angles.csv` (OpenSim 4.6 IK of gait2354), in the file's units
    /// and OpenSim's signs (`data/README.md` §3): angles in degrees, translations in metres.
    OpenSimAngles {
        /// Fraction of the right-leg cycle (right heel strike = 0).
        cycle => "cycle",
        /// Trial time, s.
        time_s => "time_s",
        /// Pelvis tilt about ground Z, ° (+ = posterior tilt).
        pelvis_tilt => "pelvis_tilt_deg",
        /// Pelvis list about X, ° (+ = right side down).
        pelvis_list => "pelvis_list_deg",
        /// Pelvis rotation about Y, ° (+ = right side forward).
        pelvis_rotation => "pelvis_rotation_deg",
        /// Pelvis origin X (forward), m.
        pelvis_tx => "pelvis_tx_m",
        /// Pelvis origin Y (up), m.
        pelvis_ty => "pelvis_ty_m",
        /// Pelvis origin Z (right), m.
        pelvis_tz => "pelvis_tz_m",
        /// Right hip flexion, °.
        hip_flexion_r => "hip_flexion_r_deg",
        /// Right hip adduction, ° (− = abduction).
        hip_adduction_r => "hip_adduction_r_deg",
        /// Right hip internal rotation, °.
        hip_rotation_r => "hip_rotation_r_deg",
        /// Right knee angle, ° (+ = extension, flexion negative).
        knee_angle_r => "knee_angle_r_deg",
        /// Right ankle dorsiflexion, °.
        ankle_angle_r => "ankle_angle_r_deg",
        /// Right subtalar inversion, ° (held at 0 by IK).
        subtalar_angle_r => "subtalar_angle_r_deg",
        /// Right mtp angle, ° (held at 0 by IK).
        mtp_angle_r => "mtp_angle_r_deg",
        /// Lumbar extension, ° (torso backward relative to the pelvis).
        lumbar_extension => "lumbar_extension_deg",
        /// Lumbar bending, ° (+ = toward the right).
        lumbar_bending => "lumbar_bending_deg",
        /// Lumbar rotation, ° (+ = right shoulder forward).
        lumbar_rotation => "lumbar_rotation_deg",
        /// Left hip flexion, °.
        hip_flexion_l => "hip_flexion_l_deg",
        /// Left hip adduction, °.
        hip_adduction_l => "hip_adduction_l_deg",
        /// Left hip internal rotation, °.
        hip_rotation_l => "hip_rotation_l_deg",
        /// Left knee angle, ° (+ = extension).
        knee_angle_l => "knee_angle_l_deg",
        /// Left ankle dorsiflexion, °.
        ankle_angle_l => "ankle_angle_l_deg",
        /// Left subtalar inversion, ° (held at 0 by IK).
        subtalar_angle_l => "subtalar_angle_l_deg",
        /// Left mtp angle, ° (held at 0 by IK).
        mtp_angle_l => "mtp_angle_l_deg",
    }
}

csv_row! {
    /// One sample of `normal_gait_moments.csv` (OpenSim 4.6 ID), N·m/kg (forces N/kg), each the
    /// generalized force of the OpenSim coordinate of the same name: positive acts to increase it.
    OpenSimMoments {
        /// Fraction of the right-leg cycle.
        cycle => "cycle",
        /// Trial time, s.
        time_s => "time_s",
        /// Right hip flexion moment (+ = flexor).
        hip_flexion_r => "hip_flexion_r_moment_Nm_per_kg",
        /// Right hip adduction moment (+ = adductor, − = abductor).
        hip_adduction_r => "hip_adduction_r_moment_Nm_per_kg",
        /// Right hip rotation moment (+ = internal rotator).
        hip_rotation_r => "hip_rotation_r_moment_Nm_per_kg",
        /// Right knee moment (+ = extensor).
        knee_angle_r => "knee_angle_r_moment_Nm_per_kg",
        /// Right ankle moment (+ = dorsiflexor, − = plantarflexor).
        ankle_angle_r => "ankle_angle_r_moment_Nm_per_kg",
        /// Right subtalar moment (+ = inversion).
        subtalar_angle_r => "subtalar_angle_r_moment_Nm_per_kg",
        /// Right mtp moment.
        mtp_angle_r => "mtp_angle_r_moment_Nm_per_kg",
        /// Lumbar extension moment (+ = extensor).
        lumbar_extension => "lumbar_extension_moment_Nm_per_kg",
        /// Lumbar bending moment (+ = toward the right).
        lumbar_bending => "lumbar_bending_moment_Nm_per_kg",
        /// Lumbar rotation moment.
        lumbar_rotation => "lumbar_rotation_moment_Nm_per_kg",
        /// Left hip flexion moment.
        hip_flexion_l => "hip_flexion_l_moment_Nm_per_kg",
        /// Left hip adduction moment.
        hip_adduction_l => "hip_adduction_l_moment_Nm_per_kg",
        /// Left hip rotation moment.
        hip_rotation_l => "hip_rotation_l_moment_Nm_per_kg",
        /// Left knee moment.
        knee_angle_l => "knee_angle_l_moment_Nm_per_kg",
        /// Left ankle moment.
        ankle_angle_l => "ankle_angle_l_moment_Nm_per_kg",
        /// Left subtalar moment.
        subtalar_angle_l => "subtalar_angle_l_moment_Nm_per_kg",
        /// Left mtp moment.
        mtp_angle_l => "mtp_angle_l_moment_Nm_per_kg",
        /// Pelvis tilt residual moment.
        pelvis_tilt_residual => "pelvis_tilt_residual_moment_Nm_per_kg",
        /// Pelvis list residual moment.
        pelvis_list_residual => "pelvis_list_residual_moment_Nm_per_kg",
        /// Pelvis rotation residual moment.
        pelvis_rotation_residual => "pelvis_rotation_residual_moment_Nm_per_kg",
        /// Pelvis X residual force, N/kg.
        pelvis_tx_residual => "pelvis_tx_residual_force_N_per_kg",
        /// Pelvis Y residual force, N/kg.
        pelvis_ty_residual => "pelvis_ty_residual_force_N_per_kg",
        /// Pelvis Z residual force, N/kg.
        pelvis_tz_residual => "pelvis_tz_residual_force_N_per_kg",
    }
}

csv_row! {
    /// One sample of `normal_gait_sagittal_2d.csv` (the planar gait10dof18musc model, values as
    /// shipped): degrees, metres, N·m/kg, OpenSim's signs.
    Sagittal2dSample {
        /// Fraction of the right-leg cycle.
        cycle => "cycle",
        /// Trial time, s.
        time_s => "time_s",
        /// Pelvis tilt, °.
        pelvis_tilt => "pelvis_tilt_deg",
        /// Pelvis X, m.
        pelvis_tx => "pelvis_tx_m",
        /// Pelvis Y, m.
        pelvis_ty => "pelvis_ty_m",
        /// Right hip flexion, °.
        hip_flexion_r => "hip_flexion_r_deg",
        /// Right knee angle, ° (+ = extension).
        knee_angle_r => "knee_angle_r_deg",
        /// Right ankle angle, °.
        ankle_angle_r => "ankle_angle_r_deg",
        /// Lumbar extension, °.
        lumbar_extension => "lumbar_extension_deg",
        /// Left hip flexion, °.
        hip_flexion_l => "hip_flexion_l_deg",
        /// Left knee angle, °.
        knee_angle_l => "knee_angle_l_deg",
        /// Left ankle angle, °.
        ankle_angle_l => "ankle_angle_l_deg",
        /// Right hip flexion moment.
        hip_flexion_r_moment => "hip_flexion_r_moment_Nm_per_kg",
        /// Right knee moment.
        knee_angle_r_moment => "knee_angle_r_moment_Nm_per_kg",
        /// Right ankle moment.
        ankle_angle_r_moment => "ankle_angle_r_moment_Nm_per_kg",
        /// Lumbar extension moment.
        lumbar_extension_moment => "lumbar_extension_moment_Nm_per_kg",
        /// Left hip flexion moment.
        hip_flexion_l_moment => "hip_flexion_l_moment_Nm_per_kg",
        /// Left knee moment.
        knee_angle_l_moment => "knee_angle_l_moment_Nm_per_kg",
        /// Left ankle moment.
        ankle_angle_l_moment => "ankle_angle_l_moment_Nm_per_kg",
        /// Pelvis tilt residual moment.
        pelvis_tilt_residual => "pelvis_tilt_residual_moment_Nm_per_kg",
        /// Pelvis X residual force, N/kg.
        pelvis_tx_residual => "pelvis_tx_residual_force_N_per_kg",
        /// Pelvis Y residual force, N/kg.
        pelvis_ty_residual => "pelvis_ty_residual_force_N_per_kg",
    }
}

const ANGLES_CSV: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/data/normal_gait_angles.csv"
));
const MOMENTS_CSV: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/data/normal_gait_moments.csv"
));
const SAGITTAL_CSV: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/data/normal_gait_sagittal_2d.csv"
));

/// Gait events of the stride (`data/README.md` §1, detected from the ground reaction forces).
/// Cycle fractions are of the right-leg cycle (right heel strike = 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaitEvents {
    /// Trial time of the right heel strike that starts the cycle, s.
    pub right_heel_strike_s: f64,
    /// Cycle duration, s.
    pub cycle_time_s: f64,
    /// Left toe-off: start of the right leg's single support.
    pub left_toe_off: f64,
    /// Left heel strike: end of the right leg's single support.
    pub left_heel_strike: f64,
    /// Right toe-off.
    pub right_toe_off: f64,
}

impl GaitEvents {
    /// The events of `subject01_walk1`: cycle 1.2317 s from the right heel strike at 0.5983 s;
    /// left toe-off 0.176, left heel strike 0.509, right toe-off 0.675 of the cycle.
    pub const SUBJECT01_WALK1: GaitEvents = GaitEvents {
        right_heel_strike_s: 0.5983,
        cycle_time_s: 1.2317,
        left_toe_off: 0.176,
        left_heel_strike: 0.509,
        right_toe_off: 0.675,
    };

    /// The cycle fraction of a trial time.
    pub fn cycle_of_time(&self, time_s: f64) -> f64 {
        (time_s - self.right_heel_strike_s) / self.cycle_time_s
    }

    /// The trial time of a cycle fraction.
    pub fn time_of_cycle(&self, cycle: f64) -> f64 {
        self.right_heel_strike_s + cycle * self.cycle_time_s
    }

    /// The thesis's single support (right leg in stance, left leg swinging) as cycle fractions:
    /// `(left toe-off, left heel strike)`.
    pub fn single_support(&self) -> (f64, f64) {
        (self.left_toe_off, self.left_heel_strike)
    }

    /// Duration of the single support, s.
    pub fn single_support_s(&self) -> f64 {
        (self.left_heel_strike - self.left_toe_off) * self.cycle_time_s
    }
}

/// The normal-gait stride: one [`OpenSimAngles`] and one [`OpenSimMoments`] per sample (same
/// instants), with the gait events and the subject's mass.
#[derive(Debug, Clone, PartialEq)]
pub struct NormalGait {
    /// Joint angles per sample, OpenSim conventions.
    pub angles: Vec<OpenSimAngles>,
    /// Joint moments per sample, OpenSim conventions, N·m/kg.
    pub moments: Vec<OpenSimMoments>,
    /// Gait events.
    pub events: GaitEvents,
    /// Subject mass, kg (the moments were divided by it).
    pub body_mass_kg: f64,
}

/// Subject mass of `subject01` (`subject01_Setup_Scale.xml`), kg.
pub const SUBJECT01_MASS_KG: f64 = 72.6;

impl NormalGait {
    /// The embedded stride (`data/normal_gait_angles.csv`, `data/normal_gait_moments.csv`).
    ///
    /// # Errors
    /// None in practice (the embedded tables are tested); a [`DataError`] otherwise.
    pub fn embedded() -> Result<Self, DataError> {
        Self::from_strs(
            ANGLES_CSV,
            "data/normal_gait_angles.csv",
            MOMENTS_CSV,
            "data/normal_gait_moments.csv",
        )
    }

    /// Load files of the same layout (columns found by header name, any order; extra columns
    /// ignored). The events and mass are those of `subject01_walk1`; overwrite the public fields
    /// for another trial.
    ///
    /// # Errors
    /// [`DataError::Io`] when a file cannot be read, and those of [`NormalGait::from_strs`].
    pub fn from_paths(angles: &Path, moments: &Path) -> Result<Self, DataError> {
        let read = read_data_file;
        Self::from_strs(
            &read(angles)?,
            &angles.display().to_string(),
            &read(moments)?,
            &moments.display().to_string(),
        )
    }

    /// Parse CSV texts; the names are used in errors.
    ///
    /// # Errors
    /// [`DataError`] naming the file and line: a missing or duplicate column, a bad number,
    /// tables whose rows or times do not match.
    pub fn from_strs(
        angles_csv: &str,
        angles_name: &str,
        moments_csv: &str,
        moments_name: &str,
    ) -> Result<Self, DataError> {
        let a = OpenSimAngles::from_table(&parse_table(angles_csv, angles_name)?, angles_name)?;
        let m = OpenSimMoments::from_table(&parse_table(moments_csv, moments_name)?, moments_name)?;
        if a.len() != m.len() {
            return Err(DataError::RowCount {
                file: moments_name.into(),
                rows: m.len(),
                other_file: angles_name.into(),
                other_rows: a.len(),
            });
        }
        for ((_, ra), (line, rm)) in a.iter().zip(&m) {
            // Both files print 6 decimals; ID stamps differ from IK frames by 5e-7 s.
            for (column, x, y) in [
                ("cycle", rm.cycle, ra.cycle),
                ("time_s", rm.time_s, ra.time_s),
            ] {
                if (x - y).abs() > 2e-6 {
                    return Err(DataError::RowMismatch {
                        file: moments_name.into(),
                        line: *line,
                        column,
                        value: x,
                        other_file: angles_name.into(),
                        other_value: y,
                    });
                }
            }
        }
        Ok(Self {
            angles: a.into_iter().map(|(_, r)| r).collect(),
            moments: m.into_iter().map(|(_, r)| r).collect(),
            events: GaitEvents::SUBJECT01_WALK1,
            body_mass_kg: SUBJECT01_MASS_KG,
        })
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.angles.len()
    }

    /// Whether there are no samples (never for a loaded stride).
    pub fn is_empty(&self) -> bool {
        self.angles.is_empty()
    }

    /// Cycle fraction of every sample.
    pub fn cycle(&self) -> Vec<f64> {
        self.angles.iter().map(|r| r.cycle).collect()
    }

    /// Trial time of every sample, s.
    pub fn time(&self) -> Vec<f64> {
        self.angles.iter().map(|r| r.time_s).collect()
    }

    /// The angle column with the given field name (e.g. `"hip_adduction_r"`), in the file's units.
    pub fn angle_column(&self, name: &str) -> Option<Vec<f64>> {
        self.angles.iter().map(|r| r.get(name)).collect()
    }

    /// The moment column with the given field name (e.g. `"hip_adduction_r"`), N·m/kg.
    pub fn moment_column(&self, name: &str) -> Option<Vec<f64>> {
        self.moments.iter().map(|r| r.get(name)).collect()
    }

    fn check(&self, index: usize) -> Result<(), DataError> {
        if index >= self.len() {
            return Err(DataError::OutOfRange {
                index,
                len: self.len(),
            });
        }
        Ok(())
    }

    /// Clinical angles (skeleton conventions, radians) of sample `index`, with default zeros.
    ///
    /// # Errors
    /// [`DataError::OutOfRange`] for a row index out of range.
    pub fn clinical(&self, index: usize) -> Result<ClinicalAngles, DataError> {
        self.check(index)?;
        Ok(OpenSimToSkeleton::default().clinical(&self.angles[index]))
    }

    /// Skeleton joint coordinates of sample `index` (rule of `gait::clinical`).
    ///
    /// # Errors
    /// [`DataError::Clinical`] when the angles cannot be converted (gimbal lock), and those of
    /// `clinical`.
    pub fn joints(&self, index: usize) -> Result<SkeletonJoints, DataError> {
        let c = self.clinical(index)?;
        clinical_to_joints(&c).map_err(|source| DataError::Clinical {
            index,
            cycle: self.angles[index].cycle,
            source,
        })
    }

    /// Indices of the samples inside the thesis's single support (right stance, left swing):
    /// left toe-off ≤ cycle ≤ left heel strike.
    pub fn single_support_indices(&self) -> Vec<usize> {
        let (a, b) = self.events.single_support();
        (0..self.len())
            .filter(|&i| (a..=b).contains(&self.angles[i].cycle))
            .collect()
    }

    /// Clinical angles (skeleton conventions, radians) of every sample.
    pub fn clinical_series(&self) -> Vec<ClinicalAngles> {
        let conv = OpenSimToSkeleton::default();
        self.angles.iter().map(|a| conv.clinical(a)).collect()
    }

    /// Skeleton joint torques (N·m/kg) of every sample.
    ///
    /// # Errors
    /// Those of [`NormalGait::skeleton_moments`] for any row.
    pub fn skeleton_moment_series(&self) -> Result<Vec<SkeletonJoints>, DataError> {
        (0..self.len()).map(|i| self.skeleton_moments(i)).collect()
    }

    /// Skeleton joint torques of sample `index`, N·m/kg (multiply by a body mass for N·m).
    ///
    /// # Errors
    /// [`DataError::Clinical`] when the conversion fails (gimbal lock),
    /// [`DataError::OutOfRange`] for a row index out of range.
    pub fn skeleton_moments(&self, index: usize) -> Result<SkeletonJoints, DataError> {
        self.check(index)?;
        OpenSimToSkeleton::default()
            .moments(&self.angles[index], &self.moments[index])
            .map_err(|source| DataError::Clinical {
                index,
                cycle: self.angles[index].cycle,
                source,
            })
    }
}

/// The planar model's stride (`data/normal_gait_sagittal_2d.csv`, values as shipped).
#[derive(Debug, Clone, PartialEq)]
pub struct Sagittal2d {
    /// One entry per sample.
    pub samples: Vec<Sagittal2dSample>,
}

impl Sagittal2d {
    /// The embedded file.
    ///
    /// # Errors
    /// None in practice (the embedded table is tested); a [`DataError`] otherwise.
    pub fn embedded() -> Result<Self, DataError> {
        Self::from_str_named(SAGITTAL_CSV, "data/normal_gait_sagittal_2d.csv")
    }

    /// Parse a file of the same layout from a path.
    ///
    /// # Errors
    /// [`DataError::Io`] when the file cannot be read, and those of
    /// [`Sagittal2d::from_str_named`].
    pub fn from_path(path: &Path) -> Result<Self, DataError> {
        let text = read_data_file(path)?;
        Self::from_str_named(&text, &path.display().to_string())
    }

    /// Parse CSV text; `name` is used in errors.
    ///
    /// # Errors
    /// [`DataError`] naming the file and line: a missing or duplicate column, a bad number, a
    /// ragged row.
    pub fn from_str_named(text: &str, name: &str) -> Result<Self, DataError> {
        let rows = Sagittal2dSample::from_table(&parse_table(text, name)?, name)?;
        Ok(Self {
            samples: rows.into_iter().map(|(_, r)| r).collect(),
        })
    }
}

/// The OpenSim → skeleton conversion (module docs): signs, frames and angle zeros.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OpenSimToSkeleton {
    /// Constant offsets (radians, skeleton clinical conventions) subtracted after the sign
    /// conversion; all 0 by default (OpenSim's default pose = the skeleton's zero pose).
    pub zeros: ClinicalAngles,
}

impl fmt::Display for OpenSimToSkeleton {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "OpenSim (X fwd, Y up, Z right) -> skeleton (X fwd, Y = -Z, Z = Y)"
        )
    }
}

impl OpenSimToSkeleton {
    /// Vector from OpenSim ground axes to skeleton world axes: `(x, −z, y)`.
    pub fn vector(v: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(v.x, -v.z, v.y)
    }

    /// The rotation `P = R_x(90°)` with `skeleton = P · opensim`; a relative rotation `R` maps to
    /// `P R Pᵀ`.
    pub fn frame() -> Matrix3<f64> {
        Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0)
    }

    /// Clinical angles (skeleton conventions, radians) of one OpenSim sample (table in the
    /// module docs).
    pub fn clinical(&self, a: &OpenSimAngles) -> ClinicalAngles {
        let r = f64::to_radians;
        let z = &self.zeros;
        ClinicalAngles {
            pelvis_tilt: -r(a.pelvis_tilt) - z.pelvis_tilt,
            pelvis_obliquity: r(a.pelvis_list) - z.pelvis_obliquity,
            pelvis_rotation: r(a.pelvis_rotation) - z.pelvis_rotation,
            st_hip_flexion: r(a.hip_flexion_r) - z.st_hip_flexion,
            st_hip_adduction: r(a.hip_adduction_r) - z.st_hip_adduction,
            st_hip_rotation: r(a.hip_rotation_r) - z.st_hip_rotation,
            st_knee_flexion: -r(a.knee_angle_r) - z.st_knee_flexion,
            st_ankle_flexion: r(a.ankle_angle_r) - z.st_ankle_flexion,
            sw_hip_flexion: r(a.hip_flexion_l) - z.sw_hip_flexion,
            sw_hip_adduction: r(a.hip_adduction_l) - z.sw_hip_adduction,
            sw_hip_rotation: r(a.hip_rotation_l) - z.sw_hip_rotation,
            sw_knee_flexion: -r(a.knee_angle_l) - z.sw_knee_flexion,
            sw_ankle_flexion: r(a.ankle_angle_l) - z.sw_ankle_flexion,
            trunk_flexion: -r(a.lumbar_extension) - z.trunk_flexion,
            trunk_lateral_bend: r(a.lumbar_bending) - z.trunk_lateral_bend,
            trunk_rotation: r(a.lumbar_rotation) - z.trunk_rotation,
        }
    }

    /// The inverse of [`OpenSimToSkeleton::clinical`]: OpenSim angles (degrees) of clinical
    /// angles; the fields that are not clinical angles (cycle, time, pelvis translations,
    /// subtalar, mtp) are copied from `template`.
    pub fn opensim(&self, c: &ClinicalAngles, template: &OpenSimAngles) -> OpenSimAngles {
        let d = f64::to_degrees;
        let z = &self.zeros;
        OpenSimAngles {
            pelvis_tilt: -d(c.pelvis_tilt + z.pelvis_tilt),
            pelvis_list: d(c.pelvis_obliquity + z.pelvis_obliquity),
            pelvis_rotation: d(c.pelvis_rotation + z.pelvis_rotation),
            hip_flexion_r: d(c.st_hip_flexion + z.st_hip_flexion),
            hip_adduction_r: d(c.st_hip_adduction + z.st_hip_adduction),
            hip_rotation_r: d(c.st_hip_rotation + z.st_hip_rotation),
            knee_angle_r: -d(c.st_knee_flexion + z.st_knee_flexion),
            ankle_angle_r: d(c.st_ankle_flexion + z.st_ankle_flexion),
            hip_flexion_l: d(c.sw_hip_flexion + z.sw_hip_flexion),
            hip_adduction_l: d(c.sw_hip_adduction + z.sw_hip_adduction),
            hip_rotation_l: d(c.sw_hip_rotation + z.sw_hip_rotation),
            knee_angle_l: -d(c.sw_knee_flexion + z.sw_knee_flexion),
            ankle_angle_l: d(c.sw_ankle_flexion + z.sw_ankle_flexion),
            lumbar_extension: -d(c.trunk_flexion + z.trunk_flexion),
            lumbar_bending: d(c.trunk_lateral_bend + z.trunk_lateral_bend),
            lumbar_rotation: d(c.trunk_rotation + z.trunk_rotation),
            ..*template
        }
    }

    /// Generalized forces conjugate to the clinical angles (N·m/kg): OpenSim's, with the signs
    /// of the angle map (knee and trunk flexion are minus OpenSim's coordinates). The constant
    /// zero offsets do not change them. The three pelvis fields hold OpenSim's pelvis rotational
    /// residuals (signs converted the same way); the skeleton's pelvis is not a free body, so
    /// they have no skeleton joint. The knee fields are the flexion moments (+ = flexor).
    pub fn clinical_forces(&self, m: &OpenSimMoments) -> ClinicalAngles {
        ClinicalAngles {
            pelvis_tilt: -m.pelvis_tilt_residual,
            pelvis_obliquity: m.pelvis_list_residual,
            pelvis_rotation: m.pelvis_rotation_residual,
            st_hip_flexion: m.hip_flexion_r,
            st_hip_adduction: m.hip_adduction_r,
            st_hip_rotation: m.hip_rotation_r,
            st_knee_flexion: -m.knee_angle_r,
            st_ankle_flexion: m.ankle_angle_r,
            sw_hip_flexion: m.hip_flexion_l,
            sw_hip_adduction: m.hip_adduction_l,
            sw_hip_rotation: m.hip_rotation_l,
            sw_knee_flexion: -m.knee_angle_l,
            sw_ankle_flexion: m.ankle_angle_l,
            trunk_flexion: -m.lumbar_extension,
            trunk_lateral_bend: m.lumbar_bending,
            trunk_rotation: m.lumbar_rotation,
        }
    }

    /// Skeleton joint torques (N·m/kg) of one sample: each hip and the lumbar group by virtual
    /// power through the moment vector (module docs), the knees as scalars (`st_knee` is the
    /// extension coordinate, `sw_knee` the flexion one), the stance ankle approximately
    /// (`st_ankle_flex ← ankle_angle_r_moment`, `st_ankle_add ← −subtalar_angle_r_moment`).
    /// Exact (power-conserving) for the default zeros; with offsets the moment vectors are rebuilt
    /// at the offset pose.
    ///
    /// # Errors
    /// [`ClinicalError::GimbalLock`] when the angles are at a gimbal lock, [`ClinicalError`]
    /// for non-finite input.
    pub fn moments(
        &self,
        a: &OpenSimAngles,
        m: &OpenSimMoments,
    ) -> Result<SkeletonJoints, ClinicalError> {
        // With non-zero offsets the moment vector is rebuilt at the offset (skeleton) pose: exact
        // for the default zeros, an approximation otherwise.
        let c = self.clinical(a);
        let q = clinical_to_joints(&c)?;
        let q_axes = joint_axes_world(&q);
        let c_axes = clinical_axes_world(&c);
        let f = self.clinical_forces(m);
        // M with e_k·M = Q_k; a singular E is a gimbal lock, already rejected by
        // clinical_to_joints for the hips (middle angle ±90°).
        let moment = |e: [Vector3<f64>; 3], qf: [f64; 3], what: &'static str| {
            let em = Matrix3::from_columns(&e);
            em.transpose()
                .try_inverse()
                .map(|inv| inv * Vector3::from(qf))
                .ok_or(ClinicalError::GimbalLock {
                    what,
                    sequence: "y-x-z",
                    middle_deg: 90.0,
                })
        };
        let m_st = moment(
            [
                c_axes.st_hip_flexion,
                c_axes.st_hip_adduction,
                c_axes.st_hip_rotation,
            ],
            [f.st_hip_flexion, f.st_hip_adduction, f.st_hip_rotation],
            "stance hip moment",
        )?;
        let m_sw = moment(
            [
                c_axes.sw_hip_flexion,
                c_axes.sw_hip_adduction,
                c_axes.sw_hip_rotation,
            ],
            [f.sw_hip_flexion, f.sw_hip_adduction, f.sw_hip_rotation],
            "swing hip moment",
        )?;
        let m_tr = moment(
            [
                c_axes.trunk_flexion,
                c_axes.trunk_lateral_bend,
                c_axes.trunk_rotation,
            ],
            [f.trunk_flexion, f.trunk_lateral_bend, f.trunk_rotation],
            "lumbar moment",
        )?;
        Ok(SkeletonJoints {
            st_ankle_flex: m.ankle_angle_r,
            st_ankle_add: -m.subtalar_angle_r,
            // st_knee = −flexion: its torque is minus the flexion force = the extensor moment.
            st_knee: -f.st_knee_flexion,
            // The stance hip's child is the pelvis: the thigh acts on it with −M.
            st_hip_flex: -q_axes.st_hip_flex.dot(&m_st),
            st_hip_add: -q_axes.st_hip_add.dot(&m_st),
            st_hip_rot: -q_axes.st_hip_rot.dot(&m_st),
            sw_hip_rot: q_axes.sw_hip_rot.dot(&m_sw),
            sw_hip_add: q_axes.sw_hip_add.dot(&m_sw),
            sw_hip_flex: q_axes.sw_hip_flex.dot(&m_sw),
            sw_knee: f.sw_knee_flexion,
            lumbar_flex: q_axes.lumbar_flex.dot(&m_tr),
            lumbar_bend: q_axes.lumbar_bend.dot(&m_tr),
        })
    }
}

#[cfg(test)]
mod tests {
    //! Sign mapping, one test per skeleton joint, checked physically on the skeleton's geometry
    //! (segment lengths of docs/model.md, "Links"), plus loader errors.
    use super::*;
    use crate::gait::clinical::{joints_to_clinical, segments_from_joints, Jet};
    use crate::model::STANDARD_GRAVITY;

    const L1: f64 = 0.4344;
    const L2: f64 = 0.4222;
    const L3: f64 = 0.171;
    const L4: f64 = 0.4222;
    const L5: f64 = 0.4344;
    const L6: f64 = 0.5319;

    /// Landmarks of the skeleton at `q` (world): knee_st, hip_st, hip_sw, knee_sw, toe, shoulder.
    struct Points {
        knee_st: Vector3<f64>,
        hip_st: Vector3<f64>,
        hip_sw: Vector3<f64>,
        knee_sw: Vector3<f64>,
        toe: Vector3<f64>,
        shoulder: Vector3<f64>,
        pelvis_x: Vector3<f64>,
        thigh_st_x: Vector3<f64>,
        thigh_sw_x: Vector3<f64>,
    }

    fn points(q: &SkeletonJoints) -> Points {
        let s = segments_from_joints(&SkeletonJoints::<Jet>::constant(q));
        let knee_st = s.stance_shank.value() * Vector3::new(0.0, 0.0, L1);
        let hip_st = knee_st + s.stance_thigh.value() * Vector3::new(0.0, 0.0, L2);
        let p = s.pelvis.value();
        let hip_sw = hip_st + p * Vector3::new(0.0, L3, 0.0);
        let knee_sw = hip_sw + s.swing_thigh.value() * Vector3::new(0.0, 0.0, -L4);
        let toe = knee_sw + s.swing_shank.value() * Vector3::new(0.0, 0.0, -L5);
        let shoulder = hip_st
            + p * Vector3::new(0.0, L3 / 2.0, 0.0)
            + s.torso.value() * Vector3::new(0.0, L3 / 2.0, L6);
        Points {
            knee_st,
            hip_st,
            hip_sw,
            knee_sw,
            toe,
            shoulder,
            pelvis_x: p * Vector3::x(),
            thigh_st_x: s.stance_thigh.value() * Vector3::x(),
            thigh_sw_x: s.swing_thigh.value() * Vector3::x(),
        }
    }

    /// Skeleton pose of an OpenSim pose that is the default pose changed by `f`.
    fn pose(f: impl Fn(&mut OpenSimAngles)) -> (SkeletonJoints, Points) {
        let mut a = OpenSimAngles::default();
        f(&mut a);
        let q = clinical_to_joints(&OpenSimToSkeleton::default().clinical(&a)).unwrap();
        (q, points(&q))
    }

    /// Skeleton torques of a single OpenSim moment `f` at the default pose.
    fn torque(f: impl Fn(&mut OpenSimMoments)) -> SkeletonJoints {
        let mut m = OpenSimMoments::default();
        f(&mut m);
        OpenSimToSkeleton::default()
            .moments(&OpenSimAngles::default(), &m)
            .unwrap()
    }

    fn gait() -> NormalGait {
        NormalGait::embedded().unwrap()
    }

    /// The sample nearest to a cycle fraction.
    fn nearest(g: &NormalGait, cycle: f64) -> usize {
        (0..g.len())
            .min_by(|&i, &j| {
                let (a, b) = (
                    (g.angles[i].cycle - cycle).abs(),
                    (g.angles[j].cycle - cycle).abs(),
                );
                a.total_cmp(&b)
            })
            .unwrap()
    }

    #[test]
    fn embedded_files_load_with_the_readme_layout() {
        let g = gait();
        assert_eq!(g.len(), 76);
        let c = g.cycle();
        // First and last rows lie one 60 Hz frame outside the cycle (README §1).
        assert!((c[0] - (-0.012151)).abs() < 1e-9 && (c[75] - 1.0027).abs() < 1e-3);
        for (r, t) in g.angles.iter().zip(g.time()) {
            assert!((g.events.cycle_of_time(t) - r.cycle).abs() < 1e-4);
        }
        // Subtalar held at 0 by IK.
        let st = g.angle_column("subtalar_angle_r").unwrap();
        assert!(st.iter().all(|x| x.abs() < 1e-4));
        assert!(g.moment_column("no_such_column").is_none());
        assert_eq!(Sagittal2d::embedded().unwrap().samples.len(), 76);
        assert!((g.events.single_support_s() - 0.333 * 1.2317).abs() < 1e-12);
        // 60 Hz over 0.333 × 1.2317 s = 0.41 s: 24 or 25 frames.
        let ss = g.single_support_indices();
        assert!(ss.len() == 24 || ss.len() == 25, "{}", ss.len());
        assert_eq!(g.clinical_series().len(), 76);
        assert_eq!(g.skeleton_moment_series().unwrap().len(), 76);
    }

    #[test]
    fn bad_files_name_file_line_and_column() {
        let g = ANGLES_CSV.lines().collect::<Vec<_>>();
        let mut bad = g.clone();
        let row: Vec<String> = bad[5]
            .split(',')
            .enumerate()
            .map(|(i, f)| {
                if i == 9 {
                    "x1".to_string()
                } else {
                    f.to_string()
                }
            })
            .collect();
        let joined = row.join(",");
        bad[5] = &joined;
        let e = NormalGait::from_strs(&bad.join("\n"), "a.csv", MOMENTS_CSV, "m.csv").unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("a.csv")
                && msg.contains("line 6")
                && msg.contains("column 10")
                && msg.contains("hip_adduction_r_deg"),
            "{msg}"
        );
        let missing = ANGLES_CSV.replacen("knee_angle_l_deg", "knee_l", 1);
        let e = NormalGait::from_strs(&missing, "a.csv", MOMENTS_CSV, "m.csv").unwrap_err();
        assert!(
            matches!(
                e,
                DataError::MissingColumn {
                    column: "knee_angle_l_deg",
                    ..
                }
            ),
            "{e}"
        );
        let short: String = ANGLES_CSV.lines().take(10).collect::<Vec<_>>().join("\n");
        let e = NormalGait::from_strs(&short, "a.csv", MOMENTS_CSV, "m.csv").unwrap_err();
        assert!(
            matches!(
                e,
                DataError::RowCount {
                    rows: 76,
                    other_rows: 9,
                    ..
                }
            ),
            "{e}"
        );
        let e =
            NormalGait::from_paths(Path::new("/nonexistent/a.csv"), Path::new("m")).unwrap_err();
        assert!(e.to_string().contains("/nonexistent/a.csv"), "{e}");
    }

    /// OpenSim hip flexion moves the knee forward (+X); a flexor moment drives st_hip_flex up.
    #[test]
    fn st_hip_flex_sign() {
        let (q, p) = pose(|a| a.hip_flexion_r = 20.0);
        assert!(
            (p.knee_st - p.hip_st).x > 0.1,
            "stance knee must be forward of the hip"
        );
        // Pelvis level and exact: the leg leans back from the ankle, the hip flexes +20°.
        assert!((q.st_hip_flex - 20f64.to_radians()).abs() < 1e-12);
        assert!((q.st_ankle_flex + 20f64.to_radians()).abs() < 1e-12);
        // Flexor moment → positive torque; positive st_hip_flex increases clinical flexion.
        assert!((torque(|m| m.hip_flexion_r = 1.0).st_hip_flex - 1.0).abs() < 1e-12);
        let mut q2 = q;
        q2.st_hip_flex += 1e-3;
        let d = joints_to_clinical(&q2).unwrap().st_hip_flexion
            - joints_to_clinical(&q).unwrap().st_hip_flexion;
        assert!(d > 0.9e-3, "{d}");
    }

    /// Stance abduction moves the stance knee to −Y (lateral, right); the abductor peak
    /// −0.555 N·m/kg at cycle 0.46 is a positive st_hip_add torque, which lifts the swing side:
    /// the one that holds the pelvis level against gravity.
    #[test]
    fn st_hip_add_sign() {
        let (_, p) = pose(|a| a.hip_adduction_r = -10.0);
        assert!(
            (p.knee_st - p.hip_st).y < -0.05,
            "abducted right knee goes to −Y"
        );
        let g = gait();
        let i = nearest(&g, 0.46);
        assert!((g.moments[i].hip_adduction_r - (-0.555)).abs() < 0.02);
        let q = g.joints(i).unwrap();
        let tau = g.skeleton_moments(i).unwrap();
        assert!(
            tau.st_hip_add > 0.45 && tau.st_hip_add < 0.65,
            "{}",
            tau.st_hip_add
        );
        // Positive st_hip_add lifts the swing hip...
        let mut q2 = q;
        q2.st_hip_add += 1e-3;
        assert!(points(&q2).hip_sw.z > points(&q).hip_sw.z);
        // ...against gravity's moment about that axis, of the mass above the hip (pelvis and
        // torso at the pelvis COM side, swing leg under the swing hip; masses of docs/model.md, "Links").
        let pts = points(&q);
        let axis = joint_axes_world(&q).st_hip_add;
        let g_moment = |r: Vector3<f64>, m: f64| {
            (r - pts.hip_st).cross(&Vector3::new(0.0, 0.0, -STANDARD_GRAVITY * m))
        };
        let pel = (pts.hip_st + pts.hip_sw) / 2.0;
        let total = g_moment(pel, 5.0 + 39.953) + g_moment((pts.hip_sw + pts.knee_sw) / 2.0, 13.5);
        assert!(axis.dot(&total) < 0.0, "gravity must drop the swing side");
    }

    /// With the stance foot planted, the pelvis turning toward the swing side (OpenSim pelvis
    /// rotation > 0, right side forward) over a still leg is a positive st_hip_rot and an
    /// external rotation of the right hip; a pure axial twist of the straight stance leg (hip
    /// internal rotation, pelvis still) has no skeleton joint and is reported as the twist.
    /// An internal-rotator moment is a negative st_hip_rot torque (it turns the pelvis's swing
    /// side forward relative to the thigh, i.e. rotates the hip internally).
    #[test]
    fn st_hip_rot_sign() {
        let (q, p) = pose(|a| a.pelvis_rotation = 15.0);
        assert!(
            p.hip_sw.x < -0.03,
            "right side forward: the swing hip moves back"
        );
        assert!((q.st_hip_rot - 15f64.to_radians()).abs() < 1e-12);
        let c = joints_to_clinical(&q).unwrap();
        assert!((c.st_hip_rotation + 15f64.to_radians()).abs() < 1e-12);
        let a = OpenSimAngles {
            hip_rotation_r: 15.0,
            ..Default::default()
        };
        let c = OpenSimToSkeleton::default().clinical(&a);
        let sol =
            crate::gait::clinical::clinical_to_joints_jet(&ClinicalAngles::<Jet>::constant(&c))
                .unwrap();
        assert!((sol.stance_shank_twist.v - 15f64.to_radians()).abs() < 1e-12);
        assert!(points(&sol.joints.values()).thigh_st_x.y.abs() < 1e-12);
        assert!((torque(|m| m.hip_rotation_r = 1.0).st_hip_rot + 1.0).abs() < 1e-12);
        let mut q2 = q;
        q2.st_hip_rot -= 1e-3;
        assert!(
            joints_to_clinical(&q2).unwrap().st_hip_rotation
                > joints_to_clinical(&q).unwrap().st_hip_rotation
        );
    }

    /// OpenSim knee flexion (negative knee_angle) puts the stance knee in front of the ankle when
    /// thigh and pelvis are upright; an extensor moment is a positive st_knee torque, and positive
    /// st_knee extends the knee.
    #[test]
    fn st_knee_sign() {
        let (q, p) = pose(|a| a.knee_angle_r = -30.0);
        assert!(
            p.knee_st.x > 0.1,
            "flexed stance knee is forward of the ankle"
        );
        assert!((q.st_knee + 30f64.to_radians()).abs() < 1e-12);
        assert!((torque(|m| m.knee_angle_r = 1.0).st_knee - 1.0).abs() < 1e-12);
        let mut q2 = q;
        q2.st_knee += 1e-3;
        assert!(joints_to_clinical(&q2).unwrap().st_knee_flexion < -q.st_knee);
    }

    /// Posterior pelvic tilt in OpenSim with the leg held at the default pose leans the skeleton
    /// backward from the ankle; the shank-ankle joint's torque is OpenSim's dorsiflexor moment
    /// (foot = ground), so the plantarflexor peak −1.76 N·m/kg at cycle 0.52 resists the shank's
    /// forward rotation.
    #[test]
    fn st_ankle_flex_sign() {
        let (q, p) = pose(|a| a.pelvis_tilt = 10.0);
        // Posterior tilt: front of the pelvis up, and the whole stance leg (straight, hip at 0)
        // follows the pelvis: the knee moves back.
        assert!(p.pelvis_x.z > 0.1 && p.knee_st.x < -0.05);
        assert!((q.st_ankle_flex + 10f64.to_radians()).abs() < 1e-12);
        let g = gait();
        let i = nearest(&g, 0.52);
        let tau = g.skeleton_moments(i).unwrap();
        assert!((tau.st_ankle_flex - g.moments[i].ankle_angle_r).abs() < 1e-15);
        assert!(tau.st_ankle_flex < -1.6, "{}", tau.st_ankle_flex);
        // Negative torque on st_ankle_flex drives the shank backward (knee −X).
        let mut q2 = g.joints(i).unwrap();
        let x0 = points(&q2).knee_st.x;
        q2.st_ankle_flex -= 1e-3;
        assert!(points(&q2).knee_st.x < x0);
    }

    /// A level pelvis dropped on the stance side (OpenSim list > 0: right side down) with the
    /// legs at 0 tilts the stance shank toward −Y; an eversion moment (subtalar < 0) is a positive
    /// st_ankle_add torque.
    #[test]
    fn st_ankle_add_sign() {
        let (q, p) = pose(|a| a.pelvis_list = 5.0);
        assert!(
            p.hip_sw.z > p.hip_st.z,
            "right side down: the swing (left) hip is higher"
        );
        // The leg stays perpendicular to the pelvis, so the top of the shank moves toward −Y.
        assert!(p.knee_st.y < 0.0 && (q.st_ankle_add - 5f64.to_radians()).abs() < 1e-12);
        assert!((torque(|m| m.subtalar_angle_r = -1.0).st_ankle_add - 1.0).abs() < 1e-12);
    }

    /// Abduction moves the swing (left) knee to +Y; adduction moment → its torque through the
    /// z-x-y sequence.
    #[test]
    fn sw_hip_add_sign() {
        let (q, p) = pose(|a| a.hip_adduction_l = -10.0);
        assert!(
            (p.knee_sw - p.hip_sw).y > 0.05,
            "abducted left knee goes to +Y"
        );
        assert!((q.sw_hip_add - 10f64.to_radians()).abs() < 1e-12);
        // An adductor moment (+) on the left leg is −sw_hip_add (sw_hip_add + = abduction).
        assert!((torque(|m| m.hip_adduction_l = 1.0).sw_hip_add + 1.0).abs() < 1e-12);
    }

    /// Left hip flexion moves the swing knee forward; sw_hip_flex is an extension coordinate.
    #[test]
    fn sw_hip_flex_sign() {
        let (q, p) = pose(|a| a.hip_flexion_l = 25.0);
        assert!((p.knee_sw - p.hip_sw).x > 0.1);
        assert!((q.sw_hip_flex + 25f64.to_radians()).abs() < 1e-12);
        assert!((torque(|m| m.hip_flexion_l = 1.0).sw_hip_flex + 1.0).abs() < 1e-12);
    }

    /// Left internal rotation turns the thigh's front toward −Y (medial for the left leg).
    #[test]
    fn sw_hip_rot_sign() {
        let (q, p) = pose(|a| a.hip_rotation_l = 15.0);
        assert!(p.thigh_sw_x.y < -0.2);
        assert!((q.sw_hip_rot + 15f64.to_radians()).abs() < 1e-12);
        assert!((torque(|m| m.hip_rotation_l = 1.0).sw_hip_rot + 1.0).abs() < 1e-12);
    }

    /// Left knee flexion moves the swing toe backward of the knee; a flexor moment (OpenSim < 0)
    /// is a positive sw_knee torque.
    #[test]
    fn sw_knee_sign() {
        let (q, p) = pose(|a| a.knee_angle_l = -40.0);
        assert!((p.toe - p.knee_sw).x < -0.2);
        assert!((q.sw_knee - 40f64.to_radians()).abs() < 1e-12);
        assert!((torque(|m| m.knee_angle_l = -1.0).sw_knee - 1.0).abs() < 1e-12);
    }

    /// Lumbar extension tilts the shoulders backward; an extensor moment is a negative
    /// lumbar_flex torque.
    #[test]
    fn lumbar_flex_sign() {
        let (q, p) = pose(|a| a.lumbar_extension = 10.0);
        assert!(p.shoulder.x < -0.05);
        assert!((q.lumbar_flex + 10f64.to_radians()).abs() < 1e-12);
        assert!((torque(|m| m.lumbar_extension = 1.0).lumbar_flex + 1.0).abs() < 1e-12);
    }

    /// Bending toward the right moves the shoulders toward −Y (over the stance leg).
    #[test]
    fn lumbar_bend_sign() {
        let (q, p) = pose(|a| a.lumbar_bending = 10.0);
        assert!(p.shoulder.y < L3 - 0.05, "{}", p.shoulder.y);
        assert!((q.lumbar_bend - 10f64.to_radians()).abs() < 1e-12);
        assert!((torque(|m| m.lumbar_bending = 1.0).lumbar_bend - 1.0).abs() < 1e-12);
    }

    /// Virtual power: over every sample, the power of the skeleton's swing hip and knee
    /// torques for any joint rates equals the power of OpenSim's generalized forces for the
    /// clinical rates of the same motion (the mapping conserves power; the swing thigh's pose
    /// relative to the pelvis is represented exactly).
    #[test]
    fn swing_moment_map_conserves_power() {
        use crate::gait::clinical::joints_to_clinical_jet;
        let g = gait();
        let conv = OpenSimToSkeleton::default();
        for i in 0..g.len() {
            let tau = g.skeleton_moments(i).unwrap();
            let f = conv.clinical_forces(&g.moments[i]);
            let q = g.joints(i).unwrap();
            let rates = SkeletonJoints::from_array(std::array::from_fn(|k| 0.3 + 0.17 * k as f64));
            let cj = joints_to_clinical_jet(&SkeletonJoints::<Jet>::from_derivatives(
                &q,
                &rates,
                &SkeletonJoints::default(),
            ))
            .unwrap()
            .rates();
            let p_sw = tau.sw_hip_rot * rates.sw_hip_rot
                + tau.sw_hip_add * rates.sw_hip_add
                + tau.sw_hip_flex * rates.sw_hip_flex
                + tau.sw_knee * rates.sw_knee;
            let p_sw_os = f.sw_hip_flexion * cj.sw_hip_flexion
                + f.sw_hip_adduction * cj.sw_hip_adduction
                + f.sw_hip_rotation * cj.sw_hip_rotation
                + f.sw_knee_flexion * cj.sw_knee_flexion;
            assert!(
                (p_sw - p_sw_os).abs() < 1e-10,
                "sample {i}: {p_sw} vs {p_sw_os}"
            );
        }
    }

    /// Virtual power for every mapped group, stance hip included: at a pose the skeleton
    /// represents exactly (each sample with its stance-shank twist and trunk rotation removed),
    /// the power of the skeleton's hip, knee and lumbar torques for arbitrary joint rates equals
    /// the power of OpenSim's generalized forces on the clinical rates of the same motion. This
    /// checks the −M of the stance hip (whose child is the pelvis) and the knee signs.
    #[test]
    fn moment_map_conserves_power_at_representable_poses() {
        use crate::gait::clinical::joints_to_clinical_jet;
        let g = gait();
        let conv = OpenSimToSkeleton::default();
        let mut worst = 0.0f64;
        for i in 0..g.len() {
            let q = g.joints(i).unwrap();
            let c = joints_to_clinical(&q).unwrap();
            let a = conv.opensim(&c, &g.angles[i]);
            // The inverse map really is the inverse.
            let c2 = conv.clinical(&a);
            for (x, y) in c.to_array().iter().zip(c2.to_array()) {
                assert!((x - y).abs() < 1e-13);
            }
            let tau = conv.moments(&a, &g.moments[i]).unwrap();
            let f = conv.clinical_forces(&g.moments[i]);
            let rates = SkeletonJoints::from_array(std::array::from_fn(|k| {
                ((k as f64 * 1.7 + i as f64 * 0.3).sin()) * 2.0
            }));
            let cr = joints_to_clinical_jet(&SkeletonJoints::<Jet>::from_derivatives(
                &q,
                &rates,
                &SkeletonJoints::default(),
            ))
            .unwrap()
            .rates();
            let skip = ["st_ankle_flex", "st_ankle_add"];
            let p_skel: f64 = SkeletonJoints::<f64>::NAMES
                .iter()
                .zip(tau.to_array().iter().zip(rates.to_array()))
                .filter(|(n, _)| !skip.contains(n))
                .map(|(_, (t, r))| t * r)
                .sum();
            let groups = [
                "st_hip_flexion",
                "st_hip_adduction",
                "st_hip_rotation",
                "st_knee_flexion",
                "sw_hip_flexion",
                "sw_hip_adduction",
                "sw_hip_rotation",
                "sw_knee_flexion",
                "trunk_flexion",
                "trunk_lateral_bend",
                "trunk_rotation",
            ];
            let p_os: f64 = groups
                .iter()
                .map(|n| f.get(n).unwrap() * cr.get(n).unwrap())
                .sum();
            worst = worst.max((p_skel - p_os).abs());
            assert!(
                (p_skel - p_os).abs() < 1e-10,
                "sample {i}: {p_skel} vs {p_os}"
            );
        }
        assert!(worst < 1e-10);
    }
}
