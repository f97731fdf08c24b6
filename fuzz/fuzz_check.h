/* Checks shared by the reader harnesses: what a reader gives back must be finite, and what it
 * says must be safe to print. Any violation aborts, so libFuzzer reports the input. */
#ifndef VDS_FUZZ_CHECK_H
#define VDS_FUZZ_CHECK_H

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "vds/driveline.h"
#include "vds/model.h"

/* Every number of a state the model returned with VDS_OK is finite. */
static inline int fuzz_state_finite(const vds_state *s)
{
    const double head[] = {s->r_a0_m, s->r_a0_star_m, s->s_da, s->V_a_m_s, s->V_a_star_m_s,
                           s->V_x_m_s, s->eta_vmp, s->eta_vmp_eq30, s->s_dv, s->residual_N};
    for (size_t k = 0; k < sizeof head / sizeof head[0]; ++k)
        if (!isfinite(head[k]))
            return 0;
    for (size_t i = 0; i < s->n && i < VDS_MAX_WHEELS; ++i) {
        const double w[] = {s->u[i],     s->m_H[i],        s->s[i],           s->F_x_N[i],
                            s->torque_N_m[i], s->omega_rad_s[i], s->V_t_m_s[i], s->power_W[i]};
        for (size_t k = 0; k < sizeof w / sizeof w[0]; ++k)
            if (!isfinite(w[k]))
                return 0;
    }
    return 1;
}

/* The model at u_i = u_fd and the open differential on an accepted vehicle: VDS_OK with finite
 * numbers, or a physical status (> 0). An error status is a bug too: the vehicle was accepted. */
static inline void fuzz_check_vehicle(const vds_vehicle *veh)
{
    double u[VDS_MAX_WHEELS];
    for (size_t i = 0; i < veh->n; ++i)
        u[i] = veh->u_fd;
    vds_state st;
    vds_status s = vds_evaluate(veh, u, NULL, &st);
    if (s < 0 || (s == VDS_OK && !fuzz_state_finite(&st)))
        abort();
    s = vds_open_differential(veh, &st);
    if (s < 0 || (s == VDS_OK && !fuzz_state_finite(&st)))
        abort();
}

/* A rejection's message: not empty, starts with the source, no control or non-ASCII byte. */
static inline void fuzz_check_message(const char *err, const char *source)
{
    const size_t n = strlen(source);
    if (strncmp(err, source, n) != 0 || strncmp(err + n, ": ", 2) != 0)
        abort();
    for (const unsigned char *p = (const unsigned char *)err; *p; ++p)
        if (*p < 0x20 || *p >= 0x7F)
            abort();
}

#endif
