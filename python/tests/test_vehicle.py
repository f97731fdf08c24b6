"""Vehicles and terrains: presets, files, dicts in the file format, and every error path."""
import json
import pathlib

import numpy as np
import pytest

import vds

FILES = ["paper-4x4.json", "paper-2x-axle.json", "example-6x6.json", "paper-4x4-ev.json"]


def spec_equal(a, b):
    """describe() of two vehicles: every field equal, arrays element by element."""
    assert a.keys() == b.keys()
    for k in a:
        if isinstance(a[k], dict):
            spec_equal(a[k], b[k])
        elif isinstance(a[k], np.ndarray):
            assert np.array_equal(a[k], b[k]), k
        else:
            assert a[k] == b[k], k


def test_presets():
    assert vds.preset_names() == ["paper-4x4", "paper-4x4-ev"]
    assert vds.terrain_preset_names() == ["nsl"]
    v = vds.preset()
    assert v.name == "paper-4x4" and v.n_wheels == 4 and v.wheel_names == ["FL", "FR", "RL", "RR"]
    d = v.describe()
    assert d["mass_kg"] == 8663 and d["u_fd"] == 4.3 and d["V_a_star_m_s"] == 4.4705
    assert list(d["wheels"]["axle"]) == [1, 1, 2, 2]
    assert np.all(np.isinf(d["wheels"]["T_max_N_m"]))  # no motor limits
    ev = vds.preset("paper-4x4-ev").describe()
    assert np.all(np.isfinite(ev["wheels"]["T_max_N_m"]))


@pytest.mark.parametrize("name", FILES)
def test_file_equals_its_dict_round_trip(data, name):
    v = vds.load_vehicle(data / name)
    again = vds.vehicle_from_dict(v.to_dict())
    spec_equal(v.describe(), again.describe())
    # the dict is the file's content (the file may add comments or key order)
    assert vds.vehicle_from_dict(json.loads((data / name).read_text())).to_dict() == v.to_dict()


def test_preset_is_the_data_file(data):
    spec_equal(vds.preset("paper-4x4").describe(),
               vds.load_vehicle(data / "paper-4x4.json").describe())


def test_path_like_and_str_paths(data):
    a = vds.load_vehicle(pathlib.Path(data) / "paper-4x4.json")
    b = vds.load_vehicle(str(data / "paper-4x4.json"))
    spec_equal(a.describe(), b.describe())


def test_replace_per_wheel_and_scalars():
    v = vds.preset("paper-4x4")
    w = v.replace(mu_px=[0.3, 0.4, 0.5, 0.6], F_sum_N=9000.0)
    d = w.describe()
    assert list(d["wheels"]["mu_px"]) == [0.3, 0.4, 0.5, 0.6]
    assert d["F_sum_N"] == 9000.0
    assert list(v.describe()["wheels"]["mu_px"]) == [0.5] * 4  # the original is unchanged
    # a vehicle given by V_a* keeps it when the radii change: omega_0 follows
    r = v.replace(r0_m=0.52)
    assert r.describe()["V_a_star_m_s"] == 4.4705
    assert r.describe()["omega0_rad_s"] < v.describe()["omega0_rad_s"]
    o = v.replace(omega_0_rad_s=40.0)
    assert o.describe()["omega0_rad_s"] == 40.0 and not o.describe()["speed_from_V_a_star"]
    m = v.replace(T_max_N_m=2000.0)
    assert list(m.describe()["wheels"]["T_max_N_m"]) == [2000.0] * 4
    assert np.all(np.isinf(m.replace(T_max_N_m=None).describe()["wheels"]["T_max_N_m"]))


def test_sensors_round_trip_and_survive_replace():
    """The sensors section (the estimated VDS of drive) is part of the vehicle: describe() has
    every field (the defaults without a section), to_dict() the ones that differ, and
    replace() keeps them."""
    d = vds.preset("paper-4x4-ev").to_dict()
    defaults = vds.preset("paper-4x4-ev").describe()["sensors"]
    assert defaults["encoder_counts_per_rev"] == 1024 and defaults["ground_latency_s"] == 0.1
    d["sensors"] = {"encoder_rate_hz": 500.0, "ground_latency_s": 0.05}
    v = vds.vehicle_from_dict(d)
    assert v.to_dict()["sensors"] == d["sensors"]
    s = v.describe()["sensors"]
    assert s == {**defaults, **d["sensors"]}
    w = v.replace(mu_px=0.4, F_sum_N=9000.0)
    assert w.describe()["sensors"] == s and w.to_dict()["sensors"] == d["sensors"]
    d["sensors"]["ground_latency_s"] = 20.0
    with pytest.raises(vds.Error) as e:
        vds.vehicle_from_dict(d)
    assert e.value.status == "invalid_input" and "sensors" in str(e.value)


def test_replace_is_checked_by_the_reader():
    v = vds.preset("paper-4x4")
    with pytest.raises(vds.Error) as e:
        v.replace(mu_px=[0.5, 0.5, -0.6, 0.5])
    assert e.value.status == "invalid_input" and e.value.code == -5
    msg = str(e.value)
    assert "Vehicle.replace()" in msg and "wheels[2].mu_px" in msg and "-0.6" in msg
    assert "allowed" in msg
    with pytest.raises(vds.Error) as e:
        v.replace(r0_m=[0.5, 0.5])
    assert e.value.status == "invalid" and "r0_m has 2 values" in str(e.value)
    with pytest.raises(vds.Error) as e:
        v.replace(k=float("nan"))
    assert e.value.status == "invalid_input" and "not representable as JSON" in str(e.value)
    with pytest.raises(TypeError, match="unknown key 'mu'"):
        v.replace(mu=0.4)


def test_bad_files(tmp_path, data):
    with pytest.raises(vds.Error) as e:
        vds.load_vehicle(tmp_path / "missing.json")
    assert e.value.status == "io_error" and e.value.code == -4 and e.value.name == "VDS_ERR_IO"
    assert "missing.json" in str(e.value) and "No such file" in str(e.value)
    with pytest.raises(vds.Error) as e:
        vds.load_vehicle(tmp_path)  # a directory
    assert e.value.status == "io_error"
    bad = tmp_path / "bad.json"
    bad.write_text('{"name": "x", "mass_kg": 1000,\n "u_fd": }')
    with pytest.raises(vds.Error) as e:
        vds.load_vehicle(bad)
    assert e.value.status == "invalid_input" and "bad.json" in str(e.value)
    assert "line 2" in str(e.value)
    d = json.loads((data / "paper-4x4.json").read_text())
    d["wheels"][0]["mu_px"] = -0.6
    bad.write_text(json.dumps(d))
    with pytest.raises(vds.Error) as e:
        vds.load_vehicle(bad)
    assert "field 'wheels[0].mu_px': value -0.6 is out of range; allowed:" in str(e.value)
    d = json.loads((data / "paper-4x4.json").read_text())
    d["colour"] = "red"
    with pytest.raises(vds.Error) as e:
        vds.vehicle_from_dict(d)
    assert e.value.status == "invalid_input" and "colour" in str(e.value)


def test_input_is_data_never_code(tmp_path):
    """A name that a shell or Python would run is rejected by the reader's character set; a
    file holding Python is not JSON. Nothing is executed (the marker file never appears)."""
    marker = tmp_path / "ran"
    d = vds.preset().to_dict()
    for name in (f"$(touch {marker})", f"x; touch {marker}", "__import__('os').system('x')"):
        d["name"] = name
        with pytest.raises(vds.Error) as e:
            vds.vehicle_from_dict(d)
        assert e.value.status == "invalid_input" and "name" in str(e.value)
    code = tmp_path / "code.json"
    code.write_text(f"__import__('pathlib').Path({str(marker)!r}).touch()")
    with pytest.raises(vds.Error) as e:
        vds.load_vehicle(code)
    assert e.value.status == "invalid_input"
    assert not marker.exists()


def test_unknown_presets_and_types():
    with pytest.raises(vds.Error) as e:
        vds.preset("paper-9x9")
    assert e.value.status == "unknown_name" and e.value.code == -6
    assert "allowed: paper-4x4, paper-4x4-ev" in str(e.value)
    with pytest.raises(vds.Error) as e:
        vds.terrain_preset("moon")
    assert e.value.status == "unknown_name" and "allowed: nsl" in str(e.value)
    with pytest.raises(TypeError):
        vds.preset(None)
    with pytest.raises(TypeError):
        vds.Vehicle(None)
    with pytest.raises(TypeError):
        vds._vds.Vehicle()  # only the library makes vehicles


def test_terrains(data):
    nsl = vds.terrain_preset("nsl")
    assert nsl.name == "nsl" and nsl.describe()["mu_px"]["kind"] == "gauss-markov"
    v = vds.preset()
    mud = vds.load_terrain(data / "mud-patch.json", v)
    assert mud.describe()["mu_px"]["patches"]
    # patches name wheels: a terrain read for one vehicle does not fit another's wheels
    six = vds.load_vehicle(data / "example-6x6.json")
    with pytest.raises(vds.Error) as e:
        vds.simulate(six, mud, distance_m=1.0)
    assert e.value.status == "invalid" and "read it again" in str(e.value)
    with pytest.raises(vds.Error) as e:
        vds.load_terrain(data / "missing.json", v)
    assert e.value.status == "io_error"
    with pytest.raises(vds.Error) as e:
        vds.terrain_from_dict({"name": "x"}, v)
    assert e.value.status == "invalid_input"
    with pytest.raises(TypeError, match="terrain must be a vds.Terrain"):
        vds.simulate(v, "nsl", distance_m=1.0)


def test_status_list():
    s = {e["status"]: e for e in vds.statuses()}
    assert s["ok"]["code"] == 0 and s["immobilized"]["code"] == 1
    assert s["invalid_input"]["code"] == -5 and s["invalid_input"]["name"] == "VDS_ERR_INPUT"
    assert s["out_of_memory"]["code"] == -8
    assert all(e["message"] for e in s.values())
    assert issubclass(vds.Error, Exception)
