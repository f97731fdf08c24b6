/* Course tables, projection and look-up (drive_course.h). */
#include "vds/drive_course.h"

#include "vds/vehicle_file.h" /* VDS_INPUT_FILE_MAX_BYTES */

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../../io/decimal.h"
#include "../../io/input_file.h"
#include "../../io/json_read.h"
#include "drive_impl.h"

void vds_course_free(vds_course *c)
{
    if (!c)
        return;
    free(c->x_m);
    free(c->y_m);
    free(c->psi_rad);
    free(c->kappa_1_m);
    c->x_m = c->y_m = c->psi_rad = c->kappa_1_m = NULL;
    c->n = 0;
}

vds_status course_alloc(vds_course *c, double length_m, double margin_m)
{
    c->length_m = length_m;
    c->ds_m = VDS_COURSE_DS_M;
    c->s0_m = -VDS_COURSE_LEAD_M;
    c->n = (size_t)ceil((length_m + margin_m + VDS_COURSE_LEAD_M) / c->ds_m) + 2;
    c->x_m = malloc(c->n * sizeof(double));
    c->y_m = malloc(c->n * sizeof(double));
    c->psi_rad = malloc(c->n * sizeof(double));
    c->kappa_1_m = malloc(c->n * sizeof(double));
    if (!c->x_m || !c->y_m || !c->psi_rad || !c->kappa_1_m) {
        vds_course_free(c);
        return VDS_ERR_NOMEM;
    }
    return VDS_OK;
}

void course_integrate(vds_course *c, double (*kappa)(const void *ctx, double s), const void *ctx)
{
    /* index of s = 0 */
    const size_t j0 = (size_t)llround(-c->s0_m / c->ds_m);
    for (size_t j = 0; j <= j0; ++j) { /* straight lead-in behind the start */
        const double s = -(double)(j0 - j) * c->ds_m;
        c->x_m[j] = s;
        c->y_m[j] = 0.0;
        c->psi_rad[j] = 0.0;
        c->kappa_1_m[j] = j == j0 ? kappa(ctx, 0.0) : 0.0; /* the start is on the course */
    }
    c->kappa_max_1_m = fabs(c->kappa_1_m[j0]);
    for (size_t j = j0 + 1; j < c->n; ++j) {
        const double s = (double)(j - j0) * c->ds_m;
        const double k = kappa(ctx, s - 0.5 * c->ds_m); /* mid-step curvature */
        const double psi0 = c->psi_rad[j - 1], psi1 = psi0 + k * c->ds_m;
        if (fabs(k) * c->ds_m > 1e-9) { /* exact arc */
            c->x_m[j] = c->x_m[j - 1] + (sin(psi1) - sin(psi0)) / k;
            c->y_m[j] = c->y_m[j - 1] - (cos(psi1) - cos(psi0)) / k;
        } else {
            c->x_m[j] = c->x_m[j - 1] + c->ds_m * cos(0.5 * (psi0 + psi1));
            c->y_m[j] = c->y_m[j - 1] + c->ds_m * sin(0.5 * (psi0 + psi1));
        }
        c->psi_rad[j] = psi1;
        c->kappa_1_m[j] = kappa(ctx, s);
        c->kappa_max_1_m = fmax(c->kappa_max_1_m, fabs(c->kappa_1_m[j]));
    }
}

static double kappa_zero(const void *ctx, double s)
{
    (void)ctx;
    (void)s;
    return 0.0;
}

static double kappa_circle(const void *ctx, double s)
{
    (void)s;
    return 1.0 / *(const double *)ctx;
}

vds_status vds_course_make(const char *text, double length_m, double margin_m, vds_course *c,
                           char *err)
{
    char spare[VDS_ERRMSG_LEN];
    if (!err)
        err = spare;
    if (!c || !text) {
        snprintf(err, VDS_ERRMSG_LEN, "vds_course_make: the %s is NULL", c ? "course text" : "course");
        if (c)
            memset(c, 0, sizeof *c);
        return VDS_ERR_INVALID;
    }
    memset(c, 0, sizeof *c);
    if (!(length_m > 0.0) || !(length_m <= VDS_COURSE_MAX_M)) {
        snprintf(err, VDS_ERRMSG_LEN, "course length %g m is out of range; allowed: 0 < length <= %g",
                 length_m, VDS_COURSE_MAX_M);
        return VDS_ERR_CONFIG;
    }
    if (!(margin_m >= 0.0) || !(margin_m <= VDS_COURSE_MAX_M)) {
        snprintf(err, VDS_ERRMSG_LEN, "course margin %g m is out of range; allowed: 0 <= margin <= %g",
                 margin_m, VDS_COURSE_MAX_M);
        return VDS_ERR_CONFIG;
    }
    if (strcmp(text, "straight") == 0) {
        c->kind = VDS_COURSE_STRAIGHT;
        snprintf(c->name, sizeof c->name, "straight");
        const vds_status st = course_alloc(c, length_m, margin_m);
        if (st == VDS_OK)
            course_integrate(c, kappa_zero, NULL);
        return st;
    }
    if (strncmp(text, "circle:", 7) == 0) {
        char *end;
        /* a plain unsigned decimal only: no blanks, sign, hex or "inf" that strtod would take */
        const char *digits = text + 7;
        const int decimal = digits[0] != '+' && digits[0] != '-' && decimal_syntax(digits);
        const double R = strtod(digits, &end);
        if (!decimal || end == digits || *end != '\0' || !(R >= 2.0 && R <= 1e6)) {
            char shown[64];
            jr_escape_source(shown, sizeof shown, text); /* control characters as '?' */
            snprintf(err, VDS_ERRMSG_LEN, "course '%s': the radius must be a number of metres, "
                                          "2 <= R <= 1e6", shown);
            return VDS_ERR_CONFIG;
        }
        c->kind = VDS_COURSE_CIRCLE;
        c->radius_m = R;
        snprintf(c->name, sizeof c->name, "circle:%g", R);
        const vds_status st = course_alloc(c, length_m, margin_m);
        if (st == VDS_OK)
            course_integrate(c, kappa_circle, &c->radius_m);
        return st;
    }
    char *json;
    size_t len;
    vds_status st = input_file_read(text, VDS_INPUT_FILE_MAX_BYTES, &json, &len, err);
    if (st != VDS_OK)
        return st; /* "PATH: cannot open the file: ..." (escaped) */
    if (strlen(json) != len) {
        char shown[256];
        jr_escape_source(shown, sizeof shown, text);
        snprintf(err, VDS_ERRMSG_LEN, "%s: holds a NUL byte; allowed: JSON text", shown);
        free(json);
        return VDS_ERR_INPUT;
    }
    st = vds_course_parse(json, text, length_m, margin_m, c, err);
    free(json);
    return st;
}

void vds_course_at(const vds_course *c, double s, double *x, double *y, double *psi, double *kappa)
{
    if (!c || c->n < 2 || !c->x_m || !c->y_m || !c->psi_rad || !c->kappa_1_m || !isfinite(s)) {
        double *out[4] = {x, y, psi, kappa};
        for (int k = 0; k < 4; ++k)
            if (out[k])
                *out[k] = NAN;
        return;
    }
    double u = (s - c->s0_m) / c->ds_m;
    u = fmax(0.0, fmin((double)(c->n - 1) - 1e-9, u));
    const size_t j = (size_t)u;
    const double f = u - (double)j;
    if (x)
        *x = c->x_m[j] + f * (c->x_m[j + 1] - c->x_m[j]);
    if (y)
        *y = c->y_m[j] + f * (c->y_m[j + 1] - c->y_m[j]);
    if (psi)
        *psi = c->psi_rad[j] + f * (c->psi_rad[j + 1] - c->psi_rad[j]);
    if (kappa)
        *kappa = c->kappa_1_m[j] + f * (c->kappa_1_m[j + 1] - c->kappa_1_m[j]);
}

static double dist2(const vds_course *c, size_t j, double x, double y)
{
    const double dx = x - c->x_m[j], dy = y - c->y_m[j];
    return dx * dx + dy * dy;
}

double vds_course_project(const vds_course *c, double x, double y, size_t *hint, double *offset)
{
    if (!c || !hint || !offset || c->n < 2 || !c->x_m || !c->y_m || !isfinite(x) || !isfinite(y)) {
        if (offset)
            *offset = NAN;
        return NAN;
    }
    size_t j = 0;
    if (*hint >= c->n) { /* whole table: the first place (lowest s) as near as the nearest
                           * within a table step (a circle's laps cover the same ground) */
        double best = HUGE_VAL;
        for (size_t k = 0; k < c->n; ++k)
            best = fmin(best, dist2(c, k, x, y));
        const double reach = (sqrt(best) + c->ds_m) * (sqrt(best) + c->ds_m);
        j = 0;
        while (j + 1 < c->n && dist2(c, j, x, y) > reach)
            ++j;
        *hint = j;
    }
    j = *hint; /* downhill from the hint (the path is locally the nearest) */
    {
        double d = dist2(c, j, x, y);
        for (int moved = 1; moved;) {
            moved = 0;
            if (j + 1 < c->n && dist2(c, j + 1, x, y) < d) {
                ++j;
                d = dist2(c, j, x, y);
                moved = 1;
            } else if (j > 0 && dist2(c, j - 1, x, y) < d) {
                --j;
                d = dist2(c, j, x, y);
                moved = 1;
            }
        }
    }
    *hint = j;
    /* project on the segment after or before j, whichever holds the foot point */
    size_t a = j + 1 < c->n ? j : j - 1;
    double ex = c->x_m[a + 1] - c->x_m[a], ey = c->y_m[a + 1] - c->y_m[a];
    double t = ((x - c->x_m[a]) * ex + (y - c->y_m[a]) * ey) / (ex * ex + ey * ey);
    if (t < 0.0 && a > 0) {
        --a;
        ex = c->x_m[a + 1] - c->x_m[a];
        ey = c->y_m[a + 1] - c->y_m[a];
        t = ((x - c->x_m[a]) * ex + (y - c->y_m[a]) * ey) / (ex * ex + ey * ey);
    }
    t = fmax(0.0, fmin(1.0, t));
    const double px = c->x_m[a] + t * ex, py = c->y_m[a] + t * ey;
    const double len = hypot(ex, ey);
    *offset = (ex * (y - py) - ey * (x - px)) / len; /* left of the path > 0 */
    return c->s0_m + ((double)a + t) * c->ds_m;
}
