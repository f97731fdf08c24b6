/*
 * The private C extension vds._vds: a thin layer over libvds and libvds-core (CPython C API).
 * It returns plain Python objects (dicts, tuples of numbers, bytearrays of doubles); the
 * package vds (__init__.py) turns them into NumPy arrays and is the documented interface
 * (docs/python.md).
 *
 * Files: _vds.c (module, errors, conversions, statuses), _vds_model.c (the conditions of an
 * instant, evaluate with ratios or a driveline, open differentials, optimize), _vds_vehicle.c
 * (the Vehicle and Terrain types), _vds_study.c (sweeps, simulation, Monte
 * Carlo, terrain samples), _vds_drive.c (the time-domain vehicle, `vds drive`), _vds_controller.c
 * (the Controller type).
 */
#ifndef VDS_PY_VDS_H
#define VDS_PY_VDS_H

#define PY_SSIZE_T_CLEAN
#include <Python.h>

#include <stddef.h>

#include "vds/controller.h"
#include "vds/model.h"
#include "vds/optimize.h"
#include "vds/status.h"
#include "vds/terrain.h"
#include "vds/vehicle.h"
#include "vds/warnings.h"

/* vds.Error: .status (the library's word), .code (vds_status), .name, .result (or None). */
extern PyObject *vdspy_Error;

typedef struct {
    PyObject_HEAD
    vds_vehicle_spec spec; /* checked: a preset or a file the library's reader accepted */
} vdspy_Vehicle;

typedef struct {
    PyObject_HEAD
    vds_terrain_spec spec;
    /* the wheel names of the vehicle its patches were read against, comma-separated; "" for a
     * preset (it names no wheel, so it fits any vehicle) */
    char wheels[VDS_MAX_WHEELS * 32 + 1];
} vdspy_Terrain;

extern PyTypeObject vdspy_VehicleType;
extern PyTypeObject vdspy_TerrainType;
extern PyTypeObject vdspy_ControllerType;

/* Raises vds.Error for status st with the message "<context>: <text>", where text is the
 * library's message of st when msg is NULL. result (stolen; may be NULL) becomes .result.
 * Returns NULL. */
PyObject *vdspy_raise(vds_status st, const char *context, const char *msg, PyObject *result);
/* As vdspy_raise with a printf-style message. */
PyObject *vdspy_raisef(vds_status st, const char *context, const char *fmt, ...);

/* d[key] = v, stealing v; -1 (with v released) on failure, also when v is NULL. */
int vdspy_set(PyObject *d, const char *key, PyObject *v);
/* Tuples of n numbers. */
PyObject *vdspy_tuple_d(const double *x, size_t n);
PyObject *vdspy_tuple_u(const unsigned *x, size_t n);
/* A bytearray holding n doubles (NumPy reads it without a copy). */
PyObject *vdspy_doubles_bytes(const double *x, size_t n);

/* The vehicle argument o (a vds.Vehicle), or NULL with TypeError naming the function. */
vdspy_Vehicle *vdspy_vehicle_arg(PyObject *o, const char *context);
/* The terrain argument o, checked against vehicle v; NULL with an exception. */
vdspy_Terrain *vdspy_terrain_arg(PyObject *o, const vdspy_Vehicle *v, const char *context);

/* o as a double: TypeError for what is not a real number; vds.Error (status st) naming what
 * for a number no double holds (an int such as 10**400), with "allowed: lo <= value <= hi"
 * unless lo is NAN. No range check otherwise (infinities and NaN pass). 0 or -1. */
int vdspy_double(PyObject *o, const char *context, const char *what, vds_status st, double lo,
                 double hi, double *out);
/* A whole number (an int, or anything with __index__ but bool) in [lo, hi]: TypeError for
 * other types, vds.Error (status st) naming what when out of range (however large). */
int vdspy_whole(PyObject *o, const char *context, const char *what, long long lo, long long hi,
                vds_status st, long long *out);
/* A terrain seed: a whole number 0 .. 4294967295 (vds.Error invalid_configuration otherwise). */
int vdspy_seed(PyObject *o, const char *context, unsigned long *seed);
/* A finite number, or None (the vds program's JSON writes null there). */
PyObject *vdspy_num_or_none(double x);

/* Reads exactly n finite numbers from a sequence (or one number repeated when scalar_ok and o
 * is a number) into out, each in [lo, hi]; -1 with vds.Error (invalid) naming what and the
 * index otherwise. */
int vdspy_numbers(PyObject *o, const char *context, const char *what, size_t n, int scalar_ok,
                  double lo, double hi, double *out);
/* One finite number in [lo, hi]; -1 with vds.Error (status st) otherwise. */
int vdspy_number(PyObject *o, const char *context, const char *what, double lo, double hi,
                 vds_status st, double *out);

/* A normalization name ("ratio-sum", ...); -1 with vds.Error (unknown_name) otherwise. */
int vdspy_norm_arg(const char *name, const char *context, vds_normalization *norm);

/* A list of {code, message}: the warnings, and "more_warnings" when some were dropped (as
 * the vds program's JSON). */
PyObject *vdspy_warnings_list(const vds_warnings *w);

/* The model state as a dict; full = 0 leaves out what an immobilized state has not (slips,
 * forces, torques, powers, V_x, eta). */
PyObject *vdspy_state_dict(const vds_state *st, int full);

/* The vehicle in the conditions of the vds program's --mu, --radius, --F-sum, --grade: mu_px,
 * r0_m (None, a number or n numbers), F_sum_N [N], grade_deg [deg] (None each: the vehicle's),
 * applied in that order into out; *grade_deg the grade given (NAN: none). 0 or -1. */
int vdspy_conditions(const vds_vehicle_spec *in, const char *ctx, PyObject *mu, PyObject *r0,
                     PyObject *F_sum, PyObject *grade, vds_vehicle_spec *out, double *grade_deg);

/* The optimization problem of a vehicle: norm, target (None = the default), u_min / u_max
 * (None, a number or n numbers), no_skid; the checks the vds program makes. 0 or -1. */
int vdspy_problem(const vds_vehicle_spec *spec, const char *context, const char *norm_name,
                  PyObject *target, PyObject *u_min, PyObject *u_max, int no_skid,
                  vds_opt_problem *p);

/* Module functions defined outside _vds.c. */
PyObject *vdspy_evaluate(PyObject *self, PyObject *args);
PyObject *vdspy_open_differential(PyObject *self, PyObject *args);
PyObject *vdspy_optimize(PyObject *self, PyObject *args);
PyObject *vdspy_sensors_default(PyObject *self, PyObject *noargs);
PyObject *vdspy_vehicle_preset(PyObject *self, PyObject *args);
PyObject *vdspy_vehicle_read(PyObject *self, PyObject *args);
PyObject *vdspy_vehicle_parse(PyObject *self, PyObject *args);
PyObject *vdspy_terrain_preset(PyObject *self, PyObject *args);
PyObject *vdspy_terrain_read(PyObject *self, PyObject *args);
PyObject *vdspy_terrain_parse(PyObject *self, PyObject *args);
PyObject *vdspy_terrain_sample(PyObject *self, PyObject *args);
PyObject *vdspy_sweep(PyObject *self, PyObject *args);
PyObject *vdspy_simulate(PyObject *self, PyObject *args);
PyObject *vdspy_monte_carlo(PyObject *self, PyObject *args);
PyObject *vdspy_drive(PyObject *self, PyObject *args);

#endif
