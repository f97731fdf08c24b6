/* A random vehicle and constrained optimization problem, shared by tests/test_optimize.c (the
 * work bound) and bench/bench_optimize.c (the worst cases): the exponential law, wheels with
 * random radius, stiffness, friction, load and k, F_sum 5 to 70 % of the capacity, and with
 * probabilities 0.5, 0.3, 0.2 and 0.2 tight ratio bounds, torque, power and motor-speed limits. */
#ifndef VDS_RANDOM_PROBLEM_H
#define VDS_RANDOM_PROBLEM_H

#include <string.h>

#include "test_rng.h"
#include "vds/optimize.h"

/* The limits of a random problem, each drawn for every wheel or none: tight ratio bounds with
 * probability 0.5, torque and power limits with p_torque and p_power (scaled by the force F_ref
 * [N] shared among the wheels), motor-speed limits with 0.2. */
static inline void test_random_limits(uint64_t *rng, const vds_vehicle *v, double p_torque,
                                      double p_power, double F_ref, vds_opt_problem *p)
{
    const size_t n = v->n;
    if (test_uniform(rng, 0.0, 1.0) < 0.5)
        for (size_t i = 0; i < n; ++i) {
            p->u_min[i] = test_uniform(rng, 0.6, 0.97) * v->u_fd;
            p->u_max[i] = test_uniform(rng, 1.03, 1.5) * v->u_fd;
        }
    if (test_uniform(rng, 0.0, 1.0) < p_torque)
        for (size_t i = 0; i < n; ++i)
            p->T_max_N_m[i] = test_uniform(rng, 0.8, 2.5) * F_ref / (double)n * v->wheel[i].r0_m;
    if (test_uniform(rng, 0.0, 1.0) < p_power)
        for (size_t i = 0; i < n; ++i)
            p->P_max_W[i] = test_uniform(rng, 0.8, 3.0) * F_ref / (double)n * v->omega0_rad_s *
                            v->wheel[i].r0_m / v->u_fd;
    if (test_uniform(rng, 0.0, 1.0) < 0.2)
        for (size_t i = 0; i < n; ++i)
            p->omega_max_rad_s[i] = v->omega0_rad_s / (test_uniform(rng, 0.75, 0.98) * v->u_fd);
}

static inline void test_random_problem(uint64_t *rng, size_t n, vds_normalization norm,
                                       vds_vehicle *v, vds_opt_problem *p)
{
    memset(v, 0, sizeof *v);
    v->n = n;
    v->u_fd = test_uniform(rng, 3.0, 6.0);
    double cap = 0.0, r_mean = 0.0;
    for (size_t i = 0; i < n; ++i) {
        vds_wheel *w = &v->wheel[i];
        w->r0_m = test_uniform(rng, 0.45, 0.55);
        w->K_x_N = test_uniform(rng, 1e5, 5e5);
        w->traction.law = VDS_TRACTION_EXPONENTIAL;
        w->traction.mu_px = test_uniform(rng, 0.2, 0.9);
        w->traction.R_z_N = test_uniform(rng, 5e3, 3e4);
        w->traction.k = test_uniform(rng, 2.0, 12.0);
        cap += w->traction.mu_px * w->traction.R_z_N;
        r_mean += w->r0_m / (double)n;
    }
    v->omega0_rad_s = test_uniform(rng, 4.0, 10.0) * v->u_fd / r_mean;
    v->F_sum_N = test_uniform(rng, 0.05, 0.7) * cap;
    vds_opt_problem_default(v, norm, p);
    test_random_limits(rng, v, 0.3, 0.2, v->F_sum_N, p);
}

#endif
