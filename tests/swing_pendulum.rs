//! Chapter 1's swing-leg double pendulum (`gait::swing`): the engine's ABA and RNEA on the
//! two-link URDF against the thesis's closed-form Lagrangian equations 1.3 and 1.4 written out,
//! and inverse ∘ forward = identity on the thesis's motion (the fitted swing of the stride).

use gait_dyn::gait::swing::{PendulumParameters, SwingPendulum, SwingPhase};
use gait_dyn::model::STANDARD_GRAVITY;
use proptest::prelude::*;

/// Eqs. 1.3–1.4 as `M(θ) θ̈ = rhs`: returns (mass matrix, rhs) for torques (M₁, M₂).
fn closed_form(
    p: &PendulumParameters,
    th: [f64; 2],
    thd: [f64; 2],
    m: [f64; 2],
) -> ([[f64; 2]; 2], [f64; 2]) {
    let g = STANDARD_GRAVITY;
    let c = (th[0] - th[1]).cos();
    let s = (th[0] - th[1]).sin();
    let k = p.m2 * p.b * p.l1;
    let mass = [
        [p.i1 + p.m1 * p.a * p.a + p.m2 * p.l1 * p.l1, k * c],
        [k * c, p.i2 + p.m2 * p.b * p.b],
    ];
    let rhs = [
        m[0] - m[1] - k * s * thd[1] * thd[1] - (p.m2 * p.l1 + p.m1 * p.a) * g * th[0].sin(),
        m[1] + k * s * thd[0] * thd[0] - p.m2 * g * p.b * th[1].sin(),
    ];
    (mass, rhs)
}

fn closed_form_accelerations(
    p: &PendulumParameters,
    th: [f64; 2],
    thd: [f64; 2],
    m: [f64; 2],
) -> [f64; 2] {
    let (a, r) = closed_form(p, th, thd, m);
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    [
        (a[1][1] * r[0] - a[0][1] * r[1]) / det,
        (a[0][0] * r[1] - a[1][0] * r[0]) / det,
    ]
}

fn closed_form_torques(
    p: &PendulumParameters,
    th: [f64; 2],
    thd: [f64; 2],
    thdd: [f64; 2],
) -> [f64; 2] {
    // rhs(M) = M-part + rest, and mass·θ̈ = rhs: solve for (M₁ − M₂, M₂).
    let (a, r0) = closed_form(p, th, thd, [0.0, 0.0]);
    let lhs = [
        a[0][0] * thdd[0] + a[0][1] * thdd[1] - r0[0],
        a[1][0] * thdd[0] + a[1][1] * thdd[1] - r0[1],
    ];
    let m2 = lhs[1];
    [lhs[0] + m2, m2]
}

fn params() -> impl Strategy<Value = PendulumParameters> {
    (
        1.0..20.0f64,
        0.5..8.0f64,
        0.2..0.6f64,
        0.2..0.6f64,
        0.05..0.95f64,
        0.05..0.95f64,
        0.01..0.5f64,
        0.005..0.1f64,
    )
        .prop_map(|(m1, m2, l1, l2, fa, fb, i1, i2)| PendulumParameters {
            m1,
            m2,
            l1,
            l2,
            a: fa * l1,
            b: fb * l2,
            i1,
            i2,
        })
}

fn close(x: f64, y: f64, scale: f64) -> bool {
    (x - y).abs() <= 1e-10 * scale.max(1.0)
}

proptest! {
    #[test]
    fn aba_matches_equations_1_3_and_1_4(
        p in params(),
        th in prop::array::uniform2(-2.0..2.0f64),
        thd in prop::array::uniform2(-10.0..10.0f64),
        m in prop::array::uniform2(-80.0..80.0f64),
    ) {
        let pend = SwingPendulum::new(p).unwrap();
        let mut data = pend.model().data();
        let ours = pend.accelerations(&mut data, th, thd, m).unwrap();
        let want = closed_form_accelerations(&p, th, thd, m);
        let scale = want[0].abs().max(want[1].abs());
        prop_assert!(close(ours[0], want[0], scale) && close(ours[1], want[1], scale),
            "ABA {ours:?} vs eqs. 1.3-1.4 {want:?}");
    }

    #[test]
    fn rnea_matches_equations_1_3_and_1_4(
        p in params(),
        th in prop::array::uniform2(-2.0..2.0f64),
        thd in prop::array::uniform2(-10.0..10.0f64),
        thdd in prop::array::uniform2(-100.0..100.0f64),
    ) {
        let pend = SwingPendulum::new(p).unwrap();
        let mut data = pend.model().data();
        let ours = pend.torques(&mut data, th, thd, thdd).unwrap();
        let want = closed_form_torques(&p, th, thd, thdd);
        let scale = want[0].abs().max(want[1].abs());
        prop_assert!(close(ours[0], want[0], scale) && close(ours[1], want[1], scale),
            "RNEA {ours:?} vs eqs. 1.3-1.4 {want:?}");
    }

    #[test]
    fn ankle_is_at_the_end_of_both_segments(
        p in params(),
        th in prop::array::uniform2(-3.0..3.0f64),
    ) {
        let pend = SwingPendulum::new(p).unwrap();
        let mut data = pend.model().data();
        let x = pend.ankle_position(&mut data, th).unwrap();
        let want = [
            p.l1 * th[0].sin() + p.l2 * th[1].sin(),
            -p.l1 * th[0].cos() - p.l2 * th[1].cos(),
        ];
        prop_assert!((x[0] - want[0]).abs() < 1e-12 && (x[1] - want[1]).abs() < 1e-12);
    }
}

/// Inverse dynamics of the fitted swing (fig. 1.15's torques), fed back to forward dynamics
/// from the fitted initial state, gives back the fitted motion (fig. 1.13's inputs): inverse ∘
/// forward = identity on the thesis's motion, to the integration tolerance.
#[test]
fn forward_of_inverse_torques_reproduces_the_swing_motion() {
    let pend = SwingPendulum::thesis().unwrap();
    let swing = SwingPhase::subject01().unwrap();
    let mut data = pend.model().data();
    let torque = |t: f64| {
        let (th, thd, thdd) = swing.motion(t);
        let mut d = pend.model().data();
        pend.torques(&mut d, th, thd, thdd).unwrap()
    };
    let (th0, thd0, _) = swing.motion(0.0);
    let run = pend
        .simulate(&torque, th0, thd0, swing.duration_s, 0.002, (1e-10, 1e-12))
        .unwrap();
    assert!((run.last().unwrap().t - swing.duration_s).abs() < 1e-12);
    let mut worst = 0.0f64;
    for s in &run {
        let (th, _, thdd) = swing.motion(s.t);
        for (got, want) in s.theta.iter().zip(th) {
            worst = worst.max((got - want).abs());
        }
        // And pointwise: the accelerations ABA gives under the ID torques are the motion's.
        let a = pend
            .accelerations(&mut data, th, swing.motion(s.t).1, torque(s.t))
            .unwrap();
        for j in 0..2 {
            assert!((a[j] - thdd[j]).abs() <= 1e-9 * thdd[j].abs().max(1.0));
        }
    }
    assert!(
        worst < 1e-6,
        "forward of the ID torques drifts {worst:e} rad from the motion"
    );
}

/// The measured torques, applied open loop (fig. 1.13), do not reproduce the measured motion:
/// the thesis's point, and a check that the test above could fail.
#[test]
fn measured_torques_do_not_reproduce_the_motion() {
    let pend = SwingPendulum::thesis().unwrap();
    let swing = SwingPhase::subject01().unwrap();
    let (th0, thd0, _) = swing.motion(0.0);
    let run = pend
        .simulate(
            &|t| swing.torque(t),
            th0,
            thd0,
            swing.duration_s,
            0.002,
            (1e-9, 1e-11),
        )
        .unwrap();
    let end = run.last().unwrap();
    let (th, _, _) = swing.motion(end.t);
    assert!(
        (end.theta[1] - th[1]).abs() > 0.1,
        "{:?} vs {:?}",
        end.theta,
        th
    );
}

#[test]
fn non_physical_parameters_are_refused() {
    let mut p = PendulumParameters::thesis();
    p.a = 2.0 * p.l1;
    assert!(SwingPendulum::new(p).is_err());
    let mut p = PendulumParameters::thesis();
    p.m2 = f64::NAN;
    assert!(SwingPendulum::new(p).is_err());
}
