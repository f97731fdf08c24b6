/* Motor torque lag and limits (drive_motor.h). */
#include "vds/drive_motor.h"

#include <math.h>

vds_motor vds_motor_of_wheel(const vds_vehicle_spec *veh, size_t i)
{
    vds_motor m = {0.0, 0.0, 0.0, 0.0}; /* no vehicle or no such wheel: a motor that gives nothing */
    if (!veh || i >= veh->model.n || i >= VDS_MAX_WHEELS)
        return m;
    m.T_max_N_m = veh->info[i].T_max_N_m;
    m.omega_max_rad_s = veh->info[i].omega_max_rad_s;
    m.P_max_W = veh->info[i].P_max_W;
    m.tau_s = veh->dynamics.motor_time_constant_s;
    return m;
}

vds_motor vds_motor_central(const vds_vehicle_spec *veh)
{
    vds_motor m = {0.0, HUGE_VAL, 0.0, 0.0};
    if (!veh || veh->model.n > VDS_MAX_WHEELS) {
        m.omega_max_rad_s = 0.0;
        return m;
    }
    m.tau_s = veh->dynamics.motor_time_constant_s;
    for (size_t i = 0; i < veh->model.n; ++i) {
        m.T_max_N_m += veh->info[i].T_max_N_m; /* HUGE_VAL stays HUGE_VAL */
        m.P_max_W += veh->info[i].P_max_W;
        m.omega_max_rad_s = fmin(m.omega_max_rad_s, veh->info[i].omega_max_rad_s);
    }
    return m;
}

double vds_motor_limit(const vds_motor *m, double T, double omega)
{
    if (!m)
        return NAN;
    T = fmax(-m->T_max_N_m, fmin(m->T_max_N_m, T));
    const double w = fabs(omega);
    const int driving = T * omega > 0.0;
    if (driving && isfinite(m->omega_max_rad_s) && w > 0.98 * m->omega_max_rad_s) {
        const double f = (m->omega_max_rad_s - w) / (0.02 * m->omega_max_rad_s);
        T *= fmax(0.0, fmin(1.0, f));
    }
    if (driving && isfinite(m->P_max_W) && fabs(T) * w > m->P_max_W)
        T = copysign(m->P_max_W / w, T);
    return T;
}

double vds_motor_step(const vds_motor *m, double T, double T_cmd, double omega, double dt)
{
    if (!m)
        return NAN;
    const double cmd = vds_motor_limit(m, T_cmd, omega);
    const double a = m->tau_s > 0.0 ? -expm1(-dt / m->tau_s) : 1.0; /* 1 - e^{-dt/tau} */
    return vds_motor_limit(m, T + (cmd - T) * a, omega);
}
