/* Pure pursuit path following (drive_steering.h). */
#include "vds/drive_steering.h"

#include <math.h>

vds_steering vds_steering_default(void)
{
    vds_steering s = {4.0, 1.0, 0.6};
    return s;
}

void vds_steering_reference_point(const vds_plant *p, const vds_plant_state *s, double *x,
                                  double *y)
{
    if (!x || !y)
        return;
    if (!p || !s) {
        *x = *y = NAN;
        return;
    }
    *x = s->X_m + p->x_ref_m * cos(s->psi_rad);
    *y = s->Y_m + p->x_ref_m * sin(s->psi_rad);
}

double vds_steering_update(const vds_steering *st, const vds_course *c, const vds_plant *p,
                           vds_plant_state *s, double s_ref)
{
    if (!st || !c || !p || !s)
        return NAN;
    const double cp = cos(s->psi_rad), sp = sin(s->psi_rad);
    const double xr = s->X_m + p->x_ref_m * cp, yr = s->Y_m + p->x_ref_m * sp;
    const double ld = fmax(st->lookahead_min_m, st->lookahead_time_s * hypot(s->V_x_m_s, s->V_y_m_s));
    double xt, yt;
    vds_course_at(c, s_ref + ld, &xt, &yt, NULL, NULL);
    const double dx = xt - xr, dy = yt - yr;
    const double xb = dx * cp + dy * sp, yb = -dx * sp + dy * cp;
    double kappa = 2.0 * yb / (xb * xb + yb * yb);
    const double k_max = tan(st->delta_max_rad) / p->L_m;
    kappa = fmax(-k_max, fmin(k_max, kappa));
    vds_plant_steer(p, kappa, s->delta_rad);
    return kappa;
}
