"""`vlvl campaign`: a scenario with its default campaign, a campaign file, --set and clear errors."""
import json

from vlvl.apps.cli import main
from vlvl.apps.scenarios import Registry, Scenario

from ..core.models import MassSpringDamper


def _reg():
    return Registry(scenarios={"msd": lambda: Scenario(
        "msd", "mass-spring-damper", MassSpringDamper, t_end=1.0, dt_out=0.01,
        campaign={"dispersions": {"spring.c": "normal(100, 5)"}, "metrics": {"s_end": "final:mass.s"},
                  "criteria": {"s_end": ("<", 1.0)}})})


def test_campaign_command(tmp_path, capsys):
    out = tmp_path / "mc"
    f = tmp_path / "c.toml"
    f.write_text('runs = 5\nseed = 2\n[dispersions]\n"mass.m" = "uniform(1.5, 2.5)"\n[metrics]\nv = "maxabs:mass.v"\n')
    code = main(["campaign", "msd", "--workers", "0", "--file", str(f), "--set", "mass.s=tnormal(0.1,0.01,0.05,0.15)",
                 "--out", str(out), "--no-progress"], registry=_reg())
    assert code == 0
    text = capsys.readouterr().out
    assert "5 runs" in text and "pass rate 1.000" in text
    summ = json.loads((out / "summary.json").read_text())
    assert summ["runs"] == 5 and set(summ["metrics"]) == {"s_end", "v"}
    header = (out / "campaign.csv").read_text().splitlines()[0].split(",")
    assert {"spring.c", "mass.m", "mass.s", "s_end", "v", "pass"} <= set(header)


def test_campaign_command_errors(tmp_path, capsys):
    reg = _reg()
    assert main(["campaign", "msd", "--workers", "0", "--set", "nosuch=normal(1,1)", "--out", str(tmp_path / "a")],
                registry=reg) == 1
    assert "nosuch" in capsys.readouterr().err
    assert main(["campaign", "msd", "--workers", "0", "--set", "spring.c=gauss(1,1)", "--out", str(tmp_path / "b")],
                registry=reg) == 1
    assert "gauss" in capsys.readouterr().err
    bad = tmp_path / "bad.toml"
    bad.write_text("runs = [")
    assert main(["campaign", "msd", "--file", str(bad)], registry=reg) == 1
    assert "bad.toml" in capsys.readouterr().err
