/* The terrain along each wheel's track (drive_track.h). */
#include "vds/drive_track.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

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
    memset(t, 0, sizeof *t);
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
    if (!(g_max > g_min) || !(dx > 0.0))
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
    vds_terrain_free(&t->grid);
    for (size_t i = 0; i < VDS_MAX_WHEELS; ++i) {
        free(t->hist[i].p);
        free(t->hist[i].g);
        t->hist[i].p = t->hist[i].g = NULL;
    }
}

int vds_track_needs_course(const vds_track *t)
{
    if (t->has_patches)
        return 1;
    for (size_t i = 0; i < t->n_wheels; ++i)
        if (t->leader[i] >= 0)
            return 1;
    return 0;
}

vds_status vds_track_record(vds_track *t, size_t wheel, double p, double g)
{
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
