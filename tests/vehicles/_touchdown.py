"""Shared runs of the touchdown tests (tests/vehicles/test_touchdown*.py, test_tipover.py)."""
import vlvl as vl
from vlvl.apps.scenarios import Registry

G0 = 9.80665


def run_scenario(name, t_end=None, codegen=None):
    """Compile a registered scenario and simulate it with its own span and solver options.

    ``codegen="wait"`` builds the C code before the run: the flagship touchdown takes about 7 min
    compiled from its first step (2.5 min of gcc included) against more than 10 on the CasADi
    virtual machine, which the suite keeps by default (tests/conftest.py). The tip-over and the
    standing scenarios have model structures of their own (another library, another 2.5 min of
    gcc) and run on the VM in less than that.
    """
    sc = Registry().scenario(name)
    model = vl.compile(sc.build(), codegen=codegen)
    res = model.simulate(t_end=sc.t_end if t_end is None else t_end, dt_out=sc.dt_out, inputs=sc.inputs,
                         params=sc.params, **sc.solver_options())
    return model, res


def foot_force_sum(res):
    return sum(res[f"vehicle.contact.bus.footForce[{k}]"] for k in range(1, 5))
