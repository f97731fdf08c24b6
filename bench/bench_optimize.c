/*
 * Benchmark of vds_optimize against NLopt's SLSQP on the same instances.
 * Not a test: run by hand (build/bench/bench_optimize), results in docs/benchmarks.md.
 *
 * Instances: the paper-4x4 vehicle (n = 4) and an 8x8 made of four such axles (n = 8), with
 * every wheel's mu_px and r0 varying as along a stochastic course (a random walk around the
 * nominal values), default constraints (ratio bounds 0.1..2 u_fd, no skid).
 * cold: every call from scratch; warm: each call warm-started from the previous step.
 * NLopt: SLSQP from u = u_fd scaled onto the normalization, ftol_rel 1e-12, finite-difference
 * gradients through vds_evaluate (tests/reference_nlopt.c); its accuracy is reported as the
 * largest eta_vds - eta_nlopt.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../tests/reference_nlopt.h"
#include "vds/optimize.h"
#include "vds/vehicle_file.h"

static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double quantile(double *v, size_t n, double q)
{
    qsort(v, n, sizeof *v, cmp_double);
    size_t k = (size_t)(q * (double)(n - 1) + 0.5);
    return v[k < n ? k : n - 1];
}

static unsigned long long rng_state = 0x9E3779B97F4A7C15ULL;
static double uniform(void)
{
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    return (double)((rng_state * 2685821657736338717ULL) >> 11) / 9007199254740992.0;
}

/* A course of `steps` vehicles: mu and r0 of each wheel random-walk around the nominal. */
static void make_course(const vds_vehicle *base, size_t steps, vds_vehicle *out)
{
    double z_mu[VDS_MAX_WHEELS] = {0}, z_r[VDS_MAX_WHEELS] = {0};
    const double rho = exp(-0.01 / 1.0); /* 1 cm steps, 1 m correlation length */
    for (size_t k = 0; k < steps; ++k) {
        out[k] = *base;
        for (size_t i = 0; i < base->n; ++i) {
            const double g1 = sqrt(-2.0 * log(1.0 - uniform())) * cos(6.283185307179586 * uniform());
            const double g2 = sqrt(-2.0 * log(1.0 - uniform())) * cos(6.283185307179586 * uniform());
            z_mu[i] = rho * z_mu[i] + sqrt(1.0 - rho * rho) * g1;
            z_r[i] = rho * z_r[i] + sqrt(1.0 - rho * rho) * g2;
            double mu = base->wheel[i].traction.mu_px + 0.1 * z_mu[i];
            out[k].wheel[i].traction.mu_px = fmin(fmax(mu, 0.2), 1.0);
            out[k].wheel[i].r0_m = base->wheel[i].r0_m * (1.0 + 0.01 * z_r[i]);
        }
    }
}

static vds_vehicle eight_by_eight(const vds_vehicle *v4)
{
    vds_vehicle v = *v4;
    v.n = 8;
    for (size_t i = 0; i < 8; ++i)
        v.wheel[i] = v4->wheel[i % 4];
    v.F_sum_N *= 2.0;
    return v;
}

int main(int argc, char **argv)
{
    const size_t steps = argc > 1 ? (size_t)atol(argv[1]) : 20000;
    const size_t nlopt_steps = argc > 2 ? (size_t)atol(argv[2]) : 200;
    vds_vehicle_spec spec;
    vds_vehicle_preset("paper-4x4", &spec);
    const vds_vehicle v4 = spec.model, v8 = eight_by_eight(&spec.model);
    vds_vehicle *course = malloc(steps * sizeof *course);
    double *t = malloc(steps * sizeof *t);
    if (!course || !t)
        return 1;
    printf("vds_optimize vs NLopt SLSQP, %zu steps per row (NLopt: first %zu steps)\n", steps,
           nlopt_steps);
    printf("%-11s %2s  %10s %10s  %10s %10s  %11s %11s  %9s  %10s\n", "norm", "n",
           "cold med", "cold p99", "warm med", "warm p99", "NLopt med", "NLopt p99",
           "ratio", "eta gap");
    const vds_normalization norms[] = {VDS_NORM_RATIO_SUM, VDS_NORM_MEAN_SPEED, VDS_NORM_POWER,
                                       VDS_NORM_NONE};
    volatile double sink = 0.0;
    for (int row = 0; row < 4; ++row) {
        /* rows 2, 3: --allow-skid, the exact global (offline) path, on fewer steps */
        const int vi = row % 2, skid = row / 2;
        const vds_vehicle *base = vi == 0 ? &v4 : &v8;
        const size_t n_steps = skid && steps > 300 ? 300 : steps;
        make_course(base, steps, course);
        if (row == 2)
            printf("--allow-skid (exact global solve), %zu steps per row\n", n_steps);
        for (size_t ni = 0; ni < 4; ++ni) {
            vds_opt_problem p;
            vds_opt_problem_default(base, norms[ni], &p);
            p.no_skid = !skid;
            vds_opt_result r;
            /* cold */
            for (size_t k = 0; k < n_steps; ++k) {
                const double t0 = now_ns();
                vds_optimize(&course[k], &p, NULL, &r);
                t[k] = now_ns() - t0;
                sink += r.state.eta_vmp;
            }
            const double cold_med = quantile(t, n_steps, 0.5), cold_p99 = quantile(t, n_steps, 0.99);
            /* warm */
            vds_opt_warm warm;
            memset(&warm, 0, sizeof warm);
            for (size_t k = 0; k < n_steps; ++k) {
                const double t0 = now_ns();
                vds_optimize(&course[k], &p, &warm, &r);
                t[k] = now_ns() - t0;
                sink += r.state.eta_vmp;
            }
            const double warm_med = quantile(t, n_steps, 0.5), warm_p99 = quantile(t, n_steps, 0.99);
            /* NLopt on the first nlopt_steps instances */
            double gap = -HUGE_VAL;
            size_t m = 0;
            for (size_t k = 0; k < nlopt_steps && k < n_steps; ++k) {
                vds_optimize(&course[k], &p, NULL, &r);
                double start[VDS_MAX_WHEELS];
                for (size_t i = 0; i < base->n; ++i)
                    start[i] = base->u_fd;
                if (p.norm == VDS_NORM_RATIO_SUM)
                    for (size_t i = 0; i < base->n; ++i)
                        start[i] = p.ratio_sum / (double)base->n;
                const double t0 = now_ns();
                const ref_result ref = ref_optimize(&course[k], &p, start, 1, 1e-9, 1e-12, 5000);
                t[m++] = now_ns() - t0;
                if (ref.ok && r.status == VDS_OK && r.state.eta_vmp - ref.eta_vmp > gap)
                    gap = r.state.eta_vmp - ref.eta_vmp;
            }
            const double nl_med = quantile(t, m, 0.5), nl_p99 = quantile(t, m, 0.99);
            printf("%-11s %2zu  %8.2fus %8.2fus  %8.2fus %8.2fus  %9.1fus %9.1fus  %8.0fx  %10.2g\n",
                   vds_normalization_name(p.norm), base->n, cold_med * 1e-3, cold_p99 * 1e-3,
                   warm_med * 1e-3, warm_p99 * 1e-3, nl_med * 1e-3, nl_p99 * 1e-3,
                   nl_med / warm_med, gap);
        }
    }
    printf("ratio = NLopt median / vds warm median; eta gap = max(eta_vds - eta_NLopt) "
           "(positive: vds better)\n");
    free(course);
    free(t);
    return sink == 12345.0;
}
