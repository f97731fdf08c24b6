/*
 * Benchmark of the optimizer (issue 12; results in docs/benchmarks.md). Not a test: run by hand,
 *   build-rel/bench/bench_optimize [STEPS] [RANDOM] [NLOPT]
 * STEPS course steps per row (default 20000), RANDOM random problems per n and normalization
 * (default 100000), NLOPT NLopt steps per row (default 200). One core, clock_gettime around each
 * call with the timer's own cost (the median of empty readings) subtracted.
 *
 *  1. Course rows: the paper-4x4 vehicle (n = 4) and its axles repeated (n = 2, 8, 16) along a
 *     stochastic course (every wheel's mu_px and r0 random-walk around the nominal, 1 m
 *     correlation, 1 cm steps), default constraints. vds cold (no warm start) and warm (from the
 *     previous step); NLopt SLSQP with analytic gradients (tests/reference_nlopt.c) cold (from
 *     u = u_fd on the budget) and warm (from its previous step's solution), both to ftol_rel
 *     1e-12, timed inside nlopt_optimize only (not its object's creation, nor the reference's
 *     check of the answer: 5-17 % of the call at n = 2, under 3 % from n = 4); the accuracy is
 *     max(eta_vds - eta_NLopt) (positive: vds better). Ratios: warm to warm and cold to cold.
 *  2. The floor: a closed-form ratio-sum reference (the multiplier and slips of the
 *     no-bound-active case, and the state at them) timed on the same instances, n = 4 and 2.
 *  3. vds_evaluate (one Eq. 26 solve) on the course, n = 4 and 2 (at n = 2 the least any
 *     method that checks none's fastest ratios by the model pays).
 *  4. Worst cases: RANDOM random constrained problems per n = 2..16 and normalization (random
 *     vehicles, tight ratio bounds, torque, power and motor-speed limits): median, p99 and worst
 *     time, worst / median, and the work counter (law evaluations) median and worst.
 *  5. --allow-skid, the exact global (offline) path: per-step median, mean, p99 and work at
 *     n = 4, 8 on SKID_COURSES courses (seeds 1 ..), and the largest mean / median; a step's
 *     time is the least of SKID_RUNS runs of its course, and the work's mean / median (the
 *     deterministic measure) is printed too.
 * Each section draws from its own random stream (the course rows from the first seed).
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../tests/random_problem.h"
#include "../tests/reference_nlopt.h"
#include "vds/optimize.h"
#include "vds/vehicle.h"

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

/* q-quantile of v[0..n) (sorts v) */
static double quantile(double *v, size_t n, double q)
{
    qsort(v, n, sizeof *v, cmp_double);
    size_t k = (size_t)(q * (double)(n - 1) + 0.5);
    return v[k < n ? k : n - 1];
}

static double mean_of(const double *v, size_t n)
{
    double s = 0.0;
    for (size_t k = 0; k < n; ++k)
        s += v[k] / (double)n;
    return s;
}

static uint64_t rng_state = 0x9E3779B97F4A7C15ULL; /* tests/test_rng.h's generator */
static double uniform(void) { return test_uniform(&rng_state, 0.0, 1.0); }

static double timer_cost_ns;

static double elapsed(double t0) { return fmax(now_ns() - t0 - timer_cost_ns, 0.0); }

/* A course of `steps` vehicles: mu and r0 of each wheel random-walk around the nominal. */
static void make_course(const vds_vehicle *base, size_t steps, vds_vehicle *out)
{
    double z_mu[VDS_MAX_WHEELS] = {0}, z_r[VDS_MAX_WHEELS] = {0};
    const double rho = exp(-0.01 / 1.0);
    for (size_t k = 0; k < steps; ++k) {
        out[k] = *base;
        for (size_t i = 0; i < base->n; ++i) {
            const double g1 = sqrt(-2.0 * log(1.0 - uniform())) * cos(6.283185307179586 * uniform());
            const double g2 = sqrt(-2.0 * log(1.0 - uniform())) * cos(6.283185307179586 * uniform());
            z_mu[i] = rho * z_mu[i] + sqrt(1.0 - rho * rho) * g1;
            z_r[i] = rho * z_r[i] + sqrt(1.0 - rho * rho) * g2;
            out[k].wheel[i].traction.mu_px = fmin(fmax(base->wheel[i].traction.mu_px + 0.1 * z_mu[i], 0.2), 1.0);
            out[k].wheel[i].r0_m = base->wheel[i].r0_m * (1.0 + 0.01 * z_r[i]);
        }
    }
}

/* The paper's axles repeated to n wheels (n even), F_sum scaled with the wheel count. */
static vds_vehicle repeated(const vds_vehicle *v4, size_t n)
{
    vds_vehicle v = *v4;
    v.n = n;
    for (size_t i = 0; i < n; ++i)
        v.wheel[i] = v4->wheel[n == 2 ? 2 * i : i % 4];
    if (n == 2)
        for (size_t i = 0; i < 2; ++i) {
            v.wheel[i].traction.R_z_N *= 2.0;
            v.wheel[i].K_x_N *= 2.0;
        }
    v.F_sum_N = v4->F_sum_N * (n == 2 ? 1.0 : (double)n / 4.0);
    return v;
}

/* The closed-form floor: ratio-sum, no bound active (optimize.h's method, without checks). */
/* The no-bound-active ratio-sum optimum in closed form; returns 1 when it is the answer (every
 * slip in [0, s_max), every ratio within its bounds), 0 when a bound is active there. */
static int closed_form(const vds_vehicle *v, const vds_opt_problem *p, vds_state *st)
{
    double A = 0.0, B = 0.0, s[VDS_MAX_WHEELS], u[VDS_MAX_WHEELS], Phi = 0.0;
    for (size_t i = 0; i < v->n; ++i) {
        A += v->wheel[i].traction.mu_px * v->wheel[i].traction.R_z_N;
        B += v->wheel[i].r0_m / v->wheel[i].traction.k;
    }
    const double mu = -log((A - v->F_sum_N) / B);
    for (size_t i = 0; i < v->n; ++i) {
        const vds_wheel *w = &v->wheel[i];
        s[i] = (mu - log(w->r0_m) + log(w->traction.mu_px * w->traction.R_z_N * w->traction.k)) /
               w->traction.k;
        Phi -= w->r0_m * (1.0 - s[i]);
    }
    const double V = -v->omega0_rad_s * Phi / p->ratio_sum;
    int valid = 1;
    for (size_t i = 0; i < v->n; ++i) {
        u[i] = v->omega0_rad_s * v->wheel[i].r0_m * (1.0 - s[i]) / V;
        valid &= s[i] >= 0.0 && s[i] < p->s_max && u[i] >= p->u_min[i] && u[i] <= p->u_max[i];
    }
    vds_state_at_speed(v, u, V, st);
    return valid;
}

/* NLopt from `start` (n ratios; the budget's uniform point if NULL) to ftol_rel 1e-12. */
static ref_result nlopt_from(const vds_vehicle *v, const vds_opt_problem *p, const double *start)
{
    double x[VDS_MAX_WHEELS];
    for (size_t i = 0; i < v->n; ++i)
        x[i] = start ? start[i]
               : p->norm == VDS_NORM_RATIO_SUM ? p->ratio_sum / (double)v->n
               : p->norm == VDS_NORM_MEAN_SPEED ? (double)v->n / p->inv_ratio_sum
                                                : v->u_fd;
    return ref_optimize(v, p, x, 1, 1e-9, 1e-12, 5000);
}

static void course_rows(size_t steps, size_t nl_steps, vds_vehicle *course, double *t, double *t2)
{
    vds_vehicle_spec spec;
    vds_vehicle_preset("paper-4x4", &spec);
    static const size_t sizes[] = {2, 4, 8, 16};
    const vds_normalization norms[] = {VDS_NORM_RATIO_SUM, VDS_NORM_MEAN_SPEED, VDS_NORM_POWER,
                                       VDS_NORM_NONE};
    printf("\n1. Course, default constraints (%zu steps per row; NLopt: %zu steps)\n", steps,
           nl_steps);
    printf("%-10s %2s  %9s %9s %9s  %10s %10s  %7s %7s  %9s\n", "norm", "n", "cold med",
           "warm med", "warm p99", "NLopt cold", "NLopt warm", "cold x", "warm x", "eta gap");
    volatile double sink = 0.0;
    for (size_t si = 0; si < 4; ++si) {
        const vds_vehicle base = repeated(&spec.model, sizes[si]);
        make_course(&base, steps, course);
        for (size_t ni = 0; ni < 4; ++ni) {
            vds_opt_problem p;
            vds_opt_problem_default(&base, norms[ni], &p);
            vds_opt_result r;
            for (size_t k = 0; k < steps; ++k) {
                const double t0 = now_ns();
                vds_optimize(&course[k], &p, NULL, &r);
                t[k] = elapsed(t0);
                sink += r.state.eta_vmp;
            }
            const double cold = quantile(t, steps, 0.5);
            vds_opt_warm warm;
            memset(&warm, 0, sizeof warm);
            for (size_t k = 0; k < steps; ++k) {
                const double t0 = now_ns();
                vds_optimize(&course[k], &p, &warm, &r);
                t[k] = elapsed(t0);
                sink += r.state.eta_vmp;
            }
            const double warm_med = quantile(t, steps, 0.5), warm_p99 = quantile(t, steps, 0.99);
            double gap = -HUGE_VAL, prev[VDS_MAX_WHEELS];
            size_t m = 0;
            for (size_t k = 0; k < nl_steps && k < steps; ++k, ++m) {
                vds_optimize(&course[k], &p, NULL, &r);
                /* the peer's time: inside nlopt_optimize only (its object's creation and
                 * configuration, and the reference's check of the answer, are not counted) */
                const ref_result c = nlopt_from(&course[k], &p, NULL);
                t[m] = fmax(c.optimize_ns - timer_cost_ns, 0.0);
                const ref_result w = nlopt_from(&course[k], &p, k > 0 ? prev : NULL);
                t2[m] = fmax(w.optimize_ns - timer_cost_ns, 0.0);
                memcpy(prev, w.ok ? w.u : c.u, sizeof prev);
                if (c.ok && r.status == VDS_OK)
                    gap = fmax(gap, r.state.eta_vmp - c.eta_vmp);
                if (w.ok && r.status == VDS_OK)
                    gap = fmax(gap, r.state.eta_vmp - w.eta_vmp);
            }
            const double nl_cold = quantile(t, m, 0.5), nl_warm = quantile(t2, m, 0.5);
            printf("%-10s %2zu  %7.3fus %7.3fus %7.3fus  %8.1fus %8.1fus  %6.0fx %6.0fx  %9.2g\n",
                   vds_normalization_name(p.norm), base.n, cold * 1e-3, warm_med * 1e-3,
                   warm_p99 * 1e-3, nl_cold * 1e-3, nl_warm * 1e-3, nl_cold / cold,
                   nl_warm / warm_med, gap);
        }
    }
    (void)sink;
}

static void floor_rows(size_t steps, vds_vehicle *course, double *t, double *t2)
{
    vds_vehicle_spec spec;
    vds_vehicle_preset("paper-4x4", &spec);
    static const size_t sizes[] = {4, 2};
    double eval_med[2], eval_p99[2];
    for (size_t si = 0; si < 2; ++si) {
        const vds_vehicle base = repeated(&spec.model, sizes[si]);
        make_course(&base, steps, course);
        vds_opt_problem p;
        vds_opt_problem_default(&base, VDS_NORM_RATIO_SUM, &p);
        vds_opt_result r;
        vds_state st;
        vds_opt_warm warm;
        memset(&warm, 0, sizeof warm);
        double worst = 0.0;
        size_t valid = 0;
        for (size_t k = 0; k < steps; ++k) {
            double t0 = now_ns();
            const int ok = closed_form(&course[k], &p, &st);
            t[k] = elapsed(t0);
            t0 = now_ns();
            vds_optimize(&course[k], &p, &warm, &r);
            t2[k] = elapsed(t0);
            if (ok) { /* where no bound is active, the two must agree */
                worst = fmax(worst, fabs(r.state.eta_vmp - st.eta_vmp));
                ++valid;
            }
        }
        const double ref = quantile(t, steps, 0.5), vds = quantile(t2, steps, 0.5);
        printf("%s The floor, ratio-sum, n = %zu, warm: closed-form reference %.3f us, vds %.3f "
               "us (%.2fx); on the %zu of %zu steps without an active bound, max |eta_vds - "
               "eta_reference| = %.2g\n", si ? "  " : "\n2.", base.n, ref * 1e-3, vds * 1e-3,
               vds / ref, valid, steps, worst);
        const double u[VDS_MAX_WHEELS] = {4.3, 4.3, 4.3, 4.3};
        for (size_t k = 0; k < steps; ++k) {
            const double t0 = now_ns();
            vds_evaluate(&course[k], u, NULL, &st);
            t[k] = elapsed(t0);
        }
        eval_med[si] = quantile(t, steps, 0.5);
        eval_p99[si] = quantile(t, steps, 0.99);
    }
    for (size_t si = 0; si < 2; ++si) /* after both floors: each section under its number */
        printf("%s vds_evaluate, n = %zu (one Eq. 26 solve and the state): median %.3f us, p99 "
               "%.3f us\n", si ? "  " : "3.", sizes[si], eval_med[si] * 1e-3,
               eval_p99[si] * 1e-3);
}

/* A random vehicle and constrained problem (tests/random_problem.h), from the bench's stream. */
static void random_problem(size_t n, vds_normalization norm, vds_vehicle *v, vds_opt_problem *p)
{
    test_random_problem(&rng_state, n, norm, v, p);
}

#define RETIME 16 /* the slowest instances of a row, and the most work, timed again (best of 5) */

/* Worst cases. One call's time can include the machine's own interruptions (another process
 * preempting this one for milliseconds): the slowest RETIME instances of each row by the first
 * timing, and the RETIME with the most work (the interruptions can crowd the slowest calls out
 * of the first set), are timed again, best of 5 interleaved rounds, and "worst" is the largest
 * of those; "raw worst" is the first timing. */
/* Keeps (v, p) among the RETIME instances of key[0..RETIME) with the largest key (their
 * copies in sv, sp): it replaces the smallest if value exceeds it. */
static void keep_largest(double *key, vds_vehicle *sv, vds_opt_problem *sp, double value,
                         const vds_vehicle *v, const vds_opt_problem *p)
{
    int low = 0;
    for (int q = 1; q < RETIME; ++q)
        if (key[q] < key[low])
            low = q;
    if (value > key[low]) {
        key[low] = value;
        sv[low] = *v;
        sp[low] = *p;
    }
}

static void worst_rows(size_t count, double *t, double *work)
{
    const vds_normalization norms[] = {VDS_NORM_RATIO_SUM, VDS_NORM_MEAN_SPEED, VDS_NORM_POWER,
                                       VDS_NORM_NONE};
    printf("\n4. Worst cases: %zu random constrained problems per row, cold calls\n", count);
    printf("%-10s %2s  %9s %9s %10s %10s %9s  %8s %8s  %6s\n", "norm", "n", "median", "p99",
           "worst", "raw worst", "worst/med", "work med", "work max", "ok");
    static vds_vehicle slow_v[2 * RETIME]; /* [0, RETIME): by time; [RETIME, 2 RETIME): work */
    static vds_opt_problem slow_p[2 * RETIME];
    double slow_key[2 * RETIME]; /* time [ns] for the first RETIME, work for the rest */
    vds_vehicle v;
    vds_opt_problem p;
    vds_opt_result r;
    for (size_t ni = 0; ni < 4; ++ni)
        for (size_t n = 2; n <= 16; ++n) {
            size_t ok = 0;
            for (int q = 0; q < 2 * RETIME; ++q)
                slow_key[q] = -1.0;
            for (size_t k = 0; k < count; ++k) {
                random_problem(n, norms[ni], &v, &p);
                if (p.norm == VDS_NORM_POWER && !(p.power_W > 0.0))
                    p.power_W = v.F_sum_N * v.omega0_rad_s * v.wheel[0].r0_m / v.u_fd;
                const double t0 = now_ns();
                const vds_status st = vds_optimize(&v, &p, NULL, &r);
                t[k] = elapsed(t0);
                work[k] = (double)r.iterations;
                ok += st == VDS_OK;
                keep_largest(slow_key, slow_v, slow_p, t[k], &v, &p); /* the RETIME slowest */
                keep_largest(slow_key + RETIME, slow_v + RETIME, slow_p + RETIME, work[k], &v,
                             &p); /* and the RETIME with the most work */
            }
            /* best of 5 interleaved rounds, each timing every kept instance once: five timings
             * in a row could all fall in one slow phase of the machine (measured: the same
             * mean-speed problem at n = 2, 486 law evaluations, 16.2 us in one run and 13.1-13.2
             * us in two others) */
            double best[2 * RETIME], worst = 0.0;
            for (int q = 0; q < 2 * RETIME; ++q)
                best[q] = HUGE_VAL;
            for (int rep = 0; rep < 5; ++rep)
                for (int q = 0; q < 2 * RETIME; ++q) {
                    if (slow_key[q] < 0.0)
                        continue; /* fewer instances than RETIME */
                    const double t0 = now_ns();
                    vds_optimize(&slow_v[q], &slow_p[q], NULL, &r);
                    best[q] = fmin(best[q], elapsed(t0));
                }
            for (int q = 0; q < 2 * RETIME; ++q)
                if (slow_key[q] >= 0.0)
                    worst = fmax(worst, best[q]);
            const double med = quantile(t, count, 0.5), p99 = quantile(t, count, 0.99);
            const double raw = quantile(t, count, 1.0);
            const double wmed = quantile(work, count, 0.5), wmax = quantile(work, count, 1.0);
            printf("%-10s %2zu  %7.2fus %7.2fus %8.2fus %8.2fus %9.1f  %8.0f %8.0f  %5.1f%%\n",
                   vds_normalization_name(norms[ni]), n, med * 1e-3, p99 * 1e-3, worst * 1e-3,
                   raw * 1e-3, worst / med, wmed, wmax, 100.0 * (double)ok / (double)count);
        }
}

#define SKID_COURSES 6 /* courses of the skid rows, seeds 1 .. SKID_COURSES */
#define SKID_RUNS 3    /* runs of each course: a step's time is its least */

static void skid_rows(vds_vehicle *course, double *t, double *work)
{
    vds_vehicle_spec spec;
    vds_vehicle_preset("paper-4x4", &spec);
    const size_t steps = 300;
    const vds_normalization norms[] = {VDS_NORM_RATIO_SUM, VDS_NORM_MEAN_SPEED, VDS_NORM_POWER};
    printf("\n5. --allow-skid (exact global solve, offline path), %zu course steps, warm, on %d "
           "courses (seeds 1 .. %d, tests/test_rng.h's test_seed); a step's time the least of "
           "%d runs of its course; w m/med: the work's mean / median\n", steps, SKID_COURSES,
           SKID_COURSES, SKID_RUNS);
    printf("%-10s %2s %4s  %10s %10s %6s %10s  %10s %10s %7s  %s\n", "norm", "n", "seed", "median",
           "mean", "mean/med", "p99", "work mean", "work max", "w m/med", "budget reached");
    for (size_t si = 0; si < 2; ++si) {
        const vds_vehicle base = repeated(&spec.model, si ? 8 : 4);
        for (size_t ni = 0; ni < 3; ++ni) {
            double worst_ratio = 0.0, med_lo = HUGE_VAL, med_hi = 0.0;
            for (int seed = 1; seed <= SKID_COURSES; ++seed) {
                rng_state = test_seed((uint64_t)seed); /* each course its own stream */
                make_course(&base, steps, course);
                vds_opt_problem p;
                vds_opt_problem_default(&base, norms[ni], &p);
                p.no_skid = 0;
                /* SKID_RUNS runs of the course, each step's time the least over them: one
                 * timing per step moved the mean / median by the machine's phases (a phase
                 * that changes within a course moves the mean and not the median); the work,
                 * the same in every run, is the deterministic measure */
                size_t budget = 0;
                for (int run = 0; run < SKID_RUNS; ++run) {
                    vds_opt_warm warm;
                    memset(&warm, 0, sizeof warm);
                    vds_opt_result r;
                    for (size_t k = 0; k < steps; ++k) {
                        const double t0 = now_ns();
                        const vds_status st = vds_optimize(&course[k], &p, &warm, &r);
                        const double e = elapsed(t0);
                        t[k] = run == 0 ? e : fmin(t[k], e);
                        if (run == 0) {
                            budget += st == VDS_BUDGET_REACHED;
                            work[k] = (double)r.iterations;
                        }
                    }
                }
                const double mean = mean_of(t, steps), wmean = mean_of(work, steps);
                const double med = quantile(t, steps, 0.5), p99 = quantile(t, steps, 0.99);
                worst_ratio = fmax(worst_ratio, mean / med);
                med_lo = fmin(med_lo, med);
                med_hi = fmax(med_hi, med);
                const double wmax = quantile(work, steps, 1.0), wmed = quantile(work, steps, 0.5);
                printf("%-10s %2zu %4d  %8.1fus %8.1fus %6.2fx %8.1fus  "
                       "%10.0f %10.0f %6.2fx  %zu\n",
                       vds_normalization_name(p.norm), base.n, seed, med * 1e-3, mean * 1e-3,
                       mean / med, p99 * 1e-3, wmean, wmax, wmean / wmed, budget);
            }
            printf("%-10s %2zu  all:  medians %.1f-%.1f us, mean / median at most %.2fx\n",
                   vds_normalization_name(norms[ni]), base.n, med_lo * 1e-3, med_hi * 1e-3,
                   worst_ratio);
        }
    }
}

int main(int argc, char **argv)
{
    const size_t steps = argc > 1 ? (size_t)atol(argv[1]) : 20000;
    const size_t random = argc > 2 ? (size_t)atol(argv[2]) : 100000;
    const size_t nl_steps = argc > 3 ? (size_t)atol(argv[3]) : 200;
    size_t cap = steps > random ? steps : random;
    if (cap < 10000)
        cap = 10000;
    vds_vehicle *course = malloc((steps > 300 ? steps : 300) * sizeof *course);
    double *t = malloc(cap * sizeof *t), *t2 = malloc(cap * sizeof *t2);
    if (!course || !t || !t2)
        return 1;
    for (size_t k = 0; k < 10000; ++k) { /* the timer's own cost */
        const double t0 = now_ns();
        t[k] = now_ns() - t0;
    }
    timer_cost_ns = quantile(t, 10000, 0.5);
    printf("vds optimizer benchmark (timer cost %.0f ns, subtracted)\n", timer_cost_ns);
    /* each section its own stream, so that a section's rows do not move when another changes */
    course_rows(steps, nl_steps, course, t, t2);
    rng_state = 0x5EC7102ULL;
    floor_rows(steps, course, t, t2);
    rng_state = 0x5EC7104ULL;
    worst_rows(random, t, t2);
    skid_rows(course, t, t2);
    free(course);
    free(t);
    free(t2);
    return 0;
}
