//! Closed-form checks against the thesis: the planar double pendulum (eqs. 1.3–1.4) and the
//! single rigid link on a ball-and-socket joint of section 2.1 (Cardan angles φ, ψ, θ about
//! y, x, z; angular velocity eq. 2.24; generalised moments eqs. 2.38–2.40).

mod common;

use common::{rel_err, Dual, Rng};
use gait_dyn::algorithms::*;
use gait_dyn::model::Model;
use gait_dyn::model::STANDARD_GRAVITY;
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;

const G: f64 = STANDARD_GRAVITY;
// Swing-leg double pendulum (thigh, shank) with the thesis's thigh/shank values.
const M1: f64 = 10.34;
const M2: f64 = 3.16;
const L1: f64 = 0.4222;
const A: f64 = 0.4095 * 0.4222;
const B: f64 = 0.4459 * 0.4344;
const I1: f64 = 0.199;
const I2: f64 = 0.0387;

fn double_pendulum() -> Model {
    let xml = format!(
        r#"<robot name="double_pendulum"><link name="pelvis"/>
        <joint name="hip" type="continuous"><parent link="pelvis"/><child link="thigh"/><axis xyz="0 1 0"/></joint>
        <link name="thigh"><inertial><origin xyz="0 0 {}"/><mass value="{M1}"/><inertia ixx="0.2" ixy="0" ixz="0" iyy="{I1}" iyz="0" izz="0.05"/></inertial></link>
        <joint name="knee" type="continuous"><parent link="thigh"/><child link="shank"/><origin xyz="0 0 {}"/><axis xyz="0 1 0"/></joint>
        <link name="shank"><inertial><origin xyz="0 0 {}"/><mass value="{M2}"/><inertia ixx="0.04" ixy="0" ixz="0" iyy="{I2}" iyz="0" izz="0.01"/></inertial></link>
        </robot>"#,
        -A, -L1, -B
    );
    Model::from_urdf_str(&xml).unwrap()
}

/// Eqs. 1.3 and 1.4 in absolute angles θ1 (thigh) and θ2 (shank) from the vertical: returns
/// (M1 − M2, M2), the left-hand sides.
fn thesis_double_pendulum(th: [f64; 2], thd: [f64; 2], thdd: [f64; 2]) -> [f64; 2] {
    let (c, s) = ((th[0] - th[1]).cos(), (th[0] - th[1]).sin());
    let e13 = (I1 + M1 * A * A + M2 * L1 * L1) * thdd[0]
        + M2 * B * L1 * c * thdd[1]
        + M2 * B * L1 * s * thd[1] * thd[1]
        + (M2 * L1 + M1 * A) * G * th[0].sin();
    let e14 = M2 * B * L1 * c * thdd[0] + (I2 + M2 * B * B) * thdd[1]
        - M2 * B * L1 * s * thd[0] * thd[0]
        + M2 * G * B * th[1].sin();
    [e13, e14]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Both joint torques of the double pendulum equal eqs. 1.3–1.4 (hip = M1, knee = M2)
    /// at any state, to 1e-11 relative.
    #[test]
    fn double_pendulum_matches_eqs_1_3_and_1_4(
        q1 in -3.0f64..3.0, q2 in -3.0f64..3.0,
        v1 in -10.0f64..10.0, v2 in -10.0f64..10.0,
        a1 in -50.0f64..50.0, a2 in -50.0f64..50.0,
    ) {
        let model = double_pendulum();
        let mut data = model.data();
        let tau = rnea(&model, &mut data, &[q1, q2], &[v1, v2], &[a1, a2]).unwrap();
        // Relative knee angle: θ2 = q1 + q2.
        let lhs = thesis_double_pendulum([q1, q1 + q2], [v1, v1 + v2], [a1, a1 + a2]);
        let expect = [lhs[0] + lhs[1], lhs[1]];
        prop_assert!(rel_err(tau, &expect) < 1e-11, "{:?} vs {:?}", tau, expect);
    }
}

// Ball-and-socket link of §2.1: COM at distance a along the body z axis.
const MB: f64 = 4.0;
const AB: f64 = 0.3;
const IX: f64 = 0.05;
const IY: f64 = 0.06;
const IZ: f64 = 0.02;

fn ball_link() -> Model {
    let xml = format!(
        r#"<robot name="ball_link"><link name="ground"/>
        <joint name="phi" type="continuous"><parent link="ground"/><child link="l_phi"/><axis xyz="0 1 0"/></joint>
        <link name="l_phi"/>
        <joint name="psi" type="continuous"><parent link="l_phi"/><child link="l_psi"/><axis xyz="1 0 0"/></joint>
        <link name="l_psi"/>
        <joint name="theta" type="continuous"><parent link="l_psi"/><child link="link"/><axis xyz="0 0 1"/></joint>
        <link name="link"><inertial><origin xyz="0 0 {AB}"/><mass value="{MB}"/><inertia ixx="{IX}" ixy="0" ixz="0" iyy="{IY}" iyz="0" izz="{IZ}"/></inertial></link>
        </robot>"#
    );
    Model::from_urdf_str(&xml).unwrap()
}

/// Eq. 2.24's Ω = B(q)·q̇ and eq. 2.30's v_G = a·A(q)·q̇, columns ordered (φ, ψ, θ).
fn ball_maps(q: [Dual; 3]) -> ([[Dual; 3]; 3], [[Dual; 3]; 3]) {
    let (sf, cf) = (q[0].sin(), q[0].cos());
    let (sp, cp) = (q[1].sin(), q[1].cos());
    let (st, ct) = (q[2].sin(), q[2].cos());
    let z = Dual::c(0.0);
    let one = Dual::c(1.0);
    let b = [[cp * st, ct, z], [cp * ct, -st, z], [-sp, z, one]];
    let a = [
        [cf * cp, -(sf * sp), z],
        [z, -cp, z],
        [-(cp * sf), -(cf * sp), z],
    ];
    (b, a)
}

/// M(q) = m a² AᵀA + Bᵀ I_G B from eqs. 2.27, 2.24, 2.30, 2.31.
fn ball_mass_matrix(q: [Dual; 3]) -> [[Dual; 3]; 3] {
    let (b, a) = ball_maps(q);
    let ig = [IX, IY, IZ];
    let mut m = [[Dual::c(0.0); 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let mut s = Dual::c(0.0);
            for k in 0..3 {
                s = s + a[k][i] * a[k][j] * (MB * AB * AB) + b[k][i] * b[k][j] * ig[k];
            }
            m[i][j] = s;
        }
    }
    m
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// The engine's body angular velocity equals eq. 2.24; its inverse dynamics equals
    /// Lagrange's equations (2.25) of eqs. 2.26–2.31, derived exactly with dual numbers;
    /// a body couple gives the generalised moments of eqs. 2.38–2.40. Tolerance 1e-11 relative.
    #[test]
    fn ball_and_socket_link_matches_section_2_1(tape in common::tape()) {
        let mut rng = Rng::from_tape(tape);
        let q = rng.vec(3, -1.4, 1.4);
        let v = rng.vec(3, -5.0, 5.0);
        let a = rng.vec(3, -20.0, 20.0);
        let model = ball_link();
        let mut data = model.data();
        let tau = rnea(&model, &mut data, &q, &v, &a).unwrap().to_vec();
        // Eq. 2.24 (body components).
        let (phi, psi, th) = (q[0], q[1], q[2]);
        let (dphi, dpsi, dth) = (v[0], v[1], v[2]);
        let omega = [
            dpsi * th.cos() + dphi * psi.cos() * th.sin(),
            dphi * psi.cos() * th.cos() - dpsi * th.sin(),
            dth - dphi * psi.sin(),
        ];
        let w = data.body_velocities()[2].ang;
        prop_assert!(rel_err(w.as_slice(), &omega) < 1e-12);
        // Lagrange: M q̈ + Ṁ q̇ − ½ ∂/∂q (q̇ᵀ M q̇) + ∂V/∂q, V = m g a cosφ cosψ (eq. 2.28–2.29).
        let qc = [Dual::c(q[0]), Dual::c(q[1]), Dual::c(q[2])];
        let m0 = ball_mass_matrix(qc);
        let mut dm = [[[0.0; 3]; 3]; 3];
        for k in 0..3 {
            let mut qd = qc;
            qd[k] = Dual::var(q[k]);
            let mk = ball_mass_matrix(qd);
            for i in 0..3 {
                for j in 0..3 {
                    dm[k][i][j] = mk[i][j].d;
                }
            }
        }
        let dv = [
            -MB * G * AB * phi.sin() * psi.cos(),
            -MB * G * AB * phi.cos() * psi.sin(),
            0.0,
        ];
        let mut expect = [0.0; 3];
        for i in 0..3 {
            let mut s = dv[i];
            for j in 0..3 {
                s += m0[i][j].v * a[j];
                for k in 0..3 {
                    s += dm[k][i][j] * v[k] * v[j] - 0.5 * dm[i][j][k] * v[j] * v[k];
                }
            }
            expect[i] = s;
        }
        prop_assert!(rel_err(tau.as_slice(), &expect) < 1e-11, "{:?} vs {:?}", tau.as_slice(), expect);
        // Eqs. 2.38–2.40: a couple with body components (Mx, My, Mz); Q1 ↔ ψ, Q2 ↔ φ, Q3 ↔ θ.
        let couple_body = Vector3::new(rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0));
        let model0 = model.with_gravity(Vector3::zeros()).unwrap();
        let mut data0 = model0.data();
        let frame = model0.frame_id("link").unwrap();
        forward_kinematics(&model0, &mut data0, &q).unwrap();
        let r: Matrix3<f64> = data0.frame_rotation(frame).unwrap();
        let ext = ExternalForce::new(frame, Vector3::zeros(), Vector3::zeros()).with_couple(r * couple_body);
        let zero = [0.0; 3];
        let t = rnea_ext(&model0, &mut data0, &q, &zero, &zero, &[ext]).unwrap();
        let (mx, my, mz) = (couple_body.x, couple_body.y, couple_body.z);
        let q1 = mx * th.cos() - my * th.sin();
        let q2 = mx * psi.cos() * th.sin() + my * psi.cos() * th.cos() - mz * psi.sin();
        let q3 = mz;
        // The joints must supply −Q to hold the link still against the couple.
        prop_assert!(rel_err(&[-t[1], -t[0], -t[2]], &[q1, q2, q3]) < 1e-12);
    }
}
