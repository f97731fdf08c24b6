#include "vds/terrain.h"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

vds_process vds_process_constant(double value)
{
    vds_process p;
    memset(&p, 0, sizeof p);
    p.kind = VDS_PROCESS_CONSTANT;
    p.mean = value;
    p.min = -HUGE_VAL;
    p.max = HUGE_VAL;
    p.correlation_length_m = 1.0;
    return p;
}

int vds_terrain_preset(const char *name, vds_terrain_spec *spec)
{
    if (strcmp(name, "nsl") != 0)
        return -1;
    memset(spec, 0, sizeof *spec);
    snprintf(spec->name, sizeof spec->name, "nsl");
    spec->mu_px.kind = VDS_PROCESS_GAUSS_MARKOV;
    spec->mu_px.mean = 0.5;
    spec->mu_px.std = 0.10;
    spec->mu_px.correlation_length_m = 1.0;
    spec->mu_px.min = 0.05;
    spec->mu_px.max = 1.0;
    spec->radius.kind = VDS_PROCESS_GAUSS_MARKOV;
    spec->radius.mean = 1.0;
    spec->radius.std = 0.01;
    spec->radius.correlation_length_m = 1.0;
    spec->radius.min = 0.9;
    spec->radius.max = 1.1;
    spec->has_k = 0;
    spec->rear_in_front_track = 0;
    return 0;
}

const char *vds_terrain_preset_names(void) { return "nsl"; }

/* splitmix64: seeds of the per-wheel, per-quantity streams from the run's seed. */
static uint64_t mix(uint64_t x)
{
    x += 0x9E3779B97F4A7C15ULL;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
    return x ^ (x >> 31);
}

/* Samples one process on m points x_j = x0 + j dx into out (random part only, no patches). */
static void sample_process(const vds_process *p, gsl_rng *rng, size_t m, double dx, double *out)
{
    if (p->kind == VDS_PROCESS_CONSTANT) {
        for (size_t j = 0; j < m; ++j)
            out[j] = p->mean;
        return;
    }
    const double rho = exp(-dx / p->correlation_length_m);
    const double innov = sqrt(-expm1(-2.0 * dx / p->correlation_length_m)); /* sqrt(1 - rho^2) */
    double z = gsl_ran_gaussian(rng, 1.0); /* stationary start */
    for (size_t j = 0; j < m; ++j) {
        if (j > 0)
            z = rho * z + innov * gsl_ran_gaussian(rng, 1.0);
        out[j] = fmin(fmax(p->mean + p->std * z, p->min), p->max);
    }
}

/* Patches of `wheel` and, for a wheel in another's track, of that track's leader. */
static void apply_patches(const vds_process *p, size_t wheel, long leader, double ground_offset_m,
                          size_t n, double dx, double *out)
{
    for (size_t q = 0; q < p->n_patches; ++q) {
        const vds_patch *pa = &p->patch[q];
        const int mine = (pa->wheel_mask >> wheel) & 1u;
        const int track = leader >= 0 && ((pa->wheel_mask >> leader) & 1u);
        if (!mine && !track)
            continue;
        for (size_t j = 0; j < n; ++j) {
            const double g = (double)j * dx - ground_offset_m; /* ground under the wheel */
            if (g >= pa->from_m && g < pa->to_m)
                out[j] = pa->value;
        }
    }
}

/* The first-axle wheel whose track wheel i follows (a wheel of a later axle on the same
 * side), or -1. */
static long leader_of(const vds_vehicle_spec *veh, size_t i)
{
    if (veh->info[i].axle <= 1)
        return -1;
    for (size_t j = 0; j < veh->model.n; ++j)
        if (veh->info[j].axle == 1 && veh->info[j].side == veh->info[i].side)
            return (long)j;
    return -1;
}

/* Grid points behind the first axle of wheel i's axle (its ground lags by this many steps). */
static size_t axle_lag(const vds_vehicle_spec *veh, size_t i, double dx_m)
{
    return (size_t)llround(veh->geometry.axle_x_m[veh->info[i].axle - 1] / dx_m);
}

int vds_terrain_generate(const vds_terrain_spec *spec, const vds_vehicle_spec *veh,
                         double distance_m, double dx_m, unsigned long seed, vds_terrain *out)
{
    if (!out)
        return -1;
    memset(out, 0, sizeof *out);
    if (!spec || !veh || !(distance_m > 0.0) || !(dx_m > 0.0) || !isfinite(distance_m) ||
        distance_m / dx_m > 1e8)
        return -1;
    const size_t nw = veh->model.n;
    const size_t n = (size_t)floor(distance_m / dx_m + 1e-9) + 1;
    /* every stream is sampled over lag_max extra points behind the start, so that a wheel in a
     * leading wheel's track sees that wheel's ground its axle distance later */
    size_t lag_max = 0;
    for (size_t i = 0; spec->rear_in_front_track && i < nw; ++i)
        if (axle_lag(veh, i, dx_m) > lag_max)
            lag_max = axle_lag(veh, i, dx_m);
    out->n_wheels = nw;
    out->n_points = n;
    out->dx_m = dx_m;
    out->mu_px = malloc(nw * n * sizeof(double));
    out->r_factor = malloc(nw * n * sizeof(double));
    out->k = malloc(nw * n * sizeof(double));
    double *tmp = malloc((n + lag_max) * sizeof(double));
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    if (!out->mu_px || !out->r_factor || !out->k || !tmp || !rng) {
        free(tmp);
        gsl_rng_free(rng);
        vds_terrain_free(out);
        return -1;
    }
    const vds_process *procs[3] = {&spec->mu_px, &spec->radius, spec->has_k ? &spec->k : NULL};
    double *dest[3] = {out->mu_px, out->r_factor, out->k};
    for (size_t q = 0; q < 3; ++q) {
        for (size_t i = 0; i < nw; ++i) {
            double *row = dest[q] + i * n;
            if (!procs[q]) { /* k from the vehicle */
                for (size_t j = 0; j < n; ++j)
                    row[j] = veh->model.wheel[i].traction.k;
                continue;
            }
            const long lead = spec->rear_in_front_track ? leader_of(veh, i) : -1;
            const size_t src = lead >= 0 ? (size_t)lead : i;
            /* the stream of the wheel whose ground this is */
            gsl_rng_set(rng, (unsigned long)(mix(mix((uint64_t)seed) ^ (src * 3u + q)) >> 32));
            sample_process(procs[q], rng, n + lag_max, dx_m, tmp);
            /* tmp[p] is the ground at (p - lag_max) dx: a wheel lag points behind the first
             * axle, in the leader's track, is at x_j on ground x_j - lag dx */
            const size_t lag = lead >= 0 ? axle_lag(veh, i, dx_m) : 0;
            memcpy(row, tmp + lag_max - lag, n * sizeof(double));
            const double offset = veh->geometry.axle_x_m[veh->info[i].axle - 1];
            apply_patches(procs[q], i, lead, offset, n, dx_m, row);
        }
    }
    free(tmp);
    gsl_rng_free(rng);
    return 0;
}

void vds_terrain_free(vds_terrain *t)
{
    free(t->mu_px);
    free(t->r_factor);
    free(t->k);
    t->mu_px = t->r_factor = t->k = NULL;
}
