"""drive() against `vds drive --json` and its CSV: the time-domain vehicle, its metrics, the
steady state, the series and the Monte Carlo; determinism; errors."""
import csv
import json
import re

import numpy as np
import pytest

import vds
from conftest import same

METRICS = ["distance_m", "time_s", "V_mean_m_s", "eta_mean", "energy_Wh_per_km",
           "motor_power_mean_W", "slip_power_loss_mean_W", "lateral_power_loss_mean_W",
           "circulating_power_mean_W", "brake_power_loss_mean_W", "differential_power_loss_mean_W",
           "resistance_power_mean_W", "kinetic_energy_change_J", "energy_balance_error",
           "path_rms_m", "path_max_m", "V_steady_m_s"]


def assert_same_as_drive(r, j, vehicle):
    assert r["course"] == j["course"] and r["mode"]["name"] == j["mode"]["name"]
    assert r["mode"]["holds_equal"] == j["mode"]["holds_equal"]
    assert same(r["V_a_star_m_s"], j["V_a_star_m_s"]) and r["seed"] == j["seed"]
    assert same(r["vds_latency_ms"], j["vds_latency_ms"]) and r["warnings"] == j["warnings"]
    assert set(r["drivelines"]) == set(j["drivelines"])
    for name, m in r["drivelines"].items():
        c = j["drivelines"][name]
        assert m["status"] == c["status"] and m["completed"] == c["completed"]
        assert m["steps"] == c["steps"] and m["stuck_events"] == c["stuck_events"]
        for k in METRICS:
            assert same(m[k], c[k]), (name, k, m[k], c[k])
        assert {k: v for k, v in m["extra"].items()} == pytest.approx(c["extra"], rel=1e-15)
        assert ("estimator" in m) == ("estimator" in c)
        if "estimator" in c:
            wm, wc = m["estimator"].pop("wheels"), c["estimator"].pop("wheels")
            assert m["estimator"] == pytest.approx(c["estimator"], rel=1e-15)
            assert set(wm) == set(wc) == set(vehicle.wheel_names)
            for w in wc:
                assert wm[w] == pytest.approx(wc[w], rel=1e-15)
        if c.get("steady"):
            for i, w in enumerate(vehicle.wheel_names):
                for k in ("s", "F_x_N", "R_z_N", "T_N_m", "omega_rad_s"):
                    assert same(m["steady"][k][i], c["steady"]["wheels"][w][k]), (name, w, k)


@pytest.mark.parametrize("kw,args", [
    ({}, []),
    ({"course": "circle:40", "drivelines": ["open", "vds-oracle"]},
     ["--course", "circle:40", "--drivelines", "open,vds-oracle"]),
    ({"mode": "speed", "speed_m_s": 3.0, "steady": False, "seed": 4},
     ["--mode", "speed", "--speed", 3, "--no-steady", "--seed", 4]),
    ({"mode": "power", "power_W": 50000.0, "drivelines": "locked,ev-slip"},
     ["--mode", "power:50000", "--drivelines", "locked,ev-slip"]),
    ({"drivelines": ["vds"], "latency_s": 0.05, "steady": False},
     ["--drivelines", "vds", "--latency-ms", 50, "--no-steady"]),
])
def test_matches_the_cli(cli, kw, args):
    v = vds.preset("paper-4x4-ev")
    r = vds.drive(v, distance_m=15.0, **kw)
    j = cli.run("drive", "--preset", "paper-4x4-ev", "--distance", 15, *args, "--json", "--quiet")
    assert_same_as_drive(r, j, v)


def test_series_match_the_cli_csv(cli, tmp_path):
    v = vds.preset("paper-4x4-ev")
    r = vds.drive(v, distance_m=8.0, drivelines=["open", "vds-oracle"], steady=False, series=True,
                  series_every_s=0.05)
    path = tmp_path / "drive.csv"
    cli.run("drive", "--preset", "paper-4x4-ev", "--distance", 8, "--drivelines",
            "open,vds-oracle", "--no-steady", "--csv", path, "--csv-every", 0.05, "--quiet")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    for name in ("open", "vds-oracle"):
        s = r["series"][name]
        mine = [x for x in rows if x["driveline"] == name]
        assert len(mine) == len(s["t_s"]) > 10
        for col, values in s.items():
            printed = np.array([float(x[col]) if x[col] else np.nan for x in mine])
            assert np.allclose(values, printed, rtol=1e-8, atol=1e-9, equal_nan=True), (name, col)


def test_same_seed_same_series():
    v = vds.preset("paper-4x4-ev")
    kw = dict(distance_m=6.0, drivelines=["ev-torque"], steady=False, series=True)
    a, b = vds.drive(v, seed=2, **kw), vds.drive(v, seed=2, **kw)
    c = vds.drive(v, seed=3, **kw)
    sa, sb, sc = a["series"]["ev-torque"], b["series"]["ev-torque"], c["series"]["ev-torque"]
    assert all(sa[k].tobytes() == sb[k].tobytes() for k in sa)
    assert sa["V_x_m_s"].tobytes() != sc["V_x_m_s"].tobytes()


def test_monte_carlo_matches_the_cli(cli):
    v = vds.preset("paper-4x4-ev")
    kw = dict(distance_m=8.0, drivelines=["locked", "vds-oracle"], steady=False, runs=3, seed=2)
    m1 = vds.drive(v, threads=1, **kw)["monte_carlo"]
    m2 = vds.drive(v, threads=2, **kw)["monte_carlo"]
    j = cli.run("drive", "--preset", "paper-4x4-ev", "--distance", 8, "--drivelines",
                "locked,vds-oracle", "--no-steady", "--runs", 3, "--seed", 2, "--json",
                "--quiet")["monte_carlo"]
    assert m1["runs"] == 3 and m1["paired_reference"] == j["paired_reference"] == "locked"
    for name in ("locked", "vds-oracle"):
        for key in ("V_mean_m_s", "eta_mean", "energy_Wh_per_km", "V_gain_percent_vs_reference"):
            for q in ("mean", "std", "ci95_lo", "ci95_hi"):
                assert same(m1["drivelines"][name][key][q], j["drivelines"][name][key][q]), \
                    (name, key, q)
                assert m1["drivelines"][name][key][q] == m2["drivelines"][name][key][q]
        runs = m1["per_run"][name]
        assert runs["V_mean_m_s"].shape == (3,) and runs["completed"].all()
        assert np.mean(runs["V_mean_m_s"]) == pytest.approx(
            m1["drivelines"][name]["V_mean_m_s"]["mean"], rel=1e-12)


def test_sensors_of_the_vehicle_file_match_the_cli(cli, tmp_path):
    """A vehicle file's sensors section reaches the estimated VDS (vds driveline) as in the
    program; another ground-speed sensor gives other estimates."""
    d = vds.preset("paper-4x4-ev").to_dict()
    assert "sensors" not in d  # the preset has the default sensors
    d["sensors"] = {"ground_latency_s": 0.05, "ground_noise_m_s": 0.2, "encoder_rate_hz": 500.0}
    v = vds.vehicle_from_dict(d)
    f = tmp_path / "sensors.json"
    f.write_text(json.dumps(v.to_dict()))
    kw = dict(distance_m=10.0, drivelines=["vds"], steady=False)
    r = vds.drive(v, **kw)
    j = cli.run("drive", "--vehicle", f, "--distance", 10, "--drivelines", "vds", "--no-steady",
                "--json", "--quiet")
    assert_same_as_drive(r, j, v)
    plain = vds.drive(vds.preset("paper-4x4-ev"), **kw)
    assert r["drivelines"]["vds"]["estimator"]["speed_rms_error_m_s"] != \
        plain["drivelines"]["vds"]["estimator"]["speed_rms_error_m_s"]
    # a latency longer than the estimator's delay line: refused for the vds driveline only
    d["sensors"]["ground_latency_s"] = 0.6
    late = vds.vehicle_from_dict(d)
    with pytest.raises(vds.Error) as e:
        vds.drive(late, **kw)
    assert e.value.status == "invalid_input" and "sensors.ground_latency_s" in str(e.value)
    f.write_text(json.dumps(late.to_dict()))
    cli.run("drive", "--vehicle", f, "--distance", 10, "--drivelines", "vds", "--no-steady",
            "--quiet", expect=2)
    assert vds.drive(late, distance_m=3.0, drivelines=["open"], steady=False)["drivelines"]["open"][
        "completed"]


def test_errors(data):
    v = vds.preset("paper-4x4-ev")
    cases = [({"mode": "speed"}, "invalid_configuration", "mode='speed' needs speed_m_s"),
             ({"mode": "power"}, "invalid_configuration", "mode='power' needs power_W"),
             ({"power_W": 1000.0}, "invalid_configuration", "power_W goes with mode='power' only"),
             ({"mode": "power", "power_W": 1e4, "speed_m_s": 3.0}, "invalid_configuration",
              "speed_m_s goes with mode='speed' only (mode is 'power')"),
             ({"mode": "fly"}, "unknown_name", "mode 'fly'"),
             ({"dt_s": 1.0}, "invalid_configuration", "dt_s"),
             ({"dt_s": 10 ** 400}, "invalid_configuration", "dt_s: the value is beyond"),
             ({"distance_m": 0.0}, "invalid_configuration", "distance_m"),
             ({"drivelines": ["vds-estimated"]}, "unknown_name", "allowed: open, locked"),
             ({"course": "circle:1"}, "invalid_configuration", "course"),
             ({"course": str(data / "missing-course.json")}, "io_error", "missing-course.json"),
             ({"series": True, "series_every_s": 1e-5}, "invalid_configuration", "series_every_s"),
             ({"runs": 10 ** 400}, "invalid_configuration", "runs: the value is out of range"),
             ({"threads": 2000}, "invalid_configuration", "threads: value 2000"),
             ({"seed": 10 ** 400}, "invalid_configuration", "seed"),
             ({"mode": "power", "power_W": 0.5}, "invalid_configuration", "power_W: value 0.5"),
             ({"mode": "speed", "speed_m_s": 0.19}, "invalid_configuration",
              "speed_m_s: value 0.19 is out of range; allowed: 0.2 <= value <= 30"),
             ({"seed": 4294967295, "runs": 2}, "invalid_configuration",
              "the last seed would be 4294967296"),
             ({"drivelines": ["open", "open"]}, "invalid_configuration",
              "drivelines: 'open' is given more than once"),
             ({"drivelines": "vds,tcs,vds"}, "invalid_configuration",
              "drivelines: 'vds' is given more than once"),
             ({"latency_s": 5e-324}, "invalid_configuration", "latency_s: value 4.94e-324 underflows"),
             ({"distance_m": 1e-310}, "invalid_configuration", "distance_m: value 1e-310 underflows")]
    for kw, status, text in cases:
        with pytest.raises(vds.Error) as e:
            vds.drive(v, **{"distance_m": 5.0, **kw})
        assert e.value.status == status and text in str(e.value), (kw, str(e.value))
    # a vehicle without the dynamics the time-domain model needs: named, unless filled in
    d = v.to_dict()
    del d["dynamics"]
    bare = vds.vehicle_from_dict(d)
    with pytest.raises(vds.Error) as e:
        vds.drive(bare, distance_m=5.0, drivelines=["open"], steady=False)
    assert "dynamics" in str(e.value)
    r = vds.drive(bare, distance_m=5.0, drivelines=["open"], steady=False, reference_dynamics=True)
    assert r["drivelines"]["open"]["completed"]
    with pytest.raises(TypeError):
        vds.drive(v, runs=2.0)


def test_flags_are_bools_and_series_needs_one_run():
    v = vds.preset("paper-4x4-ev")
    p = vds.preset("paper-4x4")
    calls = [(lambda x: vds.optimize(p, no_skid=x), "vds.optimize(): no_skid"),
             (lambda x: vds.simulate(p, distance_m=1.0, no_skid=x), "vds.simulate(): no_skid"),
             (lambda x: vds.simulate(p, distance_m=1.0, series=x), "vds.simulate(): series"),
             (lambda x: vds.monte_carlo(p, runs=2, distance_m=1.0, no_skid=x),
              "vds.monte_carlo(): no_skid"),
             (lambda x: vds.drive(v, distance_m=1.0, steady=x), "vds.drive(): steady"),
             (lambda x: vds.drive(v, distance_m=1.0, reference_dynamics=x),
              "vds.drive(): reference_dynamics"),
             (lambda x: vds.drive(v, distance_m=1.0, series=x), "vds.drive(): series"),
             (lambda x: vds.Controller(p, no_skid=x), "vds.Controller(): no_skid")]
    for call, what in calls:
        for bad in ("false", "no", 0, 1, None, [], 1.0):
            with pytest.raises(TypeError, match=re.escape(f"{what} must be True or False, not")):
                call(bad)
    # True, False and NumPy's bools are flags: no_skid=np.False_ is the non-convex problem
    assert vds.optimize(p, no_skid=np.False_)["no_skid"] is False
    assert vds.optimize(p, no_skid=np.bool_(True))["no_skid"] is True
    r = vds.drive(v, distance_m=1.0, drivelines=["open"], steady=np.False_, series=np.True_)
    assert r["series"]["open"]["t_s"].size > 0 and r["drivelines"]["open"]["steady"] is None
    # a series is one run's: with runs > 1 the program's --csv writes a row per run instead
    with pytest.raises(vds.Error) as e:
        vds.drive(v, distance_m=1.0, drivelines=["open"], steady=False, series=True, runs=2)
    assert e.value.status == "invalid_configuration"
    assert "series=True needs runs=1 (runs is 2)" in str(e.value)
    m = vds.drive(v, distance_m=1.0, drivelines=["open"], steady=False, runs=2)
    assert m["series"] is None and m["monte_carlo"]["per_run"]["open"]["V_mean_m_s"].size == 2
