/*
 * What the MEX functions of vds share (vds_mex.c): errors, the vehicle as a struct, the
 * model's state as a struct, option structs. Written against the MEX API only, so the same
 * sources build with MATLAB's `mex` and Octave's `mkoctfile --mex` (docs/octave.md).
 *
 * Vehicles cross the boundary as data: a struct is written out as a vehicle file's JSON and
 * read back by the library's strict reader (vehicle_file.h), so a struct gets every check a
 * file gets, with the reader's messages.
 *
 * Errors: mexErrMsgIdAndTxt with the identifier "vds:<the library's status word>" (for example
 * "vds:invalid_input", "vds:immobilized") and a message that starts with the function's name.
 * The message goes in as an argument of "%s", never as the format.
 */
#ifndef VDS_MEX_H
#define VDS_MEX_H

#include <stddef.h>

#include "mex.h"
#include "vds/controller.h"
#include "vds/optimize.h"
#include "vds/status.h"
#include "vds/vehicle.h"

/* Raises the MATLAB/Octave error "vds:<word of st>" with "<fn>: <message>"; does not return. */
void vds_mex_fail(vds_status st, const char *fn, const char *fmt, ...);

/* Checks the number of arguments; fails with vds:usage and the usage text otherwise. */
void vds_mex_nargs(const char *fn, const char *usage, int nrhs, int lo, int hi, int nlhs,
                   int lhs_hi);

/* A char row vector as a NUL-terminated string (mxMalloc'ed: freed with the call). */
char *vds_mex_string(const char *fn, const char *what, const mxArray *a);

/* A real double scalar (what names it in messages). */
double vds_mex_scalar(const char *fn, const char *what, const mxArray *a);

/* n real doubles, or one repeated n times when scalar_ok. */
void vds_mex_vector(const char *fn, const char *what, const mxArray *a, size_t n, int scalar_ok,
                    double *out);

/* A logical or numeric scalar as 0 / 1. */
int vds_mex_flag(const char *fn, const char *what, const mxArray *a);

/* Fails (vds:invalid_configuration) if struct s has a field not in allowed (NULL-ended). */
void vds_mex_known_fields(const char *fn, const char *what, const mxArray *s,
                          const char *const *allowed);

/* The vehicle argument: a preset name (char) or a vehicle struct (vds_vehicle_mex). */
void vds_mex_vehicle_arg(const char *fn, const mxArray *a, vds_vehicle_spec *spec);

/* The vehicle as a struct (docs/octave.md lists the fields). */
mxArray *vds_mex_vehicle_struct(const vds_vehicle_spec *spec);

/* The model's state as a struct; full = 0 leaves out what an immobilized state has not. */
mxArray *vds_mex_state_struct(const vds_state *st, int full);

/* Row vector of n doubles. */
mxArray *vds_mex_row(const double *x, size_t n);

/* The optimization problem from an options struct (NULL or [] for the defaults): fields norm,
 * target, u_min, u_max, no_skid. default_norm names the normalization when none is given;
 * per_step_power: with the power normalization and no target, a budget per step (0). */
void vds_mex_problem(const char *fn, const vds_vehicle_spec *spec, const mxArray *opts,
                     const char *default_norm, int per_step_power, vds_opt_problem *p);

/* The controller state as a uint8 column: a header (magic "VDSCTL01", the struct's size and an
 * FNV-1a checksum of its bytes) and the bytes of the vds_controller. Unpacking fails with
 * vds:invalid for anything that vds_controller_pack did not make in this build. */
mxArray *vds_mex_controller_pack(const vds_controller *c);
void vds_mex_controller_unpack(const char *fn, const mxArray *a, vds_controller *c);

#endif
