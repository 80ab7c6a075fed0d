"""Tank: non-sloshing liquid (CustomBody) plus up to three pendulum slosh modes (paper §4, Fig. 13-15).

Fill level. The state is the liquid mass ``m_liq`` with ``der(m_liq) = -mdot``. The tank is empty
when ``m_liq`` reaches the first (smallest) row of its table, the residual the slosh data are valid
down to: that crossing is an event that re-initializes ``m_liq`` to exactly that value and stops the
flow (``mdot`` is ignored until it turns negative, i.e. the tank is filled again). ``m_liq`` never
goes below the table.

Interpolation. Every tabulated quantity is piecewise linear in ``m_liq`` (linear extrapolation above
the last row). The breakpoints are zero-crossing relations, so IDAS never integrates across a kink
(exact events at the breakpoints). The rates of the hinge heights and arm lengths are the segment
slopes times ``der(m_liq)``.

Static properties at every instant (paper Eqs. 1-2). ``m_i``, ``h_i``, ``l_i``, ``zeta_i``,
``h_liq`` and ``I0`` are interpolated; ``m0`` and ``h0`` are computed from them at every instant,
``m0 = m_liq - sum m_i`` and ``h0 = (m_liq h_liq - sum m_i (h_i - l_i)) / m0``, so Eqs. 1-2 hold
identically (also between breakpoints, where interpolating ``m0 h0`` would break Eq. 2). The table's
own ``m0``, ``h0`` columns are checked against Eqs. 1-2 at construction (``check_static_properties``)
or derived with ``derive_rigid_part=True``. Modes of the table beyond ``nSloshModes`` stay in the rigid
part.
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from ..buses.mass_properties import MassPart, inertia_matrix, inertia_vector, point_inertia
from ..core import Boolean, Component, Parameter, RealInput, RealOutput, Start, Variable
from ..core.errors import ParameterError
from ..multibody import CustomBody, FixedTranslation
from .interfaces import TankContract
from .pendulum import Pendulum, lateral_axes
from .slosh_parameters import check_static_properties, cylinder_tank_table, derive_rigid_part


def _inertia6(I):
    I = np.asarray(I, dtype=float)
    if I.shape == (6,):
        return I
    if I.shape != (3, 3):
        raise ParameterError(f"tank table: inertia must be 3x3 or 6 values, got shape {I.shape}")
    return np.array([I[0, 0], I[1, 1], I[2, 2], I[1, 0], I[2, 0], I[2, 1]])


def _table_array(table, key, where, ndim=None):
    """``table[key]`` as a float array; text, ragged rows and NaN/inf are reported by key and row."""
    try:
        v = np.asarray(table[key], dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(f"{where}: table '{key}' must contain numbers only, got {table[key]!r:.80}") from None
    if not np.all(np.isfinite(v)):
        bad = np.argwhere(~np.isfinite(v))[0]
        raise ParameterError(f"{where}: table '{key}' has a non-finite value {v[tuple(bad)]} at index "
                             f"{tuple(int(b) for b in bad) if len(bad) > 1 else int(bad[0])}")
    return v


def normalize_table(table: dict, n_modes: int, derive: bool, where: str = "Tank") -> dict:
    """Validated copy of a tank table (arrays over increasing ``m_liq``), with ``m0``/``h0`` derived
    or checked against paper Eqs. 1-2 and ``fill`` defaulted to ``2 h_liq`` (flat-bottomed cylinder)."""
    if not isinstance(table, dict):
        raise ParameterError(f"{where}: table must be a dict of arrays (see Tank), got {type(table).__name__}")
    for key in ("m_liq", "h_liq"):
        if key not in table:
            raise ParameterError(f"{where}: table needs '{key}'")
    x = _table_array(table, "m_liq", where).ravel()
    n = x.size
    if n < 2 or np.any(np.diff(x) <= 0) or x[0] <= 0:
        raise ParameterError(f"{where}: table 'm_liq' must be at least two strictly increasing positive "
                             f"liquid masses, got {x}")
    out = {"m_liq": x}

    def row(key, default=None):
        if key not in table:
            if default is None:
                raise ParameterError(f"{where}: table needs '{key}'")
            return np.asarray(default, float)
        v = _table_array(table, key, where).ravel()
        if v.shape != (n,):
            raise ParameterError(f"{where}: table '{key}' must have {n} values (one per 'm_liq' row), "
                                 f"got {v.size}")
        return v

    out["h_liq"] = row("h_liq")
    out["fill"] = row("fill", 2.0 * out["h_liq"])
    K = 0
    for key in ("m", "h", "l", "zeta"):
        if key in table:
            v = _table_array(table, key, where)
            v = v.reshape(1, -1) if v.ndim == 1 else v
            if v.ndim != 2 or v.shape[1] != n:
                raise ParameterError(f"{where}: table '{key}' must have shape (modes, {n}), got {np.shape(table[key])}")
            out[key] = v
            K = v.shape[0] if K == 0 else K
            if v.shape[0] != K:
                raise ParameterError(f"{where}: table '{key}' has {v.shape[0]} modes, others {K}")
        else:
            out[key] = np.zeros((0, n))
    if K < n_modes:
        raise ParameterError(f"{where}: nSloshModes = {n_modes} but the table has {K} modes (m, h, l, zeta)")
    if np.any(out["m"] < 0) or np.any(out["l"] <= 0) or np.any(out["zeta"] < 0):
        raise ParameterError(f"{where}: table needs m_i >= 0, l_i > 0 and zeta_i >= 0 at every row")
    if np.any(out["m"][:n_modes] <= 0):
        raise ParameterError(f"{where}: the mass of every simulated mode must be positive at every row "
                             f"(a massless pendulum has no dynamics); reduce nSloshModes")
    if derive:
        out["m0"], out["h0"] = derive_rigid_part(x, out["h_liq"], out["m"], out["h"], out["l"])
    else:
        if "m0" not in table or "h0" not in table:
            raise ParameterError(f"{where}: table needs 'm0' and 'h0' (or derive_rigid_part=True)")
        out["m0"], out["h0"] = row("m0"), row("h0")
        if np.any(out["m0"] <= 0):
            raise ParameterError(f"{where}: table 'm0' must be positive, got {out['m0']}")
    check_static_properties(x, out["h_liq"], out["m0"], out["h0"], out["m"], out["h"], out["l"], where=where)
    if "I0" not in table:
        raise ParameterError(f"{where}: table needs 'I0' (n x 3 x 3 or n x 6, about the rigid part's CoM)")
    I0 = _table_array(table, "I0", where)
    if I0.ndim < 2 or I0.shape[0] != n:
        raise ParameterError(f"{where}: table 'I0' must have {n} rows, got shape {I0.shape}")
    out["I0"] = np.stack([_inertia6(I0[k]) for k in range(n)])
    if not np.all(np.isfinite(out["I0"])):
        raise ParameterError(f"{where}: table 'I0' is not finite")
    # liquid mass and first moment above/below the table are extrapolated linearly
    return out


class TankTables(Component):
    """Fill-level state and the tabulated slosh data interpolated in it (internal block of Tank).

    Ports
    -----
    mdot : RealInput (kg/s)
        Mass flow leaving the tank.
    m0 : RealOutput (kg), r_CM0 : RealOutput (m, 3), I0 : RealOutput (kg.m2, 6)
        Rigid part: mass, centre of mass relative to the tank bottom (on the axis ``n``) and inertia
        about its centre of mass, resolved in the tank frame.
    h{i}, h{i}_d, l{i}, l{i}_d, m{i}, zeta{i} : RealOutput
        Mode i = 1..nSloshModes: hinge height (m), its rate (m/s), arm length (m), its rate, mass (kg),
        damping ratio.
    Parameters
    ----------
    table : dict (structural)
        Normalized table (:func:`normalize_table`).
    nSloshModes : int (structural)
    n : 1 (structural)
        Tank axis in the tank frame.
    m_liq_start : kg (structural)
        Initial liquid mass.
    Variables
    ---------
    m_liq : kg
        Liquid mass (state). h_liq : m, height of the liquid CoM. fill : m, fill height.
    h0 : m
        Height of the rigid part above the bottom. mdot_eff : kg/s, the flow actually leaving.
    empty : Boolean
        True once ``m_liq`` reached the first table row (flow stopped).
    """

    mdot = RealInput(unit="kg/s", description="Mass flow leaving the tank")
    m0 = RealOutput(unit="kg", description="Rigid (non-sloshing) liquid mass", start=1.0)
    r_CM0 = RealOutput(shape=(3,), unit="m", description="Rigid part CoM relative to the tank bottom")
    I0 = RealOutput(shape=(6,), unit="kg.m2", description="Rigid part inertia about its CoM, tank frame")
    table = Parameter(None, structural=True, description="Normalized tank table")
    nSloshModes = Parameter(1, structural=True, description="Number of slosh modes")  # noqa: N815
    n = Parameter([0.0, 0.0, 1.0], structural=True, description="Tank axis in the tank frame")
    m_liq_start = Parameter(None, structural=True, description="Initial liquid mass (kg)")
    m_liq = Variable(unit="kg", min=0.0, description="Liquid mass")
    h_liq = Variable(unit="m", description="Liquid centre of mass above the bottom")
    fill = Variable(unit="m", description="Fill height above the bottom")
    h0 = Variable(unit="m", description="Rigid part centre of mass above the bottom")
    mdot_eff = Variable(unit="kg/s", description="Mass flow actually leaving the tank")
    empty = Boolean(False, description="Tank empty (flow stopped)")

    def __init__(self, **kw):
        super().__init__(**kw)
        tab = self.table
        x0 = float(self.m_liq_start)
        if x0 < tab["m_liq"][0]:
            raise ParameterError(f"{self._path_or_class()}: initial liquid mass {x0} kg is below the first "
                                 f"table row ({tab['m_liq'][0]} kg, the empty level)")
        self._starts["m_liq"] = Start(x0, fixed=True)
        for i in range(1, int(self.nSloshModes) + 1):
            for name, unit, st in (("h", "m", 1.0), ("h_d", "m/s", 0.0), ("l", "m", 1.0), ("l_d", "m/s", 0.0),
                                   ("m", "kg", 1.0), ("zeta", "1", 0.0)):
                base, _, d = name.partition("_")
                pname = f"{base}{i}" + (f"_{d}" if d else "")
                setattr(self, pname, RealOutput(unit=unit, description=f"Mode {i}: {name}", start=st))

    def equations(self):
        tab = self.table
        X = tab["m_liq"]
        x = self.m_liq
        xdot = -self.mdot_eff
        # shared breakpoint relations (one zero crossing per interior row), and the ramp and step
        # of each interior row, built once for all the tables
        above = [x > float(X[k]) for k in range(1, X.size - 1)]
        ramp = ca.vertcat(*[ca.if_else(a, x - float(X[k + 1]), 0.0) for k, a in enumerate(above)])
        step = ca.vertcat(*[ca.if_else(a, 1.0, 0.0) for a in above])
        x_rel = x - float(X[0])

        def interp(Y):
            """Piecewise-linear table of m_liq as a sum of ramps (the slope changes at the interior
            rows times the ramps): value and slope d/dm_liq."""
            Y = np.asarray(Y, float)
            S = np.diff(Y) / np.diff(X)
            y = float(Y[0]) + float(S[0]) * x_rel
            s = ca.SX(float(S[0]))
            if X.size > 2:
                dS = ca.DM(np.diff(S))              # zero entries drop out of the products
                y = y + ca.dot(dS, ramp)
                s = s + ca.dot(dS, step)
            return y, s

        self.eq(self.der(self.m_liq), xdot)
        self.eq(self.mdot_eff, ca.if_else(self.empty, 0.0, self.mdot))
        self.when(x < float(X[0]), self.assign(self.empty, True), self.reinit(self.m_liq, float(X[0])),
                  description="tank empty")
        self.when(self.mdot < 0.0, self.assign(self.empty, False), description="tank refilled")
        self.eq(self.h_liq, interp(tab["h_liq"])[0])
        self.eq(self.fill, interp(tab["fill"])[0])
        msum = 0.0
        mom = 0.0
        for i in range(1, int(self.nSloshModes) + 1):
            m_i, _ = interp(tab["m"][i - 1])
            h_i, sh = interp(tab["h"][i - 1])
            l_i, sl = interp(tab["l"][i - 1])
            z_i, _ = interp(tab["zeta"][i - 1])
            self.eq(getattr(self, f"m{i}"), m_i)
            self.eq(getattr(self, f"h{i}"), h_i)
            self.eq(getattr(self, f"h{i}_d"), sh * xdot)
            self.eq(getattr(self, f"l{i}"), l_i)
            self.eq(getattr(self, f"l{i}_d"), sl * xdot)
            self.eq(getattr(self, f"zeta{i}"), z_i)
            msum = msum + m_i
            mom = mom + m_i * (h_i - l_i)
        # paper Eqs. 1-2 at every instant
        self.eq(self.m0, x - msum, "Eq. 1")
        self.eq(self.h0 * self.m0, x * self.h_liq - mom, "Eq. 2")
        n, e1, e2 = lateral_axes(self.n)
        self.eq(self.r_CM0, ca.DM(n) * self.h0)
        B = np.column_stack([e1, e2, n])   # tank axes (table convention x, y, z = e1, e2, n) -> tank frame
        i6 = [interp(tab["I0"][:, j])[0] for j in range(6)]
        It = ca.vertcat(ca.horzcat(i6[0], i6[3], i6[4]), ca.horzcat(i6[3], i6[1], i6[5]),
                        ca.horzcat(i6[4], i6[5], i6[2]))
        Ia = ca.DM(B) @ It @ ca.DM(B.T)
        self.eq(self.I0, ca.vertcat(Ia[0, 0], Ia[1, 1], Ia[2, 2], Ia[1, 0], Ia[2, 0], Ia[2, 1]))


class Tank(TankContract):
    """Propellant tank: rigid liquid part (``CustomBody`` with ``m0``, ``I0`` at ``h0``) plus
    ``nSloshModes`` pendula (paper Fig. 13-15), data tabulated over the fill level.

    The tank bottom frame is at ``r_tank`` from frame_a, parallel to it; the tank axis ``n_axis``
    (bottom to free surface, resolved in frame_a) defines the lateral axes ``e1``, ``e2`` of the
    pendulum angles (:func:`~vlvl.tanks.pendulum.lateral_axes`: n = z gives e1 = x, e2 = y).

    Ports
    -----
    frame_a : Frame
        Structure frame.
    mdot : RealInput (kg/s)
        Mass flow leaving the tank (positive when draining).
    suppressSloshing : BooleanInput
        Drive the pendula to neutral and hold them while true.
    bus : Bus
        ``m_liq``, ``fill``, ``fillFraction``, ``theta1..3``, ``theta1_norm..3``, ``r_CM_liq``, ``f_liq``,
        ``t_liq``, ``f_slosh``, ``t_slosh`` (the outputs below).
    m_liq : RealOutput (kg)
        Liquid mass. fill : RealOutput (m) fill height; fillFraction : RealOutput (1) m_liq / last row.
    theta1, theta2, theta3 : RealOutput (rad, 2)
        Pendulum angles about e1, e2 (zero for absent modes); theta{i}_norm = theta{i} / theta_max.
    r_CM_liq : RealOutput (m, 3)
        Centre of mass of all the liquid (pendulum masses where they are) relative to frame_a.
    I_liq : RealOutput (kg.m2, 6)
        Inertia of all the liquid about ``r_CM_liq``, resolved in frame_a: the rigid part's tabulated
        ``I0`` about its own CoM plus the parallel-axis terms of the rigid mass ``m0`` and of every
        pendulum mass where it is (what the multibody model carries), ``{I_11, I_22, I_33, I_21, I_31, I_32}``.
    f_liq, t_liq : RealOutput (N, N.m; 3)
        Load of all the liquid on the structure at frame_a (torque about its origin), in frame_a.
    f_slosh, t_slosh : RealOutput (N, N.m; 3)
        The part of it transmitted through the pendulum hinges.
    Parameters
    ----------
    table : dict (structural)
        Arrays over fill levels, rows ordered by strictly increasing ``m_liq`` (kg): ``h_liq`` (m,
        liquid CoM above the bottom), optional ``fill`` (m, default ``2 h_liq``), per mode (shape
        ``(modes, rows)``) ``m`` (kg), ``h`` (m, hinge height above the bottom), ``l`` (m), ``zeta``
        (1); ``m0`` (kg) and ``h0`` (m) unless ``derive_rigid_part``; ``I0`` (rows x 3 x 3 or rows x 6,
        kg.m2, the whole liquid's inertia placed at the rigid part, in tank axes e1, e2, n).
        :func:`~vlvl.tanks.slosh_parameters.cylinder_tank_table` returns one.
    nSloshModes : int (structural)
        0..3 pendula (``pendulum1`` if >= 1, ``pendulum2`` if >= 2, ``pendulum3`` if 3).
    derive_rigid_part : bool (structural)
        Derive ``m0``, ``h0`` from Eqs. 1-2 instead of checking the table's columns.
    m_liq_start : kg (structural)
        Initial liquid mass (default: the last table row, full).
    n_axis : 1 (structural)
        Tank axis resolved in frame_a (default ``{0, 0, 1}``, the vehicle's longitudinal axis z_S, so
        that the angles are about x_S and y_S; with MSL's default World, gravity -y, pass ``{0, 1, 0}``).
    theta_start, w_start : rad, rad/s (structural, nSloshModes x 2)
        Initial pendulum angles and rates.
    r_tank : m
        Vector from frame_a to the tank bottom, resolved in frame_a.
    theta_max : rad
        Validity limit of the pendulum angles (normalization of ``theta{i}_norm``).
    tSuppress : s
        Settling time of the pendula when ``suppressSloshing`` is set (see :class:`Pendulum`).
    g_table : m/s2
        Axial acceleration for which the table's ``zeta`` were computed.
    zetaExponent : 1 (structural)
        The pendula scale their damping ratio with the axial acceleration they feel,
        ``zeta (g_table / a)^zetaExponent`` (0: the table's ``zeta`` as is). The frequencies always
        follow the actual acceleration (``omega = sqrt(a / l)``): the tabulated arm lengths
        ``l = g / omega^2`` do not depend on ``g``. ``Tank.cylinder`` / ``Tank.sphere`` set ``g_table``;
        pass ``zetaExponent=0.25`` (cylinder) or ``0.18`` (sphere) to scale the damping (opt-in: off by
        default, because in zero g the scaled damper made IDAS fail in a tumbling free-vehicle test).

    Initial liquid mass: ``m_liq_start`` (construction), :meth:`set_load`, or at simulate time the
    ordinary start override ``start={"<tank path>.tables.m_liq": kg}`` (any value within the table).
    """

    partial = False
    m_liq = RealOutput(unit="kg", description="Liquid mass")
    fill = RealOutput(unit="m", description="Fill height above the bottom")
    fillFraction = RealOutput(unit="1", description="Liquid mass over the largest tabulated mass")  # noqa: N815
    theta1 = RealOutput(shape=(2,), unit="rad", description="Mode 1 pendulum angles about e1, e2")
    theta2 = RealOutput(shape=(2,), unit="rad", description="Mode 2 pendulum angles about e1, e2")
    theta3 = RealOutput(shape=(2,), unit="rad", description="Mode 3 pendulum angles about e1, e2")
    theta1_norm = RealOutput(shape=(2,), unit="1", description="theta1 / theta_max")
    theta2_norm = RealOutput(shape=(2,), unit="1", description="theta2 / theta_max")
    theta3_norm = RealOutput(shape=(2,), unit="1", description="theta3 / theta_max")
    r_CM_liq = RealOutput(shape=(3,), unit="m", description="Liquid centre of mass relative to frame_a, in frame_a")
    I_liq = RealOutput(shape=(6,), unit="kg.m2", description="Liquid inertia about its own CoM, in frame_a "
                                                             "(I_11, I_22, I_33, I_21, I_31, I_32)")
    f_liq = RealOutput(shape=(3,), unit="N", description="Liquid force on the structure at frame_a, in frame_a")
    t_liq = RealOutput(shape=(3,), unit="N.m", description="Liquid torque on the structure about frame_a")
    f_slosh = RealOutput(shape=(3,), unit="N", description="Pendulum hinge force on the structure, in frame_a")
    t_slosh = RealOutput(shape=(3,), unit="N.m", description="Pendulum hinge torque on the structure about frame_a")
    table = Parameter(None, structural=True, description="Slosh data over fill levels (dict of arrays)")
    derive_rigid_part = Parameter(False, structural=True, description="Derive m0, h0 from Eqs. 1-2")
    m_liq_start = Parameter(None, structural=True, description="Initial liquid mass (kg); default full")
    n_axis = Parameter([0.0, 0.0, 1.0], structural=True, description="Tank axis resolved in frame_a")
    theta_start = Parameter(None, structural=True, description="Initial pendulum angles (nSloshModes x 2)")
    w_start = Parameter(None, structural=True, description="Initial pendulum rates (nSloshModes x 2)")
    theta_max = Parameter(0.35, unit="rad", min=0.0, min_exclusive=True, description="Validity limit of the pendulum angles")
    tSuppress = Parameter(1.0, unit="s", min=0.0, min_exclusive=True, description="Settling time of the sloshing suppression")  # noqa: N815
    g_table = Parameter(9.80665, unit="m/s2", min=0.0, min_exclusive=True,
                        description="Axial acceleration the table's damping ratios were computed for")
    zetaExponent = Parameter(0.0, structural=True,  # noqa: N815
                             description="Damping ratio scales as (g_table / a_axial)^zetaExponent")

    def __init__(self, **kw):
        super().__init__(**kw)
        K = self.nSloshModes
        if not isinstance(K, (int, np.integer)) or not 0 <= K <= 3:
            raise ParameterError(f"{self._path_or_class('nSloshModes')} = {K!r} must be 0, 1, 2 or 3")
        if self.table is None:
            raise ParameterError(f"{self._path_or_class('table')}: a Tank needs a table (or use Tank.cylinder)")
        tab = normalize_table(self.table, int(K), bool(self.derive_rigid_part), where=self._path_or_class())
        self._table = tab
        m_start = tab["m_liq"][-1] if self.m_liq_start is None else float(self.m_liq_start)
        th0 = np.zeros((K, 2)) if self.theta_start is None else np.asarray(self.theta_start, float).reshape(K, 2)
        w0 = np.zeros((K, 2)) if self.w_start is None else np.asarray(self.w_start, float).reshape(K, 2)
        n, _, _ = lateral_axes(self.n_axis)
        self._n = n
        self.mount = FixedTranslation(r=self.r_tank)
        self.tables = TankTables(table=tab, nSloshModes=int(K), n=list(n), m_liq_start=m_start)
        self.liquid = CustomBody()
        self.connect(self.frame_a, self.mount.frame_a)
        self.connect(self.mount.frame_b, self.liquid.frame_a)
        self.connect(self.mdot, self.tables.mdot)
        self.connect(self.tables.m0, self.liquid.m)
        self.connect(self.tables.r_CM0, self.liquid.r_CM)
        self.connect(self.tables.I0, self.liquid.I)
        for i in range(1, K + 1):
            p = Pendulum(n=list(n), theta_start=list(th0[i - 1]), w_start=list(w0[i - 1]), tSuppress=self.tSuppress,
                         zetaExponent=float(self.zetaExponent), g_ref=self.g_table)
            setattr(self, f"pendulum{i}", p)
            self.connect(self.mount.frame_b, p.frame_a)
            for name in ("h", "h_d", "l", "l_d", "m", "zeta"):
                base, _, d = name.partition("_")
                self.connect(getattr(self.tables, f"{base}{i}" + (f"_{d}" if d else "")), getattr(p, name))
            self.connect(self.suppressSloshing, p.suppressSloshing)
        for name in ("m_liq", "fill", "fillFraction", "r_CM_liq", "I_liq", "f_liq", "t_liq", "f_slosh", "t_slosh",
                     "theta1", "theta2", "theta3", "theta1_norm", "theta2_norm", "theta3_norm"):
            self.connect(getattr(self, name), getattr(self.bus, name))

    def visuals(self) -> list:
        """3-D playback (:mod:`vlvl.buses.visuals`): the frame ``<name>`` at ``r_tank`` under ``body``
        with the tank's shape when known (``Tank.cylinder``, ``sphere``, ``domed_cylinder``), and one
        frame per pendulum at its mass (``pendulum<i>.r_m``) with a sphere scaled by its mass."""
        from ..buses.visuals import Shape, VisualFrame
        name = self.name or "tank"
        digits = "".join(c for c in name if c.isdigit())
        colors = [(0.25, 0.45, 0.95), (0.95, 0.55, 0.15), (0.30, 0.75, 0.35), (0.70, 0.35, 0.85)]
        col = colors[(int(digits) - 1 if digits else 0) % len(colors)]
        geo = self.__dict__.get("_shape")
        shapes, meta, R = (), {"path": self.path}, 0.25
        if geo is not None:
            kind, R, H = geo
            meta.update(radius_m=R, length_m=H, shape=kind)
            if kind == "sphere":
                shapes = (Shape("sphere", (2 * R,), offset=(0.0, 0.0, R), color=col + (0.4,)),)
            elif kind == "cylinder":
                shapes = (Shape("cylinder", (2 * R, H), color=col + (0.4,)),)
            else:   # domed: the cylindrical section between its domes (drawn as one cylinder overall)
                shapes = (Shape("cylinder", (2 * R, H), color=col + (0.4,)),)
        out = [VisualFrame(name, "body", tuple(f"r_tank[{i}]" for i in (1, 2, 3)), shapes=shapes, meta=meta)]
        for i in range(1, int(self.nSloshModes) + 1):
            out.append(VisualFrame(f"{name}.pendulum{i}", name, tuple(f"pendulum{i}.r_m[{j}]" for j in (1, 2, 3)),
                                   shapes=(Shape("sphere", (1.6 * R,), color=(0.9, 0.15, 0.1, 1.0),
                                                 scale_by=f"pendulum{i}.m"),),
                                   meta={"mass": f"pendulum{i}.m"}))
        return out

    def set_load(self, m_liq: float):
        """Set the initial liquid mass (kg) of this tank (before compiling); it must lie within the
        table (from its first row, the empty residual, to its last row, full)."""
        tab = self._table
        x = float(m_liq)
        lo, hi = float(tab["m_liq"][0]), float(tab["m_liq"][-1])
        if not lo <= x <= hi * (1 + 1e-12):
            raise ParameterError(f"{self._path_or_class()}: load {x:g} kg is outside the tank's table "
                                 f"[{lo:g}, {hi:g}] kg (empty residual .. full)")
        self.tables._param_values["m_liq_start"] = x
        self.tables._starts["m_liq"] = Start(x, fixed=True)

    def mass_parts(self) -> list:
        """This tank's liquid as one mass part (:mod:`vlvl.buses.mass_properties`)."""
        return [MassPart(self.path or "tank", self.m_liq, self.r_CM_liq, self.I_liq)]

    @property
    def pendula(self) -> list:
        """The pendulum sub-components (length nSloshModes)."""
        return [getattr(self, f"pendulum{i}") for i in range(1, self.nSloshModes + 1)]

    @classmethod
    def cylinder(cls, R, height, rho, fill0=None, n_modes=1, *, g=9.80665, nu=1e-6, n_table=40,
                 fill_min=None, **kw) -> "Tank":
        """Upright flat-bottomed cylinder of radius ``R`` (m) and ``height`` (m) with liquid density
        ``rho`` (kg/m3), filled to ``fill0`` (m, default full), ``n_modes`` pendula from the analytic
        table (:func:`~vlvl.tanks.slosh_parameters.cylinder_tank_table`, axial acceleration ``g`` and
        viscosity ``nu`` for the damping ratio) on ``n_table`` geometrically spaced fill heights from
        ``fill_min`` (default ``0.05 R`` or a twentieth of the height, the empty level) to ``height``
        (the data vary like 1/h at shallow fills; 40 rows keep the interpolated frequency within 0.2 %
        of the analytic one for R = 1 m, height = 3 m)."""
        for name, val in (("R", R), ("height", height), ("rho", rho)):
            if not (isinstance(val, (int, float, np.floating, np.integer)) and np.isfinite(val) and val > 0):
                unit = {"R": "m", "height": "m", "rho": "kg/m3"}[name]
                raise ParameterError(f"Tank.cylinder: {name} = {val!r} {unit} must be a positive finite number "
                                     f"(the {'radius' if name == 'R' else 'liquid density' if name == 'rho' else 'height'} "
                                     f"of the tank)")
        fill_min = min(0.05 * R, height / 20.0) if fill_min is None else float(fill_min)
        fill0 = height if fill0 is None else float(fill0)
        if not fill_min <= fill0 <= height:
            raise ParameterError(f"Tank.cylinder: fill0 = {fill0} m must be within [{fill_min}, {height}] m")
        fills = np.geomspace(fill_min, height, int(n_table))
        tab = cylinder_tank_table(R, fills, rho, g=g, nu=nu, n_modes=n_modes)
        tab = {k: v for k, v in tab.items() if k != "omega"}
        kw.setdefault("g_table", g)
        kw.setdefault("zetaExponent", 0.0)      # opt-in: 0.25 for Mikishev-Dorozhkin, zeta ~ g^-1/4
        tank = cls(table=tab, nSloshModes=n_modes, m_liq_start=rho * np.pi * R ** 2 * fill0, **kw)
        tank._shape = ("cylinder", float(R), float(height))
        return tank

    @classmethod
    def sphere(cls, R, rho, fill0=None, n_modes=1, *, g=9.80665, nu=1e-6, n_table=30, fill_min=None,
               fill_max=None, **kw) -> "Tank":
        """Spherical tank of radius ``R`` (m), liquid density ``rho`` (kg/m3), filled to the height
        ``fill0`` (m above the bottom pole, default ``fill_max``), ``n_modes`` pendula from the
        potential-flow table of :mod:`~vlvl.tanks.axisymmetric_slosh` (hinge at the sphere centre at every
        fill level; damping from the Mikishev-Dorozhkin sphere correlation at ``g`` and ``nu``, scaled
        with the felt acceleration as ``g^-0.18``) on ``n_table`` fill heights from ``fill_min``
        (default ``0.05 R``) to ``fill_max`` (default ``1.9 R``: above it the free surface vanishes
        and so does the slosh mode)."""
        from .axisymmetric_slosh import ZETA_EXPONENT, sphere_contour
        return cls._axisymmetric(sphere_contour(R), rho, fill0, n_modes, g, nu, n_table,
                                 0.05 * R if fill_min is None else fill_min,
                                 1.9 * R if fill_max is None else fill_max, ZETA_EXPONENT["sphere"], "Tank.sphere", kw)

    @classmethod
    def domed_cylinder(cls, R, length, rho, fill0=None, n_modes=1, *, dome=None, g=9.80665, nu=1e-6, n_table=30,
                       fill_min=None, fill_max=None, **kw) -> "Tank":
        """Upright cylinder of radius ``R`` with a cylindrical section ``length`` long between two elliptic
        domes of height ``dome`` (default ``R``: hemispheres), the fill height measured from the bottom
        pole; analog from :mod:`~vlvl.tanks.axisymmetric_slosh` (damping: the cylinder correlation with the
        liquid depth, an assumption) on ``n_table`` fills from ``fill_min`` (default a tenth of the bottom
        dome, or ``0.05 R``) to ``fill_max`` (default 95 % into the top dome)."""
        from .axisymmetric_slosh import ZETA_EXPONENT, domed_cylinder_contour
        c = domed_cylinder_contour(R, length, dome)
        lo = (0.1 * c.dome if c.dome > 0 else 0.05 * R) if fill_min is None else fill_min
        hi = (c.height - 0.05 * c.dome if c.dome > 0 else 0.999 * c.height) if fill_max is None else fill_max
        return cls._axisymmetric(c, rho, fill0, n_modes, g, nu, n_table, lo, hi, ZETA_EXPONENT["cylinder"],
                                 "Tank.domed_cylinder", kw)

    @classmethod
    def _axisymmetric(cls, contour, rho, fill0, n_modes, g, nu, n_table, fill_min, fill_max, p, where, kw):
        from .axisymmetric_slosh import axisymmetric_tank_table
        fill_min, fill_max = float(fill_min), float(fill_max)
        if not 0 < fill_min < fill_max < contour.height:
            raise ParameterError(f"{where}: need 0 < fill_min ({fill_min}) < fill_max ({fill_max}) < tank height "
                                 f"({contour.height}) m")
        fill0 = fill_max if fill0 is None else float(fill0)
        if not fill_min <= fill0 <= fill_max:
            raise ParameterError(f"{where}: fill0 = {fill0} m must be within [{fill_min}, {fill_max}] m")
        fills = np.linspace(fill_min, fill_max, int(n_table))
        tab = axisymmetric_tank_table(contour, fills, rho, g=g, nu=nu, n_modes=max(int(n_modes), 1))
        if int(n_modes) == 0:
            tab = {k: (v[:0] if k in ("m", "h", "l", "zeta", "omega") else v) for k, v in tab.items()}
        tab = {k: v for k, v in tab.items() if k != "omega"}
        m_start = float(np.clip(rho * contour.volume_below(fill0), tab["m_liq"][0], tab["m_liq"][-1]))
        kw.setdefault("g_table", g)
        kw.setdefault("zetaExponent", 0.0)      # opt-in: ZETA_EXPONENT of the shape (p)
        tank = cls(table=tab, nSloshModes=int(n_modes), m_liq_start=m_start, **kw)
        tank._shape = ("sphere" if contour.kind == "sphere" else "domed", float(contour.R), float(contour.height))
        return tank

    def equations(self):
        K = self.nSloshModes
        tb = self.tables
        self.eq(self.m_liq, tb.m_liq)
        self.eq(self.fill, tb.fill)
        self.eq(self.fillFraction, tb.m_liq / float(self._table["m_liq"][-1]))
        Z2 = ca.SX.zeros(2)
        for i in range(1, 4):
            th = getattr(self, f"pendulum{i}").theta if i <= K else Z2
            self.eq(getattr(self, f"theta{i}"), th)
            self.eq(getattr(self, f"theta{i}_norm"), th / self.theta_max)
            if i <= K:       # the pendulum analog holds for |theta| <= theta_max (the data's range)
                self.valid_range(f"theta{i}_norm", -1.0, 1.0,
                                 f"slosh mode {i}: pendulum angle beyond theta_max, the analog is outside its validity")
        r = self.r_tank
        n = ca.DM(self._n)
        first = tb.m0 * (r + n * tb.h0)
        f_s = ca.SX.zeros(3)
        t_s = ca.SX.zeros(3)
        for p in self.pendula:
            first = first + p.m * (r + p.r_m)
            f_s = f_s + p.f_slosh
            t_s = t_s + p.t_slosh + ca.cross(r, p.f_slosh)
        self.eq(self.r_CM_liq, first / tb.m_liq)
        rc = self.r_CM_liq
        I_liq = inertia_matrix(tb.I0) + point_inertia(tb.m0, r + n * tb.h0 - rc)
        for p in self.pendula:
            I_liq = I_liq + point_inertia(p.m, r + p.r_m - rc)
        self.eq(self.I_liq, inertia_vector(I_liq), "liquid inertia about its own CoM")
        self.eq(self.f_slosh, f_s)
        self.eq(self.t_slosh, t_s)
        self.eq(self.f_liq, -self.frame_a.f)
        self.eq(self.t_liq, -self.frame_a.t)
