#include "vds/sweep.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include <gsl/gsl_roots.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../io/json_read.h"

vds_sweep vds_sweep_paper(const vds_vehicle_spec *spec, vds_sweep_case which)
{
    const double u_fd = spec->model.u_fd;
    vds_sweep sw = {which, 0.1 * u_fd, 2.0 * u_fd, 2.1 * u_fd, {1u << 0, 1u << 1}};
    return sw;
}

/* The axles that carry wheels, as bits (a - 1). */
static unsigned wheel_axles(const vds_vehicle_spec *spec)
{
    unsigned m = 0;
    for (size_t i = 0; i < spec->model.n; ++i)
        if (spec->info[i].axle >= 1 && spec->info[i].axle <= 32)
            m |= 1u << (spec->info[i].axle - 1);
    return m;
}

int vds_sweep_check_groups(const vds_vehicle_spec *spec, const vds_sweep *sw)
{
    if (!spec || !sw)
        return -1;
    const unsigned have = wheel_axles(spec);
    const unsigned a = sw->group[0], b = sw->group[1];
    return a && b && !(a & b) && (a & have) == a && (b & have) == b ? 0 : -1;
}

unsigned vds_sweep_held_axles(const vds_vehicle_spec *spec, const vds_sweep *sw)
{
    return wheel_axles(spec) & ~(sw->group[0] | sw->group[1]);
}

const char *vds_axle_list(unsigned axles, char *buf, size_t cap)
{
    size_t len = 0;
    buf[0] = '\0';
    for (int a = 1; a <= 32 && len < cap; ++a)
        if ((axles >> (a - 1)) & 1u)
            len += (size_t)snprintf(buf + len, cap - len, "%s%d", len ? ", " : "", a);
    if (!buf[0])
        snprintf(buf, cap, "none");
    return buf;
}

/* One group of --axles: comma-separated axle numbers into *mask; -1 with a message. */
static int parse_group(const char *text, size_t len, int n_axles, unsigned *mask, int which,
                       char *err, size_t cap)
{
    *mask = 0;
    size_t k = 0;
    while (k <= len) {
        size_t end = k;
        while (end < len && text[end] != ',')
            ++end;
        char item[16];
        const size_t il = end - k;
        if (il == 0 || il >= sizeof item) {
            snprintf(err, cap, "group %d has an empty or overlong item", which);
            return -1;
        }
        memcpy(item, text + k, il);
        item[il] = '\0';
        int digits = 1;
        for (size_t c = 0; c < il; ++c)
            digits &= item[c] >= '0' && item[c] <= '9';
        char *stop = NULL;
        const long a = digits ? strtol(item, &stop, 10) : 0;
        if (!digits || *stop != '\0' || a < 1 || a > n_axles) {
            char shown[160];
            jr_escape_source(shown, sizeof shown, item); /* control characters as '?' */
            snprintf(err, cap, "group %d: '%s' is not an axle of the vehicle (whole numbers 1 to %d)",
                     which, shown, n_axles);
            return -1;
        }
        if (*mask & (1u << (a - 1))) {
            snprintf(err, cap, "group %d names axle %ld twice", which, a);
            return -1;
        }
        *mask |= 1u << (a - 1);
        k = end + 1;
    }
    return 0;
}

int vds_sweep_parse_groups(const char *text, int n_axles, unsigned group[2], char *err,
                           size_t cap)
{
    const char *colon = text ? strchr(text, ':') : NULL;
    if (!text || !colon || strchr(colon + 1, ':')) {
        snprintf(err, cap, "not two groups A[,A...]:B[,B...] of axle numbers (e.g. 1:2 or 1,2:3,4)");
        return -1;
    }
    if (n_axles < 2 || n_axles > 32) {
        snprintf(err, cap, "the vehicle has %d axles; two groups need at least 2", n_axles);
        return -1;
    }
    unsigned g[2];
    if (parse_group(text, (size_t)(colon - text), n_axles, &g[0], 1, err, cap) != 0 ||
        parse_group(colon + 1, strlen(colon + 1), n_axles, &g[1], 2, err, cap) != 0)
        return -1;
    if (g[0] & g[1]) {
        char list[128];
        snprintf(err, cap, "axles %s are in both groups; each axle in at most one",
                 vds_axle_list(g[0] & g[1], list, sizeof list));
        return -1;
    }
    group[0] = g[0];
    group[1] = g[1];
    return 0;
}

int vds_sweep_check_axles(const vds_vehicle_spec *spec)
{
    int has1 = 0, has2 = 0;
    for (size_t i = 0; i < spec->model.n; ++i) {
        has1 |= spec->info[i].axle == 1;
        has2 |= spec->info[i].axle == 2;
    }
    return has1 && has2 ? 0 : -1;
}

void vds_sweep_axle_ratios(const vds_sweep *sw, double u_fd, double p, double *u1, double *u2)
{
    switch (sw->which) {
    case VDS_CASE_I: *u1 = p; *u2 = u_fd; break;
    case VDS_CASE_II: *u1 = u_fd; *u2 = p; break;
    case VDS_CASE_III: *u1 = p; *u2 = sw->ratio_sum - p; break;
    }
}

static int in_group(unsigned mask, int axle)
{
    return axle >= 1 && axle <= 32 && ((mask >> (axle - 1)) & 1u);
}

void vds_sweep_ratios(const vds_sweep *sw, const vds_vehicle_spec *spec, double p, double *u)
{
    double u1 = 0.0, u2 = 0.0;
    vds_sweep_axle_ratios(sw, spec->model.u_fd, p, &u1, &u2);
    for (size_t i = 0; i < spec->model.n; ++i) {
        const int a = spec->info[i].axle;
        u[i] = in_group(sw->group[0], a) ? u1 : in_group(sw->group[1], a) ? u2 : spec->model.u_fd;
    }
}

vds_axle_values vds_axle_summary(const vds_vehicle_spec *spec, const vds_state *st, int axle)
{
    return axle >= 1 && axle <= 32 ? vds_group_summary(spec, st, 1u << (axle - 1))
                                   : (vds_axle_values){0.0, 0.0, 0.0};
}

vds_axle_values vds_group_summary(const vds_vehicle_spec *spec, const vds_state *st,
                                  unsigned axles)
{
    vds_axle_values v = {0.0, 0.0, 0.0};
    int count = 0;
    for (size_t i = 0; i < spec->model.n; ++i)
        if (in_group(axles, spec->info[i].axle)) {
            v.m_H += st->m_H[i];
            v.s += st->s[i];
            v.F_x_N += st->F_x_N[i];
            ++count;
        }
    if (count) {
        v.m_H /= count;
        v.s /= count;
    }
    return v;
}

typedef struct {
    const vds_vehicle_spec *spec;
    const vds_sweep *sw;
    int axle;
    vds_status status;
} sweep_fn_ctx;

vds_status vds_sweep_evaluate(const vds_vehicle_spec *spec, const vds_sweep *sw, double p,
                              vds_state *st)
{
    double u[VDS_MAX_WHEELS];
    vds_sweep_ratios(sw, spec, p, u);
    return vds_evaluate(&spec->model, u, NULL, st);
}

/* -eta_vmp for GSL's minimizer; an immobilized point counts as eta = 0. */
static double neg_eta(double p, void *params)
{
    sweep_fn_ctx *c = params;
    vds_state st;
    c->status = vds_sweep_evaluate(c->spec, c->sw, p, &st);
    return c->status == VDS_OK ? -st.eta_vmp : 0.0;
}

static double axle_force(double p, void *params)
{
    sweep_fn_ctx *c = params;
    vds_state st;
    c->status = vds_sweep_evaluate(c->spec, c->sw, p, &st);
    return vds_group_summary(c->spec, &st, c->sw->group[c->axle - 1]).F_x_N;
}

double vds_sweep_grid_point(const vds_sweep *sw, int k, int points)
{
    return sw->p_min + (sw->p_max - sw->p_min) * (double)k / (double)(points - 1);
}

vds_sweep_optimum vds_sweep_maximize(const vds_vehicle_spec *spec, const vds_sweep *sw,
                                     int points, double tol_p)
{
    vds_sweep_optimum o = {VDS_IMMOBILIZED, 0, 0, 0, 0, 0, 0, 0, 0};
    sweep_fn_ctx c = {spec, sw, 0, VDS_OK};
    if (points < 3)
        points = 3;
    int best = -1;
    double best_f = HUGE_VAL;
    vds_status any = VDS_IMMOBILIZED;
    for (int k = 0; k < points; ++k) {
        const double f = neg_eta(vds_sweep_grid_point(sw, k, points), &c);
        if (c.status == VDS_OK && f < best_f) {
            best_f = f;
            best = k;
        }
        if (c.status != VDS_OK)
            any = c.status;
    }
    if (best < 0) {
        o.status = any;
        return o;
    }
    double p = vds_sweep_grid_point(sw, best, points);
    if (best > 0 && best < points - 1) {
        gsl_min_fminimizer *m = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
        gsl_function F = {neg_eta, &c};
        double lo = vds_sweep_grid_point(sw, best - 1, points), hi = vds_sweep_grid_point(sw, best + 1, points);
        if (m && gsl_min_fminimizer_set_with_values(m, &F, p, best_f, lo, neg_eta(lo, &c), hi,
                                                    neg_eta(hi, &c)) == GSL_SUCCESS) {
            for (int it = 0; it < 200; ++it) {
                if (gsl_min_fminimizer_iterate(m) != GSL_SUCCESS)
                    break;
                lo = gsl_min_fminimizer_x_lower(m);
                hi = gsl_min_fminimizer_x_upper(m);
                if (gsl_min_test_interval(lo, hi, tol_p, 0.0) == GSL_SUCCESS)
                    break;
            }
            p = gsl_min_fminimizer_x_minimum(m);
        }
        gsl_min_fminimizer_free(m);
    } else {
        o.at_bound = 1;
    }
    vds_state st;
    o.status = vds_sweep_evaluate(spec, sw, p, &st);
    o.p = p;
    vds_sweep_axle_ratios(sw, spec->model.u_fd, p, &o.u1, &o.u2);
    o.eta_vmp = st.eta_vmp;
    o.s_dv = st.s_dv;
    o.s1 = vds_group_summary(spec, &st, sw->group[0]).s;
    o.s2 = vds_group_summary(spec, &st, sw->group[1]).s;
    return o;
}

int vds_sweep_zero_forces(const vds_vehicle_spec *spec, const vds_sweep *sw, int points,
                          double tol_p, vds_zero_force *out, int max_out)
{
    int found = 0;
    if (points < 2)
        points = 2;
    gsl_root_fsolver *solver = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    if (!solver)
        return 0;
    for (int axle = 1; axle <= 2; ++axle) {
        sweep_fn_ctx c = {spec, sw, axle, VDS_OK};
        gsl_function F = {axle_force, &c};
        double p_prev = vds_sweep_grid_point(sw, 0, points);
        double f_prev = axle_force(p_prev, &c);
        int ok_prev = c.status == VDS_OK;
        for (int k = 1; k < points; ++k) {
            const double p = vds_sweep_grid_point(sw, k, points);
            const double f = axle_force(p, &c);
            const int ok = c.status == VDS_OK;
            double root = NAN;
            if (ok && ok_prev && f == 0.0)
                root = p;
            else if (ok && ok_prev && f_prev != 0.0 && (f < 0.0) != (f_prev < 0.0) &&
                     gsl_root_fsolver_set(solver, &F, p_prev, p) == GSL_SUCCESS) {
                for (int it = 0; it < 200; ++it) {
                    if (gsl_root_fsolver_iterate(solver) != GSL_SUCCESS)
                        break;
                    if (gsl_root_test_interval(gsl_root_fsolver_x_lower(solver),
                                               gsl_root_fsolver_x_upper(solver), tol_p,
                                               0.0) == GSL_SUCCESS)
                        break;
                }
                root = gsl_root_fsolver_root(solver);
            }
            if (isfinite(root) && found < max_out) {
                out[found].group = axle;
                out[found].p = root;
                vds_sweep_axle_ratios(sw, spec->model.u_fd, root, &out[found].u1, &out[found].u2);
                ++found;
            }
            p_prev = p;
            f_prev = f;
            ok_prev = ok;
        }
    }
    gsl_root_fsolver_free(solver);
    return found;
}
