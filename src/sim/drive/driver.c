/* The driver: the mission of each mode as a demand (drive_driver.h). */
#include "vds/drive_driver.h"

#include <math.h>
#include <string.h>

#include "drive_impl.h"

void vds_driver_init(vds_driver *d, vds_drive_mode mode, double target, double omega0_nominal,
                     double V_nominal, double P_nominal, double dt_s)
{
    if (!d)
        return;
    memset(d, 0, sizeof *d);
    d->mode = mode;
    d->target = target;
    d->period = drive_period_steps(0.01, dt_s);
    d->dt_s = dt_s;
    d->dt_update_s = (double)d->period * dt_s;
    d->lambda = 1.0;
    switch (mode) {
    case VDS_DRIVE_FIXED_OMEGA0:
        d->omega0_ff_rad_s = omega0_nominal;
        d->P_ff_W = P_nominal;
        break;
    case VDS_DRIVE_SPEED: /* quasi-static: omega_0 and P proportional to V at fixed slips */
        d->omega0_ff_rad_s = omega0_nominal * target / V_nominal;
        d->P_ff_W = P_nominal * target / V_nominal;
        d->kp = 1.0;
        d->ki = 0.5;
        break;
    case VDS_DRIVE_POWER:
        /* the power answers omega_0 at once (the wheels accelerate): integral action on the
         * power averaged over each period and low-passed (0.5 s) */
        d->omega0_ff_rad_s = omega0_nominal * target / P_nominal;
        d->P_ff_W = target;
        d->kp = 0.0;
        d->ki = 0.3;
        break;
    }
    d->demand.omega0_rad_s = d->omega0_ff_rad_s;
    d->demand.power_W = d->P_ff_W;
    d->P_filtered_W = mode == VDS_DRIVE_POWER ? target : 0.0;
    d->filter_a = -expm1(-d->dt_update_s / 0.5);
}

void vds_driver_step(vds_driver *d, long step, double V, double P_motor)
{
    if (!d || d->mode == VDS_DRIVE_FIXED_OMEGA0 || d->period < 1)
        return;
    d->E_period_J += P_motor * d->dt_s;
    if (step % d->period != 0)
        return;
    d->P_filtered_W += (d->E_period_J / d->dt_update_s - d->P_filtered_W) * d->filter_a;
    d->E_period_J = 0.0;
    const double e = d->mode == VDS_DRIVE_SPEED ? (d->target - V) / d->target
                                                : (d->target - d->P_filtered_W) / d->target;
    double lambda = 1.0 + d->kp * e + d->integral;
    if ((lambda < 4.0 || e < 0.0) && (lambda > 0.0 || e > 0.0)) /* anti-windup */
        d->integral += d->ki * e * d->dt_update_s;
    lambda = fmax(0.0, fmin(4.0, 1.0 + d->kp * e + d->integral));
    d->lambda = lambda;
    d->demand.omega0_rad_s = lambda * d->omega0_ff_rad_s;
    d->demand.power_W = lambda * d->P_ff_W;
}
