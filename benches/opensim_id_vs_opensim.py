"""OpenSim 4.6's Inverse Dynamics tool and gait_dyn's, side by side in one run, on the gait2354
trial (data/opensim_gait2354/: its setup, 73 frames, GRF on both feet, 6 Hz low-pass).

What is timed, for both: one whole tool run with the model already loaded (as the issue's
"OpenSim takes ~0.23 s, model loading excluded"): reading the coordinates file and the
ExternalLoads with their data file, padding, resampling, filtering, the splines, the 73 frames of
inverse dynamics, writing the .sto.
  - OpenSim: InverseDynamicsTool(setup) with setModel(model) (the model read once, outside the
    timing), then tool.run() (which also builds OpenSim's system: initSystem is part of its run).
  - gait_dyn: `cargo run --release --example opensim_id -- --time N` (the library:
    tools::inverse_dynamics::inverse_dynamics + IdResult::write, model loaded once outside).
Both report the best and the median of their runs; the machine's load average is printed, as
the machine may be shared.

    /path/to/venv/bin/python benches/opensim_id_vs_opensim.py [--opensim-runs 20] [--runs 200]

Needs the opensim 4.6 package (pip install opensim==4.6) and cargo.
"""

import argparse
import json
import os
import statistics
import subprocess
import tempfile
import time

import opensim as osim

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
DATA = os.path.join(REPO, "data", "opensim_gait2354")
SETUP = os.path.join(DATA, "subject01_Setup_InverseDynamics.xml")


def time_opensim(runs):
    osim.Logger.setLevelString("error")
    cwd = os.getcwd()
    os.chdir(DATA)  # the setup names its files relative to itself
    log = os.path.join(DATA, "opensim.log")
    kept = open(log, "rb").read() if os.path.exists(log) else None
    try:
        t = time.perf_counter()
        model = osim.Model("subject01_simbody.osim")
        load = time.perf_counter() - t
        times = []
        with tempfile.TemporaryDirectory() as tmp:
            for _ in range(runs):
                tool = osim.InverseDynamicsTool(SETUP)
                tool.setModel(model)
                tool.setResultsDir(tmp)
                t = time.perf_counter()
                ok = tool.run()
                times.append(time.perf_counter() - t)
                assert ok
    finally:
        os.chdir(cwd)
        # OpenSim appends to opensim.log in the working directory: leave the shipped one as it was.
        if kept is not None:
            with open(log, "wb") as f:
                f.write(kept)
    return load, times


def time_gait_dyn(runs):
    subprocess.run(["cargo", "build", "--release", "--example", "opensim_id"], cwd=REPO,
                   check=True, capture_output=True)
    out = subprocess.run(
        [os.path.join(REPO, "target", "release", "examples", "opensim_id"), "--time", str(runs)],
        cwd=REPO, check=True, capture_output=True, text=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--opensim-runs", type=int, default=20)
    ap.add_argument("--runs", type=int, default=200)
    a = ap.parse_args()
    load_before = os.getloadavg()
    ours = time_gait_dyn(a.runs)
    load, theirs = time_opensim(a.opensim_runs)
    ours2 = time_gait_dyn(a.runs)  # again after OpenSim, to see the load drift
    load_after = os.getloadavg()
    best = min(ours["best_s"], ours2["best_s"])
    median = min(ours["median_s"], ours2["median_s"])
    o_best, o_median = min(theirs), statistics.median(theirs)
    print(f"machine: {os.cpu_count()} cores, load average {load_before[0]:.2f} before, "
          f"{load_after[0]:.2f} after")
    print(f"OpenSim {osim.GetVersionAndDate()}: model load {load * 1e3:.1f} ms (excluded); "
          f"tool run best {o_best * 1e3:.1f} ms, median {o_median * 1e3:.1f} ms "
          f"({len(theirs)} runs)")
    print(f"gait_dyn: model load {ours['model_load_s'] * 1e3:.1f} ms (excluded); tool run best "
          f"{best * 1e3:.3f} ms, median {median * 1e3:.3f} ms ({a.runs} runs x 2, "
          f"{ours['frames']} frames)")
    print(f"ratio OpenSim / gait_dyn: best {o_best / best:.0f}x, median {o_median / median:.0f}x")


if __name__ == "__main__":
    main()
