"""Shared runs of the touchdown tests (tests/vehicles/test_touchdown*.py, test_tipover.py)."""
import vlvl as vl
from vlvl.apps.scenarios import Registry

G0 = 9.80665


def run_scenario(name, t_end=None):
    """Compile a registered scenario and simulate it with its own span and solver options.

    The C code is built before the run (``codegen="wait"``): these runs take minutes, about three
    times longer on the CasADi virtual machine than compiled, and the suite keeps the VM by default
    (tests/conftest.py). The scenarios share one model structure, so the library the first builds
    (about 2.5 min of gcc) is loaded by the others from the suite's cache.
    """
    sc = Registry().scenario(name)
    model = vl.compile(sc.build(), codegen="wait")
    res = model.simulate(t_end=sc.t_end if t_end is None else t_end, dt_out=sc.dt_out, inputs=sc.inputs,
                         params=sc.params, **sc.solver_options())
    return model, res


def foot_force_sum(res):
    return sum(res[f"vehicle.contact.bus.footForce[{k}]"] for k in range(1, 5))
