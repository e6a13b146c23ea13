//! Exact distances between segments and capsules, in closed form.
//!
//! A capsule (the swept volume of a sphere of radius r along a segment) is the set of points
//! within r of its segment, so the distance between two capsules is the distance between their
//! segments less both radii, and 0 when they overlap. The segment–segment distance minimises
//! `|P(s) − Q(t)|²` over `(s, t) ∈ [0, 1]²`, a convex quadratic: its unconstrained minimum,
//! clamped to the square edge by edge, is the exact answer (Ericson, *Real-Time Collision
//! Detection*, 2005, §5.1.9), with no iteration and no tolerance.

use nalgebra::Vector3;

/// Closest points `(P(s), Q(t))` between the segments `p0→p1` and `q0→q1`, with their
/// parameters `s, t ∈ [0, 1]`.
///
/// Degenerate segments (a point) and parallel segments are handled: for parallel segments the
/// pair is one of the closest pairs (the distance is unique, the pair need not be).
pub fn segment_closest_points(
    p0: &Vector3<f64>,
    p1: &Vector3<f64>,
    q0: &Vector3<f64>,
    q1: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>, f64, f64) {
    let d1 = p1 - p0;
    let d2 = q1 - q0;
    let r = p0 - q0;
    let a = d1.norm_squared();
    let e = d2.norm_squared();
    let f = d2.dot(&r);
    // A zero-length segment is a point: only the other parameter is free. The thresholds are
    // relative to the segments' own scale, so that units do not matter.
    let scale = a.max(e).max(r.norm_squared());
    let tiny = f64::EPSILON * f64::EPSILON * scale;
    let (s, t) = if a <= tiny && e <= tiny {
        (0.0, 0.0)
    } else if a <= tiny {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = d1.dot(&r);
        if e <= tiny {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else {
            let b = d1.dot(&d2);
            // a·e − b² = |d1 × d2|² ≥ 0; zero when the segments are parallel, and then any s
            // works: take s = 0 and let the clamping below find t (and correct s).
            let denom = a * e - b * b;
            let mut s = if denom > f64::EPSILON * a * e {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            // The best t for this s, then, if t left [0, 1], the best s for the clamped t.
            let mut t = (b * s + f) / e;
            if t < 0.0 {
                t = 0.0;
                s = (-c / a).clamp(0.0, 1.0);
            } else if t > 1.0 {
                t = 1.0;
                s = ((b - c) / a).clamp(0.0, 1.0);
            }
            (s, t)
        }
    };
    (p0 + d1 * s, q0 + d2 * t, s, t)
}

/// Distance between the segments `p0→p1` and `q0→q1` (0 when they cross).
pub fn segment_distance(
    p0: &Vector3<f64>,
    p1: &Vector3<f64>,
    q0: &Vector3<f64>,
    q1: &Vector3<f64>,
) -> f64 {
    let (p, q, _, _) = segment_closest_points(p0, p1, q0, q1);
    (p - q).norm()
}

/// Distance between the capsule of radius `rp` about `p0→p1` and the capsule of radius `rq`
/// about `q0→q1`: the segments' distance less both radii, and 0 when the capsules overlap.
pub fn capsule_distance(
    p0: &Vector3<f64>,
    p1: &Vector3<f64>,
    rp: f64,
    q0: &Vector3<f64>,
    q1: &Vector3<f64>,
    rq: f64,
) -> f64 {
    (segment_distance(p0, p1, q0, q1) - rp - rq).max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64, z: f64) -> Vector3<f64> {
        Vector3::new(x, y, z)
    }

    #[test]
    fn crossing_skew_and_parallel_segments() {
        // Two perpendicular segments crossing at the origin, then lifted 2 apart along z.
        let (a0, a1) = (v(-1.0, 0.0, 0.0), v(1.0, 0.0, 0.0));
        assert_eq!(
            segment_distance(&a0, &a1, &v(0.0, -1.0, 0.0), &v(0.0, 1.0, 0.0)),
            0.0
        );
        let d = segment_distance(&a0, &a1, &v(0.0, -1.0, 2.0), &v(0.0, 1.0, 2.0));
        assert!((d - 2.0).abs() < 1e-15);
        // Parallel and overlapping in x: the line distance; disjoint in x: endpoint to endpoint.
        let d = segment_distance(&a0, &a1, &v(0.5, 3.0, 0.0), &v(2.5, 3.0, 0.0));
        assert!((d - 3.0).abs() < 1e-15);
        let d = segment_distance(&a0, &a1, &v(4.0, 4.0, 0.0), &v(6.0, 4.0, 0.0));
        assert!((d - 5.0).abs() < 1e-15);
        // Anti-parallel, disjoint: the nearest endpoints are a1 and the second segment's end.
        let d = segment_distance(&a0, &a1, &v(6.0, 4.0, 0.0), &v(4.0, 4.0, 0.0));
        assert!((d - 5.0).abs() < 1e-15);
    }

    #[test]
    fn points_and_capsules() {
        let p = v(0.0, 0.0, 3.0);
        let (a0, a1) = (v(-1.0, 0.0, 0.0), v(1.0, 0.0, 0.0));
        assert!((segment_distance(&p, &p, &a0, &a1) - 3.0).abs() < 1e-15);
        assert!((segment_distance(&a0, &a1, &p, &p) - 3.0).abs() < 1e-15);
        assert!((segment_distance(&p, &p, &a0, &a0) - 10f64.sqrt()).abs() < 1e-15);
        assert!((capsule_distance(&p, &p, 0.5, &a0, &a1, 1.0) - 1.5).abs() < 1e-15);
        assert_eq!(capsule_distance(&p, &p, 2.0, &a0, &a1, 1.0), 0.0);
    }
}
