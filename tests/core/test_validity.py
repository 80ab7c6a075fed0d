"""Validity ranges (Component.valid_range): checked on the recorded rows after a run, reported in
res.metadata["validity"] and as a ValidityWarning naming the component; never an error, never silent."""
import warnings

import numpy as np
import pytest

import vlvl as vl


class Ramp(vl.Component):
    """x' = 1 from 0, y = 2 x; the model is declared valid for x <= 0.5 and y >= -1."""

    x = vl.Variable(0.0, fixed=True)
    y = vl.RealOutput()

    def equations(self):
        self.eq(self.der(self.x), 1.0)
        self.eq(self.y, 2 * self.x)
        self.valid_range("x", hi=0.5, message="ramp beyond its calibrated span")
        self.valid_range("y", lo=-1.0)


def _run(t_end):
    model = vl.compile(Ramp())
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        res = model.simulate(t_end=t_end, dt_out=0.01)
    return res, [w for w in caught if issubclass(w.category, vl.ValidityWarning)]


def test_inside_the_range_nothing_is_reported():
    res, caught = _run(0.4)
    assert res.metadata["validity"] == [] and caught == []


def test_an_excursion_is_reported_with_name_component_bound_and_times():
    res, caught = _run(1.0)
    (v,) = res.metadata["validity"]
    assert v["name"] == "x" and v["component"] == "(root)" and v["hi"] == 0.5 and v["lo"] is None
    assert v["t_first"] == pytest.approx(0.51, abs=1e-9)              # first recorded row beyond 0.5
    assert v["worst"] == pytest.approx(1.0) and v["t_worst"] == pytest.approx(1.0)
    assert len(caught) == 1
    text = str(caught[0].message)
    assert "outside its validity from t = 0.51 s" in text and "ramp beyond its calibrated span" in text
    assert np.isfinite(res.final("x"))                                 # the result is kept: a warning only


def test_valid_range_declaration_errors_name_the_component():
    class Bad(vl.Component):
        x = vl.Variable(0.0, fixed=True)

        def equations(self):
            self.eq(self.der(self.x), 1.0)
            self.valid_range("nope", hi=1.0)

    with pytest.raises(vl.ModelDefinitionError, match="valid_range.*'nope'"):
        vl.compile(Bad())

    class NoBound(Bad):
        def equations(self):
            self.eq(self.der(self.x), 1.0)
            self.valid_range("x")

    with pytest.raises(vl.ModelDefinitionError, match="lower or an upper bound"):
        vl.compile(NoBound())
