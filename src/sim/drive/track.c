/* The terrain along each wheel's track (drive_track.h). */
#include "vds/drive_track.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* One process against its quantity's range [lo, hi] (docs/terrain-file.md); 0 and a message if
 * it leaves it. */
static int check_process(const vds_process *q, const char *name, double lo, double hi,
                         const char *terrain, char *err)
{
    const char *bad = NULL;
    double value = q->mean;
    if (q->kind != VDS_PROCESS_CONSTANT && q->kind != VDS_PROCESS_GAUSS_MARKOV) {
        snprintf(err, VDS_ERRMSG_LEN, "terrain %.63s: %s: process kind %d; allowed: %d (constant), "
                 "%d (gauss-markov)", terrain, name, (int)q->kind, VDS_PROCESS_CONSTANT,
                 VDS_PROCESS_GAUSS_MARKOV);
        return 0;
    }
    if (!(q->mean >= lo && q->mean <= hi)) {
        bad = q->kind == VDS_PROCESS_CONSTANT ? "value" : "mean";
    } else if (q->kind == VDS_PROCESS_GAUSS_MARKOV) {
        if (!(q->std >= 0.0 && q->std <= hi - lo))
            bad = "std", value = q->std;
        else if (!(q->correlation_length_m >= 1e-3 && q->correlation_length_m <= 1e6))
            bad = "correlation_length_m", value = q->correlation_length_m;
        else if (!(q->min >= lo && q->min <= q->mean))
            bad = "min", value = q->min;
        else if (!(q->max >= q->mean && q->max <= hi))
            bad = "max", value = q->max;
    }
    if (bad) {
        snprintf(err, VDS_ERRMSG_LEN, "terrain %.63s: field '%s.%s': value %.6g; allowed: the ranges "
                 "of docs/terrain-file.md (values %g to %g)", terrain, name, bad, value, lo, hi);
        return 0;
    }
    if (q->n_patches > VDS_MAX_PATCHES) {
        snprintf(err, VDS_ERRMSG_LEN, "terrain %.63s: %s: %zu patches; allowed: at most %d", terrain,
                 name, q->n_patches, VDS_MAX_PATCHES);
        return 0;
    }
    for (size_t k = 0; k < q->n_patches; ++k) {
        const vds_patch *p = &q->patch[k];
        if (!(p->value >= lo && p->value <= hi) || !(p->from_m >= -1e9) || !(p->to_m <= 1e9) ||
            !(p->to_m > p->from_m)) {
            snprintf(err, VDS_ERRMSG_LEN, "terrain %.63s: field '%s.patches[%zu]': value %.6g on "
                     "[%.6g, %.6g) m; allowed: values %g to %g, -1e9 <= from_m < to_m <= 1e9",
                     terrain, name, k, p->value, p->from_m, p->to_m, lo, hi);
            return 0;
        }
    }
    return 1;
}

vds_status vds_track_check_spec(const vds_terrain_spec *spec, const vds_vehicle_spec *veh,
                                char *err)
{
    char spare[VDS_ERRMSG_LEN];
    if (!err)
        err = spare;
    if (!spec || !veh) {
        snprintf(err, VDS_ERRMSG_LEN, "vds_track_check_spec: the %s is NULL", spec ? "vehicle" : "terrain");
        return VDS_ERR_INVALID;
    }
    const char *name = spec->name;
    char own[64];
    snprintf(own, sizeof own, "%.63s", name);
    if ((spec->has_k != 0 && spec->has_k != 1) ||
        (spec->rear_in_front_track != 0 && spec->rear_in_front_track != 1)) {
        snprintf(err, VDS_ERRMSG_LEN, "terrain %s: has_k %d, rear_in_front_track %d; allowed: 0 or 1",
                 own, spec->has_k, spec->rear_in_front_track);
        return VDS_ERR_INVALID;
    }
    if (!check_process(&spec->mu_px, "mu_px", 1e-3, 5.0, own, err) ||
        !check_process(&spec->radius, "radius_factor", 0.5, 2.0, own, err) ||
        (spec->has_k && !check_process(&spec->k, "k", 0.01, 1000.0, own, err)))
        return VDS_ERR_INVALID;
    if (spec->rear_in_front_track && !(veh->geometry.wheelbase_m > 0.0)) {
        snprintf(err, VDS_ERRMSG_LEN, "terrain %s: rear_in_front_track needs the vehicle's "
                 "geometry.wheelbase_m", own);
        return VDS_ERR_INVALID;
    }
    return VDS_OK;
}

static int is_uniform(const vds_terrain_spec *s)
{
    const vds_process *q[3] = {&s->mu_px, &s->radius, &s->k};
    for (int j = 0; j < (s->has_k ? 3 : 2); ++j)
        if (q[j]->kind != VDS_PROCESS_CONSTANT || q[j]->n_patches > 0)
            return 0;
    return 1;
}

void vds_track_uniform_spec(const vds_terrain_spec *spec, const vds_vehicle_spec *veh,
                            vds_terrain_spec *u)
{
    (void)veh;
    if (!spec || !u)
        return;
    *u = *spec;
    u->mu_px = vds_process_constant(fmin(fmax(spec->mu_px.mean, spec->mu_px.min), spec->mu_px.max));
    u->radius = vds_process_constant(fmin(fmax(spec->radius.mean, spec->radius.min), spec->radius.max));
    if (spec->has_k)
        u->k = vds_process_constant(fmin(fmax(spec->k.mean, spec->k.min), spec->k.max));
    u->rear_in_front_track = 0;
}

vds_status vds_track_init(vds_track *t, const vds_terrain_spec *spec, const vds_vehicle_spec *veh,
                          double g_min, double g_max, double dx, unsigned long seed)
{
    if (!t)
        return VDS_ERR_INVALID;
    memset(t, 0, sizeof *t);
    if (!veh || veh->model.n < 1 || veh->model.n > VDS_MAX_WHEELS ||
        vds_track_check_spec(spec, veh, NULL) != VDS_OK)
        return VDS_ERR_INVALID;
    for (size_t i = 0; i < veh->model.n; ++i)
        if (veh->info[i].axle < 1 || veh->info[i].axle > VDS_MAX_AXLES)
            return VDS_ERR_INVALID;
    t->n_wheels = veh->model.n;
    t->spec = *spec;
    t->g0_m = g_min;
    for (size_t i = 0; i < t->n_wheels; ++i) {
        t->k_vehicle[i] = veh->model.wheel[i].traction.k;
        t->leader[i] = -1;
        if (spec->rear_in_front_track && veh->info[i].axle >= 2)
            t->leader[i] = vds_vehicle_wheel_at(veh, 1, veh->info[i].side);
    }
    t->has_patches = spec->mu_px.n_patches > 0 || spec->radius.n_patches > 0 ||
                     (spec->has_k && spec->k.n_patches > 0);
    t->uniform = is_uniform(spec);
    if (t->uniform)
        return VDS_OK;
    if (!(dx > 0.0) || !(g_max - g_min >= 2.0 * dx) || !isfinite(g_max - g_min))
        return VDS_ERR_INVALID;
    vds_terrain_spec random = *spec; /* the random parts only: patches are applied by place */
    random.mu_px.n_patches = random.radius.n_patches = random.k.n_patches = 0;
    random.rear_in_front_track = 0;
    if (vds_terrain_generate(&random, veh, g_max - g_min, dx, seed, &t->grid) != 0)
        return VDS_ERR_NOMEM;
    return VDS_OK;
}

void vds_track_free(vds_track *t)
{
    if (!t)
        return;
    vds_terrain_free(&t->grid);
    for (size_t i = 0; i < VDS_MAX_WHEELS; ++i) {
        free(t->hist[i].p);
        free(t->hist[i].g);
        t->hist[i].p = t->hist[i].g = NULL;
    }
}

int vds_track_needs_course(const vds_track *t)
{
    if (!t)
        return 0;
    if (t->has_patches)
        return 1;
    for (size_t i = 0; i < t->n_wheels; ++i)
        if (t->leader[i] >= 0)
            return 1;
    return 0;
}

vds_status vds_track_record(vds_track *t, size_t wheel, double p, double g)
{
    if (!t || wheel >= t->n_wheels || !isfinite(p) || !isfinite(g))
        return VDS_ERR_INVALID;
    vds_track_history *h = &t->hist[wheel];
    if (h->n > 0 && !(p > h->p[h->n - 1] + 0.005))
        return VDS_OK; /* keep the history increasing in p */
    if (h->n == h->cap) {
        const size_t cap = h->cap ? 2 * h->cap : 4096;
        double *np = realloc(h->p, cap * sizeof(double));
        if (!np)
            return VDS_ERR_NOMEM;
        h->p = np;
        double *ng = realloc(h->g, cap * sizeof(double));
        if (!ng)
            return VDS_ERR_NOMEM;
        h->g = ng;
        h->cap = cap;
    }
    h->p[h->n] = p;
    h->g[h->n] = g;
    ++h->n;
    return VDS_OK;
}

/* The leader's ground coordinate where it was at course coordinate p. */
static double leader_ground(vds_track *t, size_t follower, size_t leader, double p)
{
    const vds_track_history *h = &t->hist[leader];
    if (h->n == 0)
        return p;
    if (p <= h->p[0])
        return h->g[0] - (h->p[0] - p);
    if (p >= h->p[h->n - 1])
        return h->g[h->n - 1] + (p - h->p[h->n - 1]);
    size_t j = t->cursor[follower];
    if (j >= h->n - 1)
        j = h->n - 2;
    while (j + 1 < h->n - 1 && h->p[j + 1] <= p)
        ++j;
    while (j > 0 && h->p[j] > p)
        --j;
    t->cursor[follower] = j;
    const double f = (p - h->p[j]) / (h->p[j + 1] - h->p[j]);
    return h->g[j] + f * (h->g[j + 1] - h->g[j]);
}

static double grid_value(vds_track *t, const double *rows, size_t wheel, double g)
{
    const size_t n = t->grid.n_points;
    double u = (g - t->g0_m) / t->grid.dx_m;
    if (u < 0.0 || u > (double)(n - 1)) {
        ++t->beyond_grid;
        u = fmax(0.0, fmin((double)(n - 1), u));
    }
    size_t j = (size_t)u;
    if (j >= n - 1)
        j = n - 2;
    const double f = u - (double)j;
    const double *row = rows + wheel * n;
    return row[j] + f * (row[j + 1] - row[j]);
}

/* The value of a patch of process q at course coordinate p for wheel i (or its leader). */
static int patched(const vds_process *q, size_t i, int leader, double p, double *value)
{
    int hit = 0;
    for (size_t k = 0; k < q->n_patches; ++k) {
        const vds_patch *pa = &q->patch[k];
        const int mine = (pa->wheel_mask >> i) & 1u;
        const int track = leader >= 0 && ((pa->wheel_mask >> leader) & 1u);
        if ((mine || track) && p >= pa->from_m && p < pa->to_m) {
            *value = pa->value; /* the last listed patch wins, as in vds_terrain_generate */
            hit = 1;
        }
    }
    return hit;
}

void vds_track_sample(vds_track *t, size_t i, double g, double p, double *mu, double *rf,
                      double *k)
{
    if (!mu || !rf || !k)
        return;
    if (!t || i >= t->n_wheels) {
        *mu = *rf = *k = NAN;
        return;
    }
    const vds_terrain_spec *s = &t->spec;
    if (t->uniform) {
        *mu = s->mu_px.mean;
        *rf = s->radius.mean;
        *k = s->has_k ? s->k.mean : t->k_vehicle[i];
        return;
    }
    const int lead = t->leader[i];
    size_t row = i;
    if (lead >= 0) {
        g = leader_ground(t, i, (size_t)lead, p);
        row = (size_t)lead;
    }
    *mu = grid_value(t, t->grid.mu_px, row, g);
    *rf = grid_value(t, t->grid.r_factor, row, g);
    *k = grid_value(t, t->grid.k, row, g);
    if (t->has_patches) {
        patched(&s->mu_px, i, lead, p, mu);
        patched(&s->radius, i, lead, p, rf);
        if (s->has_k)
            patched(&s->k, i, lead, p, k);
    }
}
