//! Algorithm identities on random trees and states (proptest):
//! ABA(q, v, RNEA(q, v, a)) = a; RNEA = M·a + nle; M symmetric positive definite;
//! external force = Jᵀ·F; power balance d/dt(T + V) = vᵀτ along an integrated trajectory.

mod common;

use common::{chain_urdf, random_tree_urdf, rel_err, Rng};
use gait_dyn::algorithms::*;
use gait_dyn::model::Model;
use nalgebra::{DMatrix, DVector, Vector3};
use proptest::prelude::*;

/// A random tree (1 to 9 bodies) from `rng`, and `rng` to draw its states from.
fn random_model(mut rng: Rng) -> (Model, Rng) {
    let n = 1 + rng.below(9);
    let xml = random_tree_urdf(&mut rng, n);
    (
        Model::from_urdf_str(&xml).expect("generated URDF is valid"),
        rng,
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// ABA inverts RNEA (tolerance 1e-9 relative: both are O(n) recursions in f64).
    #[test]
    fn aba_inverts_rnea(tape in common::tape()) {
        let (model, mut rng) = random_model(Rng::from_tape(tape));
        let n = model.nv();
        let mut data = model.data();
        let q = rng.vec(n, -3.0, 3.0);
        let v = rng.vec(n, -3.0, 3.0);
        let a = rng.vec(n, -5.0, 5.0);
        let tau = DVector::from_column_slice(rnea(&model, &mut data, &q, &v, &a).unwrap());
        let a2 = aba(&model, &mut data, &q, &v, tau.as_slice()).unwrap();
        prop_assert!(rel_err(a2, &a) < 1e-9, "a {:?} vs {:?}", a2, a);
    }

    /// RNEA(q, v, a) = M(q)·a + nle(q, v), M symmetric positive definite.
    #[test]
    fn rnea_is_mass_matrix_plus_bias(tape in common::tape()) {
        let (model, mut rng) = random_model(Rng::from_tape(tape));
        let n = model.nv();
        let mut data = model.data();
        let q = rng.vec(n, -3.0, 3.0);
        let v = rng.vec(n, -3.0, 3.0);
        let a = rng.vec(n, -5.0, 5.0);
        let tau = DVector::from_column_slice(rnea(&model, &mut data, &q, &v, &a).unwrap());
        let nle = DVector::from_column_slice(nonlinear_effects(&model, &mut data, &q, &v).unwrap());
        let m = crba(&model, &mut data, &q).unwrap().into_owned();
        let expect = &m * DVector::from_column_slice(&a) + nle;
        prop_assert!(rel_err(tau.as_slice(), expect.as_slice()) < 1e-10);
        prop_assert!(rel_err(m.as_slice(), m.transpose().as_slice()) == 0.0);
        let eig = m.clone().symmetric_eigen().eigenvalues;
        prop_assert!(eig.min() > 0.0, "M not positive definite: {eig}");
        // Mass matrix columns are RNEA on unit accelerations without velocity and gravity.
        let model0 = model.with_gravity(Vector3::zeros()).unwrap();
        let mut data0 = model0.data();
        let zero = vec![0.0; n];
        for k in 0..n {
            let mut e = vec![0.0; n];
            e[k] = 1.0;
            let col = rnea(&model0, &mut data0, &q, &zero, &e).unwrap();
            prop_assert!(rel_err(col, m.column(k).as_slice()) < 1e-12);
        }
    }

    /// A world force F at a point on a frame acts on the joints as Jᵀ·F, and a couple as J_ωᵀ·C.
    #[test]
    fn external_force_is_jacobian_transpose(tape in common::tape()) {
        let (model, mut rng) = random_model(Rng::from_tape(tape));
        let n = model.nv();
        let mut data = model.data();
        let q = rng.vec(n, -3.0, 3.0);
        let v = rng.vec(n, -3.0, 3.0);
        let a = rng.vec(n, -5.0, 5.0);
        let frame = gait_dyn::model::FrameId(1 + rng.below(model.frames().len() - 1));
        let point = Vector3::new(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5));
        let force = Vector3::new(rng.uniform(-50.0, 50.0), rng.uniform(-50.0, 50.0), rng.uniform(-50.0, 50.0));
        let couple = Vector3::new(rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0));
        let tau0 = DVector::from_column_slice(rnea(&model, &mut data, &q, &v, &a).unwrap());
        let ext = ExternalForce::new(frame, point, force).with_couple(couple);
        let tau1 = DVector::from_column_slice(rnea_ext(&model, &mut data, &q, &v, &a, &[ext]).unwrap());
        let j = frame_jacobian(&model, &mut data, &q, frame, &point).unwrap().into_owned();
        let jt_f = j.rows(3, 3).transpose() * force + j.rows(0, 3).transpose() * couple;
        // τ needed drops by what the external force supplies.
        prop_assert!(rel_err((&tau0 - &tau1).as_slice(), jt_f.as_slice()) < 1e-10);
        // ABA with the same force recovers a.
        let a2 = aba_ext(&model, &mut data, &q, &v, tau1.as_slice(), &[ext]).unwrap();
        prop_assert!(rel_err(a2, &a) < 1e-9);
        // The point Jacobian is the linear block.
        let jp = frame_point_jacobian(&model, &mut data, &q, frame, &point).unwrap().into_owned();
        prop_assert!(rel_err(jp.as_slice(), j.rows(3, 3).clone_owned().as_slice()) == 0.0);
    }

    /// Kinetic energy is ½ vᵀ M v, and the point Jacobian matches finite differences of
    /// forward kinematics (central, h = 1e-6: tolerance 1e-7).
    #[test]
    fn energy_and_jacobian_consistent(tape in common::tape()) {
        let (model, mut rng) = random_model(Rng::from_tape(tape));
        let n = model.nv();
        let mut data = model.data();
        let q = rng.vec(n, -3.0, 3.0);
        let v = rng.vec(n, -3.0, 3.0);
        let t = kinetic_energy(&model, &mut data, &q, &v).unwrap();
        let m = crba(&model, &mut data, &q).unwrap().into_owned();
        let vv = DVector::from_column_slice(&v);
        let t2 = 0.5 * vv.dot(&(&m * &vv));
        prop_assert!((t - t2).abs() <= 1e-10 * t2.abs().max(1.0));
        let frame = gait_dyn::model::FrameId(rng.below(model.frames().len()));
        let point = Vector3::new(0.1, -0.2, 0.3);
        let j = frame_point_jacobian(&model, &mut data, &q, frame, &point).unwrap().into_owned();
        let h = 1e-6;
        for k in 0..n {
            let mut qp = q.clone();
            let mut qm = q.clone();
            qp[k] += h;
            qm[k] -= h;
            forward_kinematics(&model, &mut data, &qp).unwrap();
            let pp = data.frame_rotation(frame).unwrap() * point + data.frame_position(frame).unwrap();
            forward_kinematics(&model, &mut data, &qm).unwrap();
            let pm = data.frame_rotation(frame).unwrap() * point + data.frame_position(frame).unwrap();
            let fd = (pp - pm) / (2.0 * h);
            prop_assert!((fd - j.column(k)).norm() < 1e-7, "column {k}: {fd} vs {}", j.column(k));
        }
        // Gravity torques are the gradient of the potential energy (finite differences).
        let g = DVector::from_column_slice(gravity_torques(&model, &mut data, &q).unwrap());
        for k in 0..n {
            let mut qp = q.clone();
            let mut qm = q.clone();
            qp[k] += h;
            qm[k] -= h;
            let vp = potential_energy(&model, &mut data, &qp).unwrap();
            let vm = potential_energy(&model, &mut data, &qm).unwrap();
            prop_assert!(((vp - vm) / (2.0 * h) - g[k]).abs() < 1e-6 * g.amax().max(1.0));
        }
    }
}

/// Power balance: along a trajectory integrated with RK4 (dt = 1e-4 s, 0.5 s) under
/// state-dependent torques, T + V changes by ∫ vᵀτ dt (tolerance 1e-6 relative to the
/// energy scale, RK4's error at this step).
#[test]
fn power_balance_along_trajectory() {
    for seed in [1u64, 7, 42, 99] {
        let (model, mut rng) = random_model(Rng::new(seed));
        let n = model.nv();
        let mut data = model.data();
        let mut q = rng.vec(n, -1.0, 1.0);
        let mut v = rng.vec(n, -1.0, 1.0);
        let k: Vec<f64> = rng.vec(n, 0.5, 2.0);
        let torque = |q: &[f64], v: &[f64]| -> Vec<f64> {
            (0..n).map(|i| -k[i] * q[i] + 0.3 * (v[i]).sin()).collect()
        };
        let energy = |data: &mut gait_dyn::model::Data, q: &[f64], v: &[f64]| {
            kinetic_energy(&model, data, q, v).unwrap() + potential_energy(&model, data, q).unwrap()
        };
        let e0 = energy(&mut data, &q, &v);
        let mut work = 0.0;
        let dt = 1e-4;
        let deriv =
            |data: &mut gait_dyn::model::Data, q: &[f64], v: &[f64]| -> (Vec<f64>, Vec<f64>, f64) {
                let tau = torque(q, v);
                let a = aba(&model, data, q, v, &tau).unwrap().to_vec();
                let p: f64 = v.iter().zip(&tau).map(|(a, b)| a * b).sum();
                (v.to_vec(), a, p)
            };
        let mut scale: f64 = e0.abs().max(1.0);
        for _ in 0..5000 {
            let add = |x: &[f64], d: &[f64], s: f64| -> Vec<f64> {
                x.iter().zip(d).map(|(a, b)| a + s * b).collect()
            };
            let (k1q, k1v, p1) = deriv(&mut data, &q, &v);
            let (k2q, k2v, p2) = deriv(
                &mut data,
                &add(&q, &k1q, dt / 2.0),
                &add(&v, &k1v, dt / 2.0),
            );
            let (k3q, k3v, p3) = deriv(
                &mut data,
                &add(&q, &k2q, dt / 2.0),
                &add(&v, &k2v, dt / 2.0),
            );
            let (k4q, k4v, p4) = deriv(&mut data, &add(&q, &k3q, dt), &add(&v, &k3v, dt));
            for i in 0..n {
                q[i] += dt / 6.0 * (k1q[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i]);
                v[i] += dt / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
            }
            work += dt / 6.0 * (p1 + 2.0 * p2 + 2.0 * p3 + p4);
            scale = scale.max(kinetic_energy(&model, &mut data, &q, &v).unwrap());
        }
        let e1 = energy(&mut data, &q, &v);
        assert!(
            ((e1 - e0) - work).abs() < 1e-6 * scale,
            "seed {seed}: ΔE = {} but ∫vᵀτ = {work}",
            e1 - e0
        );
    }
}

/// The benchmark chains load and run all algorithms consistently.
#[test]
fn chains_consistent() {
    for n in [6, 12, 24, 48, 96] {
        let model = Model::from_urdf_str(&chain_urdf(n)).unwrap();
        assert_eq!(model.nv(), n);
        assert!((model.total_mass() - n as f64).abs() < 1e-12);
        let mut data = model.data();
        let mut rng = Rng::new(n as u64);
        let q = rng.vec(n, -1.0, 1.0);
        let v = rng.vec(n, -1.0, 1.0);
        let a = rng.vec(n, -1.0, 1.0);
        let tau = DVector::from_column_slice(rnea(&model, &mut data, &q, &v, &a).unwrap());
        let m: DMatrix<f64> = crba(&model, &mut data, &q).unwrap().into_owned();
        let nle = DVector::from_column_slice(nonlinear_effects(&model, &mut data, &q, &v).unwrap());
        let a2 = m.cholesky().unwrap().solve(&(tau - nle));
        assert!(rel_err(a2.as_slice(), &a) < 1e-9);
    }
}
