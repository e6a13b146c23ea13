//! Segment parameters of the six-link gait skeleton and the URDF that carries them.
//!
//! The skeleton is the thesis's chapter 3 model (Fig. 3.1): stance shank, stance thigh,
//! pelvis, swing thigh, swing shank and torso, joined by the 12 revolute joints of
//! `urdf/gait_skeleton.urdf` (see `docs/model.md` for every joint, axis and sign).
//!
//! * [`thesis_model`] is the shipped `urdf/gait_skeleton.urdf` built into the library (no file
//!   to find at run time): `gait_dyn::gait::skeleton::thesis_model()?`.
//! * [`SkeletonParameters::thesis`] gives the thesis's numbers (Appendix C, `Parameters`
//!   and `Inertia1..6`), the same as the shipped `urdf/gait_skeleton.urdf`.
//! * [`SkeletonParameters::de_leva`] builds a subject-specific skeleton from body mass,
//!   height and sex with de Leva's (1996) tables, the way the thesis's numbers were derived
//!   (see that function for what it reproduces and what it cannot).
//! * [`SkeletonParameters::to_urdf`] writes the URDF (same names and layout as the
//!   shipped file), which the engine's `Model::from_urdf_str` reads.
//!
//! Each segment's centre of mass lies on its long axis at `com_fraction * length` from the
//! segment's *proximal joint of the chain* (the ankle for the stance shank, the knee for the
//! stance thigh, the stance hip for the pelvis, the swing hip for the swing thigh, the swing
//! knee for the swing shank, the pelvis COM for the torso), exactly as the thesis's `a_i`.

use std::fmt;

use thiserror::Error;

/// de Leva (1996) segment table as shipped in `data/de_leva_1996.csv` (BMC transcription,
/// CC BY 4.0; see the data README). Embedded so that the library never reads files at run time.
const DE_LEVA_CSV: &str = include_str!("../../data/de_leva_1996.csv");

/// The shipped thesis skeleton, `urdf/gait_skeleton.urdf`, embedded in the library.
pub const THESIS_URDF: &str = include_str!("../../urdf/gait_skeleton.urdf");

/// The thesis's 12-joint gait skeleton (chapter 3, Fig. 3.1; `urdf/gait_skeleton.urdf`, built
/// into the library so no path is needed): fixed at the stance ankle, the pelvis a 5 kg point
/// mass as in the thesis. That point mass leaves the full tree with a null motion, so forward
/// dynamics (ABA) on all 12 joints needs a pelvis inertia first, e.g.
/// `thesis_model()?.with_link_inertial("pelvis", 5.0, Vector3::new(0.0, 0.0855, 0.0),
/// Matrix3::identity() * 0.01)?` (see docs/model.md); inverse dynamics needs nothing.
///
/// # Errors
/// None in practice (the embedded file is tested); the engine's loader errors otherwise.
#[allow(clippy::result_large_err)] // the loader's error, once per call
pub fn thesis_model() -> Result<crate::model::Model, crate::io::LoadError> {
    crate::model::Model::from_urdf_str(THESIS_URDF)
}

/// Errors from building or validating skeleton parameters.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SkeletonError {
    /// A parameter is NaN or infinite.
    #[error("{segment}: {quantity} is not a finite number ({value})")]
    NonFinite {
        /// Segment (URDF link name).
        segment: &'static str,
        /// Which parameter.
        quantity: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A segment mass is negative.
    #[error("{segment}: mass {value} kg is negative")]
    NegativeMass {
        /// Segment (URDF link name).
        segment: &'static str,
        /// The offending mass, kg.
        value: f64,
    },
    /// A segment length is zero or negative.
    #[error("{segment}: length {value} m must be positive")]
    NonPositiveLength {
        /// Segment (URDF link name).
        segment: &'static str,
        /// The offending length, m.
        value: f64,
    },
    /// The centre-of-mass fraction puts the COM outside the segment.
    #[error("{segment}: COM fraction {value} is outside [0, 1] (COM off the segment)")]
    ComOutsideSegment {
        /// Segment (URDF link name).
        segment: &'static str,
        /// The offending fraction of the segment length.
        value: f64,
    },
    /// A principal moment of inertia is negative.
    #[error("{segment}: principal inertia about {axis} is negative ({value} kg m^2)")]
    NegativeInertia {
        /// Segment (URDF link name).
        segment: &'static str,
        /// Link axis ("x", "y" or "z").
        axis: &'static str,
        /// The offending moment, kg m^2.
        value: f64,
    },
    /// The principal moments violate the triangle inequality (no real mass distribution has them).
    #[error(
        "{segment}: principal inertias ({ixx}, {iyy}, {izz}) kg m^2 violate the triangle \
         inequality (each must be at most the sum of the other two)"
    )]
    TriangleInequality {
        /// Segment (URDF link name).
        segment: &'static str,
        /// Moment about x, kg m^2.
        ixx: f64,
        /// Moment about y, kg m^2.
        iyy: f64,
        /// Moment about z, kg m^2.
        izz: f64,
    },
    /// A massless segment was given a rotational inertia.
    #[error("{segment}: zero mass but non-zero rotational inertia")]
    InertiaWithoutMass {
        /// Segment (URDF link name).
        segment: &'static str,
    },
    /// A subject descriptor (body mass, height) is not a positive finite number.
    #[error("subject {quantity} must be a positive finite number, got {value}")]
    InvalidSubject {
        /// "body mass (kg)" or "height (m)".
        quantity: &'static str,
        /// The offending value.
        value: f64,
    },
    /// The leg segments and pelvis outweigh the body: no mass is left for the torso.
    #[error("no mass left for the torso: body {body_mass} kg, legs and pelvis {rest} kg")]
    NoTorsoMass {
        /// Body mass, kg.
        body_mass: f64,
        /// Mass of the four leg segments and the pelvis, kg.
        rest: f64,
    },
    /// The embedded de Leva table is malformed or lacks a row.
    #[error("de Leva table (data/de_leva_1996.csv): {0}")]
    Table(String),
}

/// Which of de Leva's (1996) sex-specific tables to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sex {
    /// de Leva's male table (Zatsiorsky–Seluyanov sample: mean 73.0 kg, 1741 mm).
    Male,
    /// de Leva's female table (mean 61.99 kg, 1735 mm).
    Female,
}

impl Sex {
    fn table_name(self) -> &'static str {
        match self {
            Sex::Male => "male",
            Sex::Female => "female",
        }
    }
}

impl std::str::FromStr for Sex {
    type Err = String;
    /// Parses "male"/"m" or "female"/"f" (any case).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "male" | "m" => Ok(Sex::Male),
            "female" | "f" => Ok(Sex::Female),
            other => Err(format!("unknown sex '{other}' (expected male or female)")),
        }
    }
}

/// The six segments, in the order of the thesis's link numbers 1..6.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Segment {
    /// Link 1, stance-side shank (m1, L1, a1).
    StanceShank,
    /// Link 2, stance-side thigh (m2, L2, a2).
    StanceThigh,
    /// Link 3, pelvis (m3, L3, a3).
    Pelvis,
    /// Link 4, swing-side thigh (m4, L4, a4).
    SwingThigh,
    /// Link 5, swing-side shank (m5, L5, a5).
    SwingShank,
    /// Link 6, torso: head, arms and trunk (m6, L6, a6).
    Torso,
}

impl Segment {
    /// All six, in thesis link order.
    pub const ALL: [Segment; 6] = [
        Segment::StanceShank,
        Segment::StanceThigh,
        Segment::Pelvis,
        Segment::SwingThigh,
        Segment::SwingShank,
        Segment::Torso,
    ];

    /// The URDF link name.
    pub fn link_name(self) -> &'static str {
        match self {
            Segment::StanceShank => "stance_shank",
            Segment::StanceThigh => "stance_thigh",
            Segment::Pelvis => "pelvis",
            Segment::SwingThigh => "swing_thigh",
            Segment::SwingShank => "swing_shank",
            Segment::Torso => "torso",
        }
    }

    /// The thesis's link number (1..6), the index of its m_i, L_i, a_i and Inertia_i.
    pub fn thesis_number(self) -> usize {
        match self {
            Segment::StanceShank => 1,
            Segment::StanceThigh => 2,
            Segment::Pelvis => 3,
            Segment::SwingThigh => 4,
            Segment::SwingShank => 5,
            Segment::Torso => 6,
        }
    }

    /// Where `com_fraction` is measured from.
    pub fn com_reference(self) -> &'static str {
        match self {
            Segment::StanceShank => "ankle",
            Segment::StanceThigh => "stance knee",
            Segment::Pelvis => "stance hip",
            Segment::SwingThigh => "swing hip",
            Segment::SwingShank => "swing knee",
            Segment::Torso => "pelvis COM",
        }
    }
}

/// Mass properties and geometry of one segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentParameters {
    /// Mass m_i, kg.
    pub mass: f64,
    /// Length L_i, m (joint to joint; the pelvis: hip to hip; the torso: pelvis COM to shoulder height).
    pub length: f64,
    /// COM distance from the segment's proximal joint of the chain as a fraction of `length`
    /// (the thesis's a_i / L_i).
    pub com_fraction: f64,
    /// Principal moments of inertia about the COM in the link axes (x forward, y lateral,
    /// z along the segment), kg m^2.
    pub inertia: [f64; 3],
}

impl SegmentParameters {
    /// A segment from its mass, length, COM fraction and principal inertias.
    pub fn new(mass: f64, length: f64, com_fraction: f64, inertia: [f64; 3]) -> Self {
        SegmentParameters {
            mass,
            length,
            com_fraction,
            inertia,
        }
    }

    /// The thesis's a_i: COM distance from the proximal joint of the chain, m.
    pub fn com_offset(&self) -> f64 {
        self.com_fraction * self.length
    }

    /// Checks that the numbers describe a physical rigid body; `segment` names it in errors.
    ///
    /// # Errors
    /// [`SkeletonError`] naming the first segment and quantity at fault: non-finite, negative
    /// mass or inertia, a non-positive length, a centre of mass outside the segment, rotational
    /// inertia without mass, principal moments violating the triangle inequality.
    pub fn validate(&self, segment: Segment) -> Result<(), SkeletonError> {
        let name = segment.link_name();
        let finite = |quantity: &'static str, value: f64| {
            if value.is_finite() {
                Ok(())
            } else {
                Err(SkeletonError::NonFinite {
                    segment: name,
                    quantity,
                    value,
                })
            }
        };
        finite("mass", self.mass)?;
        finite("length", self.length)?;
        finite("COM fraction", self.com_fraction)?;
        finite("inertia ixx", self.inertia[0])?;
        finite("inertia iyy", self.inertia[1])?;
        finite("inertia izz", self.inertia[2])?;
        if self.mass < 0.0 {
            return Err(SkeletonError::NegativeMass {
                segment: name,
                value: self.mass,
            });
        }
        if self.length <= 0.0 {
            return Err(SkeletonError::NonPositiveLength {
                segment: name,
                value: self.length,
            });
        }
        if !(0.0..=1.0).contains(&self.com_fraction) {
            return Err(SkeletonError::ComOutsideSegment {
                segment: name,
                value: self.com_fraction,
            });
        }
        for (axis, &value) in ["x", "y", "z"].iter().zip(self.inertia.iter()) {
            if value < 0.0 {
                return Err(SkeletonError::NegativeInertia {
                    segment: name,
                    axis,
                    value,
                });
            }
        }
        let [ixx, iyy, izz] = self.inertia;
        // Principal moments of a real body satisfy I_a <= I_b + I_c (each is a sum of two
        // second moments of the mass distribution); allow rounding of a stored table.
        let slack = 1e-12 * (ixx + iyy + izz);
        if ixx > iyy + izz + slack || iyy > ixx + izz + slack || izz > ixx + iyy + slack {
            return Err(SkeletonError::TriangleInequality {
                segment: name,
                ixx,
                iyy,
                izz,
            });
        }
        if self.mass == 0.0 && (ixx > 0.0 || iyy > 0.0 || izz > 0.0) {
            return Err(SkeletonError::InertiaWithoutMass { segment: name });
        }
        Ok(())
    }
}

/// The six segments of the gait skeleton (thesis links 1..6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SkeletonParameters {
    /// Link 1: stance shank; COM measured from the ankle.
    pub stance_shank: SegmentParameters,
    /// Link 2: stance thigh; COM measured from the stance knee.
    pub stance_thigh: SegmentParameters,
    /// Link 3: pelvis; `length` is the hip-to-hip distance L3, COM measured from the stance hip.
    pub pelvis: SegmentParameters,
    /// Link 4: swing thigh; COM measured from the swing hip.
    pub swing_thigh: SegmentParameters,
    /// Link 5: swing shank; COM measured from the swing knee; the toe is at `length`.
    pub swing_shank: SegmentParameters,
    /// Link 6: torso; COM measured from the pelvis COM; the shoulder is `length` above it.
    pub torso: SegmentParameters,
}

/// One row of the embedded de Leva table.
#[derive(Debug, Clone, Copy)]
struct DeLevaRow {
    mass_fraction: f64,
    cm_fraction: f64,
    /// Radii of gyration / length about the sagittal (antero-posterior, x), transverse
    /// (medio-lateral, y) and longitudinal (z) axes.
    rg: [f64; 3],
}

/// de Leva's (1996) mean segment lengths of the Zatsiorsky–Seluyanov sample, m, which the
/// data file lacks: de Leva P., "Adjustments to Zatsiorsky–Seluyanov's segment inertia
/// parameters", J. Biomech. 29(9):1223–1230, 1996 (table of adjusted parameters, "length"
/// column). The male thigh 422.2 mm and trunk 531.9 mm are the thesis's L2 and L6; the male
/// shank 434.0 mm is the length the thesis's shank inertias were computed with.
struct DeLevaLengths {
    stature: f64,
    mean_mass: f64,
    thigh: f64, // HJC–KJC
    shank: f64, // KJC–LMAL
    trunk: f64, // SUPR–MIDH
}

const DE_LEVA_MALE: DeLevaLengths = DeLevaLengths {
    stature: 1.741,
    mean_mass: 73.0,
    thigh: 0.4222,
    shank: 0.4340,
    trunk: 0.5319,
};

const DE_LEVA_FEMALE: DeLevaLengths = DeLevaLengths {
    stature: 1.735,
    mean_mass: 61.99,
    thigh: 0.3685,
    shank: 0.4323,
    trunk: 0.5293,
};

/// The thesis's pelvis: 5 kg for de Leva's 73 kg mean male (Appendix C, m3 = 5).
const THESIS_PELVIS_MASS_FRACTION: f64 = 5.0 / 73.0;
/// The thesis's hip-to-hip distance L3 = 0.171 m at de Leva's 1741 mm male stature.
const THESIS_PELVIS_WIDTH_FRACTION: f64 = 0.171 / 1.741;

fn de_leva_row(segment: &str, origin: &str, sex: Sex) -> Result<DeLevaRow, SkeletonError> {
    let mut lines = DE_LEVA_CSV.lines();
    let header = lines
        .next()
        .ok_or_else(|| SkeletonError::Table("empty file".into()))?;
    let columns: Vec<&str> = header.split(',').map(str::trim).collect();
    let col = |name: &str| {
        columns
            .iter()
            .position(|c| *c == name)
            .ok_or_else(|| SkeletonError::Table(format!("missing column '{name}'")))
    };
    let (c_seg, c_orig, c_sex) = (col("segment")?, col("endpoint_origin")?, col("sex")?);
    let c_mass = col("mass_fraction_of_body")?;
    let c_cm = col("cm_position_fraction_from_origin")?;
    let c_rs = col("rg_sagittal_fraction_of_length")?;
    let c_rt = col("rg_transverse_fraction_of_length")?;
    let c_rl = col("rg_longitudinal_fraction_of_length")?;
    for (n, line) in lines.enumerate() {
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields.len() < columns.len() {
            continue;
        }
        if fields[c_seg] == segment && fields[c_orig] == origin && fields[c_sex] == sex.table_name()
        {
            let num = |c: usize| {
                fields[c].parse::<f64>().map_err(|e| {
                    SkeletonError::Table(format!("line {}: '{}': {e}", n + 2, fields[c]))
                })
            };
            return Ok(DeLevaRow {
                mass_fraction: num(c_mass)?,
                cm_fraction: num(c_cm)?,
                rg: [num(c_rs)?, num(c_rt)?, num(c_rl)?],
            });
        }
    }
    Err(SkeletonError::Table(format!(
        "no row for {segment} (from {origin}), {}",
        sex.table_name()
    )))
}

/// Principal inertias m (r L)^2 with de Leva's sagittal radius about x (antero-posterior),
/// transverse about y (medio-lateral), longitudinal about z.
fn inertia_from_rg(mass: f64, length: f64, rg: [f64; 3]) -> [f64; 3] {
    rg.map(|r| mass * (r * length) * (r * length))
}

impl SkeletonParameters {
    /// The thesis's parameters (Appendix C: `Parameters`, `Inertia1..6`; BW = 71.953 kg).
    ///
    /// These are the numbers of the shipped `urdf/gait_skeleton.urdf`, including the
    /// thesis's choices that [`SkeletonParameters::de_leva`] does not repeat: L1 = L5 = 0.4344 m,
    /// shank and torso inertias with the larger ("sagittal") radius about y, a 39.953 kg torso,
    /// and a point-mass pelvis (zero inertia, which makes the full tree singular; see
    /// `docs/model.md`).
    pub fn thesis() -> Self {
        let shank_inertia = [0.0369, 0.0387, 0.0063];
        let thigh_inertia = [0.199, 0.199, 0.0409];
        SkeletonParameters {
            stance_shank: SegmentParameters::new(3.16, 0.4344, 0.5541, shank_inertia),
            stance_thigh: SegmentParameters::new(10.34, 0.4222, 0.5905, thigh_inertia),
            pelvis: SegmentParameters::new(5.0, 0.171, 0.5, [0.0; 3]),
            swing_thigh: SegmentParameters::new(10.34, 0.4222, 0.4095, thigh_inertia),
            swing_shank: SegmentParameters::new(3.16, 0.4344, 0.4459, shank_inertia),
            torso: SegmentParameters::new(39.953, 0.5319, 0.5534, [1.567, 1.801, 0.475]),
        }
    }

    /// A subject-specific skeleton from de Leva's (1996) tables.
    ///
    /// * Lengths: de Leva's mean segment lengths (thigh HJC–KJC, shank KJC–LMAL, trunk
    ///   SUPR–MIDH) scaled by `height_m` / de Leva's mean stature (1.741 m male, 1.735 m
    ///   female).
    /// * Thigh and shank: mass fraction × body mass; COM fraction from the table (shank row
    ///   "Shank 2", KJC–LMAL, 44.59 % from the knee for males, as the thesis); inertia
    ///   m (r L)² with the sagittal radius about x, transverse about y, longitudinal about z.
    /// * Pelvis: the thesis's point mass, scaled: 5 kg per 73 kg of body mass, hip-to-hip
    ///   distance 0.171 m per 1.741 m of height, zero inertia (give it one with
    ///   [`SkeletonParameters::with_pelvis_inertia`] for forward dynamics on the full tree).
    /// * Torso (head, arms, trunk): the remainder of the body mass, so the model weighs
    ///   exactly `body_mass_kg`; length L6 = the trunk length; COM at de Leva's trunk COM
    ///   (SUPR–MIDH row) measured up from the mid-hip; inertia from the trunk's radii of
    ///   gyration with the torso's mass.
    ///
    /// **How the thesis's numbers come out.** The thesis used de Leva's *mean male subject*
    /// (73.0 kg, 1.741 m), not its BW = 71.953 kg: `de_leva(73.0, 1.741, Sex::Male)` gives the
    /// thigh 10.337 kg and shank 3.161 kg (thesis 10.34, 3.16), L2 = 0.4222 m and L6 = 0.5319 m
    /// exactly, and the thigh and shank inertias to the thesis's last digit. The thesis's
    /// 71.953 kg is just the sum of its six masses (32 kg of legs and pelvis + 39.953 kg of
    /// torso). Not reproduced, and stated in `docs/model.md`: its L1 = 0.4344 m (its inertias
    /// use 0.434 m), its torso mass, COM fraction 0.5534 (de Leva: 0.5514) and inertias, and
    /// its x/y swap of the shank inertias.
    ///
    /// # Errors
    /// [`SkeletonError::InvalidSubject`] for a non-finite or non-positive mass or height,
    /// [`SkeletonError::NoTorsoMass`] when the segments leave no mass for the torso, and those
    /// of `validate`.
    pub fn de_leva(body_mass_kg: f64, height_m: f64, sex: Sex) -> Result<Self, SkeletonError> {
        if !(body_mass_kg.is_finite() && body_mass_kg > 0.0) {
            return Err(SkeletonError::InvalidSubject {
                quantity: "body mass (kg)",
                value: body_mass_kg,
            });
        }
        if !(height_m.is_finite() && height_m > 0.0) {
            return Err(SkeletonError::InvalidSubject {
                quantity: "height (m)",
                value: height_m,
            });
        }
        let table = match sex {
            Sex::Male => &DE_LEVA_MALE,
            Sex::Female => &DE_LEVA_FEMALE,
        };
        let scale = height_m / table.stature;
        let thigh = de_leva_row("Thigh", "HJC", sex)?;
        let shank = de_leva_row("Shank 2", "KJC", sex)?;
        let trunk = de_leva_row("Trunk", "SUPR", sex)?;

        let thigh_len = table.thigh * scale;
        let thigh_mass = thigh.mass_fraction * body_mass_kg;
        let thigh_inertia = inertia_from_rg(thigh_mass, thigh_len, thigh.rg);
        let shank_len = table.shank * scale;
        let shank_mass = shank.mass_fraction * body_mass_kg;
        let shank_inertia = inertia_from_rg(shank_mass, shank_len, shank.rg);

        let pelvis_mass = THESIS_PELVIS_MASS_FRACTION * body_mass_kg;
        let pelvis_width = THESIS_PELVIS_WIDTH_FRACTION * height_m;

        let rest = 2.0 * (thigh_mass + shank_mass) + pelvis_mass;
        let torso_mass = body_mass_kg - rest;
        if torso_mass <= 0.0 {
            return Err(SkeletonError::NoTorsoMass {
                body_mass: body_mass_kg,
                rest,
            });
        }
        let torso_len = table.trunk * scale;
        let torso_inertia = inertia_from_rg(torso_mass, torso_len, trunk.rg);

        let skeleton = SkeletonParameters {
            // The stance chain runs distal to proximal: COM fractions from the distal joint.
            stance_shank: SegmentParameters::new(
                shank_mass,
                shank_len,
                1.0 - shank.cm_fraction,
                shank_inertia,
            ),
            stance_thigh: SegmentParameters::new(
                thigh_mass,
                thigh_len,
                1.0 - thigh.cm_fraction,
                thigh_inertia,
            ),
            pelvis: SegmentParameters::new(pelvis_mass, pelvis_width, 0.5, [0.0; 3]),
            swing_thigh: SegmentParameters::new(
                thigh_mass,
                thigh_len,
                thigh.cm_fraction,
                thigh_inertia,
            ),
            swing_shank: SegmentParameters::new(
                shank_mass,
                shank_len,
                shank.cm_fraction,
                shank_inertia,
            ),
            // de Leva's trunk COM is measured from SUPR (top); the torso's from the mid-hip.
            torso: SegmentParameters::new(
                torso_mass,
                torso_len,
                1.0 - trunk.cm_fraction,
                torso_inertia,
            ),
        };
        skeleton.validate()?;
        Ok(skeleton)
    }

    /// de Leva's mean subject for `sex` (73.0 kg, 1.741 m male; 61.99 kg, 1.735 m female):
    /// `(body_mass_kg, height_m)`.
    pub fn de_leva_mean_subject(sex: Sex) -> (f64, f64) {
        match sex {
            Sex::Male => (DE_LEVA_MALE.mean_mass, DE_LEVA_MALE.stature),
            Sex::Female => (DE_LEVA_FEMALE.mean_mass, DE_LEVA_FEMALE.stature),
        }
    }

    /// The same skeleton with the pelvis given principal inertias (x, y, z) about its COM,
    /// kg m^2; validated. A non-zero inertia about y removes the full tree's null motion.
    ///
    /// # Errors
    /// [`SkeletonError`] for a non-finite or negative inertia.
    pub fn with_pelvis_inertia(mut self, inertia: [f64; 3]) -> Result<Self, SkeletonError> {
        self.pelvis.inertia = inertia;
        self.pelvis.validate(Segment::Pelvis)?;
        Ok(self)
    }

    /// The parameters of one segment.
    pub fn segment(&self, segment: Segment) -> &SegmentParameters {
        match segment {
            Segment::StanceShank => &self.stance_shank,
            Segment::StanceThigh => &self.stance_thigh,
            Segment::Pelvis => &self.pelvis,
            Segment::SwingThigh => &self.swing_thigh,
            Segment::SwingShank => &self.swing_shank,
            Segment::Torso => &self.torso,
        }
    }

    /// Mutable access to one segment (for editing a patient's model).
    pub fn segment_mut(&mut self, segment: Segment) -> &mut SegmentParameters {
        match segment {
            Segment::StanceShank => &mut self.stance_shank,
            Segment::StanceThigh => &mut self.stance_thigh,
            Segment::Pelvis => &mut self.pelvis,
            Segment::SwingThigh => &mut self.swing_thigh,
            Segment::SwingShank => &mut self.swing_shank,
            Segment::Torso => &mut self.torso,
        }
    }

    /// Sum of the six segment masses, kg (the thesis's BW).
    pub fn total_mass(&self) -> f64 {
        Segment::ALL.iter().map(|&s| self.segment(s).mass).sum()
    }

    /// Checks every segment ([`SegmentParameters::validate`]).
    ///
    /// # Errors
    /// [`SkeletonError`] naming the first segment and quantity at fault.
    pub fn validate(&self) -> Result<(), SkeletonError> {
        Segment::ALL
            .iter()
            .try_for_each(|&s| self.segment(s).validate(s))
    }

    /// The skeleton as URDF text, with the names, joint order and layout of the shipped
    /// `urdf/gait_skeleton.urdf` (12 revolute joints, massless intermediate links without
    /// `<inertial>`, fixed frames `swing_toe` and `shoulder`).
    ///
    /// This writes the numbers as they are; call [`SkeletonParameters::validate`] first
    /// (the engine's URDF reader also rejects non-physical inertias).
    pub fn to_urdf(&self) -> String {
        let p = self;
        let l1 = p.stance_shank.length;
        let l2 = p.stance_thigh.length;
        let l3 = p.pelvis.length;
        let a3 = p.pelvis.com_offset();
        let l4 = p.swing_thigh.length;
        let l5 = p.swing_shank.length;
        let l6 = p.torso.length;
        let mut u = String::new();
        u.push_str("<?xml version=\"1.0\"?>\n");
        u.push_str(
            "<!-- Gait skeleton written by gait_dyn::gait::skeleton::SkeletonParameters::to_urdf.\n     \
             Same layout as urdf/gait_skeleton.urdf (see docs/model.md): world X forward, Y from the\n     \
             stance hip to the swing hip, Z up, stance ankle at the origin; SI units. -->\n",
        );
        u.push_str("<robot name=\"gait_skeleton\">\n  <link name=\"world\"/>\n");
        let o = [0.0, 0.0, 0.0];
        // stance ankle: thesis phi1 (y) then psi1 (x)
        revolute(
            &mut u,
            "st_ankle_flex",
            "world",
            "st_ankle_flex_link",
            o,
            "0 1 0",
        );
        massless(&mut u, "st_ankle_flex_link");
        revolute(
            &mut u,
            "st_ankle_add",
            "st_ankle_flex_link",
            "stance_shank",
            o,
            "1 0 0",
        );
        body(
            &mut u,
            "stance_shank",
            &p.stance_shank,
            [0.0, 0.0, p.stance_shank.com_offset()],
        );
        revolute(
            &mut u,
            "st_knee",
            "stance_shank",
            "stance_thigh",
            [0.0, 0.0, l1],
            "0 1 0",
        );
        body(
            &mut u,
            "stance_thigh",
            &p.stance_thigh,
            [0.0, 0.0, p.stance_thigh.com_offset()],
        );
        // stance hip: flex (y), add (x), rot (z): pelvis = R_y(phi3) R_x(psi3) R_z(theta3)
        revolute(
            &mut u,
            "st_hip_flex",
            "stance_thigh",
            "st_hip_flex_link",
            [0.0, 0.0, l2],
            "0 1 0",
        );
        massless(&mut u, "st_hip_flex_link");
        revolute(
            &mut u,
            "st_hip_add",
            "st_hip_flex_link",
            "st_hip_add_link",
            o,
            "1 0 0",
        );
        massless(&mut u, "st_hip_add_link");
        revolute(
            &mut u,
            "st_hip_rot",
            "st_hip_add_link",
            "pelvis",
            o,
            "0 0 1",
        );
        body(&mut u, "pelvis", &p.pelvis, [0.0, a3, 0.0]);
        // swing hip at (0, L3, 0): rot (z), add (x), flex (y)
        revolute(
            &mut u,
            "sw_hip_rot",
            "pelvis",
            "sw_hip_rot_link",
            [0.0, l3, 0.0],
            "0 0 1",
        );
        massless(&mut u, "sw_hip_rot_link");
        revolute(
            &mut u,
            "sw_hip_add",
            "sw_hip_rot_link",
            "sw_hip_add_link",
            o,
            "1 0 0",
        );
        massless(&mut u, "sw_hip_add_link");
        revolute(
            &mut u,
            "sw_hip_flex",
            "sw_hip_add_link",
            "swing_thigh",
            o,
            "0 1 0",
        );
        body(
            &mut u,
            "swing_thigh",
            &p.swing_thigh,
            [0.0, 0.0, -p.swing_thigh.com_offset()],
        );
        revolute(
            &mut u,
            "sw_knee",
            "swing_thigh",
            "swing_shank",
            [0.0, 0.0, -l4],
            "0 1 0",
        );
        body(
            &mut u,
            "swing_shank",
            &p.swing_shank,
            [0.0, 0.0, -p.swing_shank.com_offset()],
        );
        fixed(
            &mut u,
            "swing_toe_fixed",
            "swing_shank",
            "swing_toe",
            [0.0, 0.0, -l5],
        );
        massless(&mut u, "swing_toe");
        // lumbar at the pelvis COM: flex (y), bend (x) = thesis psi6
        revolute(
            &mut u,
            "lumbar_flex",
            "pelvis",
            "lumbar_flex_link",
            [0.0, a3, 0.0],
            "0 1 0",
        );
        massless(&mut u, "lumbar_flex_link");
        revolute(
            &mut u,
            "lumbar_bend",
            "lumbar_flex_link",
            "torso",
            o,
            "1 0 0",
        );
        body(&mut u, "torso", &p.torso, [0.0, 0.0, p.torso.com_offset()]);
        // crutch force point, eq. 3.28: (0, a3, L6) from the pelvis COM in the torso frame
        fixed(&mut u, "shoulder_fixed", "torso", "shoulder", [0.0, a3, l6]);
        massless(&mut u, "shoulder");
        u.push_str("</robot>\n");
        u
    }

    /// A plain-text table of the six segments (mass, length, COM, inertias), for reports.
    pub fn segment_table(&self) -> String {
        self.to_string()
    }
}

impl fmt::Display for SkeletonParameters {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{:<3} {:<13} {:>9} {:>8} {:>8} {:>8} {:<12} {:>9} {:>9} {:>9}",
            "#", "segment", "mass kg", "L m", "a/L", "a m", "a from", "Ixx", "Iyy", "Izz"
        )?;
        for s in Segment::ALL {
            let p = self.segment(s);
            writeln!(
                f,
                "{:<3} {:<13} {:>9.4} {:>8.4} {:>8.4} {:>8.4} {:<12} {:>9.5} {:>9.5} {:>9.5}",
                s.thesis_number(),
                s.link_name(),
                p.mass,
                p.length,
                p.com_fraction,
                p.com_offset(),
                s.com_reference(),
                p.inertia[0],
                p.inertia[1],
                p.inertia[2]
            )?;
        }
        write!(f, "total mass {:.4} kg", self.total_mass())
    }
}

/// A number for the URDF: at most 12 decimals (0.5541 * 0.4344 prints as 0.24070104), or
/// full precision when that would lose more than 1e-12 relative (very small values).
fn num(x: f64) -> String {
    let mut s = format!("{x:.12}");
    if s.contains('.') {
        while s.ends_with('0') {
            s.pop();
        }
        if s.ends_with('.') {
            s.pop();
        }
    }
    if s == "-0" {
        s = "0".into();
    }
    match s.parse::<f64>() {
        Ok(back) if (back - x).abs() <= 1e-12 * x.abs() => s,
        _ => format!("{x:e}"),
    }
}

fn xyz(v: [f64; 3]) -> String {
    format!("{} {} {}", num(v[0]), num(v[1]), num(v[2]))
}

fn revolute(u: &mut String, name: &str, parent: &str, child: &str, origin: [f64; 3], axis: &str) {
    u.push_str(&format!(
        "  <joint name=\"{name}\" type=\"revolute\">\n    <parent link=\"{parent}\"/>\n    \
         <child link=\"{child}\"/>\n    <origin xyz=\"{}\" rpy=\"0 0 0\"/>\n    \
         <axis xyz=\"{axis}\"/>\n    <limit lower=\"-3.141592653589793\" \
         upper=\"3.141592653589793\" effort=\"1000\" velocity=\"100\"/>\n  </joint>\n",
        xyz(origin)
    ));
}

fn fixed(u: &mut String, name: &str, parent: &str, child: &str, origin: [f64; 3]) {
    u.push_str(&format!(
        "  <joint name=\"{name}\" type=\"fixed\">\n    <parent link=\"{parent}\"/>\n    \
         <child link=\"{child}\"/>\n    <origin xyz=\"{}\" rpy=\"0 0 0\"/>\n  </joint>\n",
        xyz(origin)
    ));
}

fn massless(u: &mut String, name: &str) {
    u.push_str(&format!("  <link name=\"{name}\"/>\n"));
}

fn body(u: &mut String, name: &str, p: &SegmentParameters, com: [f64; 3]) {
    u.push_str(&format!(
        "  <link name=\"{name}\">\n    <inertial>\n      <origin xyz=\"{}\" rpy=\"0 0 0\"/>\n      \
         <mass value=\"{}\"/>\n      <inertia ixx=\"{}\" ixy=\"0\" ixz=\"0\" iyy=\"{}\" iyz=\"0\" \
         izz=\"{}\"/>\n    </inertial>\n  </link>\n",
        xyz(com),
        num(p.mass),
        num(p.inertia[0]),
        num(p.inertia[1]),
        num(p.inertia[2])
    ));
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    #[test]
    fn thesis_masses_sum_to_bw_and_offsets_are_exact_products() {
        let p = SkeletonParameters::thesis();
        // Appendix C: BW = 71.953 kg is the sum of m1..m6.
        assert!(close(p.total_mass(), 71.953, 1e-9));
        assert_eq!(p.stance_shank.com_offset(), 0.5541 * 0.4344);
        assert_eq!(p.stance_thigh.com_offset(), 0.5905 * 0.4222);
        assert_eq!(p.pelvis.com_offset(), 0.171 / 2.0);
        assert_eq!(p.swing_thigh.com_offset(), 0.4095 * 0.4222);
        assert_eq!(p.swing_shank.com_offset(), 0.4459 * 0.4344);
        assert_eq!(p.torso.com_offset(), 0.5534 * 0.5319);
        assert!(p.validate().is_ok());
    }

    /// de Leva's mean male (73.0 kg, 1.741 m) reproduces the thesis's de Leva-derived numbers
    /// within the rounding of its table; the tolerance of each quantity is half a unit of the
    /// thesis's last printed digit unless stated.
    #[test]
    fn de_leva_mean_male_reproduces_the_thesis_numbers() {
        let t = SkeletonParameters::thesis();
        let d = SkeletonParameters::de_leva(73.0, 1.741, Sex::Male).unwrap();
        for (dl, th) in [
            (&d.stance_thigh, &t.stance_thigh),
            (&d.swing_thigh, &t.swing_thigh),
        ] {
            assert!(close(dl.mass, th.mass, 0.005), "thigh mass {}", dl.mass); // 10.34
            assert!(close(dl.length, th.length, 0.00005)); // 0.4222
            assert!(close(dl.com_fraction, th.com_fraction, 1e-12)); // 0.5905 / 0.4095
            assert!(close(dl.inertia[0], th.inertia[0], 0.0005)); // 0.199
            assert!(close(dl.inertia[1], th.inertia[1], 0.0005)); // 0.199
            assert!(close(dl.inertia[2], th.inertia[2], 0.00005)); // 0.0409
        }
        for (dl, th) in [
            (&d.stance_shank, &t.stance_shank),
            (&d.swing_shank, &t.swing_shank),
        ] {
            assert!(close(dl.mass, th.mass, 0.005), "shank mass {}", dl.mass); // 3.16
                                                                               // Thesis L1 = 0.4344 against de Leva's 434.0 mm: its own inertias need 0.434.
            assert!(close(dl.length, th.length, 0.0005));
            assert!(close(dl.com_fraction, th.com_fraction, 1e-12)); // 0.5541 / 0.4459
                                                                     // The thesis put the sagittal radius (0.255) about y and the transverse (0.249)
                                                                     // about x; de Leva's sagittal axis is antero-posterior (x). Compare swapped.
            assert!(close(dl.inertia[0], th.inertia[1], 0.00005)); // 0.0387
            assert!(close(dl.inertia[1], th.inertia[0], 0.00005)); // 0.0369
            assert!(close(dl.inertia[2], th.inertia[2], 0.00005)); // 0.0063
        }
        assert!(close(d.torso.length, t.torso.length, 0.00005)); // 0.5319
                                                                 // Thesis a6/L6 = 0.5534, de Leva's trunk 1 - 0.4486 = 0.5514 (1 mm at L6).
        assert!(close(d.torso.com_fraction, t.torso.com_fraction, 0.0021));
        assert!(close(d.pelvis.mass, t.pelvis.mass, 1e-12));
        assert!(close(d.pelvis.length, t.pelvis.length, 1e-12));
        assert!(close(d.pelvis.com_fraction, 0.5, 0.0));
        // The model weighs what the subject weighs (torso = remainder).
        assert!(close(d.total_mass(), 73.0, 1e-9));
    }

    /// The thesis's BW (71.953 kg) is not the mass its segments were scaled with: de Leva's
    /// fractions at 71.953 kg miss its thigh and shank masses by far more than its rounding
    /// (0.005 kg), while 73.0 kg (above) hits them.
    #[test]
    fn thesis_bw_is_not_the_de_leva_scaling_mass() {
        let d = SkeletonParameters::de_leva(71.953, 1.741, Sex::Male).unwrap();
        let t = SkeletonParameters::thesis();
        // Thigh 10.19 vs 10.34 kg, shank 3.12 vs 3.16 kg.
        assert!((d.stance_thigh.mass - t.stance_thigh.mass).abs() > 0.1);
        assert!((d.stance_shank.mass - t.stance_shank.mass).abs() > 0.04);
        // BW is the sum of the thesis's six masses: 2 (3.16 + 10.34) + 5 + 39.953.
        assert!((t.total_mass() - 71.953).abs() < 1e-9);
    }

    #[test]
    fn de_leva_scales_lengths_with_height_and_masses_with_body_mass() {
        for sex in [Sex::Male, Sex::Female] {
            let (m0, h0) = SkeletonParameters::de_leva_mean_subject(sex);
            let a = SkeletonParameters::de_leva(m0, h0, sex).unwrap();
            let b = SkeletonParameters::de_leva(1.5 * m0, 0.9 * h0, sex).unwrap();
            assert!(close(b.total_mass(), 1.5 * m0, 1e-9));
            for s in Segment::ALL {
                let (pa, pb) = (a.segment(s), b.segment(s));
                assert!(close(pb.length, 0.9 * pa.length, 1e-12));
                assert!(close(pb.mass, 1.5 * pa.mass, 1e-9));
                assert!(close(pb.com_fraction, pa.com_fraction, 1e-15));
                for k in 0..3 {
                    // I = m (r L)^2 scales as mass * length^2.
                    let expect = 1.5 * 0.81 * pa.inertia[k];
                    assert!(close(pb.inertia[k], expect, 1e-12 * expect.max(1.0)));
                }
            }
        }
    }

    #[test]
    fn de_leva_female_uses_the_female_table() {
        let f = SkeletonParameters::de_leva(61.99, 1.735, Sex::Female).unwrap();
        // Female thigh 14.78 % of body mass, COM 36.12 % from the hip; shank (KJC-LMAL) 4.81 %.
        assert!(close(f.swing_thigh.mass, 0.1478 * 61.99, 1e-12));
        assert!(close(f.swing_thigh.com_fraction, 0.3612, 1e-12));
        assert!(close(f.swing_shank.mass, 0.0481 * 61.99, 1e-12));
        assert!(close(f.swing_shank.com_fraction, 0.4416, 1e-12));
        assert!(close(f.swing_thigh.length, 0.3685, 1e-12));
    }

    #[test]
    fn rejects_non_physical_parameters() {
        let good = SkeletonParameters::thesis();
        let mut p = good;
        p.stance_thigh.mass = -1.0;
        assert!(matches!(
            p.validate(),
            Err(SkeletonError::NegativeMass {
                segment: "stance_thigh",
                ..
            })
        ));
        let mut p = good;
        p.swing_shank.length = -0.4;
        assert!(matches!(
            p.validate(),
            Err(SkeletonError::NonPositiveLength {
                segment: "swing_shank",
                ..
            })
        ));
        let mut p = good;
        p.torso.inertia = [0.1, 0.1, 0.3]; // izz > ixx + iyy
        assert!(matches!(
            p.validate(),
            Err(SkeletonError::TriangleInequality {
                segment: "torso",
                ..
            })
        ));
        let mut p = good;
        p.pelvis.inertia = [0.0, -0.01, 0.0];
        assert!(matches!(
            p.validate(),
            Err(SkeletonError::NegativeInertia { axis: "y", .. })
        ));
        let mut p = good;
        p.torso.com_fraction = f64::NAN;
        assert!(matches!(p.validate(), Err(SkeletonError::NonFinite { .. })));
        let mut p = good;
        p.stance_shank.com_fraction = 1.2;
        assert!(matches!(
            p.validate(),
            Err(SkeletonError::ComOutsideSegment { .. })
        ));
        let mut p = good;
        p.swing_thigh.mass = 0.0;
        assert!(matches!(
            p.validate(),
            Err(SkeletonError::InertiaWithoutMass { .. })
        ));
        assert!(SkeletonParameters::de_leva(-70.0, 1.7, Sex::Male).is_err());
        assert!(SkeletonParameters::de_leva(70.0, 0.0, Sex::Male).is_err());
        assert!(SkeletonParameters::de_leva(70.0, f64::INFINITY, Sex::Female).is_err());
        assert!(good.with_pelvis_inertia([0.01, 0.01, 0.03]).is_err());
        assert!(good.with_pelvis_inertia([0.01, 0.01, 0.01]).is_ok());
    }

    #[test]
    fn urdf_numbers_round_to_the_exact_products() {
        assert_eq!(num(0.5541 * 0.4344), "0.24070104");
        assert_eq!(num(-(0.4459 * 0.4344)), "-0.19369896");
        assert_eq!(num(0.0), "0");
        assert_eq!(num(5.0), "5");
        let tiny = 3.25e-15;
        assert_eq!(num(tiny).parse::<f64>().unwrap(), tiny);
    }
}
