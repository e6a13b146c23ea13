//! The closed-form segment and capsule distances (`spatial::distance`) against parry3d's
//! queries (the library this crate used before, kept here as an independent reference) and
//! against the definition (no pair of points on the two segments is closer).

use gait_dyn::spatial::distance::{capsule_distance, segment_closest_points, segment_distance};
use nalgebra::Vector3;
use parry3d_f64::na::{Isometry3, Point3};
use parry3d_f64::query::distance;
use parry3d_f64::shape::{Capsule, Segment};
use proptest::prelude::*;

fn point() -> impl Strategy<Value = Vector3<f64>> {
    prop::array::uniform3(-1.0..1.0f64).prop_map(Vector3::from)
}

/// Segments in general position, plus the special cases drawn on purpose: parallel segments
/// (the second a scaled, shifted copy of the first) and points (zero length).
fn segment_pair() -> impl Strategy<Value = [Vector3<f64>; 4]> {
    prop_oneof![
        (point(), point(), point(), point()).prop_map(|(a, b, c, d)| [a, b, c, d]),
        (point(), point(), point(), -2.0..2.0f64).prop_map(|(a, b, c, k)| [
            a,
            b,
            c,
            c + (b - a) * k
        ]),
        (point(), point(), point()).prop_map(|(a, b, c)| [a, b, c, c]),
        (point(), point(), point()).prop_map(|(a, c, d)| [a, a, c, d]),
    ]
}

fn p3(v: &Vector3<f64>) -> Point3<f64> {
    Point3::new(v.x, v.y, v.z)
}

fn parry_capsules(s: &[Vector3<f64>; 4], r: f64, q: f64) -> f64 {
    let id = Isometry3::identity();
    let a = Capsule::new(p3(&s[0]), p3(&s[1]), r);
    let b = Capsule::new(p3(&s[2]), p3(&s[3]), q);
    distance(&id, &a, &id, &b).expect("capsule pairs are supported")
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// Same segment distance as parry's closed-form segment–segment query (1e-12 m on
    /// segments of about 1 m).
    #[test]
    fn segments_agree_with_parry(s in segment_pair()) {
        let id = Isometry3::identity();
        let reference = distance(
            &id,
            &Segment::new(p3(&s[0]), p3(&s[1])),
            &id,
            &Segment::new(p3(&s[2]), p3(&s[3])),
        )
        .expect("segment pairs are supported");
        let d = segment_distance(&s[0], &s[1], &s[2], &s[3]);
        prop_assert!((d - reference).abs() < 1e-12, "{d} vs parry {reference}");
    }

    /// The capsule distance is the segment distance less both radii, floored at 0: against
    /// parry's closed-form segment query to 1e-12 m. Against parry's own capsule query, which
    /// the leg-clearance metric used before, to 1e-4 m only: that query is iterative (GJK) and
    /// the less accurate of the two (up to 1.03e-5 m off in the cases drawn here, 50 000 at a
    /// time; one is `capsule_to_ball_exact` below), so clearances move by about that much.
    #[test]
    fn capsules_agree_with_parry(s in segment_pair(), r in 0.0..0.3f64, q in 0.0..0.3f64) {
        let id = Isometry3::identity();
        let axis = distance(
            &id,
            &Segment::new(p3(&s[0]), p3(&s[1])),
            &id,
            &Segment::new(p3(&s[2]), p3(&s[3])),
        )
        .expect("segment pairs are supported");
        let d = capsule_distance(&s[0], &s[1], r, &s[2], &s[3], q);
        prop_assert!((d - (axis - r - q).max(0.0)).abs() < 1e-12);
        let reference = parry_capsules(&s, r, q);
        prop_assert!((d - reference).abs() < 1e-4, "{d} vs parry capsules {reference}");
    }

    /// The closest points lie on the segments at the parameters returned, their distance is the
    /// distance, and no sampled pair of points is closer.
    #[test]
    fn closest_points_are_closest(s in segment_pair()) {
        let (p, q, u, w) = segment_closest_points(&s[0], &s[1], &s[2], &s[3]);
        prop_assert!((0.0..=1.0).contains(&u) && (0.0..=1.0).contains(&w));
        prop_assert!((p - (s[0] + (s[1] - s[0]) * u)).norm() < 1e-15);
        prop_assert!((q - (s[2] + (s[3] - s[2]) * w)).norm() < 1e-15);
        let d = (p - q).norm();
        prop_assert_eq!(d, segment_distance(&s[0], &s[1], &s[2], &s[3]));
        for i in 0..=20 {
            for j in 0..=20 {
                let a = s[0] + (s[1] - s[0]) * (f64::from(i) / 20.0);
                let b = s[2] + (s[3] - s[2]) * (f64::from(j) / 20.0);
                prop_assert!((a - b).norm() >= d - 1e-12);
            }
        }
    }
}

/// A capsule and a ball where parry's capsule query is 5.1e-6 m off (0.43979104 m): the exact
/// distance, from the segment's end (the closest point), computed in rational arithmetic from
/// these very doubles and rounded once, is 0.4397859923100192 m.
#[test]
fn capsule_to_ball_exact() {
    let a = Vector3::new(0.0, -0.9790082777516701, -0.5209178712806489);
    let b = Vector3::new(0.742219395577244, -0.8251910177657771, -0.6539213155722242);
    let c = Vector3::new(0.6277165859644943, 0.0, -0.3827796093446055);
    let d = capsule_distance(&a, &b, 0.26302131363536235, &c, &c, 0.1733028093178523);
    assert!((d - 0.4397859923100192).abs() < 1e-15, "{d}");
}
