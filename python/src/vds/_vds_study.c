/*
 * vds._vds: the paper's Table 1 sweeps (Figs. 2-6, Table 2), the course simulation (Figs. 8-13,
 * Tables 3-4, Eq. 31), its Monte Carlo over seeds, and terrain samples. The long calls run
 * without the GIL; they touch no Python object.
 */
#include "_vds.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "vds/simulate.h"
#include "vds/study.h"
#include "vds/sweep.h"

/* A finite number, or None (the CLI's JSON writes null there). */
static PyObject *num_or_none(double x)
{
    return isfinite(x) ? PyFloat_FromDouble(x) : Py_NewRef(Py_None);
}

/* --- sweeps --------------------------------------------------------------------------------- */

static PyObject *sweep_rows(const vds_study_sweep *s)
{
    const size_t n = (size_t)s->points;
    double *col = malloc(n * sizeof *col);
    PyObject *d = col ? PyDict_New() : PyErr_NoMemory();
    static const char *const keys[] = {"p",          "u1",          "u2",          "s_da",
                                       "eta_vmp",    "s_dv",        "m_H_axle1",   "m_H_axle2",
                                       "s_axle1",    "s_axle2",     "F_x_axle1_N", "F_x_axle2_N"};
    for (int k = 0; d && k < 12; ++k) {
        for (size_t j = 0; j < n; ++j) {
            const vds_sweep_row *r = &s->rows[j];
            const double v[12] = {r->p,           r->u1,          r->u2,         r->s_da,
                                  r->eta_vmp,     r->s_dv,        r->axle[0].m_H, r->axle[1].m_H,
                                  r->axle[0].s,   r->axle[1].s,   r->axle[0].F_x_N,
                                  r->axle[1].F_x_N};
            col[j] = v[k];
        }
        if (vdspy_set(d, keys[k], vdspy_doubles_bytes(col, n)) < 0)
            Py_CLEAR(d);
    }
    if (d) {
        PyObject *codes = PyTuple_New((Py_ssize_t)n);
        for (size_t j = 0; codes && j < n; ++j) {
            PyObject *c = PyLong_FromLong((long)s->rows[j].status);
            if (!c) {
                Py_CLEAR(codes);
                break;
            }
            PyTuple_SET_ITEM(codes, (Py_ssize_t)j, c);
        }
        if (vdspy_set(d, "status_code", codes) < 0)
            Py_CLEAR(d);
    }
    free(col);
    return d;
}

static PyObject *sweep_optimum(const vds_sweep_optimum *o)
{
    if (o->status != VDS_OK)
        return Py_NewRef(Py_None);
    return Py_BuildValue("{s:d,s:d,s:d,s:d,s:d,s:d,s:d,s:O}", "p", o->p, "u1", o->u1, "u2", o->u2,
                         "eta_vmp", o->eta_vmp, "s_dv", o->s_dv, "s_axle1", o->s1, "s_axle2",
                         o->s2, "at_bound", o->at_bound ? Py_True : Py_False);
}

static PyObject *sweep_zeros(const vds_study_sweep *s)
{
    PyObject *list = PyList_New(s->n_zero);
    for (int i = 0; list && i < s->n_zero; ++i) {
        const vds_zero_force *z = &s->zero[i];
        PyObject *e = Py_BuildValue("{s:i,s:d,s:d,s:d}", "group", z->group, "p", z->p, "u1", z->u1,
                                    "u2", z->u2);
        if (!e) {
            Py_CLEAR(list);
            break;
        }
        PyList_SET_ITEM(list, i, e);
    }
    return list;
}

PyObject *vdspy_sweep(PyObject *self, PyObject *args)
{
    (void)self;
    static const char ctx[] = "vds.sweep()";
    static const char *const names[] = {"", "I", "II", "III"};
    PyObject *vo, *tol_o;
    int which, points;
    if (!PyArg_ParseTuple(args, "OiiO", &vo, &which, &points, &tol_o))
        return NULL;
    vdspy_Vehicle *v = vdspy_vehicle_arg(vo, ctx);
    double tol_p;
    if (!v || vdspy_number(tol_o, ctx, "tol_p", 1e-14, 1e-2, VDS_ERR_CONFIG, &tol_p) < 0)
        return NULL;
    if (which < 1 || which > 3)
        return vdspy_raisef(VDS_ERR_UNKNOWN_NAME, ctx, "case %d is unknown; allowed: I, II, III", which);
    if (points < 3 || points > 1000000)
        return vdspy_raisef(VDS_ERR_CONFIG, ctx, "points: value %d is out of range; allowed: 3 <= value <= 1000000",
                            points);
    if (vds_sweep_check_axles(&v->spec) != 0)
        return vdspy_raise(VDS_ERR_INPUT, ctx,
                           "the vehicle needs wheels on axles 1 and 2 (field wheels[].axle)", NULL);
    vds_study_sweep s;
    vds_status st;
    Py_BEGIN_ALLOW_THREADS
    st = vds_study_sweep_run(&v->spec, (vds_sweep_case)which, points, tol_p, &s);
    Py_END_ALLOW_THREADS
    if (st != VDS_OK)
        return vdspy_raise(st, ctx, NULL, NULL);
    PyObject *d = sweep_rows(&s);
    if (d && (vdspy_set(d, "case", PyUnicode_FromString(names[which])) < 0 ||
              vdspy_set(d, "swept", PyUnicode_FromString(which == VDS_CASE_II ? "u2" : "u1")) < 0 ||
              vdspy_set(d, "points", PyLong_FromLong(points)) < 0 ||
              vdspy_set(d, "p_min", PyFloat_FromDouble(s.sweep.p_min)) < 0 ||
              vdspy_set(d, "p_max", PyFloat_FromDouble(s.sweep.p_max)) < 0 ||
              vdspy_set(d, "ratio_sum", which == VDS_CASE_III ? PyFloat_FromDouble(s.sweep.ratio_sum)
                                                              : Py_NewRef(Py_None)) < 0 ||
              vdspy_set(d, "status", PyUnicode_FromString(vds_status_word(s.optimum.status))) < 0 ||
              vdspy_set(d, "optimum", sweep_optimum(&s.optimum)) < 0 ||
              vdspy_set(d, "zero_force", sweep_zeros(&s)) < 0))
        Py_CLEAR(d);
    vds_study_sweep_free(&s);
    return d;
}

/* --- course configuration ------------------------------------------------------------------- */

static int seed_arg(PyObject *o, const char *ctx, unsigned long *seed)
{
    if (!PyLong_Check(o) || PyBool_Check(o)) {
        PyErr_Format(PyExc_TypeError, "%s: seed must be a whole number, not %s", ctx,
                     Py_TYPE(o)->tp_name);
        return -1;
    }
    const unsigned long long s = PyLong_AsUnsignedLongLong(o);
    if (PyErr_Occurred() || s > 4294967295ULL) {
        PyErr_Clear();
        vdspy_raise(VDS_ERR_CONFIG, ctx, "seed: out of range; allowed: 0 to 4294967295", NULL);
        return -1;
    }
    *seed = (unsigned long)s;
    return 0;
}

static int drivelines_arg(PyObject *o, const char *ctx, unsigned *mask)
{
    PyObject *seq = PySequence_Fast(o, "drivelines must be a sequence of names");
    if (!seq)
        return -1;
    *mask = 0;
    const Py_ssize_t n = PySequence_Fast_GET_SIZE(seq);
    for (Py_ssize_t i = 0; i < n; ++i) {
        Py_ssize_t len;
        const char *name = PyUnicode_Check(PySequence_Fast_GET_ITEM(seq, i))
                               ? PyUnicode_AsUTF8AndSize(PySequence_Fast_GET_ITEM(seq, i), &len)
                               : NULL;
        int d;
        if (!name || vds_driveline_parse(name, (size_t)len, &d) != VDS_OK) {
            Py_DECREF(seq);
            PyErr_Clear();
            vdspy_raise(VDS_ERR_UNKNOWN_NAME, ctx,
                        "drivelines: unknown driveline; allowed: open, locked, equal-slip, vds",
                        NULL);
            return -1;
        }
        *mask |= 1u << d;
    }
    Py_DECREF(seq);
    if (!*mask) {
        vdspy_raise(VDS_ERR_CONFIG, ctx, "drivelines: empty; allowed: open, locked, equal-slip, vds",
                    NULL);
        return -1;
    }
    return 0;
}

/* The course's configuration from (distance_m, dx_m, seed, drivelines, norm, target, no_skid),
 * the checks of vds simulate included. */
static int course_config(const vdspy_Vehicle *v, const char *ctx, PyObject *distance,
                         PyObject *dx, PyObject *seed, PyObject *drivelines, const char *norm,
                         PyObject *target, int no_skid, vds_sim_config *cfg)
{
    *cfg = vds_sim_config_default();
    if (vdspy_number(distance, ctx, "distance_m", 1e-3, 1e6, VDS_ERR_CONFIG, &cfg->distance_m) < 0 ||
        vdspy_number(dx, ctx, "dx_m", 1e-6, 10.0, VDS_ERR_CONFIG, &cfg->dx_m) < 0 ||
        seed_arg(seed, ctx, &cfg->seed) < 0 || drivelines_arg(drivelines, ctx, &cfg->drivelines) < 0 ||
        vdspy_norm_arg(norm, ctx, &cfg->norm) < 0)
        return -1;
    if (cfg->distance_m / cfg->dx_m > 2e7) {
        vdspy_raisef(VDS_ERR_CONFIG, ctx, "distance_m / dx_m = %.3g steps; allowed: at most 2e7",
                     cfg->distance_m / cfg->dx_m);
        return -1;
    }
    if (cfg->norm == VDS_NORM_NONE) {
        vdspy_raise(VDS_ERR_CONFIG, ctx, "norm 'none' cannot drive a course; allowed: ratio-sum, "
                                         "mean-speed, power", NULL);
        return -1;
    }
    if (target != Py_None) {
        if (cfg->norm == VDS_NORM_POWER) {
            vdspy_raise(VDS_ERR_CONFIG, ctx,
                        "target: the power normalization uses the reference driveline's power at "
                        "each instant; target is for ratio-sum and mean-speed",
                        NULL);
            return -1;
        }
        if (vdspy_number(target, ctx, "target", 1e-6, 1e12, VDS_ERR_CONFIG, &cfg->norm_target) < 0)
            return -1;
    }
    cfg->no_skid = no_skid;
    if (!no_skid && v->spec.model.n > 8) {
        vdspy_raisef(VDS_ERR_CONFIG, ctx,
                     "no_skid=False supports at most 8 wheels (the vehicle has %zu)", v->spec.model.n);
        return -1;
    }
    return 0;
}

/* --- results -------------------------------------------------------------------------------- */

static PyObject *stats_dict(const vds_sim_stats *s, int n_axles)
{
    const size_t na = n_axles > 0 ? (size_t)n_axles : 0;
    return Py_BuildValue(
        "{s:n,s:n,s:d,s:d,s:d,s:d,s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:d,"
        "s:N,s:d,s:N,s:d,s:N}",
        "steps", (Py_ssize_t)s->steps, "mobile_steps", (Py_ssize_t)s->mobile,
        "immobilized_fraction", s->immobilized_fraction, "motor_limited_fraction",
        s->motor_limited_fraction, "infeasible_fraction", s->infeasible_fraction,
        "limit_active_fraction", s->limit_active_fraction, "eta_mean", num_or_none(s->eta_mean),
        "eta_std", num_or_none(s->eta_std), "eta_min", num_or_none(s->eta_min), "eta_max",
        num_or_none(s->eta_max), "V_mean_m_s", num_or_none(s->V_mean), "V_std_m_s",
        num_or_none(s->V_std), "V_min_m_s", num_or_none(s->V_min), "V_max_m_s",
        num_or_none(s->V_max), "V_time_mean_m_s", num_or_none(s->V_time_mean), "power_mean_W",
        num_or_none(s->power_mean_W), "slip_power_loss_mean_W",
        num_or_none(s->slip_power_loss_mean_W), "tractive_efficiency_mean",
        num_or_none(s->tractive_efficiency_mean), "braking_fraction", s->braking_fraction,
        "dF_LR_max_per_axle_N", vdspy_tuple_d(s->dF_LR_max_N, na), "dF_LR_max_N",
        s->dF_LR_max_all_N, "alpha_max_deg", num_or_none(s->alpha_max_deg),
        "yaw_moment_max_N_m", s->yaw_moment_max_N_m, "alpha_yaw_deg",
        num_or_none(s->alpha_yaw_deg));
}

static PyObject *gain_dict(const vds_sim_gain *g)
{
    return Py_BuildValue("{s:n,s:N,s:N,s:N,s:N}", "steps", (Py_ssize_t)g->steps, "eta_base",
                         num_or_none(g->eta_base), "eta", num_or_none(g->eta), "gain_percent",
                         num_or_none(g->gain_percent), "gain_V_percent",
                         num_or_none(g->gain_V_percent));
}

/* The drivelines a run computed: the requested ones, and vds-locked-power when the power
 * normalization compares the VDS with locked ratios (simulate.h). */
static unsigned computed_mask(const vds_sim_config *c)
{
    const unsigned both = (1u << VDS_DRIVELINE_VDS) | (1u << VDS_DRIVELINE_LOCKED);
    unsigned m = c->drivelines;
    if (c->norm == VDS_NORM_POWER && (m & both) == both)
        m |= 1u << VDS_DRIVELINE_VDS_LOCKED_POWER;
    return m;
}

static PyObject *series_of(const vds_sim_result *r, int d)
{
    const size_t n = r->n_points, nw = r->n_wheels;
    PyObject *status = PyByteArray_FromStringAndSize((const char *)r->status[d], (Py_ssize_t)n);
    return Py_BuildValue("{s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:N}", "status_code", status, "eta",
                         vdspy_doubles_bytes(r->eta[d], n), "V_x_m_s",
                         vdspy_doubles_bytes(r->V[d], n), "s_da",
                         vdspy_doubles_bytes(r->s_da[d], n), "u",
                         vdspy_doubles_bytes(r->u[d], n * nw), "s",
                         vdspy_doubles_bytes(r->s[d], n * nw), "F_x_N",
                         vdspy_doubles_bytes(r->F[d], n * nw), "torque_N_m",
                         vdspy_doubles_bytes(r->T[d], n * nw), "omega_rad_s",
                         vdspy_doubles_bytes(r->omega[d], n * nw));
}

static PyObject *terrain_series(const vds_terrain *t)
{
    const size_t n = t->n_points * t->n_wheels;
    return Py_BuildValue("{s:n,s:n,s:d,s:N,s:N,s:N}", "n_wheels", (Py_ssize_t)t->n_wheels,
                         "n_points", (Py_ssize_t)t->n_points, "dx_m", t->dx_m, "mu_px",
                         vdspy_doubles_bytes(t->mu_px, n), "r_factor",
                         vdspy_doubles_bytes(t->r_factor, n), "k", vdspy_doubles_bytes(t->k, n));
}

static PyObject *run_dict(const vdspy_Vehicle *v, const vdspy_Terrain *t, const vds_sim_result *r)
{
    const vds_sim_config *c = &r->config;
    const unsigned mask = computed_mask(c);
    PyObject *dl = PyDict_New(), *series = c->keep_series ? PyDict_New() : Py_NewRef(Py_None);
    for (int d = 0; dl && series && d < VDS_N_DRIVELINES; ++d) {
        if (!((mask >> d) & 1u))
            continue;
        if (vdspy_set(dl, vds_driveline_name(d), stats_dict(&r->stats[d], r->n_axles)) < 0 ||
            (c->keep_series && vdspy_set(series, vds_driveline_name(d), series_of(r, d)) < 0))
            Py_CLEAR(dl);
    }
    if (!dl || !series) {
        Py_XDECREF(dl);
        Py_XDECREF(series);
        return NULL;
    }
    const double V_a_star = v->spec.model.omega0_rad_s * vds_rolling_radius_base(&v->spec.model);
    return Py_BuildValue(
        "{s:s,s:s,s:k,s:d,s:d,s:n,s:n,s:s,s:N,s:O,s:d,s:N,s:N,s:N,s:N,s:N,s:N}", "vehicle",
        v->spec.name, "terrain", t->spec.name, "seed", c->seed, "distance_m", c->distance_m,
        "dx_m", c->dx_m, "n_points", (Py_ssize_t)r->n_points, "n_wheels",
        (Py_ssize_t)r->n_wheels, "norm", vds_normalization_name(c->norm), "target",
        num_or_none(c->norm_target), "no_skid", c->no_skid ? Py_True : Py_False, "V_a_star_m_s",
        V_a_star, "drivelines", dl, "gain_over_open", gain_dict(&r->over_open),
        "gain_over_locked", gain_dict(&r->over_locked), "gain_over_equal_slip",
        gain_dict(&r->over_equal_slip), "series", series, "terrain_series",
        c->keep_series ? terrain_series(&r->terrain) : Py_NewRef(Py_None));
}

PyObject *vdspy_simulate(PyObject *self, PyObject *args)
{
    (void)self;
    static const char ctx[] = "vds.simulate()";
    PyObject *vo, *to, *distance, *dx, *seed, *drivelines, *target;
    const char *norm;
    int no_skid, series;
    if (!PyArg_ParseTuple(args, "OOOOOOsOpp", &vo, &to, &distance, &dx, &seed, &drivelines, &norm,
                          &target, &no_skid, &series))
        return NULL;
    vdspy_Vehicle *v = vdspy_vehicle_arg(vo, ctx);
    vdspy_Terrain *t = v ? vdspy_terrain_arg(to, v, ctx) : NULL;
    vds_sim_config cfg;
    if (!t || course_config(v, ctx, distance, dx, seed, drivelines, norm, target, no_skid, &cfg) < 0)
        return NULL;
    cfg.keep_series = series;
    vds_sim_result r;
    vds_status st;
    Py_BEGIN_ALLOW_THREADS
    st = vds_simulate(&v->spec, &t->spec, &cfg, &r);
    Py_END_ALLOW_THREADS
    PyObject *out = st == VDS_OK ? run_dict(v, t, &r) : vdspy_raise(st, ctx, NULL, NULL);
    vds_sim_result_free(&r);
    return out;
}

/* --- Monte Carlo ---------------------------------------------------------------------------- */

static PyObject *interval_dict(const vds_mc_interval *i)
{
    return Py_BuildValue("{s:n,s:N,s:N,s:N,s:N}", "n", (Py_ssize_t)i->n, "mean_percent",
                         num_or_none(i->mean), "std_percent", num_or_none(i->std),
                         "ci95_lo_percent", num_or_none(i->ci95_lo), "ci95_hi_percent",
                         num_or_none(i->ci95_hi));
}

/* Per-run values: [k] the run of seed + k. */
static PyObject *per_run_dict(const vds_sim_result *runs, size_t n, unsigned mask)
{
    double *x = malloc((n ? n : 1) * sizeof *x);
    PyObject *d = x ? PyDict_New() : PyErr_NoMemory(), *eta = d ? PyDict_New() : NULL;
    for (int q = 0; eta && q < 2; ++q) {
        for (size_t k = 0; k < n; ++k)
            x[k] = q == 0 ? runs[k].over_open.gain_percent : runs[k].over_open.gain_V_percent;
        if (vdspy_set(d, q == 0 ? "gain_over_open_percent" : "gain_V_over_open_percent",
                      vdspy_doubles_bytes(x, n)) < 0)
            Py_CLEAR(eta);
    }
    for (int dl = 0; eta && dl < VDS_N_DRIVELINES; ++dl) {
        if (!((mask >> dl) & 1u))
            continue;
        for (size_t k = 0; k < n; ++k)
            x[k] = runs[k].stats[dl].eta_mean;
        if (vdspy_set(eta, vds_driveline_name(dl), vdspy_doubles_bytes(x, n)) < 0)
            Py_CLEAR(eta);
    }
    free(x);
    if (!eta || vdspy_set(d, "eta_mean", eta) < 0) {
        Py_XDECREF(d);
        return NULL;
    }
    return d;
}

static PyObject *by_driveline(const double *x, unsigned mask)
{
    PyObject *d = PyDict_New();
    for (int k = 0; d && k < VDS_N_DRIVELINES; ++k)
        if (((mask >> k) & 1u) && vdspy_set(d, vds_driveline_name(k), num_or_none(x[k])) < 0)
            Py_CLEAR(d);
    return d;
}

static PyObject *mc_dict(const vds_sim_config *cfg, const vds_mc_summary *m,
                         const vds_sim_result *runs)
{
    const unsigned mask = computed_mask(cfg);
    return Py_BuildValue("{s:n,s:k,s:d,s:d,s:s,s:N,s:N,s:N,s:N,s:N,s:N,s:N}", "runs",
                         (Py_ssize_t)m->runs, "seed_first", cfg->seed, "distance_m",
                         cfg->distance_m, "dx_m", cfg->dx_m, "norm",
                         vds_normalization_name(cfg->norm), "gain_over_open",
                         interval_dict(&m->gain_over_open), "gain_over_locked",
                         interval_dict(&m->gain_over_locked), "gain_over_equal_slip",
                         interval_dict(&m->gain_over_equal_slip), "eta_mean",
                         by_driveline(m->eta_mean, mask), "immobilized_fraction",
                         by_driveline(m->immobilized_fraction, mask), "motor_limited_fraction",
                         by_driveline(m->motor_limited_fraction, mask), "per_run",
                         per_run_dict(runs, m->runs, mask));
}

PyObject *vdspy_monte_carlo(PyObject *self, PyObject *args)
{
    (void)self;
    static const char ctx[] = "vds.monte_carlo()";
    PyObject *vo, *to, *distance, *dx, *seed, *drivelines, *target;
    const char *norm;
    int no_skid, threads;
    Py_ssize_t runs;
    if (!PyArg_ParseTuple(args, "OOniOOOOsOp", &vo, &to, &runs, &threads, &distance, &dx, &seed,
                          &drivelines, &norm, &target, &no_skid))
        return NULL;
    vdspy_Vehicle *v = vdspy_vehicle_arg(vo, ctx);
    vdspy_Terrain *t = v ? vdspy_terrain_arg(to, v, ctx) : NULL;
    vds_sim_config cfg;
    if (!t || course_config(v, ctx, distance, dx, seed, drivelines, norm, target, no_skid, &cfg) < 0)
        return NULL;
    if (runs < 1 || runs > 100000)
        return vdspy_raisef(VDS_ERR_CONFIG, ctx, "runs: value %zd is out of range; allowed: 1 <= value <= 100000",
                            runs);
    if (threads < 0 || threads > 1024)
        return vdspy_raisef(VDS_ERR_CONFIG, ctx,
                            "threads: value %d is out of range; allowed: 0 (all cores) <= value <= 1024", threads);
    vds_sim_result *all = calloc((size_t)runs, sizeof *all);
    if (!all)
        return PyErr_NoMemory();
    vds_mc_summary m;
    vds_status st;
    Py_BEGIN_ALLOW_THREADS
    st = vds_monte_carlo(&v->spec, &t->spec, &cfg, (size_t)runs, threads, all, &m, NULL, NULL);
    Py_END_ALLOW_THREADS
    PyObject *out = st == VDS_OK ? mc_dict(&cfg, &m, all) : vdspy_raise(st, ctx, NULL, NULL);
    for (Py_ssize_t k = 0; k < runs; ++k)
        vds_sim_result_free(&all[k]);
    free(all);
    return out;
}

/* --- terrain samples ------------------------------------------------------------------------ */

PyObject *vdspy_terrain_sample(PyObject *self, PyObject *args)
{
    (void)self;
    static const char ctx[] = "vds.Terrain.sample()";
    PyObject *to, *vo, *distance, *dx, *seed_o;
    if (!PyArg_ParseTuple(args, "OOOOO", &to, &vo, &distance, &dx, &seed_o))
        return NULL;
    vdspy_Vehicle *v = vdspy_vehicle_arg(vo, ctx);
    vdspy_Terrain *t = v ? vdspy_terrain_arg(to, v, ctx) : NULL;
    double L, h;
    unsigned long seed;
    if (!t || vdspy_number(distance, ctx, "distance_m", 1e-3, 1e6, VDS_ERR_CONFIG, &L) < 0 ||
        vdspy_number(dx, ctx, "dx_m", 1e-6, 10.0, VDS_ERR_CONFIG, &h) < 0 ||
        seed_arg(seed_o, ctx, &seed) < 0)
        return NULL;
    if (L / h > 2e7)
        return vdspy_raisef(VDS_ERR_CONFIG, ctx, "distance_m / dx_m = %.3g steps; allowed: at most 2e7",
                            L / h);
    vds_terrain s;
    int rc;
    Py_BEGIN_ALLOW_THREADS
    rc = vds_terrain_generate(&t->spec, &v->spec, L, h, seed, &s);
    Py_END_ALLOW_THREADS
    if (rc != 0)
        return vdspy_raise(VDS_ERR_NOMEM, ctx, NULL, NULL);
    PyObject *out = terrain_series(&s);
    vds_terrain_free(&s);
    return out;
}
