"""OpenSim 4.6's InverseDynamicsTool on each public model of tests/data/opensim/models/ (and
arm26), for tests/opensim_id.rs: a synthetic motion per model, no external loads, every force
excluded ('All'), no filter, so that what is compared is the model (joints, coordinate order,
gravity, inertias) under OpenSim's whole tool.

Writes tests/data/opensim/id/models/<model>_motion.mot (every coordinate: its default value plus
a smooth excursion of 15 % of its range, radians / metres, inDegrees=no, 41 rows over 0.4 s),
<model>_setup.xml and OpenSim's result <model>_opensim46.sto. A model OpenSim itself cannot run
is reported and skipped.
"""

import math
import os

import opensim as osim

from common import OUT, OPENSIM_VERSION, quiet

SCRIPT = "id_models.py"
MODELS = os.path.join(OUT, "models")
DIR = os.path.join(OUT, "id", "models")
FILES = [
    os.path.join(OUT, "arm26.osim"),
    *sorted(os.path.join(MODELS, f) for f in os.listdir(MODELS) if f.endswith(".osim")),
]


def motion(model, path):
    coords = model.getCoordinateSet()
    names, cols = [], []
    times = [0.01 * i for i in range(41)]
    for k in range(coords.getSize()):
        c = coords.get(k)
        lo, hi = c.getRangeMin(), c.getRangeMax()
        span = hi - lo if math.isfinite(hi - lo) and hi > lo else 1.0
        amp = 0.15 * min(span, 2.0)
        d = c.getDefaultValue()
        phase = 0.7 * k
        names.append(c.getName())
        cols.append([d + amp * math.sin(2 * math.pi * 2.0 * t + phase) for t in times])
    with open(path, "w") as f:
        f.write(f"synthetic motion\nversion=1\nnRows={len(times)}\nnColumns={len(names) + 1}\n")
        f.write("inDegrees=no\nendheader\n")
        f.write("\t".join(["time"] + names) + "\n")
        for i, t in enumerate(times):
            f.write("\t".join(f"{v:.10f}" for v in [t] + [c[i] for c in cols]) + "\n")


def run(file):
    """Writes the motion and setup for one model, runs OpenSim's tool on them."""
    name = os.path.splitext(os.path.basename(file))[0]
    model = osim.Model(file)
    model.initSystem()
    mot = os.path.join(DIR, f"{name}_motion.mot")
    motion(model, mot)
    setup = os.path.join(DIR, f"{name}_setup.xml")
    with open(setup, "w") as f:
        f.write(f"""<?xml version="1.0" encoding="UTF-8"?>
<!-- Made by tests/reference/opensim/{SCRIPT} ({OPENSIM_VERSION}). -->
<OpenSimDocument Version="40000">
\t<InverseDynamicsTool name="{name}">
\t\t<results_directory>.</results_directory>
\t\t<model_file>{os.path.relpath(file, DIR)}</model_file>
\t\t<forces_to_exclude>All</forces_to_exclude>
\t\t<coordinates_file>{name}_motion.mot</coordinates_file>
\t\t<lowpass_cutoff_frequency_for_coordinates>-1</lowpass_cutoff_frequency_for_coordinates>
\t\t<output_gen_force_file>{name}_opensim46.sto</output_gen_force_file>
\t</InverseDynamicsTool>
</OpenSimDocument>
""")
    cwd = os.getcwd()
    os.chdir(DIR)
    try:
        ok = osim.InverseDynamicsTool(setup).run()
    except Exception as e:  # noqa: BLE001 - report and go on
        ok = False
        print(f"{name}: OpenSim failed: {e}")
    finally:
        os.chdir(cwd)
    print(f"{name}: {'ok' if ok else 'FAILED'}")
    log = os.path.join(DIR, "opensim.log")
    if os.path.exists(log):
        os.remove(log)


def main():
    quiet()
    os.makedirs(DIR, exist_ok=True)
    for file in FILES:
        run(file)


if __name__ == "__main__":
    main()
