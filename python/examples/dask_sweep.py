"""A forward-study grid (abductor strength × crutch load) on a Dask cluster, against one
process. A LocalCluster here; on a lab's cluster pass its scheduler address instead.

Run: pip install ./python[dask] && python python/examples/dask_sweep.py [workers]
"""
import os
import sys
import time

import numpy as np
from dask.distributed import Client, LocalCluster

from gait_dyn import gait


def run_case(strength, load):
    """One forward run; returns the measures (the full result dict would pickle as well)."""
    # The model's own inverse dynamics as the baseline, over the whole single support (no stop
    # at toe strike): each weakness and crutch load is a deviation from normal gait.
    r = gait.forward_run(abductor_strength=strength, crutch_load=load, crutch_angle=0.0,
                         torque_mode="inverse_dynamics", stop_at_toe_strike=False,
                         pelvis_min_height=None, label=f"{strength:.2f} strength, {load:.2f} BW")
    m = r["metrics"]
    return strength, load, r["stop"], r["t_end"], m["obliquity_range_rad"], m["work_j"]


def main():
    workers = int(sys.argv[1]) if len(sys.argv) > 1 else os.cpu_count()
    grid = [(s, f) for s in np.linspace(0.0, 1.0, 6) for f in (0.0, 0.1, 0.2, 0.3)]

    t0 = time.perf_counter()
    serial = [run_case(s, f) for s, f in grid]
    t_serial = time.perf_counter() - t0

    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True) as cluster, \
            Client(cluster) as client:
        client.submit(run_case, 1.0, 0.0).result()  # start the workers and import gait_dyn
        t0 = time.perf_counter()
        futures = [client.submit(run_case, s, f, pure=False) for s, f in grid]
        distributed = client.gather(futures)
        t_dask = time.perf_counter() - t0

    assert distributed == serial, "the cluster's results differ from the serial ones"
    print("strength  crutch %BW  stop                   t_end s  obliquity range rad  work J")
    for s, f, stop, t_end, obl, work in distributed:
        print(f"{s:8.2f}  {100 * f:10.0f}  {stop:21s}  {t_end:7.3f}  {obl:19.4f}  {work:6.1f}")
    print(f"\n{len(grid)} runs: one process {t_serial:.2f} s, Dask with {workers} workers "
          f"{t_dask:.2f} s, speed-up {t_serial / t_dask:.2f}× "
          f"(load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores)")


if __name__ == "__main__":
    main()
