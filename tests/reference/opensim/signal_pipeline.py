"""OpenSim 4.6's inverse-dynamics signal pipeline on the gait2354 trial, step by step.

Mirrors `InverseDynamicsTool::run()` (opensim-core, OpenSim/Tools/InverseDynamicsTool.cpp) with
OpenSim's own classes, and writes every intermediate result to tests/data/opensim/:

  gait2354_padded.csv     Storage(ik).pad(N/2)                   (degrees, metres)
  gait2354_resampled.csv  the padded storage after Storage::resample(dt_min, 5), unfiltered
  gait2354_filtered.csv   the padded storage after Storage::lowpassIIR(6) (resample inside)
  gait2354_q.csv, _qdot.csv, _qddot.csv
                          GCVSplineSet(5, filtered-in-radians) and its first two derivatives at
                          the ID tool's frame times (rad, rad/s, rad/s^2; m, m/s, m/s^2)
  gait2354_spline_offgrid.csv
                          the same splines (value, 1st, 2nd derivative) at 25 times between knots
  gait2354_grf.csv        each ExternalForce's force, point and torque at the frame times,
                          from ExternalForce::getForceAtTime/getPointAtTime/getTorqueAtTime
  gait2354_grf_offgrid.csv
                          the same at 40 times that are not data rows

Finally it checks the reproduction: the generalized forces from InverseDynamicsSolver at these
q, q', q'' (model with the trial's ExternalLoads, muscles disabled) against the shipped
data/opensim_gait2354/inverse_dynamics_opensim46.sto, and against a fresh InverseDynamicsTool run.
"""

import os
import random
import tempfile

import numpy as np
import opensim as osim

from common import DATA, quiet, write_csv

SCRIPT = "signal_pipeline.py"
IK = os.path.join(DATA, "subject01_walk1_ik.mot")
GRF_XML = os.path.join(DATA, "subject01_walk1_grf.xml")
MODEL = os.path.join(DATA, "subject01_simbody.osim")
SETUP = os.path.join(DATA, "subject01_Setup_InverseDynamics.xml")
T0, T1, CUTOFF = 0.4, 1.6, 6.0


def storage_rows(sto):
    """Time and data of every row, read from the StateVectors (Storage::getDataColumn by name
    starts at time 0 and would drop the padded rows before it)."""
    labels = [sto.getColumnLabels().get(i) for i in range(sto.getColumnLabels().getSize())]
    rows = []
    for i in range(sto.getSize()):
        vec = sto.getStateVector(i)
        data = vec.getData()
        assert data.size() == len(labels) - 1
        rows.append([vec.getTime()] + [data.get(j) for j in range(data.size())])
    return labels, rows


def main():
    quiet()
    n_rows = osim.Storage(IK).getSize()

    # Step 2: pad by N/2 rows (integer division) at each end, odd reflection.
    padded = osim.Storage(IK)
    padded.pad(padded.getSize() // 2)
    labels, rows = storage_rows(padded)
    write_csv("gait2354_padded.csv", SCRIPT,
              f"Storage('{os.path.basename(IK)}').pad({n_rows // 2}): the ID tool's step 2 "
              "(degrees for rotations, as in the file)", labels, rows)

    # Step 3 alone: Storage::lowpassIIR resamples (quintic GCVSplineSet, step dt_min) when the
    # mean step exceeds dt_min by more than SimTK::Eps; reproduce that call on its own.
    resampled = osim.Storage(IK)
    resampled.pad(resampled.getSize() // 2)
    dtmin = resampled.getMinTimeStep()
    avg = (resampled.getLastTime() - resampled.getFirstTime()) / (resampled.getSize() - 1)
    assert avg - dtmin > 2.220446049250313e-16, "trial is uniform: no resampling to record"
    resampled.resample(dtmin, 5)
    labels, rows = storage_rows(resampled)
    write_csv("gait2354_resampled.csv", SCRIPT,
              f"the padded storage after Storage::resample(getMinTimeStep()={dtmin!r}, 5): "
              "the ID tool's step 3 (unfiltered, degrees)", labels, rows)

    # Steps 2-4 as the tool does them: pad, then lowpassIIR (which resamples, then filters).
    coords = osim.Storage(IK)
    coords.pad(coords.getSize() // 2)
    coords.lowpassIIR(CUTOFF)
    labels, rows = storage_rows(coords)
    write_csv("gait2354_filtered.csv", SCRIPT,
              f"the padded storage after Storage::lowpassIIR({CUTOFF}): the ID tool's steps 2-4 "
              "(resampled, 3rd-order Butterworth forward and backward; degrees)", labels, rows)

    # Step 5: degrees to radians for rotational coordinates, via the model's SimbodyEngine.
    model = osim.Model(MODEL)
    model.initSystem()
    if coords.isInDegrees():
        model.getSimbodyEngine().convertDegreesToRadians(coords)

    # Step 6: GCVSplineSet(5, coords) at error variance 0.
    splines = osim.GCVSplineSet(5, coords)
    names = [splines.get(i).getName() for i in range(splines.getSize())]

    # Step 7: frames are rows of the resampled grid (Storage::findIndex).
    first, last = coords.getFirstTime(), coords.getLastTime()
    start = coords.findIndex(max(first, T0))
    final = coords.findIndex(min(last, T1))
    times = [coords.getStateVector(start + i).getTime() for i in range(final - start + 1)]
    for order, name, unit in [(0, "q", "rad or m"), (1, "qdot", "rad/s or m/s"),
                              (2, "qddot", "rad/s^2 or m/s^2")]:
        rows = [[t] + [splines.evaluate(j, order, t) for j in range(len(names))] for t in times]
        write_csv(f"gait2354_{name}.csv", SCRIPT,
                  f"derivative {order} of GCVSplineSet(5, filtered storage in radians) at the ID "
                  f"tool's {len(times)} frame times (rows {start}..{final} of the resampled grid); "
                  f"{unit}; the ID tool's steps 5-7", ["time"] + names, rows)

    rng = random.Random(11)
    knots = [coords.getStateVector(i).getTime() for i in range(coords.getSize())]
    off = sorted(knots[i] + rng.random() * (knots[i + 1] - knots[i])
                 for i in rng.sample(range(len(knots) - 1), 25))
    cols = ["time"] + [f"{n}:{d}" for n in names for d in ("value", "d1", "d2")]
    rows = [[t] + [splines.evaluate(j, d, t) for j in range(len(names)) for d in (0, 1, 2)]
                 for t in off]
    write_csv("gait2354_spline_offgrid.csv", SCRIPT,
              "GCVSplineSet(5, filtered storage in radians): value, first and second derivative of "
              "each coordinate at 25 random times between knots", cols, rows)

    # Step 8: the ground reaction forces as each ExternalForce evaluates them.
    loads = osim.ExternalLoads(GRF_XML, True)
    model_l = osim.Model(MODEL)
    model_l.addModelComponent(loads)
    model_l.initSystem()
    efs = [osim.ExternalForce.safeDownCast(loads.get(i)) for i in range(loads.getSize())]

    def grf_row(t):
        row = [t]
        for ef in efs:
            for v in (ef.getForceAtTime(t), ef.getPointAtTime(t), ef.getTorqueAtTime(t)):
                row += [v.get(0), v.get(1), v.get(2)]
        return row

    cols = ["time"] + [f"{ef.getName()}:{what}_{ax}" for ef in efs
                       for what in ("force", "point", "torque") for ax in "xyz"]
    write_csv("gait2354_grf.csv", SCRIPT,
              "ExternalForce::getForceAtTime/getPointAtTime/getTorqueAtTime of each ExternalForce "
              "in subject01_walk1_grf.xml at the ID tool's frame times (GCVSpline degree 3 per "
              "column, error variance 0; N, m, N m; expressed in ground, as the XML says); step 8",
              cols, [grf_row(t) for t in times])
    grf_sto = osim.Storage(os.path.join(DATA, "subject01_walk1_grf.mot"))
    g0, g1 = grf_sto.getFirstTime(), grf_sto.getLastTime()
    off = sorted(g0 + rng.random() * (g1 - g0) for _ in range(40))
    write_csv("gait2354_grf_offgrid.csv", SCRIPT,
              "as gait2354_grf.csv, at 40 random times in the GRF file's range", cols,
              [grf_row(t) for t in off])

    # Check: these q, q', q'' and forces give the tool's output (step 9).
    for f in range(model_l.getForceSet().getSize()):
        force = model_l.getForceSet().get(f)
        if osim.Muscle.safeDownCast(force) is not None:
            force.set_appliesForce(False)
    s = model_l.initSystem()
    arr = model_l.getCoordinateNamesInMultibodyTreeOrder()
    tree_names = [arr.getElt(i) for i in range(arr.size())]
    solver = osim.InverseDynamicsSolver(model_l)
    ours = []
    for t in times:
        s.setTime(t)
        for name in tree_names:
            c = model_l.getCoordinateSet().get(name)
            j = names.index(name)
            c.setValue(s, splines.evaluate(j, 0, t), False)
            c.setSpeedValue(s, splines.evaluate(j, 1, t))
        udot = osim.Vector(s.getNU(), 0.0)
        for k, name in enumerate(tree_names):
            udot.set(k, splines.evaluate(names.index(name), 2, t))
        tau = solver.solve(s, udot)
        ours.append([tau.get(k) for k in range(tau.size())])
    ours = np.array(ours)
    ref = np.loadtxt(os.path.join(DATA, "inverse_dynamics_opensim46.sto"), skiprows=7)
    peak = np.max(np.abs(ref[:, 1:]), axis=0)
    err = np.max(np.abs(ours - ref[:, 1:]), axis=0) / peak
    print(f"vs inverse_dynamics_opensim46.sto: times max diff {np.max(np.abs(ref[:, 0] - times)):.2e}, "
          f"worst column |diff|/peak {err.max():.2e} (the file prints 8 decimals)")

    tool = osim.InverseDynamicsTool(SETUP)
    cwd = os.getcwd()
    os.chdir(DATA)  # the setup names the model relative to itself, and the tool reads it first
    with tempfile.TemporaryDirectory() as tmp:
        tool.setResultsDir(tmp)
        tool.setOutputGenForceFileName("id.sto")
        tool.run()
        fresh = np.loadtxt(os.path.join(tmp, "id.sto"), skiprows=7)
    os.chdir(cwd)
    err = np.max(np.abs(ours - fresh[:, 1:]), axis=0) / peak
    print(f"vs a fresh InverseDynamicsTool run: worst column |diff|/peak {err.max():.2e}")


if __name__ == "__main__":
    main()
