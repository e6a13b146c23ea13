"""The engine from Python: the physics identities of tests/identities.rs and the closed forms
of tests/inverse.rs, on the same models."""

import numpy as np
import pytest

import gait_dyn as gd
from conftest import URDF, states


def test_model_attributes(skeleton):
    assert skeleton.nq == skeleton.nv == 12
    assert len(skeleton.joint_names) == 12
    assert skeleton.joint_names[0] == "st_ankle_flex"
    assert len(skeleton.body_names) == 12
    assert "shoulder" in skeleton.frame_names
    # Table of the thesis's segment masses: 71.953 kg in all.
    assert skeleton.total_mass == pytest.approx(71.953, abs=1e-9)
    np.testing.assert_array_equal(skeleton.gravity, [0.0, 0.0, -9.81])
    assert skeleton.joint_index("st_hip_add") == skeleton.joint_names.index("st_hip_add")
    assert skeleton.frame_names[skeleton.frame_id("shoulder")] == "shoulder"
    lo, hi = skeleton.joint_limits
    assert lo.shape == hi.shape == (12,)
    np.testing.assert_array_equal(skeleton.neutral(), np.zeros(12))


def test_builtin_skeleton_is_the_shipped_urdf(skeleton):
    shipped = gd.Model.from_urdf(URDF / "gait_skeleton.urdf")
    q = np.linspace(-0.5, 0.5, 12)
    np.testing.assert_allclose(
        gd.rnea(shipped, q, q, q), gd.rnea(skeleton, q, q, q), rtol=1e-12, atol=1e-12
    )


def test_standing_torques_closed_form(skeleton):
    # tests/inverse.rs static_limit_matches_the_lever_arms_and_the_static_model: standing on the
    # stance leg, the stance abductor holds pelvis (5 kg) and torso (39.953 kg) at L3/2 and the
    # swing leg (13.5 kg) at L3, L3 = 0.171 m.
    z = np.zeros(skeleton.nv)
    tau = gd.rnea(skeleton, z, z, z)
    expected = 9.81 * ((5.0 + 39.953) * 0.171 / 2.0 + (10.34 + 3.16) * 0.171)
    assert tau[skeleton.joint_index("st_hip_add")] == pytest.approx(expected, abs=1e-9)
    assert abs(tau[skeleton.joint_index("st_ankle_flex")]) < 1e-9
    np.testing.assert_allclose(gd.gravity_torques(skeleton, z), tau, atol=1e-12)


def test_crutch_lever_is_jacobian_transpose(skeleton):
    # The crutch's arm about the stance hip's frontal axis at the zero pose: L3 cos β + L6 sin β.
    z = np.zeros(skeleton.nv)
    add = skeleton.joint_index("st_hip_add")
    J = gd.point_jacobian(skeleton, z, "shoulder")
    assert J.shape == (3, 12)
    for beta in (0.0, 0.2, 0.4):
        d = np.array([0.0, -np.sin(beta), np.cos(beta)])
        lever = (J.T @ d)[add]
        assert lever == pytest.approx(0.171 * np.cos(beta) + 0.5319 * np.sin(beta), abs=1e-12)


def test_mass_matrix_symmetric_positive_definite(regular, rng):
    q, v, _ = states(regular, rng, 20)
    for qi, vi in zip(q, v):
        M = gd.crba(regular, qi)
        assert M.shape == (12, 12)
        np.testing.assert_array_equal(M, M.T)
        assert np.linalg.eigvalsh(M).min() > 0.0
        # ½ vᵀ M v is the kinetic energy.
        assert gd.kinetic_energy(regular, qi, vi) == pytest.approx(0.5 * vi @ M @ vi, rel=1e-12)


def test_aba_inverts_rnea(regular, rng):
    q, v, a = states(regular, rng, 50)
    tau = gd.rnea(regular, q, v, a)
    ddq = gd.aba(regular, q, v, tau)
    np.testing.assert_allclose(ddq, a, rtol=1e-9, atol=1e-9)


def test_rnea_is_mass_matrix_plus_bias(regular, rng):
    q, v, a = states(regular, rng, 10)
    for qi, vi, ai in zip(q, v, a):
        M = gd.crba(regular, qi)
        b = gd.nonlinear_effects(regular, qi, vi)
        np.testing.assert_allclose(gd.rnea(regular, qi, vi, ai), M @ ai + b, rtol=1e-10, atol=1e-9)
        np.testing.assert_allclose(
            gd.gravity_torques(regular, qi), gd.rnea(regular, qi, 0 * vi, 0 * ai), atol=1e-10
        )


def test_external_force_is_jacobian_transpose(regular, rng):
    q, v, a = states(regular, rng, 5)
    point = np.array([0.01, -0.02, 0.03])
    for qi, vi, ai in zip(q, v, a):
        f = rng.normal(size=3) * 50.0
        c = rng.normal(size=3) * 5.0
        ext = gd.ExternalForce("shoulder", point, f, couple=c)
        J = gd.frame_jacobian(regular, qi, "shoulder", point)
        expected = gd.rnea(regular, qi, vi, ai) - J[3:].T @ f - J[:3].T @ c
        np.testing.assert_allclose(
            gd.rnea(regular, qi, vi, ai, fext=[ext]), expected, rtol=1e-10, atol=1e-9
        )
        # ABA with the same force inverts RNEA with it.
        tau = gd.rnea(regular, qi, vi, ai, fext=ext)
        np.testing.assert_allclose(gd.aba(regular, qi, vi, tau, fext=ext), ai, atol=1e-8)


def test_potential_energy_gradient_is_gravity_torques(regular, rng):
    q = rng.uniform(-1, 1, regular.nv)
    h = 1e-6
    grad = np.array(
        [
            (gd.potential_energy(regular, q + h * e) - gd.potential_energy(regular, q - h * e))
            / (2 * h)
            for e in np.eye(regular.nv)
        ]
    )
    np.testing.assert_allclose(grad, gd.gravity_torques(regular, q), atol=1e-6)


def test_placement_and_jacobian_agree_by_finite_differences(regular, rng):
    q = rng.uniform(-1, 1, regular.nv)
    T = gd.frame_placement(regular, q, "shoulder")
    assert T.shape == (4, 4)
    np.testing.assert_allclose(T[:3, :3] @ T[:3, :3].T, np.eye(3), atol=1e-12)
    np.testing.assert_array_equal(T[3], [0, 0, 0, 1])
    J = gd.point_jacobian(regular, q, "shoulder")
    h = 1e-6
    for k in range(regular.nv):
        e = np.zeros(regular.nv)
        e[k] = h
        d = (gd.frame_placement(regular, q + e, "shoulder")[:3, 3]
             - gd.frame_placement(regular, q - e, "shoulder")[:3, 3]) / (2 * h)
        np.testing.assert_allclose(d, J[:, k], atol=1e-7)


def test_center_of_mass_at_zero_pose(skeleton):
    c = gd.center_of_mass(skeleton, np.zeros(skeleton.nv))
    assert c.shape == (3,)
    assert np.all(np.isfinite(c)) and c[2] > 0.5  # above the hips standing


@pytest.mark.parametrize("n", [1, 7, 16, 17, 300])
def test_batch_equals_loop(regular, rng, n):
    q, v, a = states(regular, rng, n)
    tau = gd.rnea(regular, q, v, a)
    assert tau.shape == (n, 12)
    cases = [
        (gd.rnea, (q, v, a), tau),
        (gd.aba, (q, v, tau), None),
        (gd.crba, (q,), None),
        (gd.nonlinear_effects, (q, v), None),
        (gd.gravity_torques, (q,), None),
        (gd.center_of_mass, (q,), None),
        (gd.kinetic_energy, (q, v), None),
        (gd.potential_energy, (q,), None),
    ]
    for f, args, _ in cases:
        batch = f(regular, *args)
        loop = np.array([f(regular, *[x[i] for x in args]) for i in range(n)])
        np.testing.assert_array_equal(batch, loop)
    for f in (gd.frame_placement, gd.frame_jacobian, gd.point_jacobian):
        batch = f(regular, q, "shoulder")
        loop = np.array([f(regular, q[i], "shoulder") for i in range(n)])
        np.testing.assert_array_equal(batch, loop)


def test_one_dimensional_arguments_broadcast_over_rows(regular, rng):
    q, v, a = states(regular, rng, 40)
    z = np.zeros(regular.nv)
    np.testing.assert_array_equal(gd.rnea(regular, q, z, z), gd.gravity_torques(regular, q))
    np.testing.assert_array_equal(
        gd.rnea(regular, q[0], v, a)[3], gd.rnea(regular, q[0], v[3], a[3])
    )


def test_per_row_external_forces(regular, rng):
    q, v, a = states(regular, rng, 64)
    f = rng.normal(size=(64, 3)) * 30
    batch = gd.rnea(regular, q, v, a, fext=[gd.ExternalForce("shoulder", [0, 0, 0], f)])
    for i in (0, 17, 63):
        one = gd.rnea(regular, q[i], v[i], a[i], fext=[gd.ExternalForce("shoulder", [0, 0, 0], f[i])])
        np.testing.assert_array_equal(batch[i], one)


def test_inputs_convertible_and_non_contiguous(regular, rng):
    q, v, a = states(regular, rng, 8)
    ref = gd.rnea(regular, q, v, a)
    np.testing.assert_array_equal(gd.rnea(regular, q.tolist(), v.tolist(), a.tolist()), ref)
    np.testing.assert_array_equal(
        gd.rnea(regular, np.asfortranarray(q), v, a), ref
    )
    wide = np.zeros((8, 24))
    wide[:, ::2] = q
    np.testing.assert_array_equal(gd.rnea(regular, wide[:, ::2], v, a), ref)
    q32 = q.astype(np.float32)
    np.testing.assert_array_equal(
        gd.rnea(regular, q32, v, a), gd.rnea(regular, q32.astype(np.float64), v, a)
    )


def test_outputs_are_new_arrays_owned_by_the_caller(regular):
    z = np.zeros(regular.nv)
    t1 = gd.rnea(regular, z, z, z)
    t1[:] = 123.0
    t2 = gd.rnea(regular, z, z, z)
    assert not np.shares_memory(t1, t2)
    assert t2[0] != 123.0
    assert t1.flags.writeable and t1.flags.owndata


def test_model_edits(skeleton):
    locked = skeleton.lock_joints({"lumbar_flex": 0.0, "lumbar_bend": 0.1})
    assert locked.nv == 10
    assert "lumbar_flex" not in locked.joint_names
    assert locked.total_mass == pytest.approx(skeleton.total_mass, abs=1e-12)
    same = skeleton.lock_joints([("lumbar_flex", 0.0), ("lumbar_bend", 0.1)])
    z = np.zeros(10)
    np.testing.assert_array_equal(gd.rnea(locked, z, z, z), gd.rnea(same, z, z, z))
    heavier = skeleton.with_link_inertial("torso", 50.0, [0, 0, 0.25], np.diag([2.0, 2.0, 0.5]))
    assert heavier.total_mass == pytest.approx(skeleton.total_mass - 39.953 + 50.0, abs=1e-9)
    moon = skeleton.with_gravity([0, 0, -1.62])
    z12 = np.zeros(12)
    np.testing.assert_allclose(
        gd.rnea(moon, z12, z12, z12), gd.rnea(skeleton, z12, z12, z12) * 1.62 / 9.81, atol=1e-12
    )


def test_urdf_string_and_file_agree(tmp_path):
    xml = gd.thesis_urdf()
    p = tmp_path / "s.urdf"
    p.write_text(xml)
    a = gd.Model.from_urdf(str(p))
    b = gd.Model.from_urdf_string(xml)
    q = np.full(12, 0.3)
    np.testing.assert_array_equal(gd.crba(a, q), gd.crba(b, q))
    assert b.urdf == xml


def test_help_is_useful():
    doc = gd.rnea.__doc__
    assert "(N, nv)" in doc and "N·m" in doc
    assert "Model" in gd.Model.__doc__


def test_osim_model_loads_and_pickles():
    import pickle

    from conftest import REPO

    # The same model Model::from_osim's doctest loads: OpenSim's gait2354, 23 coordinates.
    m = gd.Model.from_osim(REPO / "data" / "opensim_gait2354" / "subject01_simbody.osim")
    assert m.nv == 23 and m.joint_names[0] == "pelvis_tilt"
    assert m.source_format == "osim" and m.urdf is None
    q = np.full(m.nv, 0.1)
    back = pickle.loads(pickle.dumps(m.lock_joints({"pelvis_tilt": 0.0})))
    np.testing.assert_array_equal(
        gd.gravity_torques(back, q[:22]), gd.gravity_torques(m.lock_joints({"pelvis_tilt": 0.0}), q[:22])
    )
    with pytest.raises(gd.FileError):
        gd.Model.from_osim(REPO / "no_such.osim")
