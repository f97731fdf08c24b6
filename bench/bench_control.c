/*
 * Benchmark of one control step of the estimated VDS (results in docs/benchmarks.md and
 * docs/estimation.md). Not a test: run by hand,
 *   build-rel/bench/bench_control [SECONDS] [SEED]
 * SECONDS simulated seconds (default 250: 25 000 control steps), SEED the terrain's (default 1).
 *
 * The loop of examples/vehicle_computer.c on the paper-4x4-ev vehicle (n = 4) and on
 * data/example-6x6.json (n = 6) when it is readable: encoder-rate samples (1 kHz) from a
 * stand-in bus whose wheels follow the commanded speeds over the nsl terrain (each wheel's
 * mu_px, k and radius at its own position, the speed varying by 5 % over 2 s), the estimator
 * every sample, the controller (ratio-sum, and power at 50 kW for paper-4x4-ev, 100 kW for
 * example-6x6, whose wheels need about 122 kW at their speed: 50 kW is infeasible there) every
 * 10th.
 * Timed with clock_gettime (the timer's own cost, the median of empty readings, subtracted):
 *   estimator: one vds_estimator_update;
 *   control step: the estimator update of that sample + vds_estimate_to_input +
 *     vds_controller_update (the optimizer, warm from the previous step).
 * Reported: median, p99, p99.9 and the worst; the 16 slowest control steps are re-timed
 * (best of 5, from copies of the estimator and controller made before the step: both are
 * plain caller-owned structs) so that an interrupt of the operating system is not reported
 * as the algorithm's worst case. One core.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "vds/controller.h"
#include "vds/drive.h"
#include "vds/estimator.h"
#include "vds/optimize.h"
#include "vds/terrain.h"
#include "vds/vehicle.h"
#include "vds/vehicle_file.h"

#define DT_S 0.001
#define CONTROL_EVERY 10
#define TWO_PI 6.283185307179586
#define WORST 16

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

static double quantile_sorted(const double *v, size_t n, double q)
{
    size_t k = (size_t)(q * (double)(n - 1) + 0.5);
    return v[k < n ? k : n - 1];
}

static double timer_cost_ns(void)
{
    double d[1001];
    for (size_t k = 0; k < 1001; ++k) {
        const double t0 = now_ns();
        d[k] = now_ns() - t0;
    }
    qsort(d, 1001, sizeof d[0], cmp_double);
    return d[500];
}

/* The stand-in bus over a sampled terrain. */
typedef struct {
    const vds_vehicle_spec *spec;
    const vds_terrain *ter;
    double V_m_s, x_m;
    double theta[VDS_MAX_WHEELS], omega_rad_s[VDS_MAX_WHEELS];
    double V_hist[VDS_EST_MAX_DELAY];
    long step;
    int ground_delay;
} bus;

static void read_sensors(bus *b, vds_sensor_sample *z)
{
    const vds_vehicle_spec *spec = b->spec;
    memset(z, 0, sizeof *z);
    const double t = (double)b->step * DT_S, V_prev = b->V_m_s;
    b->V_m_s = 4.0 * (1.0 + 0.05 * sin(TWO_PI * t / 2.0));
    b->x_m += b->V_m_s * DT_S;
    z->a_x_m_s2 = (b->V_m_s - V_prev) / DT_S;
    for (size_t i = 0; i < spec->model.n; ++i) {
        const size_t axle = (size_t)(spec->info[i].axle - 1); /* axles count from 1 */
        const double x = b->x_m + spec->geometry.axle_x_m[spec->geometry.n_axles - 1] -
                         spec->geometry.axle_x_m[axle];
        size_t j = (size_t)(x / b->ter->dx_m);
        if (j >= b->ter->n_points)
            j = b->ter->n_points - 1;
        const size_t at = i * b->ter->n_points + j;
        const double mu = b->ter->mu_px[at], k = b->ter->k[at];
        const double r = spec->model.wheel[i].r0_m * b->ter->r_factor[at];
        const double s = 1.0 - b->V_m_s / (b->omega_rad_s[i] * r);
        const double R_z = spec->model.wheel[i].traction.R_z_N;
        const double F = mu * R_z * (s >= 0.0 ? 1.0 - exp(-k * s) : -(1.0 - exp(k * s)));
        b->theta[i] += b->omega_rad_s[i] * DT_S;
        z->counts[i] = floor(b->theta[i] * spec->sensors.encoder_counts_per_rev / TWO_PI);
        z->torque_N_m[i] = r * F;
    }
    b->V_hist[b->step % VDS_EST_MAX_DELAY] = b->V_m_s;
    if (b->step >= b->ground_delay && b->step % 100 == 0) {
        z->ground_valid = 1;
        z->ground_speed_m_s = b->V_hist[(b->step - b->ground_delay) % VDS_EST_MAX_DELAY];
    }
    ++b->step;
}

typedef struct {
    double ns;
    vds_estimator est;
    vds_controller ctrl;
    vds_sensor_sample z;
    double power_W;
} snapshot;

/* One control step, as timed. */
static void control_step(vds_estimator *est, vds_controller *ctrl, const vds_sensor_sample *z,
                         double omega0, double power_W, vds_controller_output *out)
{
    vds_estimate e;
    vds_controller_input in;
    vds_estimator_update(est, z, &e);
    vds_estimate_to_input(est, &e, omega0, &in);
    in.power_W = power_W;
    vds_controller_update(ctrl, &in, out);
}

static void report(const char *what, double *v, size_t n)
{
    qsort(v, n, sizeof *v, cmp_double);
    printf("  %-34s median %7.2f  p99 %7.2f  p99.9 %7.2f  worst %7.2f us  (%zu calls)\n", what,
           1e-3 * quantile_sorted(v, n, 0.5), 1e-3 * quantile_sorted(v, n, 0.99),
           1e-3 * quantile_sorted(v, n, 0.999), 1e-3 * v[n - 1], n);
}

static int run(const char *label, const vds_vehicle_spec *spec, vds_normalization norm,
               double power_W, double seconds, unsigned long seed, double tc)
{
    vds_terrain_spec ts;
    vds_terrain ter;
    if (vds_terrain_preset("nsl", &ts) != 0 ||
        vds_terrain_generate(&ts, spec, 4.5 * seconds + 20.0, 0.02, seed, &ter) != 0) {
        fprintf(stderr, "bench_control: %s: no terrain\n", label);
        return 1;
    }
    static vds_estimator est;
    static vds_controller ctrl;
    vds_estimator_params ep;
    vds_opt_problem prob;
    if (vds_estimator_params_default(spec, DT_S, &ep) != VDS_OK ||
        vds_estimator_init(&est, spec, &ep, 4.0) != VDS_OK ||
        vds_opt_problem_for_vehicle(spec, norm, &prob) != VDS_OK) {
        fprintf(stderr, "bench_control: %s: the estimator refused the vehicle\n", label);
        return 1;
    }
    if (norm == VDS_NORM_POWER)
        prob.power_W = 0.0; /* the budget per step */
    if (vds_controller_init(&ctrl, &spec->model, &prob) != VDS_OK)
        return 1;
    bus b = {.spec = spec, .ter = &ter, .V_m_s = 4.0, .ground_delay = 100};
    for (size_t i = 0; i < spec->model.n; ++i)
        b.omega_rad_s[i] = 4.0 / (spec->model.wheel[i].r0_m * 0.9);
    const long steps = lround(seconds / DT_S);
    const size_t n_ctrl = (size_t)(steps / CONTROL_EVERY);
    double *t_est = malloc((size_t)steps * sizeof *t_est), *t_ctrl = malloc(n_ctrl * sizeof *t_ctrl);
    snapshot *worst = calloc(WORST, sizeof *worst), *snap = malloc(sizeof *snap);
    if (!t_est || !t_ctrl || !worst || !snap)
        return 1;
    size_t ne = 0, nc = 0;
    unsigned long held = 0;
    vds_status first_held = VDS_OK;
    vds_controller_output out;
    const double p = norm == VDS_NORM_POWER ? power_W : 0.0;
    for (long j = 1; j <= steps; ++j) {
        vds_sensor_sample z;
        read_sensors(&b, &z);
        if (j % CONTROL_EVERY != 0) {
            vds_estimate e;
            const double t0 = now_ns();
            vds_estimator_update(&est, &z, &e);
            t_est[ne++] = now_ns() - t0 - tc;
            continue;
        }
        snap->est = est;
        snap->ctrl = ctrl;
        snap->z = z;
        snap->power_W = p;
        const double t0 = now_ns();
        control_step(&est, &ctrl, &z, spec->model.omega0_rad_s, p, &out);
        snap->ns = now_ns() - t0 - tc;
        t_ctrl[nc++] = snap->ns;
        if (out.held && held++ == 0)
            first_held = out.status;
        size_t lo = 0; /* keep the WORST slowest */
        for (size_t k = 1; k < WORST; ++k)
            if (worst[k].ns < worst[lo].ns)
                lo = k;
        if (snap->ns > worst[lo].ns)
            worst[lo] = *snap;
        for (size_t i = 0; i < spec->model.n; ++i)
            b.omega_rad_s[i] = out.omega_rad_s[i];
    }
    /* the slowest, re-timed: best of 5 from their snapshots */
    double retimed[WORST], first = 0.0;
    for (size_t k = 0; k < WORST; ++k) {
        double best = HUGE_VAL;
        for (int r = 0; r < 5; ++r) {
            *snap = worst[k];
            vds_controller_output o;
            const double t0 = now_ns();
            control_step(&snap->est, &snap->ctrl, &snap->z, spec->model.omega0_rad_s,
                         snap->power_W, &o);
            best = fmin(best, now_ns() - t0 - tc);
        }
        retimed[k] = best;
        first = fmax(first, worst[k].ns);
    }
    qsort(retimed, WORST, sizeof retimed[0], cmp_double);
    char budget[32] = "";
    if (norm == VDS_NORM_POWER)
        snprintf(budget, sizeof budget, " %.0f kW", 1e-3 * power_W);
    printf("%s, n = %zu, %s%s: %zu control steps, %lu held%s%s%s\n", label, spec->model.n,
           norm == VDS_NORM_POWER ? "power" : "ratio-sum", budget,
           nc, held, held ? " (the first: " : "", held ? vds_status_word(first_held) : "", held ? ")" : "");
    report("estimator update", t_est, ne);
    report("control step (estimator + optimizer)", t_ctrl, nc);
    printf("  the %d slowest control steps re-timed (best of 5): %.2f .. %.2f us (first timing "
           "up to %.2f us)\n", WORST, 1e-3 * retimed[0], 1e-3 * retimed[WORST - 1], 1e-3 * first);
    free(t_est);
    free(t_ctrl);
    free(worst);
    free(snap);
    vds_terrain_free(&ter);
    return 0;
}

int main(int argc, char **argv)
{
    const double seconds = argc > 1 ? atof(argv[1]) : 250.0;
    const unsigned long seed = argc > 2 ? strtoul(argv[2], NULL, 10) : 1ul;
    if (!(seconds >= 1.0 && seconds <= 1e5)) {
        fprintf(stderr, "usage: bench_control [SECONDS (1 to 1e5)] [SEED]\n");
        return 1;
    }
    const double tc = timer_cost_ns();
    printf("bench_control: %.0f s simulated per row, seed %lu, timer cost %.0f ns subtracted\n",
           seconds, seed, tc);
    vds_vehicle_spec ev, raw, six;
    if (vds_vehicle_preset("paper-4x4-ev", &ev) != VDS_OK)
        return 1;
    int code = run("paper-4x4-ev", &ev, VDS_NORM_RATIO_SUM, 0.0, seconds, seed, tc) ||
               run("paper-4x4-ev", &ev, VDS_NORM_POWER, 50000.0, seconds, seed, tc);
    char err[VDS_ERRMSG_LEN];
    if (vds_vehicle_read_file(VDS_SOURCE_DIR "/data/example-6x6.json", &raw, err) == VDS_OK &&
        vds_drive_prepare_vehicle(&raw, 1, &six, err) == VDS_OK) /* reference dynamics */
        code = code || run("example-6x6", &six, VDS_NORM_RATIO_SUM, 0.0, seconds, seed, tc) ||
               run("example-6x6", &six, VDS_NORM_POWER, 100000.0, seconds, seed, tc);
    else
        printf("example-6x6 not read: %s\n", err);
    return code;
}
