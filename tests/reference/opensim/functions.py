#!/usr/bin/env python3
"""Reference values of OpenSim's TransformAxis functions, for tests/osim_functions.rs.

Each function is written as the XML an .osim file carries, read back by OpenSim itself
(`OpenSimObject.makeObjectFromFile`, so `NaturalCubicSpline` goes through OpenSim's own rename to
`SimmSpline`), and evaluated with `calcValue` and `calcDerivative` (orders 1 and 2) at points
inside the knot range, at every knot, within OpenSim's end tolerance of the end knots, and
outside the range on both sides. Numbers are written with `repr` (shortest round-trip).

Rerun (needs the `opensim` package from PyPI, version 4.6):
    python3 -m venv /tmp/osim && /tmp/osim/bin/pip install opensim==4.6
    /tmp/osim/bin/python tests/reference/opensim/functions.py > tests/data/opensim/functions.json
"""
import json
import math
import os
import sys
import tempfile

import opensim as osim


def nums(v):
    return " ".join(repr(float(a)) for a in v)


def spline_xml(tag, x, y):
    return f"<{tag}><x>{nums(x)}</x><y>{nums(y)}</y></{tag}>"


# (name, xml of the function, knots used to choose evaluation points or None)
CASES = []


def case(name, xml, knots):
    CASES.append((name, xml, knots))


# SimmSpline: 2, 3, 4 and many points (each n takes a different branch of calcCoefficients),
# uneven spacing, and the gait2354 right knee's translation splines as shipped.
case("simm_2", spline_xml("SimmSpline", [-1.0, 2.0], [0.5, -1.25]), [-1.0, 2.0])
case("simm_3", spline_xml("SimmSpline", [0.0, 0.3, 1.1], [1.0, -0.2, 0.7]), [0.0, 0.3, 1.1])
case("simm_4", spline_xml("SimmSpline", [-0.5, 0.1, 0.4, 1.6], [0.0, 0.9, 0.2, -0.4]),
     [-0.5, 0.1, 0.4, 1.6])
kx = [-2.0944, -1.74533, -1.39626, -1.0472, -0.698132, -0.349066, -0.174533, 0.197344,
      0.337395, 0.490178, 1.52146, 2.0944]
ky = [-0.0032, 0.00179, 0.00411, 0.0041, 0.00212, -0.001, -0.0031, -0.005227, -0.005435,
      -0.005574, -0.005435, -0.00525]
case("simm_knee_tx", spline_xml("SimmSpline", kx, ky), kx)
kx2 = [-2.0944, -1.22173, -0.523599, -0.349066, -0.174533, 0.159149, 2.0944]
ky2 = [-0.4226, -0.4082, -0.399, -0.3976, -0.3966, -0.395264, -0.396]
case("simm_knee_ty", spline_xml("SimmSpline", kx2, ky2), kx2)
case("natural_cubic_alias", spline_xml("NaturalCubicSpline", kx2, ky2), kx2)
case("piecewise_linear", spline_xml("PiecewiseLinearFunction", [0.0, 0.5, 0.7, 2.0],
                                    [1.0, -1.0, 0.25, 0.25]), [0.0, 0.5, 0.7, 2.0])
case("piecewise_linear_2", spline_xml("PiecewiseLinearFunction", [-1.0, 3.0], [2.0, 4.0]),
     [-1.0, 3.0])
case("linear", "<LinearFunction><coefficients>-1.7 0.3</coefficients></LinearFunction>", None)
case("constant", "<Constant><value>0.0123</value></Constant>", None)
case("polynomial_3", "<PolynomialFunction><coefficients>0.5 -1.25 2 0.75</coefficients>"
     "</PolynomialFunction>", None)
case("polynomial_5", "<PolynomialFunction><coefficients>-0.01 0.2 0.03 -1.1 0.4 9.5"
     "</coefficients></PolynomialFunction>", None)
case("polynomial_0", "<PolynomialFunction><coefficients>4.25</coefficients>"
     "</PolynomialFunction>", None)
case("multiplier_simm", "<MultiplierFunction><function>" + spline_xml("SimmSpline", kx, ky)
     + "</function><scale>1.14724</scale></MultiplierFunction>", kx)
case("multiplier_linear", "<MultiplierFunction><function><LinearFunction><coefficients>1 0"
     "</coefficients></LinearFunction></function><scale>-0.8</scale></MultiplierFunction>", None)
case("multiplier_nested", "<MultiplierFunction><function><MultiplierFunction><function>"
     + spline_xml("SimmSpline", [0.0, 0.3, 1.1], [1.0, -0.2, 0.7])
     + "</function><scale>2.5</scale></MultiplierFunction></function><scale>0.3</scale>"
     "</MultiplierFunction>", [0.0, 0.3, 1.1])


def points(knots):
    if knots is None:
        return [-3.0, -1.0, -0.25, 0.0, 0.1, 0.5, 1.0, 1.7, 4.0]
    lo, hi = knots[0], knots[-1]
    w = hi - lo
    pts = [lo - 0.5 * w, lo - 1e-3, lo - 1e-13, hi + 1e-13, hi + 1e-3, hi + 0.5 * w]
    pts += list(knots)
    for a, b in zip(knots, knots[1:]):
        pts += [a + 0.25 * (b - a), a + 0.5 * (b - a), a + 0.9 * (b - a)]
    return sorted(pts)


def main():
    out = {
        "generator": "tests/reference/opensim/functions.py",
        "opensim_version": osim.GetVersion() if hasattr(osim, "GetVersion") else osim.__version__,
        "cases": [],
    }
    d1 = osim.StdVectorInt()
    d1.append(0)
    d2 = osim.StdVectorInt()
    d2.append(0)
    d2.append(0)
    with tempfile.TemporaryDirectory() as tmp:
        for name, xml, knots in CASES:
            path = os.path.join(tmp, name + ".xml")
            with open(path, "w") as f:
                f.write(f'<?xml version="1.0" encoding="UTF-8" ?>\n'
                        f'<OpenSimDocument Version="40000">{xml}</OpenSimDocument>\n')
            obj = osim.OpenSimObject.makeObjectFromFile(path)
            fn = osim.Function.safeDownCast(obj)
            xs = points(knots)
            vals, f1, f2 = [], [], []
            for x in xs:
                v = osim.Vector(1, x)
                vals.append(fn.calcValue(v))
                f1.append(fn.calcDerivative(d1, v))
                f2.append(fn.calcDerivative(d2, v))
            for arr in (vals, f1, f2):
                assert all(math.isfinite(a) for a in arr), name
            out["cases"].append({
                "name": name,
                "opensim_type": fn.getConcreteClassName(),
                "xml": xml,
                "x": xs,
                "value": vals,
                "first": f1,
                "second": f2,
            })
    json.dump(out, sys.stdout, indent=1)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
