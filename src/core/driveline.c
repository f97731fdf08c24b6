#include "vds/driveline.h"

#include <math.h>
#include <string.h>

vds_status vds_open_differential(const vds_vehicle *veh, vds_state *out)
{
    memset(out, 0, sizeof *out);
    const vds_status st = vds_vehicle_check(veh);
    if (st != VDS_OK)
        return out->status = st;
    const size_t n = veh->n;
    out->n = n;
    double sum_inv_r = 0.0;
    for (size_t i = 0; i < n; ++i)
        sum_inv_r += 1.0 / veh->wheel[i].r0_m;
    const double T = veh->F_sum_N / sum_inv_r; /* equal torque at every wheel [N m] */
    double sum_inv_speed = 0.0;
    for (size_t i = 0; i < n; ++i) {
        const vds_wheel *w = &veh->wheel[i];
        const double F = T / w->r0_m;
        const double F_at_full_slip = vds_traction_force(&w->traction, 1.0, NULL);
        if (F >= F_at_full_slip)
            return out->status = VDS_IMMOBILIZED;
        if (F <= -w->traction.mu_px * w->traction.R_z_N)
            return out->status = VDS_NO_EQUILIBRIUM;
        out->F_x_N[i] = F;
        out->torque_N_m[i] = T;
        out->s[i] = vds_traction_slip(&w->traction, F); /* inverse of Eq. (25) */
        sum_inv_speed += 1.0 / (w->r0_m * (1.0 - out->s[i]));
    }
    const double omega_mean = veh->omega0_rad_s / veh->u_fd;
    out->V_x_m_s = (double)n * omega_mean / sum_inv_speed;
    for (size_t i = 0; i < n; ++i) {
        const vds_wheel *w = &veh->wheel[i];
        out->omega_rad_s[i] = out->V_x_m_s / (w->r0_m * (1.0 - out->s[i]));
        out->u[i] = veh->omega0_rad_s / out->omega_rad_s[i];
        out->V_t_m_s[i] = out->omega_rad_s[i] * w->r0_m;
        out->power_W[i] = T * out->omega_rad_s[i];
    }
    out->r_a0_m = vds_rolling_radius(veh, out->u);
    out->r_a0_star_m = vds_rolling_radius_base(veh);
    vds_kinematic_discrepancy(veh, out->u, out->m_H);
    out->V_a_m_s = veh->omega0_rad_s * out->r_a0_m;
    out->V_a_star_m_s = veh->omega0_rad_s * out->r_a0_star_m;
    out->s_da = 1.0 - out->V_x_m_s / out->V_a_m_s; /* Eq. (12) */
    double sum_F = 0.0;
    for (size_t i = 0; i < n; ++i)
        sum_F += out->F_x_N[i];
    out->residual_N = sum_F - veh->F_sum_N;
    out->eta_vmp = out->V_x_m_s / out->V_a_star_m_s; /* Eq. (19) */
    out->eta_vmp_eq30 = (1.0 - out->s_da) * out->r_a0_m / out->r_a0_star_m; /* Eq. (29) */
    out->s_dv = 1.0 - out->eta_vmp;
    return out->status = VDS_OK;
}
