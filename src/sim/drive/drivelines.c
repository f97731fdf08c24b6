/* The registry of drivelines and the controller settings (drive_driveline.h). */
#include <math.h>
#include <string.h>

#include "vds/drive_driveline.h"

const char *vds_drive_mode_name(vds_drive_mode mode)
{
    switch (mode) {
    case VDS_DRIVE_FIXED_OMEGA0: return "fixed-omega0";
    case VDS_DRIVE_SPEED: return "speed";
    case VDS_DRIVE_POWER: return "power";
    }
    return "unknown";
}

vds_drive_params vds_drive_params_default(void)
{
    vds_drive_params p;
    memset(&p, 0, sizeof p);
    p.speed_loop_rate_hz = 1000.0;
    p.speed_loop_bandwidth_hz = 30.0;
    p.slip_threshold = 0.20;
    p.tcs_response_s = 0.110;
    p.ev_slip_response_s = 0.010;
    p.brake_max_N_m = 10000.0;
    p.vds_rate_hz = 100.0;
    p.latency_s = 0.010;
    p.vds_norm_auto = 1;
    p.vds_norm = VDS_NORM_RATIO_SUM;
    return p;
}

/* The order is the order of the output. A new driveline is one more entry. */
static const vds_driveline *const registry[] = {
    &vds_driveline_open,      &vds_driveline_locked,  &vds_driveline_lsd,
    &vds_driveline_tcs,       &vds_driveline_ev_torque, &vds_driveline_ev_slip,
    &vds_driveline_vds_oracle, &vds_driveline_vds,
};

const vds_driveline *const *vds_drivelines(size_t *count)
{
    if (count)
        *count = sizeof registry / sizeof registry[0];
    return registry;
}

int vds_driveline_index(const char *name)
{
    if (!name)
        return -1;
    for (size_t k = 0; k < sizeof registry / sizeof registry[0]; ++k)
        if (strcmp(registry[k]->name, name) == 0)
            return (int)k;
    return -1;
}

const vds_driveline *vds_driveline_find(const char *name)
{
    const int k = vds_driveline_index(name);
    return k < 0 ? NULL : registry[k];
}
