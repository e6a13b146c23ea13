"""OpenSim 4.6 references for joints whose generalized speeds are the angular velocity
(BallJoint, FreeJoint: Simbody's Ball and Free mobilizers with OpenSim's Euler angles), for
tests/opensim_pointwise.rs and tests/opensim_id.rs.

- Builds tests/data/opensim/ball_free.osim with OpenSim's API: a FreeJoint from ground (offset
  and rotated frames on both sides), a BallJoint below it, a PinJoint below that.
- Pointwise (pointwise.py's `reference`: InverseDynamicsSolver with u and u̇ set directly through
  Coordinate::setSpeedValue, so the json's "qdot"/"qddot" of a Ball/Free coordinate are its u,
  u̇; calcM; body poses) on ball_free.osim and on the public bouncing_block.osim
  (opensim-models commit 20a888b9, Models/BouncingBlock/, copied to
  tests/data/opensim/models/): tests/data/opensim/{ball_free,bouncing_block}_pointwise.json.
- The ID tool on both with id_models.py's synthetic motion (id_models.run):
  tests/data/opensim/id/models/{ball_free,bouncing_block}_*. The tool puts each coordinate's
  spline derivative into its u and the second derivative into u̇ (InverseDynamicsSolver::solve
  with coordinatesToSpeedsIndexMap), also for these joints.

Run from this folder: /path/to/python-with-opensim angular_velocity.py
"""

import os

import opensim as osim

import id_models
import pointwise
from common import OUT, quiet

V = osim.Vec3


def ball_free(path):
    m = osim.Model()
    m.setName("ball_free")
    m.setGravity(V(0, -9.80665, 0))
    pelvis = osim.Body("pelvis", 10.0, V(0.02, -0.05, 0.01),
                       osim.Inertia(0.1, 0.08, 0.09, 0.004, -0.002, 0.003))
    torso = osim.Body("torso", 20.0, V(0.0, 0.3, 0.02),
                      osim.Inertia(0.6, 0.3, 0.5, 0.01, 0.0, -0.02))
    arm = osim.Body("arm", 2.0, V(0.0, -0.15, 0.01), osim.Inertia(0.02, 0.004, 0.018))
    for b in (pelvis, torso, arm):
        m.addBody(b)
    free = osim.FreeJoint("free", m.getGround(), V(0.1, 0.9, -0.2), V(0.1, -0.2, 0.3),
                          pelvis, V(0.0, 0.05, 0.01), V(-0.1, 0.2, 0.05))
    ball = osim.BallJoint("lumbar", pelvis, V(0.0, 0.1, 0.0), V(0.2, 0.0, -0.1),
                          torso, V(0.0, -0.02, 0.01), V(0.0, 0.3, 0.0))
    pin = osim.PinJoint("shoulder", torso, V(0.2, 0.45, 0.0), V(0.0, 0.0, 0.3),
                        arm, V(0.0, 0.02, 0.0), V(0.0, 0.0, 0.0))
    names = [("free", ["pelvis_rx", "pelvis_ry", "pelvis_rz", "pelvis_tx", "pelvis_ty",
                       "pelvis_tz"]),
             ("lumbar", ["lumbar_rx", "lumbar_ry", "lumbar_rz"]),
             ("shoulder", ["shoulder_rz"])]
    for j, (_, cn) in zip((free, ball, pin), names):
        for k, n in enumerate(cn):
            c = j.upd_coordinates(k)
            c.setName(n)
            lim = 1.2 if "_r" in n else 2.0
            c.setRangeMin(-lim)
            c.setRangeMax(lim)
        m.addJoint(j)
    m.finalizeConnections()
    m.printToXML(path)
    return path


def main():
    quiet()
    bf = ball_free(os.path.join(OUT, "ball_free.osim"))
    bb = os.path.join(OUT, "models", "bouncing_block.osim")
    pointwise.reference("ball_free", bf, "arm",
                        {"force_in_ground": [4.0, -15.0, 2.5], "point_in_body": [0.01, -0.2, 0.03],
                         "torque_in_ground": [0.3, -0.1, 0.2]})
    pointwise.reference("bouncing_block", bb, "link2",
                        {"force_in_ground": [-3.0, 25.0, 1.0], "point_in_body": [0.0, -0.1, 0.02],
                         "torque_in_ground": [0.1, 0.2, -0.4]})
    os.makedirs(id_models.DIR, exist_ok=True)
    for f in (bf, bb):
        id_models.run(f)


if __name__ == "__main__":
    main()
