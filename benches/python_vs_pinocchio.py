"""gait_dyn's Python bindings against Pinocchio's (`pip install pin`), side by side in one run,
on the same URDF (the gait skeleton with a pelvis inertia, so that ABA is regular).

Run: python benches/python_vs_pinocchio.py [--quick]

Per call: one state, the time of `gait_dyn.rnea(model, q, v, a)` against
`pinocchio.rnea(model, data, q, v, a)` (same for aba, crba), best of 5 repeats. Trajectory:
10,000 states in one `gait_dyn.rnea` call against a Python loop of `pinocchio.rnea`. The joint
orders differ (Pinocchio orders the URDF tree its own way), so the results are compared by
joint name before timing.
"""

import datetime
import os
import pathlib
import platform
import sys
import timeit

import numpy as np

import gait_dyn as gd

try:
    import pinocchio as pin
except ImportError:  # pragma: no cover
    sys.exit("install Pinocchio first: pip install pin")

ROOT = pathlib.Path(__file__).resolve().parents[1]
URDF = ROOT / "urdf" / "gait_skeleton_pelvis_inertia.urdf"
QUICK = "--quick" in sys.argv


def best(f, number):
    return min(timeit.repeat(f, number=number, repeat=5)) / number


def main():
    model = gd.Model.from_urdf(URDF)
    pmodel = pin.buildModelFromUrdf(str(URDF))
    pdata = pmodel.createData()
    # Column k of gait_dyn's vectors is column perm[k] of Pinocchio's.
    pnames = list(pmodel.names)[1:]
    perm = np.array([pnames.index(n) for n in model.joint_names])
    inv = np.argsort(perm)

    rng = np.random.default_rng(1)
    q, v, a = (rng.uniform(-1, 1, model.nv) for _ in range(3))
    pq, pv, pa = q[inv], v[inv], a[inv]
    tau = gd.rnea(model, q, v, a)
    err = {
        "rnea": np.abs(tau - pin.rnea(pmodel, pdata, pq, pv, pa)[perm]).max(),
        "aba": np.abs(gd.aba(model, q, v, tau) - pin.aba(pmodel, pdata, pq, pv, tau[inv])[perm]).max(),
        "crba": np.abs(
            gd.crba(model, q)
            - (lambda M: np.triu(M) + np.triu(M, 1).T)(pin.crba(pmodel, pdata, pq))[np.ix_(perm, perm)]
        ).max(),
    }
    for k, e in err.items():
        assert e < 1e-8, f"{k}: gait_dyn and Pinocchio differ by {e}"

    n = 20_000 if QUICK else 200_000
    ptau = tau[inv]
    rows = [
        ("rnea", lambda: gd.rnea(model, q, v, a), lambda: pin.rnea(pmodel, pdata, pq, pv, pa)),
        ("aba", lambda: gd.aba(model, q, v, tau), lambda: pin.aba(pmodel, pdata, pq, pv, ptau)),
        ("crba", lambda: gd.crba(model, q), lambda: pin.crba(pmodel, pdata, pq)),
    ]
    load = os.getloadavg()
    print(f"# {datetime.datetime.now():%Y-%m-%d %H:%M}, {platform.processor() or platform.machine()}, "
          f"{os.cpu_count()} cores, load average {load[0]:.1f} {load[1]:.1f} {load[2]:.1f}")
    print(f"# gait_dyn {gd.__version__}, pinocchio {pin.__version__}, numpy {np.__version__}, "
          f"Python {platform.python_version()}; max |difference| " +
          ", ".join(f"{k} {e:.1e}" for k, e in err.items()))
    print("| per call (one state, 12 DOF) | gait_dyn | pinocchio | ratio |")
    print("|---|---|---|---|")
    for name, ours, theirs in rows:
        t_ours, t_pin = best(ours, n), best(theirs, n)
        print(f"| {name} | {t_ours * 1e6:.2f} µs | {t_pin * 1e6:.2f} µs | {t_pin / t_ours:.2f}× |")

    N = 10_000
    Q, V, A = (rng.uniform(-1, 1, (N, model.nv)) for _ in range(3))
    PQ, PV, PA = Q[:, inv], V[:, inv], A[:, inv]
    batch = gd.rnea(model, Q, V, A)
    loop = np.array([pin.rnea(pmodel, pdata, PQ[i], PV[i], PA[i]) for i in range(N)])[:, perm]
    assert np.abs(batch - loop).max() < 1e-8
    reps = 3 if QUICK else 10
    t_batch = best(lambda: gd.rnea(model, Q, V, A), reps)
    t_loop = best(lambda: [pin.rnea(pmodel, pdata, PQ[i], PV[i], PA[i]) for i in range(N)], 1 if QUICK else 3)
    t_gloop = best(lambda: [gd.rnea(model, Q[i], V[i], A[i]) for i in range(N)], 1 if QUICK else 3)
    print()
    print(f"| 10,000 states, rnea | time | vs Pinocchio loop |")
    print("|---|---|---|")
    print(f"| gait_dyn, one call (N, nv) | {t_batch * 1e3:.2f} ms | {t_loop / t_batch:.1f}× |")
    print(f"| gait_dyn, Python loop | {t_gloop * 1e3:.2f} ms | {t_loop / t_gloop:.1f}× |")
    print(f"| pinocchio, Python loop | {t_loop * 1e3:.2f} ms | 1× |")


if __name__ == "__main__":
    main()
