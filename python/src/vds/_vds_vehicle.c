/*
 * vds._vds: the Vehicle and Terrain types. Each holds a spec the library accepted (a built-in
 * preset, or a file or text read by the library's strict JSON readers); Python never builds a
 * spec field by field, so every check of the readers (docs/vehicle-file.md,
 * docs/terrain-file.md) applies to every vehicle and terrain the package uses.
 */
#include "_vds.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "vds/terrain_file.h"
#include "vds/vehicle_file.h"

/* --- Vehicle -------------------------------------------------------------------------------- */

static PyObject *vehicle_new(const vds_vehicle_spec *spec)
{
    vdspy_Vehicle *v = PyObject_New(vdspy_Vehicle, &vdspy_VehicleType);
    if (v)
        v->spec = *spec;
    return (PyObject *)v;
}

static PyObject *wheel_texts(const vds_vehicle_spec *s, int which)
{
    const size_t n = s->model.n;
    PyObject *list = PyList_New((Py_ssize_t)n);
    for (size_t i = 0; list && i < n; ++i) {
        const char *t = which == 0   ? s->info[i].name
                        : which == 1 ? vds_side_name(s->info[i].side)
                                     : vds_traction_law_name(s->model.wheel[i].traction.law);
        PyObject *o = PyUnicode_FromString(t ? t : "");
        if (!o) {
            Py_DECREF(list);
            return NULL;
        }
        PyList_SET_ITEM(list, (Py_ssize_t)i, o);
    }
    return list;
}

/* One per-wheel number: field k of wheel i. */
static double wheel_value(const vds_vehicle_spec *s, size_t i, int k)
{
    const vds_wheel *w = &s->model.wheel[i];
    switch (k) {
    case 0: return w->r0_m;
    case 1: return w->K_x_N;
    case 2: return w->traction.mu_px;
    case 3: return w->traction.R_z_N;
    case 4: return w->traction.k;
    case 5: return s->info[i].T_max_N_m;
    case 6: return s->info[i].omega_max_rad_s;
    case 7: return s->info[i].P_max_W;
    default: return (double)s->info[i].axle;
    }
}

static PyObject *wheels_dict(const vds_vehicle_spec *s)
{
    static const char *const keys[] = {"r0_m",    "K_x_N",     "mu_px",           "R_z_N", "k",
                                       "T_max_N_m", "omega_max_rad_s", "P_max_W", "axle"};
    PyObject *d = PyDict_New();
    if (!d || vdspy_set(d, "name", wheel_texts(s, 0)) < 0 ||
        vdspy_set(d, "side", wheel_texts(s, 1)) < 0 ||
        vdspy_set(d, "traction_law", wheel_texts(s, 2)) < 0)
        goto fail;
    for (int k = 0; k < 9; ++k) {
        double x[VDS_MAX_WHEELS];
        unsigned a[VDS_MAX_WHEELS];
        for (size_t i = 0; i < s->model.n; ++i) {
            x[i] = wheel_value(s, i, k);
            a[i] = (unsigned)s->info[i].axle;
        }
        if (vdspy_set(d, keys[k], k == 8 ? vdspy_tuple_u(a, s->model.n)
                                         : vdspy_tuple_d(x, s->model.n)) < 0)
            goto fail;
    }
    return d;
fail:
    Py_XDECREF(d);
    return NULL;
}

/* The sensors section (docs/vehicle-file.md), key for key. */
static PyObject *sensors_dict(const vds_sensors *z)
{
    return Py_BuildValue("{s:d,s:d,s:d,s:d,s:d,s:d,s:d,s:d,s:d,s:d}", "encoder_counts_per_rev",
                         z->encoder_counts_per_rev, "encoder_rate_hz", z->encoder_rate_hz,
                         "torque_noise_rel", z->torque_noise_rel, "torque_bias_rel",
                         z->torque_bias_rel, "imu_accel_noise_m_s2", z->imu_accel_noise_m_s2,
                         "imu_accel_bias_m_s2", z->imu_accel_bias_m_s2, "imu_yaw_noise_rad_s",
                         z->imu_yaw_noise_rad_s, "ground_rate_hz", z->ground_rate_hz,
                         "ground_noise_m_s", z->ground_noise_m_s, "ground_latency_s",
                         z->ground_latency_s);
}

PyObject *vdspy_sensors_default(PyObject *self, PyObject *noargs)
{
    (void)self;
    (void)noargs;
    const vds_sensors z = vds_sensors_default();
    return sensors_dict(&z);
}

static PyObject *vehicle_spec_dict(vdspy_Vehicle *self, PyObject *noargs)
{
    (void)noargs;
    const vds_vehicle_spec *s = &self->spec;
    const vds_resistance *r = &s->resistance;
    const vds_geometry *g = &s->geometry;
    const vds_dynamics *y = &s->dynamics;
    const size_t n_axles = g->n_axles > 0 ? (size_t)g->n_axles : 0;
    PyObject *res = Py_BuildValue("{s:d,s:d,s:d,s:d,s:d}", "rolling_resistance_coefficient",
                                  r->rolling_resistance_coefficient, "drawbar_pull_N",
                                  r->drawbar_pull_N, "acceleration_m_s2", r->acceleration_m_s2,
                                  "air_drag_N", r->air_drag_N, "grade_deg", r->grade_deg);
    PyObject *geo = Py_BuildValue("{s:d,s:d,s:d,s:i,s:O,s:N}", "tread_m", g->tread_m,
                                  "wheelbase_m", g->wheelbase_m, "cornering_stiffness_N_rad",
                                  g->cornering_stiffness_N_rad, "n_axles", g->n_axles,
                                  "axle_x_given", g->axle_x_given ? Py_True : Py_False,
                                  "axle_x_m", vdspy_tuple_d(g->axle_x_m, n_axles));
    PyObject *dyn = Py_BuildValue(
        "{s:d,s:d,s:d,s:d,s:d,s:d,s:d}", "h_cg_m", y->h_cg_m, "yaw_inertia_kg_m2",
        y->yaw_inertia_kg_m2, "wheel_inertia_kg_m2", y->wheel_inertia_kg_m2, "sigma_x_m",
        y->sigma_x_m, "sigma_y_m", y->sigma_y_m, "motor_time_constant_s",
        y->motor_time_constant_s, "torque_bias_ratio", y->torque_bias_ratio);
    PyObject *sensors = sensors_dict(&s->sensors);
    PyObject *wheels = wheels_dict(s);
    if (!res || !geo || !dyn || !sensors || !wheels) {
        Py_XDECREF(res);
        Py_XDECREF(geo);
        Py_XDECREF(dyn);
        Py_XDECREF(sensors);
        Py_XDECREF(wheels);
        return NULL;
    }
    return Py_BuildValue("{s:s,s:n,s:d,s:d,s:d,s:d,s:d,s:O,s:d,s:O,s:N,s:N,s:N,s:N,s:N}", "name",
                         s->name, "n_wheels", (Py_ssize_t)s->model.n, "mass_kg", s->mass_kg,
                         "g_m_s2", s->g_m_s2, "u_fd", s->model.u_fd, "omega0_rad_s",
                         s->model.omega0_rad_s, "F_sum_N", s->model.F_sum_N,
                         "speed_from_V_a_star", s->speed_from_V_a_star ? Py_True : Py_False,
                         "V_a_star_m_s", s->V_a_star_m_s, "resistance_from_parts",
                         s->resistance_from_parts ? Py_True : Py_False, "resistance", res,
                         "geometry", geo, "dynamics", dyn, "sensors", sensors, "wheels", wheels);
}

static PyObject *vehicle_name(vdspy_Vehicle *self, void *closure)
{
    (void)closure;
    return PyUnicode_FromString(self->spec.name);
}

static PyObject *vehicle_n_wheels(vdspy_Vehicle *self, void *closure)
{
    (void)closure;
    return PyLong_FromSize_t(self->spec.model.n);
}

static PyObject *vehicle_wheel_names(vdspy_Vehicle *self, void *closure)
{
    (void)closure;
    return wheel_texts(&self->spec, 0);
}

static PyObject *vehicle_repr(vdspy_Vehicle *self)
{
    return PyUnicode_FromFormat("<vds.Vehicle '%s': %zu driven wheels>", self->spec.name,
                                self->spec.model.n);
}

static PyMethodDef vehicle_methods[] = {
    {"_spec", (PyCFunction)vehicle_spec_dict, METH_NOARGS, "every field of the vehicle spec"},
    {NULL, NULL, 0, NULL},
};

static PyGetSetDef vehicle_getset[] = {
    {"name", (getter)vehicle_name, NULL, "the vehicle's name", NULL},
    {"n_wheels", (getter)vehicle_n_wheels, NULL, "number of driven wheels", NULL},
    {"wheel_names", (getter)vehicle_wheel_names, NULL, "the wheels' names, in order", NULL},
    {NULL, NULL, NULL, NULL, NULL},
};

PyTypeObject vdspy_VehicleType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "vds.Vehicle",
    .tp_basicsize = sizeof(vdspy_Vehicle),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "A vehicle the library accepted (vds.preset, vds.load_vehicle, vds.vehicle_from_dict).",
    .tp_repr = (reprfunc)vehicle_repr,
    .tp_methods = vehicle_methods,
    .tp_getset = vehicle_getset,
};

/* The result of a reader: a new Vehicle, or vds.Error with the reader's message. */
static PyObject *vehicle_or_raise(vds_status st, const vds_vehicle_spec *spec, const char *err,
                                  const char *context)
{
    if (st == VDS_OK && vds_vehicle_spec_check(spec) == VDS_OK)
        return vehicle_new(spec);
    return vdspy_raise(st == VDS_OK ? VDS_ERR_INVALID : st, context, err[0] ? err : NULL, NULL);
}

PyObject *vdspy_vehicle_preset(PyObject *self, PyObject *args)
{
    (void)self;
    const char *name;
    if (!PyArg_ParseTuple(args, "s", &name))
        return NULL;
    vds_vehicle_spec spec;
    if (vds_vehicle_preset(name, &spec) != VDS_OK)
        return vdspy_raisef(VDS_ERR_UNKNOWN_NAME, "vds.preset()",
                            "unknown vehicle preset '%.80s'; allowed: %s", name,
                            vds_vehicle_preset_names());
    char err[1] = "";
    return vehicle_or_raise(VDS_OK, &spec, err, "vds.preset()");
}

PyObject *vdspy_vehicle_read(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *path;
    if (!PyArg_ParseTuple(args, "O&", PyUnicode_FSConverter, &path))
        return NULL;
    vds_vehicle_spec spec;
    char err[VDS_ERRMSG_LEN] = "";
    vds_status st;
    Py_BEGIN_ALLOW_THREADS
    st = vds_vehicle_read_file(PyBytes_AS_STRING(path), &spec, err);
    Py_END_ALLOW_THREADS
    Py_DECREF(path);
    return vehicle_or_raise(st, &spec, err, "vds.load_vehicle()");
}

PyObject *vdspy_vehicle_parse(PyObject *self, PyObject *args)
{
    (void)self;
    const char *text, *source;
    Py_ssize_t len;
    if (!PyArg_ParseTuple(args, "s#s", &text, &len, &source))
        return NULL;
    vds_vehicle_spec spec;
    char err[VDS_ERRMSG_LEN] = "";
    const vds_status st = vds_vehicle_parse_buffer(text, (size_t)len, source, &spec, err);
    return vehicle_or_raise(st, &spec, err, ""); /* err starts with the source */
}

/* --- Terrain -------------------------------------------------------------------------------- */

static void join_wheel_names(const vds_vehicle_spec *v, char *out, size_t size)
{
    out[0] = '\0';
    for (size_t i = 0; i < v->model.n; ++i) {
        if (i)
            strncat(out, ",", size - strlen(out) - 1);
        strncat(out, v->info[i].name, size - strlen(out) - 1);
    }
}

static PyObject *terrain_new(const vds_terrain_spec *spec, const vds_vehicle_spec *veh)
{
    vdspy_Terrain *t = PyObject_New(vdspy_Terrain, &vdspy_TerrainType);
    if (!t)
        return NULL;
    t->spec = *spec;
    t->wheels[0] = '\0';
    if (veh)
        join_wheel_names(veh, t->wheels, sizeof t->wheels);
    return (PyObject *)t;
}

vdspy_Terrain *vdspy_terrain_arg(PyObject *o, const vdspy_Vehicle *v, const char *context)
{
    if (!PyObject_TypeCheck(o, &vdspy_TerrainType)) {
        PyErr_Format(PyExc_TypeError,
                     "%s: terrain must be a vds.Terrain (vds.terrain_preset, vds.load_terrain), "
                     "not %s",
                     context, Py_TYPE(o)->tp_name);
        return NULL;
    }
    vdspy_Terrain *t = (vdspy_Terrain *)o;
    char names[sizeof t->wheels];
    join_wheel_names(&v->spec, names, sizeof names);
    if (t->wheels[0] && strcmp(t->wheels, names) != 0) {
        vdspy_raisef(VDS_ERR_INVALID, context,
                     "the terrain '%s' was read for a vehicle with the wheels %s; this vehicle has "
                     "%s: read it again with vds.load_terrain(path, vehicle)",
                     t->spec.name, t->wheels, names);
        return NULL;
    }
    return t;
}

static PyObject *process_dict(const vds_process *p)
{
    PyObject *patches = PyList_New((Py_ssize_t)p->n_patches);
    for (size_t i = 0; patches && i < p->n_patches; ++i) {
        const vds_patch *q = &p->patch[i];
        PyObject *e = Py_BuildValue("{s:d,s:d,s:d,s:k}", "from_m", q->from_m, "to_m", q->to_m,
                                    "value", q->value, "wheel_mask", (unsigned long)q->wheel_mask);
        if (!e) {
            Py_CLEAR(patches);
            break;
        }
        PyList_SET_ITEM(patches, (Py_ssize_t)i, e);
    }
    if (!patches)
        return NULL;
    return Py_BuildValue("{s:s,s:d,s:d,s:d,s:d,s:d,s:N}", "kind",
                         p->kind == VDS_PROCESS_CONSTANT ? "constant" : "gauss-markov", "mean",
                         p->mean, "std", p->std, "correlation_length_m", p->correlation_length_m,
                         "min", p->min, "max", p->max, "patches", patches);
}

static PyObject *terrain_spec_dict(vdspy_Terrain *self, PyObject *noargs)
{
    (void)noargs;
    const vds_terrain_spec *s = &self->spec;
    return Py_BuildValue("{s:s,s:N,s:N,s:N,s:O}", "name", s->name, "mu_px", process_dict(&s->mu_px),
                         "radius", process_dict(&s->radius), "k",
                         s->has_k ? process_dict(&s->k) : Py_NewRef(Py_None),
                         "rear_in_front_track", s->rear_in_front_track ? Py_True : Py_False);
}

static PyObject *terrain_name(vdspy_Terrain *self, void *closure)
{
    (void)closure;
    return PyUnicode_FromString(self->spec.name);
}

static PyObject *terrain_repr(vdspy_Terrain *self)
{
    if (self->wheels[0])
        return PyUnicode_FromFormat("<vds.Terrain '%s' for the wheels %s>", self->spec.name,
                                    self->wheels);
    return PyUnicode_FromFormat("<vds.Terrain '%s'>", self->spec.name);
}

static PyMethodDef terrain_methods[] = {
    {"_spec", (PyCFunction)terrain_spec_dict, METH_NOARGS, "the terrain's processes"},
    {NULL, NULL, 0, NULL},
};

static PyGetSetDef terrain_getset[] = {
    {"name", (getter)terrain_name, NULL, "the terrain's name", NULL},
    {NULL, NULL, NULL, NULL, NULL},
};

PyTypeObject vdspy_TerrainType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "vds.Terrain",
    .tp_basicsize = sizeof(vdspy_Terrain),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "A terrain the library accepted (vds.terrain_preset, vds.load_terrain).",
    .tp_repr = (reprfunc)terrain_repr,
    .tp_methods = terrain_methods,
    .tp_getset = terrain_getset,
};

PyObject *vdspy_terrain_preset(PyObject *self, PyObject *args)
{
    (void)self;
    const char *name;
    if (!PyArg_ParseTuple(args, "s", &name))
        return NULL;
    vds_terrain_spec spec;
    if (vds_terrain_preset(name, &spec) != 0)
        return vdspy_raisef(VDS_ERR_UNKNOWN_NAME, "vds.terrain_preset()",
                            "unknown terrain preset '%.80s'; allowed: %s", name,
                            vds_terrain_preset_names());
    return terrain_new(&spec, NULL);
}

PyObject *vdspy_terrain_read(PyObject *self, PyObject *args)
{
    (void)self;
    static const char ctx[] = "vds.load_terrain()";
    PyObject *path, *vo;
    if (!PyArg_ParseTuple(args, "O&O", PyUnicode_FSConverter, &path, &vo))
        return NULL;
    vdspy_Vehicle *v = vdspy_vehicle_arg(vo, ctx);
    if (!v) {
        Py_DECREF(path);
        return NULL;
    }
    vds_terrain_spec spec;
    char err[VDS_ERRMSG_LEN] = "";
    vds_status st;
    Py_BEGIN_ALLOW_THREADS
    st = vds_terrain_read_file(PyBytes_AS_STRING(path), &v->spec, &spec, err);
    Py_END_ALLOW_THREADS
    Py_DECREF(path);
    if (st != VDS_OK)
        return vdspy_raise(st, ctx, err[0] ? err : NULL, NULL);
    return terrain_new(&spec, &v->spec);
}

PyObject *vdspy_terrain_parse(PyObject *self, PyObject *args)
{
    (void)self;
    static const char ctx[] = ""; /* the reader's message starts with the source */
    const char *text, *source;
    Py_ssize_t len;
    PyObject *vo;
    if (!PyArg_ParseTuple(args, "s#sO", &text, &len, &source, &vo))
        return NULL;
    vdspy_Vehicle *v = vdspy_vehicle_arg(vo, ctx);
    if (!v)
        return NULL;
    vds_terrain_spec spec;
    char err[VDS_ERRMSG_LEN] = "";
    const vds_status st = vds_terrain_parse_buffer(text, (size_t)len, source, &v->spec, &spec, err);
    if (st != VDS_OK)
        return vdspy_raise(st, ctx, err[0] ? err : NULL, NULL);
    return terrain_new(&spec, &v->spec);
}
