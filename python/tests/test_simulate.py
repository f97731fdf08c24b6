"""simulate() and monte_carlo() against `vds simulate --json`, the series against its CSV, and
determinism (the same seed gives the same series, bit for bit, for any thread count)."""
import csv

import numpy as np
import pytest

import vds
from conftest import same_json

def assert_same_as_simulate(r, j):
    """Every key of the program's JSON in the package's result (the statistics of every
    driveline, the gains and what they hold equal, the warnings), and the same drivelines."""
    same_json(r, j)
    assert set(r["drivelines"]) == set(j["drivelines"])


@pytest.mark.parametrize("kw,args", [
    ({}, []),
    ({"norm": "ratio-sum", "seed": 7}, ["--norm", "ratio-sum", "--seed", 7]),
    ({"norm": "mean-speed", "target": 0.9}, ["--norm", "mean-speed", "--sum", 0.9]),
    ({"drivelines": ["open", "vds"], "dx_m": 0.05}, ["--drivelines", "open,vds", "--step", 0.05]),
    ({"drivelines": "locked,equal-slip,vds", "norm": "ratio-sum", "target": 17.5},
     ["--drivelines", "locked,equal-slip,vds", "--norm", "ratio-sum", "--sum", 17.5]),
])
def test_matches_the_cli(cli, kw, args):
    v = vds.preset("paper-4x4")
    r = vds.simulate(v, distance_m=200.0, **kw)
    j = cli.run("simulate", "--preset", "paper-4x4", "--distance", 200, *args, "--json", "--quiet")
    assert_same_as_simulate(r, j)


def test_default_is_equal_power_with_every_gain():
    """norm="power" by default, as vds simulate: the VDS at the open differentials' power
    (vds) and at the locked driveline's (vds-locked-power); the three gains are the paired
    means of eta over the steps where both move."""
    v = vds.preset("paper-4x4")
    r = vds.simulate(v, distance_m=60.0, series=True)
    assert r["normalization"] == "power" and r["normalization_target"] is None
    assert set(r["drivelines"]) == {"open", "locked", "equal-slip", "vds", "vds-locked-power"}
    ser = r["series"]
    for base, vds_name, key in (("open", "vds", "over_open"),
                                ("locked", "vds-locked-power", "over_locked"),
                                ("equal-slip", "vds", "over_equal_slip")):
        both = ser[base]["mobile"] & ser[vds_name]["mobile"]
        g = r["gains"][key]
        assert g["steps"] == both.sum()
        eta_b = ser[base]["V_x_m_s"][both].mean() / r["V_a_star_m_s"]
        eta_v = ser[vds_name]["V_x_m_s"][both].mean() / r["V_a_star_m_s"]
        assert g["eta_base_mean"] == pytest.approx(eta_b, rel=1e-12)
        assert g["eta_vds_mean"] == pytest.approx(eta_v, rel=1e-12)
        assert r[f"gain_{key}_percent"] == g["gain_percent"] == pytest.approx(
            100 * (eta_v / eta_b - 1), rel=1e-9, abs=1e-12)
    # equal power: each VDS step uses its reference driveline's wheel power
    for base, vds_name in (("open", "vds"), ("locked", "vds-locked-power")):
        both = ser[base]["mobile"] & ser[vds_name]["mobile"]
        P = lambda d: np.sum(ser[d]["torque_N_m"] * ser[d]["omega_rad_s"], axis=0)[both]  # noqa
        assert np.allclose(P(vds_name), P(base), rtol=1e-6)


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
    """Every column of the series CSV; 100 m, where the open differentials stop at 29 steps: the
    CSV leaves those cells empty, the series hold NaN there (mobile False)."""
    v = vds.preset("paper-4x4")
    r = vds.simulate(v, distance_m=100.0, series=True)
    path = tmp_path / "series.csv"
    cli.run("simulate", "--preset", "paper-4x4", "--distance", 100, "--csv", path, "--quiet")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == r["steps"] == 5001
    col = lambda name: np.array([float(x[name]) if x[name] else np.nan for x in rows])  # noqa: E731
    ser, ter = r["series"], r["terrain_series"]
    assert np.allclose(ser["x_m"], col("x_m"), atol=1e-6)
    names = v.wheel_names
    r0 = v.describe()["wheels"]["r0_m"]
    for i, w in enumerate(names):  # the CSV prints 8 significant digits
        assert np.allclose(ter["mu_px"][i], col(f"mu_{w}"), rtol=1e-7)
        assert np.allclose(ter["r_factor"][i] * r0[i], col(f"r_m_{w}"), rtol=1e-7)
    assert set(r["drivelines"]) == {"open", "locked", "equal-slip", "vds", "vds-locked-power"}
    assert (~ser["open"]["mobile"]).sum() == 29
    for d in r["drivelines"]:
        s = ser[d]
        m = s["mobile"]
        assert list(np.where(m, "ok", "x")) == \
            ["ok" if x[f"{d}_status"] == "ok" else "x" for x in rows]

        def close(a, name, atol=0.0):
            printed = col(name)
            return np.array_equal(np.isnan(printed), ~m) and np.array_equal(np.isnan(a), ~m) and \
                np.allclose(a[m], printed[m], rtol=1e-7, atol=atol)
        assert close(s["eta"], f"{d}_eta") and close(s["V_x_m_s"], f"{d}_V_x_m_s")
        assert close(s["s_da"], f"{d}_s_da", 1e-12)
        for i, w in enumerate(names):
            assert close(s["u"][i], f"{d}_u_{w}"), (d, w)
            assert close(s["s"][i], f"{d}_s_{w}", 1e-12), (d, w)
            assert close(s["F_x_N"][i], f"{d}_F_N_{w}", 1e-4), (d, w)
            assert close(s["torque_N_m"][i], f"{d}_T_N_m_{w}", 1e-4), (d, w)
            assert close(s["omega_rad_s"][i], f"{d}_omega_rad_s_{w}"), (d, w)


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
        assert s["u"].shape == (4, r["steps"])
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


def test_monte_carlo_matches_the_cli_for_any_thread_count(cli, tmp_path):
    v = vds.preset("paper-4x4")
    m1 = vds.monte_carlo(v, runs=6, threads=1, distance_m=100.0, seed=5)
    m2 = vds.monte_carlo(v, runs=6, threads=2, distance_m=100.0, seed=5)
    assert _plain(m1) == _plain(m2)
    j = cli.run("simulate", "--preset", "paper-4x4", "--distance", 100, "--runs", 6, "--seed", 5,
                "--json", "--quiet")
    same_json(m1, j["monte_carlo"])
    assert m1["warnings"] == j["warnings"] and m1["normalization"] == j["normalization"]
    # per run: the rows of --runs N --csv (10 significant digits)
    path = tmp_path / "runs.csv"
    cli.run("simulate", "--preset", "paper-4x4", "--distance", 100, "--runs", 6, "--seed", 5,
            "--csv", path, "--quiet")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    p = m1["per_run"]
    assert list(p["seed"]) == [int(x["seed"]) for x in rows] == [5, 6, 7, 8, 9, 10]
    col = lambda name: np.array([float(x[name]) for x in rows])  # noqa: E731
    for k in ("gain_over_open_percent", "gain_over_locked_percent", "gain_over_equal_slip_percent"):
        assert np.allclose(p[k], col(k), rtol=1e-9, atol=1e-12), k
    for k in ("eta_mean", "immobilized_fraction", "motor_limited_fraction"):
        assert set(p[k]) == set(m1["eta_mean"])
        for d, x in p[k].items():
            assert np.allclose(x, col(f"{d}_{k}"), rtol=1e-9, atol=1e-12), (d, k)
    # each run is the single course of its seed
    one = vds.simulate(v, distance_m=100.0, seed=7)
    assert p["gain_over_open_percent"][2] == one["gain_over_open_percent"]
    assert p["gain_over_locked_percent"][2] == one["gain_over_locked_percent"]
    assert p["eta_mean"]["vds"][2] == one["drivelines"]["vds"]["eta_mean"]
    g = m1["gain_over_open_percent"]
    assert np.mean(p["gain_over_open_percent"]) == pytest.approx(g["mean"], rel=1e-12)
    assert np.std(p["gain_over_open_percent"], ddof=1) == pytest.approx(g["std"], rel=1e-10)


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
             ({"target": 1.0}, "target"),  # the default budget is power
             ({"drivelines": []}, "empty"), ({"seed": -1}, "seed"), ({"seed": 2 ** 32}, "seed"),
             ({"seed": 10 ** 400}, "seed"), ({"distance_m": 10 ** 400}, "distance_m: the value is "
                                                                        "beyond the range"),
             ({"drivelines": ["open", "vds", "open"]}, "drivelines: 'open' is given more than once"),
             ({"dx_m": 5e-324}, "dx_m: value 4.94e-324 underflows")]
    for kw, text in cases:
        with pytest.raises(vds.Error) as e:
            vds.simulate(v, **kw)
        assert e.value.status == "invalid_configuration" and text in str(e.value), kw
    with pytest.raises(vds.Error) as e:
        vds.simulate(v, drivelines=["open", "diff"])
    assert e.value.status == "unknown_name" and "allowed: open, locked, equal-slip, vds" in str(e.value)
    for kw, text in (({"runs": 0}, "runs: value 0"), ({"runs": 10 ** 400}, "runs: the value is out"),
                     ({"threads": -1}, "threads"), ({"threads": 2 ** 70}, "threads"),
                     ({"seed": 4294967290, "runs": 7}, "the last seed would be 4294967296")):
        with pytest.raises(vds.Error) as e:
            vds.monte_carlo(v, **kw)
        assert e.value.status == "invalid_configuration" and text in str(e.value), kw
    with pytest.raises(TypeError):
        vds.simulate(v, seed=1.5)
    with pytest.raises(TypeError):
        vds.monte_carlo(v, runs="4")
