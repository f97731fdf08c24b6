"""evaluate() and open_differential() against the vds program and the model's invariants."""
import json

import numpy as np
import pytest

import vds
from conftest import same, same_list

# evaluate()'s keys and the names `vds eval --json` gives the same numbers
SCALARS = {"r_a0_m": "r_a0", "r_a0_star_m": "r_a0_star", "V_a_m_s": "V_a",
           "V_a_star_m_s": "V_a_star", "eta_vmp": "eta_vmp", "eta_vmp_eq30": "eta_vmp_eq30",
           "s_dv": "s_dv", "s_da": "s_da", "V_x_m_s": "V_x", "residual_N": "residual_N"}
WHEEL = {"u": "u", "m_H": "m_H", "s": "s", "F_x_N": "F_x", "torque_N_m": "torque",
         "omega_rad_s": "omega", "V_t_m_s": "V_t"}


def assert_same_as_eval(r, j):
    assert r["status"] == j["status"] == "ok"
    for py, c in SCALARS.items():
        assert same(r[py], j[c]), (py, r[py], j[c])  # the same code: equal as printed
    for py, c in WHEEL.items():
        assert isinstance(r[py], np.ndarray) and r[py].dtype == np.float64
        assert same_list(r[py], [w[c] for w in j["wheels"]]), py


def test_paper_4x4_at_u_fd_is_the_cli_value(cli):
    r = vds.evaluate(vds.preset("paper-4x4"), [4.3] * 4)
    j = cli.run("eval", "--preset", "paper-4x4", "--ratios", "4.3,4.3,4.3,4.3", "--json")
    assert r["eta_vmp"] == j["eta_vmp"]
    assert r["eta_vmp"] == pytest.approx(0.917142718091, abs=1e-12)
    assert_same_as_eval(r, j)


@pytest.mark.parametrize("ratios", [[4.0, 4.0, 4.6, 4.6], [4.773896, 4.773896, 4.256104, 4.256104],
                                    [3.1, 5.2, 4.4, 4.0], [0.5, 0.5, 8.0, 8.0]])
def test_ratios_match_the_cli(cli, ratios):
    r = vds.evaluate(vds.preset("paper-4x4"), np.array(ratios))
    j = cli.run("eval", "--preset", "paper-4x4", "--ratios", ",".join(map(repr, ratios)), "--json")
    assert_same_as_eval(r, j)


@pytest.mark.parametrize("name", ["paper-4x4.json", "paper-2x-axle.json", "example-6x6.json",
                                  "paper-4x4-ev.json"])
def test_vehicle_files_match_the_cli(cli, data, name):
    v = vds.load_vehicle(data / name)
    ratios = [v.describe()["u_fd"] * (0.9 + 0.05 * i) for i in range(v.n_wheels)]
    r = vds.evaluate(v, ratios)
    j = cli.run("eval", "--vehicle", data / name, "--ratios", ",".join(map(repr, ratios)), "--json")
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
    assert same(part["r_a0_m"], j["r_a0"]) and same(part["V_a_m_s"], j["V_a"])
    assert same_list(part["m_H"], [w["m_H"] for w in j["wheels"]])
    assert "eta_vmp" not in part and "F_x_N" not in part  # undefined: left out, never NaN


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
    for bad in (-1.0, 0.0, float("nan"), float("inf"), 1e9):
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
