"""A named linear state-space model ``dx/dt = A dx + B du``, ``dy = C dx + D du`` about a point.

Produced by :meth:`vlvl.Model.linearize`. Deviations ``dx = x - x0``, ``du = u - u0``,
``dy = y - y0`` are taken from the operating point (``x0``, ``u0``, ``y0``). Exports: MATLAB
``.mat`` in the layout MATLAB's ``ss`` takes (:meth:`LinearSystem.to_mat`), python-control
(:meth:`LinearSystem.to_control`, when that package is installed).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .errors import VlvlError


@dataclass
class LinearSystem:
    """State-space matrices with the names of states, inputs and outputs.

    Attributes
    ----------
    A, B, C, D : ndarray
        ``(nx, nx)``, ``(nx, nu)``, ``(ny, nx)``, ``(ny, nu)``; time in s, SI units of the variables.
    state_names, input_names, output_names : list of str
        Dotted paths of the model (1-based indices).
    x0, u0, y0 : ndarray
        Values at the operating point.
    t : float
        Model time of the operating point (s).
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    state_names: list
    input_names: list
    output_names: list
    x0: np.ndarray = field(default_factory=lambda: np.zeros(0))
    u0: np.ndarray = field(default_factory=lambda: np.zeros(0))
    y0: np.ndarray = field(default_factory=lambda: np.zeros(0))
    t: float = 0.0
    model_name: str = ""

    # ---------------------------------------------------------------- analysis
    @property
    def nx(self):
        return self.A.shape[0]

    def poles(self) -> np.ndarray:
        """Eigenvalues of A (rad/s), sorted by real part then imaginary part."""
        ev = np.linalg.eigvals(self.A) if self.nx else np.zeros(0, complex)
        return ev[np.lexsort((ev.imag, ev.real))]

    def _io(self, inp, out):
        i = self._index(self.input_names, inp, "input")
        o = self._index(self.output_names, out, "output")
        return i, o

    @staticmethod
    def _index(names, key, what):
        if isinstance(key, (int, np.integer)):
            return int(key)
        if key in names:
            return names.index(key)
        raise VlvlError(f"'{key}' is not an {what} of this linear system; {what}s: {', '.join(names)}")

    def zeros(self, inp=0, out=0, minimal: bool = True) -> np.ndarray:
        """Zeros of the channel ``inp`` -> ``out`` (finite roots of its numerator).

        With ``minimal=True`` (default) the decoupling zeros, i.e. the modes that the channel
        does not see (a zero equal to a pole within 1e-7 relative, e.g. the yaw slosh pair seen from a
        pitch channel), are cancelled one for one with their poles, as in a minimal realization.
        """
        import scipy.linalg as sla
        i, o = self._io(inp, out)
        n = self.nx
        M = np.block([[self.A, self.B[:, [i]]], [self.C[[o], :], self.D[[o], [i]].reshape(1, 1)]])
        N = np.zeros_like(M)
        N[:n, :n] = np.eye(n)
        ev = sla.eigvals(M, N)
        ev = ev[np.isfinite(ev)]
        ev = ev[np.abs(ev) < 1e12]
        if not minimal:
            return ev
        poles = list(self.poles())
        keep = []
        for z in ev:
            d = [abs(z - p) for p in poles]
            k = int(np.argmin(d)) if d else -1
            if k >= 0 and d[k] <= 1e-7 * max(1.0, abs(z)):
                poles.pop(k)
            else:
                keep.append(z)
        return np.array(keep, dtype=complex)

    def frequency_response(self, omega, inp=0, out=0) -> np.ndarray:
        """Complex response ``C (j w I - A)^-1 B + D`` of one channel at the angular frequencies ``omega``."""
        i, o = self._io(inp, out)
        omega = np.atleast_1d(np.asarray(omega, dtype=float))
        eye = np.eye(self.nx)
        out_ = np.empty(omega.shape, dtype=complex)
        for k, w in enumerate(omega):
            out_[k] = (self.C[o] @ np.linalg.solve(1j * w * eye - self.A, self.B[:, i]) + self.D[o, i])
        return out_

    def simulate(self, t, u=None, dx0=None):
        """Response of the deviations to ``u`` (array (len(t), nu) of deviations, or None) from ``dx0``.

        Returns ``(dy, dx)`` arrays over ``t`` (exact zero-order-hold discretization per step).
        """
        import scipy.linalg as sla
        t = np.asarray(t, dtype=float)
        nu = self.B.shape[1]
        u = np.zeros((len(t), nu)) if u is None else np.asarray(u, dtype=float).reshape(len(t), nu)
        x = np.zeros(self.nx) if dx0 is None else np.asarray(dx0, dtype=float).copy()
        xs = np.zeros((len(t), self.nx))
        xs[0] = x
        for k in range(1, len(t)):
            h = t[k] - t[k - 1]
            M = np.zeros((self.nx + nu, self.nx + nu))
            M[:self.nx, :self.nx] = self.A * h
            M[:self.nx, self.nx:] = self.B * h
            E = sla.expm(M)
            x = E[:self.nx, :self.nx] @ x + E[:self.nx, self.nx:] @ u[k - 1]
            xs[k] = x
        ys = xs @ self.C.T + u @ self.D.T
        return ys, xs

    # ---------------------------------------------------------------- exports
    def to_mat(self, path):
        """Write A, B, C, D, StateName, InputName, OutputName (and x0, u0, y0, t) for MATLAB.

        In MATLAB: ``S = load('lin.mat'); sys = ss(S.A, S.B, S.C, S.D, 'StateName', S.StateName,
        'InputName', S.InputName, 'OutputName', S.OutputName);``
        """
        import scipy.io
        from pathlib import Path

        def cell(names):
            arr = np.empty((len(names), 1), dtype=object)
            for k, n in enumerate(names):
                arr[k, 0] = n
            return arr
        path = Path(path)
        try:
            scipy.io.savemat(str(path), {
                "A": self.A, "B": self.B, "C": self.C, "D": self.D,
                "StateName": cell(self.state_names), "InputName": cell(self.input_names),
                "OutputName": cell(self.output_names), "x0": self.x0.reshape(-1, 1),
                "u0": self.u0.reshape(-1, 1), "y0": self.y0.reshape(-1, 1), "t": float(self.t),
                "model": self.model_name}, oned_as="column")
        except OSError as exc:
            raise VlvlError(f"cannot write '{path}': {exc.strerror or exc}") from None
        return path

    def to_control(self):
        """A python-control ``StateSpace`` with the names (needs the optional ``control`` package).

        python-control does not allow ``.`` in signal names: it is written ``_`` there
        (``mass.s`` -> ``mass_s``); the order of states, inputs and outputs is kept.
        """
        try:
            import control
        except ImportError:
            raise VlvlError("to_control() needs python-control: pip install 'vlvl[control]'") from None
        def clean(names):
            return [n.replace(".", "_") for n in names]
        return control.ss(self.A, self.B, self.C, self.D, states=clean(self.state_names),
                          inputs=clean(self.input_names), outputs=clean(self.output_names),
                          name=self.model_name or None)

    def __repr__(self):
        return (f"<LinearSystem {self.model_name} at t = {self.t:g} s: {self.nx} states, "
                f"{len(self.input_names)} inputs, {len(self.output_names)} outputs>")
