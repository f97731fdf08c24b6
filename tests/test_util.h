/* Helpers shared by the tests. */
#ifndef VDS_TEST_UTIL_H
#define VDS_TEST_UTIL_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "test_rng.h"
#include "vds/model.h"

/* |a - b| <= tol, with both values in the failure message. */
#define assert_close(a, b, tol)                                                              \
    do {                                                                                     \
        const double a_ = (a), b_ = (b), t_ = (tol);                                         \
        if (!(fabs(a_ - b_) <= t_))                                                          \
            fail_msg("%s = %.17g, %s = %.17g: |diff| = %.3g > %.3g", #a, a_, #b, b_,        \
                     fabs(a_ - b_), t_);                                                     \
    } while (0)

/* a and b hold the same state bit for bit: n, status, iterations, every scalar and every
 * per-wheel value at i < n (the entries at i >= n are not compared: nothing writes them). */
static inline void test_assert_same_state(const vds_state *a, const vds_state *b)
{
    assert_int_equal(a->n, b->n);
    assert_int_equal(a->status, b->status);
    assert_int_equal(a->iterations, b->iterations);
    const double sa[] = {a->r_a0_m, a->r_a0_star_m, a->s_da, a->V_a_m_s, a->V_a_star_m_s,
                         a->V_x_m_s, a->eta_vmp, a->eta_vmp_eq30, a->s_dv, a->residual_N};
    const double sb[] = {b->r_a0_m, b->r_a0_star_m, b->s_da, b->V_a_m_s, b->V_a_star_m_s,
                         b->V_x_m_s, b->eta_vmp, b->eta_vmp_eq30, b->s_dv, b->residual_N};
    assert_true(memcmp(sa, sb, sizeof sa) == 0);
    for (size_t i = 0; i < a->n && i < VDS_MAX_WHEELS; ++i) {
        const double wa[] = {a->u[i], a->m_H[i], a->s[i], a->F_x_N[i], a->torque_N_m[i],
                             a->omega_rad_s[i], a->V_t_m_s[i], a->power_W[i]};
        const double wb[] = {b->u[i], b->m_H[i], b->s[i], b->F_x_N[i], b->torque_N_m[i],
                             b->omega_rad_s[i], b->V_t_m_s[i], b->power_W[i]};
        assert_true(memcmp(wa, wb, sizeof wa) == 0);
    }
}

/* Ranges [lo, hi) of a random vehicle's parameters. omega_0 is drawn through the theoretical
 * speed V = omega_0 r_mean / u_fd, F_sum as a fraction of sum mu R_z. */
typedef struct {
    double u_fd[2], r0_m[2], K_x_N[2], mu_px[2], R_z_N[2], k[2], V_m_s[2], F_fraction[2];
} test_ranges;

/* A random vehicle with n wheels and the exponential law (the draws in a fixed order). */
static inline vds_vehicle test_random_vehicle(uint64_t *rng, size_t n, const test_ranges *g)
{
    vds_vehicle v;
    memset(&v, 0, sizeof v);
    v.n = n;
    v.u_fd = test_uniform(rng, g->u_fd[0], g->u_fd[1]);
    double cap = 0.0, r_mean = 0.0;
    for (size_t i = 0; i < n; ++i) {
        vds_wheel *w = &v.wheel[i];
        w->r0_m = test_uniform(rng, g->r0_m[0], g->r0_m[1]);
        w->K_x_N = test_uniform(rng, g->K_x_N[0], g->K_x_N[1]);
        w->traction.law = VDS_TRACTION_EXPONENTIAL;
        w->traction.mu_px = test_uniform(rng, g->mu_px[0], g->mu_px[1]);
        w->traction.R_z_N = test_uniform(rng, g->R_z_N[0], g->R_z_N[1]);
        w->traction.k = test_uniform(rng, g->k[0], g->k[1]);
        cap += w->traction.mu_px * w->traction.R_z_N;
        r_mean += w->r0_m / (double)n;
    }
    v.omega0_rad_s = test_uniform(rng, g->V_m_s[0], g->V_m_s[1]) * v.u_fd / r_mean;
    v.F_sum_N = test_uniform(rng, g->F_fraction[0], g->F_fraction[1]) * cap;
    return v;
}

#endif
