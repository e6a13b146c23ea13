"""Every error class is raised by a real bad input, carries the Rust message, and is also the
builtin class it belongs under."""

import numpy as np
import pytest

import gait_dyn as gd
from gait_dyn import gait


def test_hierarchy():
    for cls in (gd.InputError, gd.ModelError, gd.FileError, gd.FormatError):
        assert issubclass(cls, gd.Error)
    assert issubclass(gd.InputError, ValueError)
    assert issubclass(gd.ModelError, ValueError)
    assert issubclass(gd.FormatError, ValueError)
    assert issubclass(gd.FileError, OSError)


def test_input_errors(skeleton):
    z = np.zeros(12)
    with pytest.raises(gd.InputError, match="q has length 5, expected 12"):
        gd.rnea(skeleton, np.zeros(5), z, z)
    bad = z.copy()
    bad[3] = np.nan
    with pytest.raises(gd.InputError, match=r"v\[3\] is not finite"):
        gd.rnea(skeleton, z, bad, z)
    with pytest.raises(gd.InputError, match="2-D"):
        gd.rnea(skeleton, np.zeros((2, 2, 12)), z, z)
    with pytest.raises(gd.InputError, match="same number of rows"):
        gd.rnea(skeleton, np.zeros((3, 12)), np.zeros((4, 12)), z)
    rows = np.zeros((40, 12))
    rows[25, 1] = np.inf
    with pytest.raises(gd.InputError, match=r"row 25: a\[1\] is not finite"):
        gd.rnea(skeleton, np.zeros((40, 12)), np.zeros((40, 12)), rows)
    with pytest.raises(gd.InputError, match="unknown frame 'nose'"):
        gd.frame_jacobian(skeleton, z, "nose")
    with pytest.raises(gd.InputError, match="unknown joint 'elbow'"):
        skeleton.joint_index("elbow")
    with pytest.raises(gd.InputError, match="unknown joint 'elbow'"):
        skeleton.lock_joints({"elbow": 0.0})
    with pytest.raises(gd.InputError, match="array of numbers"):
        gd.rnea(skeleton, ["a"] * 12, z, z)
    with pytest.raises(gd.InputError):
        gd.ExternalForce("shoulder", [0, 0], [0, 0, 1])
    with pytest.raises(ValueError):  # also a ValueError
        gd.crba(skeleton, np.zeros(13))
    with pytest.raises(gd.InputError, match="crutch force must be finite and non-negative"):
        gait.InverseStudy(samples=3).abductor_moment_with_crutch(newtons=-1.0)
    with pytest.raises(gd.InputError, match="unknown forward case key"):
        gait.forward_run(abductors=0.5)
    with pytest.raises(gd.InputError, match="crutch angle"):
        gait.static_crutch(0.1, 2.0)


def test_model_errors(skeleton, tmp_path):
    with pytest.raises(gd.ModelError, match="<string>:3:"):
        gd.Model.from_urdf_string('<robot name="r">\n  <link name="a"/>\n  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>\n</robot>')
    with pytest.raises(gd.ModelError, match="malformed XML"):
        gd.Model.from_urdf_string("<robot name='r'><link name='a'></robot>")
    # The thesis skeleton's pelvis is a point mass: forward dynamics is singular there.
    z = np.zeros(12)
    with pytest.raises(gd.ModelError, match="singular articulated inertia"):
        gd.aba(skeleton, z, z, z)
    with pytest.raises(ValueError, match="link 'b' has a non-physical inertia"):
        gd.Model.from_urdf_string(
            "<robot name='r'><link name='a'/><link name='b'><inertial><mass value='1'/>"
            "<inertia ixx='1' iyy='1' izz='5' ixy='0' ixz='0' iyz='0'/></inertial></link>"
            "<joint name='j' type='revolute'><parent link='a'/><child link='b'/>"
            "<axis xyz='0 0 1'/></joint></robot>"
        )


def test_file_errors(tmp_path):
    with pytest.raises(gd.FileError, match="no_such.urdf"):
        gd.Model.from_urdf(tmp_path / "no_such.urdf")
    with pytest.raises(gd.FileError):
        gd.read_motion(tmp_path / "missing.mot")
    with pytest.raises(OSError):
        gd.write_motion(tmp_path, ["a"], [0.0, 1.0], [[0.0], [1.0]])


def test_format_errors(tmp_path):
    p = tmp_path / "bad.mot"
    p.write_text("trial\nversion=1\ninDegrees=maybe\nendheader\ntime\tknee\n0\t1\n")
    with pytest.raises(gd.FormatError, match="inDegrees"):
        gd.read_motion(p)
    c = tmp_path / "bad.csv"
    c.write_text("time,knee\n0,1\n0.1,abc\n")
    with pytest.raises(gd.FormatError, match="bad.csv"):
        gd.read_motion(c)


def test_forward_study_input_errors():
    with pytest.raises(gd.InputError, match="rtol"):
        gait.forward_run(rtol=-1.0, horizon=0.01)
    with pytest.raises(gd.InputError, match="elbow"):
        gait.forward_run(strength={"elbow": 0.5}, horizon=0.01)


def test_errors_are_not_panics(skeleton):
    # Whatever the input, the exception is a gait_dyn.Error (never pyo3's PanicException,
    # which is a BaseException).
    for args in [(np.zeros(0),), (np.zeros((0, 12)),), (np.full(12, 1e308),)]:
        try:
            gd.crba(skeleton, *args)
        except gd.Error:
            pass
