/* Tyre-soil forces under combined slip and the relaxation steps (drive_tyre.h). */
#include "vds/drive_tyre.h"

#include <math.h>

void vds_tyre_forces(const vds_traction *t, double C_alpha_N_rad, double s, double alpha,
                     vds_tyre_force *out)
{
    if (!out)
        return;
    if (!t) {
        out->F_x_N = out->F_y_N = out->dFx_ds_N = NAN;
        return;
    }
    double G0_slope;
    vds_traction_force(t, 0.0, &G0_slope); /* G'(0) = mu R_z k for Eq. (25) */
    const double a = alpha * C_alpha_N_rad / G0_slope;
    const double S = hypot(s, a);
    if (S == 0.0) {
        out->F_x_N = out->F_y_N = 0.0;
        out->dFx_ds_N = G0_slope;
        return;
    }
    double dG;
    const double G = vds_traction_force(t, S, &dG); /* Eq. (25) at the combined slip */
    const double G_over_S = G / S;
    const double c = s / S;
    out->F_x_N = G_over_S * s;
    out->F_y_N = -G_over_S * a;
    /* d(G(S) s / S)/ds = G'(S) c^2 + (G / S)(1 - c^2) */
    out->dFx_ds_N = dG * c * c + G_over_S * (1.0 - c * c);
}

double vds_tyre_slip_limit(const vds_traction *t) { return t ? fmax(1.0, 12.0 / t->k) : NAN; }

void vds_tyre_relax_coefficients(double s0, double omega0, double r_m, double v_l_m_s,
                                 double sigma_x_m, double dt_s, double *p, double *q)
{
    if (!p || !q)
        return;
    /* sigma (s1 - s0) / dt = r omega1 - v_l - |omega0| r s1 */
    const double D = sigma_x_m / dt_s + fabs(omega0) * r_m;
    *p = (sigma_x_m * s0 / dt_s - v_l_m_s) / D;
    *q = r_m / D;
}

double vds_tyre_relax_lateral(double alpha0, double v_c_m_s, double v_l_m_s, double sigma_y_m,
                              double dt_s)
{
    /* sigma (alpha1 - alpha0) / dt = v_c - |v_l| alpha1 */
    return (sigma_y_m * alpha0 / dt_s + v_c_m_s) / (sigma_y_m / dt_s + fabs(v_l_m_s));
}
