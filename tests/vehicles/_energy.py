"""Mechanical energy of a Callisto-like vehicle with legs and contact points, from a result's recorded
variables (every body, the gas springs, the latches and the contact springs); used by the touchdown tests."""
import casadi as ca
import numpy as np


def parameter_resolver(model):
    """``value(path)`` of any parameter of ``model``, free or bound to others (e.g. a leg's body mass)."""
    free = model.parameters()
    bound = model.flat.bound_parameters

    def value(path):
        if path in free:
            return float(free[path])
        index = None
        if path not in bound and path.endswith("]"):          # an element of a bound vector
            path, index = path[:-1].split("[")
            index = int(index) - 1
        expr = ca.SX(bound[path])
        syms = ca.symvar(expr)
        out = ca.Function("f", syms, [expr])(*[free[s.name()] for s in syms]) if syms else ca.evalf(expr)
        out = np.asarray(ca.DM(out)).ravel()
        return float(out[0 if index is None else index])
    return value


def _mat(vals, pre, k):
    return np.array([[vals[f"{pre}.frame_a.R[{i},{j}]"][k] for j in (1, 2, 3)] for i in (1, 2, 3)])


def _vec(vals, name, k, n=3):
    return np.array([vals[f"{name}[{i}]"][k] for i in range(1, n + 1)])


def _bodies(vals):
    """Paths of the rigid bodies (they record ``r_0``, ``w_a`` and ``frame_a.R``) and of the custom bodies
    (``m``, ``r_CM``, ``I`` recorded) and point masses (``m`` recorded)."""
    rigid = sorted({n[:-len(".w_a[1]")] for n in vals if n.endswith(".w_a[1]")})
    custom = sorted({n[:-len(".I[1]")] for n in vals if n.endswith(".I[1]") and f"{n[:-5]}.frame_a.R[1,1]" in vals})
    points = sorted({n[:-len(".m")] for n in vals if n.endswith(".mass.m") and f"{n[:-2]}.frame_a.v_0[1]" in vals})
    return rigid, custom, points


def mechanical_energy(vals, param, root, g=9.80665):
    """E(t) and its parts: kinetic + gravity of every body, gas-spring, latch and contact-spring energy."""
    n = len(next(iter(vals.values())))
    rigid, custom, points = _bodies(vals)
    parts = {k: np.zeros(n) for k in ("kinetic", "gravity", "gas", "latch", "contact")}
    for k in range(n):
        for pre in rigid + custom:
            if pre in rigid:
                m = param(f"{pre}.m")
                if m == 0.0:
                    continue
                r_cm = np.array([param(f"{pre}.r_CM[{i}]") for i in (1, 2, 3)])
                i6 = [param(f"{pre}.I_{a}") for a in ("11", "22", "33", "21", "31", "32")]
                w = _vec(vals, f"{pre}.w_a", k)
            else:
                m = vals[f"{pre}.m"][k]
                r_cm = _vec(vals, f"{pre}.r_CM", k)
                i6 = [vals[f"{pre}.I[{i}]"][k] for i in range(1, 7)]
                w = _vec(vals, f"{pre}.frame_a.w", k)
            I = np.array([[i6[0], i6[3], i6[4]], [i6[3], i6[1], i6[5]], [i6[4], i6[5], i6[2]]])
            R = _mat(vals, pre, k)
            v0 = _vec(vals, f"{pre}.frame_a.v_0", k)
            r0 = _vec(vals, f"{pre}.frame_a.r_0", k)
            v_cm = v0 + R.T @ np.cross(w, r_cm)
            parts["kinetic"][k] += 0.5 * m * v_cm @ v_cm + 0.5 * w @ I @ w
            parts["gravity"][k] += m * g * (r0 + R.T @ r_cm)[2]
        for pre in points:
            m = vals[f"{pre}.m"][k]
            v0 = _vec(vals, f"{pre}.frame_a.v_0", k)
            parts["kinetic"][k] += 0.5 * m * v0 @ v0
            parts["gravity"][k] += m * g * vals[f"{pre}.frame_a.r_0[3]"][k]
    legs = sorted({x[:-len(".gasSpring.V")] for x in vals if x.endswith(".gasSpring.V")})
    for leg in legs:
        gs = f"{leg}.gasSpring"
        A, p0, V0, ng, pa = (param(f"{gs}.{q}") for q in ("A", "p0", "V0", "n", "p_amb"))
        V = vals[f"{gs}.V"]
        work = p0 * V0 ** ng * (V ** (1 - ng) - V0 ** (1 - ng)) / (1 - ng) - pa * (V - V0)
        parts["gas"] -= work                         # potential = minus the work the gas has done
        lk = f"{leg}.lock"
        x = vals[f"{lk}.phi_rel"] - param(f"{lk}.phi_latch")
        parts["latch"] += np.where(vals[f"{lk}.locked"] > 0.5, 0.5 * param(f"{lk}.c") * x ** 2, 0.0)
    cps = sorted({x[:-len(".penetration")] for x in vals if x.startswith(f"{root}.contact.") and x.endswith(".penetration")
                  and "bus" not in x})
    for cp in cps:
        delta = np.maximum(vals[f"{cp}.penetration"], 0.0)
        inside = vals[f"{cp}.contact"] > 0.5
        parts["contact"] += np.where(inside, 0.5 * param(f"{cp}.c") * delta ** 2, 0.0)
        if f"{cp}.q[1]" in vals:                    # compliant patch: tie and patch, counted while in contact
            tie = np.column_stack([vals[f"{cp}.q[{j}]"] - vals[f"{cp}.p[{j}]"] for j in (1, 2)])
            u = np.column_stack([vals[f"{cp}.u[{j}]"] for j in (1, 2)])
            e = 0.5 * param(f"{cp}.c_t") * np.sum(tie ** 2, axis=1) + 0.5 * param(f"{cp}.m_patch") * np.sum(u ** 2, axis=1)
            parts["contact"] += np.where(inside, e, 0.0)
    return sum(parts.values()), parts
