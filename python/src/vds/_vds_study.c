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

#include "vds/fair.h"
#include "vds/simulate.h"
#include "vds/study.h"
#include "vds/sweep.h"
#include "vds/warnings.h"

/* --- sweeps --------------------------------------------------------------------------------- */

/* The axles of a bit set (bit a - 1: axle a) as a list of numbers. */
static PyObject *axle_list(unsigned axles)
{
    PyObject *list = PyList_New(0);
    for (int a = 1; list && a <= 32; ++a) {
        if (!((axles >> (a - 1)) & 1u))
            continue;
        PyObject *x = PyLong_FromLong(a);
        if (!x || PyList_Append(list, x) < 0)
            Py_CLEAR(list);
        Py_XDECREF(x);
    }
    return list;
}

/* One column of the grid: the value of row j. */
typedef double (*row_value)(const vds_sweep_row *r, int index);

static double row_p(const vds_sweep_row *r, int k) { (void)k; return r->p; }
static double row_u1(const vds_sweep_row *r, int k) { (void)k; return r->u1; }
static double row_u2(const vds_sweep_row *r, int k) { (void)k; return r->u2; }
static double row_s_da(const vds_sweep_row *r, int k) { (void)k; return r->s_da; }
static double row_eta(const vds_sweep_row *r, int k) { (void)k; return r->eta_vmp; }
static double row_s_dv(const vds_sweep_row *r, int k) { (void)k; return r->s_dv; }
static double row_u_axle(const vds_sweep_row *r, int k) { return r->u_axle[k]; }
static double row_m_H_axle(const vds_sweep_row *r, int k) { return r->axle[k].m_H; }
static double row_s_axle(const vds_sweep_row *r, int k) { return r->axle[k].s; }
static double row_F_axle(const vds_sweep_row *r, int k) { return r->axle[k].F_x_N; }
static double row_m_H_group(const vds_sweep_row *r, int k) { return r->group[k].m_H; }
static double row_s_group(const vds_sweep_row *r, int k) { return r->group[k].s; }
static double row_F_group(const vds_sweep_row *r, int k) { return r->group[k].F_x_N; }

static int sweep_column(PyObject *d, const char *key, const vds_study_sweep *s, row_value f,
                        int index, double *col)
{
    const size_t n = (size_t)s->points;
    for (size_t j = 0; j < n; ++j)
        col[j] = f(&s->rows[j], index);
    return vdspy_set(d, key, vdspy_doubles_bytes(col, n));
}

/* The grid as columns named as the vds sweep CSV: p, u1, u2, s_da, eta_vmp, s_dv; per axle k
 * u_axle<k>, m_H_axle<k>, s_axle<k>, F_axle<k>_N; per group g m_H_group<g>, s_group<g>,
 * F_group<g>_N; and status_code. */
static PyObject *sweep_rows(const vds_study_sweep *s)
{
    static const struct {
        const char *key;
        row_value f;
    } once[] = {{"p", row_p}, {"u1", row_u1}, {"u2", row_u2}, {"s_da", row_s_da},
                {"eta_vmp", row_eta}, {"s_dv", row_s_dv}},
      per_axle[] = {{"u_axle%d", row_u_axle}, {"m_H_axle%d", row_m_H_axle},
                    {"s_axle%d", row_s_axle}, {"F_axle%d_N", row_F_axle}},
      per_group[] = {{"m_H_group%d", row_m_H_group}, {"s_group%d", row_s_group},
                     {"F_group%d_N", row_F_group}};
    const size_t n = (size_t)s->points;
    double *col = malloc(n * sizeof *col);
    PyObject *d = col ? PyDict_New() : PyErr_NoMemory();
    char key[32];
    for (size_t q = 0; d && q < sizeof once / sizeof once[0]; ++q)
        if (sweep_column(d, once[q].key, s, once[q].f, 0, col) < 0)
            Py_CLEAR(d);
    for (int a = 0; d && a < s->n_axles && a < VDS_MAX_AXLES; ++a)
        for (size_t q = 0; d && q < sizeof per_axle / sizeof per_axle[0]; ++q) {
            snprintf(key, sizeof key, per_axle[q].key, a + 1);
            if (sweep_column(d, key, s, per_axle[q].f, a, col) < 0)
                Py_CLEAR(d);
        }
    for (int g = 0; d && g < 2; ++g)
        for (size_t q = 0; d && q < sizeof per_group / sizeof per_group[0]; ++q) {
            snprintf(key, sizeof key, per_group[q].key, g + 1);
            if (sweep_column(d, key, s, per_group[q].f, g, col) < 0)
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
                         "eta_vmp", o->eta_vmp, "s_dv", o->s_dv, "s1", o->s1, "s2", o->s2,
                         "at_bound", o->at_bound ? Py_True : Py_False);
}

/* As vds sweep --json: [{group, axles, u (the swept ratio), u1, u2}]. */
static PyObject *sweep_zeros(const vds_study_sweep *s)
{
    PyObject *list = PyList_New(s->n_zero);
    for (int i = 0; list && i < s->n_zero; ++i) {
        const vds_zero_force *z = &s->zero[i];
        PyObject *e = Py_BuildValue("{s:i,s:N,s:d,s:d,s:d}", "group", z->group, "axles",
                                    axle_list(s->sweep.group[z->group - 1]), "u", z->p, "u1",
                                    z->u1, "u2", z->u2);
        if (!e) {
            Py_CLEAR(list);
            break;
        }
        PyList_SET_ITEM(list, i, e);
    }
    return list;
}

/* The sweep of a case with the axle groups of `axles` (None: axle 1 and axle 2; else the text
 * of vds sweep --axles), checked as the vds program checks them. 0 or -1. */
static int sweep_setup(const vdspy_Vehicle *v, int which, PyObject *axles, const char *ctx,
                       vds_sweep *sw)
{
    *sw = vds_sweep_paper(&v->spec, (vds_sweep_case)which);
    if (axles == Py_None) {
        if (vds_sweep_check_groups(&v->spec, sw) != 0) {
            vdspy_raise(VDS_ERR_INPUT, ctx, "the vehicle needs wheels on axles 1 and 2 (field "
                        "wheels[].axle), or axles= naming two groups of its axles", NULL);
            return -1;
        }
        return 0;
    }
    if (!PyUnicode_Check(axles)) {
        PyErr_Format(PyExc_TypeError, "%s: axles must be a str such as '1,2:3' or None", ctx);
        return -1;
    }
    const char *text = PyUnicode_AsUTF8(axles);
    const int n_axles = v->spec.geometry.n_axles;
    char err[256];
    if (!text)
        return -1;
    if (vds_sweep_parse_groups(text, n_axles, sw->group, err, sizeof err) != 0) {
        vdspy_raisef(VDS_ERR_CONFIG, ctx, "axles: '%.60s': %s; allowed: two groups "
                     "A[,A...]:B[,B...] of axle numbers 1 to %d (e.g. 1:2, 1,2:3), no axle in "
                     "both", text, err, n_axles);
        return -1;
    }
    if (vds_sweep_check_groups(&v->spec, sw) != 0) {
        vdspy_raisef(VDS_ERR_CONFIG, ctx, "axles: '%.60s': every axle of a group needs a wheel "
                     "of the vehicle (field wheels[].axle)", text);
        return -1;
    }
    return 0;
}

static PyObject *sweep_dict(const vdspy_Vehicle *v, const vds_study_sweep *s)
{
    static const char *const names[] = {"", "I", "II", "III"};
    const int which = (int)s->sweep.which;
    vds_warnings w;
    vds_warnings_init(&w);
    vds_check_vehicle(&v->spec, NAN, &w);
    PyObject *groups = Py_BuildValue("{s:N,s:N,s:N}", "u1", axle_list(s->sweep.group[0]), "u2",
                                     axle_list(s->sweep.group[1]), "held_at_u_fd",
                                     axle_list(s->held));
    PyObject *d = groups ? sweep_rows(s) : NULL;
    if (d && (vdspy_set(d, "case", PyUnicode_FromString(names[which])) < 0 ||
              vdspy_set(d, "vehicle", PyUnicode_FromString(v->spec.name)) < 0 ||
              vdspy_set(d, "swept", PyUnicode_FromString(which == VDS_CASE_II ? "u2" : "u1")) < 0 ||
              vdspy_set(d, "points", PyLong_FromLong(s->points)) < 0 ||
              vdspy_set(d, "n_axles", PyLong_FromLong(s->n_axles)) < 0 ||
              vdspy_set(d, "p_min", PyFloat_FromDouble(s->sweep.p_min)) < 0 ||
              vdspy_set(d, "p_max", PyFloat_FromDouble(s->sweep.p_max)) < 0 ||
              vdspy_set(d, "ratio_sum", which == VDS_CASE_III ? PyFloat_FromDouble(s->sweep.ratio_sum)
                                                              : Py_NewRef(Py_None)) < 0 ||
              vdspy_set(d, "axle_groups", Py_NewRef(groups)) < 0 ||
              vdspy_set(d, "status", PyUnicode_FromString(vds_status_word(s->optimum.status))) < 0 ||
              vdspy_set(d, "optimum", sweep_optimum(&s->optimum)) < 0 ||
              vdspy_set(d, "zero_force", sweep_zeros(s)) < 0 ||
              vdspy_set(d, "warnings", vdspy_warnings_list(&w)) < 0))
        Py_CLEAR(d);
    Py_XDECREF(groups);
    return d;
}

PyObject *vdspy_sweep(PyObject *self, PyObject *args)
{
    (void)self;
    static const char ctx[] = "vds.sweep()";
    PyObject *vo, *points_o, *tol_o, *axles;
    int which;
    if (!PyArg_ParseTuple(args, "OiOOO", &vo, &which, &points_o, &tol_o, &axles))
        return NULL;
    vdspy_Vehicle *v = vdspy_vehicle_arg(vo, ctx);
    double tol_p;
    long long points;
    vds_sweep sw;
    if (!v || vdspy_whole(points_o, ctx, "points", 3, 1000000, VDS_ERR_CONFIG, &points) < 0 ||
        vdspy_number(tol_o, ctx, "tol_p", 1e-14, 1e-2, VDS_ERR_CONFIG, &tol_p) < 0)
        return NULL;
    if (which < 1 || which > 3)
        return vdspy_raisef(VDS_ERR_UNKNOWN_NAME, ctx, "case %d is unknown; allowed: I, II, III", which);
    if (sweep_setup(v, which, axles, ctx, &sw) < 0)
        return NULL;
    vds_study_sweep s;
    vds_status st;
    Py_BEGIN_ALLOW_THREADS
    st = vds_study_sweep_run_with(&v->spec, &sw, (int)points, tol_p, &s);
    Py_END_ALLOW_THREADS
    if (st != VDS_OK)
        return vdspy_raise(st, ctx, NULL, NULL);
    PyObject *d = sweep_dict(v, &s);
    vds_study_sweep_free(&s);
    return d;
}

/* --- course configuration ------------------------------------------------------------------- */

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
        if (*mask & (1u << d)) { /* as the program's --drivelines: each name once */
            vdspy_raisef(VDS_ERR_CONFIG, ctx, "drivelines: '%.40s' is given more than once; give "
                         "each once; allowed: open, locked, equal-slip, vds", name);
            Py_DECREF(seq);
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
        vdspy_seed(seed, ctx, &cfg->seed) < 0 || drivelines_arg(drivelines, ctx, &cfg->drivelines) < 0 ||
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

/* As vds simulate --json, key for key. */
static PyObject *stats_dict(const vds_sim_stats *s, int n_axles)
{
    const size_t na = n_axles > 0 ? (size_t)n_axles : 0;
    const struct {
        const char *key;
        double v;
    } f[] = {
        {"immobilized_fraction", s->immobilized_fraction},
        {"infeasible_fraction", s->infeasible_fraction},
        {"motor_limited_fraction", s->motor_limited_fraction},
        {"limit_active_fraction", s->limit_active_fraction},
        {"braking_fraction", s->braking_fraction},
        {"eta_mean", s->eta_mean}, {"eta_std", s->eta_std}, {"eta_min", s->eta_min},
        {"eta_max", s->eta_max}, {"V_mean_m_s", s->V_mean}, {"V_std_m_s", s->V_std},
        {"V_min_m_s", s->V_min}, {"V_max_m_s", s->V_max}, {"V_time_mean_m_s", s->V_time_mean},
        {"power_mean_W", s->power_mean_W}, {"slip_power_loss_mean_W", s->slip_power_loss_mean_W},
        {"tractive_efficiency_mean", s->tractive_efficiency_mean},
        {"dF_LR_max_N", s->dF_LR_max_all_N}, {"yaw_moment_max_N_m", s->yaw_moment_max_N_m},
        {"alpha_max_deg", s->alpha_max_deg}, {"alpha_yaw_deg", s->alpha_yaw_deg},
    };
    PyObject *d = PyDict_New();
    if (!d || vdspy_set(d, "steps", PyLong_FromSize_t(s->steps)) < 0 ||
        vdspy_set(d, "mobile_steps", PyLong_FromSize_t(s->mobile)) < 0 ||
        vdspy_set(d, "dF_LR_max_per_axle_N", vdspy_tuple_d(s->dF_LR_max_N, na)) < 0)
        goto fail;
    for (size_t k = 0; k < sizeof f / sizeof f[0]; ++k)
        if (vdspy_set(d, f[k].key, vdspy_num_or_none(f[k].v)) < 0)
            goto fail;
    return d;
fail:
    Py_XDECREF(d);
    return NULL;
}

static const int gain_bases[3] = {VDS_DRIVELINE_OPEN, VDS_DRIVELINE_LOCKED,
                                  VDS_DRIVELINE_EQUAL_SLIP};
static const char *const gain_keys[3] = {"over_open", "over_locked", "over_equal_slip"};
static const char *const gain_percent_keys[3] = {
    "gain_over_open_percent", "gain_over_locked_percent", "gain_over_equal_slip_percent"};

static const vds_sim_gain *gain_of(const vds_sim_result *r, int k)
{
    return k == 0 ? &r->over_open : k == 1 ? &r->over_locked : &r->over_equal_slip;
}

/* gain_over_*_percent and gains {over_*: {steps, eta_base_mean, eta_vds_mean, gain_percent,
 * gain_V_percent, held_equal}}, as vds simulate --json. */
static int gains_keys(PyObject *d, const vds_vehicle_spec *veh, const vds_sim_result *r)
{
    PyObject *g = PyDict_New();
    for (int k = 0; g && k < 3; ++k) {
        const vds_sim_gain *x = gain_of(r, k);
        char held[320];
        vds_fair_held_equal(r->config.norm, r->config.norm_target, gain_bases[k], veh->model.n,
                            veh->model.u_fd, held, sizeof held);
        if (vdspy_set(d, gain_percent_keys[k], vdspy_num_or_none(x->gain_percent)) < 0 ||
            vdspy_set(g, gain_keys[k],
                      Py_BuildValue("{s:n,s:N,s:N,s:N,s:N,s:s}", "steps", (Py_ssize_t)x->steps,
                                    "eta_base_mean", vdspy_num_or_none(x->eta_base),
                                    "eta_vds_mean", vdspy_num_or_none(x->eta), "gain_percent",
                                    vdspy_num_or_none(x->gain_percent), "gain_V_percent",
                                    vdspy_num_or_none(x->gain_V_percent), "held_equal", held)) < 0)
            Py_CLEAR(g);
    }
    return g ? vdspy_set(d, "gains", g) : -1;
}

/* The drivelines a run computed (the vds program prints these): the requested ones, and
 * vds-locked-power when the power normalization compares the VDS with locked ratios. */
static unsigned computed_mask(const vds_sim_result *r)
{
    unsigned m = 0;
    for (int d = 0; d < VDS_N_DRIVELINES; ++d)
        if (r->stats[d].steps > 0)
            m |= 1u << d;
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

/* The course's warnings as vds simulate gives them: the vehicle's and the (first) run's. */
static PyObject *course_warnings(const vds_vehicle_spec *veh, const vds_sim_result *r)
{
    vds_warnings w;
    vds_warnings_init(&w);
    vds_check_vehicle(veh, NAN, &w);
    vds_check_simulation(veh, r, &w);
    return vdspy_warnings_list(&w);
}

/* The budget's keys: normalization, normalization_target (U or K; None for power and for the
 * default n u_fd or n / u_fd, as the vds program writes null), no_skid. */
static int budget_keys(PyObject *d, const vds_sim_config *c)
{
    return vdspy_set(d, "normalization", PyUnicode_FromString(vds_normalization_name(c->norm))) < 0 ||
                   vdspy_set(d, "normalization_target",
                             c->norm == VDS_NORM_POWER ? Py_NewRef(Py_None)
                                                       : vdspy_num_or_none(c->norm_target)) < 0 ||
                   vdspy_set(d, "no_skid", PyBool_FromLong(c->no_skid)) < 0
               ? -1
               : 0;
}

static PyObject *run_dict(const vdspy_Vehicle *v, const vdspy_Terrain *t, const vds_sim_result *r)
{
    const vds_sim_config *c = &r->config;
    const unsigned mask = computed_mask(r);
    PyObject *dl = PyDict_New(), *series = c->keep_series ? PyDict_New() : Py_NewRef(Py_None);
    for (int d = 0; dl && series && d < VDS_N_DRIVELINES; ++d) {
        if (!((mask >> d) & 1u))
            continue;
        if (vdspy_set(dl, vds_driveline_name(d), stats_dict(&r->stats[d], r->n_axles)) < 0 ||
            (c->keep_series && vdspy_set(series, vds_driveline_name(d), series_of(r, d)) < 0))
            Py_CLEAR(dl);
    }
    const double V_a_star = v->spec.model.omega0_rad_s * vds_rolling_radius_base(&v->spec.model);
    PyObject *out = dl && series ? Py_BuildValue(
        "{s:s,s:s,s:k,s:d,s:d,s:n,s:n,s:d,s:d,s:N,s:N,s:N}", "vehicle", v->spec.name, "terrain",
        t->spec.name, "seed", c->seed, "distance_m", c->distance_m, "step_m", c->dx_m, "steps",
        (Py_ssize_t)r->n_points, "n_wheels", (Py_ssize_t)r->n_wheels, "omega_0_rad_s",
        v->spec.model.omega0_rad_s, "V_a_star_m_s", V_a_star, "drivelines", Py_NewRef(dl),
        "series", Py_NewRef(series), "terrain_series",
        c->keep_series ? terrain_series(&r->terrain) : Py_NewRef(Py_None)) : NULL;
    Py_XDECREF(dl);
    Py_XDECREF(series);
    if (out && (budget_keys(out, c) < 0 || gains_keys(out, &v->spec, r) < 0 ||
                vdspy_set(out, "warnings", course_warnings(&v->spec, r)) < 0))
        Py_CLEAR(out);
    return out;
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

/* As vds simulate --runs N --json: {runs, mean, std, ci95_lo, ci95_hi}. */
static PyObject *interval_dict(const vds_mc_interval *i)
{
    return Py_BuildValue("{s:n,s:N,s:N,s:N,s:N}", "runs", (Py_ssize_t)i->n, "mean",
                         vdspy_num_or_none(i->mean), "std", vdspy_num_or_none(i->std), "ci95_lo",
                         vdspy_num_or_none(i->ci95_lo), "ci95_hi", vdspy_num_or_none(i->ci95_hi));
}

/* One value per run of a run's quantity q (0 .. 5, see per_run_dict) of driveline dl. */
static double run_value(const vds_sim_result *r, int q, int dl)
{
    switch (q) {
    case 0: return r->over_open.gain_percent;
    case 1: return r->over_locked.gain_percent;
    case 2: return r->over_equal_slip.gain_percent;
    case 3: return r->over_open.gain_V_percent;
    case 4: return r->stats[dl].eta_mean;
    case 5: return r->stats[dl].immobilized_fraction;
    default: return r->stats[dl].motor_limited_fraction;
    }
}

/* Per-run values ([k]: the run of seed + k), the columns of vds simulate --runs N --csv. */
static PyObject *per_run_dict(const vds_sim_result *runs, size_t n, unsigned mask)
{
    static const char *const once[4] = {"gain_over_open_percent", "gain_over_locked_percent",
                                        "gain_over_equal_slip_percent", "gain_V_over_open_percent"};
    static const char *const per_dl[3] = {"eta_mean", "immobilized_fraction",
                                          "motor_limited_fraction"};
    double *x = malloc((n ? n : 1) * sizeof *x);
    PyObject *d = x ? PyDict_New() : PyErr_NoMemory();
    for (int q = 0; d && q < 4; ++q) {
        for (size_t k = 0; k < n; ++k)
            x[k] = run_value(&runs[k], q, 0);
        if (vdspy_set(d, once[q], vdspy_doubles_bytes(x, n)) < 0)
            Py_CLEAR(d);
    }
    for (int q = 0; d && q < 3; ++q) {
        PyObject *by = PyDict_New();
        for (int dl = 0; by && dl < VDS_N_DRIVELINES; ++dl) {
            if (!((mask >> dl) & 1u))
                continue;
            for (size_t k = 0; k < n; ++k)
                x[k] = run_value(&runs[k], 4 + q, dl);
            if (vdspy_set(by, vds_driveline_name(dl), vdspy_doubles_bytes(x, n)) < 0)
                Py_CLEAR(by);
        }
        if (!by || vdspy_set(d, per_dl[q], by) < 0)
            Py_CLEAR(d);
    }
    free(x);
    return d;
}

static PyObject *by_driveline(const double *x, unsigned mask)
{
    PyObject *d = PyDict_New();
    for (int k = 0; d && k < VDS_N_DRIVELINES; ++k)
        if (((mask >> k) & 1u) && vdspy_set(d, vds_driveline_name(k), vdspy_num_or_none(x[k])) < 0)
            Py_CLEAR(d);
    return d;
}

static PyObject *mc_dict(const vds_vehicle_spec *veh, const vds_sim_config *cfg,
                         const vds_mc_summary *m, const vds_sim_result *runs)
{
    const unsigned mask = computed_mask(&runs[0]);
    PyObject *d = Py_BuildValue(
        "{s:n,s:k,s:d,s:d,s:N,s:N,s:N,s:N,s:N,s:N,s:N}", "runs", (Py_ssize_t)m->runs,
        "seed_first", cfg->seed, "distance_m", cfg->distance_m, "step_m", cfg->dx_m,
        "gain_over_open_percent", interval_dict(&m->gain_over_open), "gain_over_locked_percent",
        interval_dict(&m->gain_over_locked), "gain_over_equal_slip_percent",
        interval_dict(&m->gain_over_equal_slip), "eta_mean", by_driveline(m->eta_mean, mask),
        "immobilized_fraction", by_driveline(m->immobilized_fraction, mask),
        "motor_limited_fraction", by_driveline(m->motor_limited_fraction, mask), "per_run",
        per_run_dict(runs, m->runs, mask));
    if (d && (budget_keys(d, cfg) < 0 ||
              vdspy_set(d, "warnings", course_warnings(veh, &runs[0])) < 0))
        Py_CLEAR(d);
    return d;
}

PyObject *vdspy_monte_carlo(PyObject *self, PyObject *args)
{
    (void)self;
    static const char ctx[] = "vds.monte_carlo()";
    PyObject *vo, *to, *runs_o, *threads_o, *distance, *dx, *seed, *drivelines, *target;
    const char *norm;
    int no_skid;
    if (!PyArg_ParseTuple(args, "OOOOOOOOsOp", &vo, &to, &runs_o, &threads_o, &distance, &dx,
                          &seed, &drivelines, &norm, &target, &no_skid))
        return NULL;
    vdspy_Vehicle *v = vdspy_vehicle_arg(vo, ctx);
    vdspy_Terrain *t = v ? vdspy_terrain_arg(to, v, ctx) : NULL;
    vds_sim_config cfg;
    long long runs, threads;
    if (!t || vdspy_whole(runs_o, ctx, "runs", 1, 100000, VDS_ERR_CONFIG, &runs) < 0 ||
        vdspy_whole(threads_o, ctx, "threads", 0, 1024, VDS_ERR_CONFIG, &threads) < 0 ||
        course_config(v, ctx, distance, dx, seed, drivelines, norm, target, no_skid, &cfg) < 0)
        return NULL;
    if ((double)cfg.seed + (double)runs - 1.0 > 4294967295.0)
        return vdspy_raisef(VDS_ERR_CONFIG, ctx, "seed %lu and runs %lld: the last seed would be "
                            "%.0f; allowed: seeds up to 4294967295", cfg.seed, runs,
                            (double)cfg.seed + (double)runs - 1.0);
    vds_sim_result *all = calloc((size_t)runs, sizeof *all);
    if (!all)
        return PyErr_NoMemory();
    vds_mc_summary m;
    vds_status st;
    Py_BEGIN_ALLOW_THREADS
    st = vds_monte_carlo(&v->spec, &t->spec, &cfg, (size_t)runs, (int)threads, all, &m, NULL, NULL);
    Py_END_ALLOW_THREADS
    PyObject *out = st == VDS_OK ? mc_dict(&v->spec, &cfg, &m, all) : vdspy_raise(st, ctx, NULL, NULL);
    for (long long k = 0; k < runs; ++k)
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
        vdspy_seed(seed_o, ctx, &seed) < 0)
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
