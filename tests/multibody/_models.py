"""Shared multibody test models and the mechanical energy of a result (bodies found in the tree)."""
import math

import numpy as np

import vlvl as vl
from vlvl.multibody import (Body, BodyBox, BodyCylinder, CutJoint, FixedTranslation, FreeMotion, Prismatic,
                            Revolute, World)
from vlvl.multibody.parts import Body as _Body


def bodies(root):
    return [c for c in root.walk() if isinstance(c, _Body)]


def energy(res, root, g=9.80665, n=(0.0, -1.0, 0.0)):
    """Kinetic plus potential energy of every Body of ``root`` along the result."""
    g0 = g * np.asarray(n, float)
    E = np.zeros(len(res.t))
    for b in bodies(root):
        p = b.path
        P = res.params
        m = P[f"{p}.m"]
        rc = np.array([P[f"{p}.r_CM[{i}]"] for i in (1, 2, 3)])
        I = np.array([[P[f"{p}.I_11"], P[f"{p}.I_21"], P[f"{p}.I_31"]],
                      [P[f"{p}.I_21"], P[f"{p}.I_22"], P[f"{p}.I_32"]],
                      [P[f"{p}.I_31"], P[f"{p}.I_32"], P[f"{p}.I_33"]]])
        R = res[f"{p}.frame_a.R"]
        r0 = res[f"{p}.frame_a.r_0"]
        v0 = res[f"{p}.v_0"]
        w = res[f"{p}.w_a"]
        for k in range(len(res.t)):
            vcm = v0[k] + R[k].T @ np.cross(w[k], rc)
            rcm = r0[k] + R[k].T @ rc
            E[k] += 0.5 * m * vcm @ vcm + 0.5 * w[k] @ I @ w[k] - m * g0 @ rcm
    return E


class UndampedDoublePendulum(vl.Component):
    def __init__(self, **kw):
        super().__init__(**kw)
        self.world = World()
        self.revolute1 = Revolute(phi=vl.Start(0.3, fixed=True), w=vl.Start(0.0, fixed=True))
        self.boxBody1 = BodyBox(r=[0.5, 0.0, 0.0], width=0.06)
        self.revolute2 = Revolute(n=[0.0, 1.0, 1.0], phi=vl.Start(0.5, fixed=True), w=vl.Start(1.0, fixed=True))
        self.boxBody2 = BodyBox(r=[0.5, 0.0, 0.0], width=0.06)
        self.connect(self.world.frame_b, self.revolute1.frame_a)
        self.connect(self.revolute1.frame_b, self.boxBody1.frame_a)
        self.connect(self.boxBody1.frame_b, self.revolute2.frame_a)
        self.connect(self.revolute2.frame_b, self.boxBody2.frame_a)


class TumblingBody(vl.Component):
    """Torque-free asymmetric body spinning near its intermediate axis (no gravity)."""

    def __init__(self, **kw):
        super().__init__(**kw)
        self.world = World(g=0.0)
        self.body = Body(m=2.0, r_CM=[0.0, 0.0, 0.0], I_11=1.0, I_22=2.0, I_33=3.0, free=True,
                         w_0_start=[1e-3, 2.0, 1e-3], angles_start=[0.1, 0.2, 0.3])


class FreeBodyTwoPendula(vl.Component):
    """A free body (FreeMotion from the world, quaternion states) carrying two pendula on revolute joints."""

    def __init__(self, **kw):
        super().__init__(**kw)
        self.world = World()
        self.freeMotion = FreeMotion(r_rel_a_start=[0.0, 1.0, 0.0], v_rel_a_start=[0.5, 3.0, 0.2],
                                     w_rel_a_start=[0.3, -0.2, 1.0])
        self.body = Body(m=5.0, r_CM=[0.0, 0.0, 0.0], I_11=0.2, I_22=0.3, I_33=0.4)
        self.rev1 = Revolute(n=[0.0, 0.0, 1.0], phi=vl.Start(0.4, fixed=True), w=vl.Start(0.0, fixed=True))
        self.rev2 = Revolute(n=[1.0, 0.0, 0.0], phi=vl.Start(-0.3, fixed=True), w=vl.Start(0.5, fixed=True))
        self.arm1 = FixedTranslation(r=[0.2, 0.0, 0.0])
        self.arm2 = FixedTranslation(r=[-0.2, 0.0, 0.0])
        self.pend1 = BodyCylinder(r=[0.0, -0.5, 0.0], diameter=0.04)
        self.pend2 = BodyCylinder(r=[0.0, -0.4, 0.1], diameter=0.04)
        self.connect(self.world.frame_b, self.freeMotion.frame_a)
        self.connect(self.freeMotion.frame_b, self.body.frame_a, self.arm1.frame_a, self.arm2.frame_a)
        self.connect(self.arm1.frame_b, self.rev1.frame_a)
        self.connect(self.rev1.frame_b, self.pend1.frame_a)
        self.connect(self.arm2.frame_b, self.rev2.frame_a)
        self.connect(self.rev2.frame_b, self.pend2.frame_a)


class Fourbar1Cut(vl.Component):
    """Spatial four-bar loop (MSL Fourbar1 geometry, with a massive coupler b3) closed by a CutJoint.

    Six coordinates (j2, rev, rev1, j3, j4, j5) are dependent; j1 is the only state.
    """

    def __init__(self, **kw):
        super().__init__(**kw)
        self.world = World()
        self.j1 = Revolute(n=[1.0, 0.0, 0.0], phi=vl.Start(0.0, fixed=True), w=vl.Start(5.235987755982989, fixed=True))
        self.j2 = Prismatic(n=[1.0, 0.0, 0.0], s=vl.Start(-0.2, fixed=False), dependent=True)
        self.b0 = FixedTranslation(r=[1.2, 0.0, 0.0])
        self.b1 = BodyCylinder(r=[0.0, 0.5, 0.1], diameter=0.05)
        self.b2 = BodyCylinder(r=[0.0, 0.2, 0.0], diameter=0.05)
        self.b3 = BodyCylinder(r=[-1.0, 0.3, 0.1], diameter=0.05)
        self.rev = Revolute(n=[0.0, 1.0, 0.0], dependent=True)
        self.rev1 = Revolute(n=[0.0, 0.0, 1.0], dependent=True)
        self.j3 = Revolute(n=[1.0, 0.0, 0.0], dependent=True)
        self.j4 = Revolute(n=[0.0, 1.0, 0.0], dependent=True)
        self.j5 = Revolute(n=[0.0, 0.0, 1.0], dependent=True)
        self.cut = CutJoint()
        self.connect(self.world.frame_b, self.j1.frame_a, self.b0.frame_a)
        self.connect(self.b0.frame_b, self.j2.frame_a)
        self.connect(self.j2.frame_b, self.b2.frame_a)
        self.connect(self.j1.frame_b, self.b1.frame_a)
        self.connect(self.b2.frame_b, self.rev.frame_a)
        self.connect(self.rev.frame_b, self.rev1.frame_a)
        self.connect(self.rev1.frame_b, self.b3.frame_a)
        self.connect(self.b1.frame_b, self.j3.frame_a)
        self.connect(self.j3.frame_b, self.j4.frame_a)
        self.connect(self.j4.frame_b, self.j5.frame_a)
        self.connect(self.j5.frame_b, self.cut.frame_a)
        self.connect(self.cut.frame_b, self.b3.frame_b)


ROD_LENGTH = math.sqrt(1.1)
