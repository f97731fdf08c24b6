"""vds.Controller: one control step is the optimizer in the step's conditions; bad inputs and
unsolvable steps hold the last valid commands (controller.h), they do not raise."""
import math

import numpy as np
import pytest

import vds


def close(a, b, rel=1e-12):
    return np.allclose(a, b, rtol=rel, atol=0.0)


def test_a_step_is_the_optimizer_in_the_same_conditions(cli):
    v = vds.preset("paper-4x4")
    c = vds.Controller(v, norm="ratio-sum")
    assert c.n_wheels == 4 and c.norm == "ratio-sum"
    out = c.step()
    ref = vds.optimize(v, norm="ratio-sum")
    assert out["status"] == "ok" and not out["held"] and out["rejected"] == 0
    assert close(out["u"], ref["u"]) and close(out["torque_N_m"], ref["torque_N_m"])
    assert close(out["omega_rad_s"], ref["omega_rad_s"])
    assert out["eta_vmp"] == pytest.approx(ref["eta_vmp"], rel=1e-13)
    assert out["V_x_m_s"] == pytest.approx(ref["V_x_m_s"], rel=1e-13)
    assert close(out["state"]["F_x_N"], ref["F_x_N"], rel=1e-10)
    j = cli.run("optimize", "--preset", "paper-4x4", "--norm", "ratio-sum", "--json")
    assert out["eta_vmp"] == pytest.approx(j["eta_vmp"], rel=1e-13)
    # the default normalization is power, as the program's: the open differentials' power
    out = vds.Controller(v).step()
    j = cli.run("optimize", "--preset", "paper-4x4", "--json")
    assert out["power_ref_W"] == pytest.approx(j["normalization_target"], rel=1e-12)
    assert out["eta_vmp"] == pytest.approx(j["eta_vmp"], rel=1e-10)


def test_power_budget_per_step_follows_the_conditions():
    v = vds.preset("paper-4x4")
    c = vds.Controller(v)  # power, the open differentials' power in each step's conditions
    assert c.norm == "power"
    mu = [0.35, 0.6, 0.45, 0.5]
    for step in range(3):  # warm starts do not change the answer
        out = c.step(mu_px=mu, F_sum_N=12000.0)
        ref = vds.optimize(v.replace(mu_px=mu, F_sum_N=12000.0), norm="power")
        assert out["status"] == "ok", step
        assert close(out["u"], ref["u"], rel=1e-10) and out["power_ref_W"] == pytest.approx(
            ref["normalization_target"], rel=1e-12)
        assert out["eta_vmp"] == pytest.approx(ref["eta_vmp"], rel=1e-12)
    # a budget given with the step
    out = c.step(power_W=50000.0)
    ref = vds.optimize(v, norm="power", target=50000.0)
    assert out["power_ref_W"] == 50000.0 and close(out["u"], ref["u"], rel=1e-10)
    # motor limits from the vehicle apply
    ev = vds.preset("paper-4x4-ev")
    out = vds.Controller(ev, norm="ratio-sum").step()
    ref = vds.optimize(ev, norm="ratio-sum")
    assert close(out["u"], ref["u"], rel=1e-10)


def test_radius_and_load_inputs():
    v = vds.preset("paper-4x4")
    c = vds.Controller(v, norm="mean-speed")
    r0 = [0.49, 0.51, 0.5, 0.502]
    Rz = [17000.0, 15700.0, 26500.0, 25700.0]
    out = c.step(r0_m=r0, R_z_N=Rz)
    ref = vds.optimize(v.replace(r0_m=r0, R_z_N=Rz, omega_0_rad_s=v.describe()["omega0_rad_s"]),
                       norm="mean-speed")
    assert out["status"] == "ok" and close(out["u"], ref["u"], rel=1e-10)


def test_bad_inputs_hold_the_last_commands():
    v = vds.preset("paper-4x4")
    c = vds.Controller(v, norm="ratio-sum")
    first = c.step(mu_px=[float("nan")] * 4)  # before any valid step: the conventional output
    assert first["status"] == "invalid" and first["held"] and first["rejected"] == 1
    assert np.all(first["u"] == 4.3) and np.all(first["torque_N_m"] == 0.0)
    omega0 = v.describe()["omega0_rad_s"]
    assert np.allclose(first["omega_rad_s"], omega0 / 4.3, rtol=1e-15)
    assert first["state"] is None and first["eta_vmp"] == 0.0
    good = c.step()
    assert good["status"] == "ok" and not good["held"] and good["rejected"] == 1
    for bad in ({"mu_px": [0.5, 0.5, 9.0, 0.5]}, {"r0_m": [0.5, 0.5, 0.5, -1.0]},
                {"F_sum_N": math.inf}, {"omega0_rad_s": 0.0}, {"power_W": -5.0},
                {"k": [4.8, 4.8, float("nan"), 4.8]}):
        out = c.step(**bad)
        assert out["status"] == "invalid" and out["held"], bad
        assert np.array_equal(out["u"], good["u"]) and out["eta_vmp"] == good["eta_vmp"]
        assert "invalid argument" in out["message"]
    assert out["rejected"] == 7
    # a step the vehicle cannot move in: immobilized, held
    out = c.step(F_sum_N=60000.0)
    assert out["status"] == "immobilized" and out["held"] and np.array_equal(out["u"], good["u"])
    assert c.step()["status"] == "ok"


def test_what_cannot_be_an_input_raises():
    c = vds.Controller(vds.preset("paper-4x4"))
    with pytest.raises(vds.Error) as e:
        c.step(mu_px=[0.5, 0.5])
    assert e.value.status == "invalid" and "mu_px has 2 values; allowed: 4" in str(e.value)
    with pytest.raises(TypeError):
        c.step(mu_px="0.5,0.5,0.5,0.5")
    with pytest.raises(TypeError):
        c.step(F_sum_N="12000")
    # a number no double holds cannot be an input at all (inf and NaN can: they are held)
    with pytest.raises(vds.Error) as e:
        c.step(F_sum_N=10 ** 400)
    assert e.value.status == "invalid" and "F_sum_N: the value is beyond the range of a double" \
        in str(e.value)
    with pytest.raises(vds.Error) as e:
        c.step(mu_px=[0.5, 0.5, -10 ** 400, 0.5])
    assert e.value.status == "invalid" and "mu_px[2]" in str(e.value)
    with pytest.raises(TypeError):
        vds.Controller(None)
    with pytest.raises(vds.Error) as e:
        vds.Controller(vds.preset("paper-4x4"), norm="fast")
    assert e.value.status == "unknown_name"
    with pytest.raises(vds.Error) as e:
        vds.Controller(vds.preset("paper-4x4"), u_min=3.0, u_max=2.0)
    assert e.value.status == "invalid_configuration"


def test_an_uninitialized_controller_is_refused():
    """The C type made without __init__ (the Python analogue of a zeroed struct) refuses to
    step instead of reading an uninitialized controller."""
    raw = vds._vds.Controller.__new__(vds._vds.Controller)
    with pytest.raises(vds.Error) as e:
        raw.step(None, None, None, None, None, None, 0.0)
    assert e.value.status == "invalid" and "not initialized" in str(e.value)
    assert raw.n_wheels == 0 and raw.norm is None
