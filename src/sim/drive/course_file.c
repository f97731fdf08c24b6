/* Course files (JSON): curvature along distance or waypoints (drive_course.h, docs/dynamics.md). */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../../io/json_read.h"
#include "drive_impl.h"
#include "vds/drive_course.h"

#define COURSE_MAX_POINTS 10000
#define COURSE_MIN_SPACING_M 0.1 /* waypoints; compared with a tolerance of 1e-9 m */
#define COURSE_KAPPA_HALF_WINDOW 10 /* table samples each side of a waypoint curvature */
#define PI 3.14159265358979323846

typedef struct {
    size_t n;
    double *s, *kappa;
} curvature_table;

/* Piecewise linear between the points, constant after the last. */
static double kappa_table(const void *ctx, double s)
{
    const curvature_table *t = ctx;
    if (s <= t->s[0])
        return t->kappa[0];
    size_t lo = 0, hi = t->n - 1;
    if (s >= t->s[hi])
        return t->kappa[hi];
    while (hi - lo > 1) {
        const size_t mid = (lo + hi) / 2;
        if (t->s[mid] <= s)
            lo = mid;
        else
            hi = mid;
    }
    const double f = (s - t->s[lo]) / (t->s[hi] - t->s[lo]);
    return t->kappa[lo] + f * (t->kappa[hi] - t->kappa[lo]);
}

/* Reads an array of objects with two numeric keys into a[] and b[]. */
static int read_pairs(jr_ctx *c, const cJSON *arr, const char *key, const char *ka,
                      const char *kb, double lo_a, double hi_a, double lo_b, double hi_b,
                      size_t min_n, double *a, double *b, size_t *n)
{
    if (!cJSON_IsArray(arr) || (size_t)cJSON_GetArraySize(arr) < min_n ||
        cJSON_GetArraySize(arr) > COURSE_MAX_POINTS) {
        jr_fail(c, key, "must be an array of %zu to %d objects {%s, %s}", min_n,
                COURSE_MAX_POINTS, ka, kb);
        return 0;
    }
    const char *const keys[] = {ka, kb, NULL};
    size_t k = 0;
    const cJSON *o;
    cJSON_ArrayForEach(o, arr)
    {
        char p[64];
        snprintf(p, sizeof p, "%s[%zu]", key, k);
        if (!cJSON_IsObject(o)) {
            jr_fail(c, p, "must be an object {%s, %s}", ka, kb);
            return 0;
        }
        if (!jr_known_keys(c, o, p, keys) ||
            !jr_number(c, o, p, ka, 1, 0, lo_a, 0, hi_a, 0, &a[k]) ||
            !jr_number(c, o, p, kb, 1, 0, lo_b, 0, hi_b, 0, &b[k]))
            return 0;
        ++k;
    }
    *n = k;
    return 1;
}

static vds_status from_curvature(jr_ctx *jc, const cJSON *arr, double length_m, double margin_m,
                                 vds_course *c)
{
    double *s = malloc(COURSE_MAX_POINTS * sizeof(double));
    double *k = malloc(COURSE_MAX_POINTS * sizeof(double));
    curvature_table t = {0, s, k};
    vds_status st = VDS_ERR_NOMEM;
    if (s && k) {
        st = VDS_ERR_INPUT;
        if (read_pairs(jc, arr, "curvature", "s_m", "kappa_1_m", 0.0, VDS_COURSE_MAX_M, -0.5, 0.5,
                       1, s, k, &t.n)) {
            int ok = s[0] == 0.0;
            if (!ok)
                jr_fail(jc, "curvature[0].s_m", "value %g; allowed: 0 (the course starts there)", s[0]);
            for (size_t j = 1; ok && j < t.n; ++j)
                if (!(s[j] > s[j - 1])) {
                    char p[64];
                    snprintf(p, sizeof p, "curvature[%zu].s_m", j);
                    jr_fail(jc, p, "value %.17g; allowed: above the previous point's %.17g", s[j], s[j - 1]);
                    ok = 0;
                }
            if (ok && (st = course_alloc(c, length_m, margin_m)) == VDS_OK)
                course_integrate(c, kappa_table, &t);
        }
    }
    free(s);
    free(k);
    return st;
}

/* The polyline resampled every ds from its first point; straight before and after it. */
static void resample(vds_course *c, const double *x, const double *y, size_t m)
{
    const double ds = c->ds_m;
    size_t seg = 0;
    double seg_start = 0.0; /* distance at the start of segment seg */
    for (size_t j = 0; j < c->n; ++j) {
        const double s = c->s0_m + (double)j * ds;
        while (seg + 2 < m && s > seg_start + hypot(x[seg + 1] - x[seg], y[seg + 1] - y[seg])) {
            seg_start += hypot(x[seg + 1] - x[seg], y[seg + 1] - y[seg]);
            ++seg;
        }
        const double ex = x[seg + 1] - x[seg], ey = y[seg + 1] - y[seg], len = hypot(ex, ey);
        const double u = (s - seg_start) / len; /* < 0 before the start, > 1 after the end */
        c->x_m[j] = x[seg] + u * ex;
        c->y_m[j] = y[seg] + u * ey;
    }
    /* headings from the table and curvature as the heading change over about 1 m */
    for (size_t j = 0; j + 1 < c->n; ++j)
        c->psi_rad[j] = atan2(c->y_m[j + 1] - c->y_m[j], c->x_m[j + 1] - c->x_m[j]);
    c->psi_rad[c->n - 1] = c->psi_rad[c->n - 2];
    for (size_t j = 1; j < c->n; ++j) { /* unwrap */
        const double d = c->psi_rad[j] - c->psi_rad[j - 1];
        c->psi_rad[j] -= 2.0 * PI * floor((d + PI) / (2.0 * PI));
    }
    const size_t w = COURSE_KAPPA_HALF_WINDOW;
    c->kappa_max_1_m = 0.0;
    for (size_t j = 0; j < c->n; ++j) {
        const size_t a = j >= w ? j - w : 0, b = j + w < c->n ? j + w : c->n - 1;
        c->kappa_1_m[j] = (c->psi_rad[b] - c->psi_rad[a]) / ((double)(b - a) * ds);
        c->kappa_max_1_m = fmax(c->kappa_max_1_m, fabs(c->kappa_1_m[j]));
    }
}

/* The vehicle starts at the origin heading along +x (every course): the polyline is moved and
 * turned so that its first point is the origin and its first segment points along +x. Without
 * it a file starting elsewhere ran beside its path until the time limit. */
static void to_course_frame(double *x, double *y, size_t m)
{
    const double x0 = x[0], y0 = y[0];
    const double psi0 = atan2(y[1] - y0, x[1] - x0), c = cos(psi0), s = sin(psi0);
    for (size_t j = 0; j < m; ++j) {
        const double dx = x[j] - x0, dy = y[j] - y0;
        x[j] = c * dx + s * dy;
        y[j] = -s * dx + c * dy;
    }
}

/* A polyline that turns by more than 90 degrees within the 1 m curvature window doubles back
 * on itself (a hairpin drawn as one corner, or a path that reverses): pure pursuit cannot
 * follow it and the run would only end at the time limit. Such a file is refused, naming the
 * waypoint nearest to the turn; a right angle (exactly 90 degrees) passes. */
static vds_status check_turns(jr_ctx *jc, vds_course *c, const double *x, const double *y,
                              size_t m)
{
    const double window_m = 2.0 * COURSE_KAPPA_HALF_WINDOW * c->ds_m; /* resample()'s */
    const double limit_1_m = 0.5 * PI / window_m + 1e-9;
    if (!(c->kappa_max_1_m > limit_1_m))
        return VDS_OK;
    size_t j_max = 0;
    for (size_t j = 0; j < c->n; ++j)
        if (fabs(c->kappa_1_m[j]) > fabs(c->kappa_1_m[j_max]))
            j_max = j;
    size_t j_end = j_max; /* the middle of a plateau of windows that all hold the turn */
    while (j_end + 1 < c->n && fabs(c->kappa_1_m[j_end + 1]) >= fabs(c->kappa_1_m[j_max]) - 1e-9)
        ++j_end;
    const double s_turn_m = c->s0_m + 0.5 * (double)(j_max + j_end) * c->ds_m;
    size_t k_near = 0; /* the waypoint nearest along the path */
    double s_k = 0.0, best = fabs(s_turn_m);
    for (size_t k = 1; k < m; ++k) {
        s_k += hypot(x[k] - x[k - 1], y[k] - y[k - 1]);
        if (fabs(s_k - s_turn_m) < best) {
            best = fabs(s_k - s_turn_m);
            k_near = k;
        }
    }
    char p[64];
    snprintf(p, sizeof p, "waypoints[%zu]", k_near);
    jr_fail(jc, p, "the path turns by %.0f degrees within %g m here; allowed: at most 90 degrees "
                   "(a path that doubles back cannot be followed: round the turn with more points)",
            fabs(c->kappa_1_m[j_max]) * window_m * 180.0 / PI, window_m);
    vds_course_free(c);
    return VDS_ERR_INPUT;
}

static vds_status from_waypoints(jr_ctx *jc, const cJSON *arr, double length_m, double margin_m,
                                 vds_course *c)
{
    double *x = malloc(COURSE_MAX_POINTS * sizeof(double));
    double *y = malloc(COURSE_MAX_POINTS * sizeof(double));
    size_t m = 0;
    vds_status st = VDS_ERR_NOMEM;
    if (x && y) {
        st = VDS_ERR_INPUT;
        if (read_pairs(jc, arr, "waypoints", "x_m", "y_m", -VDS_COURSE_MAX_M, VDS_COURSE_MAX_M,
                       -VDS_COURSE_MAX_M, VDS_COURSE_MAX_M, 2, x, y, &m)) {
            int ok = 1;
            /* at least 0.1 m apart, up to rounding: 0.2 -> 0.3 is 0.09999999999999998 m */
            for (size_t j = 1; ok && j < m; ++j)
                if (!(hypot(x[j] - x[j - 1], y[j] - y[j - 1]) >= COURSE_MIN_SPACING_M - 1e-9)) {
                    char p[64];
                    snprintf(p, sizeof p, "waypoints[%zu]", j);
                    jr_fail(jc, p, "is %.9g m from the previous point; allowed: at least %g m",
                            hypot(x[j] - x[j - 1], y[j] - y[j - 1]), COURSE_MIN_SPACING_M);
                    ok = 0;
                }
            if (ok && (st = course_alloc(c, length_m, margin_m)) == VDS_OK) {
                to_course_frame(x, y, m);
                resample(c, x, y, m);
                st = check_turns(jc, c, x, y, m);
            }
        }
    }
    free(x);
    free(y);
    return st;
}

vds_status vds_course_parse(const char *json, const char *source, double length_m,
                            double margin_m, vds_course *c, char *err)
{
    char spare[VDS_ERRMSG_LEN];
    if (!err)
        err = spare;
    if (!c || !json || !source) {
        snprintf(err, VDS_ERRMSG_LEN, "vds_course_parse: the %s is NULL",
                 !c ? "course" : !json ? "text" : "source");
        if (c)
            memset(c, 0, sizeof *c);
        return VDS_ERR_INVALID;
    }
    memset(c, 0, sizeof *c);
    if (!(length_m > 0.0) || !(length_m <= VDS_COURSE_MAX_M) || !(margin_m >= 0.0) ||
        !(margin_m <= VDS_COURSE_MAX_M)) {
        snprintf(err, VDS_ERRMSG_LEN, "course length %g m, margin %g m: out of range; allowed: "
                 "0 < length <= %g, 0 <= margin <= %g", length_m, margin_m, VDS_COURSE_MAX_M,
                 VDS_COURSE_MAX_M);
        return VDS_ERR_CONFIG;
    }
    jr_ctx jc;
    jr_init(&jc, source, err);
    cJSON *root;
    vds_status st = jr_parse(&jc, json, strlen(json), &root); /* strict: no repeated keys */
    if (st != VDS_OK)
        return st;
    st = VDS_ERR_INPUT;
    static const char *const keys[] = {"name", "curvature", "waypoints", NULL};
    if (!cJSON_IsObject(root)) {
        jr_fail(&jc, "", "the course must be a JSON object {name, curvature | waypoints}");
    } else if (jr_known_keys(&jc, root, "", keys) &&
               jr_name(&jc, root, "", "name", 0, "course", JR_TITLE, c->name, sizeof c->name)) {
        const cJSON *curv = cJSON_GetObjectItemCaseSensitive(root, "curvature");
        const cJSON *wp = cJSON_GetObjectItemCaseSensitive(root, "waypoints");
        if ((curv != NULL) == (wp != NULL))
            jr_fail(&jc, "", "needs exactly one of 'curvature' and 'waypoints'");
        else
            st = curv ? from_curvature(&jc, curv, length_m, margin_m, c)
                      : from_waypoints(&jc, wp, length_m, margin_m, c);
    }
    cJSON_Delete(root);
    c->kind = VDS_COURSE_FILE;
    if (st != VDS_OK) {
        char name[64];
        memcpy(name, c->name, sizeof name);
        vds_course_free(c);
        memcpy(c->name, name, sizeof name);
    }
    return st;
}
