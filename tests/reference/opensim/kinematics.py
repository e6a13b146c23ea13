#!/usr/bin/env python3
"""Body poses in ground computed by OpenSim 4.6 for the shipped models, for tests/osim_models.rs.

For each model listed in MODELS below: OpenSim's coordinate names in its CoordinateSet
order, its bodies, and, at the default pose and at three seeded random poses (each coordinate
uniform in its range, clipped to ±1.2 rad / ±0.3 m around its default so poses stay plausible),
every body's origin and rotation matrix in ground (`Body.getTransformInGround`). Constraints
are not enforced and locked coordinates are unlocked (`Coordinate.setValue(state, v, False)`): the test composes joint transforms
exactly as the file states them.

Rerun (needs the `opensim` package from PyPI, version 4.6):
    python3 -m venv /tmp/osim && /tmp/osim/bin/pip install opensim==4.6
    /tmp/osim/bin/python tests/reference/opensim/kinematics.py > tests/data/opensim/kinematics.json
"""
import json
import os
import random
import sys

import opensim as osim

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", ".."))
# Repository-relative paths: the public models shipped for the reader's tests, and the models
# the signal pipeline's tests ship (gait2354 of the ID trial, arm26, a double pendulum).
MODELS = sorted(
    "tests/data/opensim/models/" + f
    for f in os.listdir(os.path.join(ROOT, "tests", "data", "opensim", "models"))
    if f.endswith(".osim")
) + [
    "data/opensim_gait2354/subject01_simbody.osim",
    "tests/data/opensim/arm26.osim",
    "tests/data/opensim/double_pendulum.osim",
]


def pose(model, state):
    bodies = {}
    for b in model.getBodySet():
        x = b.getTransformInGround(state)
        p = x.p()
        r = x.R()
        bodies[b.getName()] = {
            "p": [p.get(i) for i in range(3)],
            "R": [[r.get(i, j) for j in range(3)] for i in range(3)],
        }
    return bodies


def main():
    out = {"generator": "tests/reference/opensim/kinematics.py",
           "opensim_version": osim.GetVersion(), "models": []}
    osim.Logger.setLevelString("error")
    for name in MODELS:
        model = osim.Model(os.path.join(ROOT, name))
        state = model.initSystem()
        coords = list(model.getCoordinateSet())
        rng = random.Random(name)
        poses = []
        for k in range(4):
            q = []
            for c in coords:
                d = c.getDefaultValue()
                if k == 0:
                    v = d
                else:
                    w = 1.2 if c.getMotionType() == 1 else 0.3
                    lo = max(c.getRangeMin(), d - w)
                    hi = min(c.getRangeMax(), d + w)
                    v = rng.uniform(lo, hi) if hi > lo else d
                q.append(v)
            for c, v in zip(coords, q):
                # A locked coordinate keeps its value under setValue: unlock it first.
                c.setLocked(state, False)
                c.setValue(state, v, False)
            assert all(c.getValue(state) == v for c, v in zip(coords, q)), name
            model.realizePosition(state)
            poses.append({"q": q, "bodies": pose(model, state)})
        out["models"].append({
            "file": name,
            "coordinates": [c.getName() for c in coords],
            "motion_types": [str(c.getMotionType()) for c in coords],
            "bodies": [b.getName() for b in model.getBodySet()],
            "poses": poses,
        })
    json.dump(out, sys.stdout, indent=None, separators=(",", ":"))
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
