"""simulate() and monte_carlo() against `vds simulate --json`, the series against its CSV, and
determinism (the same seed gives the same series, bit for bit, for any thread count)."""
import csv

import numpy as np
import pytest

import vds
from conftest import same

STATS = {"steps": "steps", "immobilized_fraction": "immobilized_fraction",
         "infeasible_fraction": "infeasible_fraction",
         "motor_limited_fraction": "motor_limited_fraction", "eta_mean": "eta_mean",
         "eta_std": "eta_std", "eta_min": "eta_min", "eta_max": "eta_max",
         "V_mean_m_s": "V_mean", "V_std_m_s": "V_std", "V_min_m_s": "V_min",
         "V_max_m_s": "V_max", "V_time_mean_m_s": "V_time_mean",
         "slip_power_loss_mean_W": "slip_power_loss_mean",
         "tractive_efficiency_mean": "tractive_efficiency_mean", "dF_LR_max_N": "dF_LR_max",
         "alpha_max_deg": "alpha_max_deg"}


def assert_same_as_simulate(r, j):
    assert r["seed"] == j["seed"] and r["n_points"] == j["steps"] and r["norm"] == j["normalization"]
    assert same(r["V_a_star_m_s"], j["V_a_star"])
    # the power normalization adds vds-locked-power (the VDS with the locked driveline's power)
    assert set(r["drivelines"]) - set(j["drivelines"]) <= {"vds-locked-power"}
    for name in j["drivelines"]:
        st = r["drivelines"][name]
        for py, c in STATS.items():
            assert same(st[py], j["drivelines"][name][c]), (name, py, st[py], j["drivelines"][name][c])
        assert all(same(a, b) for a, b in zip(st["dF_LR_max_per_axle_N"],
                                               j["drivelines"][name]["dF_LR_max_per_axle"]))
    g = r["gain_over_open"]
    assert same(g["gain_percent"], j["gain_percent"]) and same(g["gain_V_percent"], j["gain_V_percent"])
    assert g["steps"] == j["paired_steps"]


@pytest.mark.parametrize("kw,args", [
    ({}, []),
    ({"norm": "power", "seed": 7}, ["--norm", "power", "--seed", 7]),
    ({"norm": "mean-speed", "target": 0.9}, ["--norm", "mean-speed", "--sum", 0.9]),
    ({"drivelines": ["open", "vds"], "dx_m": 0.05}, ["--drivelines", "open,vds", "--step", 0.05]),
])
def test_matches_the_cli(cli, kw, args):
    v = vds.preset("paper-4x4")
    r = vds.simulate(v, distance_m=200.0, **kw)
    j = cli.run("simulate", "--preset", "paper-4x4", "--distance", 200, *args, "--json", "--quiet")
    assert_same_as_simulate(r, j)


def test_terrain_file_and_ev_vehicle_match_the_cli(cli, data):
    v = vds.load_vehicle(data / "paper-4x4-ev.json")
    t = vds.load_terrain(data / "mud-patch.json", v)
    r = vds.simulate(v, t, distance_m=150.0, norm="power")
    j = cli.run("simulate", "--vehicle", data / "paper-4x4-ev.json", "--terrain",
                data / "mud-patch.json", "--distance", 150, "--norm", "power", "--json", "--quiet")
    assert r["terrain"] == j["terrain"]
    assert_same_as_simulate(r, j)
    assert "vds-locked-power" in r["drivelines"]  # the power normalization's gain over locked


def test_series_match_the_cli_csv(cli, tmp_path):
    v = vds.preset("paper-4x4")
    r = vds.simulate(v, distance_m=20.0, series=True)
    path = tmp_path / "series.csv"
    cli.run("simulate", "--preset", "paper-4x4", "--distance", 20, "--csv", path, "--quiet")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == r["n_points"] == 1001
    col = lambda name: np.array([float(x[name]) for x in rows])  # noqa: E731
    ser, ter = r["series"], r["terrain_series"]
    assert np.allclose(ser["x_m"], col("x_m"), atol=1e-6)
    names = v.wheel_names
    r0 = v.describe()["wheels"]["r0_m"]
    for i, w in enumerate(names):  # the CSV prints 8 significant digits
        assert np.allclose(ter["mu_px"][i], col(f"mu_{w}"), rtol=1e-7)
        assert np.allclose(ter["r_factor"][i] * r0[i], col(f"r_{w}"), rtol=1e-7)
    for d in ("open", "locked", "equal-slip", "vds"):
        s = ser[d]
        assert list(np.where(s["mobile"], "ok", "x")) == \
            ["ok" if x[f"{d}_status"] == "ok" else "x" for x in rows]
        assert np.allclose(s["eta"], col(f"{d}_eta"), rtol=1e-7)
        assert np.allclose(s["V_x_m_s"], col(f"{d}_V_x"), rtol=1e-7)
        for i, w in enumerate(names):
            assert np.allclose(s["u"][i], col(f"{d}_u_{w}"), rtol=1e-7)
            assert np.allclose(s["F_x_N"][i], col(f"{d}_F_{w}"), rtol=1e-7, atol=1e-4)
            assert np.allclose(s["torque_N_m"][i], col(f"{d}_T_{w}"), rtol=1e-7, atol=1e-4)


def test_series_agree_with_the_statistics_and_the_terrain():
    v = vds.preset("paper-4x4")
    r = vds.simulate(v, distance_m=100.0, series=True)
    for d, st in r["drivelines"].items():
        s = r["series"][d]
        moving = s["mobile"] & (s["V_x_m_s"] > 0)
        assert moving.sum() == st["mobile_steps"]
        # the statistics' eta is V_x over the nominal vehicle's V_a*; the series' eta is the
        # model's eta_vmp at the instant (Eq. 29 with that instant's radii)
        V = s["V_x_m_s"][moving]
        assert np.mean(V) == pytest.approx(st["V_mean_m_s"], rel=1e-12)
        assert np.mean(V) / r["V_a_star_m_s"] == pytest.approx(st["eta_mean"], rel=1e-12)
        assert s["u"].shape == (4, r["n_points"])
    t = vds.terrain_preset("nsl").sample(v, distance_m=100.0, dx_m=0.02, seed=1)
    for k in ("mu_px", "r_factor", "k"):
        assert np.array_equal(t[k], r["terrain_series"][k])


def test_same_seed_same_series_other_seed_other_series():
    v = vds.preset("paper-4x4")
    a = vds.simulate(v, distance_m=50.0, seed=3, series=True)
    b = vds.simulate(v, distance_m=50.0, seed=3, series=True)
    c = vds.simulate(v, distance_m=50.0, seed=4, series=True)
    for d in vds.DRIVELINES:
        for k in ("eta", "V_x_m_s", "u", "F_x_N", "omega_rad_s", "status_code"):
            assert a["series"][d][k].tobytes() == b["series"][d][k].tobytes(), (d, k)
        assert a["series"][d]["eta"].tobytes() != c["series"][d]["eta"].tobytes()
    assert a["terrain_series"]["mu_px"].tobytes() == b["terrain_series"]["mu_px"].tobytes()


def test_monte_carlo_matches_the_cli_for_any_thread_count(cli):
    v = vds.preset("paper-4x4")
    m1 = vds.monte_carlo(v, runs=6, threads=1, distance_m=100.0, seed=5)
    m2 = vds.monte_carlo(v, runs=6, threads=2, distance_m=100.0, seed=5)
    assert _plain(m1) == _plain(m2)
    j = cli.run("simulate", "--preset", "paper-4x4", "--distance", 100, "--runs", 6, "--seed", 5,
                "--json", "--quiet")["monte_carlo"]
    g = m1["gain_over_open"]
    assert m1["runs"] == j["runs"] == 6 and m1["seed_first"] == j["seed_first"]
    assert same(g["mean_percent"], j["gain_mean"]) and same(g["std_percent"], j["gain_std"])
    assert same(g["ci95_lo_percent"], j["gain_ci95"][0])
    assert same(g["ci95_hi_percent"], j["gain_ci95"][1])
    for d, x in m1["eta_mean"].items():
        assert same(x, j["eta_mean"][d]), d
    # each run is the single course of its seed
    p = m1["per_run"]
    assert list(p["seed"]) == [5, 6, 7, 8, 9, 10]
    one = vds.simulate(v, distance_m=100.0, seed=7)
    assert p["gain_over_open_percent"][2] == one["gain_over_open"]["gain_percent"]
    assert p["eta_mean"]["vds"][2] == one["drivelines"]["vds"]["eta_mean"]
    assert np.mean(p["gain_over_open_percent"]) == pytest.approx(g["mean_percent"], rel=1e-12)


def _plain(d):
    """A result with arrays as bytes, for exact comparison."""
    if isinstance(d, dict):
        return {k: _plain(v) for k, v in d.items()}
    if isinstance(d, np.ndarray):
        return d.tobytes()
    return d


def test_configuration_errors():
    v = vds.preset("paper-4x4")
    cases = [({"distance_m": 0.0}, "distance_m"), ({"dx_m": 20.0}, "dx_m"),
             ({"distance_m": 1e6, "dx_m": 1e-5}, "at most 2e7"),
             ({"norm": "none"}, "cannot drive a course"), ({"norm": "power", "target": 1.0}, "target"),
             ({"drivelines": []}, "empty"), ({"seed": -1}, "seed"), ({"seed": 2 ** 32}, "seed")]
    for kw, text in cases:
        with pytest.raises(vds.Error) as e:
            vds.simulate(v, **kw)
        assert e.value.status == "invalid_configuration" and text in str(e.value), kw
    with pytest.raises(vds.Error) as e:
        vds.simulate(v, drivelines=["open", "diff"])
    assert e.value.status == "unknown_name" and "allowed: open, locked, equal-slip, vds" in str(e.value)
    with pytest.raises(vds.Error) as e:
        vds.monte_carlo(v, runs=0)
    assert e.value.status == "invalid_configuration"
    with pytest.raises(TypeError):
        vds.simulate(v, seed=1.5)
    with pytest.raises(TypeError):
        vds.monte_carlo(v, runs="4")
