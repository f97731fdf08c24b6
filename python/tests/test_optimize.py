"""optimize() against `vds optimize --json`, for every normalization and option."""
import numpy as np
import pytest

import vds
from conftest import same_json

WHEEL = ("u", "omega_rad_s", "torque_N_m", "power_W", "s", "F_x_N", "m_H")


def assert_same_as_optimize(r, j):
    """Every key of the program's JSON in the package's result (wheels as per-wheel arrays),
    the warnings word for word."""
    assert r["status"] == j["status"] == "ok"
    same_json(r, j, skip=("wheels",))
    for k in WHEEL:
        same_json(r[k], [w[k] for w in j["wheels"]], k)
    # active_names is active_constraints per wheel
    wheel_index = {w["name"]: i for i, w in enumerate(j["wheels"])}
    assert sorted((i, c) for i, cs in enumerate(r["active_names"]) for c in cs) == \
        sorted((wheel_index[a["wheel"]], a["constraint"]) for a in j["active_constraints"])


CASES = [
    ("paper-4x4", {}, []),
    ("paper-4x4", {"norm": "ratio-sum"}, ["--norm", "ratio-sum"]),
    ("paper-4x4", {"norm": "mean-speed"}, ["--norm", "mean-speed"]),
    ("paper-4x4", {"norm": "power", "target": 50000.0}, ["--norm", "power", "--sum", "50000"]),
    ("paper-4x4", {"norm": "ratio-sum", "target": 2.1 * 4.3 * 2},
     ["--norm", "ratio-sum", "--sum", repr(2.1 * 4.3 * 2)]),
    ("paper-4x4", {"norm": "none", "u_max": 5.0}, ["--norm", "none", "--u-max", "5"]),
    ("paper-4x4", {"u_min": 4.2, "u_max": 4.4}, ["--u-min", "4.2", "--u-max", "4.4"]),
    ("paper-4x4", {"norm": "ratio-sum", "no_skid": False, "u_max": 8.6},
     ["--norm", "ratio-sum", "--allow-skid", "--u-max", "8.6"]),
    ("paper-4x4-ev", {}, []),
    ("paper-4x4-ev", {"norm": "ratio-sum"}, ["--norm", "ratio-sum"]),
    ("paper-4x4-ev", {"F_sum_N": 30000.0}, ["--F-sum", 30000]),
    ("paper-4x4", {"grade_deg": 4.0, "norm": "mean-speed"}, ["--grade", 4, "--norm", "mean-speed"]),
    ("paper-4x4", {"F_sum_N": 0.0}, ["--F-sum", 0]),  # no load: a budget of 0 W (eta_above_one)
]


@pytest.mark.parametrize("preset,kw,args", CASES)
def test_matches_the_cli(cli, preset, kw, args):
    r = vds.optimize(vds.preset(preset), **kw)
    j = cli.run("optimize", "--preset", preset, *args, "--json")
    assert_same_as_optimize(r, j)


def test_default_is_equal_power():
    """norm="power" by default, as vds optimize: the budget is the open differentials' wheel
    power, and the optimum uses it up."""
    v = vds.preset("paper-4x4")
    r = vds.optimize(v)
    P_open = vds.evaluate(v, driveline="open")["power_sum_W"]
    assert r["normalization"] == "power" and r["normalization_target"] == pytest.approx(P_open)
    assert r["power_sum_W"] == pytest.approx(P_open, rel=1e-9) and r["budget_used"] == \
        pytest.approx(1.0, rel=1e-9)
    assert "the open differentials'" in r["held_equal"]


def test_warnings_match_the_cli(cli):
    """norm none: the library's norm_none warning (eta then measures the bounds)."""
    r = vds.optimize(vds.preset("paper-4x4"), norm="none", u_max=5.0)
    assert "norm_none" in [w["code"] for w in r["warnings"]]
    j = cli.run("optimize", "--preset", "paper-4x4", "--norm", "none", "--u-max", 5, "--json")
    assert r["warnings"] == j["warnings"]


def test_mu_and_radius_match_the_cli(cli):
    """`--mu` and `--radius`: the optimizer's overrides and Vehicle.replace give the program's
    numbers."""
    mu, r0 = [0.3, 0.6, 0.45, 0.5], [0.50, 0.51, 0.49, 0.5]
    j = cli.run("optimize", "--preset", "paper-4x4", "--mu", ",".join(map(str, mu)),
                "--radius", ",".join(map(str, r0)), "--norm", "mean-speed", "--json")
    v = vds.preset("paper-4x4")
    assert_same_as_optimize(vds.optimize(v, norm="mean-speed", mu_px=mu, r0_m=r0), j)
    replaced = vds.optimize(v.replace(mu_px=mu, r0_m=r0), norm="mean-speed")
    assert_same_as_optimize(replaced, j)


def test_vehicle_file_with_motor_limits(cli, data):
    v = vds.load_vehicle(data / "example-6x6.json")
    j = cli.run("optimize", "--vehicle", data / "example-6x6.json", "--norm", "power", "--json")
    assert_same_as_optimize(vds.optimize(v, norm="power"), j)


def test_optimum_is_at_least_any_feasible_point():
    """An independent check: no point of the ratio-sum budget's grid beats the optimum."""
    v = vds.preset("paper-4x4")
    best = vds.optimize(v, norm="ratio-sum")["eta_vmp"]
    U = 4 * 4.3
    for u1 in np.linspace(3.0, 5.6, 27):
        u2 = U / 2 - u1
        eta = vds.evaluate(v, [u1, u1, u2, u2])["eta_vmp"]
        assert eta <= best * (1 + 1e-12)
    # ratio-sum: the budget is used up
    r = vds.optimize(v, norm="ratio-sum")
    assert r["u"].sum() == pytest.approx(U, rel=1e-12) and r["budget_used"] == pytest.approx(1.0)


def test_problem_errors():
    v = vds.preset("paper-4x4")
    with pytest.raises(vds.Error) as e:
        vds.optimize(v, norm="ratio")
    assert e.value.status == "unknown_name"
    with pytest.raises(vds.Error) as e:
        vds.optimize(v, norm="none", target=1.0)
    assert e.value.status == "invalid_configuration" and "no meaning" in str(e.value)
    with pytest.raises(vds.Error) as e:
        vds.optimize(v, u_min=5.0, u_max=4.0)
    assert e.value.status == "invalid_configuration" and "u_max[0] = 4 must be above" in str(e.value)
    for bad in (float("nan"), -1.0, 0.0):
        with pytest.raises(vds.Error) as e:
            vds.optimize(v, target=bad)
        assert e.value.status == "invalid_configuration" and "target" in str(e.value)
    with pytest.raises(vds.Error) as e:
        vds.optimize(v, u_max=[8.0, 8.0])
    assert e.value.status == "invalid" and "u_max has 2 values" in str(e.value)
    with pytest.raises(vds.Error) as e:
        vds.optimize(v, u_min=[10 ** 400] * 4)
    assert e.value.status == "invalid" and "u_min[0]: the value is beyond" in str(e.value)
    with pytest.raises(TypeError):
        vds.optimize(v, norm=3)


def test_physical_outcomes(cli):
    v = vds.preset("paper-4x4").replace(F_sum_N=60000.0)
    with pytest.raises(vds.Error) as e:
        vds.optimize(v, norm="ratio-sum")
    assert e.value.status == "immobilized" and e.value.code == 1
    with pytest.raises(vds.Error) as e:  # no open-differential power to normalize with
        vds.optimize(v)
    assert e.value.status == "immobilized" and "give target=P" in str(e.value)
    j = cli.run("optimize", "--preset", "paper-4x4", "--F-sum", 60000, "--json", expect=3)
    assert j["status"] == e.value.status
    assert j["message"].replace("give --sum P", "give target=P [W]") in str(e.value)
    # open differentials that cannot move (FL on ice), a VDS that can with a budget given
    mu = [0.05, 0.5, 0.5, 0.5]
    with pytest.raises(vds.Error) as e:
        vds.optimize(vds.preset("paper-4x4"), mu_px=mu)
    assert e.value.status == "immobilized" and "open differentials are immobilized" in str(e.value)
    r = vds.optimize(vds.preset("paper-4x4"), target=50000.0, mu_px=mu)
    j = cli.run("optimize", "--preset", "paper-4x4", "--mu", ",".join(map(str, mu)), "--sum", 50000,
                "--json")
    assert_same_as_optimize(r, j)
    assert r["power_sum_W"] == pytest.approx(50000.0, rel=1e-9)
    # a ratio sum the bounds cannot meet: infeasible
    with pytest.raises(vds.Error) as e:
        vds.optimize(vds.preset("paper-4x4"), norm="ratio-sum", target=100.0)
    assert e.value.status == "infeasible" and e.value.code == 3
