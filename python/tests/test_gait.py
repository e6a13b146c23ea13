"""The gait floor from Python: the numbers tests/statics.rs, tests/inverse.rs and
tests/forward.rs assert, and docs/inverse-dynamics.md's crutch loads."""

import numpy as np
import pytest

import gait_dyn as gd
from gait_dyn import gait


# ---- static planar model (tests/statics.rs) ----

def test_static_no_crutch_moment_is_0_71():
    r = gait.static_crutch()
    # Thesis §4.2.1: 0.71 N·m/kg, rounded to two decimals.
    assert abs(float(r["abductor_moment_nm_per_kg"]) - 0.71) <= 0.005


def test_static_ten_percent_cane_almost_halves_the_moment():
    r = gait.static_crutch(0.10, 0.0)
    assert 0.45 <= float(r["moment_reduction"]) < 0.50
    none = gait.static_crutch(0.0)["abductor_moment_nm"]
    assert float(1 - r["abductor_moment_nm"] / none) == pytest.approx(float(r["moment_reduction"]), abs=1e-12)


def test_static_broadcasts_and_slip_limit():
    loads = np.array([0.0, 0.125, 0.25])[:, None]
    angles = np.linspace(0.0, 0.5, 6)[None, :]
    r = gait.static_crutch(loads, angles)
    assert r["abductor_moment_nm_per_kg"].shape == (3, 6)
    # More load, less abductor moment; the no-crutch row does not depend on the angle.
    assert np.all(np.diff(r["abductor_moment_nm_per_kg"], axis=0) < 0)
    np.testing.assert_allclose(r["abductor_moment_nm_per_kg"][0], r["abductor_moment_nm_per_kg"][0, 0])
    beta = gait.slip_limit(0.5)
    assert abs(beta - 0.46) <= 0.005 and abs(np.degrees(beta) - 26.5) <= 0.1
    # At the full-compensation load the moment is zero.
    f = gait.full_compensation_load_fraction([0.0, 0.2])
    np.testing.assert_allclose(gait.static_crutch(f, [0.0, 0.2])["abductor_moment_nm"], 0.0, atol=1e-9)


# ---- inverse study (tests/inverse.rs, docs/inverse-dynamics.md) ----

@pytest.fixture(scope="module")
def study():
    return gait.InverseStudy()


def test_solved_crutch_force_zeroes_the_stance_abductor(study):
    model = study.model
    add = model.joint_index("st_hip_add")
    for beta in (0.0, 0.2, 0.4):
        cf = study.crutch_force_needed(beta)
        tq = cf["torques"]["torque_nm"]
        assert tq.shape == (41, 12)
        assert np.abs(tq[:, add]).max() < 1e-9
        # The series' torques are the engine's rnea with that crutch force, every joint.
        d = np.array([0.0, -np.sin(beta), np.cos(beta)])
        for i in (0, 20, 40):
            k = study.kinematics_at(cf["t"][i])
            f = gd.ExternalForce("shoulder", [0, 0, 0], cf["cf_newton"][i] * d)
            tau = gd.rnea(model, k["q"], k["v"], k["a"], fext=[f])
            np.testing.assert_allclose(tau, tq[i], atol=1e-9)


def test_crutch_loads_of_the_docs(study):
    # docs/inverse-dynamics.md, fig. 4.18 table (data timing): 37.1 % BW vertical, 22.9 % BW at
    # 12°, 23.3 % at 0.2 rad; printed to one decimal, so ±0.05.
    assert study.crutch_force_needed(0.0)["mean_percent_bw"] == pytest.approx(37.1, abs=0.05)
    assert study.crutch_force_needed(np.radians(12))["mean_percent_bw"] == pytest.approx(22.9, abs=0.05)
    assert study.crutch_force_needed(0.2)["mean_percent_bw"] == pytest.approx(23.3, abs=0.05)


def test_abductor_moment_is_affine_in_the_load(study):
    a0 = study.abductor_moment_with_crutch(newtons=0.0)
    a1 = study.abductor_moment_with_crutch(0.125)
    a2 = study.abductor_moment_with_crutch(0.25)
    assert a2["mean_nm_per_kg"] < a1["mean_nm_per_kg"] < a0["mean_nm_per_kg"]
    d1 = a0["mean_nm_per_kg"] - a1["mean_nm_per_kg"]
    d2 = a1["mean_nm_per_kg"] - a2["mean_nm_per_kg"]
    assert d1 == pytest.approx(d2, abs=1e-12)
    n = study.normal_gait_torques()
    add = n["joints"].index("st_hip_add")
    np.testing.assert_allclose(a0["stance_abductor_nm_per_kg"], n["torque_nm_per_kg"][:, add], atol=1e-12)
    assert n["work"]["model_total_j"] > 0


def test_data_timing_spans_the_data_single_support(study):
    t = study.sample_times()
    assert t[-1] == pytest.approx((0.509 - 0.176) * 1.2317, abs=1e-12)


# ---- forward study (tests/forward.rs) ----

def test_id_baseline_reproduces_normal_gait():
    r = gait.forward_run(
        torque_mode="inverse_dynamics", stop_at_toe_strike=False, pelvis_min_height=None,
        sample_dt=0.01,
    )
    assert r["stop"] == "end_of_single_support"
    assert r["t_end"] == pytest.approx(r["single_support_s"], abs=1e-12)
    assert r["metrics"]["max_reference_deviation_rad"] < 1e-6
    assert r["z"].shape == (len(r["t"]), 6) and r["q"].shape == (len(r["t"]), 12)
    assert abs(r["z_ref"][-1, 0] - r["z_ref"][0, 0]) > 0.1


def test_toe_strike_event_located():
    r = gait.forward_run(pelvis_min_height=None, sample_dt=0.005)
    assert r["stop"] == "toe_strike"
    assert r["t_end"] < r["single_support_s"]
    assert abs(r["toe_height"][-1]) < 1e-9
    assert np.all(r["toe_height"][:-1] > 0)


def test_sweep_is_forward_runs_and_paralysis_zeroes_the_torque():
    runs = gait.sweep("abductor_strength", [1.0, 0.0], horizon=0.1, sample_dt=0.01)
    assert [r["label"] for r in runs] == ["abductor_strength=1", "abductor_strength=0"]
    j = runs[1]["joint_names"].index("st_hip_add")
    assert np.all(runs[1]["tau"][:, j] == 0.0)
    assert np.any(runs[0]["tau"][:, j] != 0.0)
    one = gait.forward_run(abductor_strength=0.0, horizon=0.1, sample_dt=0.01, label="abductor_strength=0")
    np.testing.assert_array_equal(one["z"], runs[1]["z"])
