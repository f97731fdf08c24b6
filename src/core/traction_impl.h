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

/* Eq. (25), the exponential law from its coefficients: F = sign(s) F_max (1 - e^{-k|s|}) [N]
 * with F_max = mu_px R_z, and dF/ds = F_max k e^{-k|s|} into *dF_ds (if not NULL). One
 * transcendental call: below k |s| = 0.5 expm1, which keeps the digits of F near s = 0
 * (e^{-k|s|} = 1 + expm1 there); from 0.5 on exp, the cheaper call, where 1 - e^{-k|s|} loses no
 * digits (the subtraction is exact up to k |s| = ln 2, within an ulp beyond) and F' is
 * e^{-k|s|} itself (1 + expm1 lost F''s digits as e^{-k|s|} fell: 1e-12 relative at k s = 10).
 * traction_force and the optimizer's opt_force both evaluate the law here. */
static inline double traction_exponential(double F_max, double k, double s, double *dF_ds)
{
    const double ks = k * fabs(s);
    double e, em1;
    if (ks > 0.5) {
        e = exp(-ks);
        em1 = e - 1.0;
    } else {
        em1 = expm1(-ks);
        e = 1.0 + em1;
    }
    if (dF_ds)
        *dF_ds = F_max * k * e;
    const double F = -F_max * em1;
    return s < 0.0 ? -F : F;
}

/* 1 for a law this library evaluates (the laws vds_traction_law_name names), inline for the
 * vehicle check of every model and optimizer call. */
static inline int traction_law_known(vds_traction_law law)
{
    switch (law) {
    case VDS_TRACTION_EXPONENTIAL: return 1;
    }
    return 0;
}

static inline double traction_force(const vds_traction *t, double s, double *dF_ds)
{
    switch (t->law) {
    case VDS_TRACTION_EXPONENTIAL: return traction_exponential(t->mu_px * t->R_z_N, t->k, s, dF_ds);
    }
    if (dF_ds)
        *dF_ds = 0.0;
    return 0.0;
}

#endif
