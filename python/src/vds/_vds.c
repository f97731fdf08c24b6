/*
 * vds._vds: the module, vds.Error, the conversions every call shares (numbers, whole numbers,
 * normalization names, warnings), the status list and the presets' names.
 */
#include "_vds.h"

#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "vds/warnings.h"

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

int vdspy_double(PyObject *o, const char *context, const char *what, vds_status st, double lo,
                 double hi, double *out)
{
    if (PyBool_Check(o) || !PyNumber_Check(o) || PyComplex_Check(o)) {
        PyErr_Format(PyExc_TypeError, "%s: %s must be a real number, not %s", context, what,
                     Py_TYPE(o)->tp_name);
        return -1;
    }
    *out = PyFloat_AsDouble(o);
    if (!(*out == -1.0 && PyErr_Occurred()))
        return 0;
    if (!PyErr_ExceptionMatches(PyExc_OverflowError))
        return -1;
    PyErr_Clear(); /* an int such as 10**400: no double holds it */
    if (isnan(lo))
        vdspy_raisef(st, context, "%s: the value is beyond the range of a double (|value| > "
                     "1.8e308)", what);
    else
        vdspy_raisef(st, context, "%s: the value is beyond the range of a double (|value| > "
                     "1.8e308); allowed: %.10g <= value <= %.10g", what, lo, hi);
    return -1;
}

int vdspy_whole(PyObject *o, const char *context, const char *what, long long lo, long long hi,
                vds_status st, long long *out)
{
    PyObject *i = PyBool_Check(o) ? NULL : PyNumber_Index(o);
    if (!i) {
        PyErr_Clear();
        PyErr_Format(PyExc_TypeError, "%s: %s must be a whole number (int), not %s", context,
                     what, Py_TYPE(o)->tp_name);
        return -1;
    }
    int overflow = 0;
    const long long v = PyLong_AsLongLongAndOverflow(i, &overflow);
    Py_DECREF(i);
    if (v == -1 && PyErr_Occurred())
        return -1;
    if (overflow || v < lo || v > hi) {
        if (overflow)
            vdspy_raisef(st, context, "%s: the value is out of range; allowed: %lld <= value <= "
                         "%lld", what, lo, hi);
        else
            vdspy_raisef(st, context, "%s: value %lld is out of range; allowed: %lld <= value <= "
                         "%lld", what, v, lo, hi);
        return -1;
    }
    *out = v;
    return 0;
}

int vdspy_seed(PyObject *o, const char *context, unsigned long *seed)
{
    long long v;
    if (vdspy_whole(o, context, "seed", 0, 4294967295LL, VDS_ERR_CONFIG, &v) < 0)
        return -1;
    *seed = (unsigned long)v;
    return 0;
}

static int check_range(double v, const char *context, const char *what, double lo, double hi,
                       vds_status st)
{
    if (fpclassify(v) == FP_SUBNORMAL) { /* as the vds program: never a subnormal */
        vdspy_raisef(st, context, "%s: value %.3g underflows (its magnitude is below the smallest "
                     "normal double, 2.2e-308); allowed: %.10g <= value <= %.10g", what, v, lo, hi);
        return -1;
    }
    if (isfinite(v) && v >= lo && v <= hi)
        return 0;
    vdspy_raisef(st, context, "%s: value %.10g is out of range; allowed: %.10g <= value <= %.10g", what, v,
                 lo, hi);
    return -1;
}

int vdspy_number(PyObject *o, const char *context, const char *what, double lo, double hi,
                 vds_status st, double *out)
{
    if (vdspy_double(o, context, what, st, lo, hi, out) < 0)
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

PyObject *vdspy_num_or_none(double x)
{
    return isfinite(x) ? PyFloat_FromDouble(x) : Py_NewRef(Py_None);
}

PyObject *vdspy_warnings_list(const vds_warnings *w)
{
    PyObject *list = PyList_New(0);
    for (size_t k = 0; list && k <= w->n; ++k) {
        char more[96];
        PyObject *e = NULL;
        if (k < w->n)
            e = Py_BuildValue("{s:s,s:s}", "code", w->w[k].code, "message", w->w[k].message);
        else if (w->dropped) { /* as the vds program writes it */
            snprintf(more, sizeof more, "%zu more warnings were not kept", w->dropped);
            e = Py_BuildValue("{s:s,s:s}", "code", "more_warnings", "message", more);
        } else
            break;
        if (!e || PyList_Append(list, e) < 0)
            Py_CLEAR(list);
        Py_XDECREF(e);
    }
    return list;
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
    {"evaluate", vdspy_evaluate, METH_VARARGS,
     "evaluate(vehicle, ratios, driveline, mu_px, r0_m, F_sum_N, grade_deg)"},
    {"open_differential", vdspy_open_differential, METH_VARARGS, "open_differential(vehicle)"},
    {"optimize", vdspy_optimize, METH_VARARGS,
     "optimize(vehicle, norm, target, u_min, u_max, no_skid, mu_px, r0_m, F_sum_N, grade_deg)"},
    {"sensors_default", vdspy_sensors_default, METH_NOARGS, "the sensors of a vehicle without a "
     "sensors section"},
    {"sweep", vdspy_sweep, METH_VARARGS, "sweep(vehicle, case, points, tol_p, axles)"},
    {"simulate", vdspy_simulate, METH_VARARGS,
     "simulate(vehicle, terrain, distance_m, dx_m, seed, drivelines, norm, target, no_skid, "
     "series)"},
    {"monte_carlo", vdspy_monte_carlo, METH_VARARGS,
     "monte_carlo(vehicle, terrain, runs, threads, distance_m, dx_m, seed, drivelines, norm, "
     "target, no_skid)"},
    {"drive", vdspy_drive, METH_VARARGS,
     "drive(vehicle, terrain, course, mode, speed_m_s, power_W, distance_m, dt_s, drivelines, "
     "seed, steady, reference_dynamics, tcs_response_s, series, series_every_s, runs, threads, "
     "latency_s)"},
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
