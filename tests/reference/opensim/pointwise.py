"""Pointwise OpenSim 4.6 references for the engine: generalized forces and mass matrix at states.

For each model (gait2354 from data/opensim_gait2354/, a double pendulum built here with
OpenSim's API and saved as tests/data/opensim/double_pendulum.osim, and arm26 from
opensim-org/opensim-models commit 20a888b9655e73fb84963d6e03eee3752cf6074b, copied to
tests/data/opensim/arm26.osim) this writes tests/data/opensim/<model>_pointwise.json with:

- the coordinates in the model's CoordinateSet order (name, motion type, range, default) and,
  for each, its index in the multibody-tree order (the order of Simbody's q and u vectors, of
  InverseDynamicsSolver's output and of the ID tool's columns);
- the bodies (name, mass);
- at ~10 random states (q uniform within each coordinate's range, q' in [-2, 2], q'' in
  [-10, 10]; for gait2354 also at 3 frames of the trial, with q, q', q'' from
  gait2354_q/qdot/qddot.csv): q, q', q'' in model coordinate order; the generalized forces from
  InverseDynamicsSolver.solve(state, udot) with gravity and no other force ("tau_gravity"), and
  with gravity plus one constant PrescribedForce ("tau_external": a point force and a free
  torque, both in ground, the point fixed in the body), in tree order; Simbody's mass matrix
  (SimbodyMatterSubsystem::calcM, tree order, row-major); each body's origin in ground and its
  rotation (row-major, body to ground).

Forces of the model file (muscles) are disabled, as the ID tool's forces_to_exclude does; gravity
stays on; constraints are ignored (InverseDynamicsSolver ignores them); q is set without
assembling.
"""

import csv
import os
import random

import opensim as osim

from common import DATA, OUT, quiet, write_json

SCRIPT = "pointwise.py"
MOTION = {1: "rotational", 2: "translational", 3: "coupled"}


def double_pendulum(path):
    """Two links hanging from ground by PinJoints about z, written as an .osim."""
    m = osim.Model()
    m.setName("double_pendulum")
    m.setGravity(osim.Vec3(0, -9.80665, 0))
    upper = osim.Body("upper", 1.5, osim.Vec3(0, -0.3, 0), osim.Inertia(0.05, 0.01, 0.045))
    lower = osim.Body("lower", 0.8, osim.Vec3(0.01, -0.25, 0.0),
                      osim.Inertia(0.02, 0.004, 0.018, 0.001, 0.0, 0.0))
    m.addBody(upper)
    m.addBody(lower)
    j1 = osim.PinJoint("shoulder", m.getGround(), osim.Vec3(0, 1.0, 0), osim.Vec3(0, 0, 0),
                       upper, osim.Vec3(0, 0, 0), osim.Vec3(0, 0, 0))
    j2 = osim.PinJoint("elbow", upper, osim.Vec3(0, -0.6, 0), osim.Vec3(0, 0, 0.2),
                       lower, osim.Vec3(0, 0.05, 0), osim.Vec3(0.1, 0, 0))
    j1.updCoordinate().setName("q1")
    j2.updCoordinate().setName("q2")
    for j, lim in ((j1, 3.14159), (j2, 2.5)):
        j.updCoordinate().setRangeMin(-lim)
        j.updCoordinate().setRangeMax(lim)
    m.addJoint(j1)
    m.addJoint(j2)
    m.finalizeConnections()
    m.printToXML(path)
    return path


def load(path, force_body, force):
    """The model with its own forces disabled and, if force_body, one PrescribedForce added."""
    m = osim.Model(path)
    for i in range(m.getForceSet().getSize()):
        m.getForceSet().get(i).set_appliesForce(False)
    if force_body is not None:
        pf = osim.PrescribedForce("probe", m.getBodySet().get(force_body))
        pf.set_forceIsGlobal(True)
        pf.set_pointIsGlobal(False)
        fx, fy, fz = force["force_in_ground"]
        px, py, pz = force["point_in_body"]
        tx, ty, tz = force["torque_in_ground"]
        pf.setForceFunctions(osim.Constant(fx), osim.Constant(fy), osim.Constant(fz))
        pf.setPointFunctions(osim.Constant(px), osim.Constant(py), osim.Constant(pz))
        pf.setTorqueFunctions(osim.Constant(tx), osim.Constant(ty), osim.Constant(tz))
        m.addForce(pf)
    s = m.initSystem()
    return m, s


def tree_order(m):
    arr = m.getCoordinateNamesInMultibodyTreeOrder()
    return [arr.getElt(i) for i in range(arr.size())]


def set_state(m, s, names, q, qd):
    cs = m.getCoordinateSet()
    for name, v, w in zip(names, q, qd):
        c = cs.get(name)
        c.setValue(s, v, False)
        c.setSpeedValue(s, w)


def solve(m, s, names, tree, q, qd, qdd):
    set_state(m, s, names, q, qd)
    udot = osim.Vector(s.getNU(), 0.0)
    for k, name in enumerate(tree):
        udot.set(k, qdd[names.index(name)])
    tau = osim.InverseDynamicsSolver(m).solve(s, udot)
    return [tau.get(k) for k in range(tau.size())]


def reference(label, path, force_body, force, extra_states=()):
    quiet()
    mg, sg = load(path, None, None)
    mf, sf = load(path, force_body, force)
    cs = mg.getCoordinateSet()
    names = [cs.get(i).getName() for i in range(cs.getSize())]
    tree = tree_order(mg)
    nu = sg.getNU()
    # Simbody's Ball and Free mobilizers keep a fourth q slot, unused with Euler angles: one u
    # per coordinate, not always one q.
    assert nu == len(names), "every coordinate one u"

    # The u index of each coordinate, found from the state itself (not assumed).
    q_index = []
    for name in names:
        for other in names:
            cs.get(other).setSpeedValue(sg, 0.0)
        cs.get(name).setSpeedValue(sg, 0.125)
        hits = [k for k in range(nu) if sg.getU().get(k) == 0.125]
        assert len(hits) == 1
        q_index.append(hits[0])
    assert [tree[k] for k in q_index] == names, "tree order = Simbody's u order"

    coords = []
    for i, name in enumerate(names):
        c = cs.get(i)
        coords.append({
            "name": name,
            "motion_type": MOTION[c.getMotionType()],
            "range": [c.getRangeMin(), c.getRangeMax()],
            "default_value": c.getDefaultValue(),
            "tree_index": q_index[i],
        })
    bodies = [{"name": mg.getBodySet().get(i).getName(), "mass": mg.getBodySet().get(i).getMass()}
              for i in range(mg.getBodySet().getSize())]

    rng = random.Random(2354 if label == "gait2354" else len(label))
    states = []
    for k in range(10):
        q = [rng.uniform(*c["range"]) for c in coords]
        qd = [rng.uniform(-2.0, 2.0) for _ in coords]
        qdd = [rng.uniform(-10.0, 10.0) for _ in coords]
        states.append({"origin": f"random {k}", "time": 0.0, "q": q, "qdot": qd, "qddot": qdd})
    states.extend(extra_states)

    for st in states:
        for s_ in (sg, sf):
            s_.setTime(st["time"])
        st["tau_gravity"] = solve(mg, sg, names, tree, st["q"], st["qdot"], st["qddot"])
        st["tau_external"] = solve(mf, sf, names, tree, st["q"], st["qdot"], st["qddot"])
        set_state(mg, sg, names, st["q"], st["qdot"])
        mg.realizeDynamics(sg)
        mmat = osim.Matrix()
        mg.getMatterSubsystem().calcM(sg, mmat)
        st["mass_matrix"] = [[mmat.get(r, c) for c in range(nu)] for r in range(nu)]
        poses = {}
        for b in range(mg.getBodySet().getSize()):
            body = mg.getBodySet().get(b)
            x = body.getTransformInGround(sg)
            p, rot = x.p(), x.R()
            poses[body.getName()] = {
                "origin_in_ground": [p.get(i) for i in range(3)],
                "rotation_body_to_ground": [[rot.get(r, c) for c in range(3)] for r in range(3)],
            }
        st["body_poses"] = poses

    write_json(f"{label}_pointwise.json", SCRIPT,
               f"InverseDynamicsSolver generalized forces (gravity on, model forces disabled; "
               f"with and without one PrescribedForce) and SimbodyMatterSubsystem::calcM for "
               f"{os.path.basename(path)} at {len(states)} states; q, qdot, qddot in the model's "
               f"coordinate order, tau and mass_matrix in multibody-tree order (coordinates[i]."
               f"tree_index gives the position of coordinate i); rad, m, N m, N",
               {
                   "model_file": os.path.relpath(path, os.path.join(OUT, "..", "..", "..")),
                   "gravity": [mg.getGravity().get(i) for i in range(3)],
                   "coordinates": coords,
                   "tree_order": tree,
                   "bodies": bodies,
                   "external_force": dict(force, body=mg.getBodySet().get(force_body).getName()),
                   "states": states,
               })


def trial_frames(indices):
    """q, q', q'' of the trial at the given frames, from signal_pipeline.py's outputs."""
    def read(name):
        with open(os.path.join(OUT, f"gait2354_{name}.csv")) as f:
            rows = list(csv.reader(line for line in f if not line.startswith("#")))
        return rows[0], [[float(v) for v in r] for r in rows[1:]]

    (cols, q), (_, qd), (_, qdd) = read("q"), read("qdot"), read("qddot")
    m = osim.Model(os.path.join(DATA, "subject01_simbody.osim"))
    cs = m.getCoordinateSet()
    names = [cs.get(i).getName() for i in range(cs.getSize())]
    out = []
    for k in indices:
        pick = lambda row: [row[cols.index(n)] for n in names]  # noqa: E731
        out.append({"origin": f"trial frame {k} (gait2354_q.csv row {k})", "time": q[k][0],
                    "q": pick(q[k]), "qdot": pick(qd[k]), "qddot": pick(qdd[k])})
    return out


def main():
    quiet()
    reference("gait2354", os.path.join(DATA, "subject01_simbody.osim"), "calcn_r",
              {"force_in_ground": [35.0, 720.0, -12.0], "point_in_body": [0.12, -0.02, 0.01],
               "torque_in_ground": [0.5, 3.0, -1.5]},
              trial_frames([0, 36, 72]))
    reference("double_pendulum", double_pendulum(os.path.join(OUT, "double_pendulum.osim")),
              "lower", {"force_in_ground": [3.0, -4.0, 1.0], "point_in_body": [0.02, -0.4, 0.01],
                        "torque_in_ground": [0.1, -0.2, 0.3]})
    reference("arm26", os.path.join(OUT, "arm26.osim"), "r_ulna_radius_hand",
              {"force_in_ground": [5.0, -20.0, 2.0], "point_in_body": [0.0, -0.25, 0.02],
               "torque_in_ground": [0.2, 0.1, -0.3]})


if __name__ == "__main__":
    main()
