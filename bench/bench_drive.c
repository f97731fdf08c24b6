/*
 * Benchmark of vds drive against the quasi-static course in the same run: 1000 m of nsl
 * (paper-4x4-ev, fixed-omega0, dt 1 ms, seed 1) with every driveline, each on one core, beside
 * vds_simulate's 1000 m course in its default configuration (dx 0.02 m, its default drivelines). Prints per driveline the wall
 * time (best of 3), the simulated time, the real-time factor (simulated / wall) and the ratio to
 * the quasi-static course; then all drivelines together. Goals (issue 13): all drivelines
 * <= 30 x the quasi-static course, real-time factor >= 500 per driveline.
 * Not a test: run by hand (build-rel/bench/bench_drive), results in docs/benchmarks.md.
 */
#define _POSIX_C_SOURCE 200809L
#include <gsl/gsl_errno.h>
#include <stdio.h>
#include <time.h>

#include "vds/drive.h"
#include "vds/simulate.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(void)
{
    gsl_set_error_handler_off();
    vds_vehicle_spec preset, veh;
    vds_terrain_spec ter;
    char err[VDS_ERRMSG_LEN];
    vds_vehicle_preset("paper-4x4-ev", &preset);
    vds_terrain_preset("nsl", &ter);
    if (vds_drive_prepare_vehicle(&preset, 0, &veh, err) != VDS_OK) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    const int reps = 3;
    double t_qs = 1e30;
    for (int r = 0; r < reps; ++r) {
        vds_sim_config c = vds_sim_config_default();
        vds_sim_result res;
        const double t0 = now_s();
        vds_simulate(&veh, &ter, &c, &res);
        const double t = now_s() - t0;
        vds_sim_result_free(&res);
        t_qs = t < t_qs ? t : t_qs;
    }
    const vds_sim_config qs = vds_sim_config_default();
    printf("quasi-static vds_simulate, 1000 m, default drivelines (");
    for (int d = 0; d < VDS_N_DRIVELINES; ++d)
        if ((qs.drivelines >> d) & 1u)
            printf("%s%s", vds_driveline_name(d), (qs.drivelines >> (d + 1)) ? " " : "");
    printf("), dx %.3g m: %.4f s (best of %d)\n\n", qs.dx_m, t_qs, reps);
    vds_course course;
    if (vds_course_make("straight", 1000.0, 100.0, &course, err) != VDS_OK) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    vds_drive_config cfg = vds_drive_config_default();
    size_t n;
    const vds_driveline *const *all = vds_drivelines(&n);
    printf("%-11s %9s %10s %9s %12s %14s\n", "driveline", "steps", "wall [s]", "sim [s]",
           "real-time x", "x quasi-static");
    double total = 0.0, rtf_min = 1e30;
    for (size_t k = 0; k < n; ++k) {
        double best = 1e30;
        vds_drive_metrics m;
        for (int r = 0; r < reps; ++r) {
            const double t0 = now_s();
            if (vds_drive_run_one(&veh, &ter, &course, &cfg, k, 1, &m, NULL, err) != VDS_OK) {
                fprintf(stderr, "%s\n", err);
                return 1;
            }
            const double t = now_s() - t0;
            best = t < best ? t : best;
        }
        total += best;
        const double rtf = m.time_s / best;
        rtf_min = rtf < rtf_min ? rtf : rtf_min;
        printf("%-11s %9ld %10.4f %9.2f %12.0f %14.2f\n", all[k]->name, m.steps, best, m.time_s,
               rtf, best / t_qs);
    }
    printf("\nall %zu drivelines: %.3f s = %.1f x the quasi-static course (goal <= 30); "
           "lowest real-time factor %.0f (goal >= 500)\n", n, total, total / t_qs, rtf_min);
    vds_course_free(&course);
    return 0;
}
