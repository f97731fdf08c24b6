#include "vds/traction.h"

#include "traction_impl.h"

#include <math.h>
#include <stddef.h>

const char *vds_traction_law_name(vds_traction_law law)
{
    switch (law) {
    case VDS_TRACTION_EXPONENTIAL: return "exponential";
    }
    return NULL;
}

double vds_traction_force(const vds_traction *t, double s, double *dF_ds)
{
    return traction_force(t, s, dF_ds);
}

void vds_traction_ratios(const vds_traction *t, double s, double *log_dF, double *F_over_dF,
                         double *d2F_over_dF)
{
    switch (t->law) {
    case VDS_TRACTION_EXPONENTIAL: {
        /* F' = mu R_z k e^{-k|s|}, F / F' = sign(s) (e^{k|s|} - 1) / k, F'' / F' = -k sign(s) */
        const double ks = t->k * fabs(s);
        *log_dF = log(t->mu_px * t->R_z_N * t->k) - ks;
        *F_over_dF = (s < 0.0 ? -1.0 : 1.0) * expm1(ks) / t->k;
        *d2F_over_dF = s < 0.0 ? t->k : -t->k;
        return;
    }
    }
    *log_dF = 0.0;
    *F_over_dF = 0.0;
    *d2F_over_dF = 0.0;
}

double vds_traction_slip(const vds_traction *t, double F_x_N)
{
    const double F_max = t->mu_px * t->R_z_N;
    const double q = fabs(F_x_N) / F_max;
    if (q >= 1.0)
        return F_x_N < 0.0 ? -HUGE_VAL : HUGE_VAL;
    switch (t->law) {
    case VDS_TRACTION_EXPONENTIAL: {
        /* Eq. (17) solved for s: |s| = -ln(1 - |F|/(mu R_z)) / k */
        const double s = -log1p(-q) / t->k;
        return F_x_N < 0.0 ? -s : s;
    }
    }
    return 0.0;
}

double vds_traction_slip_at_slope(const vds_traction *t, double slope_N)
{
    switch (t->law) {
    case VDS_TRACTION_EXPONENTIAL: {
        /* dF/ds = mu R_z k e^{-k s} = slope  =>  s = ln(mu R_z k / slope) / k */
        const double slope0 = t->mu_px * t->R_z_N * t->k;
        if (slope_N >= slope0)
            return 0.0;
        return log(slope0 / slope_N) / t->k;
    }
    }
    return 0.0;
}
