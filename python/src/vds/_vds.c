/*
 * vds._vds: the module, vds.Error, the status list, and the calls of the real-time core:
 * evaluate (Eqs. 3-30), the open-differential driveline and the optimizer (Eqs. 23-30).
 */
#include "_vds.h"

#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "vds/driveline.h"

PyObject *vdspy_Error = NULL;

/* --- errors ----------------------------------------------------------------------------- */

static int set_attr(PyObject *o, const char *name, PyObject *v)
{
    if (!v)
        return -1;
    const int rc = PyObject_SetAttrString(o, name, v);
    Py_DECREF(v);
    return rc;
}

PyObject *vdspy_raise(vds_status st, const char *context, const char *msg, PyObject *result)
{
    const char *text = msg ? msg : vds_status_message(st);
    PyObject *exc = PyUnicode_FromFormat("%s%s%s", context ? context : "", context && context[0] ? ": " : "",
                               text);
    PyObject *inst = exc ? PyObject_CallFunctionObjArgs(vdspy_Error, exc, NULL) : NULL;
    Py_XDECREF(exc);
    if (!inst) {
        Py_XDECREF(result);
        return NULL;
    }
    if (set_attr(inst, "status", PyUnicode_FromString(vds_status_word(st))) < 0 ||
        set_attr(inst, "code", PyLong_FromLong((long)st)) < 0 ||
        set_attr(inst, "name", PyUnicode_FromString(vds_status_name(st))) < 0 ||
        set_attr(inst, "result", result ? result : Py_NewRef(Py_None)) < 0) {
        Py_DECREF(inst);
        return NULL;
    }
    PyErr_SetObject(vdspy_Error, inst);
    Py_DECREF(inst);
    return NULL;
}

PyObject *vdspy_raisef(vds_status st, const char *context, const char *fmt, ...)
{
    char buf[VDS_ERRMSG_LEN + 256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    return vdspy_raise(st, context, buf, NULL);
}

/* _vds.error(code, message): a vds.Error for the package's own checks (__init__.py). */
static PyObject *py_error(PyObject *self, PyObject *args)
{
    (void)self;
    int code;
    const char *msg;
    if (!PyArg_ParseTuple(args, "is", &code, &msg))
        return NULL;
    vdspy_raise((vds_status)code, "", msg, NULL);
    PyObject *type, *value, *tb;
    PyErr_Fetch(&type, &value, &tb);
    PyErr_NormalizeException(&type, &value, &tb);
    Py_XDECREF(type);
    Py_XDECREF(tb);
    return value;
}

/* --- small conversions ------------------------------------------------------------------ */

int vdspy_set(PyObject *d, const char *key, PyObject *v)
{
    if (!v)
        return -1;
    const int rc = PyDict_SetItemString(d, key, v);
    Py_DECREF(v);
    return rc;
}

PyObject *vdspy_tuple_d(const double *x, size_t n)
{
    PyObject *t = PyTuple_New((Py_ssize_t)n);
    for (size_t i = 0; t && i < n; ++i) {
        PyObject *v = PyFloat_FromDouble(x[i]);
        if (!v) {
            Py_DECREF(t);
            return NULL;
        }
        PyTuple_SET_ITEM(t, (Py_ssize_t)i, v);
    }
    return t;
}

PyObject *vdspy_tuple_u(const unsigned *x, size_t n)
{
    PyObject *t = PyTuple_New((Py_ssize_t)n);
    for (size_t i = 0; t && i < n; ++i) {
        PyObject *v = PyLong_FromUnsignedLong(x[i]);
        if (!v) {
            Py_DECREF(t);
            return NULL;
        }
        PyTuple_SET_ITEM(t, (Py_ssize_t)i, v);
    }
    return t;
}

PyObject *vdspy_doubles_bytes(const double *x, size_t n)
{
    if (n > (size_t)PY_SSIZE_T_MAX / sizeof(double))
        return PyErr_NoMemory();
    return PyByteArray_FromStringAndSize((const char *)x, (Py_ssize_t)(n * sizeof(double)));
}

vdspy_Vehicle *vdspy_vehicle_arg(PyObject *o, const char *context)
{
    if (!PyObject_TypeCheck(o, &vdspy_VehicleType)) {
        PyErr_Format(PyExc_TypeError,
                     "%s: vehicle must be a vds.Vehicle (vds.preset, vds.load_vehicle), not %s",
                     context, Py_TYPE(o)->tp_name);
        return NULL;
    }
    return (vdspy_Vehicle *)o;
}

static int number_value(PyObject *o, const char *context, const char *what, double *out)
{
    if (PyBool_Check(o) || !PyNumber_Check(o) || PyComplex_Check(o)) {
        PyErr_Format(PyExc_TypeError, "%s: %s must be a real number, not %s", context, what,
                     Py_TYPE(o)->tp_name);
        return -1;
    }
    *out = PyFloat_AsDouble(o);
    return *out == -1.0 && PyErr_Occurred() ? -1 : 0;
}

static int check_range(double v, const char *context, const char *what, double lo, double hi,
                       vds_status st)
{
    if (isfinite(v) && v >= lo && v <= hi)
        return 0;
    vdspy_raisef(st, context, "%s: value %.10g is out of range; allowed: %.10g <= value <= %.10g", what, v,
                 lo, hi);
    return -1;
}

int vdspy_number(PyObject *o, const char *context, const char *what, double lo, double hi,
                 vds_status st, double *out)
{
    if (number_value(o, context, what, out) < 0)
        return -1;
    return check_range(*out, context, what, lo, hi, st);
}

int vdspy_numbers(PyObject *o, const char *context, const char *what, size_t n, int scalar_ok,
                  double lo, double hi, double *out)
{
    char item[96];
    if (scalar_ok && PyNumber_Check(o) && !PySequence_Check(o)) {
        double v;
        if (vdspy_number(o, context, what, lo, hi, VDS_ERR_INVALID, &v) < 0)
            return -1;
        for (size_t i = 0; i < n; ++i)
            out[i] = v;
        return 0;
    }
    if (PyUnicode_Check(o) || PyBytes_Check(o) || PyByteArray_Check(o) || !PySequence_Check(o)) {
        PyErr_Format(PyExc_TypeError, "%s: %s must be a sequence of %zu numbers%s, not %s",
                     context, what, n, scalar_ok ? " or one number" : "", Py_TYPE(o)->tp_name);
        return -1;
    }
    PyObject *seq = PySequence_Fast(o, what);
    if (!seq)
        return -1;
    const Py_ssize_t len = PySequence_Fast_GET_SIZE(seq);
    if ((size_t)len != n) {
        Py_DECREF(seq);
        vdspy_raisef(VDS_ERR_INVALID, context, "%s has %zd values; allowed: %zu (one per driven wheel)",
                     what, len, n);
        return -1;
    }
    for (size_t i = 0; i < n; ++i) {
        snprintf(item, sizeof item, "%s[%zu]", what, i);
        if (vdspy_number(PySequence_Fast_GET_ITEM(seq, (Py_ssize_t)i), context, item, lo, hi,
                         VDS_ERR_INVALID, &out[i]) < 0) {
            Py_DECREF(seq);
            return -1;
        }
    }
    Py_DECREF(seq);
    return 0;
}

int vdspy_norm_arg(const char *name, const char *context, vds_normalization *norm)
{
    if (vds_normalization_parse(name, norm) == 0)
        return 0;
    vdspy_raisef(VDS_ERR_UNKNOWN_NAME, context,
                 "norm: unknown normalization '%.60s'; allowed: ratio-sum, mean-speed, power, none",
                 name);
    return -1;
}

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
    if (vdspy_set(d, "s_da", PyFloat_FromDouble(st->s_da)) < 0 ||
        vdspy_set(d, "V_x_m_s", PyFloat_FromDouble(st->V_x_m_s)) < 0 ||
        vdspy_set(d, "eta_vmp", PyFloat_FromDouble(st->eta_vmp)) < 0 ||
        vdspy_set(d, "eta_vmp_eq30", PyFloat_FromDouble(st->eta_vmp_eq30)) < 0 ||
        vdspy_set(d, "s_dv", PyFloat_FromDouble(st->s_dv)) < 0 ||
        vdspy_set(d, "residual_N", PyFloat_FromDouble(st->residual_N)) < 0 ||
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

/* The result dict of a state, or vds.Error: an error status, or a physical outcome with the
 * defined part of the state as .result. */
static PyObject *state_or_raise(const vds_state *st, vds_status status, const char *context)
{
    if (status == VDS_OK)
        return vdspy_state_dict(st, 1);
    if (status < 0)
        return vdspy_raise(status, context, NULL, NULL);
    PyObject *partial = vdspy_state_dict(st, 0);
    return partial ? vdspy_raise(status, context, NULL, partial) : NULL;
}

/* --- evaluate, open differentials ---------------------------------------------------------- */

static PyObject *py_evaluate(PyObject *self, PyObject *args)
{
    (void)self;
    static const char ctx[] = "vds.evaluate()";
    PyObject *vo, *ratios;
    if (!PyArg_ParseTuple(args, "OO", &vo, &ratios))
        return NULL;
    vdspy_Vehicle *v = vdspy_vehicle_arg(vo, ctx);
    if (!v)
        return NULL;
    const vds_vehicle *m = &v->spec.model;
    double u[VDS_MAX_WHEELS];
    if (vdspy_numbers(ratios, ctx, "ratios", m->n, 0, VDS_U_REL_MIN * m->u_fd,
                      VDS_U_REL_MAX * m->u_fd, u) < 0)
        return NULL;
    vds_state st;
    const vds_status status = vds_evaluate(m, u, NULL, &st);
    return state_or_raise(&st, status, ctx);
}

static PyObject *py_open_differential(PyObject *self, PyObject *args)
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
    return state_or_raise(&st, status, ctx);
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

static PyObject *optimum_dict(const vds_opt_problem *p, const vds_opt_result *r)
{
    PyObject *d = vdspy_state_dict(&r->state, 1);
    const size_t n = r->state.n;
    const double target = target_of(p);
    if (!d || vdspy_set(d, "norm", PyUnicode_FromString(vds_normalization_name(p->norm))) < 0 ||
        vdspy_set(d, "target", isnan(target) ? Py_NewRef(Py_None) : PyFloat_FromDouble(target)) < 0 ||
        vdspy_set(d, "no_skid", PyBool_FromLong(p->no_skid)) < 0 ||
        vdspy_set(d, "speed_bounded", PyBool_FromLong(r->speed_bounded)) < 0 ||
        vdspy_set(d, "budget_used", p->norm == VDS_NORM_NONE ? Py_NewRef(Py_None)
                                                             : PyFloat_FromDouble(r->budget_used)) < 0 ||
        vdspy_set(d, "log_lambda", PyFloat_FromDouble(r->log_lambda)) < 0 ||
        vdspy_set(d, "work", PyLong_FromLong(r->iterations)) < 0 ||
        vdspy_set(d, "active", vdspy_tuple_u(r->active, n)) < 0 ||
        vdspy_set(d, "active_names", active_names(r->active, n)) < 0) {
        Py_XDECREF(d);
        return NULL;
    }
    return d;
}

static PyObject *py_optimize(PyObject *self, PyObject *args)
{
    (void)self;
    static const char ctx[] = "vds.optimize()";
    PyObject *vo, *target, *u_min, *u_max;
    const char *norm;
    int no_skid;
    if (!PyArg_ParseTuple(args, "OsOOOp", &vo, &norm, &target, &u_min, &u_max, &no_skid))
        return NULL;
    vdspy_Vehicle *v = vdspy_vehicle_arg(vo, ctx);
    vds_opt_problem p;
    if (!v || vdspy_problem(&v->spec, ctx, norm, target, u_min, u_max, no_skid, &p) < 0)
        return NULL;
    if (p.norm == VDS_NORM_POWER && !(p.power_W > 0.0))
        return vdspy_raise(VDS_IMMOBILIZED, ctx,
                           "the power normalization's default reference is the open-differential "
                           "driveline, which is immobilized here; give target=P [W]",
                           NULL);
    vds_opt_result res;
    vds_status st;
    Py_BEGIN_ALLOW_THREADS
    st = vds_optimize(&v->spec.model, &p, NULL, &res);
    Py_END_ALLOW_THREADS
    if (st == VDS_OK)
        return optimum_dict(&p, &res);
    if (st == VDS_BUDGET_REACHED) /* feasible, not certified: the point is in .result */
        return vdspy_raise(st, ctx, NULL, optimum_dict(&p, &res));
    return vdspy_raise(st, ctx, NULL, NULL);
}

/* --- the status list and presets ------------------------------------------------------------ */

static PyObject *py_statuses(PyObject *self, PyObject *noargs)
{
    (void)self;
    (void)noargs;
    PyObject *list = PyList_New(0);
#define VDS_PY_STATUS(name, value, word, msg)                                                    \
    if (list) {                                                                                  \
        PyObject *t = Py_BuildValue("(isss)", value, word, #name, msg);                          \
        if (!t || PyList_Append(list, t) < 0)                                                    \
            Py_CLEAR(list);                                                                      \
        Py_XDECREF(t);                                                                           \
    }
    VDS_STATUS_LIST(VDS_PY_STATUS)
#undef VDS_PY_STATUS
    return list;
}

static PyObject *py_preset_names(PyObject *self, PyObject *noargs)
{
    (void)self;
    (void)noargs;
    return Py_BuildValue("(ss)", vds_vehicle_preset_names(), vds_terrain_preset_names());
}

static PyMethodDef methods[] = {
    {"error", py_error, METH_VARARGS, "error(code, message) -> vds.Error"},
    {"statuses", py_statuses, METH_NOARGS, "[(code, word, name, message)]"},
    {"preset_names", py_preset_names, METH_NOARGS, "(vehicle presets, terrain presets)"},
    {"vehicle_preset", vdspy_vehicle_preset, METH_VARARGS, "vehicle_preset(name)"},
    {"vehicle_read", vdspy_vehicle_read, METH_VARARGS, "vehicle_read(path)"},
    {"vehicle_parse", vdspy_vehicle_parse, METH_VARARGS, "vehicle_parse(text, source)"},
    {"terrain_preset", vdspy_terrain_preset, METH_VARARGS, "terrain_preset(name)"},
    {"terrain_read", vdspy_terrain_read, METH_VARARGS, "terrain_read(path, vehicle)"},
    {"terrain_parse", vdspy_terrain_parse, METH_VARARGS, "terrain_parse(text, source, vehicle)"},
    {"terrain_sample", vdspy_terrain_sample, METH_VARARGS,
     "terrain_sample(terrain, vehicle, distance_m, dx_m, seed)"},
    {"evaluate", py_evaluate, METH_VARARGS, "evaluate(vehicle, ratios)"},
    {"open_differential", py_open_differential, METH_VARARGS, "open_differential(vehicle)"},
    {"optimize", py_optimize, METH_VARARGS,
     "optimize(vehicle, norm, target, u_min, u_max, no_skid)"},
    {"sweep", vdspy_sweep, METH_VARARGS, "sweep(vehicle, case, points, tol_p)"},
    {"simulate", vdspy_simulate, METH_VARARGS,
     "simulate(vehicle, terrain, distance_m, dx_m, seed, drivelines, norm, target, no_skid, "
     "series)"},
    {"monte_carlo", vdspy_monte_carlo, METH_VARARGS,
     "monte_carlo(vehicle, terrain, runs, threads, distance_m, dx_m, seed, drivelines, norm, "
     "target, no_skid)"},
    {"drive", vdspy_drive, METH_VARARGS,
     "drive(vehicle, terrain, course, mode, speed_m_s, power_W, distance_m, dt_s, drivelines, "
     "seed, steady, reference_dynamics, tcs_response_s, series, series_every_s, runs, threads)"},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "vds._vds",
    "The C library vds (libvds, libvds-core) for Python; use the package vds.", -1, methods,
    NULL, NULL, NULL, NULL,
};

static int add_type(PyObject *m, PyTypeObject *t, const char *name)
{
    if (PyType_Ready(t) < 0)
        return -1;
    Py_INCREF(t);
    if (PyModule_AddObject(m, name, (PyObject *)t) < 0) {
        Py_DECREF(t);
        return -1;
    }
    return 0;
}

PyMODINIT_FUNC PyInit__vds(void)
{
    gsl_set_error_handler_off(); /* sweep.h: GSL's default handler aborts */
    PyObject *m = PyModule_Create(&module);
    if (!m)
        return NULL;
    vdspy_Error = PyErr_NewExceptionWithDoc(
        "vds.Error",
        "An error or physical outcome of the vds library.\n\n"
        "Attributes: status (the library's word, e.g. 'invalid_input', 'immobilized'), code\n"
        "(the vds_status number: negative for errors, positive for physical outcomes), name\n"
        "('VDS_ERR_INPUT', ...), result (the defined part of the result for a physical\n"
        "outcome, else None). str(e) is the library's message.",
        NULL, NULL);
    if (!vdspy_Error || PyModule_AddObject(m, "Error", Py_NewRef(vdspy_Error)) < 0 ||
        add_type(m, &vdspy_VehicleType, "Vehicle") < 0 ||
        add_type(m, &vdspy_TerrainType, "Terrain") < 0 ||
        add_type(m, &vdspy_ControllerType, "Controller") < 0 ||
        PyModule_AddIntConstant(m, "MAX_WHEELS", VDS_MAX_WHEELS) < 0) {
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
