"""vds: the Virtual Driveline System for Python.

A thin binding of the C library vds (libvds and its real-time core libvds-core): the driveline
model of the paper "A Virtual Driveline Concept to Maximize Mobility Performance of Autonomous
Electric Vehicles" (Eqs. 3-30), the optimizer of the virtual gear ratios, the paper's Table 1
sweeps, the stochastic 1000 m course with its Monte Carlo, the time-domain vehicle (`vds drive`)
and the controller step a vehicle computer runs. Every number comes from the C library; this
module only converts.

Conventions (docs/python.md):
  - The results mirror the vds program's JSON (schema version 2): the same keys with the same
    units in their names ("V_x_m_s" [m/s], "F_x_N" [N], "torque_N_m" [N m], "power_W" [W]),
    the same defaults (the power normalization), the same warnings; dimensionless quantities
    keep the paper's names ("eta_vmp", "s_da", "u", "m_H", "s").
  - Per-wheel values and series are NumPy arrays (float64), per wheel in the vehicle's order;
    a per-wheel series has the shape (n_wheels, steps).
  - Errors raise vds.Error with .status (the library's word, e.g. "invalid_input"), .code (the
    library's status number) and the library's message. A physical outcome of one evaluation
    (the vehicle is immobilized, no ratios are feasible, a motor limit is exceeded) raises
    vds.Error too, with a positive .code and the defined part of the result in .result. Wrong
    Python types raise TypeError (a flag such as no_skid or series is True or False, never an
    object read by its truth value).
  - Input files are data: they are read by the library's strict JSON readers, never executed.
"""

import json as _json
import math as _math
import operator as _operator
import os as _os

import numpy as _np

from . import _vds
from ._vds import Error

__all__ = [
    "Error", "Vehicle", "Terrain", "Controller", "statuses", "preset", "preset_names",
    "load_vehicle", "vehicle_from_dict", "terrain_preset", "terrain_preset_names", "load_terrain",
    "terrain_from_dict", "evaluate", "open_differential", "optimize", "sweep", "simulate",
    "monte_carlo", "drive", "DRIVELINES", "DRIVE_DRIVELINES", "NORMALIZATIONS", "MAX_WHEELS",
]

MAX_WHEELS = _vds.MAX_WHEELS
DRIVELINES = ("open", "locked", "equal-slip", "vds")
NORMALIZATIONS = ("power", "mean-speed", "ratio-sum", "none")

# vds_status codes used by the package's own checks (include/core/vds/status.h)
_ERR_INVALID, _ERR_INPUT, _ERR_UNKNOWN_NAME, _ERR_CONFIG = -1, -5, -6, -7


def _raise(code, message):
    raise _vds.error(code, message)


def _arrays(obj):
    """The C layer's tuples of numbers as NumPy arrays, recursively."""
    if isinstance(obj, dict):
        return {k: _arrays(v) for k, v in obj.items()}
    if isinstance(obj, tuple):
        return _np.array(obj, dtype=_np.int64 if obj and isinstance(obj[0], int) else _np.float64)
    if isinstance(obj, list):
        return [_arrays(v) for v in obj]
    return obj


def _doubles(buf, shape=None):
    a = _np.frombuffer(buf, dtype=_np.float64)
    return a.reshape(shape) if shape else a


def statuses():
    """The library's status list: [{"code", "status", "name", "message"}], from status.h."""
    return [dict(code=c, status=w, name=n, message=m) for c, w, n, m in _vds.statuses()]


# --- vehicles --------------------------------------------------------------------------------

_PER_WHEEL = ("r0_m", "K_x_N", "mu_px", "R_z_N", "k")
_MOTOR = ("T_max_N_m", "omega_max_rad_s", "P_max_W")
_TOP = ("name", "mass_kg", "g_m_s2", "u_fd", "V_a_star_m_s", "omega_0_rad_s", "F_sum_N")
_SENSORS_DEFAULT = _vds.sensors_default()  # a vehicle file without a sensors section


class Vehicle:
    """A vehicle the library accepted: a preset, a file, or a dict in the file format.

    Immutable: replace() returns a new vehicle. to_dict() gives the vehicle file format
    (docs/vehicle-file.md), describe() everything the library holds, derived values included.
    """

    __slots__ = ("_c",)

    def __init__(self, _c):
        if not isinstance(_c, _vds.Vehicle):
            raise TypeError("vds.Vehicle is made by vds.preset, vds.load_vehicle or "
                            "vds.vehicle_from_dict")
        self._c = _c

    @property
    def name(self):
        return self._c.name

    @property
    def n_wheels(self):
        return self._c.n_wheels

    @property
    def wheel_names(self):
        return self._c.wheel_names

    def __repr__(self):
        return f"<vds.Vehicle {self.name!r}: {self.n_wheels} driven wheels {self.wheel_names}>"

    def describe(self):
        """Every field of the library's vehicle (vds_vehicle_spec), per-wheel values as arrays.

        Keys: name, n_wheels, mass_kg, g_m_s2, u_fd, omega0_rad_s, F_sum_N, V_a_star_m_s,
        speed_from_V_a_star, resistance_from_parts, resistance {...}, geometry {...},
        dynamics {...}, sensors {...} (the defaults when the file has none), wheels {name, axle,
        side, traction_law, r0_m, K_x_N, mu_px, R_z_N, k, T_max_N_m, omega_max_rad_s, P_max_W};
        a motor limit of inf is none.
        """
        return _arrays(self._c._spec())

    def to_dict(self):
        """The vehicle in the vehicle file format: vds.vehicle_from_dict(v.to_dict()) gives v."""
        s = self._c._spec()
        w = s["wheels"]
        d = {"name": s["name"], "mass_kg": s["mass_kg"], "g_m_s2": s["g_m_s2"], "u_fd": s["u_fd"]}
        if s["speed_from_V_a_star"]:
            d["V_a_star_m_s"] = s["V_a_star_m_s"]
        else:
            d["omega_0_rad_s"] = s["omega0_rad_s"]
        if s["resistance_from_parts"]:
            d["resistance"] = dict(s["resistance"])
        else:
            d["resistance"] = {"F_sum_N": s["F_sum_N"]}
        g = s["geometry"]
        geo = {k: g[k] for k in ("tread_m", "wheelbase_m", "cornering_stiffness_N_rad") if g[k] > 0}
        if g["axle_x_given"]:
            geo["axle_x_m"] = list(g["axle_x_m"])
            geo.pop("wheelbase_m", None)
        if geo:
            d["geometry"] = geo
        dyn = {k: v for k, v in s["dynamics"].items() if v > 0}
        if dyn:
            d["dynamics"] = dyn
        sensors = {k: v for k, v in s["sensors"].items() if v != _SENSORS_DEFAULT[k]}
        if sensors:
            d["sensors"] = sensors
        wheels = []
        for i in range(s["n_wheels"]):
            e = {"name": w["name"][i], "axle": w["axle"][i], "side": w["side"][i]}
            e.update({k: w[k][i] for k in _PER_WHEEL})
            e["traction_law"] = w["traction_law"][i]
            motor = {k: w[k][i] for k in _MOTOR if _math.isfinite(w[k][i])}
            if motor:
                e["motor"] = motor
            wheels.append(e)
        d["wheels"] = wheels
        return d

    def replace(self, **changes):
        """A copy with some values changed, checked by the library's vehicle reader.

        Whole-vehicle keys: name, mass_kg, g_m_s2, u_fd, F_sum_N (replaces the resistance),
        V_a_star_m_s or omega_0_rad_s (each replaces the other). Per-wheel keys, one number for
        every wheel or one per wheel: r0_m, K_x_N, mu_px, R_z_N, k, T_max_N_m, omega_max_rad_s,
        P_max_W (None: no limit). As in the file, a vehicle given by V_a* keeps V_a* when the
        radii change (omega_0 follows, as `vds optimize --radius` does).
        """
        d = self.to_dict()
        n = self.n_wheels
        for key, value in changes.items():
            if key in _TOP:
                if key == "F_sum_N":
                    d["resistance"] = {"F_sum_N": value}
                else:
                    d[key] = value
                    other = {"V_a_star_m_s": "omega_0_rad_s", "omega_0_rad_s": "V_a_star_m_s"}
                    d.pop(other.get(key, ""), None)
            elif key in _PER_WHEEL or key in _MOTOR:
                values = _per_wheel(value, n, key)
                for e, v in zip(d["wheels"], values):
                    if key in _PER_WHEEL:
                        e[key] = v
                    elif v is None:
                        e.get("motor", {}).pop(key, None)
                    else:
                        e.setdefault("motor", {})[key] = v
                    if "motor" in e and not e["motor"]:
                        del e["motor"]
            else:
                raise TypeError(f"Vehicle.replace(): unknown key {key!r}; allowed: "
                                f"{', '.join(_TOP + _PER_WHEEL + _MOTOR)}")
        return vehicle_from_dict(d, source="Vehicle.replace()")


def _per_wheel(value, n, key):
    if value is None or isinstance(value, (int, float, _np.number)):
        return [value] * n
    values = list(value)
    if len(values) != n:
        _raise(_ERR_INVALID, f"Vehicle.replace(): {key} has {len(values)} values; allowed: 1 or "
                             f"{n} (one per driven wheel)")
    return [None if v is None else float(v) for v in values]


def _c_vehicle(v, context):
    if not isinstance(v, Vehicle):
        raise TypeError(f"{context}: vehicle must be a vds.Vehicle (vds.preset, "
                        f"vds.load_vehicle), not {type(v).__name__}")
    return v._c


def preset_names():
    """Names of the built-in vehicles ("paper-4x4", "paper-4x4-ev")."""
    return [s.strip() for s in _vds.preset_names()[0].split(",")]


def preset(name="paper-4x4"):
    """A built-in vehicle: "paper-4x4" (the paper's 4x4) or "paper-4x4-ev" (with motor limits)."""
    if not isinstance(name, str):
        raise TypeError(f"vds.preset(): name must be a str, not {type(name).__name__}")
    return Vehicle(_vds.vehicle_preset(name))


def load_vehicle(path):
    """A vehicle file (JSON, docs/vehicle-file.md), read by the library's strict reader."""
    return Vehicle(_vds.vehicle_read(_os.fspath(path)))


def _json_text(data, source):
    try:
        return _json.dumps(data, allow_nan=False)
    except (TypeError, ValueError) as e:
        _raise(_ERR_INPUT, f"{source}: not representable as JSON: {e}")


def vehicle_from_dict(data, source="vds.vehicle_from_dict()"):
    """A vehicle from a dict in the vehicle file format, checked as a file would be."""
    if not isinstance(source, str):
        raise TypeError("vds.vehicle_from_dict(): source must be a str")
    return Vehicle(_vds.vehicle_parse(_json_text(data, source), source))


# --- terrains --------------------------------------------------------------------------------

class Terrain:
    """A terrain the library accepted: the preset "nsl", or a file read for a vehicle."""

    __slots__ = ("_c",)

    def __init__(self, _c):
        if not isinstance(_c, _vds.Terrain):
            raise TypeError("vds.Terrain is made by vds.terrain_preset or vds.load_terrain")
        self._c = _c

    @property
    def name(self):
        return self._c.name

    def __repr__(self):
        return repr(self._c)

    def describe(self):
        """The processes: {name, mu_px, radius, k (None: the vehicle's), rear_in_front_track};
        each process {kind, mean, std, correlation_length_m, min, max, patches}."""
        return self._c._spec()

    def sample(self, vehicle, distance_m=1000.0, dx_m=0.02, seed=1):
        """The terrain under each wheel along a course, as the simulation sees it.

        Returns {"x_m": (n_points,), "mu_px", "r_factor", "k": (n_wheels, n_points)}; r_factor
        multiplies each wheel's r0_m.
        """
        c = _c_vehicle(vehicle, "vds.Terrain.sample()")
        t = _vds.terrain_sample(self._c, c, distance_m, dx_m, seed)
        return _terrain_series(t)


def _terrain_series(t):
    shape = (t["n_wheels"], t["n_points"])
    return {
        "x_m": _np.arange(t["n_points"], dtype=_np.float64) * t["dx_m"],
        "mu_px": _doubles(t["mu_px"], shape),
        "r_factor": _doubles(t["r_factor"], shape),
        "k": _doubles(t["k"], shape),
    }


def terrain_preset_names():
    """Names of the built-in terrains ("nsl")."""
    return [s.strip() for s in _vds.preset_names()[1].split(",")]


def terrain_preset(name="nsl"):
    """A built-in terrain: "nsl" (the paper's course, docs/terrain-file.md)."""
    if not isinstance(name, str):
        raise TypeError(f"vds.terrain_preset(): name must be a str, not {type(name).__name__}")
    return Terrain(_vds.terrain_preset(name))


def load_terrain(path, vehicle):
    """A terrain file (JSON, docs/terrain-file.md), read for vehicle (its patches name wheels)."""
    return Terrain(_vds.terrain_read(_os.fspath(path), _c_vehicle(vehicle, "vds.load_terrain()")))


def terrain_from_dict(data, vehicle, source="vds.terrain_from_dict()"):
    """A terrain from a dict in the terrain file format, checked as a file would be."""
    c = _c_vehicle(vehicle, "vds.terrain_from_dict()")
    return Terrain(_vds.terrain_parse(_json_text(data, source), source, c))


def _c_terrain(t, context):
    if t is None:
        return _vds.terrain_preset("nsl")
    if not isinstance(t, Terrain):
        raise TypeError(f"{context}: terrain must be a vds.Terrain (vds.terrain_preset, "
                        f"vds.load_terrain) or None (nsl), not {type(t).__name__}")
    return t._c


# --- the model, the open differentials, the optimizer ----------------------------------------

def _outcome(call, *args):
    """call(*args) with the C layer's tuples as arrays, also in the .result of a vds.Error."""
    try:
        return _arrays(call(*args))
    except Error as e:
        e.result = _arrays(e.result)
        raise


def evaluate(vehicle, ratios=None, driveline=None, *, mu_px=None, r0_m=None, F_sum_N=None,
             grade_deg=None):
    """One instant through the model, Eqs. (3)-(30), as `vds eval`.

    ratios: one u_i [-] per driven wheel, each in [1e-6, 1e6] u_fd; or driveline instead:
    "open" (open differentials of unity ratio), "locked" (every u_i = u_fd), both with one
    central motor whose limits are the wheels' summed, or "vds" (the optimizer with the default
    budget: the open differentials' wheel power; one motor per wheel).
    The conditions, as the program's --mu, --radius, --F-sum, --grade (applied in that order):
    mu_px [-] and r0_m [m] (one number or one per wheel; a vehicle given by V_a* keeps it when
    the radii change), F_sum_N [N], grade_deg [deg] (F_sum changes by m g (sin(grade) -
    sin(the vehicle's grade)), loads unchanged).
    Returns {status, driveline, vehicle, omega_0_rad_s, F_sum_N, grade_deg (None unless given),
    n_wheels, r_a0_m (Eq. 24), r_a0_star_m (Eq. 27), V_a_m_s (Eq. 5), V_a_star_m_s (Eq. 21),
    s_da (Eq. 26), V_x_m_s (Eq. 13), eta_vmp (Eq. 29), eta_vmp_eq30, s_dv (Eq. 22), residual_N,
    power_sum_W, iterations, motor_limits_exceeded, beyond_limits (per wheel), warnings} and
    per-wheel arrays u, m_H (Eq. 11), s (Eq. 16), F_x_N (Eq. 25), torque_N_m, omega_rad_s
    (Eq. 23), V_t_m_s (Eq. 3), power_W; with driveline "vds" also normalization,
    normalization_target, held_equal.
    Raises vds.Error with a positive code, as the program exits 3, when the vehicle cannot move
    (immobilized, no_equilibrium, infeasible: .result holds the kinematic part) or a command is
    beyond a motor limit (motor_limited: .result holds the whole state and the limits).
    """
    return _outcome(_vds.evaluate, _c_vehicle(vehicle, "vds.evaluate()"), ratios, driveline,
                    mu_px, r0_m, F_sum_N, grade_deg)


def open_differential(vehicle):
    """The conventional driveline of the core (vds_open_differential): open differentials of
    unity ratio, equal torques, no motor limits.

    Returns evaluate()'s model keys; u holds the ratios omega_0 / omega_i that would give the
    same wheel speeds. evaluate(vehicle, driveline="open") is `vds eval --driveline open`: the
    same state, with the central motor's limits, the conditions and warnings.
    """
    return _outcome(_vds.open_differential, _c_vehicle(vehicle, "vds.open_differential()"))


def optimize(vehicle, norm="power", target=None, u_min=None, u_max=None, no_skid=True, *,
             mu_px=None, r0_m=None, F_sum_N=None, grade_deg=None):
    """Optimal virtual gear ratios: maximum eta_vmp for the vehicle's conditions (`vds optimize`).

    norm: "power" (the default, as `vds optimize`: sum T_i omega_i = P [W], default the open
    differentials' wheel power), "mean-speed" (sum 1/u_i = K, default n / u_fd), "ratio-sum"
    (sum u_i = U, default n u_fd: the paper's Case III reading) or "none" (bounds only).
    target: P, K or U; None for the default.
    u_min, u_max: ratio bounds, one number or one per wheel (default 0.1 u_fd and 2 u_fd).
    no_skid: every F_i >= 0 (default); False solves the non-convex problem globally (at most
    8 wheels, needs finite bounds).
    mu_px, r0_m, F_sum_N, grade_deg: the conditions, as in evaluate() (the program's --mu,
    --radius, --F-sum, --grade). Motor limits come from the vehicle.
    Returns evaluate()'s model keys at the optimum plus vehicle, omega_0_rad_s, F_sum_N,
    grade_deg, normalization, normalization_target, held_equal, no_skid, speed_bounded,
    budget_used, active_constraints ([{wheel, constraint}], as `vds optimize --json`), active
    (bits per wheel), active_names (per wheel: u_min, u_max, no_skid, T_max, omega_max, P_max),
    log_lambda, work (law evaluations) and warnings.
    """
    return _outcome(_vds.optimize, _c_vehicle(vehicle, "vds.optimize()"), _name(norm, "norm"),
                    target, u_min, u_max, _bool(no_skid, "no_skid", "vds.optimize()"), mu_px,
                    r0_m, F_sum_N, grade_deg)


def _bool(value, what, context):
    """A flag: True or False (a NumPy bool too), never an object read by its truth value
    ("false" and "no" are true in Python)."""
    if isinstance(value, (bool, _np.bool_)):
        return bool(value)
    raise TypeError(f"{context}: {what} must be True or False, not {type(value).__name__}")


def _name(value, what):
    if not isinstance(value, str):
        raise TypeError(f"{what} must be a str, not {type(value).__name__}")
    return value


# --- the paper's sweeps, the course, Monte Carlo ---------------------------------------------

_CASES = {"I": 1, "II": 2, "III": 3, "1": 1, "2": 2, "3": 3, 1: 1, 2: 2, 3: 3}


def _axles_text(axles):
    """sweep()'s axles as the text of `vds sweep --axles`: None, "1,2:3", or ([1, 2], [3])."""
    if axles is None or isinstance(axles, str):
        return axles
    try:
        g1, g2 = axles
        return ":".join(",".join(str(_operator.index(a)) for a in g) for g in (g1, g2))
    except (TypeError, ValueError):
        raise TypeError("vds.sweep(): axles must be None, a str such as '1,2:3' or two "
                        "sequences of axle numbers such as ([1, 2], [3])") from None


def sweep(vehicle, case, points=381, tol_p=1e-10, axles=None):
    """One of the paper's Table 1 sweeps (`vds sweep`): Figs. 2-6 data, Table 2, zero forces.

    case: "I" (u_1 swept, u_2 = u_fd), "II" (u_1 = u_fd, u_2 swept) or "III" (u_1 swept,
    u_2 = 2.1 u_fd - u_1); the swept parameter p runs from 0.1 u_fd to 2 u_fd on `points`
    points. axles: which axles get u_1 and which u_2, as `vds sweep --axles`: None (axle 1 and
    axle 2), "1,2:3" or ([1, 2], [3]); the wheels on other axles keep u_fd.
    Returns arrays named as the columns of `vds sweep --csv`: p, u1, u2, s_da, eta_vmp, s_dv;
    per axle k u_axle<k>, m_H_axle<k>, s_axle<k>, F_axle<k>_N; per group g m_H_group<g>,
    s_group<g>, F_group<g>_N (NaN where the vehicle cannot move: see mobile and status_code);
    and case, vehicle, swept ("u1"/"u2"), points, n_axles, p_min, p_max, ratio_sum,
    axle_groups {u1, u2, held_at_u_fd}, status, optimum (the maximum of eta_vmp by Brent's
    method: {p, u1, u2, eta_vmp, s_dv, s1, s2 (the groups' mean slips), at_bound}, or None),
    zero_force ([{group, axles, u (the swept ratio), u1, u2}]: where a group's force is zero)
    and warnings.
    """
    key = case.upper() if isinstance(case, str) else case
    if isinstance(key, bool) or key not in _CASES:
        _raise(_ERR_UNKNOWN_NAME, f"vds.sweep(): case {repr(case)[:40]} is unknown; allowed: I, "
                                  "II, III")
    d = _vds.sweep(_c_vehicle(vehicle, "vds.sweep()"), _CASES[key], points, tol_p,
                   _axles_text(axles))
    for k, v in d.items():
        if isinstance(v, bytearray):
            d[k] = _doubles(v)
    d["status_code"] = _np.array(d["status_code"], dtype=_np.int64)
    d["mobile"] = d["status_code"] == 0
    return d


def _drivelines(drivelines):
    if isinstance(drivelines, str):
        drivelines = [s.strip() for s in drivelines.split(",")]
    return tuple(drivelines)


def _series(r):
    """The course's series as arrays; NaN at the steps where a driveline does not move (the
    library holds 0 there, `vds simulate --csv` leaves the cells empty)."""
    nw, n = r["n_wheels"], r["steps"]
    for name, s in r["series"].items():
        s["status_code"] = _np.frombuffer(s["status_code"], dtype=_np.uint8)
        s["mobile"] = s["status_code"] == 0
        for k in ("eta", "V_x_m_s", "s_da"):
            s[k] = _doubles(s[k])
            s[k][~s["mobile"]] = _np.nan
        for k in ("u", "s", "F_x_N", "torque_N_m", "omega_rad_s"):
            s[k] = _doubles(s[k], (nw, n))
            s[k][:, ~s["mobile"]] = _np.nan
    r["series"]["x_m"] = _np.arange(n, dtype=_np.float64) * r["step_m"]
    r["terrain_series"] = _terrain_series(r["terrain_series"])


def simulate(vehicle, terrain=None, distance_m=1000.0, dx_m=0.02, seed=1,
             drivelines=DRIVELINES, norm="power", target=None, no_skid=True, series=False):
    """The stochastic course (`vds simulate`): every driveline on the same terrain.

    terrain: a vds.Terrain, or None for the preset "nsl". Steps along distance every dx_m
    (quasi-static); at most 2e7 steps. drivelines: names from DRIVELINES. norm: the budget of
    equal slip and the VDS, "power" (the default, as `vds simulate`: the reference driveline's
    wheel power at each instant; vds-locked-power, the VDS at the locked driveline's power, is
    added for the gain over locked ratios), "mean-speed" or "ratio-sum"; target: K or U (None:
    n / u_fd or n u_fd). series=True keeps every step.
    Returns, as `vds simulate --json`: {vehicle, terrain, seed, distance_m, step_m, steps,
    normalization, normalization_target, no_skid, omega_0_rad_s, V_a_star_m_s,
    gain_over_open_percent, gain_over_locked_percent, gain_over_equal_slip_percent, gains
    {over_open, over_locked, over_equal_slip: {steps, eta_base_mean, eta_vds_mean, gain_percent,
    gain_V_percent, held_equal}}, drivelines {name: statistics}, warnings}, and n_wheels,
    series, terrain_series. The statistics: steps, mobile_steps, the fractions of the course a
    driveline cannot move (immobilized, infeasible, motor_limited), eta_mean/std/min/max,
    V_mean_m_s, ..., dF_LR_max_N, alpha_max_deg (Eq. 31), alpha_yaw_deg; a value that is not
    defined (a driveline that never moves) is None. With series=True, series[name] has
    status_code, mobile, eta, V_x_m_s, s_da (steps,) and u, s, F_x_N, torque_N_m, omega_rad_s
    (n_wheels, steps), NaN where the driveline does not move, series["x_m"] the positions; terrain_series the ground under each wheel
    (Terrain.sample). The same seed gives the same numbers, bit for bit.
    """
    r = _vds.simulate(_c_vehicle(vehicle, "vds.simulate()"), _c_terrain(terrain, "vds.simulate()"),
                      distance_m, dx_m, seed, _drivelines(drivelines), _name(norm, "norm"), target,
                      _bool(no_skid, "no_skid", "vds.simulate()"),
                      _bool(series, "series", "vds.simulate()"))
    raw = {k: r.pop(k) for k in ("series", "terrain_series")}
    r = _arrays(r)
    r.update(raw)
    if series:
        _series(r)
    return r


def monte_carlo(vehicle, terrain=None, runs=20, threads=0, distance_m=1000.0, dx_m=0.02, seed=1,
                drivelines=DRIVELINES, norm="power", target=None, no_skid=True):
    """The course over seeds seed .. seed + runs - 1 (`vds simulate --runs N`), in parallel.

    threads: OpenMP threads (0: all cores); the results do not depend on it.
    Returns, as the monte_carlo object of `vds simulate --runs N --json`: {runs, seed_first,
    gain_over_open_percent, gain_over_locked_percent, gain_over_equal_slip_percent ({runs,
    mean, std, ci95_lo, ci95_hi}: the 95 % t-interval of the mean gain [%]), eta_mean
    {driveline: mean over the runs}}, and distance_m, step_m, normalization,
    normalization_target, no_skid, immobilized_fraction, motor_limited_fraction ({driveline:
    mean over the runs}), warnings (the vehicle's and the first run's), per_run (arrays over
    the runs, the columns of `--runs N --csv`: seed, gain_over_open_percent,
    gain_over_locked_percent, gain_over_equal_slip_percent, gain_V_over_open_percent,
    eta_mean, immobilized_fraction, motor_limited_fraction {driveline: array}).
    """
    r = _vds.monte_carlo(_c_vehicle(vehicle, "vds.monte_carlo()"),
                         _c_terrain(terrain, "vds.monte_carlo()"), runs, threads, distance_m, dx_m,
                         seed, _drivelines(drivelines), _name(norm, "norm"), target,
                         _bool(no_skid, "no_skid", "vds.monte_carlo()"))
    p = r["per_run"]
    for k, v in list(p.items()):
        p[k] = {d: _doubles(x) for d, x in v.items()} if isinstance(v, dict) else _doubles(v)
    p["seed"] = _np.arange(r["seed_first"], r["seed_first"] + r["runs"], dtype=_np.int64)
    return r


# --- drive: the time-domain vehicle ----------------------------------------------------------

def _group_estimator(m, wheel_names):
    """As `vds drive --json`: extras "estimator_X" under estimator[X], "estimator_wheel<i>_X"
    under estimator["wheels"][name of wheel i][X]."""
    extra, est = {}, {}
    for k, v in m["extra"].items():
        if not k.startswith("estimator_"):
            extra[k] = v
            continue
        rest = k[len("estimator_"):]
        head, _, tail = rest.partition("_")
        if head.startswith("wheel") and head[5:].isdigit() and int(head[5:]) < len(wheel_names) and tail:
            est.setdefault("wheels", {}).setdefault(wheel_names[int(head[5:])], {})[tail] = v
        else:
            est[rest] = v
    m["extra"] = extra
    if est:
        m["estimator"] = est


DRIVE_DRIVELINES = ("open", "locked", "lsd", "tcs", "ev-torque", "ev-slip", "vds-oracle", "vds")


def drive(vehicle, terrain=None, course="straight", mode="fixed-omega0", speed_m_s=None,
          power_W=None, distance_m=1000.0, dt_s=0.001, drivelines=None, seed=1, steady=True,
          reference_dynamics=False, tcs_response_s=0.110, series=False, series_every_s=0.01,
          runs=1, threads=0, latency_s=0.010):
    """The time-domain vehicle on a course (`vds drive`, docs/dynamics.md).

    Every driveline of DRIVE_DRIVELINES (or those named) drives the same terrain realization
    (seed) from the same start until it has covered distance_m. course: "straight",
    "circle:R" (a left turn of radius R [m]) or the path of a course file (read by the
    library). mode: "fixed-omega0" (omega_0 held, the paper's setting), "speed" (a driver holds
    speed_m_s) or "power" (the motors' total power held at power_W). The vehicle needs its
    geometry and dynamics (reference_dynamics=True fills missing dynamics with the reference
    values); steady=True also finds the steady speed on uniform soil.
    Returns {vehicle, terrain, course, mode {name, holds_equal, omega0_rad_s, speed_m_s,
    power_W, F_sum_N}, distance_m, dt_s, seed, V_a_star_m_s, vds_latency_ms, drivelines {name:
    metrics}, warnings (the vehicle's), series, monte_carlo}. The metrics: status, completed, ended_stuck, steps, distance_m,
    time_s, V_mean_m_s, eta_mean, energy_Wh_per_km, motor_energy_J, motor_power_mean_W, the
    power losses (slip, lateral, circulating, brake, differential) and resistance power [W],
    kinetic_energy_change_J, energy_balance_error, stuck_events, path_rms_m, path_max_m,
    V_steady_m_s, steady_converged, steady {converged, t_s, V_m_s, yaw_rate_rad_s,
    motor_power_W, circulating_power_W, per wheel s, F_x_N, F_y_N, R_z_N, T_N_m, omega_rad_s},
    extra {driveline-specific numbers}; the vds driveline (the VDS on estimates, latency_s
    its sense-to-actuate latency, 0 to 0.5 s) also has estimator {mu_rms_error, ...,
    wheels {name: {mu_rms_error}}}, as `vds drive --json`. series=True (needs runs=1): series[name] is {column: array}
    sampled every series_every_s. runs > 1 adds monte_carlo {runs, paired_reference,
    drivelines {name: {V_mean_m_s, eta_mean, ...: {n, mean, std, ci95_lo, ci95_hi},
    completed_fraction, energy_balance_error_max}}, per_run {name: {V_mean_m_s, eta_mean,
    energy_Wh_per_km, completed: arrays over the seeds}}}; the numbers do not depend on threads.
    """
    if drivelines is not None:
        drivelines = _drivelines(drivelines)
    r = _vds.drive(_c_vehicle(vehicle, "vds.drive()"), _c_terrain(terrain, "vds.drive()"),
                   _name(course, "course"), _name(mode, "mode"), speed_m_s, power_W, distance_m,
                   dt_s, drivelines, seed, _bool(steady, "steady", "vds.drive()"),
                   _bool(reference_dynamics, "reference_dynamics", "vds.drive()"), tcs_response_s,
                   _bool(series, "series", "vds.drive()"), series_every_s, runs, threads, latency_s)
    raw_series, raw_mc = r.pop("series"), r.pop("monte_carlo")
    wheel_names = _c_vehicle(vehicle, "vds.drive()").wheel_names
    for m in r["drivelines"].values():
        _group_estimator(m, wheel_names)
    r = _arrays(r)
    if raw_series is not None:
        r["series"] = {}
        for name, s in raw_series.items():
            table = _doubles(s["data"], (s["n_rows"], s["n_cols"]))
            r["series"][name] = {c: table[:, j] for j, c in enumerate(s["columns"])}
    else:
        r["series"] = None
    if raw_mc is not None:
        per_run = {name: {k: _doubles(v) for k, v in d.items()}
                   for name, d in raw_mc.pop("per_run").items()}
        for d in per_run.values():
            d["completed"] = d["completed"] == 1.0
        raw_mc["per_run"] = per_run
    r["monte_carlo"] = raw_mc
    return r


# --- the controller --------------------------------------------------------------------------

class Controller:
    """The VDS as a vehicle computer runs it (controller.h): one step() per control step.

    Controller(vehicle, norm="power", target=None, u_min=None, u_max=None, no_skid=True)
    sets it up with the vehicle's nominal values, the normalization and the bounds of
    optimize(); for norm="power" with target None the power budget is set every step
    (step's power_W, or the open differentials' power in that step's conditions).
    """

    __slots__ = ("_c", "vehicle")

    def __init__(self, vehicle, norm="power", target=None, u_min=None, u_max=None, no_skid=True):
        c = _c_vehicle(vehicle, "vds.Controller()")
        self._c = _vds.Controller(c, _name(norm, "norm"), target, u_min, u_max,
                                  _bool(no_skid, "no_skid", "vds.Controller()"))
        self.vehicle = vehicle

    @property
    def n_wheels(self):
        return self._c.n_wheels

    @property
    def norm(self):
        return self._c.norm

    def step(self, mu_px=None, r0_m=None, R_z_N=None, k=None, F_sum_N=None, omega0_rad_s=None,
             power_W=0.0):
        """One control step with the current estimates; None keeps the nominal value.

        mu_px [-], r0_m [m], R_z_N [N] (0: nominal), k [-] (0: nominal): one per wheel;
        F_sum_N [N]: the resistance to motion; omega0_rad_s [rad/s]: the transfer-case speed;
        power_W [W]: this step's power budget (power normalization; 0: the open differentials').
        The controller checks every input: one out of range (NaN included), or a step that
        cannot be solved, holds the last valid commands and says so (held, status, message);
        it does not raise. Returns {status, message, held, rejected (steps so far), u,
        omega_rad_s, torque_N_m (arrays), eta_vmp, V_x_m_s, power_ref_W, state (the model at
        the commands, evaluate()'s keys; None before the first valid step)}.
        """
        return _arrays(self._c.step(mu_px, r0_m, R_z_N, k, F_sum_N, omega0_rad_s, power_W))


def _version():
    try:
        from importlib.metadata import version
        return version("vds")
    except Exception:  # running from the source tree
        return "unknown"


__version__ = _version()
