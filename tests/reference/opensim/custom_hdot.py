"""Why OpenSim 4.6's inverse dynamics differs from the physics on a CustomJoint with several
coordinate-driven rotations (Rajagopal's walker_knee), measured with OpenSim's own classes.

    cd tests/reference/opensim
    /path/to/venv/bin/python custom_hdot.py        (the venv of README.md: opensim==4.6, numpy)

It takes about ten seconds; rerun it only to regenerate or extend the files below.

Writes, in tests/data/opensim/hdot/:
  synthetic_custom.osim          a one-body model built here with the opensim API: a CustomJoint
                                 of one coordinate whose three rotations are nonlinear
                                 (polynomial) functions of it;
  synthetic_custom_hdot.json     the states and forces below for that model;
  mapping_<tag>.osim, mapping_<tag>_hdot.json
                                 one-body models whose rotations are driven by different
                                 coordinates or are constants (MAPPINGS below): OpenSim's
                                 forces, the physics and Simbody's formula by Newton–Euler in
                                 numpy, and whether OpenSim differs (`opensim_differs`);
  rajagopal2016_hdot.json        the same for tests/data/opensim/models/Rajagopal2016.osim;
  Rajagopal2016_physics.sto, Rajagopal2015_opensense_physics.sto
                                 OpenSim's tool results of tests/data/opensim/id/models/ (by
                                 id_models.py) minus Simbody's error at each frame;
and prints the comparisons (the numbers docs/opensim.md quotes).

Simbody's `MobilizedBody::FunctionBasedImpl::CacheInfo::buildHdot` (Simbody/src/
MobilizedBodyImpl.h, the mobilizer behind every OpenSim CustomJoint) computes the angular part
of Ḣ as Ẇ·Fq + W·Ḟq with W = [a₁, R₁a₂, R₁R₂a₃] (the rotation axes in F) and

    Ẇ = [0, V₁ × W₂, V₂ × W₃],   V₁ = H_ω·(u₀, 0, …),   V₂ = H_ω·(u with u₂ = 0 when n > 2),

i.e. with the angular velocity of *mobility* 0 (and of all mobilities but 2). The time derivative
of W needs the angular velocity of the first *rotation* (ω₁ = a₁θ̇₁) and of the first two
(ω₁₂ = a₁θ̇₁ + W₂θ̇₂). The two agree when rotation i is driven by coordinate i alone (a hip, a
pelvis, gait2392's knee); on walker_knee (one coordinate driving all three rotations) V₁ = V₂ = ω,
and Simbody's bias angular acceleration of the tibia relative to the femur carries the extra
term θ̇₃W₃ × θ̇₂W₂.

Per state (q, u, u̇) each file holds, in OpenSim's multibody-tree (u) order:
  tau_opensim    InverseDynamicsSolver::solve (all forces off; gravity on);
  tau_lagrange   M·u̇ + Ṁu − ∂T/∂q + ∂V/∂q, with M Simbody's calcM (which uses H only), Ṁu and
                 ∂T/∂q (T = ½uᵀMu) by central differences of calcM, ∂V/∂q of calcPotentialEnergy:
                 the physics, independent of any velocity-product code;
  tau_simbody_error  Jᵀ·(I·Δa): the generalized force of the spurious acceleration Δa that
                 Simbody's Ẇ adds (this script's numpy port of buildHdot minus the true Ẇ),
                 J Simbody's system Jacobian, I the bodies' inertias;
  fd_error       the largest change of tau_lagrange between difference steps h and h/2
                 (its accuracy).
So tau_opensim − tau_simbody_error must equal tau_lagrange (printed: it does, to the differences'
accuracy, a few 1e-9 N·m on Rajagopal), and a correct inverse dynamics must give tau_lagrange.
The printout also compares Simbody's own Jacobian bias (calcBiasForSystemJacobian, J̇u as Simbody computes it) with the time derivative of
its own Jacobian J(q(t))·u by differences: they differ on the bodies below the knee by exactly the
predicted Δa.
"""

import math
import os

import numpy as np
import opensim as osim

from common import OPENSIM_VERSION, OUT, SIMBODY_COMMIT, quiet, today

SCRIPT = "custom_hdot.py"
DIR = os.path.join(OUT, "hdot")


def vec3(v):
    return np.array([v.get(i) for i in range(3)])


def mat33(r):
    m = r.asMat33()
    return np.array([[m.get(i, j) for j in range(3)] for i in range(3)])


def rot(axis, angle):
    """Simbody's Rotation(angle, UnitVec3): right-handed about the unit axis."""
    a = axis / np.linalg.norm(axis)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k


class Setup:
    """A model with every force off, its state, and the tree facts the formulas need."""

    def __init__(self, model):
        self.m = model
        for i in range(model.getForceSet().getSize()):
            model.getForceSet().get(i).set_appliesForce(False)
        self.s = model.initSystem()
        arr = model.getCoordinateNamesInMultibodyTreeOrder()
        self.names = [arr.getElt(i) for i in range(arr.size())]
        self.coords = [model.getCoordinateSet().get(nm) for nm in self.names]
        self.n = self.s.getNU()
        self.matter = model.getMatterSubsystem()
        bodies = model.getBodySet()
        self.bodies = [bodies.get(i) for i in range(bodies.getSize())]
        # child body -> parent body, through the joints (a body's subtree is what a joint moves)
        self.parent = {}
        for i in range(model.getJointSet().getSize()):
            j = model.getJointSet().get(i)
            self.parent[j.getChildFrame().findBaseFrame().getName()] = (
                j.getParentFrame().findBaseFrame().getName())
        self.custom = []
        for i in range(model.getJointSet().getSize()):
            cj = osim.CustomJoint.safeDownCast(model.getJointSet().get(i))
            if cj is not None:
                self.custom.append(cj)

    def set(self, q, u):
        for i in range(self.n):
            self.s.updQ().set(i, float(q[i]))
            self.s.updU().set(i, float(u[i]))
        self.m.realizeVelocity(self.s)

    def tau(self, q, u, udot):
        self.set(q, u)
        t = osim.InverseDynamicsSolver(self.m).solve(self.s, osim.Vector(list(map(float, udot))))
        return np.array([t.get(i) for i in range(self.n)])

    def mass(self, q):
        self.set(q, np.zeros(self.n))
        mm = osim.Matrix(self.n, self.n)
        self.matter.calcM(self.s, mm)
        return mm.to_numpy()

    def potential(self, q):
        self.set(q, np.zeros(self.n))
        return self.m.calcPotentialEnergy(self.s)

    def jacobian(self, q, u):
        self.set(q, u)
        jm = osim.Matrix()
        self.matter.calcSystemJacobian(self.s, jm)
        bias = osim.Vector()
        self.matter.calcBiasForSystemJacobian(self.s, bias)
        return jm.to_numpy(), np.array([bias.get(i) for i in range(bias.size())])

    def in_subtree(self, body, root):
        while body is not None:
            if body == root:
                return True
            body = self.parent.get(body)
        return False


def hdot_angular(cj, s, u_of, simbody):
    """Ẇ·Fq·u (angular part of Ḣu without the W·Ḟq term) of CustomJoint `cj`, in F.

    `simbody`: Ẇ as buildHdot forms it (V₁, V₂ from masked mobilities); else the true Ẇ.
    """
    st = cj.getSpatialTransform()
    jc = [cj.get_coordinates(k) for k in range(cj.numCoordinates())]
    n = len(jc)
    q = np.array([c.getValue(s) for c in jc])
    u = np.array([u_of(c) for c in jc])
    names = [c.getName() for c in jc]
    fq = np.zeros((3, n))
    theta = np.zeros(3)
    axes = []
    for i in range(3):
        ta = st.getTransformAxis(i)
        axes.append(vec3(ta.getAxis()) / np.linalg.norm(vec3(ta.getAxis())))
        arr = ta.getCoordinateNamesInArray()
        idx = [names.index(arr.get(k)) for k in range(arr.getSize())]
        x = osim.Vector([float(q[k]) for k in idx]) if idx else osim.Vector()
        f = ta.getFunction()
        theta[i] = f.calcValue(x)
        for jj, k in enumerate(idx):
            fq[i, k] = f.calcDerivative(osim.StdVectorInt([jj]), x)
    r1 = rot(axes[0], theta[0])
    r2 = r1 @ rot(axes[1], theta[1])
    w = np.column_stack([axes[0], r1 @ axes[1], r2 @ axes[2]])
    h = w @ fq
    if simbody:
        uv1 = u.copy()
        uv1[1:] = 0.0
        uv2 = u.copy()
        if n > 2:
            uv2[2] = 0.0
        v1, v2 = h @ uv1, h @ uv2
    else:
        rate = fq @ u
        v1 = w[:, 0] * rate[0]
        v2 = v1 + w[:, 1] * rate[1]
    wdot = np.column_stack([np.zeros(3), np.cross(v1, w[:, 1]), np.cross(v2, w[:, 2])])
    return wdot @ fq @ u


def simbody_error(su, q, u):
    """(Δτ, Δa per body): the generalized force and the body accelerations (6 per mobilized body,
    angular then linear at the body origin, in ground) of Simbody's Ẇ minus the true one."""
    su.set(q, u)
    s = su.s
    speed = {c.getName(): c.getSpeedValue(s) for c in su.coords}
    jac, _ = su.jacobian(q, u)
    nb = jac.shape[0] // 6
    da = np.zeros(6 * nb)
    force = np.zeros(6 * nb)
    for cj in su.custom:
        d_f = (hdot_angular(cj, s, lambda c: speed[c.getName()], True)
               - hdot_angular(cj, s, lambda c: speed[c.getName()], False))
        if np.linalg.norm(d_f) == 0.0:
            continue
        alpha = mat33(cj.getParentFrame().getTransformInGround(s).R()) @ d_f
        p_m = vec3(cj.getChildFrame().getPositionInGround(s))
        root = cj.getChildFrame().findBaseFrame().getName()
        for b in su.bodies:
            if not su.in_subtree(b.getName(), root):
                continue
            x = b.getTransformInGround(s)
            r, p = mat33(x.R()), vec3(x.p())
            k = int(b.getMobilizedBodyIndex())
            a_lin = np.cross(alpha, p - p_m)
            da[6 * k:6 * k + 3] += alpha
            da[6 * k + 3:6 * k + 6] += a_lin
            com = r @ vec3(b.getMassCenter())
            inertia = b.getInertia()
            mo, pr = vec3(inertia.getMoments()), vec3(inertia.getProducts())
            i_b = np.array([[mo[0], pr[0], pr[1]], [pr[0], mo[1], pr[2]], [pr[1], pr[2], mo[2]]])
            i_g = r @ i_b @ r.T
            mass = b.getMass()
            a_com = a_lin + np.cross(alpha, com)
            f = mass * a_com
            force[6 * k:6 * k + 3] += i_g @ alpha + np.cross(com, f)
            force[6 * k + 3:6 * k + 6] += f
    return jac.T @ force, da


def lagrange(su, q, u, udot, h):
    """M u̇ + Ṁu − ∂T/∂q + ∂V/∂q by fourth-order central differences of step h."""
    n = su.n

    def d(fun, direction):
        return (8 * (fun(q + h * direction) - fun(q - h * direction))
                - (fun(q + 2 * h * direction) - fun(q - 2 * h * direction))) / (12 * h)

    m0 = su.mass(q)
    mdot_u = d(su.mass, u) @ u
    grad_t = np.zeros(n)
    grad_v = np.zeros(n)
    for i in range(n):
        e = np.zeros(n)
        e[i] = 1.0
        grad_t[i] = 0.5 * d(lambda x: u @ su.mass(x) @ u, e)
        grad_v[i] = d(su.potential, e)
    return m0 @ udot + mdot_u - grad_t + grad_v


def jacobian_bias_gap(su, q, u, h=1e-5):
    """Simbody's J̇u (calcBiasForSystemJacobian) minus d/dt(J(q + t·u)·u) by differences."""
    _, bias = su.jacobian(q, u)
    jp, _ = su.jacobian(q + h * u, u)
    jm, _ = su.jacobian(q - h * u, u)
    jp2, _ = su.jacobian(q + 2 * h * u, u)
    jm2, _ = su.jacobian(q - 2 * h * u, u)
    fd = (8 * (jp - jm) - (jp2 - jm2)) / (12 * h) @ u
    return bias - fd


def study(su, states, label):
    out = []
    print(f"\n{label}: {su.n} coordinates, {len(su.custom)} CustomJoints")
    for k, (q, u, udot) in enumerate(states):
        t_os = su.tau(q, u, udot)
        t_lag = lagrange(su, q, u, udot, 1e-4)
        t_lag2 = lagrange(su, q, u, udot, 5e-5)
        fd_err = float(np.max(np.abs(t_lag - t_lag2)))
        delta, da = simbody_error(su, q, u)
        gap = jacobian_bias_gap(su, q, u)
        scale = float(np.max(np.abs(t_os)))
        col = int(np.argmax(np.abs(t_os - t_lag)))
        print(f" state {k}: max|tau| {scale:.4g};"
              f" |OpenSim - Lagrange| {np.max(np.abs(t_os - t_lag)):.3e} ({su.names[col]}:"
              f" {t_os[col]:.6g} vs {t_lag[col]:.6g});"
              f" |OpenSim - Simbody's error - Lagrange| {np.max(np.abs(t_os - delta - t_lag)):.3e};"
              f" FD accuracy {fd_err:.1e};"
              f" |Simbody's Jdot u - d/dt(J u)| {np.max(np.abs(gap)):.3e},"
              f" minus predicted {np.max(np.abs(gap - da)):.1e}")
        out.append({
            "q": list(map(float, q)), "u": list(map(float, u)), "udot": list(map(float, udot)),
            "tau_opensim": list(map(float, t_os)), "tau_lagrange": list(map(float, t_lag)),
            "tau_simbody_error": list(map(float, delta)), "fd_error": fd_err,
        })
    return out


def write(name, su, what, states, model_file, extra=None):
    path = os.path.join(DIR, name)
    import json
    doc = {
        "opensim": OPENSIM_VERSION, "simbody_commit": SIMBODY_COMMIT,
        "script": f"tests/reference/opensim/{SCRIPT}", "date": today(), "what": what,
        "model": model_file, "coordinates": su.names, **(extra or {}), "states": states,
    }
    with open(path, "w") as f:
        f.write("{\n")
        items = list(doc.items())
        for i, (key, value) in enumerate(items):
            if key == "states":
                f.write(' "states": [\n')
                f.write(",\n".join("  " + json.dumps(st) for st in value))
                f.write("\n ]")
            else:
                f.write(f" {json.dumps(key)}: {json.dumps(value)}")
            f.write(",\n" if i + 1 < len(items) else "\n")
        f.write("}\n")
    print(f"wrote {path}")


def one_joint_model(name, spec, joint_name="knee", body_name="shank"):
    """One 3 kg body under a CustomJoint; `spec` gives the six axes (rotations about x, z, y,
    then translations along x, y, z) as (coordinate or None, polynomial coefficients from the
    highest power down, or a constant)."""
    m = osim.Model()
    m.setName(name)
    m.setGravity(osim.Vec3(0, -9.80665, 0))
    body = osim.Body(body_name, 3.0, osim.Vec3(0.02, -0.25, 0.01),
                     osim.Inertia(0.04, 0.005, 0.035))
    m.addBody(body)
    st = osim.SpatialTransform()
    axes = [(1, 0, 0), (0, 0, 1), (0, 1, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
    for i, (coord, f) in enumerate(spec):
        ta = st.updTransformAxis(i)
        ta.setAxis(osim.Vec3(*axes[i]))
        if coord is None:
            ta.set_function(osim.Constant(f))
        else:
            names = osim.ArrayStr()
            names.append(coord)
            ta.setCoordinateNames(names)
            ta.set_function(osim.PolynomialFunction(osim.Vector(f)))
    # (The constructor taking a SpatialTransform crashes in the 4.6 Python wrapper; the
    # default one with set_SpatialTransform and the sockets does the same.)
    joint = osim.CustomJoint()
    joint.setName(joint_name)
    joint.set_SpatialTransform(st)
    joint.connectSocket_parent_frame(m.getGround())
    joint.connectSocket_child_frame(body)
    m.addJoint(joint)
    m.finalizeConnections()
    path = os.path.join(DIR, f"{name}.osim")
    m.printToXML(path)
    print(f"wrote {path}")
    return osim.Model(path)


def synthetic():
    """One 3 kg body under a CustomJoint of one coordinate `q`: rotations q about x,
    0.3·q − 0.2·q² about z and 0.5·q + 0.1·q³ about y (polynomials), no translation."""
    polys = [[1.0, 0.0], [-0.2, 0.3, 0.0], [0.1, 0.0, 0.5, 0.0]]
    return one_joint_model("synthetic_custom",
                           [("q", p) for p in polys] + [(None, 0.0)] * 3)


# Which coordinate drives each rotation (x, z, y; '-' a constant 0, '=' a constant 0.3 rad),
# and the translation along y if any: the mappings `CustomJoint::simbody_hdot_defect` and
# `CustomJoint::simbody_h_drops_constant_rotation` tell apart. OpenSim numbers a joint's
# coordinates in order of first appearance, so 'a' is always coordinate 0.
MAPPINGS = ["abc", "aba", "aab", "-aa", "=aa", "abb+c", "aba+c", "a-a", "a=a", "ab-", "ab=",
            "=ab", "a=b"]


def axis_values(cj, s, u_of):
    """Per axis of CustomJoint `cj` at state `s`: value, and the rows Fq, Ḟq (over the joint's
    coordinates) of buildH / buildHdot; plus whether the axis has coordinates."""
    st = cj.getSpatialTransform()
    jc = [cj.get_coordinates(k) for k in range(cj.numCoordinates())]
    names = [c.getName() for c in jc]
    q = np.array([c.getValue(s) for c in jc])
    u = np.array([u_of(c) for c in jc])
    n = len(jc)
    theta, driven = np.zeros(6), np.zeros(6, dtype=bool)
    fq, fqdot = np.zeros((6, n)), np.zeros((6, n))
    axes = []
    for i in range(6):
        ta = st.getTransformAxis(i)
        axes.append(vec3(ta.getAxis()) / np.linalg.norm(vec3(ta.getAxis())))
        arr = ta.getCoordinateNamesInArray()
        idx = [names.index(arr.get(k)) for k in range(arr.getSize())]
        x = osim.Vector([float(q[k]) for k in idx]) if idx else osim.Vector()
        f = ta.getFunction()
        theta[i] = f.calcValue(x)
        driven[i] = bool(idx)
        for jj, k in enumerate(idx):
            fq[i, k] = f.calcDerivative(osim.StdVectorInt([jj]), x)
            for kk, l in enumerate(idx):
                fqdot[i, k] += f.calcDerivative(osim.StdVectorInt([jj, kk]), x) * u[l]
    return np.array(axes), theta, driven, fq, fqdot, u


def one_body_id(su, q, u, udot, simbody):
    """Newton–Euler inverse dynamics of a one-body model (ground → CustomJoint → body, no
    offset frames), with the joint's H and Ḣ either as Simbody's FunctionBasedImpl builds them
    (`simbody`: buildH skips constant axes when it computes the angles, so W uses 0 for them;
    buildHdot's V₁, V₂ of masked mobilities) or as the physics needs them."""
    su.set(q, u)
    s = su.s
    cj, body = su.custom[0], su.bodies[0]
    speed = {c.getName(): c.getSpeedValue(s) for c in su.coords}
    axes, theta, driven, fq, fqdot, uj = axis_values(cj, s, lambda c: speed[c.getName()])
    n = len(uj)

    def w_of(th):
        r1 = rot(axes[0], th[0])
        r2 = r1 @ rot(axes[1], th[1])
        return np.column_stack([axes[0], r1 @ axes[1], r2 @ axes[2]])

    w = w_of(theta)
    w_h = w_of(np.where(driven, theta, 0.0)) if simbody else w
    h_ang, h_lin = w_h @ fq[:3], axes[3:].T @ fq[3:]
    if simbody:
        uv1 = uj.copy()
        uv1[1:] = 0.0
        uv2 = uj.copy()
        if n > 2:
            uv2[2] = 0.0
        v1, v2 = h_ang @ uv1, h_ang @ uv2
    else:
        rate = fq[:3] @ uj
        v1 = w[:, 0] * rate[0]
        v2 = v1 + w[:, 1] * rate[1]
    wdot = np.column_stack([np.zeros(3), np.cross(v1, w[:, 1]), np.cross(v2, w[:, 2])])
    hdot_ang = wdot @ fq[:3] + w @ fqdot[:3]
    hdot_lin = axes[3:].T @ fqdot[3:]
    omega, v_o = h_ang @ uj, h_lin @ uj
    alpha = h_ang @ udot + hdot_ang @ uj
    a_o = h_lin @ udot + hdot_lin @ uj
    r = mat33(body.getTransformInGround(s).R())
    c = r @ vec3(body.getMassCenter())
    inertia = body.getInertia()
    mo, pr = vec3(inertia.getMoments()), vec3(inertia.getProducts())
    i_g = r @ np.array([[mo[0], pr[0], pr[1]], [pr[0], mo[1], pr[2]], [pr[1], pr[2], mo[2]]]) @ r.T
    g = vec3(su.m.getGravity())
    mass = body.getMass()
    f = mass * (a_o + np.cross(alpha, c) + np.cross(omega, np.cross(omega, c)) - g)
    tau_o = i_g @ alpha + np.cross(omega, i_g @ omega) + np.cross(c, f)
    del v_o
    return h_ang.T @ tau_o + h_lin.T @ f


def mapping_models(rng):
    """For each mapping, a one-body model (tests/data/opensim/hdot/mapping_<tag>.osim, each
    rotation a cubic of its coordinate) at two states: OpenSim's forces, the physics (numpy
    Newton–Euler with the true H, Ḣ) and Simbody's formula (the same with buildH/buildHdot's)."""
    out = {}
    for tag in MAPPINGS:
        rot, _, trans = tag.partition("+")
        spec = []
        for i, c in enumerate(rot):
            if c in "-=":
                spec.append((None, 0.0 if c == "-" else 0.3))
            else:
                spec.append((c, [0.1 * (i + 1), -0.2 + 0.1 * i, 0.8 - 0.2 * i, 0.05 * i]))
        spec.append((None, 0.0))
        spec.append((trans, [0.05, -0.1, 0.0]) if trans else (None, 0.0))
        spec.append((None, 0.0))
        name = "mapping_" + tag.replace("-", "0").replace("=", "k").replace("+", "_")
        su = Setup(one_joint_model(name, spec, joint_name="joint", body_name="body"))
        res = []
        worst = {"port": 0.0, "lagrange": 0.0, "gap": 0.0}
        for _ in range(2):
            q, u, udot = (rng.uniform(-0.8, 0.8, su.n), rng.uniform(-4, 4, su.n),
                          rng.uniform(-10, 10, su.n))
            t_os = su.tau(q, u, udot)
            t_phys = one_body_id(su, q, u, udot, False)
            t_sb = one_body_id(su, q, u, udot, True)
            t_lag = lagrange(su, q, u, udot, 1e-4)
            scale = max(1.0, float(np.max(np.abs(t_os))))
            worst["port"] = max(worst["port"], float(np.max(np.abs(t_sb - t_os))) / scale)
            worst["lagrange"] = max(worst["lagrange"], float(np.max(np.abs(t_lag - t_phys))) / scale)
            worst["gap"] = max(worst["gap"], float(np.max(np.abs(t_os - t_phys))) / scale)
            res.append({"q": list(map(float, q)), "u": list(map(float, u)),
                        "udot": list(map(float, udot)), "tau_opensim": list(map(float, t_os)),
                        "tau_physics": list(map(float, t_phys)),
                        "tau_simbody_formula": list(map(float, t_sb))})
        differs = worst["gap"] > 1e-6
        print(f"{name}: OpenSim vs physics {worst['gap']:.2e} ({'differs' if differs else 'same'});"
              f" Simbody's formula vs OpenSim {worst['port']:.1e};"
              f" physics vs the Lagrangian of Simbody's calcM {worst['lagrange']:.1e}")
        write(f"{name}_hdot.json", su,
              f"{name}.osim (built by the script; rotations x, z, y driven by '{rot}' ('-' 0, "
              f"'=' 0.3 rad), translation along y by '{trans or '-'}'): OpenSim's forces, the "
              "physics and Simbody's formula (numpy Newton-Euler), relative gap > 1e-6 = differs",
              res, f"tests/data/opensim/hdot/{name}.osim", {"opensim_differs": differs})
        out[name] = differs
    return out


def trial(stem):
    """OpenSim's tool result on tests/data/opensim/id/models/<stem>_setup.xml (id_models.py: no
    filter, no loads) minus Simbody's error at each frame, written as <stem>_physics.sto here.

    The tool's states are rebuilt as it builds them (InverseDynamicsTool::run without a filter:
    GCVSplineSet(5, coordinates) and its first two derivatives at the file's row times); the
    solver's forces at them are checked against the tool's file before the correction.
    """
    base = os.path.join(OUT, "id", "models")
    su = Setup(osim.Model(os.path.join(OUT, "models", f"{stem}.osim")))
    splines = osim.GCVSplineSet(5, osim.Storage(os.path.join(base, f"{stem}_motion.mot")))
    result = osim.Storage(os.path.join(base, f"{stem}_opensim46.sto"))
    labels = [result.getColumnLabels().get(i) for i in range(result.getColumnLabels().getSize())]
    cols = labels[1:]
    label = {c: c.rsplit("_", 1)[0] for c in cols}
    index = {nm: i for i, nm in enumerate(su.names)}
    rows, worst_state, worst_fix = [], 0.0, 0.0
    for r in range(result.getSize()):
        sv = result.getStateVector(r)
        t = sv.getTime()
        x = osim.Vector(1, t)
        q, u, udot = (np.zeros(su.n) for _ in range(3))
        for nm, i in index.items():
            f = splines.get(nm)
            q[i] = f.calcValue(x)
            u[i] = f.calcDerivative(osim.StdVectorInt([0]), x)
            udot[i] = f.calcDerivative(osim.StdVectorInt([0, 0]), x)
        tool = np.array([sv.getData().get(k) for k in range(len(cols))])
        solver = su.tau(q, u, udot)
        delta, _ = simbody_error(su, q, u)
        order = [index[label[c]] for c in cols]
        worst_state = max(worst_state, float(np.max(np.abs(tool - solver[order]))))
        worst_fix = max(worst_fix, float(np.max(np.abs(delta[order]) / np.maximum(
            np.max(np.abs(tool)), 1e-300))))
        rows.append([t] + list(tool - delta[order]))
    path = os.path.join(DIR, f"{stem}_physics.sto")
    with open(path, "w") as f:
        f.write("Inverse Dynamics Generalized Forces minus Simbody's FunctionBased Hdot error\n")
        f.write(f"version=1\nnRows={len(rows)}\nnColumns={len(labels)}\ninDegrees=no\n")
        f.write(f"made by tests/reference/opensim/{SCRIPT} ({OPENSIM_VERSION}, {today()}): "
                f"{stem}_opensim46.sto minus tau_simbody_error at the tool's states\n")
        f.write("endheader\n" + "\t".join(labels) + "\n")
        for row in rows:
            f.write("\t".join(repr(float(v)) for v in row) + "\n")
    print(f"{stem}: tool vs solver at the rebuilt states {worst_state:.1e} (print floor 5e-9);"
          f" largest correction {worst_fix:.2e} of the frame's largest |tau|; wrote {path}")


def main():
    quiet()
    os.makedirs(DIR, exist_ok=True)
    rng = np.random.default_rng(11)

    su = Setup(synthetic())
    states = [(np.array([qq]), np.array([uu]), np.array([aa]))
              for qq, uu, aa in [(0.5, 3.0, 0.0), (1.0, -5.0, 10.0), (0.2, 6.0, -20.0)]]
    out = study(su, states, "synthetic_custom")
    write("synthetic_custom_hdot.json", su,
          "synthetic_custom.osim (built by the script): InverseDynamicsSolver forces, the "
          "Lagrangian reference from Simbody's calcM and potential energy, and Simbody's Hdot error",
          out, "tests/data/opensim/hdot/synthetic_custom.osim")

    mapping_models(np.random.default_rng(12))

    file = "tests/data/opensim/models/Rajagopal2016.osim"
    su = Setup(osim.Model(os.path.join(OUT, "models", "Rajagopal2016.osim")))
    knots = {}
    for cj in su.custom:
        for a in range(6):
            ta = cj.getSpatialTransform().getTransformAxis(a)
            sp = osim.SimmSpline.safeDownCast(ta.getFunction())
            if sp is not None:
                arr = ta.getCoordinateNamesInArray()
                knots.setdefault(arr.get(0), []).extend(sp.getX(k) for k in range(sp.getSize()))
    states = []
    for _ in range(4):
        q = np.array([c.getDefaultValue() for c in su.coords])
        for i, c in enumerate(su.coords):
            lo, hi = c.getRangeMin(), c.getRangeMax()
            span = min(hi - lo, 2.0) if math.isfinite(hi - lo) and hi > lo else 1.0
            q[i] = q[i] + rng.uniform(-0.25, 0.25) * span
            if math.isfinite(hi - lo) and hi > lo:
                q[i] = min(max(q[i], lo + 0.05 * (hi - lo)), hi - 0.05 * (hi - lo))
            # A spline is C² at its knots: keep the difference stencils (±2h) off them.
            for x in knots.get(c.getName(), []):
                if abs(q[i] - x) < 1e-3:
                    q[i] = x + 2e-3
        u = rng.uniform(-3.0, 3.0, su.n)
        udot = rng.uniform(-10.0, 10.0, su.n)
        states.append((q, u, udot))
    out = study(su, states, "Rajagopal2016")
    write("rajagopal2016_hdot.json", su,
          "Rajagopal2016.osim: InverseDynamicsSolver forces, the Lagrangian reference from "
          "Simbody's calcM and potential energy, and Simbody's Hdot error", out, file)
    for stem in ["Rajagopal2016", "Rajagopal2015_opensense"]:
        trial(stem)
    log = "opensim.log"
    if os.path.exists(log):
        os.remove(log)


if __name__ == "__main__":
    main()
