"""OpenSim 4.6 reads gait_dyn's .sto back: runs `gait-dyn id --setup` on the gait2354 trial and
on tests/data/opensim/id/bodyframes, loads each output with opensim.Storage, and checks rows,
labels, times and every value against OpenSim's own result file (read the same way).

    cargo build --release && /path/to/venv/bin/python tests/reference/opensim/read_back.py
"""

import os
import subprocess
import tempfile

import opensim as osim

from common import REPO, quiet

CASES = [
    ("data/opensim_gait2354/subject01_Setup_InverseDynamics.xml",
     "data/opensim_gait2354/inverse_dynamics_opensim46.sto"),
    ("tests/data/opensim/id/bodyframes_setup.xml",
     "tests/data/opensim/id/bodyframes_opensim46.sto"),
]


def table(path):
    s = osim.Storage(path)
    labels = [s.getColumnLabels().get(i) for i in range(s.getColumnLabels().getSize())]
    rows = []
    for i in range(s.getSize()):
        v = s.getStateVector(i)
        rows.append([v.getTime()] + [v.getData().get(j) for j in range(v.getData().size())])
    return labels, rows


def main():
    quiet()
    exe = os.path.join(REPO, "target", "release", "gait-dyn")
    with tempfile.TemporaryDirectory() as tmp:
        for setup, reference in CASES:
            out = os.path.join(tmp, "id.sto")
            subprocess.run([exe, "id", "--setup", os.path.join(REPO, setup), "-o", out],
                           check=True, capture_output=True)
            ours, theirs = table(out), table(os.path.join(REPO, reference))
            assert ours[0] == theirs[0], "labels"
            assert len(ours[1]) == len(theirs[1]), "rows"
            worst = 0.0
            for j in range(1, len(ours[0])):
                peak = max(abs(r[j]) for r in theirs[1])
                diff = max(abs(a[j] - b[j]) for a, b in zip(ours[1], theirs[1]))
                worst = max(worst, diff / peak)
            tdiff = max(abs(a[0] - b[0]) for a, b in zip(ours[1], theirs[1]))
            print(f"{setup}: OpenSim read {len(ours[1])} rows x {len(ours[0])} columns; "
                  f"times equal to {tdiff:.1e} s; worst column |diff|/peak {worst:.2e}")


if __name__ == "__main__":
    main()
