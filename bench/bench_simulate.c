/*
 * Benchmark of one 1000 m course (paper-4x4 on nsl, default step 0.02 m, ratio-sum VDS):
 * wall time and steps per second for all three drivelines together and for each alone, and
 * a Monte Carlo of 8 runs on 1 and on all threads. Not a test: run by hand
 * (build-rel/bench/bench_simulate), results in docs/benchmarks.md.
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <time.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "vds/simulate.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(void)
{
    vds_vehicle_spec veh;
    vds_terrain_spec ter;
    vds_vehicle_preset("paper-4x4", &veh);
    vds_terrain_preset("nsl", &ter);
    const unsigned masks[] = {7u, 1u, 2u, 4u};
    const char *const names[] = {"open+locked+vds", "open", "locked", "vds"};
    printf("%-16s %10s %12s %14s\n", "drivelines", "steps", "wall [s]", "steps/s");
    for (int k = 0; k < 4; ++k) {
        vds_sim_config c = vds_sim_config_default();
        c.drivelines = masks[k];
        double best = 1e30;
        size_t steps = 0;
        for (int rep = 0; rep < 5; ++rep) { /* best of 5 */
            vds_sim_result r;
            const double t0 = now_s();
            vds_simulate(&veh, &ter, &c, &r);
            const double t = now_s() - t0;
            steps = r.n_points;
            vds_sim_result_free(&r);
            if (t < best)
                best = t;
        }
        printf("%-16s %10zu %12.4f %14.0f\n", names[k], steps, best, (double)steps / best);
    }
    int max_threads = 1;
#ifdef _OPENMP
    max_threads = omp_get_max_threads();
#endif
    for (int threads = 1; threads <= max_threads; threads = threads == max_threads ? max_threads + 1 : max_threads) {
        vds_sim_config c = vds_sim_config_default();
        vds_mc_summary mc;
        const double t0 = now_s();
        vds_monte_carlo(&veh, &ter, &c, 8, threads, NULL, &mc, NULL, NULL);
        const double t = now_s() - t0;
        printf("Monte Carlo, 8 runs of 1000 m, %d thread(s): %.3f s (gain %+.3f %%)\n", threads, t,
               mc.gain_mean);
    }
    return 0;
}
