"""Motion files: OpenSim storage and CSV, written and read back."""

import numpy as np
import pytest

import gait_dyn as gd
from conftest import REPO


@pytest.mark.parametrize("ext,deg", [("sto", False), ("mot", True), ("csv", False)])
def test_round_trip(tmp_path, ext, deg):
    names = ["hip_flexion_r", "knee_angle_r", "pelvis_tx"]
    t = np.linspace(0.0, 1.0, 11)
    v = np.column_stack([np.sin(t), -np.cos(t), 0.5 + t])
    p = tmp_path / f"trial.{ext}"
    gd.write_motion(p, names, t, v, in_degrees=deg)
    n2, t2, v2 = gd.read_motion(p)
    assert n2 == names
    np.testing.assert_array_equal(t2, t)
    np.testing.assert_allclose(v2, v, rtol=4e-16 if not deg else 1e-15, atol=0)
    if deg:
        text = p.read_text()
        assert "inDegrees=yes" in text


def test_reads_opensim_files():
    # OpenSim's gait2354 example trial, written in degrees: read back in radians.
    names, t, v = gd.read_motion(REPO / "data" / "opensim_gait2354" / "subject01_walk1_ik.mot")
    assert v.shape == (len(t), len(names))
    assert np.all(np.diff(t) > 0)
    knee = v[:, names.index("knee_angle_r")]
    assert 0.5 < np.abs(knee).max() < 2.0  # about 60-70 degrees of flexion in swing


def test_write_checks_shapes(tmp_path):
    with pytest.raises(gd.InputError, match="expected"):
        gd.write_motion(tmp_path / "x.sto", ["a", "b"], [0.0, 1.0], np.zeros((2, 3)))
    with pytest.raises(gd.InputError, match="strictly increasing"):
        gd.write_motion(tmp_path / "x.sto", ["a"], [0.0, 0.0], np.zeros((2, 1)))
