"""evaluate() and open_differential() against `vds eval --json` and the model's invariants."""
import json
import math

import numpy as np
import pytest

import vds
from conftest import same, same_json, same_list

# the per-wheel keys of `vds eval --json` (wheels[]): evaluate() has each as an array
WHEEL = ("u", "m_H", "s", "F_x_N", "torque_N_m", "omega_rad_s", "power_W", "V_t_m_s")


def assert_same_as_eval(r, j):
    """Every key of the program's JSON in the package's result, wheels as per-wheel arrays. The
    two differences (docs/python.md): the program's top-level power_W (the sum) is power_sum_W,
    and its motor_limit warnings (its own text) are in motor_limits_exceeded / beyond_limits."""
    assert r["status"] == j["status"]
    full = j["eta_vmp"] is not None
    # where the vehicle does not move the program prints null, the package leaves the key out
    printed = {k: v for k, v in j.items() if full or v is not None or k in r}
    same_json(r, printed, skip=("wheels", "power_W", "warnings"))
    assert same(r.get("power_sum_W"), j["power_W"])
    for k in WHEEL:
        printed = [w[k] for w in j["wheels"]]
        if not full and printed[0] is None:
            assert k not in r  # undefined where the vehicle does not move: left out, never NaN
            continue
        assert isinstance(r[k], np.ndarray) and r[k].dtype == np.float64
        assert same_list(r[k], printed), k
    assert r["beyond_limits"] == [w["beyond_limits"] for w in j["wheels"]]
    theirs = [w for w in j["warnings"] if w["code"] != "motor_limit"]
    assert r["warnings"] == theirs
    limited = any(r["beyond_limits"]) or r["motor_limits_exceeded"]
    assert bool(limited) == any(w["code"] == "motor_limit" for w in j["warnings"])


def eval_both(cli, v_args, vehicle, expect=0, **kw):
    """evaluate(vehicle, **kw) and `vds eval V_ARGS ... --json` with the same options."""
    args = list(v_args)
    opt = {"ratios": "--ratios", "driveline": "--driveline", "mu_px": "--mu", "r0_m": "--radius",
           "F_sum_N": "--F-sum", "grade_deg": "--grade"}
    for k, v in kw.items():
        args += [opt[k], ",".join(map(repr, v)) if isinstance(v, (list, tuple)) else v]
    j = cli.run("eval", *args, "--json", expect=expect)
    if expect == 0:
        return vds.evaluate(vehicle, **kw), j
    with pytest.raises(vds.Error) as e:
        vds.evaluate(vehicle, **kw)
    assert e.value.status == j["status"] and e.value.code > 0
    return e.value.result, j


def test_paper_4x4_at_u_fd_is_the_cli_value(cli):
    r, j = eval_both(cli, ["--preset", "paper-4x4"], vds.preset("paper-4x4"), ratios=[4.3] * 4)
    assert r["eta_vmp"] == j["eta_vmp"]
    assert r["eta_vmp"] == pytest.approx(0.917142718091, abs=1e-12)
    assert r["driveline"] == "ratios" and r["grade_deg"] is None and r["warnings"] == []
    assert_same_as_eval(r, j)


@pytest.mark.parametrize("ratios", [[4.0, 4.0, 4.6, 4.6], [4.773896, 4.773896, 4.256104, 4.256104],
                                    [3.1, 5.2, 4.4, 4.0], [0.5, 0.5, 8.0, 8.0]])
def test_ratios_match_the_cli(cli, ratios):
    v = vds.preset("paper-4x4")
    j = cli.run("eval", "--preset", "paper-4x4", "--ratios", ",".join(map(repr, ratios)), "--json")
    assert_same_as_eval(vds.evaluate(v, np.array(ratios)), j)


def test_slip_loss_warning_is_the_library_s(cli):
    """0.5 on the front, 8 on the rear: the front wheels spin; the library's slip_loss warning,
    word for word as the program prints it."""
    r = vds.evaluate(vds.preset("paper-4x4"), [0.5, 0.5, 8.0, 8.0])
    assert [w["code"] for w in r["warnings"]] == ["slip_loss"]
    assert r["warnings"][0]["message"].startswith("these ratios: the slip power loss")
    loss = float(np.sum(r["F_x_N"] * (r["V_t_m_s"] - r["V_x_m_s"])))
    assert loss / r["power_sum_W"] > 0.30  # the rule of docs/warnings.md, recomputed


@pytest.mark.parametrize("name", ["paper-4x4.json", "paper-2x-axle.json", "example-6x6.json",
                                  "paper-4x4-ev.json"])
def test_vehicle_files_match_the_cli(cli, data, name):
    v = vds.load_vehicle(data / name)
    ratios = [v.describe()["u_fd"] * (0.9 + 0.05 * i) for i in range(v.n_wheels)]
    j = cli.run("eval", "--vehicle", data / name, "--ratios", ",".join(map(repr, ratios)), "--json")
    assert_same_as_eval(vds.evaluate(v, ratios), j)


@pytest.mark.parametrize("preset", ["paper-4x4", "paper-4x4-ev"])
@pytest.mark.parametrize("driveline", ["open", "locked", "vds"])
def test_drivelines_match_the_cli(cli, preset, driveline):
    r, j = eval_both(cli, ["--preset", preset], vds.preset(preset), driveline=driveline)
    assert r["driveline"] == driveline
    assert_same_as_eval(r, j)
    if driveline == "vds":
        assert r["normalization"] == "power" and r["held_equal"] == j["held_equal"]
        # the budget is the open differentials' wheel power, used up
        P_open = vds.evaluate(vds.preset(preset), driveline="open")["power_sum_W"]
        assert r["normalization_target"] == pytest.approx(P_open, rel=1e-12)
        assert r["power_sum_W"] == pytest.approx(P_open, rel=1e-9)


def test_open_driveline_is_the_core_s_open_differential():
    """Two paths to the same driveline: the quasi-static driveline of vds eval and the core's
    vds_open_differential give the same state (no motor limits on paper-4x4)."""
    v = vds.preset("paper-4x4")
    a, b = vds.evaluate(v, driveline="open"), vds.open_differential(v)
    for k in ("eta_vmp", "V_x_m_s", "s_da"):
        assert a[k] == pytest.approx(b[k], rel=1e-12), k
    for k in ("u", "F_x_N", "torque_N_m", "omega_rad_s"):
        assert np.allclose(a[k], b[k], rtol=1e-12), k


@pytest.mark.parametrize("kw", [
    {"mu_px": [0.3, 0.6, 0.45, 0.5], "ratios": [4.3] * 4},
    {"F_sum_N": 0.0, "driveline": "vds"},  # no load: the open differentials' 0 W is a budget
    {"r0_m": [0.50, 0.51, 0.49, 0.5], "driveline": "locked"},
    {"F_sum_N": 9000.0, "driveline": "vds"},
    {"grade_deg": 3.0, "ratios": [4.2, 4.2, 4.4, 4.4]},
    {"mu_px": 0.4, "F_sum_N": 8000.0, "grade_deg": -2.0, "driveline": "open"},
])
def test_conditions_match_the_cli(cli, kw):
    r, j = eval_both(cli, ["--preset", "paper-4x4"], vds.preset("paper-4x4"), **kw)
    assert_same_as_eval(r, j)


def test_grade_changes_F_sum_by_the_weight_component():
    """--grade on a vehicle given by F_sum (grade 0): F_sum + m g sin(grade); the loads stay."""
    v = vds.preset("paper-4x4")
    d = v.describe()
    r = vds.evaluate(v, [4.3] * 4, grade_deg=5.0)
    expect = d["F_sum_N"] + d["mass_kg"] * d["g_m_s2"] * math.sin(math.radians(5.0))
    assert r["F_sum_N"] == pytest.approx(expect, rel=1e-14) and r["grade_deg"] == 5.0
    assert r["F_x_N"].sum() == pytest.approx(expect, rel=1e-12)  # Eq. (26) carries the new F_sum
    again = vds.evaluate(v, [4.3] * 4, F_sum_N=expect)  # the same instant, given as a force
    assert again["eta_vmp"] == r["eta_vmp"]


def test_motor_limits_per_wheel(cli):
    """paper-4x4-ev, every u_i = 1: the rear motors would need 79 kW of their 60 kW."""
    v = vds.preset("paper-4x4-ev")
    r, j = eval_both(cli, ["--preset", "paper-4x4-ev"], v, expect=3, ratios=[1.0] * 4)
    assert r["status"] == "motor_limited" and r["motor_limits_exceeded"] == ["power"]
    assert r["beyond_limits"] == [[], [], ["power"], ["power"]]
    P_max = v.describe()["wheels"]["P_max_W"]
    assert list(r["power_W"] > P_max) == [False, False, True, True]  # recomputed from the state
    assert_same_as_eval(r, j)


def test_central_motor_limit(cli):
    """Locked ratios at F_sum = 40 kN: the central motor (the wheels' torques summed) cannot."""
    v = vds.preset("paper-4x4-ev")
    r, j = eval_both(cli, ["--preset", "paper-4x4-ev"], v, expect=3, driveline="locked",
                     F_sum_N=40000.0)
    assert r["status"] == "motor_limited" and r["motor_limits_exceeded"] == ["torque"]
    assert r["beyond_limits"] == [[]] * 4
    T_max = v.describe()["wheels"]["T_max_N_m"]
    assert np.sum(np.abs(r["torque_N_m"])) > np.sum(T_max)
    assert_same_as_eval(r, j)


def test_model_invariants():
    """Eq. (26): the forces carry F_sum; Eqs. (29) and (30) agree; s_dv = 1 - eta (Eq. 22)."""
    v = vds.preset("paper-4x4")
    r = vds.evaluate(v, [4.0, 4.0, 4.6, 4.6])
    F_sum = v.describe()["F_sum_N"]
    assert r["F_x_N"].sum() == pytest.approx(F_sum, rel=1e-12)
    assert r["eta_vmp_eq30"] == pytest.approx(r["eta_vmp"], rel=1e-13)
    assert r["s_dv"] == pytest.approx(1.0 - r["eta_vmp"], abs=1e-15)
    assert r["V_x_m_s"] == pytest.approx(r["eta_vmp"] * r["V_a_star_m_s"], rel=1e-13)
    assert np.allclose(r["torque_N_m"], r["F_x_N"] * v.describe()["wheels"]["r0_m"], rtol=1e-14)
    assert r["power_sum_W"] == pytest.approx(np.sum(r["torque_N_m"] * r["omega_rad_s"]), rel=1e-13)


def test_immobilized_raises_with_the_kinematic_part(cli, tmp_path):
    v = vds.preset("paper-4x4").replace(F_sum_N=60000.0)  # above mu sum R_z = 42246 N
    with pytest.raises(vds.Error) as e:
        vds.evaluate(v, [4.3] * 4)
    assert e.value.status == "immobilized" and e.value.code == 1
    assert "immobilized" in str(e.value) and str(e.value).startswith("vds.evaluate(): ")
    f = tmp_path / "heavy.json"
    f.write_text(json.dumps(v.to_dict()))
    j = cli.run("eval", "--vehicle", f, "--ratios", "4.3,4.3,4.3,4.3", "--json", expect=3)
    assert j["status"] == "immobilized" and j["eta_vmp"] is None
    part = e.value.result
    assert part["status"] == "immobilized"
    assert "eta_vmp" not in part and "F_x_N" not in part  # undefined: left out, never NaN
    assert_same_as_eval(part, j)
    # the same through the overrides
    with pytest.raises(vds.Error) as e:
        vds.evaluate(vds.preset("paper-4x4"), [4.3] * 4, F_sum_N=60000.0)
    assert e.value.status == "immobilized" and same(e.value.result["V_a_m_s"], j["V_a_m_s"])


def test_vds_driveline_without_an_open_budget(cli):
    """At 15 deg the open differentials are immobilized: no default budget for the VDS."""
    p = cli.run("eval", "--preset", "paper-4x4-ev", "--driveline", "vds", "--grade", 15, expect=3)
    assert "immobilized" in p.stderr
    with pytest.raises(vds.Error) as e:
        vds.evaluate(vds.preset("paper-4x4-ev"), driveline="vds", grade_deg=15.0)
    assert e.value.status == "immobilized" and "norm='power', target=P" in str(e.value)


def test_open_differential_equal_torques():
    v = vds.preset("paper-4x4")
    r = vds.open_differential(v)
    d = v.describe()
    assert r["status"] == "ok"
    assert np.allclose(r["torque_N_m"], r["torque_N_m"][0], rtol=1e-13)  # T_i = T
    assert r["F_x_N"].sum() == pytest.approx(d["F_sum_N"], rel=1e-12)
    assert r["torque_N_m"][0] == pytest.approx(d["F_sum_N"] / np.sum(1 / d["wheels"]["r0_m"]),
                                               rel=1e-12)
    # the ratios that give the same wheel speeds reproduce the state through evaluate()
    again = vds.evaluate(v, r["u"])
    assert again["eta_vmp"] == pytest.approx(r["eta_vmp"], rel=1e-12)


def test_ratio_errors():
    v = vds.preset("paper-4x4")
    with pytest.raises(vds.Error) as e:
        vds.evaluate(v, [4.3, 4.3, 4.3])
    assert e.value.status == "invalid" and e.value.code == -1
    assert "ratios has 3 values; allowed: 4" in str(e.value)
    for bad in (-1.0, 0.0, float("nan"), float("inf"), 1e9, float("1e400")):
        with pytest.raises(vds.Error) as e:
            vds.evaluate(v, [4.3, 4.3, bad, 4.3])
        assert e.value.status == "invalid" and "ratios[2]" in str(e.value)
        assert "allowed: 4.3e-06 <= value <= 4300000" in str(e.value)
    with pytest.raises(TypeError, match="ratios must be a sequence of 4 numbers"):
        vds.evaluate(v, "4.3,4.3,4.3,4.3")
    with pytest.raises(TypeError, match="ratios\\[1\\] must be a real number"):
        vds.evaluate(v, [4.3, "x", 4.3, 4.3])
    with pytest.raises(TypeError, match="vehicle must be a vds.Vehicle"):
        vds.evaluate(None, [4.3] * 4)
    with pytest.raises(TypeError, match="vehicle must be a vds.Vehicle"):
        vds.evaluate({"name": "paper-4x4"}, [4.3] * 4)


def test_huge_numbers_are_errors_naming_the_argument():
    """An int no double holds (10**400) is a vds.Error naming the argument, as an out-of-range
    float is, never a bare OverflowError."""
    v = vds.preset("paper-4x4")
    with pytest.raises(vds.Error) as e:
        vds.evaluate(v, [10 ** 400] * 4)
    assert e.value.status == "invalid" and "ratios[0]: the value is beyond the range of a double" \
        in str(e.value) and "allowed: 4.3e-06 <= value <= 4300000" in str(e.value)
    for kw, name in (({"F_sum_N": 10 ** 400}, "F_sum_N"), ({"grade_deg": -10 ** 400}, "grade_deg"),
                     ({"mu_px": 10 ** 400}, "mu_px"),
                     ({"r0_m": [0.5, 0.5, 0.5, 10 ** 400]}, "r0_m[3]"),
                     ({"F_sum_N": float("1e400")}, "F_sum_N"), ({"grade_deg": 1e300}, "grade_deg")):
        with pytest.raises(vds.Error) as e:
            vds.evaluate(v, [4.3] * 4, **kw)
        assert e.value.status == "invalid", kw
        assert str(e.value).startswith(f"vds.evaluate(): {name}"), kw
    with pytest.raises(vds.Error) as e:
        vds.optimize(v, target=10 ** 400)
    assert e.value.status == "invalid_configuration" and "target" in str(e.value)


def test_driveline_and_condition_errors():
    v = vds.preset("paper-4x4")
    with pytest.raises(vds.Error) as e:
        vds.evaluate(v)
    assert e.value.status == "invalid_configuration" and "give ratios" in str(e.value)
    with pytest.raises(vds.Error) as e:
        vds.evaluate(v, [4.3] * 4, driveline="open")
    assert e.value.status == "invalid_configuration" and "not both" in str(e.value)
    with pytest.raises(vds.Error) as e:
        vds.evaluate(v, driveline="tcs")
    assert e.value.status == "unknown_name" and "allowed: open, locked, vds" in str(e.value)
    with pytest.raises(TypeError):
        vds.evaluate(v, driveline=1)
    with pytest.raises(vds.Error) as e:
        vds.evaluate(v, [4.3] * 4, mu_px=[0.5, 0.5, 9.0, 0.5])
    assert e.value.status == "invalid" and "mu_px[2]: value 9 is out of range; allowed: 0.001" \
        in str(e.value)
    with pytest.raises(vds.Error) as e:
        vds.evaluate(v, [4.3] * 4, grade_deg=90.0)
    assert e.value.status == "invalid" and "grade_deg" in str(e.value) and "89" in str(e.value)
    with pytest.raises(TypeError):
        vds.evaluate(v, [4.3] * 4, F_sum_N="9000")
