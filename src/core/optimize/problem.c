/* The optimization problem: defaults, the set-up from a vehicle, names and values. */
#include <math.h>
#include <string.h>

#include "vds/driveline.h"
#include "optimize_impl.h"

const char *vds_normalization_name(vds_normalization norm)
{
    switch (norm) {
    case VDS_NORM_RATIO_SUM: return "ratio-sum";
    case VDS_NORM_MEAN_SPEED: return "mean-speed";
    case VDS_NORM_POWER: return "power";
    case VDS_NORM_NONE: return "none";
    }
    return "unknown";
}

int vds_normalization_parse(const char *name, vds_normalization *norm)
{
    static const vds_normalization all[] = {VDS_NORM_RATIO_SUM, VDS_NORM_MEAN_SPEED,
                                            VDS_NORM_POWER, VDS_NORM_NONE};
    if (!name || !norm)
        return -1;
    for (size_t i = 0; i < sizeof all / sizeof all[0]; ++i) {
        const char *a = vds_normalization_name(all[i]);
        size_t k = 0;
        while (a[k] && a[k] == name[k])
            ++k;
        if (a[k] == '\0' && name[k] == '\0') {
            *norm = all[i];
            return 0;
        }
    }
    return -1;
}

const char *vds_active_name(unsigned bit)
{
    switch (bit) {
    case VDS_ACTIVE_U_MIN: return "u_min";
    case VDS_ACTIVE_U_MAX: return "u_max";
    case VDS_ACTIVE_NO_SKID: return "no_skid";
    case VDS_ACTIVE_T_MAX: return "T_max";
    case VDS_ACTIVE_OMEGA_MAX: return "omega_max";
    case VDS_ACTIVE_P_MAX: return "P_max";
    default: return "unknown";
    }
}

void vds_opt_problem_default(const vds_vehicle *veh, vds_normalization norm, vds_opt_problem *p)
{
    if (!veh || !p)
        return;
    memset(p, 0, sizeof *p);
    const double n = (double)veh->n;
    p->norm = norm;
    p->ratio_sum = n * veh->u_fd;
    p->inv_ratio_sum = n / veh->u_fd;
    vds_state open;
    p->power_W = 0.0;
    if (vds_open_differential(veh, &open) == VDS_OK) {
        for (size_t i = 0; i < veh->n; ++i)
            p->power_W += open.power_W[i];
    }
    p->no_skid = 1;
    for (size_t i = 0; i < VDS_MAX_WHEELS; ++i) {
        p->u_min[i] = 0.1 * veh->u_fd;
        p->u_max[i] = 2.0 * veh->u_fd;
        p->T_max_N_m[i] = HUGE_VAL;
        p->omega_max_rad_s[i] = HUGE_VAL;
        p->P_max_W[i] = HUGE_VAL;
    }
    p->s_max = 1.0 - 1e-12;
    p->tol_rel = 1e-15;
    p->max_iter = 200;
}

vds_status vds_opt_problem_for_vehicle(const vds_vehicle_spec *spec, vds_normalization norm,
                                       vds_opt_problem *p)
{
    if (!spec || !p)
        return VDS_ERR_INVALID;
    vds_opt_problem_default(&spec->model, norm, p);
    for (size_t i = 0; i < spec->model.n && i < VDS_MAX_WHEELS; ++i) {
        p->T_max_N_m[i] = spec->info[i].T_max_N_m;
        p->omega_max_rad_s[i] = spec->info[i].omega_max_rad_s;
        p->P_max_W[i] = spec->info[i].P_max_W;
    }
    return VDS_OK;
}

double vds_normalization_value(vds_normalization norm, const vds_state *st)
{
    double v = 0.0;
    if (!st)
        return NAN;
    for (size_t i = 0; i < st->n; ++i) {
        switch (norm) {
        case VDS_NORM_RATIO_SUM: v += st->u[i]; break;
        case VDS_NORM_MEAN_SPEED: v += 1.0 / st->u[i]; break;
        case VDS_NORM_POWER: v += st->power_W[i]; break;
        case VDS_NORM_NONE: break;
        }
    }
    return v;
}
