"""Shared helpers for the OpenSim reference scripts (see README.md in this folder).

Every file written here starts with '#' lines that say which OpenSim made it, which script, when,
and what it holds; then one header row of column names; then rows of numbers printed with
`repr` (shortest round-trip form, so a reader recovers the exact doubles).
"""

import datetime
import json
import os

import opensim as osim

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
DATA = os.path.join(REPO, "data", "opensim_gait2354")
OUT = os.path.join(REPO, "tests", "data", "opensim")

# The installed opensim 4.6 wheel reports the opensim-core commit it was built from; its
# dependency pin names the Simbody commit (both are recorded in every file's header).
OPENSIM_VERSION = osim.GetVersionAndDate()
SIMBODY_COMMIT = "80a3f10a6daa26c8aaf18f2c672cf385b227e62c"


def today():
    return datetime.date.today().isoformat()


def header_lines(script, what):
    return [
        f"opensim: {OPENSIM_VERSION} (Python package opensim==4.6 from PyPI; Simbody {SIMBODY_COMMIT})",
        f"script: tests/reference/opensim/{script}",
        f"date: {today()}",
        f"what: {what}",
    ]


def write_csv(name, script, what, columns, rows):
    """Write `rows` (lists of floats) under `columns` to tests/data/opensim/<name>."""
    path = os.path.join(OUT, name)
    with open(path, "w") as f:
        for line in header_lines(script, what):
            f.write("# " + line + "\n")
        f.write(",".join(columns) + "\n")
        for row in rows:
            f.write(",".join(repr(float(v)) for v in row) + "\n")
    print(f"wrote {path} ({len(rows)} rows x {len(columns)} columns)")


def write_json(name, script, what, payload):
    path = os.path.join(OUT, name)
    doc = {
        "opensim": OPENSIM_VERSION,
        "simbody_commit": SIMBODY_COMMIT,
        "script": f"tests/reference/opensim/{script}",
        "date": today(),
        "what": what,
    }
    doc.update(payload)
    with open(path, "w") as f:
        # One line per top-level key and per state keeps the files small and diffable.
        f.write("{\n")
        items = list(doc.items())
        for i, (key, value) in enumerate(items):
            if key == "states":
                f.write(f' "states": [\n')
                f.write(",\n".join("  " + json.dumps(st) for st in value))
                f.write("\n ]")
            else:
                f.write(f" {json.dumps(key)}: {json.dumps(value)}")
            f.write(",\n" if i + 1 < len(items) else "\n")
        f.write("}")
        f.write("\n")
    print(f"wrote {path}")


def quiet():
    osim.Logger.setLevelString("error")
