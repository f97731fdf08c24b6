/* Private helpers of the time-domain vehicle (src/sim/drive): shared by its modules only. */
#ifndef VDS_DRIVE_IMPL_H
#define VDS_DRIVE_IMPL_H

#include <stddef.h>

#include "vds/drive_course.h"

/* Course table helpers (course.c), used by the course-file reader. */
vds_status course_alloc(vds_course *c, double length_m, double margin_m);
void course_integrate(vds_course *c, double (*kappa)(const void *ctx, double s), const void *ctx);

/* A 32-bit generator seed from a run's seed (splitmix64's finalizer): GSL's MT19937 keeps only
 * the low 32 bits of its seed and maps 0 to 4357, so the raw seed would give seeds 0, 4357 and
 * 2^32 one stream. */
unsigned long drive_rng_seed(unsigned long seed, unsigned long stream);

/* How many plant steps of dt make a controller period (at least 1). */
long drive_period_steps(double period_s, double dt_s);

/* A PI controller with output limits and conditional integration (anti-windup). */
typedef struct {
    double kp, ki;      /* output per unit error, per unit error and second */
    double lo, hi;      /* output limits */
    double integral;    /* integrator state (output units) */
} drive_pi;

/* One update with error e over dt; returns the limited output ff + kp e + integral. */
double drive_pi_update(drive_pi *pi, double ff, double e, double dt_s);

/* A delay line of `len` samples (len >= 1): put returns the sample len puts ago (the first
 * value until the line is full). */
typedef struct {
    double *buf;
    size_t len, pos;
} drive_delay;

int drive_delay_init(drive_delay *d, size_t len, double initial);
double drive_delay_put(drive_delay *d, double x);
void drive_delay_free(drive_delay *d);

#include "vds/drive_driveline.h"

/* The speed loop of a motor driving total inertia J_total [kg m^2] at bandwidth f [Hz]:
 * kp = J w, ki = J w^2 / 5 (w = 2 pi f), output limits +-T_max (dl_mechanical.c). */
drive_pi drive_speed_loop(double J_total, double bandwidth_hz, double T_max);

#include "vds/controller.h"

/* The VDS drivelines' fallback for a held controller step (vds_controller_update found no
 * valid solution for the step's inputs: an estimate far off, a budget the optimizer cannot
 * meet): every wheel at the driver's transfer-case speed over u_fd, the locked driveline's
 * kinematics, so the vehicle follows the driver instead of keeping a stale command; the last
 * torques stay as the speed loops' feedforward. Counted as controller_held_updates. */
void drive_vds_fallback(const vds_vehicle *nominal, double omega0_rad_s,
                        vds_controller_output *out);

/* A driveline's extras as a table (name, value): drive_extras_put copies the first n into out,
 * at most cap, and returns how many it wrote (each driveline's `extras`). */
typedef struct {
    const char *name;
    double value;
} drive_named_value;

size_t drive_extras_put(const drive_named_value *x, size_t n, vds_drive_extra *out, size_t cap);

/* Kinematic slip (V_t - v_l) / max(|V_t|, 0.1 m/s) of wheel i: what a traction control sees. */
double drive_kinematic_slip(const vds_drive_view *v, size_t i);
#endif
