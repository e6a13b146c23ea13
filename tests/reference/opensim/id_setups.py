"""OpenSim 4.6's InverseDynamicsTool on setups other than the trial's own, for tests/opensim_id.rs.

Writes into tests/data/opensim/id/ one setup XML per case (paths relative to that folder), the
extra input files the cases need, and OpenSim's result `<case>_opensim46.sto`:

  nofilter     no low-pass filter (cutoff -1: no padding, no resampling), time range 0.5-1.3
  lowpass10    cutoff 10 Hz, time range 0.2-2.0: frames in the padded region before and after
               the coordinates file's own rows (OpenSim takes them from the padded grid)
  exclude_all  forces_to_exclude All, cutoff 6, 0.4-1.6 (does 'All' remove the ExternalLoads?)
  bodyframes   coordinates in radians (inDegrees=no) with lumbar_rotation missing (default value,
               speed 0), cutoff 8 Hz, 0.45-1.5; synthetic loads expressed in body frames: a force
               on the torso expressed in the pelvis at a point in the torso, with a torque; a force
               on tibia_r expressed in femur_r at a point given in ground; a torque alone on
               calcn_l expressed in tibia_l
  short_loads  cutoff 6, 0.6-1.0; loads whose data file has 3 rows (OpenSim's piecewise-linear
               functions) and a force with no point (applied at the body origin)

Run from anywhere with the OpenSim 4.6 venv's python (see README.md).
"""

import math
import os
import shutil
import tempfile

import opensim as osim

from common import DATA, OUT, OPENSIM_VERSION, quiet

SCRIPT = "id_setups.py"
ID_DIR = os.path.join(OUT, "id")
REL_DATA = os.path.relpath(DATA, ID_DIR)


def setup_xml(name, coordinates, loads, cutoff, t0, t1, exclude):
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<!-- Made by tests/reference/opensim/{SCRIPT} ({OPENSIM_VERSION}). -->
<OpenSimDocument Version="40000">
\t<InverseDynamicsTool name="{name}">
\t\t<results_directory>.</results_directory>
\t\t<model_file>{REL_DATA}/subject01_simbody.osim</model_file>
\t\t<time_range>{t0} {t1}</time_range>
\t\t<forces_to_exclude>{exclude}</forces_to_exclude>
\t\t<external_loads_file>{loads}</external_loads_file>
\t\t<coordinates_file>{coordinates}</coordinates_file>
\t\t<lowpass_cutoff_frequency_for_coordinates>{cutoff}</lowpass_cutoff_frequency_for_coordinates>
\t\t<output_gen_force_file>{name}_opensim46.sto</output_gen_force_file>
\t</InverseDynamicsTool>
</OpenSimDocument>
"""


def force_xml(name, body, force_in, point_in, force_id, point_id, torque_id):
    return f"""\t\t\t<ExternalForce name="{name}">
\t\t\t\t<applied_to_body>{body}</applied_to_body>
\t\t\t\t<force_expressed_in_body>{force_in}</force_expressed_in_body>
\t\t\t\t<point_expressed_in_body>{point_in}</point_expressed_in_body>
\t\t\t\t<force_identifier>{force_id}</force_identifier>
\t\t\t\t<point_identifier>{point_id}</point_identifier>
\t\t\t\t<torque_identifier>{torque_id}</torque_identifier>
\t\t\t</ExternalForce>
"""


def loads_xml(name, datafile, forces):
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<!-- Made by tests/reference/opensim/{SCRIPT} ({OPENSIM_VERSION}). -->
<OpenSimDocument Version="40000">
\t<ExternalLoads name="{name}">
\t\t<objects>
{''.join(forces)}\t\t</objects>
\t\t<groups />
\t\t<datafile>{datafile}</datafile>
\t</ExternalLoads>
</OpenSimDocument>
"""


def write_mot(path, title, labels, rows, in_degrees):
    with open(path, "w") as f:
        f.write(f"{title}\nversion=1\nnRows={len(rows)}\nnColumns={len(labels)}\n")
        f.write(f"inDegrees={'yes' if in_degrees else 'no'}\nendheader\n")
        f.write("\t".join(labels) + "\n")
        for r in rows:
            f.write("\t".join(f"{v:.10f}" for v in r) + "\n")


def ik_radians_without(path, drop):
    """The trial's IK in radians (rotations; translations kept), one column dropped."""
    sto = osim.Storage(os.path.join(DATA, "subject01_walk1_ik.mot"))
    labels = [sto.getColumnLabels().get(i) for i in range(sto.getColumnLabels().getSize())]
    keep = [j for j, l in enumerate(labels) if l != drop]
    rows = []
    for i in range(sto.getSize()):
        v = sto.getStateVector(i)
        d = [v.getTime()] + [v.getData().get(j) for j in range(v.getData().size())]
        rows.append([d[j] if (j == 0 or labels[j].endswith(("_tx", "_ty", "_tz")))
                     else d[j] * math.pi / 180.0 for j in keep])
    write_mot(path, "coordinates in radians", [labels[j] for j in keep], rows, False)


def synthetic_loads(path, times):
    labels = ["time"]
    for prefix in ["hand_force_v", "hand_force_p", "hand_torque_",
                   "brace_force_v", "brace_force_p", "brace_torque_", "foot_torque_"]:
        labels += [prefix + a for a in "xyz"]
    rows = []
    for t in times:
        s, c = math.sin(3.0 * t), math.cos(2.0 * t)
        rows.append([t,
                     40.0 * s, -25.0 + 10.0 * c, 15.0 * s * c,       # hand force (pelvis frame)
                     0.05 + 0.02 * c, 0.25 + 0.01 * s, -0.1 * s,    # hand point (torso frame)
                     2.0 * c, -1.5 * s, 0.5,                         # hand torque (pelvis frame)
                     -30.0 * c, 20.0 * s, 12.0,                      # brace force (femur_r frame)
                     0.2 + 0.9 * t, 0.4 + 0.05 * s, 0.1 * c,         # brace point (ground)
                     0.0, 0.0, 0.0,                                  # (unused torque columns)
                     3.0 * s, 1.0 + c, -2.0 * s * s])                # foot torque (tibia_l frame)
    write_mot(path, "synthetic loads", labels, rows, False)


def main():
    quiet()
    os.makedirs(ID_DIR, exist_ok=True)
    grf = f"{REL_DATA}/subject01_walk1_grf.xml"
    ik = f"{REL_DATA}/subject01_walk1_ik.mot"
    cases = {
        "nofilter": (ik, grf, -1, 0.5, 1.3, "Muscles"),
        "lowpass10": (ik, grf, 10, 0.2, 2.0, "Muscles"),
        "exclude_all": (ik, grf, 6, 0.4, 1.6, "All"),
        "bodyframes": ("bodyframes_ik_rad.mot", "bodyframes_loads.xml", 8, 0.45, 1.5, "Muscles"),
        "short_loads": (ik, "short_loads.xml", 6, 0.6, 1.0, "Muscles"),
    }
    ik_radians_without(os.path.join(ID_DIR, "bodyframes_ik_rad.mot"), "lumbar_rotation")
    # Uneven steps, as force-plate exports after trimming are not always uniform.
    times = [0.3 + 1.4 * (i / 60.0) + 0.002 * math.sin(i) for i in range(61)]
    synthetic_loads(os.path.join(ID_DIR, "bodyframes_loads.mot"), times)
    with open(os.path.join(ID_DIR, "bodyframes_loads.xml"), "w") as f:
        f.write(loads_xml("bodyframes", "bodyframes_loads.mot", [
            force_xml("hand", "torso", "pelvis", "torso",
                      "hand_force_v", "hand_force_p", "hand_torque_"),
            force_xml("brace", "tibia_r", "femur_r", "ground",
                      "brace_force_v", "brace_force_p", ""),
            force_xml("foot_moment", "calcn_l", "tibia_l", "ground", "", "", "foot_torque_"),
        ]))
    synthetic_loads(os.path.join(ID_DIR, "short_loads.mot"), [0.5, 0.8, 1.1])
    with open(os.path.join(ID_DIR, "short_loads.xml"), "w") as f:
        f.write(loads_xml("short", "short_loads.mot", [
            force_xml("hand", "torso", "ground", "torso",
                      "hand_force_v", "hand_force_p", "hand_torque_"),
            force_xml("origin_push", "femur_l", "femur_l", "ground", "brace_force_v", "", ""),
        ]))
    for name, (coords, loads, cutoff, t0, t1, exclude) in cases.items():
        path = os.path.join(ID_DIR, f"{name}_setup.xml")
        with open(path, "w") as f:
            f.write(setup_xml(name, coords, loads, cutoff, t0, t1, exclude))
        cwd = os.getcwd()
        os.chdir(ID_DIR)  # the tool reads model_file relative to the working directory
        try:
            tool = osim.InverseDynamicsTool(path)
            assert tool.run(), name
        finally:
            os.chdir(cwd)
        out = os.path.join(ID_DIR, f"{name}_opensim46.sto")
        print(f"wrote {out} ({osim.Storage(out).getSize()} frames)")
    for junk in ["opensim.log"]:
        p = os.path.join(ID_DIR, junk)
        if os.path.exists(p):
            os.remove(p)


if __name__ == "__main__":
    main()
