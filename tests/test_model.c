/* The model of Eqs. (3)-(30): analytic cases, identities, invariants and error paths. */
#include "test_util.h"

#include <float.h>

#include "vds/model.h"
#include "vds/vehicle_file.h"

static vds_vehicle equal_wheels(size_t n, double F_sum)
{
    vds_vehicle v;
    v.n = n;
    v.u_fd = 4.3;
    v.omega0_rad_s = 37.25;
    v.F_sum_N = F_sum;
    for (size_t i = 0; i < n; ++i) {
        v.wheel[i].r0_m = 0.4875;
        v.wheel[i].K_x_N = 2.385e5;
        v.wheel[i].traction.law = VDS_TRACTION_EXPONENTIAL;
        v.wheel[i].traction.mu_px = 0.615;
        v.wheel[i].traction.R_z_N = 21345.0;
        v.wheel[i].traction.k = 5.17;
    }
    return v;
}

/* Random but valid vehicle with n wheels. */
static vds_vehicle random_vehicle(uint64_t *rng, size_t n)
{
    vds_vehicle v;
    v.n = n;
    v.u_fd = test_uniform(rng, 2.0, 12.0);
    v.omega0_rad_s = test_uniform(rng, 5.0, 120.0);
    double cap = 0.0;
    for (size_t i = 0; i < n; ++i) {
        vds_wheel *w = &v.wheel[i];
        w->r0_m = test_uniform(rng, 0.3, 0.7);
        w->K_x_N = test_uniform(rng, 5e4, 6e5);
        w->traction.law = VDS_TRACTION_EXPONENTIAL;
        w->traction.mu_px = test_uniform(rng, 0.1, 1.0);
        w->traction.R_z_N = test_uniform(rng, 3e3, 4e4);
        w->traction.k = test_uniform(rng, 1.5, 15.0);
        cap += w->traction.mu_px * w->traction.R_z_N;
    }
    v.F_sum_N = test_uniform(rng, -0.3, 0.8) * cap;
    return v;
}

/* Equal wheels, equal ratios: m_H = 0, every s_i = s_da, and Eq. (26) becomes
 * n mu R_z (1 - e^{-k s}) = F_sum, so s_da = -ln(1 - F_sum / (n mu R_z)) / k. */
static void equal_wheels_equal_ratios_closed_form(void **state)
{
    (void)state;
    for (size_t n = 2; n <= 8; n += 2) {
        const vds_vehicle v = equal_wheels(n, 0.2385 * (double)n * 0.615 * 21345.0);
        double u[VDS_MAX_WHEELS];
        for (size_t i = 0; i < n; ++i)
            u[i] = 4.3;
        vds_state st;
        assert_int_equal(vds_evaluate(&v, u, NULL, &st), VDS_OK);
        const double s_exact = -log(1.0 - 0.2385) / 5.17;
        assert_close(st.s_da, s_exact, 1e-14);
        for (size_t i = 0; i < n; ++i) {
            assert_close(st.m_H[i], 0.0, 1e-15);
            assert_close(st.s[i], st.s_da, 1e-15);
            assert_close(st.F_x_N[i], v.F_sum_N / (double)n, 1e-9);
        }
        assert_close(st.eta_vmp, 1.0 - s_exact, 1e-14); /* r_a0 = r_a0*: eta = 1 - s_da */
    }
}

/* Eq. (8): sum K_i r_i m_Hi / u_i = 0 for any ratios, by construction of r_a^0 (Eq. 9). */
static void kinematic_discrepancy_satisfies_eq8(void **state)
{
    (void)state;
    uint64_t rng = 0x9E3779B97F4A7C15ULL;
    for (int t = 0; t < 500; ++t) {
        const size_t n = 2 + (size_t)(t % 7);
        const vds_vehicle v = random_vehicle(&rng, n);
        double u[VDS_MAX_WHEELS], m_H[VDS_MAX_WHEELS];
        for (size_t i = 0; i < n; ++i)
            u[i] = test_uniform(&rng, 0.1, 2.0) * v.u_fd;
        vds_kinematic_discrepancy(&v, u, m_H);
        double sum = 0.0, scale = 0.0;
        for (size_t i = 0; i < n; ++i) {
            sum += v.wheel[i].K_x_N * v.wheel[i].r0_m * m_H[i] / u[i];
            scale += v.wheel[i].K_x_N * v.wheel[i].r0_m / u[i];
        }
        assert_close(sum / scale, 0.0, 1e-14);
    }
}

/* Residual of Eq. (26), Eq. (29) = Eq. (30), Eq. (16) and Eq. (13) on random instances. */
static void solution_satisfies_eq26_and_eq29_equals_eq30(void **state)
{
    (void)state;
    uint64_t rng = 0x2545F4914F6CDD1DULL;
    int solved = 0;
    for (int t = 0; t < 5000; ++t) {
        const size_t n = 2 + (size_t)(t % 7);
        const vds_vehicle v = random_vehicle(&rng, n);
        double u[VDS_MAX_WHEELS];
        for (size_t i = 0; i < n; ++i)
            u[i] = test_uniform(&rng, 0.1, 2.0) * v.u_fd;
        vds_state st;
        const vds_status s = vds_evaluate(&v, u, NULL, &st);
        if (s != VDS_OK) {
            assert_int_equal(s, VDS_IMMOBILIZED);
            continue;
        }
        ++solved;
        double cap = 0.0, sum_F = 0.0;
        for (size_t i = 0; i < n; ++i) {
            cap += v.wheel[i].traction.mu_px * v.wheel[i].traction.R_z_N;
            sum_F += st.F_x_N[i];
            assert_close(st.s[i], st.m_H[i] + (1.0 - st.m_H[i]) * st.s_da, 1e-13); /* Eq. 16 */
            assert_close(st.V_x_m_s, st.V_t_m_s[i] * (1.0 - st.s[i]), 1e-12);      /* Eq. 15 */
        }
        assert_close(sum_F, v.F_sum_N, 1e-11 * cap);
        assert_close(st.eta_vmp, st.eta_vmp_eq30, 1e-13);
        assert_close(st.V_x_m_s, st.V_a_m_s * (1.0 - st.s_da), 1e-13); /* Eq. 13 */
        assert_close(st.eta_vmp, st.V_x_m_s / st.V_a_star_m_s, 1e-13); /* Eq. 19 */
        assert_true(st.V_x_m_s > 0.0);
    }
    assert_true(solved > 4000);
}

/* Eq. (26) in long double by bisection to the last bit: G(x) = sum F_i(1 - a_i x) - F_sum,
 * decreasing in x, on [0, x_hi] with G(x_hi) < 0 (an independent method for the next test). */
static long double eq26_bisection(const vds_vehicle *v, const double *a)
{
    long double lo = 0.0L, hi = 1.0L;
    for (size_t i = 0; i < v->n; ++i)
        hi = fmaxl(hi, 2.0L / (long double)a[i]);
    for (int it = 0; it < 200; ++it) {
        const long double mid = 0.5L * (lo + hi);
        long double G = -(long double)v->F_sum_N;
        for (size_t i = 0; i < v->n; ++i) {
            const vds_traction *t = &v->wheel[i].traction;
            const long double s = 1.0L - (long double)a[i] * mid;
            const long double F = (long double)t->mu_px * t->R_z_N * -expm1l(-t->k * fabsl(s));
            G += s < 0.0L ? -F : F;
        }
        if (G > 0.0L)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5L * (lo + hi);
}

/* The Eq. (26) solve's last Halley step, taken without another evaluation of the law
 * (model.c's halley_last_step): against long-double bisection, the speed within the solve's
 * tolerance (1e-15 absolute and relative, twice that for rounding) and every force within
 * what that tolerance moves it (F' a 2e-15 <= 1e-13 of the wheel's capacity here); and along a
 * course of the paper's wheels (mu_px +-0.1, r0 +-1 %, every ratio u_fd) two law evaluations
 * per solve, where evaluating at the last point took three. */
static void last_step_without_the_law(void **state)
{
    (void)state;
    uint64_t rng = 0x5EC7A11ULL;
    double worst_x = 0.0, worst_F = 0.0;
    for (int t = 0; t < 3000; ++t) {
        const size_t n = 2 + (size_t)(t % 15);
        const vds_vehicle v = random_vehicle(&rng, n);
        double u[VDS_MAX_WHEELS], a[VDS_MAX_WHEELS];
        const double spread = t % 3 == 0 ? 0.01 : 0.3;
        for (size_t i = 0; i < n; ++i)
            u[i] = v.u_fd * exp(test_uniform(&rng, -spread, spread));
        vds_state st;
        if (vds_evaluate(&v, u, NULL, &st) != VDS_OK)
            continue;
        for (size_t i = 0; i < n; ++i)
            a[i] = 1.0 - st.m_H[i];
        const long double x_ref = eq26_bisection(&v, a);
        const double x = 1.0 - st.s_da;
        worst_x = fmax(worst_x, (double)fabsl((long double)x - x_ref) / (1e-15 * (1.0 + x)));
        for (size_t i = 0; i < n; ++i) {
            const vds_traction *tr = &v.wheel[i].traction;
            const long double s = 1.0L - (long double)a[i] * x_ref;
            long double F = (long double)tr->mu_px * tr->R_z_N * -expm1l(-tr->k * fabsl(s));
            F = s < 0.0L ? -F : F;
            worst_F = fmax(worst_F, (double)fabsl(st.F_x_N[i] - F) /
                                        (1e-13 * tr->mu_px * tr->R_z_N));
        }
    }
    print_message("    speed error / tolerance %.3f, force error / (1e-13 capacity) %.3f\n",
                  worst_x, worst_F);
    assert_true(worst_x <= 2.0);
    assert_true(worst_F <= 1.0);

    vds_vehicle v = equal_wheels(4, 0.2385 * 4.0 * 0.615 * 21345.0);
    const double u[VDS_MAX_WHEELS] = {4.3, 4.3, 4.3, 4.3};
    long evaluations = 0;
    const int steps = 2000;
    for (int k = 0; k < steps; ++k) {
        for (size_t i = 0; i < 4; ++i) {
            v.wheel[i].traction.mu_px = 0.615 + test_uniform(&rng, -0.1, 0.1);
            v.wheel[i].r0_m = 0.4875 * (1.0 + test_uniform(&rng, -0.01, 0.01));
        }
        vds_state st;
        assert_int_equal(vds_evaluate(&v, u, NULL, &st), VDS_OK);
        evaluations += st.iterations;
    }
    print_message("    law evaluations per solve along the course: %.3f\n",
                  (double)evaluations / steps);
    assert_true((double)evaluations / steps <= 2.05);
}

/* dV_x/d(omega_i) > 0: making any one wheel turn faster (smaller u_i) never slows the vehicle. */
static void vehicle_speed_increases_with_each_wheel_speed(void **state)
{
    (void)state;
    uint64_t rng = 0xD1B54A32D192ED03ULL;
    for (int t = 0; t < 2000; ++t) {
        const size_t n = 2 + (size_t)(t % 7);
        const vds_vehicle v = random_vehicle(&rng, n);
        double u[VDS_MAX_WHEELS];
        for (size_t i = 0; i < n; ++i)
            u[i] = test_uniform(&rng, 0.3, 2.0) * v.u_fd;
        vds_state base, faster;
        if (vds_evaluate(&v, u, NULL, &base) != VDS_OK)
            continue;
        const size_t j = (size_t)t % n;
        u[j] *= 0.97;
        assert_int_equal(vds_evaluate(&v, u, NULL, &faster), VDS_OK);
        assert_true(faster.V_x_m_s >= base.V_x_m_s * (1.0 - 1e-14));
    }
}

/* Scale invariance (reference note 1): ratios times c leave m_H, s and F unchanged and divide
 * eta_vmp by c. */
static void scaling_all_ratios_divides_eta(void **state)
{
    (void)state;
    vds_vehicle_spec spec;
    assert_int_equal(vds_vehicle_preset("paper-4x4", &spec), VDS_OK);
    const double u[4] = {4.81, 4.81, 4.17, 4.17};
    const double c = 1.7385;
    const double uc[4] = {u[0] * c, u[1] * c, u[2] * c, u[3] * c};
    vds_state a, b;
    assert_int_equal(vds_evaluate(&spec.model, u, NULL, &a), VDS_OK);
    assert_int_equal(vds_evaluate(&spec.model, uc, NULL, &b), VDS_OK);
    for (size_t i = 0; i < 4; ++i) {
        assert_close(a.m_H[i], b.m_H[i], 1e-14);
        assert_close(a.s[i], b.s[i], 1e-13);
        assert_close(a.F_x_N[i], b.F_x_N[i], 1e-8);
    }
    assert_close(b.eta_vmp, a.eta_vmp / c, 1e-14);
}

/* F_sum at or above the force the wheels give at V_x = 0 (all s = 1) is immobilized,
 * whatever the ratios; just below it the vehicle creeps. */
static void immobilized_when_resistance_exceeds_capacity(void **state)
{
    (void)state;
    vds_vehicle v = equal_wheels(4, 0.0);
    const double limit = 4.0 * 0.615 * 21345.0 * (1.0 - exp(-5.17));
    const double u[4] = {4.3, 4.1, 4.6, 3.9};
    vds_state st;
    v.F_sum_N = limit * (1.0 + 1e-12);
    assert_int_equal(vds_evaluate(&v, u, NULL, &st), VDS_IMMOBILIZED);
    assert_int_equal(st.status, VDS_IMMOBILIZED);
    assert_true(st.V_x_m_s == 0.0 && st.eta_vmp == 0.0);
    v.F_sum_N = 4.0 * 0.615 * 21345.0 * 1.5;
    assert_int_equal(vds_evaluate(&v, u, NULL, &st), VDS_IMMOBILIZED);
    const double u_eq[4] = {4.3, 4.3, 4.3, 4.3};
    v.F_sum_N = limit * (1.0 - 1e-6);
    assert_int_equal(vds_evaluate(&v, u_eq, NULL, &st), VDS_OK);
    assert_true(st.V_x_m_s > 0.0 && st.V_x_m_s < 1e-3);
}

/* out is not cleared first (model.c): a solve that succeeds writes every field and entry at
 * i < n, whatever out held; one that fails (immobilized, no equilibrium, a bad ratio or
 * vehicle) leaves exactly what it leaves in a zeroed out (model.h): bit for bit. */
static void state_written_whatever_it_held(void **state)
{
    (void)state;
    uint64_t rng = test_seed(43);
    int failed = 0, solved = 0;
    for (int t = 0; t < 600; ++t) {
        const size_t n = 2 + (size_t)(t % 7);
        vds_vehicle v = random_vehicle(&rng, n);
        double u[VDS_MAX_WHEELS];
        for (size_t i = 0; i < n; ++i)
            u[i] = v.u_fd * test_uniform(&rng, 0.3, 2.0);
        switch (t % 6) {
        case 1: v.F_sum_N = 5e6; break;               /* immobilized */
        case 2: v.F_sum_N = -5e6; break;              /* beyond every braking limit */
        case 3: u[n - 1] = 1e9 * v.u_fd; break;       /* a bad ratio, after the good ones */
        case 4: if (t % 12 == 4) v.wheel[n - 1].traction.k = -1.0; break; /* a bad vehicle */
        default: break;
        }
        vds_state zeroed, garbage;
        memset(&zeroed, 0, sizeof zeroed);
        memset(&garbage, 0xA5, sizeof garbage);
        const vds_status st = vds_evaluate(&v, u, NULL, &zeroed);
        assert_int_equal(vds_evaluate(&v, u, NULL, &garbage), st);
        if (st != VDS_OK) {
            ++failed;
            assert_true(memcmp(&garbage, &zeroed, sizeof zeroed) == 0);
            continue;
        }
        ++solved;
        assert_int_equal(garbage.n, n);
        assert_int_equal(garbage.status, VDS_OK);
        test_assert_same_state(&garbage, &zeroed);
    }
    assert_true(failed >= 250 && solved >= 250);
}

/* Downhill (F_sum < 0) the wheels brake: s < 0 for equal wheels; beyond the braking capacity
 * there is no equilibrium. */
static void negative_resistance_brakes_and_has_a_limit(void **state)
{
    (void)state;
    vds_vehicle v = equal_wheels(4, -0.3 * 4.0 * 0.615 * 21345.0);
    const double u[4] = {4.3, 4.3, 4.3, 4.3};
    vds_state st;
    assert_int_equal(vds_evaluate(&v, u, NULL, &st), VDS_OK);
    assert_close(st.s_da, log(1.0 - 0.3) / 5.17, 1e-13);
    v.F_sum_N = -4.0 * 0.615 * 21345.0;
    assert_int_equal(vds_evaluate(&v, u, NULL, &st), VDS_NO_EQUILIBRIUM);
}

static void invalid_inputs_are_rejected(void **state)
{
    (void)state;
    vds_vehicle v = equal_wheels(4, 1000.0);
    double u[4] = {4.3, 4.3, 4.3, 4.3};
    vds_state st;
    u[2] = 0.0;
    assert_int_equal(vds_evaluate(&v, u, NULL, &st), VDS_ERR_INVALID);
    u[2] = NAN;
    assert_int_equal(vds_evaluate(&v, u, NULL, &st), VDS_ERR_INVALID);
    u[2] = 4.3;
    v.wheel[1].traction.mu_px = -0.5;
    assert_int_equal(vds_evaluate(&v, u, NULL, &st), VDS_ERR_INVALID);
    v.wheel[1].traction.mu_px = 0.5;
    v.F_sum_N = INFINITY;
    assert_int_equal(vds_evaluate(&v, u, NULL, &st), VDS_ERR_INVALID);
    v.F_sum_N = 1000.0;
    v.n = 1;
    assert_int_equal(vds_evaluate(&v, u, NULL, &st), VDS_ERR_WHEEL_COUNT);
    v.n = VDS_MAX_WHEELS + 1;
    assert_int_equal(vds_evaluate(&v, u, NULL, &st), VDS_ERR_WHEEL_COUNT);
    v.n = 4;
    vds_solve_opts o = vds_solve_opts_default();
    o.max_iter = 0;
    assert_int_equal(vds_evaluate(&v, u, &o, &st), VDS_ERR_INVALID);
    o.max_iter = 1; /* equal wheels: the equal-slip first guess is the root itself */
    assert_int_equal(vds_evaluate(&v, u, &o, &st), VDS_OK);
    u[0] = 3.9; /* unequal ratios: one step is not enough */
    assert_int_equal(vds_evaluate(&v, u, &o, &st), VDS_ERR_NO_CONVERGENCE);
    u[0] = 4.3;
    assert_string_equal(vds_status_name(VDS_IMMOBILIZED), "VDS_IMMOBILIZED");
    assert_string_equal(vds_status_word(VDS_IMMOBILIZED), "immobilized");
}

/* The axle-equivalent wheel (Fig. 1: R_z and K_x added, mu, k, r shared) with ratio u_i gives
 * the same vehicle as its two real wheels each at u_i. */
static void axle_equivalent_wheels_equal_real_wheels(void **state)
{
    (void)state;
    vds_vehicle_spec s4, s2;
    char err[VDS_ERRMSG_LEN];
    assert_int_equal(vds_vehicle_preset("paper-4x4", &s4), VDS_OK);
    assert_int_equal(vds_vehicle_read_file(VDS_SOURCE_DIR "/data/paper-2x-axle.json", &s2, err),
                     VDS_OK);
    assert_close(s2.model.omega0_rad_s, s4.model.omega0_rad_s, 1e-12);
    for (double u1 = 0.43; u1 <= 8.6; u1 += 0.3721) {
        const double u2 = 9.03 - u1;
        const double q4[4] = {u1, u1, u2, u2}, q2[2] = {u1, u2};
        vds_state a, b;
        assert_int_equal(vds_evaluate(&s4.model, q4, NULL, &a), VDS_OK);
        assert_int_equal(vds_evaluate(&s2.model, q2, NULL, &b), VDS_OK);
        assert_close(a.eta_vmp, b.eta_vmp, 1e-13);
        assert_close(a.s_da, b.s_da, 1e-13);
        assert_close(a.r_a0_m, b.r_a0_m, 1e-15);
        assert_close(a.s[0], b.s[0], 1e-13);
        assert_close(a.s[3], b.s[1], 1e-13);
        assert_close(a.F_x_N[0] + a.F_x_N[1], b.F_x_N[0], 1e-7);
        assert_close(a.F_x_N[2] + a.F_x_N[3], b.F_x_N[1], 1e-7);
        assert_close(a.torque_N_m[0] + a.torque_N_m[1], b.torque_N_m[0], 1e-7);
    }
}

/* The traction law and its inverse; Eq. (25) is odd in s. */
static void traction_law_inverse_and_symmetry(void **state)
{
    (void)state;
    const vds_traction t = {VDS_TRACTION_EXPONENTIAL, 0.615, 21345.0, 5.17};
    for (double s = -0.95; s <= 0.95; s += 0.0731) {
        double d1, d2;
        const double F = vds_traction_force(&t, s, &d1);
        assert_close(vds_traction_force(&t, -s, &d2), -F, 1e-9);
        assert_close(d1, d2, 1e-9);
        assert_close(vds_traction_slip(&t, F), s, 1e-12);
        const double h = 1e-6; /* derivative against a central difference */
        if (fabs(s) > 2 * h) {
            const double fd = (vds_traction_force(&t, s + h, NULL) - vds_traction_force(&t, s - h, NULL)) / (2 * h);
            assert_close(d1, fd, 1e-5 * d1);
        }
        if (s > 0)
            assert_close(vds_traction_slip_at_slope(&t, d1), s, 1e-12);
    }
    assert_true(isinf(vds_traction_slip(&t, 0.615 * 21345.0)));
    assert_close(vds_traction_slip_at_slope(&t, 1e9), 0.0, 0.0);
    /* F and F' to a few ulps of a long-double reference, on both sides of k |s| = 0.5 where the
     * law switches from expm1 to exp, and from 1e-9 to saturation (F' relative to 1 + k s: the
     * rounding of the product k s itself moves e^{-k s} by up to k s ulps) */
    const double F_max = 0.615 * 21345.0;
    double worst_F = 0.0, worst_dF = 0.0;
    for (double ks = 1e-9; ks < 40.0; ks *= 1.01) {
        const double s = ks / t.k;
        double dF;
        const double F = vds_traction_force(&t, s, &dF);
        const long double k_s = (long double)t.k * (long double)s;
        const long double F_ref = -(long double)F_max * expm1l(-k_s);
        const long double dF_ref = (long double)F_max * (long double)t.k * expl(-k_s);
        worst_F = fmax(worst_F, (double)fabsl((F - F_ref) / F_ref));
        worst_dF = fmax(worst_dF, (double)fabsl((dF - dF_ref) / dF_ref) / (1.0 + ks));
    }
    printf("traction law against long double: max relative error F %.2g, F' / (1 + k s) %.2g\n",
           worst_F, worst_dF);
    assert_true(worst_F <= 4.0 * DBL_EPSILON);
    assert_true(worst_dF <= 4.0 * DBL_EPSILON);
}

/* Eq. (2) from its parts. */
static void resistance_parts_add_up(void **state)
{
    (void)state;
    const vds_resistance r = {0.045, 2500.0, 0.15, 320.0, 3.0};
    const double m = 8663.0, g = 9.81, Rz = 84984.03;
    const double expect = 0.045 * Rz + 2500.0 + m * 0.15 + 320.0 + m * g * sin(3.0 * 3.14159265358979323846 / 180.0);
    assert_close(vds_resistance_total(&r, m, g, Rz), expect, 1e-9);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(equal_wheels_equal_ratios_closed_form),
        cmocka_unit_test(kinematic_discrepancy_satisfies_eq8),
        cmocka_unit_test(solution_satisfies_eq26_and_eq29_equals_eq30),
        cmocka_unit_test(last_step_without_the_law),
        cmocka_unit_test(vehicle_speed_increases_with_each_wheel_speed),
        cmocka_unit_test(scaling_all_ratios_divides_eta),
        cmocka_unit_test(immobilized_when_resistance_exceeds_capacity),
        cmocka_unit_test(state_written_whatever_it_held),
        cmocka_unit_test(negative_resistance_brakes_and_has_a_limit),
        cmocka_unit_test(invalid_inputs_are_rejected),
        cmocka_unit_test(axle_equivalent_wheels_equal_real_wheels),
        cmocka_unit_test(traction_law_inverse_and_symmetry),
        cmocka_unit_test(resistance_parts_add_up),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
