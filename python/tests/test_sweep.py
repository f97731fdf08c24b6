"""sweep() against `vds sweep --json` and its CSV, and the paper's Table 2."""
import csv
import json

import numpy as np
import pytest

import vds
from conftest import same

CSV_COLUMNS = {"p": "p", "u1": "u1", "u2": "u2", "m_H_axle1": "m_H1", "m_H_axle2": "m_H2",
               "s_axle1": "s1", "s_axle2": "s2", "F_x_axle1_N": "F1_N", "F_x_axle2_N": "F2_N",
               "s_da": "s_da", "eta_vmp": "eta_vmp", "s_dv": "s_dv"}


@pytest.mark.parametrize("case", ["I", "II", "III"])
def test_matches_the_cli(cli, tmp_path, case):
    v = vds.preset("paper-4x4")
    s = vds.sweep(v, case, points=101)
    path = tmp_path / "sweep.csv"
    j = cli.run("sweep", "--preset", "paper-4x4", "--case", case, "--points", 101, "--csv", path,
                "--json")
    assert s["case"] == j["case"] and s["points"] == j["points"] == 101
    assert same(s["p_min"], j["p_min"]) and same(s["p_max"], j["p_max"])
    assert s["status"] == j["status"] == "ok"
    o, jo = s["optimum"], j["optimum"]
    for py, c in {"u1": "u1", "u2": "u2", "eta_vmp": "eta_vmp", "s_dv": "s_dv", "s_axle1": "s1",
                  "s_axle2": "s2"}.items():
        assert same(o[py], jo[c]), py
    assert o["at_bound"] == jo["at_bound"]
    assert len(s["zero_force"]) == len(j["zero_force"])
    for z, jz in zip(s["zero_force"], j["zero_force"]):
        assert z["axle"] == jz["axle"] and same(z["p"], jz["u"]) and same(z["u2"], jz["u2"])
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 101
    for py, c in CSV_COLUMNS.items():
        printed = np.array([float(r[c]) for r in rows])  # the CSV prints 10 significant digits
        assert np.allclose(s[py], printed, rtol=1e-9, atol=1e-12), py
    assert all(r["status"] == "ok" for r in rows) and s["mobile"].all()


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
        assert r["F_x_N"][2] + r["F_x_N"][3] == pytest.approx(s["F_x_axle2_N"][k], rel=1e-15)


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
    j = cli.run("sweep", "--vehicle", f, "--case", "II", "--points", 39, "--json", expect=3)
    assert j["status"] == "immobilized" and j["optimum"] is None


def test_errors(data):
    v = vds.preset("paper-4x4")
    with pytest.raises(vds.Error) as e:
        vds.sweep(v, "IV")
    assert e.value.status == "unknown_name"
    with pytest.raises(vds.Error) as e:
        vds.sweep(v, "I", points=2)
    assert e.value.status == "invalid_configuration" and "points" in str(e.value)
    with pytest.raises(TypeError):
        vds.sweep(v, "I", points=10.5)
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
