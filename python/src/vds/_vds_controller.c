/*
 * vds._vds.Controller: the VDS as a vehicle computer runs it (controller.h), one object per
 * controller, one step() per control step. The C struct lives inside the Python object; the
 * inputs are handed to vds_controller_update unchanged, so its boundary checks decide: an input
 * out of range (NaN included) is rejected and the last valid commands are held, as on the
 * vehicle. Only what cannot be an input at all (a wrong count, a non-number, a number no double
 * holds) raises.
 */
#include "_vds.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

typedef struct {
    PyObject_HEAD
    vds_controller ctl;
    int ready; /* 1 after a successful __init__ */
} vdspy_Controller;

static int controller_init(vdspy_Controller *self, PyObject *args, PyObject *kwds)
{
    static const char ctx[] = "vds.Controller()";
    PyObject *vo, *target, *u_min, *u_max;
    const char *norm;
    int no_skid;
    self->ready = 0;
    if (kwds && PyDict_Size(kwds) > 0) {
        PyErr_SetString(PyExc_TypeError, "vds._vds.Controller takes positional arguments only");
        return -1;
    }
    if (!PyArg_ParseTuple(args, "OsOOOp", &vo, &norm, &target, &u_min, &u_max, &no_skid))
        return -1;
    vdspy_Vehicle *v = vdspy_vehicle_arg(vo, ctx);
    vds_opt_problem p;
    if (!v || vdspy_problem(&v->spec, ctx, norm, target, u_min, u_max, no_skid, &p) < 0)
        return -1;
    if (p.norm == VDS_NORM_POWER && target == Py_None)
        p.power_W = 0.0; /* a budget per step: the input's power_W, else the open differentials' */
    const vds_status st = vds_controller_init(&self->ctl, &v->spec.model, &p);
    if (st != VDS_OK) {
        vdspy_raise(st, ctx, NULL, NULL);
        return -1;
    }
    self->ready = 1;
    return 0;
}

/* n numbers, any value (the controller checks them), or None for the nominal ones. */
static int raw_numbers(PyObject *o, const char *what, size_t n, double *out)
{
    if (o == Py_None)
        return 0;
    if (PyUnicode_Check(o) || PyBytes_Check(o) || !PySequence_Check(o)) {
        PyErr_Format(PyExc_TypeError, "vds.Controller.step(): %s must be a sequence of %zu numbers, "
                     "not %s", what, n, Py_TYPE(o)->tp_name);
        return -1;
    }
    PyObject *seq = PySequence_Fast(o, what);
    if (!seq)
        return -1;
    const Py_ssize_t len = PySequence_Fast_GET_SIZE(seq);
    if ((size_t)len != n) {
        Py_DECREF(seq);
        vdspy_raisef(VDS_ERR_INVALID, "vds.Controller.step()",
                     "%s has %zd values; allowed: %zu (one per driven wheel)", what, len, n);
        return -1;
    }
    for (size_t i = 0; i < n; ++i) {
        char item[64];
        snprintf(item, sizeof item, "%s[%zu]", what, i);
        if (vdspy_double(PySequence_Fast_GET_ITEM(seq, (Py_ssize_t)i), "vds.Controller.step()",
                         item, VDS_ERR_INVALID, NAN, NAN, &out[i]) < 0) {
            Py_DECREF(seq);
            return -1;
        }
    }
    Py_DECREF(seq);
    return 0;
}

static int raw_number(PyObject *o, const char *what, double *out)
{
    if (o == Py_None)
        return 0;
    /* a number no double holds (10**400) cannot be an input at all: vds.Error */
    return vdspy_double(o, "vds.Controller.step()", what, VDS_ERR_INVALID, NAN, NAN, out);
}

static PyObject *output_dict(const vds_controller_output *o, size_t n)
{
    PyObject *state = o->state.n ? vdspy_state_dict(&o->state, 1) : Py_NewRef(Py_None);
    if (!state)
        return NULL;
    return Py_BuildValue("{s:s,s:s,s:O,s:I,s:N,s:N,s:N,s:d,s:d,s:d,s:N}", "status",
                         vds_status_word(o->status), "message", vds_status_message(o->status),
                         "held", o->held ? Py_True : Py_False, "rejected", o->rejected, "u",
                         vdspy_tuple_d(o->u, n), "omega_rad_s", vdspy_tuple_d(o->omega_rad_s, n),
                         "torque_N_m", vdspy_tuple_d(o->torque_N_m, n), "eta_vmp", o->eta_vmp,
                         "V_x_m_s", o->V_x_m_s, "power_ref_W", o->power_ref_W, "state", state);
}

static PyObject *controller_step(vdspy_Controller *self, PyObject *args)
{
    PyObject *mu, *r0, *Rz, *k, *F_sum, *omega0, *power;
    if (!PyArg_ParseTuple(args, "OOOOOOO", &mu, &r0, &Rz, &k, &F_sum, &omega0, &power))
        return NULL;
    if (!self->ready)
        return vdspy_raise(VDS_ERR_INVALID, "vds.Controller.step()",
                           "the controller is not initialized (vds.Controller(vehicle, ...) sets "
                           "it up)",
                           NULL);
    const size_t n = self->ctl.nominal.n;
    vds_controller_input in;
    vds_controller_input_nominal(&self->ctl.nominal, &in);
    if (raw_numbers(mu, "mu_px", n, in.mu_px) < 0 || raw_numbers(r0, "r0_m", n, in.r0_m) < 0 ||
        raw_numbers(Rz, "R_z_N", n, in.R_z_N) < 0 || raw_numbers(k, "k", n, in.k) < 0 ||
        raw_number(F_sum, "F_sum_N", &in.F_sum_N) < 0 ||
        raw_number(omega0, "omega0_rad_s", &in.omega0_rad_s) < 0 ||
        raw_number(power, "power_W", &in.power_W) < 0)
        return NULL;
    vds_controller_output out;
    vds_controller_update(&self->ctl, &in, &out);
    return output_dict(&out, n);
}

static PyObject *controller_n_wheels(vdspy_Controller *self, void *closure)
{
    (void)closure;
    return PyLong_FromSize_t(self->ready ? self->ctl.nominal.n : 0);
}

static PyObject *controller_norm(vdspy_Controller *self, void *closure)
{
    (void)closure;
    if (!self->ready)
        Py_RETURN_NONE;
    return PyUnicode_FromString(vds_normalization_name(self->ctl.problem.norm));
}

static PyMethodDef controller_methods[] = {
    {"step", (PyCFunction)controller_step, METH_VARARGS,
     "step(mu_px, r0_m, R_z_N, k, F_sum_N, omega0_rad_s, power_W): one control step"},
    {NULL, NULL, 0, NULL},
};

static PyGetSetDef controller_getset[] = {
    {"n_wheels", (getter)controller_n_wheels, NULL, "number of driven wheels", NULL},
    {"norm", (getter)controller_norm, NULL, "the normalization", NULL},
    {NULL, NULL, NULL, NULL, NULL},
};

PyTypeObject vdspy_ControllerType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "vds._vds.Controller",
    .tp_basicsize = sizeof(vdspy_Controller),
    .tp_flags = Py_TPFLAGS_DEFAULT | Py_TPFLAGS_BASETYPE,
    .tp_doc = "The controller of controller.h (use vds.Controller).",
    .tp_new = PyType_GenericNew,
    .tp_init = (initproc)controller_init,
    .tp_methods = controller_methods,
    .tp_getset = controller_getset,
};
