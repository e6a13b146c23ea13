"""Does OpenSim 4.6's inverse dynamics keep the power identity on a model?

For a state (q, u) with u̇ = 0 and gravity, the velocity part of the generalized forces,
C(q, u)·u = τ(q, u, 0) − τ(q, 0, 0), must satisfy uᵀ·C·u = ½·uᵀ·Ṁ·u (Ṁ along u; the mass
matrix's skew part does no work). This prints both sides with OpenSim's own
InverseDynamicsSolver and Simbody's calcM (Ṁ by central differences, h = 1e-6) at one state:
q = default + 0.1·sin(k), u = 0.5·cos(k) (k the tree index). Used in docs/opensim.md for the
Rajagopal models, whose walker_knee rotates about axes given as SimmSplines of the knee angle.

    python power_check.py tests/data/opensim/models/Rajagopal2016.osim
"""

import math
import sys

import numpy as np
import opensim as osim

osim.Logger.setLevelString("error")
m = osim.Model(sys.argv[1])
for i in range(m.getForceSet().getSize()):
    m.getForceSet().get(i).set_appliesForce(False)
s = m.initSystem()
arr = m.getCoordinateNamesInMultibodyTreeOrder()
names = [arr.getElt(i) for i in range(arr.size())]
coords = [m.getCoordinateSet().get(nm) for nm in names]
n = s.getNU()
q = np.array([c.getDefaultValue() + 0.1 * math.sin(k) for k, c in enumerate(coords)])
u = np.array([0.5 * math.cos(k) for k in range(n)])


def tau(speeds):
    for i in range(n):
        s.updQ().set(i, q[i])
        s.updU().set(i, speeds[i])
    m.realizeVelocity(s)
    t = osim.InverseDynamicsSolver(m).solve(s, osim.Vector(n, 0.0))
    return np.array([t.get(i) for i in range(n)])


def mass_matrix(qx):
    for i in range(n):
        s.updQ().set(i, qx[i])
    m.realizePosition(s)
    mm = osim.Matrix(n, n)
    m.getMatterSubsystem().calcM(s, mm)
    return np.array([[mm.get(i, j) for j in range(n)] for i in range(n)])


h = 1e-6
mdot = (mass_matrix(q + h * u) - mass_matrix(q - h * u)) / (2 * h)
lhs = u @ (tau(u) - tau(np.zeros(n)))
rhs = 0.5 * u @ mdot @ u
print(f"{sys.argv[1]}: u.C.u = {lhs:.9f}, 0.5 u.Mdot.u = {rhs:.9f}, relative gap {abs(lhs - rhs) / abs(rhs):.2e}")
