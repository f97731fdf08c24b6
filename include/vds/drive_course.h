/**
 * @file drive_course.h
 * @brief Courses of the time-domain vehicle: the path its rear reference point (the middle of
 *        the unsteered axles) is to follow, as a table along distance s.
 *
 * Kinds: `straight`; `circle:R` (a left turn of radius R [m] from the start, 2 <= R <= 1e6);
 * or a course file (JSON, docs/dynamics.md "Course files") that gives either the curvature
 * along distance (piecewise linear between points, constant after the last: arcs and clothoids)
 * or waypoints (a polyline). The path starts at the origin heading along x (a file's waypoints
 * keep their coordinates); before s = 0 and after the file's end it continues straight (a
 * circle continues round).
 *
 * Table: points every VDS_COURSE_DS_M from s = -VDS_COURSE_LEAD_M to the course length plus a
 * margin, each arc integrated exactly at the sub-step's mid curvature. Projection of a point
 * (nearest segment, searched from the previous answer) gives its distance along the course and
 * its signed offset (left > 0).
 *
 * Not part of the real-time core (allocates).
 */
#ifndef VDS_DRIVE_COURSE_H
#define VDS_DRIVE_COURSE_H

#include <stddef.h>

#include "vds/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define VDS_COURSE_DS_M 0.05
#define VDS_COURSE_LEAD_M 30.0
/** Longest course [m] (the table holds 20 points per metre). */
#define VDS_COURSE_MAX_M 1e5

typedef enum { VDS_COURSE_STRAIGHT = 0, VDS_COURSE_CIRCLE = 1, VDS_COURSE_FILE = 2 } vds_course_kind;

typedef struct {
    vds_course_kind kind;
    char name[64];        /**< "straight", "circle:R" or the file's name field */
    double radius_m;      /**< circle */
    double length_m;      /**< course length asked for */
    double kappa_max_1_m; /**< largest |curvature| on the table */
    size_t n;             /**< table points at s_j = s0 + j ds */
    double s0_m, ds_m;
    double *x_m, *y_m, *psi_rad, *kappa_1_m;
} vds_course;

/**
 * A course from its command-line text: "straight", "circle:R", or the path of a course file.
 * The table covers [-VDS_COURSE_LEAD_M, length_m + margin_m].
 * @return VDS_OK; VDS_ERR_CONFIG (a bad circle radius, length or margin: 0 < length <=
 *         VDS_COURSE_MAX_M, 0 <= margin <= VDS_COURSE_MAX_M; message in err); VDS_ERR_IO,
 *         VDS_ERR_INPUT (course file; message in err); VDS_ERR_NOMEM; VDS_ERR_INVALID for a NULL
 *         text or c. err may be NULL. On failure *c holds no table (vds_course_free is safe).
 */
vds_status vds_course_make(const char *text, double length_m, double margin_m, vds_course *c,
                           char *err);
/** A course file's text (source names it in messages); statuses as vds_course_make (NULL
 *  json, source or c: VDS_ERR_INVALID). Waypoints at least 0.1 m apart, with a 1e-9 m
 *  tolerance for rounding. */
vds_status vds_course_parse(const char *json, const char *source, double length_m,
                            double margin_m, vds_course *c, char *err);
/** Frees the table (NULL: nothing). */
void vds_course_free(vds_course *c);

/** Point, heading and curvature at distance s (linear between table points, clamped); any
 *  output may be NULL; a NULL c, one without a table or a non-finite s gives NAN. */
void vds_course_at(const vds_course *c, double s_m, double *x_m, double *y_m, double *psi_rad,
                   double *kappa_1_m);

/**
 * Projects (x, y) on the path: returns s, sets the signed lateral offset. *hint is the table
 * index to start from (updated; SIZE_MAX: search the whole table). A NULL c, hint or offset, a
 * course without a table or a non-finite point: NAN (and *offset NAN when offset is given).
 */
double vds_course_project(const vds_course *c, double x_m, double y_m, size_t *hint,
                          double *offset_m);

#ifdef __cplusplus
}
#endif
#endif
