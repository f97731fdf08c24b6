/*
 * The traction law's force as an inline function (not installed), for the model's inner loop
 * (model.c's force balance), where a call per wheel and iteration is a real share of the cost;
 * traction.c's vds_traction_force is this function.
 */
#ifndef VDS_TRACTION_IMPL_H
#define VDS_TRACTION_IMPL_H

#include <math.h>
#include <stddef.h>

#include "vds/traction.h"

static inline double traction_force(const vds_traction *t, double s, double *dF_ds)
{
    const double F_max = t->mu_px * t->R_z_N;
    switch (t->law) {
    case VDS_TRACTION_EXPONENTIAL: {
        /* Eq. (25): F = sign(s) mu_px R_z (1 - e^{-k|s|}); one transcendental call: -expm1 keeps
         * the digits of F near s = 0, and dF/ds = mu_px R_z k e^{-k|s|} = mu_px R_z k (1 + expm1) */
        const double em1 = expm1(-t->k * fabs(s));
        if (dF_ds)
            *dF_ds = F_max * t->k * (1.0 + em1);
        const double F = -F_max * em1;
        return s < 0.0 ? -F : F;
    }
    }
    if (dF_ds)
        *dF_ds = 0.0;
    return 0.0;
}

#endif
