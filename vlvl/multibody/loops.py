"""How a closed loop of multibody frames is cut: the constraint between two frames that must coincide.

Used by the compiler's automatic loop cutting (:mod:`vlvl.core.loops`, through ``Frame.loop_closure``)
and by the hand-placed :class:`~vlvl.multibody.joints.CutJoint`.

A cut between frame ``a`` (its kinematics computed along one branch of the loop) and frame ``b``
(along the other) has six position-level constraint rows, resolved in frame ``a``::

    g = [ R_a (r_b - r_a) ;  vex(R_b R_a') ]        (x, y, z, phi_x, phi_y, phi_z)

Each active row is written with its exact first and second time derivatives (from the frames'
velocities and accelerations), so the loop is an index-1 DAE whose constraints hold exactly. The
reaction is a force ``f_c`` and a torque ``t_c`` on frame ``a``'s side, resolved in frame ``a``
(row ``i`` of ``g`` pairs with component ``i`` of ``[f_c; t_c]``, the virtual work of the constraint);
frame ``b`` receives ``-R_rel f_c`` and ``-R_rel t_c`` (``R_rel = R_b R_a'``). An inactive (redundant)
row keeps a zero reaction: in a planar loop the out-of-plane force and the two tilting torques are
statically indeterminate and any consistent value is a solution (MSL's ``planarCutJoint``).
"""
from __future__ import annotations

import casadi as ca

from .frames import Kin, ddt, vex

ROWS = ("x", "y", "z", "phi_x", "phi_y", "phi_z")


class FrameLoopClosure:
    """The loop closure of :class:`~vlvl.multibody.frames.Frame` connectors (see the module docstring)."""

    row_names = ROWS
    reactions = (("f_c", 3, "N", "Constraint force of the loop cut on frame_a's side, resolved in frame_a"),
                 ("t_c", 3, "N.m", "Constraint torque of the loop cut on frame_a's side, resolved in frame_a"))

    @staticmethod
    def residual(a: dict, b: dict) -> ca.SX:
        """Position-level constraint rows (6) between frame potentials ``a`` and ``b`` (dicts by field)."""
        Ra = a["R"]
        return ca.vertcat(Ra @ (b["r_0"] - a["r_0"]), vex(b["R"] @ Ra.T))

    @staticmethod
    def assembly_residual(a: dict, b: dict) -> ca.SX:
        """Residual that vanishes only where the frames coincide (12 rows): the relative position and
        ``R_b R_a' - I``. The rows of :meth:`residual` also vanish at a relative rotation by 180 deg,
        so the loop is assembled at the start with these."""
        Ra = a["R"]
        return ca.vertcat(Ra @ (b["r_0"] - a["r_0"]), ca.vec(b["R"] @ Ra.T - ca.SX.eye(3)))

    def equations(self, a: dict, b: dict, active, reactions: dict):
        """Constraint equations of the ``active`` rows at three levels, zero reactions of the others, and
        the flows of the cut on both sides: ``(equations, flows_a, flows_b)``; each equation is
        ``(residual, description, is_constraint)``."""
        A, B = Kin.of(a), Kin.of(b)
        g = self.residual(a, b)
        gd = ddt(g, (A, B))
        gdd = ddt(gd, (A, B))
        lam = ca.vertcat(reactions["f_c"], reactions["t_c"])
        eqs = []
        for i in range(6):
            if i in active:
                eqs += [(g[i], f"loop constraint {ROWS[i]}", True),
                        (gd[i], f"d/dt loop constraint {ROWS[i]}", True),
                        (gdd[i], f"d2/dt2 loop constraint {ROWS[i]}", True)]
            else:
                eqs.append((lam[i], f"redundant loop constraint {ROWS[i]}: zero reaction", False))
        R_rel = b["R"] @ a["R"].T
        f_c, t_c = reactions["f_c"], reactions["t_c"]
        return eqs, {"f": f_c, "t": t_c}, {"f": -(R_rel @ f_c), "t": -(R_rel @ t_c)}


FRAME_LOOP_CLOSURE = FrameLoopClosure()
