"""sweep() against `vds sweep --json` and its CSV, the axle groups, and the paper's Table 2."""
import csv
import json

import numpy as np
import pytest

import vds
from conftest import same_json


def assert_same_as_sweep(s, j, csv_path):
    """Every key of the program's JSON in the package's result; every CSV column (10
    significant digits) equal to the package's array of the same name."""
    same_json(s, j, skip=("csv",))
    with open(csv_path, newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == s["points"]
    columns = [c for c in rows[0] if c != "status"]
    assert set(columns) <= set(s)  # every column of the CSV has its array
    for c in columns:
        printed = np.array([float(r[c]) if r[c] else np.nan for r in rows])
        assert np.allclose(s[c], printed, rtol=1e-9, atol=1e-12, equal_nan=True), c
    assert [r["status"] for r in rows] == [
        "ok" if m else w for m, w in zip(s["mobile"], _status_words(s["status_code"]))]


def _status_words(codes):
    by_code = {e["code"]: e["status"] for e in vds.statuses()}
    return [by_code[int(c)] for c in codes]


@pytest.mark.parametrize("case", ["I", "II", "III"])
def test_matches_the_cli(cli, tmp_path, case):
    s = vds.sweep(vds.preset("paper-4x4"), case, points=101)
    path = tmp_path / "sweep.csv"
    j = cli.run("sweep", "--preset", "paper-4x4", "--case", case, "--points", 101, "--csv", path,
                "--json")
    assert s["status"] == "ok" and s["points"] == 101
    assert s["axle_groups"] == {"u1": [1], "u2": [2], "held_at_u_fd": []}
    assert_same_as_sweep(s, j, path)
    if case != "III":
        assert len(s["zero_force"]) == 2  # the paper's two boundaries
    # with the default groups each group is its axle
    for q in ("m_H", "s"):
        assert np.array_equal(s[f"{q}_group1"], s[f"{q}_axle1"], equal_nan=True)
    assert np.array_equal(s["F_group2_N"], s["F_axle2_N"])


@pytest.mark.parametrize("axles,text", [(None, None), ("1,2:3", "1,2:3"), (([1], [3]), "1:3"),
                                        (("2", "1"), None)])
def test_axle_groups_match_the_cli(cli, data, tmp_path, axles, text):
    """The 6x6: the default groups hold axle 3 at u_fd; --axles 1,2:3 sweeps axles 1 and 2
    together against axle 3."""
    v = vds.load_vehicle(data / "example-6x6.json")
    if axles == ("2", "1"):  # a pair of strings is not a pair of axle lists
        with pytest.raises(TypeError, match="axles must be"):
            vds.sweep(v, "I", axles=axles)
        return
    s = vds.sweep(v, "I", points=41, axles=axles)
    path = tmp_path / "sweep.csv"
    args = ["--axles", text] if text else []
    j = cli.run("sweep", "--vehicle", data / "example-6x6.json", "--case", "I", "--points", 41,
                *args, "--csv", path, "--json")
    assert_same_as_sweep(s, j, path)
    g = s["axle_groups"]
    groups = {None: ([1], [2], [3]), "1,2:3": ([1, 2], [3], []), "1:3": ([1], [3], [2])}[text]
    assert (g["u1"], g["u2"], g["held_at_u_fd"]) == groups
    # the groups' forces are their axles' forces summed; held axles run at u_fd
    for k, members in enumerate(groups[:2]):
        total = sum(s[f"F_axle{a}_N"] for a in members)
        assert np.allclose(s[f"F_group{k + 1}_N"], total, rtol=1e-12, atol=1e-9)
    for a in groups[2]:
        assert np.all(s[f"u_axle{a}"] == v.describe()["u_fd"])
    for z in s["zero_force"]:
        assert z["axles"] == groups[z["group"] - 1]


def test_table_2_as_printed():
    """The paper's Table 2 (Case III optimum) to its printed precision."""
    o = vds.sweep(vds.preset("paper-4x4"), "III")["optimum"]
    assert round(o["eta_vmp"], 3) == 0.880 and round(o["s_dv"], 3) == 0.120
    assert round(o["u1"], 3) == 4.774 and round(o["u2"], 3) == 4.256
    assert not o["at_bound"]


def test_rows_are_the_model():
    """Each row is evaluate() at the row's axle ratios (an independent path through the API)."""
    v = vds.preset("paper-4x4")
    s = vds.sweep(v, 2, points=11)
    for k in range(11):
        u1, u2 = s["u1"][k], s["u2"][k]
        r = vds.evaluate(v, [u1, u1, u2, u2])
        assert r["eta_vmp"] == s["eta_vmp"][k]
        assert r["F_x_N"][2] + r["F_x_N"][3] == pytest.approx(s["F_axle2_N"][k], rel=1e-15)


def test_immobile_points_are_marked(cli, tmp_path):
    """Immobilization does not depend on the ratios (at V_x = 0 every wheel slips fully), so
    above the traction limit the whole sweep is immobile: reported, not raised."""
    v = vds.preset("paper-4x4").replace(F_sum_N=45000.0)
    s = vds.sweep(v, "II", points=39)
    assert s["status"] == "immobilized" and s["optimum"] is None
    assert not s["mobile"].any() and np.all(s["status_code"] == 1)
    assert np.all(np.isnan(s["eta_vmp"])) and np.all(np.isfinite(s["u2"]))
    f = tmp_path / "heavy.json"
    f.write_text(json.dumps(v.to_dict()))
    path = tmp_path / "sweep.csv"
    j = cli.run("sweep", "--vehicle", f, "--case", "II", "--points", 39, "--csv", path, "--json",
                expect=3)
    assert j["status"] == "immobilized" and j["optimum"] is None
    assert_same_as_sweep(s, j, path)


def test_errors(data):
    v = vds.preset("paper-4x4")
    with pytest.raises(vds.Error) as e:
        vds.sweep(v, "IV")
    assert e.value.status == "unknown_name"
    with pytest.raises(vds.Error) as e:
        vds.sweep(v, "I", points=2)
    assert e.value.status == "invalid_configuration" and "points" in str(e.value)
    with pytest.raises(vds.Error) as e:  # however large: an error naming it
        vds.sweep(v, "I", points=10 ** 400)
    assert e.value.status == "invalid_configuration" and "points: the value is out of range" \
        in str(e.value) and "allowed: 3 <= value <= 1000000" in str(e.value)
    with pytest.raises(TypeError):
        vds.sweep(v, "I", points=10.5)
    with pytest.raises(vds.Error) as e:
        vds.sweep(v, "I", tol_p=10 ** 400)
    assert e.value.status == "invalid_configuration" and "tol_p" in str(e.value)
    six = vds.load_vehicle(data / "example-6x6.json")
    for bad in ("1:1", "1:4", "1", "a:b", ([1], [])):
        with pytest.raises(vds.Error) as e:
            vds.sweep(six, "I", axles=bad)
        assert e.value.status == "invalid_configuration" and "axles" in str(e.value), bad
        assert "allowed" in str(e.value) or "needs a wheel" in str(e.value), bad
    with pytest.raises(TypeError):
        vds.sweep(six, "I", axles=12)
    d = v.to_dict()
    for w in d["wheels"]:
        w["axle"] = 1
        w["side"] = "center" if w["name"] in ("FL", "RL") else "left"
    d["wheels"] = d["wheels"][:2]
    d["wheels"][1]["side"] = "right"
    one_axle = vds.vehicle_from_dict(d)
    with pytest.raises(vds.Error) as e:
        vds.sweep(one_axle, "I")
    assert e.value.status == "invalid_input" and "axles 1 and 2" in str(e.value)
