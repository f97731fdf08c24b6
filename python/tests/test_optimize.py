"""optimize() against `vds optimize --json`, for every normalization and option."""
import numpy as np
import pytest

import vds
from conftest import same, same_list

SCALARS = {"eta_vmp": "eta_vmp", "V_x_m_s": "V_x", "s_da": "s_da", "s_dv": "s_dv",
           "V_a_star_m_s": "V_a_star", "budget_used": "budget_used"}
WHEEL = {"u": "u", "omega_rad_s": "omega", "torque_N_m": "torque", "power_W": "power", "s": "s",
         "F_x_N": "F_x", "m_H": "m_H"}


def assert_same_as_optimize(r, j):
    assert r["status"] == j["status"] == "ok"
    assert r["norm"] == j["normalization"] and r["no_skid"] == j["no_skid"]
    assert same(r["target"], j["normalization_target"])
    assert r["speed_bounded"] == j["speed_bounded"]
    for py, c in SCALARS.items():
        assert same(r[py], j[c]), (py, r[py], j[c])
    for py, c in WHEEL.items():
        assert same_list(r[py], [w[c] for w in j["wheels"]]), py
    names = r["wheel_names"] if "wheel_names" in r else None
    active = sorted((i, c) for i, cs in enumerate(r["active_names"]) for c in cs)
    wheel_index = {w["name"]: i for i, w in enumerate(j["wheels"])}
    assert active == sorted((wheel_index[a["wheel"]], a["constraint"])
                            for a in j["active_constraints"]), names


CASES = [
    ("paper-4x4", {}, []),
    ("paper-4x4", {"norm": "mean-speed"}, ["--norm", "mean-speed"]),
    ("paper-4x4", {"norm": "power"}, ["--norm", "power"]),
    ("paper-4x4", {"norm": "power", "target": 50000.0}, ["--norm", "power", "--sum", "50000"]),
    ("paper-4x4", {"target": 2.1 * 4.3 * 2}, ["--sum", repr(2.1 * 4.3 * 2)]),
    ("paper-4x4", {"norm": "none", "u_max": 5.0}, ["--norm", "none", "--u-max", "5"]),
    ("paper-4x4", {"u_min": 4.2, "u_max": 4.4}, ["--u-min", "4.2", "--u-max", "4.4"]),
    ("paper-4x4", {"no_skid": False, "u_max": 8.6}, ["--allow-skid", "--u-max", "8.6"]),
    ("paper-4x4-ev", {}, []),
    ("paper-4x4-ev", {"norm": "power"}, ["--norm", "power"]),
]


@pytest.mark.parametrize("preset,kw,args", CASES)
def test_matches_the_cli(cli, preset, kw, args):
    r = vds.optimize(vds.preset(preset), **kw)
    j = cli.run("optimize", "--preset", preset, *args, "--json")
    assert_same_as_optimize(r, j)


def test_mu_and_radius_lists_match_the_cli(cli):
    """`--mu` and `--radius` replace the vehicle's values as Vehicle.replace does."""
    mu, r0 = [0.3, 0.6, 0.45, 0.5], [0.50, 0.51, 0.49, 0.5]
    v = vds.preset("paper-4x4").replace(mu_px=mu, r0_m=r0)
    j = cli.run("optimize", "--preset", "paper-4x4", "--mu", ",".join(map(str, mu)),
                "--radius", ",".join(map(str, r0)), "--norm", "mean-speed", "--json")
    assert_same_as_optimize(vds.optimize(v, norm="mean-speed"), j)


def test_vehicle_file_with_motor_limits(cli, data):
    v = vds.load_vehicle(data / "example-6x6.json")
    j = cli.run("optimize", "--vehicle", data / "example-6x6.json", "--norm", "power", "--json")
    assert_same_as_optimize(vds.optimize(v, norm="power"), j)


def test_optimum_is_at_least_any_feasible_point():
    """An independent check: no point of the ratio-sum budget's grid beats the optimum."""
    v = vds.preset("paper-4x4")
    best = vds.optimize(v)["eta_vmp"]
    U = 4 * 4.3
    for u1 in np.linspace(3.0, 5.6, 27):
        u2 = U / 2 - u1
        eta = vds.evaluate(v, [u1, u1, u2, u2])["eta_vmp"]
        assert eta <= best * (1 + 1e-12)
    # ratio-sum: the budget is used up
    r = vds.optimize(v)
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
    with pytest.raises(TypeError):
        vds.optimize(v, norm=3)


def test_physical_outcomes():
    v = vds.preset("paper-4x4").replace(F_sum_N=60000.0)
    with pytest.raises(vds.Error) as e:
        vds.optimize(v)
    assert e.value.status == "immobilized" and e.value.code == 1
    with pytest.raises(vds.Error) as e:  # no open-differential power to normalize with
        vds.optimize(v, norm="power")
    assert e.value.status == "immobilized" and "give target=P" in str(e.value)
    # a ratio sum the bounds cannot meet: infeasible
    with pytest.raises(vds.Error) as e:
        vds.optimize(vds.preset("paper-4x4"), target=100.0)
    assert e.value.status == "infeasible" and e.value.code == 3
