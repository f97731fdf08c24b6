/**
 * @file drive_steering.h
 * @brief Path following for the time-domain vehicle: pure pursuit at the rear reference point.
 *
 * Pure pursuit (docs/dynamics.md, "Steering"): the target is the course point a lookahead
 * distance l_d = max(l_min, t_la |V|) ahead of the rear reference point's projection; the
 * commanded path curvature is the arc through the target tangent to the heading,
 *   kappa = 2 y_b / (x_b^2 + y_b^2)   (target in body axes from the reference point),
 * limited to |atan(L kappa)| <= delta_max, and the steered wheels take their Ackermann angles
 * (vds_plant_steer). On a circle the arc is the circle itself: no steady offset from the
 * geometry, only from the tyres' slip angles.
 *
 * Not part of the real-time core.
 */
#ifndef VDS_DRIVE_STEERING_H
#define VDS_DRIVE_STEERING_H

#include "vds/drive_course.h"
#include "vds/drive_plant.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double lookahead_min_m;  /**< l_min; default 4 */
    double lookahead_time_s; /**< t_la; default 1 */
    double delta_max_rad;    /**< largest bicycle-equivalent steer angle; default 0.6 */
} vds_steering;

vds_steering vds_steering_default(void);

/** Position of the rear reference point in the course frame (NAN for NULL p or s; NULL x or y:
 *  nothing). */
void vds_steering_reference_point(const vds_plant *p, const vds_plant_state *s, double *x_m,
                                  double *y_m);

/**
 * Commanded path curvature [1/m] for the state, with the reference point at course distance
 * s_ref_m; sets the steer angles of s. NAN (nothing set) for a NULL pointer.
 */
double vds_steering_update(const vds_steering *st, const vds_course *c, const vds_plant *p,
                           vds_plant_state *s, double s_ref_m);

#ifdef __cplusplus
}
#endif
#endif
