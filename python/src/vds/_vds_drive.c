/*
 * vds._vds.drive: the time-domain vehicle on a course (drive.h), as `vds drive`: every
 * driveline of the registry on the same terrain realization, its metrics, the steady state on
 * uniform soil, the time series, and the Monte Carlo over seeds. Runs without the GIL.
 */
#include "_vds.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vds/drive.h"
#include "vds/warnings.h"


/* --- arguments ------------------------------------------------------------------------------ */

static int drivelines_arg(PyObject *o, const char *ctx, unsigned *mask)
{
    size_t n;
    const vds_driveline *const *all = vds_drivelines(&n);
    if (o == Py_None)
        return 0; /* the default: every driveline */
    PyObject *seq = PySequence_Fast(o, "drivelines must be a sequence of names");
    if (!seq)
        return -1;
    *mask = 0;
    for (Py_ssize_t i = 0; i < PySequence_Fast_GET_SIZE(seq); ++i) {
        PyObject *item = PySequence_Fast_GET_ITEM(seq, i);
        const char *name = PyUnicode_Check(item) ? PyUnicode_AsUTF8(item) : NULL;
        size_t k = n;
        for (size_t j = 0; name && j < n; ++j)
            if (strcmp(name, all[j]->name) == 0)
                k = j;
        if (k == n) {
            Py_DECREF(seq);
            PyErr_Clear();
            vdspy_raise(VDS_ERR_UNKNOWN_NAME, ctx,
                        "drivelines: unknown driveline; allowed: open, locked, lsd, tcs, "
                        "ev-torque, ev-slip, vds-oracle, vds", NULL);
            return -1;
        }
        if (*mask & (1u << k)) { /* as the program's --drivelines: each name once */
            vdspy_raisef(VDS_ERR_CONFIG, ctx, "drivelines: '%.40s' is given more than once; give "
                         "each once; allowed: open, locked, lsd, tcs, ev-torque, ev-slip, "
                         "vds-oracle, vds", name);
            Py_DECREF(seq);
            return -1;
        }
        *mask |= 1u << k;
    }
    Py_DECREF(seq);
    if (!*mask) {
        vdspy_raise(VDS_ERR_CONFIG, ctx, "drivelines: empty", NULL);
        return -1;
    }
    return 0;
}

static int mode_arg(const char *mode, PyObject *speed, PyObject *power, const char *ctx,
                    vds_drive_config *cfg)
{
    if (strcmp(mode, "fixed-omega0") == 0)
        cfg->mode = VDS_DRIVE_FIXED_OMEGA0;
    else if (strcmp(mode, "speed") == 0)
        cfg->mode = VDS_DRIVE_SPEED;
    else if (strcmp(mode, "power") == 0)
        cfg->mode = VDS_DRIVE_POWER;
    else {
        vdspy_raisef(VDS_ERR_UNKNOWN_NAME, ctx, "mode '%.40s' is unknown; allowed: fixed-omega0, "
                     "speed, power", mode);
        return -1;
    }
    const int want_speed = cfg->mode == VDS_DRIVE_SPEED, want_power = cfg->mode == VDS_DRIVE_POWER;
    if (want_speed && speed == Py_None) {
        vdspy_raise(VDS_ERR_CONFIG, ctx, "mode='speed' needs speed_m_s, the speed a driver holds "
                    "(0.2 <= speed_m_s <= 30 m/s)", NULL);
        return -1;
    }
    if (want_power && power == Py_None) {
        vdspy_raise(VDS_ERR_CONFIG, ctx, "mode='power' needs power_W, the motors' total power "
                    "(1 <= power_W <= 1e7 W)", NULL);
        return -1;
    }
    if (!want_speed && speed != Py_None) {
        vdspy_raisef(VDS_ERR_CONFIG, ctx, "speed_m_s goes with mode='speed' only (mode is "
                     "'%.40s'); leave it None", mode);
        return -1;
    }
    if (!want_power && power != Py_None) {
        vdspy_raisef(VDS_ERR_CONFIG, ctx, "power_W goes with mode='power' only (mode is "
                     "'%.40s'); leave it None", mode);
        return -1;
    }
    if (want_speed &&
        vdspy_number(speed, ctx, "speed_m_s", 0.2, 30.0, VDS_ERR_CONFIG, &cfg->speed_m_s) < 0)
        return -1;
    if (want_power &&
        vdspy_number(power, ctx, "power_W", 1.0, 1e7, VDS_ERR_CONFIG, &cfg->power_W) < 0)
        return -1;
    return 0;
}

typedef struct {
    PyObject *vehicle, *terrain, *speed, *power, *distance, *dt, *drivelines, *seed, *tcs,
        *every, *latency, *runs_o, *threads_o;
    const char *course, *mode;
    int steady, reference_dynamics, series;
    long long runs, threads;
} drive_args;

/* The configuration, with the checks of `vds drive`. */
static int drive_config(drive_args *a, const char *ctx, vds_drive_config *cfg)
{
    *cfg = vds_drive_config_default();
    char err[VDS_ERRMSG_LEN] = "";
    if (mode_arg(a->mode, a->speed, a->power, ctx, cfg) < 0 ||
        vdspy_number(a->distance, ctx, "distance_m", 1e-9, 1e5, VDS_ERR_CONFIG, &cfg->distance_m) < 0 ||
        vdspy_number(a->dt, ctx, "dt_s", 1e-5, 0.01, VDS_ERR_CONFIG, &cfg->dt_s) < 0 ||
        vdspy_number(a->tcs, ctx, "tcs_response_s", 1e-9, 1.0, VDS_ERR_CONFIG,
                     &cfg->params.tcs_response_s) < 0 ||
        vdspy_number(a->latency, ctx, "latency_s", 0.0, VDS_DRIVE_LATENCY_MAX_S, VDS_ERR_CONFIG,
                     &cfg->params.latency_s) < 0 ||
        vdspy_number(a->every, ctx, "series_every_s", 1e-5, 10.0, VDS_ERR_CONFIG,
                     &cfg->series_every_s) < 0 ||
        vdspy_seed(a->seed, ctx, &cfg->seed) < 0 ||
        vdspy_whole(a->runs_o, ctx, "runs", 1, 100000, VDS_ERR_CONFIG, &a->runs) < 0 ||
        vdspy_whole(a->threads_o, ctx, "threads", 0, 1024, VDS_ERR_CONFIG, &a->threads) < 0 ||
        drivelines_arg(a->drivelines, ctx, &cfg->drivelines) < 0)
        return -1;
    if (cfg->series_every_s < cfg->dt_s) {
        vdspy_raisef(VDS_ERR_CONFIG, ctx, "series_every_s %.10g is below the step dt_s %.10g",
                     cfg->series_every_s, cfg->dt_s);
        return -1;
    }
    if ((double)cfg->seed + (double)a->runs - 1.0 > 4294967295.0) {
        vdspy_raisef(VDS_ERR_CONFIG, ctx, "seed %lu and runs %lld: the last seed would be %.0f; "
                     "allowed: seeds up to 4294967295", cfg->seed, a->runs,
                     (double)cfg->seed + (double)a->runs - 1.0);
        return -1;
    }
    if (a->series && a->runs > 1) { /* as `vds drive`: a series is one run's (--csv with --runs
                                       N writes one row per run instead) */
        vdspy_raisef(VDS_ERR_CONFIG, ctx, "series=True needs runs=1 (runs is %lld): the series is "
                     "the first run's; with runs > 1 each run's metrics are in "
                     "monte_carlo['per_run']", a->runs);
        return -1;
    }
    cfg->steady = a->steady;
    cfg->keep_series = a->series != 0;
    if (vds_drive_check_config(cfg, err) != VDS_OK) {
        vdspy_raise(VDS_ERR_CONFIG, ctx, err, NULL);
        return -1;
    }
    return 0;
}

/* --- results -------------------------------------------------------------------------------- */

static PyObject *steady_dict(const vds_drive_steady_state *s, size_t n)
{
    return Py_BuildValue("{s:O,s:d,s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:N}", "converged",
                         s->converged ? Py_True : Py_False, "t_s", s->t_s, "V_m_s",
                         vdspy_num_or_none(s->V_m_s), "yaw_rate_rad_s", vdspy_num_or_none(s->yaw_rate_rad_s),
                         "motor_power_W", vdspy_num_or_none(s->motor_power_W), "circulating_power_W",
                         vdspy_num_or_none(s->circulating_power_W), "s", vdspy_tuple_d(s->s, n),
                         "F_x_N", vdspy_tuple_d(s->F_x_N, n), "F_y_N", vdspy_tuple_d(s->F_y_N, n),
                         "R_z_N", vdspy_tuple_d(s->R_z_N, n), "T_N_m", vdspy_tuple_d(s->T_N_m, n),
                         "omega_rad_s", vdspy_tuple_d(s->omega_rad_s, n));
}

static PyObject *metrics_dict(const vds_drive_metrics *m, size_t n, int with_steady)
{
    const struct {
        const char *key;
        double v;
    } f[] = {
        {"distance_m", m->distance_m}, {"time_s", m->time_s}, {"V_mean_m_s", m->V_mean_m_s},
        {"eta_mean", m->eta_mean}, {"energy_Wh_per_km", m->energy_Wh_per_km},
        {"motor_energy_J", m->motor_energy_J}, {"motor_power_mean_W", m->motor_power_mean_W},
        {"slip_power_loss_mean_W", m->slip_power_loss_mean_W},
        {"lateral_power_loss_mean_W", m->lateral_power_loss_mean_W},
        {"circulating_power_mean_W", m->circulating_power_mean_W},
        {"brake_power_loss_mean_W", m->brake_power_loss_mean_W},
        {"differential_power_loss_mean_W", m->differential_power_loss_mean_W},
        {"resistance_power_mean_W", m->resistance_power_mean_W},
        {"kinetic_energy_change_J", m->kinetic_energy_change_J},
        {"energy_balance_error", m->energy_balance_error}, {"path_rms_m", m->path_rms_m},
        {"path_max_m", m->path_max_m}, {"V_steady_m_s", m->V_steady_m_s},
    };
    PyObject *d = PyDict_New(), *extra = d ? PyDict_New() : NULL;
    if (!extra || vdspy_set(d, "status", PyUnicode_FromString(vds_status_word(m->status))) < 0 ||
        vdspy_set(d, "completed", PyBool_FromLong(m->completed)) < 0 ||
        vdspy_set(d, "ended_stuck", PyBool_FromLong(m->ended_stuck)) < 0 ||
        vdspy_set(d, "steps", PyLong_FromLong(m->steps)) < 0 ||
        vdspy_set(d, "stuck_events", PyLong_FromSize_t(m->stuck_events)) < 0 ||
        vdspy_set(d, "differential_unresolved", PyLong_FromUnsignedLong(m->differential_unresolved)) < 0 ||
        vdspy_set(d, "terrain_beyond_grid", PyLong_FromUnsignedLong(m->terrain_beyond_grid)) < 0 ||
        vdspy_set(d, "steady_converged", PyBool_FromLong(m->steady_converged)) < 0 ||
        vdspy_set(d, "steady", with_steady ? steady_dict(&m->steady, n) : Py_NewRef(Py_None)) < 0)
        goto fail;
    for (size_t k = 0; k < sizeof f / sizeof f[0]; ++k)
        if (vdspy_set(d, f[k].key, vdspy_num_or_none(f[k].v)) < 0)
            goto fail;
    for (size_t k = 0; k < m->n_extras; ++k)
        if (vdspy_set(extra, m->extra[k].name, vdspy_num_or_none(m->extra[k].value)) < 0)
            goto fail;
    if (vdspy_set(d, "extra", extra) < 0) {
        extra = NULL;
        goto fail;
    }
    return d;
fail:
    Py_XDECREF(extra);
    Py_XDECREF(d);
    return NULL;
}

static PyObject *series_dict(const vds_vehicle_spec *veh, const vds_drive_series *s)
{
    const size_t nc = vds_drive_series_columns(veh->model.n);
    PyObject *names = PyList_New((Py_ssize_t)nc);
    for (size_t j = 0; names && j < nc; ++j) {
        char name[96];
        vds_drive_series_column_name(veh, j, name, sizeof name);
        PyObject *t = PyUnicode_FromString(name);
        if (!t) {
            Py_CLEAR(names);
            break;
        }
        PyList_SET_ITEM(names, (Py_ssize_t)j, t);
    }
    if (!names)
        return NULL;
    return Py_BuildValue("{s:N,s:n,s:n,s:N}", "columns", names, "n_rows", (Py_ssize_t)s->n_rows,
                         "n_cols", (Py_ssize_t)nc, "data", vdspy_doubles_bytes(s->data, s->n_rows * nc));
}

static PyObject *stat_dict(const vds_drive_stat *s)
{
    return Py_BuildValue("{s:n,s:N,s:N,s:N,s:N}", "n", (Py_ssize_t)s->n, "mean", vdspy_num_or_none(s->mean),
                         "std", vdspy_num_or_none(s->std), "ci95_lo", vdspy_num_or_none(s->ci95_lo),
                         "ci95_hi", vdspy_num_or_none(s->ci95_hi));
}

static PyObject *mc_stats_dict(const vds_drive_mc_stats *s)
{
    return Py_BuildValue(
        "{s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:d,s:N}", "V_mean_m_s", stat_dict(&s->V_mean_m_s),
        "eta_mean", stat_dict(&s->eta_mean), "energy_Wh_per_km", stat_dict(&s->energy_Wh_per_km),
        "slip_power_loss_mean_W", stat_dict(&s->slip_power_loss_mean_W),
        "circulating_power_mean_W", stat_dict(&s->circulating_power_mean_W), "stuck_events",
        stat_dict(&s->stuck_events), "path_rms_m", stat_dict(&s->path_rms_m),
        "V_gain_percent_vs_reference", stat_dict(&s->V_gain_percent),
        "energy_change_percent_vs_reference", stat_dict(&s->energy_change_percent),
        "completed_fraction", s->completed_fraction, "energy_balance_error_max",
        vdspy_num_or_none(s->energy_balance_error_max));
}

/* The Monte Carlo summary and, per driveline, arrays over the runs. */
static PyObject *mc_dict(const vds_drive_mc_summary *mc, const vds_drive_metrics *per_run,
                         unsigned mask)
{
    size_t n;
    const vds_driveline *const *all = vds_drivelines(&n);
    PyObject *d = PyDict_New(), *runs = d ? PyDict_New() : NULL;
    double *x = malloc((mc->runs ? mc->runs : 1) * sizeof *x);
    for (size_t k = 0; runs && x && k < n; ++k) {
        if (!((mask >> k) & 1u))
            continue;
        PyObject *r = PyDict_New();
        static const char *const keys[] = {"V_mean_m_s", "eta_mean", "energy_Wh_per_km", "completed"};
        for (int q = 0; r && q < 4; ++q) {
            for (size_t i = 0; i < mc->runs; ++i) {
                const vds_drive_metrics *m = &per_run[i * n + k];
                x[i] = q == 0 ? m->V_mean_m_s : q == 1 ? m->eta_mean : q == 2 ? m->energy_Wh_per_km
                                                                     : (double)m->completed;
            }
            if (vdspy_set(r, keys[q], vdspy_doubles_bytes(x, mc->runs)) < 0)
                Py_CLEAR(r);
        }
        if (!r || vdspy_set(d, all[k]->name, mc_stats_dict(&mc->dl[k])) < 0 ||
            vdspy_set(runs, all[k]->name, r) < 0)
            Py_CLEAR(runs);
    }
    free(x);
    if (!runs) {
        Py_XDECREF(d);
        return x ? NULL : PyErr_NoMemory();
    }
    return Py_BuildValue("{s:n,s:s,s:N,s:N}", "runs", (Py_ssize_t)mc->runs, "paired_reference",
                         all[mc->reference]->name, "drivelines", d, "per_run", runs);
}

static PyObject *result_dict(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                             const vds_course *course, const vds_drive_config *cfg,
                             const vds_drive_result *res)
{
    size_t n;
    const vds_driveline *const *all = vds_drivelines(&n);
    char mode[400];
    vds_drive_mode_describe(cfg, veh, mode, sizeof mode);
    PyObject *dl = PyDict_New(), *series = cfg->keep_series ? PyDict_New() : Py_NewRef(Py_None);
    for (size_t k = 0; dl && series && k < n; ++k) {
        if (!((cfg->drivelines >> k) & 1u))
            continue;
        if (vdspy_set(dl, all[k]->name, metrics_dict(&res->metrics[k], veh->model.n, cfg->steady)) < 0 ||
            (cfg->keep_series && vdspy_set(series, all[k]->name, series_dict(veh, &res->series[k])) < 0))
            Py_CLEAR(dl);
    }
    if (!dl || !series) {
        Py_XDECREF(dl);
        Py_XDECREF(series);
        return NULL;
    }
    const int fixed = cfg->mode == VDS_DRIVE_FIXED_OMEGA0;
    PyObject *m = Py_BuildValue("{s:s,s:s,s:N,s:N,s:N,s:d}", "name", vds_drive_mode_name(cfg->mode),
                                "holds_equal", mode, "omega0_rad_s",
                                fixed ? PyFloat_FromDouble(veh->model.omega0_rad_s) : Py_NewRef(Py_None),
                                "speed_m_s", cfg->mode == VDS_DRIVE_SPEED ? PyFloat_FromDouble(cfg->speed_m_s) : Py_NewRef(Py_None),
                                "power_W", cfg->mode == VDS_DRIVE_POWER ? PyFloat_FromDouble(cfg->power_W) : Py_NewRef(Py_None),
                                "F_sum_N", veh->model.F_sum_N);
    vds_warnings w;
    vds_warnings_init(&w);
    vds_check_vehicle(veh, NAN, &w);
    return Py_BuildValue("{s:s,s:s,s:s,s:N,s:d,s:d,s:k,s:d,s:d,s:N,s:N,s:O,s:N}", "vehicle",
                         veh->name, "terrain", ter->name, "course", course->name, "mode", m,
                         "distance_m", cfg->distance_m, "dt_s", cfg->dt_s, "seed", cfg->seed,
                         "V_a_star_m_s", res->V_a_star_m_s, "vds_latency_ms",
                         1e3 * cfg->params.latency_s, "drivelines", dl, "series", series,
                         "monte_carlo", Py_None, "warnings", vdspy_warnings_list(&w));
}

/* --- the runs ------------------------------------------------------------------------------- */

/* Every selected driveline on the seed's terrain, then its steady state (as `vds drive`). */
static vds_status run_single(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                             const vds_course *course, const vds_drive_config *cfg,
                             vds_drive_result *res, char *err)
{
    memset(res, 0, sizeof *res);
    res->config = *cfg;
    vds_drivelines(&res->n_drivelines);
    res->V_a_star_m_s = veh->model.omega0_rad_s * vds_rolling_radius_base(&veh->model);
    vds_status st = VDS_OK;
    for (size_t k = 0; k < res->n_drivelines && st == VDS_OK; ++k) {
        if (!((cfg->drivelines >> k) & 1u))
            continue;
        vds_drive_metrics *m = &res->metrics[k];
        st = vds_drive_run_one(veh, ter, course, cfg, k, cfg->seed, m,
                               cfg->keep_series ? &res->series[k] : NULL, err);
        if (st == VDS_OK && cfg->steady)
            st = vds_drive_steady_metrics(veh, ter, course, cfg, k, m, err);
    }
    return st;
}

typedef struct {
    vds_vehicle_spec veh;
    vds_course course;
    vds_drive_config cfg;
    vds_drive_result res;
    vds_drive_mc_summary mc;
    vds_drive_metrics *per_run;
    char err[VDS_ERRMSG_LEN];
} drive_work;

static vds_status run_all(drive_work *w, const vds_terrain_spec *ter, const drive_args *a)
{
    vds_status st = run_single(&w->veh, ter, &w->course, &w->cfg, &w->res, w->err);
    if (st != VDS_OK || a->runs == 1)
        return st;
    size_t n;
    vds_drivelines(&n);
    w->per_run = calloc((size_t)a->runs * n, sizeof *w->per_run);
    if (!w->per_run) {
        snprintf(w->err, sizeof w->err, "out of memory");
        return VDS_ERR_NOMEM;
    }
    return vds_drive_monte_carlo(&w->veh, ter, &w->course, &w->cfg, (size_t)a->runs, (int)a->threads,
                                 w->per_run, &w->mc, NULL, NULL, w->err);
}

PyObject *vdspy_drive(PyObject *self, PyObject *args)
{
    (void)self;
    static const char ctx[] = "vds.drive()";
    drive_args a;
    if (!PyArg_ParseTuple(args, "OOssOOOOOOppOpOOOO", &a.vehicle, &a.terrain, &a.course, &a.mode,
                          &a.speed, &a.power, &a.distance, &a.dt, &a.drivelines, &a.seed,
                          &a.steady, &a.reference_dynamics, &a.tcs, &a.series, &a.every, &a.runs_o,
                          &a.threads_o, &a.latency))
        return NULL;
    vdspy_Vehicle *v = vdspy_vehicle_arg(a.vehicle, ctx);
    vdspy_Terrain *t = v ? vdspy_terrain_arg(a.terrain, v, ctx) : NULL;
    drive_work *w = t ? calloc(1, sizeof *w) : NULL;
    if (!t)
        return NULL;
    if (!w)
        return PyErr_NoMemory();
    PyObject *out = NULL;
    vds_status st = drive_config(&a, ctx, &w->cfg) < 0 ? VDS_ERR_CONFIG : VDS_OK;
    if (st == VDS_OK && (st = vds_drive_prepare_vehicle(&v->spec, a.reference_dynamics, &w->veh,
                                                        w->err)) != VDS_OK)
        vdspy_raise(st, ctx, w->err, NULL);
    if (st == VDS_OK && (st = vds_drive_check_sensors(&w->veh, &w->cfg, w->err)) != VDS_OK)
        vdspy_raisef(st, ctx, "%s: %s", v->spec.name, w->err);
    int have_course = 0;
    if (st == VDS_OK) {
        st = vds_course_make(a.course, w->cfg.distance_m,
                             100.0 + 40.0 * w->cfg.steering.lookahead_time_s, &w->course, w->err);
        have_course = st == VDS_OK;
        if (st != VDS_OK)
            vdspy_raisef(st, ctx, "course: %s", w->err);
    }
    if (st == VDS_OK) {
        Py_BEGIN_ALLOW_THREADS
        st = run_all(w, &t->spec, &a);
        Py_END_ALLOW_THREADS
        if (st != VDS_OK)
            vdspy_raise(st, ctx, w->err[0] ? w->err : NULL, NULL);
        else if ((out = result_dict(&w->veh, &t->spec, &w->course, &w->cfg, &w->res)) && a.runs > 1 &&
                 vdspy_set(out, "monte_carlo", mc_dict(&w->mc, w->per_run, w->cfg.drivelines)) < 0)
            Py_CLEAR(out);
    }
    if (have_course)
        vds_course_free(&w->course);
    vds_drive_result_free(&w->res);
    free(w->per_run);
    free(w);
    return out;
}
