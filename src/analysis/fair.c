/* What a fair comparison holds equal, the cap at equal mean wheel speed and the split of a
 * factor (fair.h). */
#include "vds/fair.h"

#include <math.h>
#include <stdio.h>

const char *vds_driveline_label(int d)
{
    switch (d) {
    case VDS_DRIVELINE_OPEN: return "open differentials";
    case VDS_DRIVELINE_LOCKED: return "locked ratios";
    case VDS_DRIVELINE_EQUAL_SLIP: return "equal slip";
    case VDS_DRIVELINE_VDS: return "VDS";
    case VDS_DRIVELINE_VDS_LOCKED_POWER: return "VDS at the locked driveline's power";
    default: return "unknown";
    }
}

const char *vds_fair_held_equal(vds_normalization norm, double target, int base, size_t n,
                                double u_fd, char *buf, size_t cap)
{
    const double nd = (double)n;
    const char *who = base == VDS_DRIVELINE_LOCKED ? "the locked driveline's"
                      : base == VDS_DRIVELINE_EQUAL_SLIP ? "the same budget as the VDS: the open "
                                                          "differentials'"
                                                        : "the open differentials'";
    switch (norm) {
    case VDS_NORM_POWER:
        snprintf(buf, cap, "omega_0 and the wheel power sum T_i omega_i: %s at each instant%s",
                 who, base == VDS_DRIVELINE_LOCKED ? " (a second VDS run)" : "");
        break;
    case VDS_NORM_MEAN_SPEED: {
        const double K = isfinite(target) ? target : nd / u_fd;
        if (fabs(K * u_fd / nd - 1.0) < 1e-12)
            snprintf(buf, cap, "omega_0 and the mean wheel speed: sum 1/u_i = K = n / u_fd = %.6g, "
                               "as for open differentials and locked ratios", K);
        else
            snprintf(buf, cap, "omega_0 and sum 1/u_i = K = %.6g (%.4g times the base drivelines' "
                               "n / u_fd = %.6g: a %s mean wheel speed)",
                     K, K * u_fd / nd, nd / u_fd, K * u_fd > nd ? "higher" : "lower");
        break;
    }
    case VDS_NORM_RATIO_SUM: {
        const double U = isfinite(target) ? target : nd * u_fd;
        snprintf(buf, cap, "omega_0 and the ratio sum sum u_i = U = %.6g (%.4g n u_fd; the paper's "
                           "Case III reading); not the mean wheel speed, which may rise",
                 U, U / (nd * u_fd));
        break;
    }
    case VDS_NORM_NONE:
    default:
        snprintf(buf, cap, "omega_0 only (no budget: the ratio bounds decide)");
        break;
    }
    return buf;
}

double vds_fair_eta_cap(const vds_vehicle *instant, double K, double V_a_star_m_s)
{
    if (!instant || instant->n == 0 || !(V_a_star_m_s > 0.0))
        return NAN;
    double inv_r = 0.0;
    for (size_t i = 0; i < instant->n; ++i)
        inv_r += 1.0 / instant->wheel[i].r0_m;
    return K * instant->omega0_rad_s / inv_r / V_a_star_m_s;
}

double vds_fair_eta_cap_mean(const vds_vehicle_spec *spec, const vds_terrain *t, double K)
{
    if (!spec || !t || t->n_points == 0 || !t->r_factor || t->n_wheels != spec->model.n)
        return NAN;
    const double V_a_star = spec->model.omega0_rad_s * vds_rolling_radius_base(&spec->model);
    vds_vehicle v = spec->model;
    double sum = 0.0;
    for (size_t j = 0; j < t->n_points; ++j) {
        for (size_t i = 0; i < v.n; ++i)
            v.wheel[i].r0_m = spec->model.wheel[i].r0_m * t->r_factor[i * t->n_points + j];
        sum += vds_fair_eta_cap(&v, K, V_a_star);
    }
    return sum / (double)t->n_points;
}

vds_fair_split vds_fair_split_factor(double factor, double gain_percent)
{
    vds_fair_split s;
    s.factor = factor;
    s.redistribution = 1.0 + gain_percent / 100.0;
    s.remaining = factor / s.redistribution;
    return s;
}

vds_increase_readings vds_increase_readings_of(double eta_from, double eta_to, double eta_base)
{
    vds_increase_readings r;
    const double d = eta_to - eta_from;
    r.relative_to_start = 100.0 * (eta_to / eta_from - 1.0);
    r.relative_to_base = 100.0 * d / eta_base;
    r.relative_to_end = 100.0 * d / eta_to;
    r.points = 100.0 * d;
    return r;
}
