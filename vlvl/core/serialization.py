"""Pickling of objects that hold many CasADi SX expressions, in one batch.

CasADi pickles every :class:`casadi.SX` on its own (``SX.__getstate__`` serializes the matrix with
its whole expression graph). A compiled :class:`~vlvl.core.model.Model` holds thousands of them
(every variable's symbol, the flat and the reduced equations, the alias substitutions), so the
default pickle serializes the shared subexpressions many times over and spends most of its time in
per-object overhead: 0.73 s to dump and 0.55 s to load callisto-slosh's model (5.7 MB).

:func:`dumps` replaces every SX met while pickling by a reference (a ``dispatch_table`` entry) and
serializes all of them at once as the outputs of one SX :class:`casadi.Function` whose inputs are
their symbols; :func:`loads` deserializes that function and calls it on its own input symbols, so
the expressions come back over one shared set of symbols (a variable's symbol in ``model.flat`` is
the very symbol the equations depend on, as before pickling) with their names. Other CasADi objects
(functions, DM) keep CasADi's own pickling. callisto-slosh: 0.36 s to dump and 0.14 s to load.

The payload is a pickle: load only what this library wrote (a user's own cache directory, a Dask
worker of one's own cluster), as for any pickle.
"""
from __future__ import annotations

import contextvars
import copyreg
import io
import pickle

import casadi as ca

__all__ = ["dumps", "loads", "sx_batch"]

#: Format tag of the payload; bump when the layout changes (the model cache keys on it).
FORMAT = 1


_EXPRESSIONS: contextvars.ContextVar = contextvars.ContextVar("vlvl_sx_expressions")


def _expression(k: int):
    """Unpickling of a set-aside SX: the k-th expression of the batch being loaded."""
    return _EXPRESSIONS.get()[k]


class _SXPickler(pickle.Pickler):
    """Pickler that sets every :class:`casadi.SX` aside (by identity) for one batched serialization.

    A ``dispatch_table`` entry for the SX type (only SX objects reach Python code; ``persistent_id``
    would be called for every object pickled)."""

    def __init__(self, file):
        super().__init__(file, protocol=pickle.HIGHEST_PROTOCOL)
        self.sx = []
        self._index = {}
        self.dispatch_table = {**copyreg.dispatch_table, ca.SX: self._reduce_sx}

    def _reduce_sx(self, obj):
        k = self._index.get(id(obj))
        if k is None:
            k = self._index[id(obj)] = len(self.sx)
            self.sx.append(obj)                # keeps obj alive: its id cannot be reused meanwhile
        return _expression, (k,)


def sx_batch(expressions: list) -> ca.Function:
    """One SX function whose outputs are ``expressions`` and whose inputs are all their symbols
    (each a scalar input, in the order :func:`casadi.symvar` finds them)."""
    if not expressions:
        return ca.Function("sx_batch", [], [])
    symbols = ca.symvar(ca.veccat(*expressions))
    # a model has thousands of both (callisto-touchdown: 10,511 symbols, 20,209 expressions): no
    # warning about CasADi's advisory max_io limit
    return ca.Function("sx_batch", symbols, list(expressions), {"max_io": 0})


def dumps(obj) -> bytes:
    """Pickle ``obj`` with its SX expressions serialized in one batch (see the module docstring)."""
    buf = io.BytesIO()
    pickler = _SXPickler(buf)
    with ca.global_pickle_context():       # functions and DM inside obj: CasADi's pickling
        pickler.dump(obj)
    batch = sx_batch(pickler.sx).serialize() if pickler.sx else ""
    return pickle.dumps((FORMAT, batch, buf.getvalue()), protocol=pickle.HIGHEST_PROTOCOL)


def loads(payload: bytes):
    """Inverse of :func:`dumps`."""
    fmt, batch, body = pickle.loads(payload)
    if fmt != FORMAT:
        raise ValueError(f"payload format {fmt}, this version reads {FORMAT}")
    expressions = []
    if batch:
        fn = ca.Function.deserialize(batch)
        expressions = fn.call(fn.sx_in()) if fn.n_in() else [ca.SX(v) for v in fn.call([])]
    token = _EXPRESSIONS.set(expressions)
    try:
        with ca.global_unpickle_context():
            return pickle.loads(body)
    finally:
        _EXPRESSIONS.reset(token)
