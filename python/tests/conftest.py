import pathlib

import numpy as np
import pytest

import gait_dyn as gd

REPO = pathlib.Path(__file__).resolve().parents[2]
URDF = REPO / "urdf"


@pytest.fixture(scope="session")
def skeleton():
    """The built-in thesis skeleton (point-mass pelvis: ABA is singular on it)."""
    return gd.Model.thesis_skeleton()


@pytest.fixture(scope="session")
def regular():
    """The gait skeleton with a pelvis rotational inertia: regular everywhere (ABA works)."""
    return gd.Model.from_urdf(URDF / "gait_skeleton_pelvis_inertia.urdf")


@pytest.fixture
def rng():
    return np.random.default_rng(20240601)


def states(model, rng, n):
    q = rng.uniform(-1.0, 1.0, size=(n, model.nv))
    v = rng.uniform(-2.0, 2.0, size=(n, model.nv))
    a = rng.uniform(-5.0, 5.0, size=(n, model.nv))
    return q, v, a
