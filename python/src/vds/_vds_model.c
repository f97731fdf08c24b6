/*
 * vds._vds: one instant of the model, as `vds eval` and `vds optimize`: the conditions of the
 * instant (the programs' --mu, --radius, --F-sum, --grade), given ratios or a driveline (open
 * differentials and locked ratios with their central motor, the VDS with the default power
 * budget) through Eqs. (3)-(30), the motor limits a command exceeds, the optimizer, and the
 * library's plausibility warnings (warnings.h).
 */
#include "_vds.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "vds/driveline.h"
#include "vds/fair.h"
#include "vds/qs_driveline.h"
#include "vds/simulate.h"
#include "vds/warnings.h"

/* --- the model's state ------------------------------------------------------------------ */

static int state_scalars(PyObject *d, const vds_state *st, int full)
{
    if (vdspy_set(d, "status", PyUnicode_FromString(vds_status_word(st->status))) < 0 ||
        vdspy_set(d, "n_wheels", PyLong_FromSize_t(st->n)) < 0 ||
        vdspy_set(d, "r_a0_m", PyFloat_FromDouble(st->r_a0_m)) < 0 ||
        vdspy_set(d, "r_a0_star_m", PyFloat_FromDouble(st->r_a0_star_m)) < 0 ||
        vdspy_set(d, "V_a_m_s", PyFloat_FromDouble(st->V_a_m_s)) < 0 ||
        vdspy_set(d, "V_a_star_m_s", PyFloat_FromDouble(st->V_a_star_m_s)) < 0)
        return -1;
    if (!full)
        return 0;
    double P = 0.0;
    for (size_t i = 0; i < st->n; ++i)
        P += st->power_W[i];
    if (vdspy_set(d, "s_da", PyFloat_FromDouble(st->s_da)) < 0 ||
        vdspy_set(d, "V_x_m_s", PyFloat_FromDouble(st->V_x_m_s)) < 0 ||
        vdspy_set(d, "eta_vmp", PyFloat_FromDouble(st->eta_vmp)) < 0 ||
        vdspy_set(d, "eta_vmp_eq30", PyFloat_FromDouble(st->eta_vmp_eq30)) < 0 ||
        vdspy_set(d, "s_dv", PyFloat_FromDouble(st->s_dv)) < 0 ||
        vdspy_set(d, "residual_N", PyFloat_FromDouble(st->residual_N)) < 0 ||
        vdspy_set(d, "power_sum_W", PyFloat_FromDouble(P)) < 0 ||
        vdspy_set(d, "iterations", PyLong_FromLong(st->iterations)) < 0)
        return -1;
    return 0;
}

PyObject *vdspy_state_dict(const vds_state *st, int full)
{
    PyObject *d = PyDict_New();
    const size_t n = st->n;
    if (!d || state_scalars(d, st, full) < 0 || vdspy_set(d, "u", vdspy_tuple_d(st->u, n)) < 0 ||
        vdspy_set(d, "m_H", vdspy_tuple_d(st->m_H, n)) < 0 ||
        vdspy_set(d, "omega_rad_s", vdspy_tuple_d(st->omega_rad_s, n)) < 0 ||
        vdspy_set(d, "V_t_m_s", vdspy_tuple_d(st->V_t_m_s, n)) < 0)
        goto fail;
    if (full && (vdspy_set(d, "s", vdspy_tuple_d(st->s, n)) < 0 ||
                 vdspy_set(d, "F_x_N", vdspy_tuple_d(st->F_x_N, n)) < 0 ||
                 vdspy_set(d, "torque_N_m", vdspy_tuple_d(st->torque_N_m, n)) < 0 ||
                 vdspy_set(d, "power_W", vdspy_tuple_d(st->power_W, n)) < 0))
        goto fail;
    return d;
fail:
    Py_XDECREF(d);
    return NULL;
}

/* --- the conditions of the instant (the programs' overrides) -------------------------------- */

int vdspy_conditions(const vds_vehicle_spec *in, const char *ctx, PyObject *mu, PyObject *r0,
                     PyObject *F_sum, PyObject *grade, vds_vehicle_spec *out, double *grade_deg)
{
    const size_t n = in->model.n;
    double v[VDS_MAX_WHEELS];
    *out = *in;
    *grade_deg = NAN;
    /* the order of the vds program (cli_apply_overrides): mu, radius, F_sum (at the file's
     * grade), grade */
    if (mu != Py_None) {
        if (vdspy_numbers(mu, ctx, "mu_px", n, 1, 1e-3, 5.0, v) < 0)
            return -1;
        for (size_t i = 0; i < n; ++i)
            out->model.wheel[i].traction.mu_px = v[i];
    }
    if (r0 != Py_None) {
        if (vdspy_numbers(r0, ctx, "r0_m", n, 1, 0.01, 10.0, v) < 0)
            return -1;
        for (size_t i = 0; i < n; ++i)
            out->model.wheel[i].r0_m = v[i];
        if (out->speed_from_V_a_star) /* V_a* as the vehicle gives it; omega_0 follows */
            out->model.omega0_rad_s = vds_omega0_for_V_a_star(&out->model, out->V_a_star_m_s);
    }
    if (F_sum != Py_None &&
        vdspy_number(F_sum, ctx, "F_sum_N", -VDS_F_SUM_MAX_N, VDS_F_SUM_MAX_N, VDS_ERR_INVALID,
                     &out->model.F_sum_N) < 0)
        return -1;
    if (grade != Py_None) {
        double g;
        if (vdspy_number(grade, ctx, "grade_deg", -89.0, 89.0, VDS_ERR_INVALID, &g) < 0)
            return -1;
        const double old = out->resistance_from_parts ? out->resistance.grade_deg : 0.0;
        const double rad = 3.14159265358979323846 / 180.0;
        const double F = out->model.F_sum_N +
                         out->mass_kg * out->g_m_s2 * (sin(g * rad) - sin(old * rad));
        if (!(fabs(F) <= VDS_F_SUM_MAX_N)) {
            vdspy_raisef(VDS_ERR_INVALID, ctx, "grade_deg: value %.10g gives F_sum = %.6g N; "
                         "allowed: |F_sum| <= 1e9 N", g, F);
            return -1;
        }
        out->model.F_sum_N = F;
        out->resistance.grade_deg = g;
        *grade_deg = g;
    }
    if (vds_vehicle_check(&out->model) != VDS_OK) {
        vdspy_raise(VDS_ERR_INVALID, ctx, "the vehicle with mu_px, r0_m, F_sum_N or grade_deg is "
                    "outside the model's domain (docs/vehicle-file.md)", NULL);
        return -1;
    }
    return 0;
}

/* The conditions' keys of every result: vehicle, omega_0_rad_s, F_sum_N, grade_deg. */
static int condition_keys(PyObject *d, const vds_vehicle_spec *spec, double grade_deg)
{
    return vdspy_set(d, "vehicle", PyUnicode_FromString(spec->name)) < 0 ||
                   vdspy_set(d, "omega_0_rad_s", PyFloat_FromDouble(spec->model.omega0_rad_s)) < 0 ||
                   vdspy_set(d, "F_sum_N", PyFloat_FromDouble(spec->model.F_sum_N)) < 0 ||
                   vdspy_set(d, "grade_deg", vdspy_num_or_none(grade_deg)) < 0
               ? -1
               : 0;
}

/* The names of the VDS_LIMIT_* bits of f: ["torque", "speed", "power"]. */
static PyObject *limit_names(unsigned f)
{
    PyObject *list = PyList_New(0);
    for (unsigned bit = VDS_LIMIT_TORQUE; list && bit <= VDS_LIMIT_POWER; bit <<= 1) {
        if (!(f & bit))
            continue;
        PyObject *s = PyUnicode_FromString(vds_limit_name(bit));
        if (!s || PyList_Append(list, s) < 0)
            Py_CLEAR(list);
        Py_XDECREF(s);
    }
    return list;
}

/* The power normalization's default budget, as the vds program sets it: the open
 * differentials' wheel power (0 W without load is a budget). When the open differentials
 * cannot move there is none: vds.Error with their status (positive) and the way out. 0 or -1. */
static int power_reference(const vds_vehicle_spec *spec, const char *ctx, const char *way_out,
                           double *P_W)
{
    vds_state open;
    const vds_status st = vds_open_differential(&spec->model, &open);
    *P_W = 0.0;
    if (st == VDS_OK) {
        for (size_t i = 0; i < spec->model.n; ++i)
            *P_W += open.power_W[i];
        return 0;
    }
    vdspy_raisef(st, ctx, "the power normalization's default budget is the open differentials' "
                 "wheel power, and the open differentials are %s here (%s); %s",
                 vds_status_word(st), vds_status_message(st), way_out);
    return -1;
}

/* --- evaluate: given ratios or a driveline ---------------------------------------------------- */

enum { EVAL_RATIOS = -1, EVAL_OPEN = 0, EVAL_LOCKED = 1, EVAL_VDS = 2 };

typedef struct {
    int driveline;
    vds_state st;
    vds_status status;
    vds_opt_problem problem;               /* vds */
    unsigned wheel_limits[VDS_MAX_WHEELS]; /* given ratios, vds */
    unsigned central_limits;               /* open, locked: the central motor */
} eval_result;

static int driveline_arg(PyObject *o, const char *ctx, int *d)
{
    static const char *const names[] = {"open", "locked", "vds"};
    *d = EVAL_RATIOS;
    if (o == Py_None)
        return 0;
    if (!PyUnicode_Check(o)) {
        PyErr_Format(PyExc_TypeError, "%s: driveline must be a str or None, not %s", ctx,
                     Py_TYPE(o)->tp_name);
        return -1;
    }
    const char *name = PyUnicode_AsUTF8(o);
    for (int k = 0; name && k < 3; ++k)
        if (strcmp(name, names[k]) == 0) {
            *d = k;
            return 0;
        }
    PyErr_Clear();
    vdspy_raisef(VDS_ERR_UNKNOWN_NAME, ctx, "driveline: unknown driveline '%.40s'; allowed: open, "
                 "locked, vds (or None with ratios)", name ? name : "?");
    return -1;
}

/* The driveline's state in spec's conditions (as vds eval). 0, or -1 with an exception. */
static int eval_run(const vds_vehicle_spec *spec, PyObject *ratios, const char *ctx,
                    eval_result *e)
{
    const vds_vehicle *m = &spec->model;
    if (e->driveline == EVAL_RATIOS) {
        double u[VDS_MAX_WHEELS];
        if (vdspy_numbers(ratios, ctx, "ratios", m->n, 0, VDS_U_REL_MIN * m->u_fd,
                          VDS_U_REL_MAX * m->u_fd, u) < 0)
            return -1;
        e->status = vds_evaluate(m, u, NULL, &e->st);
    } else if (e->driveline == EVAL_VDS) {
        vds_opt_problem_for_vehicle(spec, VDS_NORM_POWER, &e->problem);
        if (power_reference(spec, ctx, "use vds.optimize(vehicle, norm='power', target=P)",
                            &e->problem.power_W) < 0)
            return -1;
        vds_opt_result r;
        Py_BEGIN_ALLOW_THREADS
        e->status = vds_optimize(m, &e->problem, NULL, &r);
        Py_END_ALLOW_THREADS
        e->st = r.state;
        e->st.status = e->status;
    } else {
        vds_qs_driveline d;
        const vds_qs_kind kind = e->driveline == EVAL_OPEN ? VDS_QS_OPEN : VDS_QS_LOCKED;
        if (vds_qs_driveline_init(&d, kind, spec, VDS_NORM_POWER, NAN, 1) != VDS_OK) {
            vdspy_raise(VDS_ERR_INVALID, ctx, "the vehicle is not valid for this driveline", NULL);
            return -1;
        }
        e->status = vds_qs_driveline_step(&d, m, 0.0, &e->st, &e->central_limits);
        if (e->status == VDS_MOTOR_LIMITED)
            e->st.status = VDS_OK; /* the traction state is complete; the motors cannot hold it */
        return 0; /* one central motor: no per-wheel limits (as vds eval) */
    }
    if (vds_motor_limit_flags(spec, &e->st, e->wheel_limits) > 0 && e->status == VDS_OK)
        e->status = VDS_MOTOR_LIMITED;
    return 0;
}

static void eval_warnings(const vds_vehicle_spec *spec, const eval_result *e, double grade,
                          vds_warnings *w)
{
    vds_warnings_init(w);
    vds_check_vehicle(spec, grade, w);
    if (e->driveline == EVAL_VDS) {
        vds_opt_result r;
        memset(&r, 0, sizeof r);
        r.status = e->status;
        r.state = e->st;
        r.norm = VDS_NORM_POWER;
        vds_check_optimum(spec, &e->problem, &r, w);
    } else {
        vds_check_state(spec, &e->st,
                        e->driveline == EVAL_RATIOS ? "these ratios" : "this driveline", w);
    }
}

static PyObject *eval_dict(const vds_vehicle_spec *spec, const eval_result *e, double grade)
{
    static const char *const words[] = {"ratios", "open", "locked", "vds"};
    const size_t n = e->st.n;
    vds_warnings w;
    eval_warnings(spec, e, grade, &w);
    PyObject *d = vdspy_state_dict(&e->st, e->st.status == VDS_OK);
    PyObject *beyond = d ? PyList_New((Py_ssize_t)n) : NULL;
    unsigned all = e->central_limits;
    for (size_t i = 0; beyond && i < n; ++i) {
        PyObject *names = limit_names(e->wheel_limits[i]);
        if (!names)
            Py_CLEAR(beyond);
        else
            PyList_SET_ITEM(beyond, (Py_ssize_t)i, names);
        all |= e->wheel_limits[i];
    }
    /* vdspy_set steals beyond, also when it fails */
    const int rc = beyond ? vdspy_set(d, "beyond_limits", beyond) : -1;
    beyond = NULL;
    if (rc < 0 || vdspy_set(d, "status", PyUnicode_FromString(vds_status_word(e->status))) < 0 ||
        vdspy_set(d, "driveline", PyUnicode_FromString(words[e->driveline + 1])) < 0 ||
        condition_keys(d, spec, grade) < 0 ||
        vdspy_set(d, "motor_limits_exceeded", limit_names(all)) < 0 ||
        vdspy_set(d, "warnings", vdspy_warnings_list(&w)) < 0)
        goto fail;
    if (e->driveline == EVAL_VDS) {
        char held[320];
        vds_fair_held_equal(VDS_NORM_POWER, NAN, VDS_DRIVELINE_OPEN, spec->model.n,
                            spec->model.u_fd, held, sizeof held);
        if (vdspy_set(d, "normalization", PyUnicode_FromString("power")) < 0 ||
            vdspy_set(d, "normalization_target", PyFloat_FromDouble(e->problem.power_W)) < 0 ||
            vdspy_set(d, "held_equal", PyUnicode_FromString(held)) < 0)
            goto fail;
    }
    return d;
fail:
    Py_XDECREF(d);
    return NULL;
}

PyObject *vdspy_evaluate(PyObject *self, PyObject *args)
{
    (void)self;
    static const char ctx[] = "vds.evaluate()";
    PyObject *vo, *ratios, *dl, *mu, *r0, *F_sum, *grade;
    if (!PyArg_ParseTuple(args, "OOOOOOO", &vo, &ratios, &dl, &mu, &r0, &F_sum, &grade))
        return NULL;
    vdspy_Vehicle *v = vdspy_vehicle_arg(vo, ctx);
    eval_result e;
    memset(&e, 0, sizeof e);
    if (!v || driveline_arg(dl, ctx, &e.driveline) < 0)
        return NULL;
    if ((ratios == Py_None) == (e.driveline == EVAL_RATIOS))
        return vdspy_raise(VDS_ERR_CONFIG, ctx,
                           ratios == Py_None ? "give ratios (one per driven wheel) or driveline "
                                               "('open', 'locked', 'vds')"
                                             : "give ratios or driveline, not both",
                           NULL);
    vds_vehicle_spec spec;
    double grade_deg;
    if (vdspy_conditions(&v->spec, ctx, mu, r0, F_sum, grade, &spec, &grade_deg) < 0 ||
        eval_run(&spec, ratios, ctx, &e) < 0)
        return NULL;
    if (e.status < 0)
        return vdspy_raise(e.status, ctx, NULL, NULL);
    PyObject *d = eval_dict(&spec, &e, grade_deg);
    if (!d || e.status == VDS_OK)
        return d;
    return vdspy_raise(e.status, ctx, NULL, d); /* a physical outcome: the result in .result */
}

PyObject *vdspy_open_differential(PyObject *self, PyObject *args)
{
    (void)self;
    static const char ctx[] = "vds.open_differential()";
    PyObject *vo;
    if (!PyArg_ParseTuple(args, "O", &vo))
        return NULL;
    vdspy_Vehicle *v = vdspy_vehicle_arg(vo, ctx);
    if (!v)
        return NULL;
    vds_state st;
    const vds_status status = vds_open_differential(&v->spec.model, &st);
    if (status == VDS_OK)
        return vdspy_state_dict(&st, 1);
    if (status < 0)
        return vdspy_raise(status, ctx, NULL, NULL);
    PyObject *partial = vdspy_state_dict(&st, 0);
    return partial ? vdspy_raise(status, ctx, NULL, partial) : NULL;
}

/* --- optimize ----------------------------------------------------------------------------- */

static int bounds_arg(const vds_vehicle_spec *spec, const char *context, PyObject *u_min,
                      PyObject *u_max, vds_opt_problem *p)
{
    const size_t n = spec->model.n;
    if (u_min != Py_None && vdspy_numbers(u_min, context, "u_min", n, 1, 0.0, 1e6, p->u_min) < 0)
        return -1;
    if (u_max != Py_None && vdspy_numbers(u_max, context, "u_max", n, 1, 1e-6, 1e6, p->u_max) < 0)
        return -1;
    for (size_t i = 0; i < n; ++i)
        if (!(p->u_max[i] > p->u_min[i])) {
            vdspy_raisef(VDS_ERR_CONFIG, context,
                         "u_max[%zu] = %.10g must be above u_min[%zu] = %.10g", i, p->u_max[i], i,
                         p->u_min[i]);
            return -1;
        }
    return 0;
}

int vdspy_problem(const vds_vehicle_spec *spec, const char *context, const char *norm_name,
                  PyObject *target, PyObject *u_min, PyObject *u_max, int no_skid,
                  vds_opt_problem *p)
{
    vds_normalization norm;
    if (vdspy_norm_arg(norm_name, context, &norm) < 0 ||
        vds_opt_problem_for_vehicle(spec, norm, p) != VDS_OK)
        return -1;
    p->no_skid = no_skid;
    if (bounds_arg(spec, context, u_min, u_max, p) < 0)
        return -1;
    if (target != Py_None) {
        double t;
        if (norm == VDS_NORM_NONE) {
            vdspy_raise(VDS_ERR_CONFIG, context,
                        "target has no meaning with norm 'none'; allowed with ratio-sum, "
                        "mean-speed, power",
                        NULL);
            return -1;
        }
        if (vdspy_number(target, context, "target", 1e-6, 1e12, VDS_ERR_CONFIG, &t) < 0)
            return -1;
        if (norm == VDS_NORM_RATIO_SUM)
            p->ratio_sum = t;
        else if (norm == VDS_NORM_MEAN_SPEED)
            p->inv_ratio_sum = t;
        else
            p->power_W = t;
    }
    if (!no_skid && spec->model.n > 8) {
        vdspy_raisef(VDS_ERR_CONFIG, context,
                     "no_skid=False supports at most 8 wheels (the vehicle has %zu)", spec->model.n);
        return -1;
    }
    return 0;
}

static PyObject *active_names(const unsigned *active, size_t n)
{
    PyObject *list = PyList_New((Py_ssize_t)n);
    for (size_t i = 0; list && i < n; ++i) {
        PyObject *names = PyList_New(0);
        for (unsigned bit = 1; names && bit <= VDS_ACTIVE_P_MAX; bit <<= 1) {
            if (!(active[i] & bit))
                continue;
            PyObject *s = PyUnicode_FromString(vds_active_name(bit));
            if (!s || PyList_Append(names, s) < 0) {
                Py_XDECREF(s);
                Py_CLEAR(names);
                break;
            }
            Py_DECREF(s);
        }
        if (!names) {
            Py_DECREF(list);
            return NULL;
        }
        PyList_SET_ITEM(list, (Py_ssize_t)i, names);
    }
    return list;
}

/* As vds optimize --json: [{wheel, constraint}] in wheel order, each wheel's bits in order. */
static PyObject *active_constraints(const vds_vehicle_spec *spec, const unsigned *active, size_t n)
{
    PyObject *list = PyList_New(0);
    for (size_t i = 0; list && i < n; ++i)
        for (unsigned bit = 1; list && bit <= VDS_ACTIVE_P_MAX; bit <<= 1) {
            if (!(active[i] & bit))
                continue;
            PyObject *e = Py_BuildValue("{s:s,s:s}", "wheel", spec->info[i].name, "constraint",
                                        vds_active_name(bit));
            if (!e || PyList_Append(list, e) < 0)
                Py_CLEAR(list);
            Py_XDECREF(e);
        }
    return list;
}

static double target_of(const vds_opt_problem *p)
{
    switch (p->norm) {
    case VDS_NORM_RATIO_SUM: return p->ratio_sum;
    case VDS_NORM_MEAN_SPEED: return p->inv_ratio_sum;
    case VDS_NORM_POWER: return p->power_W;
    case VDS_NORM_NONE: break;
    }
    return NAN;
}

static PyObject *optimum_dict(const vds_vehicle_spec *spec, const vds_opt_problem *p,
                              const vds_opt_result *r, double grade)
{
    PyObject *d = vdspy_state_dict(&r->state, 1);
    const size_t n = r->state.n;
    const double target = target_of(p);
    char held[320];
    vds_fair_held_equal(p->norm, target, VDS_DRIVELINE_OPEN, spec->model.n, spec->model.u_fd, held,
                        sizeof held);
    vds_warnings w;
    vds_warnings_init(&w);
    vds_check_vehicle(spec, grade, &w);
    vds_check_optimum(spec, p, r, &w);
    if (!d || condition_keys(d, spec, grade) < 0 ||
        vdspy_set(d, "normalization", PyUnicode_FromString(vds_normalization_name(p->norm))) < 0 ||
        vdspy_set(d, "normalization_target", vdspy_num_or_none(target)) < 0 ||
        vdspy_set(d, "held_equal", PyUnicode_FromString(held)) < 0 ||
        vdspy_set(d, "no_skid", PyBool_FromLong(p->no_skid)) < 0 ||
        vdspy_set(d, "speed_bounded", PyBool_FromLong(r->speed_bounded)) < 0 ||
        vdspy_set(d, "budget_used", p->norm == VDS_NORM_NONE ? Py_NewRef(Py_None)
                                                             : vdspy_num_or_none(r->budget_used)) < 0 ||
        vdspy_set(d, "log_lambda", vdspy_num_or_none(r->log_lambda)) < 0 ||
        vdspy_set(d, "work", PyLong_FromLong(r->iterations)) < 0 ||
        vdspy_set(d, "active", vdspy_tuple_u(r->active, n)) < 0 ||
        vdspy_set(d, "active_names", active_names(r->active, n)) < 0 ||
        vdspy_set(d, "active_constraints", active_constraints(spec, r->active, n)) < 0 ||
        vdspy_set(d, "warnings", vdspy_warnings_list(&w)) < 0) {
        Py_XDECREF(d);
        return NULL;
    }
    return d;
}

PyObject *vdspy_optimize(PyObject *self, PyObject *args)
{
    (void)self;
    static const char ctx[] = "vds.optimize()";
    PyObject *vo, *target, *u_min, *u_max, *mu, *r0, *F_sum, *grade;
    const char *norm;
    int no_skid;
    if (!PyArg_ParseTuple(args, "OsOOOpOOOO", &vo, &norm, &target, &u_min, &u_max, &no_skid, &mu,
                          &r0, &F_sum, &grade))
        return NULL;
    vdspy_Vehicle *v = vdspy_vehicle_arg(vo, ctx);
    vds_vehicle_spec spec;
    double grade_deg;
    vds_opt_problem p;
    if (!v || vdspy_conditions(&v->spec, ctx, mu, r0, F_sum, grade, &spec, &grade_deg) < 0 ||
        vdspy_problem(&spec, ctx, norm, target, u_min, u_max, no_skid, &p) < 0)
        return NULL;
    if (p.norm == VDS_NORM_POWER && target == Py_None &&
        power_reference(&spec, ctx, "give target=P [W]", &p.power_W) < 0)
        return NULL;
    vds_opt_result res;
    vds_status st;
    Py_BEGIN_ALLOW_THREADS
    st = vds_optimize(&spec.model, &p, NULL, &res);
    Py_END_ALLOW_THREADS
    if (st == VDS_OK)
        return optimum_dict(&spec, &p, &res, grade_deg);
    if (st == VDS_BUDGET_REACHED) /* feasible, not certified: the point is in .result */
        return vdspy_raise(st, ctx, NULL, optimum_dict(&spec, &p, &res, grade_deg));
    return vdspy_raise(st, ctx, NULL, NULL);
}
