/* Private helpers of the time-domain vehicle (src/sim/drive): shared by its modules only. */
#ifndef VDS_DRIVE_IMPL_H
#define VDS_DRIVE_IMPL_H

#include <stddef.h>

#include "vds/drive_course.h"

/* Course table helpers (course.c), used by the course-file reader. */
vds_status course_alloc(vds_course *c, double length_m, double margin_m);
void course_integrate(vds_course *c, double (*kappa)(const void *ctx, double s), const void *ctx);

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

/* Kinematic slip (V_t - v_l) / max(|V_t|, 0.1 m/s) of wheel i: what a traction control sees. */
double drive_kinematic_slip(const vds_drive_view *v, size_t i);
#endif
