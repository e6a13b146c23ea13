"""Models, forces, studies and results pickle, and the round trip gives identical numbers."""

import multiprocessing as mp
import pickle

import numpy as np

import gait_dyn as gd
from gait_dyn import gait
from conftest import URDF


def _rnea_in_worker(args):
    model, q = args
    return gd.rnea(model, q, q, q)


def test_model_round_trip_identical(skeleton):
    edited = (
        skeleton.lock_joints({"lumbar_flex": 0.05})
        .with_link_inertial("torso", 45.0, [0.0, 0.0, 0.3], np.diag([1.5, 1.4, 0.4]))
        .with_gravity([0.0, 0.0, -9.80665])
    )
    for m in (skeleton, edited, gd.Model.from_urdf(URDF / "gait_skeleton_pelvis_inertia.urdf")):
        back = pickle.loads(pickle.dumps(m))
        assert back.joint_names == m.joint_names
        assert back.total_mass == m.total_mass
        q = np.linspace(-0.7, 0.7, m.nv)
        np.testing.assert_array_equal(gd.rnea(back, q, q, q), gd.rnea(m, q, q, q))
        np.testing.assert_array_equal(gd.crba(back, q), gd.crba(m, q))
        np.testing.assert_array_equal(back.gravity, m.gravity)


def test_external_force_round_trip(regular):
    f = gd.ExternalForce("shoulder", [0.0, 0.1, 0.0], np.ones((5, 3)), couple=[0, 0, 1.0])
    back = pickle.loads(pickle.dumps(f))
    q = np.zeros((5, regular.nv))
    np.testing.assert_array_equal(
        gd.rnea(regular, q, q, q, fext=[back]), gd.rnea(regular, q, q, q, fext=[f])
    )


def test_inverse_study_and_results_round_trip():
    s = gait.InverseStudy(samples=5)
    back = pickle.loads(pickle.dumps(s))
    a = s.crutch_force_needed(0.2)
    b = back.crutch_force_needed(0.2)
    np.testing.assert_array_equal(a["cf_newton"], b["cf_newton"])
    r = pickle.loads(pickle.dumps(a))
    np.testing.assert_array_equal(r["torques"]["torque_nm"], a["torques"]["torque_nm"])


def test_model_ships_to_another_process(skeleton):
    q = np.linspace(-0.3, 0.3, skeleton.nv)
    with mp.get_context("spawn").Pool(1) as pool:
        (tau,) = pool.map(_rnea_in_worker, [(skeleton, q)])
    np.testing.assert_array_equal(tau, gd.rnea(skeleton, q, q, q))
