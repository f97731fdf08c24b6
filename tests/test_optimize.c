/* The VDS optimizer against the paper (Table 2), its own optimality conditions, NLopt's SLSQP on
 * random constrained instances, and every feasible fixed-ratio configuration. */
#include "test_util.h"
#include "random_problem.h"

#include <stdlib.h>
#include <string.h>

#include "reference_nlopt.h"
#include "vds/driveline.h"
#include "vds/optimize.h"
#include "vds/vehicle_file.h"

static const test_ranges ranges = {{3.0, 6.0},   {0.45, 0.55}, {1e5, 5e5}, {0.2, 0.9},
                                   {5e3, 3e4},   {2.0, 12.0},  {4.0, 10.0}, {0.05, 0.7}};

static vds_vehicle random_vehicle(uint64_t *rng, size_t n)
{
    return test_random_vehicle(rng, n, &ranges);
}

/* Scales u onto the normalization of p (scale invariance: s and F do not change). */
static void normalize(const vds_vehicle *v, const vds_opt_problem *p, double *u)
{
    vds_state st;
    if (vds_evaluate(v, u, NULL, &st) != VDS_OK)
        return;
    const double val = vds_normalization_value(p->norm, &st);
    double c = 1.0;
    switch (p->norm) {
    case VDS_NORM_RATIO_SUM: c = p->ratio_sum / val; break;
    case VDS_NORM_MEAN_SPEED: c = val / p->inv_ratio_sum; break;
    case VDS_NORM_POWER: c = val / p->power_W; break;
    case VDS_NORM_NONE: break;
    }
    for (size_t i = 0; i < v->n; ++i)
        u[i] *= c;
}

/* NLopt's starts: count of them appended to starts (ns already there, n ratios each): u_fd on
 * every wheel, then u_fd times a random factor in [0.8, 1.25] per wheel, each normalized to the
 * budget. Returns the new number of starts. */
static int add_random_starts(const vds_vehicle *v, const vds_opt_problem *p, uint64_t *rng,
                             double *starts, int ns, int count)
{
    const size_t n = v->n;
    for (int k = 0; k < count; ++k, ++ns) {
        for (size_t i = 0; i < n; ++i)
            starts[(size_t)ns * n + i] = v->u_fd * (k == 0 ? 1.0 : test_uniform(rng, 0.8, 1.25));
        normalize(v, p, starts + (size_t)ns * n);
    }
    return ns;
}

static void table2_from_the_optimizer(void **state)
{
    (void)state;
    vds_vehicle_spec s2, s4;
    char err[VDS_ERRMSG_LEN];
    assert_int_equal(vds_vehicle_read_file(VDS_SOURCE_DIR "/data/paper-2x-axle.json", &s2, err),
                     VDS_OK);
    assert_int_equal(vds_vehicle_preset("paper-4x4", &s4), VDS_OK);
    vds_opt_problem p;
    vds_opt_result r;
    vds_opt_problem_default(&s2.model, VDS_NORM_RATIO_SUM, &p);
    p.ratio_sum = 2.1 * 4.3;
    assert_int_equal(vds_optimize(&s2.model, &p, NULL, &r), VDS_OK);
    assert_close(r.state.eta_vmp, 0.87981, 1e-5);
    assert_close(r.state.u[0], 4.77390, 1e-5);
    assert_close(r.state.u[1], 4.25610, 1e-5);
    assert_close(r.state.s[0], 0.026857, 1e-6);
    assert_close(r.state.s[1], 0.125907, 1e-6);
    assert_close(r.state.s_dv, 0.12019, 1e-5);
    /* the same with four real wheels and the sum over four ratios */
    vds_opt_problem_default(&s4.model, VDS_NORM_RATIO_SUM, &p);
    p.ratio_sum = 2.0 * 2.1 * 4.3;
    vds_opt_result r4;
    assert_int_equal(vds_optimize(&s4.model, &p, NULL, &r4), VDS_OK);
    assert_close(r4.state.eta_vmp, r.state.eta_vmp, 1e-12);
    assert_close(r4.state.u[0], r.state.u[0], 1e-9);
    assert_close(r4.state.u[3], r.state.u[1], 1e-9);
    assert_int_equal(r4.active[0], 0);
}

/* ratio-sum without active bounds: the optimum equalizes F_i'(s_i) / r_i over the wheels. */
static void ratio_sum_equalizes_slope_over_radius(void **state)
{
    (void)state;
    uint64_t rng = 0x1234567887654321ULL;
    int checked = 0;
    for (int t = 0; t < 300; ++t) {
        const vds_vehicle v = random_vehicle(&rng, 2 + 2 * (size_t)(t % 4));
        vds_opt_problem p;
        vds_opt_problem_default(&v, VDS_NORM_RATIO_SUM, &p);
        vds_opt_result r;
        if (vds_optimize(&v, &p, NULL, &r) != VDS_OK || r.speed_bounded)
            continue;
        double ref = -1.0;
        for (size_t i = 0; i < v.n; ++i) {
            if (r.active[i])
                continue;
            double dF;
            vds_traction_force(&v.wheel[i].traction, r.state.s[i], &dF);
            const double q = dF / v.wheel[i].r0_m;
            if (ref < 0.0)
                ref = q;
            assert_close(q, ref, 1e-9 * ref);
        }
        ++checked;
    }
    assert_true(checked > 200);
}

/* At least as good as NLopt's SLSQP (several starts, tight tolerances) on random instances with
 * every normalization and random constraints, and never violating a constraint. */
static void random_instances_against_nlopt(void **state)
{
    (void)state;
    uint64_t rng = 0xC0FFEE123456789ULL;
    int compared = 0, compared_no_skid = 0, infeasible_both = 0, bounded = 0, skid = 0, skid_beaten = 0;
    int skid_gain = 0, skid_hard = 0, soft = 0, soft_over = 0;
    double soft_worst = -HUGE_VAL;
    double worst = -HUGE_VAL, skid_worst = -HUGE_VAL;
    const int instances = 2600;
    for (int t = 0; t < instances; ++t) {
        const size_t n = 2 + 2 * (size_t)(t % 4);
        vds_vehicle v = random_vehicle(&rng, n);
        if (t >= 2000) { /* soft laws, k < 2: more pieces for mean-speed and power with skid */
            double cap_old = 0.0, cap_new = 0.0;
            for (size_t i = 0; i < n; ++i) {
                vds_traction *tr = &v.wheel[i].traction;
                cap_old += vds_traction_force(tr, 1.0, NULL);
                tr->k = test_uniform(&rng, 0.5, 2.0);
                cap_new += vds_traction_force(tr, 1.0, NULL);
            }
            v.F_sum_N *= cap_new / cap_old; /* the same share of the capacity */
        }
        vds_opt_problem p;
        vds_opt_problem_default(&v, (vds_normalization)(t % 4), &p);
        if (p.norm == VDS_NORM_POWER && !(p.power_W > 0.0))
            continue;
        const double kind = test_uniform(&rng, 0.0, 1.0);
        if (kind < 0.5) { /* tight ratio bounds */
            for (size_t i = 0; i < n; ++i) {
                p.u_min[i] = test_uniform(&rng, 0.6, 0.97) * v.u_fd;
                p.u_max[i] = test_uniform(&rng, 1.03, 1.5) * v.u_fd;
            }
        }
        if (test_uniform(&rng, 0.0, 1.0) < 0.3) /* torque limits */
            for (size_t i = 0; i < n; ++i)
                p.T_max_N_m[i] = test_uniform(&rng, 0.8, 2.5) * v.F_sum_N / (double)n * v.wheel[i].r0_m;
        if (test_uniform(&rng, 0.0, 1.0) < 0.2) /* power limits */
            for (size_t i = 0; i < n; ++i)
                p.P_max_W[i] = test_uniform(&rng, 0.8, 3.0) * v.F_sum_N / (double)n *
                               v.omega0_rad_s * v.wheel[i].r0_m / v.u_fd;
        if (test_uniform(&rng, 0.0, 1.0) < 0.2) /* motor speed limits */
            for (size_t i = 0; i < n; ++i)
                p.omega_max_rad_s[i] = v.omega0_rad_s / (test_uniform(&rng, 0.75, 0.98) * v.u_fd);
        if (test_uniform(&rng, 0.0, 1.0) < 0.3) {
            p.no_skid = 0;
            ++skid;
            skid_hard += t < 2000;
        }
        vds_opt_result r;
        const vds_status st = vds_optimize(&v, &p, NULL, &r);
        if (st != VDS_OK && st != VDS_INFEASIBLE && st != VDS_IMMOBILIZED)
            fail_msg("instance %d (n=%zu, %s, skid %d): status %s", t, n,
                     vds_normalization_name(p.norm), !p.no_skid, vds_status_name(st));

        double starts[6 * VDS_MAX_WHEELS];
        int ns = 0;
        if (st == VDS_OK) {
            memcpy(starts, r.state.u, n * sizeof(double));
            ++ns;
            for (size_t i = 0; i < n; ++i)
                starts[(size_t)ns * n + i] = r.state.u[i] * test_uniform(&rng, 0.98, 1.02);
            normalize(&v, &p, starts + (size_t)ns * n);
            ++ns;
        }
        ns = add_random_starts(&v, &p, &rng, starts, ns, 3);
        const ref_result ref = ref_optimize(&v, &p, starts, ns, 1e-11, 1e-15, 3000);
        if (st != VDS_OK) {
            if (ref.ok && getenv("VDS_DEBUG_DUMP")) { /* the instance, to replay it */
                FILE *df = fopen(getenv("VDS_DEBUG_DUMP"), "wb");
                if (df) {
                    fwrite(&v, sizeof v, 1, df);
                    fwrite(&p, sizeof p, 1, df);
                    fclose(df);
                }
            }
            if (ref.ok)
                fail_msg("instance %d (n=%zu, %s): vds says infeasible, NLopt found eta %.12f "
                         "(violation %.2g)", t, n, vds_normalization_name(p.norm), ref.eta_vmp,
                         ref.violation);
            ++infeasible_both;
            continue;
        }
        const double viol = ref_violation(&v, &p, r.state.u);
        if (viol > 1e-9 && getenv("VDS_DEBUG"))
            for (size_t i = 0; i < n; ++i)
                printf("  wheel %zu: u %.6f s %.6f F %.1f P %.1f | u_min %.4f u_max %.4f T %.1f "
                       "P %.1f omega %.3f / %.3f\n", i, r.state.u[i], r.state.s[i],
                       r.state.F_x_N[i], r.state.power_W[i], p.u_min[i], p.u_max[i],
                       p.T_max_N_m[i], p.P_max_W[i], v.omega0_rad_s / r.state.u[i],
                       p.omega_max_rad_s[i]);
        if (viol > 1e-9 && getenv("VDS_DEBUG")) {
            vds_state e;
            vds_evaluate(&v, r.state.u, NULL, &e);
            printf("  normalization %.3g (U %.9g); V_x %.12g, re-evaluated %.12g; u0/u_min-1 %.3g u1/u_min-1 %.3g\n",
                   vds_normalization_value(p.norm, &r.state) / p.ratio_sum - 1.0, p.ratio_sum,
                   r.state.V_x_m_s, e.V_x_m_s, r.state.u[0] / p.u_min[0] - 1.0,
                   r.state.u[1] / p.u_min[1] - 1.0);
        }
        fflush(stdout);
        if (viol > 1e-9)
            fail_msg("instance %d (n=%zu, %s): vds violates a constraint by %.3g", t, n,
                     vds_normalization_name(p.norm), viol);
        if (ref.ok) {
            ++compared;
            const double d = ref.eta_vmp - r.state.eta_vmp;
            if (d > 1e-9 && getenv("VDS_DEBUG_DUMP")) { /* the instance, to replay it */
                FILE *df = fopen(getenv("VDS_DEBUG_DUMP"), "wb");
                if (df) {
                    fwrite(&v, sizeof v, 1, df);
                    fwrite(&p, sizeof p, 1, df);
                    fclose(df);
                }
            }
            if (d > 1e-9 && getenv("VDS_DEBUG")) {
                vds_state a, b;
                vds_evaluate(&v, r.state.u, NULL, &a);
                vds_evaluate(&v, ref.u, NULL, &b);
                for (size_t i = 0; i < n; ++i)
                    printf("  wheel %zu: vds u %.6f s %.6f F %.1f | nlopt u %.6f s %.6f F %.1f | "
                           "u_min %.4f u_max %.4f T %.1f P %.1f\n", i, a.u[i], a.s[i], a.F_x_N[i],
                           b.u[i], b.s[i], b.F_x_N[i], p.u_min[i], p.u_max[i], p.T_max_N_m[i],
                           p.P_max_W[i]);
                fflush(stdout);
            }
            if (!p.no_skid) { /* non-convex: also never below the no-skid optimum */
                vds_opt_problem q = p;
                q.no_skid = 1;
                vds_opt_result rn;
                if (vds_optimize(&v, &q, NULL, &rn) == VDS_OK &&
                    !(r.state.eta_vmp >= rn.state.eta_vmp - 1e-10))
                    fail_msg("instance %d (n=%zu, %s): allowing skid gives eta %.15f, below the "
                             "no-skid optimum %.15f (bounded %d/%d)", t, n,
                             vds_normalization_name(p.norm), r.state.eta_vmp, rn.state.eta_vmp,
                             r.speed_bounded, rn.speed_bounded);
                if (t < 2000) {
                    skid_beaten += d > 1e-9;
                    skid_worst = fmax(skid_worst, d);
                    skid_gain += r.state.eta_vmp > rn.state.eta_vmp + 1e-9;
                }
            } else if (t < 2000) {
                worst = fmax(worst, d);
                ++compared_no_skid;
            }
            if (t >= 2000) { /* soft laws: measured, reported in docs/optimizer.md */
                soft_worst = fmax(soft_worst, d);
                soft_over += d > 1e-9;
                ++soft;
            } else if (d > 1e-9)
                fail_msg("instance %d (n=%zu, %s, skid %s, bounded %d): NLopt eta %.15f (violation %.2g) > vds "
                         "%.15f by %.3g", t, n, vds_normalization_name(p.norm),
                         p.no_skid ? "no" : "yes", r.speed_bounded, ref.eta_vmp, ref.violation, r.state.eta_vmp, d);
        }
        bounded += r.speed_bounded;
    }
    printf("nlopt comparison: %d instances compared, %d infeasible for both, %d with a speed-"
           "dependent bound active; %d without skid: max(eta_nlopt - eta_vds) = %.3g; %d allowing "
           "skid (%d where skidding beats the no-skid optimum): max(eta_nlopt - eta_vds) = %.3g\n",
           compared, infeasible_both, bounded, compared_no_skid, worst, skid_hard, skid_gain, skid_worst);
    printf("soft laws (k in [0.5, 2]): %d compared, max(eta_nlopt - eta_vds) = %.3g, above 1e-9 on "
           "%d\n", soft, soft_worst, soft_over);
    assert_true(soft >= 300 && soft_worst <= 1e-9);
    assert_true(compared_no_skid >= 1000);
    assert_true(skid_hard >= 300 && skid_beaten == 0 && skid_gain >= 50);
    assert_true(bounded >= 100);
}

/* The larger vehicles (n = 12 and 16, no skid: the skid solve is limited to 8 wheels) against
 * NLopt's SLSQP on the worst-case generator's problems (tests/random_problem.h: tight ratio
 * bounds, torque, power and motor-speed limits), every normalization: never worse than NLopt by
 * more than 1e-9 in eta, never a violated constraint, and infeasible only where NLopt finds no
 * point either. The speed-dependent bounds (power caps, ratio bounds) are active on many of them:
 * the path the random small-n test reaches less often. */
/* Two ratio-sum problems the code before the fourth round's changes called infeasible (its
 * speed search missed the interval where the bounds admit the load); NLopt, from the uniform
 * ratios on the budget, finds them feasible, at vds's eta. */
static void once_missed_problems_are_solved(void **state)
{
    (void)state;
    const size_t sizes[2] = {5, 15};
    const int index[2] = {2101, 816};
    for (int q = 0; q < 2; ++q) {
        uint64_t rng = 0xABCDEF12ULL + sizes[q] * 7919u; /* the review's stream, ratio-sum */
        vds_vehicle v;
        vds_opt_problem p;
        for (int k = 0; k <= index[q]; ++k)
            test_random_problem(&rng, sizes[q], VDS_NORM_RATIO_SUM, &v, &p);
        vds_opt_result r;
        assert_int_equal(vds_optimize(&v, &p, NULL, &r), VDS_OK);
        double x[VDS_MAX_WHEELS];
        for (size_t i = 0; i < v.n; ++i)
            x[i] = p.ratio_sum / (double)v.n;
        const ref_result nl = ref_optimize(&v, &p, x, 1, 1e-9, 1e-12, 5000);
        assert_true(nl.ok);
        printf("once missed, n = %zu: eta vds %.12f, NLopt %.12f\n", v.n, r.state.eta_vmp,
               nl.eta_vmp);
        assert_true(nl.eta_vmp - r.state.eta_vmp <= 1e-9);
    }
}

/* vds_optimize on (v, p), which must succeed, into *r, and NLopt from its answer and `random`
 * random starts (rng): the reference of the one-problem tests below. */
static ref_result solve_and_reference(const vds_vehicle *v, const vds_opt_problem *p,
                                      uint64_t *rng, int random, vds_opt_result *r)
{
    assert_int_equal(vds_optimize(v, p, NULL, r), VDS_OK);
    double starts[4 * VDS_MAX_WHEELS];
    assert_true(random <= 3);
    memcpy(starts, r->state.u, v->n * sizeof(double));
    const int ns = add_random_starts(v, p, rng, starts, 1, random);
    return ref_optimize(v, p, starts, ns, 1e-11, 1e-15, 3000);
}

/* Problems the code before the seventh round called infeasible (the benchmark's worst-case
 * stream, bench/bench_optimize.c's section 4: seed 0x5EC7104, 100 000 problems per normalization
 * and n): at the slowest speed the ratio bounds admit, the lower-type margin rounded
 * 1 - u_max V / (omega_0 r) otherwise than the box's lower bound did, so the margin said the box
 * held while the inner solve found its bounds crossed by an ulp and the search gave up. 23 of
 * the first 20 000 problems per n and normalization were lost so, none now; three of them,
 * each feasible at NLopt's eta (from vds's answer) with every constraint held. */
static void box_edge_is_not_called_infeasible(void **state)
{
    (void)state;
    static const struct { int norm; size_t n; long k; } lost[3] = {
        {VDS_NORM_RATIO_SUM, 7, 10360}, {VDS_NORM_RATIO_SUM, 13, 1613},
        {VDS_NORM_MEAN_SPEED, 6, 9191}};
    uint64_t rng = 0x5EC7104ULL;
    int q = 0;
    for (int ni = 0; ni < 2 && q < 3; ++ni)
        for (size_t n = 2; n <= 16 && q < 3; ++n)
            for (long k = 0; k < 100000 && q < 3; ++k) {
                vds_vehicle v;
                vds_opt_problem p;
                test_random_problem(&rng, n, (vds_normalization)ni, &v, &p);
                if (ni != lost[q].norm || n != lost[q].n || k != lost[q].k)
                    continue;
                ++q;
                vds_opt_result r;
                uint64_t rng_nl = 0xED6EULL;
                const ref_result nl = solve_and_reference(&v, &p, &rng_nl, 0, &r);
                printf("box edge, %s n = %zu problem %ld: eta vds %.13f, NLopt %.13f\n",
                       vds_normalization_name(p.norm), n, k, r.state.eta_vmp, nl.eta_vmp);
                assert_true(nl.ok && nl.eta_vmp - r.state.eta_vmp <= 1e-9);
                for (size_t i = 0; i < n; ++i) {
                    assert_true(r.state.u[i] >= p.u_min[i] * (1.0 - 1e-12) &&
                                r.state.u[i] <= p.u_max[i] * (1.0 + 1e-12));
                    assert_true(r.state.power_W[i] <= p.P_max_W[i] * (1.0 + 1e-12));
                    assert_true(fabs(r.state.torque_N_m[i]) <= p.T_max_N_m[i] * (1.0 + 1e-12));
                    assert_true(r.state.omega_rad_s[i] <= p.omega_max_rad_s[i] * (1.0 + 1e-12));
                }
            }
    assert_int_equal(q, 3);
}

/* mean-speed's slip solve next to s = 1 (kkt.c's slip_near_one): where a multiplier search
 * evaluates the force balance at a far breakpoint (mu about 50: wheels at s_max = 1 - 1e-12),
 * Newton's steps in s fell short one after the other against the -2 ln(1 - s) of ln m, about 19
 * law evaluations per wheel; in z = -ln(1 - s) ln m is nearly linear. Three problems with much
 * work among 100 000 at n = 16 (mean-speed, the stream of docs/optimizer.md): 1747, 1556 and
 * 1511 law evaluations with the steps in s, 1152, 962 and 950 in z (held to 1300: the previous
 * code fails all three); the same eta to the last digit as before (0.62905811437215853,
 * 0.78556439572851977, 0.75263987271560517), each at NLopt's; and with tol_rel = 1e-18, below
 * what a double resolves, no run to max_iter (below). */
static void mean_speed_slips_next_to_one(void **state)
{
    (void)state;
    const long index[3] = {3735, 40363, 60596};
    const double eta_before[3] = {0.62905811437215853, 0.78556439572851977, 0.75263987271560517};
    uint64_t rng = 0x1234567ULL + 16u, rng_ref = 0x5107ULL;
    vds_vehicle v;
    vds_opt_problem p;
    long k = 0;
    for (int q = 0; q < 3; ++q) {
        for (; k <= index[q]; ++k)
            test_random_problem(&rng, 16, VDS_NORM_MEAN_SPEED, &v, &p);
        vds_opt_result r;
        const ref_result nl = solve_and_reference(&v, &p, &rng_ref, 2, &r);
        printf("mean-speed next to s = 1, problem %ld: work %d (at most 1300), eta vds %.17g, "
               "NLopt %.17g\n", index[q], r.iterations, r.state.eta_vmp, nl.eta_vmp);
        assert_true(r.iterations <= 1300);
        assert_true(fabs(r.state.eta_vmp - eta_before[q]) <= 1e-15 * eta_before[q]);
        assert_true(nl.ok && nl.eta_vmp - r.state.eta_vmp <= 1e-9);
        /* a tolerance below the double's resolution (accepted: tol_rel > 0): the steps in z end
         * at the rounding of ln m instead of running to max_iter for every wheel (measured
         * without that end: 9296, 7550, 9034 law evaluations; with it 1300, 1553, 1038; before
         * the steps in z 2040, 2307, 1813), the same answer to 1e-14 */
        vds_opt_problem tiny = p;
        tiny.tol_rel = 1e-18;
        tiny.max_iter = 2000;
        vds_opt_result rt;
        assert_int_equal(vds_optimize(&v, &tiny, NULL, &rt), VDS_OK);
        printf("  tol_rel 1e-18: work %d (at most 2000), eta %.17g\n", rt.iterations,
               rt.state.eta_vmp);
        assert_true(rt.iterations <= 2000);
        assert_true(fabs(rt.state.eta_vmp - r.state.eta_vmp) <= 1e-14 * r.state.eta_vmp);
    }
}

/* The joint iteration's third-order step far from the root: Chebyshev's correction can exceed
 * the Newton step and point the other way (measured +10.2 against -5.5 in mu), which turned the
 * step around and fixed every wheel; Halley's rational form of the same correction is taken
 * there (kkt.c). The three problems with the most work among 100 000 at n = 16 (power, the
 * stream of the measurements in docs/optimizer.md): 2152, 1795 and 1716 law evaluations with
 * Chebyshev's step, 1669, 1638 and 1576 with Halley's (held to 1750: the previous code fails it
 * on two); each at NLopt's eta. */
static void far_steps_keep_their_direction(void **state)
{
    (void)state;
    const long index[3] = {25991, 35937, 38564};
    uint64_t rng = 0x1234567ULL + 16u;
    vds_vehicle v;
    vds_opt_problem p;
    long k = 0;
    for (int q = 0; q < 3; ++q) {
        for (; k <= index[q]; ++k)
            test_random_problem(&rng, 16, VDS_NORM_POWER, &v, &p);
        if (!(p.power_W > 0.0))
            p.power_W = v.F_sum_N * v.omega0_rad_s * v.wheel[0].r0_m / v.u_fd;
        vds_opt_result r;
        const ref_result nl = solve_and_reference(&v, &p, &rng, 2, &r);
        assert_true(nl.ok);
        printf("far steps, problem %ld: work %d (at most 1750), eta vds %.12f, NLopt %.12f\n",
               index[q], r.iterations, r.state.eta_vmp, nl.eta_vmp);
        assert_true(nl.eta_vmp - r.state.eta_vmp <= 1e-9);
        assert_true(r.iterations <= 1750);
    }
}

/* The speed search next to the box's top edge in x = -ln(ln V_high - ln V) for mean-speed and
 * power (kkt.c): psi rises there like a sigmoid in the log of the distance to the edge, and in
 * x = -sqrt(...) Newton's steps from below fell short. The two problems with the most work
 * among 100 000 at n = 2 (mean-speed and power, the stream of docs/optimizer.md): 483 and 414
 * law evaluations in -sqrt, 336 and 361 in -ln; held to 400, at NLopt's eta. */
static void edge_search_in_log_distance(void **state)
{
    (void)state;
    const vds_normalization norm[2] = {VDS_NORM_MEAN_SPEED, VDS_NORM_POWER};
    const long index[2] = {40240, 30351};
    for (int q = 0; q < 2; ++q) {
        uint64_t rng = 0x1234567ULL + 2u;
        vds_vehicle v;
        vds_opt_problem p;
        for (long k = 0; k <= index[q]; ++k)
            test_random_problem(&rng, 2, norm[q], &v, &p);
        if (!(p.power_W > 0.0))
            p.power_W = v.F_sum_N * v.omega0_rad_s * v.wheel[0].r0_m / v.u_fd;
        vds_opt_result r;
        const ref_result nl = solve_and_reference(&v, &p, &rng, 2, &r);
        printf("edge search, %s problem %ld: work %d (at most 400), eta vds %.12f, NLopt %.12f\n",
               vds_normalization_name(norm[q]), index[q], r.iterations, r.state.eta_vmp,
               nl.eta_vmp);
        assert_true(nl.ok && nl.eta_vmp - r.state.eta_vmp <= 1e-9);
        assert_true(r.iterations <= 400);
    }
}

static void large_instances_against_nlopt(void **state)
{
    (void)state;
    uint64_t rng = 0x1A26E16ULL;
    int compared = 0, bounded = 0;
    double worst = -HUGE_VAL;
    for (int t = 0; t < 160; ++t) {
        const size_t n = t % 2 ? 16 : 12;
        const vds_normalization norm = (vds_normalization)((t / 2) % 4);
        vds_vehicle v;
        vds_opt_problem p;
        test_random_problem(&rng, n, norm, &v, &p);
        if (p.norm == VDS_NORM_POWER && !(p.power_W > 0.0))
            continue;
        vds_opt_result r;
        const vds_status st = vds_optimize(&v, &p, NULL, &r);
        if (st != VDS_OK && st != VDS_INFEASIBLE && st != VDS_IMMOBILIZED)
            fail_msg("instance %d (n=%zu, %s): status %s", t, n, vds_normalization_name(norm),
                     vds_status_name(st));
        double starts[3 * VDS_MAX_WHEELS];
        int ns = 0;
        if (st == VDS_OK) {
            memcpy(starts, r.state.u, n * sizeof(double));
            ++ns;
        }
        ns = add_random_starts(&v, &p, &rng, starts, ns, 2);
        const ref_result ref = ref_optimize(&v, &p, starts, ns, 1e-11, 1e-15, 3000);
        if (st != VDS_OK) {
            if (ref.ok)
                fail_msg("instance %d (n=%zu, %s): vds says %s, NLopt found eta %.12f", t, n,
                         vds_normalization_name(norm), vds_status_name(st), ref.eta_vmp);
            continue;
        }
        const double viol = ref_violation(&v, &p, r.state.u);
        if (viol > 1e-9)
            fail_msg("instance %d (n=%zu, %s): vds violates a constraint by %.3g", t, n,
                     vds_normalization_name(norm), viol);
        bounded += r.speed_bounded;
        if (!ref.ok)
            continue;
        ++compared;
        const double d = ref.eta_vmp - r.state.eta_vmp;
        worst = fmax(worst, d);
        if (d > 1e-9)
            fail_msg("instance %d (n=%zu, %s, bounded %d): NLopt eta %.15f > vds %.15f by %.3g", t,
                     n, vds_normalization_name(norm), r.speed_bounded, ref.eta_vmp,
                     r.state.eta_vmp, d);
    }
    printf("n = 12, 16 against NLopt: %d compared (%d speed-bounded), max(eta_nlopt - eta_vds) = "
           "%.3g\n", compared, bounded, worst);
    assert_true(compared >= 100 && bounded >= 20);
}

/* The optimum beats every fixed-ratio configuration that satisfies the same normalization and
 * constraints (random configurations, scaled onto the normalization). */
static void optimum_beats_feasible_fixed_ratios(void **state)
{
    (void)state;
    uint64_t rng = 0xFEEDFACECAFEBEEFULL;
    int feasible = 0;
    for (int t = 0; t < 200; ++t) {
        const size_t n = 2 + 2 * (size_t)(t % 4);
        const vds_vehicle v = random_vehicle(&rng, n);
        vds_opt_problem p;
        vds_opt_problem_default(&v, (vds_normalization)(t % 3), &p);
        if (!(p.power_W > 0.0))
            continue;
        vds_opt_result r;
        if (vds_optimize(&v, &p, NULL, &r) != VDS_OK)
            continue;
        for (int k = 0; k < 200; ++k) {
            double u[VDS_MAX_WHEELS];
            for (size_t i = 0; i < n; ++i)
                u[i] = v.u_fd * test_uniform(&rng, 0.85, 1.15);
            normalize(&v, &p, u);
            if (ref_violation(&v, &p, u) > 1e-12)
                continue;
            ++feasible;
            vds_state st;
            assert_int_equal(vds_evaluate(&v, u, NULL, &st), VDS_OK);
            assert_true(st.eta_vmp <= r.state.eta_vmp * (1.0 + 1e-12));
        }
    }
    printf("%d feasible fixed-ratio configurations, none better than the optimum\n", feasible);
    assert_true(feasible > 1000);
}

/* U times c: eta divided by c, same slippages (scale invariance carried by the normalization). */
/* The work of a call (one-wheel law evaluations, vds_opt_result.iterations) is bounded: over
 * 1000 random constrained problems per n = 2..16 and normalization (tests/random_problem.h,
 * cold calls), the worst stays within WORK_PER_WHEEL n + WORK_BASE (docs/optimizer.md, "Bounds
 * on the work"). Deterministic: counts, not timings. */
#define WORK_PER_WHEEL 125
#define WORK_BASE 700
/* none's own, tighter guard (measured worst 849 at n = 16; the code before the fourth round's
 * margin steps took 1596 there, 1184 at n = 11, and fails it) */
#define WORK_PER_WHEEL_NONE 60
#define WORK_BASE_NONE 400
static void work_is_bounded(void **state)
{
    (void)state;
    uint64_t rng = 0x5EEDB0B0ULL;
    const vds_normalization norms[] = {VDS_NORM_RATIO_SUM, VDS_NORM_MEAN_SPEED, VDS_NORM_POWER,
                                       VDS_NORM_NONE};
    double budget_worst = 0.0; /* the largest |1 - budget_used| where the budget binds */
    int near_misses = 0;       /* answers leaving between 5e-12 and 1e-6 of the budget */
    for (size_t ni = 0; ni < 4; ++ni)
        for (size_t n = 2; n <= 16; ++n) {
            int worst = 0;
            long sum = 0;
            int solved = 0;
            for (int k = 0; k < 1000; ++k) {
                vds_vehicle v;
                vds_opt_problem p;
                test_random_problem(&rng, n, norms[ni], &v, &p);
                vds_opt_result r;
                const vds_status st = vds_optimize(&v, &p, NULL, &r);
                if (st != VDS_OK && st != VDS_INFEASIBLE && st != VDS_IMMOBILIZED)
                    fail_msg("n = %zu, %s: status %s", n, vds_normalization_name(norms[ni]),
                             vds_status_name(st));
                solved += st == VDS_OK;
                if (st == VDS_OK && norms[ni] != VDS_NORM_NONE) {
                    /* the budget: used up to a few OPT_BUDGET_TOL (1e-12, relative; measured
                     * up to 3e-12 where psi's noise ends the search), or left by a bound that
                     * depends on the speed, clearly (main before the relative psi left up to
                     * 3.6e-11 for mean-speed) */
                    const double left = 1.0 - r.budget_used;
                    budget_worst = fmax(budget_worst, left < 1e-6 ? fabs(left) : 0.0);
                    if (left < 1e-6 && left > 5e-12) {
                        near_misses++;
                        if (getenv("VDS_PRINT_WORK"))
                            printf("  %s n %zu k %d: 1 - budget_used = %.3g, work %d\n",
                                   vds_normalization_name(norms[ni]), n, k, left, r.iterations);
                    }
                }
                worst = r.iterations > worst ? r.iterations : worst;
                sum += r.iterations;
            }
            const int bound = norms[ni] == VDS_NORM_NONE
                                  ? WORK_PER_WHEEL_NONE * (int)n + WORK_BASE_NONE
                                  : WORK_PER_WHEEL * (int)n + WORK_BASE;
            if (getenv("VDS_PRINT_WORK"))
                printf("%-10s n %2zu: work mean %6.1f worst %5d (bound %d), %d solved\n",
                       vds_normalization_name(norms[ni]), n, (double)sum / 1000.0, worst, bound,
                       solved);
            if (worst > bound)
                fail_msg("n = %zu, %s: work %d above the bound %d", n,
                         vds_normalization_name(norms[ni]), worst, bound);
            assert_true(solved > 250);
        }
    printf("budget where it binds: max |1 - budget_used| %.2g; %d answers leave between 5e-12 and "
           "1e-6 of it\n",
           budget_worst, near_misses);
    assert_true(budget_worst <= 5e-12);
    assert_int_equal(near_misses, 0);
}

static void ratio_sum_scales(void **state)
{
    (void)state;
    vds_vehicle_spec s;
    vds_vehicle_preset("paper-4x4", &s);
    vds_opt_problem p;
    vds_opt_problem_default(&s.model, VDS_NORM_RATIO_SUM, &p);
    vds_opt_result a, b;
    assert_int_equal(vds_optimize(&s.model, &p, NULL, &a), VDS_OK);
    p.ratio_sum *= 1.25;
    assert_int_equal(vds_optimize(&s.model, &p, NULL, &b), VDS_OK);
    assert_close(b.state.eta_vmp, a.state.eta_vmp / 1.25, 1e-13);
    for (size_t i = 0; i < 4; ++i)
        assert_close(b.state.s[i], a.state.s[i], 1e-12);
}

/* A warm start gives the same answer as a cold one. */
static void warm_start_same_answer(void **state)
{
    (void)state;
    uint64_t rng = 0xABCDEF0123456789ULL;
    for (int t = 0; t < 200; ++t) {
        const vds_vehicle v = random_vehicle(&rng, 4);
        vds_opt_problem p;
        vds_opt_problem_default(&v, (vds_normalization)(t % 3), &p);
        if (!(p.power_W > 0.0))
            continue;
        vds_opt_warm warm;
        memset(&warm, 0, sizeof warm);
        vds_opt_result cold, hot;
        if (vds_optimize(&v, &p, &warm, &cold) != VDS_OK)
            continue;
        vds_vehicle w = v; /* the next control step: slightly different ground */
        w.wheel[1].traction.mu_px *= 1.01;
        vds_opt_result cold2;
        assert_int_equal(vds_optimize(&w, &p, NULL, &cold2), VDS_OK);
        assert_int_equal(vds_optimize(&w, &p, &warm, &hot), VDS_OK);
        assert_close(hot.state.eta_vmp, cold2.state.eta_vmp, 1e-12);
        for (size_t i = 0; i < 4; ++i)
            assert_close(hot.state.u[i], cold2.state.u[i], 1e-9);
    }
}

/* With skid allowed the warm start (the last step's structure solved first, as the incumbent)
 * changes the work, not the answer: on pairs of neighbouring steps (n = 4 and 8, a 1 % change of
 * one wheel's friction; 64 of the 120 random problems are compared: those the open differential
 * moves, so that the default power budget is positive, and that solve) warm and cold
 * agree to the speed search's tolerance, and the warm calls together do less work (law
 * evaluations, deterministic) than the cold ones (1.4 % less here: on random problems the
 * incumbent saves little, each probe already starts from the previous probe's structure). */
static void skid_warm_start_same_answer(void **state)
{
    (void)state;
    uint64_t rng = 0x5EED5EED12345678ULL;
    double work_cold = 0.0, work_warm = 0.0, worst = 0.0;
    int compared = 0;
    for (int t = 0; t < 120; ++t) {
        const size_t n = t % 2 ? 8 : 4;
        const vds_vehicle v = random_vehicle(&rng, n);
        vds_opt_problem p;
        vds_opt_problem_default(&v, (vds_normalization)(t % 3), &p);
        p.no_skid = 0;
        if (!(p.power_W > 0.0))
            continue;
        vds_opt_warm warm;
        memset(&warm, 0, sizeof warm);
        vds_opt_result first, cold, hot;
        if (vds_optimize(&v, &p, &warm, &first) != VDS_OK)
            continue;
        vds_vehicle w = v; /* the next step: slightly different ground */
        w.wheel[1].traction.mu_px *= 1.01;
        assert_int_equal(vds_optimize(&w, &p, NULL, &cold), VDS_OK);
        assert_int_equal(vds_optimize(&w, &p, &warm, &hot), VDS_OK);
        const double d = fabs(hot.state.eta_vmp - cold.state.eta_vmp) / cold.state.eta_vmp;
        worst = fmax(worst, d);
        if (!(d <= 1e-11))
            fail_msg("instance %d (n=%zu, %s): warm eta %.15f, cold %.15f", t, n,
                     vds_normalization_name(p.norm), hot.state.eta_vmp, cold.state.eta_vmp);
        work_cold += cold.iterations;
        work_warm += hot.iterations;
        ++compared;
    }
    printf("skid warm vs cold: %d pairs, max relative eta difference %.2g, work %.0f warm vs "
           "%.0f cold\n", compared, worst, work_warm, work_cold);
    assert_true(compared >= 60);
    assert_true(work_warm < work_cold);
}

/* A step of the benchmark's skid courses (bench/bench_optimize.c): paper-4x4's wheels, its axles
 * repeated for n = 8, with the step's rolling radii and friction and its F_sum; the problem is
 * the default ratio-sum one with skid allowed. */
static void skid_course_step(size_t n, const double *r0, const double *mu, double F_sum_N,
                             vds_vehicle *v, vds_opt_problem *p)
{
    vds_vehicle_spec spec;
    vds_vehicle_preset("paper-4x4", &spec);
    *v = spec.model;
    v->n = n;
    v->u_fd = 4.2999999999999998;
    v->omega0_rad_s = 38.302829093066102;
    v->F_sum_N = F_sum_N;
    for (size_t i = 0; i < n; ++i) {
        v->wheel[i].r0_m = r0[i];
        v->wheel[i].K_x_N = 290000.0;
        v->wheel[i].traction.law = VDS_TRACTION_EXPONENTIAL;
        v->wheel[i].traction.mu_px = mu[i];
        v->wheel[i].traction.R_z_N = i % 4 < 2 ? 16364.273999999999 : 26127.741000000002;
        v->wheel[i].traction.k = 4.7991540199999996;
    }
    vds_opt_problem_default(v, VDS_NORM_RATIO_SUM, p);
    p->no_skid = 0;
}

/* One such step, cold, against its measured work and the previous code's eta (relative
 * eta_tol), and NLopt from vds's answer and 3 random starts (rng seed): the checks the skid
 * one-step tests share; the result into *r for their own. */
static void skid_course_check(const char *label, size_t n, const double *r0, const double *mu,
                              double F_sum_N, uint64_t seed, int work_max, double eta_before,
                              double eta_tol, vds_opt_result *r)
{
    vds_vehicle v;
    vds_opt_problem p;
    skid_course_step(n, r0, mu, F_sum_N, &v, &p);
    uint64_t rng = seed;
    const ref_result nl = solve_and_reference(&v, &p, &rng, 3, r);
    printf("%s: work %d (at most %d), eta vds %.13f, NLopt %.13f\n", label, r->iterations,
           work_max, r->state.eta_vmp, nl.eta_vmp);
    assert_true(r->iterations <= work_max);
    assert_true(fabs(r->state.eta_vmp - eta_before) <= eta_tol * eta_before);
    assert_true(nl.ok && nl.eta_vmp - r->state.eta_vmp <= 1e-9);
}

/* A skid answer at a vertex (docs/optimizer.md, "Allowing skid"): step 140 of the benchmark's
 * skid course 1 (paper-4x4, ratio-sum, the default problem with skid allowed). Its optimum has
 * the front wheels braking at u_max on the saturated tail of the law and the rear ones at u_min;
 * above the speed where that vertex balances F_sum psi jumps over the budget, and the speed
 * search bisected to the jump: 19 211 law evaluations. The vertex's own force balance gives the
 * jump (vertex_event, skid.c): at most 6000, the same answer (the previous code's eta
 * 4.5359724287979, to 1e-12), at NLopt's eta, with every wheel at its ratio bound. */
static void skid_answer_at_a_vertex(void **state)
{
    (void)state;
    static const double r0[4] = {0.50655695744568952, 0.4990060374321183, 0.50611675481989049,
                                 0.50312719621486668};
    static const double mu[4] = {0.56675133177122516, 0.2271424878623754, 0.57682139308444036,
                                 0.52970174920367186};
    vds_opt_result r;
    skid_course_check("skid at a vertex", 4, r0, mu, 13828.239, 0xE7E4ULL, 6000, 4.5359724287979,
                      1e-12, &r);
    printf("  active %u %u %u %u\n", r.active[0], r.active[1], r.active[2], r.active[3]);
    for (size_t i = 0; i < 4; ++i)
        assert_true(r.active[i] & (i < 2 ? VDS_ACTIVE_U_MAX : VDS_ACTIVE_U_MIN));
}

/* A skid answer on psi's staircase (docs/optimizer.md, "Allowing skid", item 5): step 175 of the
 * benchmark's skid course 4 at n = 8 (paper-4x4's axles repeated, ratio-sum, skid allowed),
 * cold. A braking wheel climbs the saturated tail near the answer and psi steps by about 4e-7
 * over 1e-13 in ln V; the search bisected the steps: 122 334 law evaluations. Ended at the
 * global solve's resolution (SKID_PSI_NOISE): at most 112 000 (104 570; 50 915 with the steps in
 * the log of the distance to a vertex's balance, the next test), eta within 1e-11 of the previous
 * code's 3.0138331709473 (relative), at NLopt's. */
static void skid_staircase_ends_at_its_resolution(void **state)
{
    (void)state;
    static const double r0[8] = {0.51253443584600467, 0.50030332775599939, 0.49411645698347889,
                                 0.49605519199124631, 0.49905581567914054, 0.50064592359986859,
                                 0.49590026939032789, 0.50988044437041036};
    static const double mu[8] = {0.46434890253196504, 0.34590369051628955, 0.52734770071945769,
                                 0.56091613055454137, 0.46703660007094316, 0.37626525546461498,
                                 0.5909020404347326, 0.49149705089155682};
    vds_opt_result r;
    skid_course_check("skid staircase", 8, r0, mu, 27656.477999999999, 0x57A1ULL, 112000,
                      3.0138331709473, 1e-11, &r);
}

/* A skid answer above a vertex's balance (docs/optimizer.md, "Allowing skid", item 5): step 167
 * of the benchmark's skid course 4 at n = 8 (ratio-sum, skid allowed), cold. Above the speed
 * where the vertex balances F_sum psi rises like a logarithm of the distance to it (0.12 at
 * 4.9e-3 in ln V, 0.049 at 2.3e-7, 0.012 at 1.5e-9), and Newton's steps in ln V fell short one
 * after the other: 129 924 law evaluations. Newton's steps in ln(ln V - t_v) come within the
 * tolerance of the answer in two probes (the staircase there takes four more: 47 633; six and
 * 52 928 before a stalled psi was probed geometrically): at most 70 000, the same answer (the
 * previous code's eta
 * 3.61680025394825, to 1e-12 relative), at NLopt's. */
static void skid_log_distance_above_a_vertex(void **state)
{
    (void)state;
    static const double r0[8] = {0.51406287671119544, 0.49880820638739548, 0.49417706339077083,
                                 0.4940498520453907,  0.5034300950266356,  0.50181430434793217,
                                 0.49501616395015358, 0.50807345064629583};
    static const double mu[8] = {0.41668071597097689, 0.38305302159486354, 0.57979326996792979,
                                 0.51453771593811271, 0.45573318987476485, 0.35434123134459916,
                                 0.59515045014117474, 0.48002871196222285};
    vds_opt_result r;
    skid_course_check("skid above a vertex", 8, r0, mu, 27656.477999999999, 0x10C0ULL, 70000,
                      3.61680025394825, 1e-12, &r);
    assert_int_equal(r.status, VDS_OK);
}

/* The speed search's two ends on psi's resolution (docs/optimizer.md, "Allowing skid", item 5),
 * steps 290 and 294 of the benchmark's skid course 4 at n = 8 (ratio-sum, skid allowed), cold.
 * At step 290's answer psi took only the values 6.7e-11 and -1.1e-10 on its last five probes,
 * while the bracket was halved to 1.5 tolerances: 112 361 law evaluations. At step 294 psi sat at
 * -1.55e-6 on a plateau below a leap, Newton's steps went up about one tolerance each with psi
 * unchanged, then bisection from the bracket's middle: 107 582. Now the search ends on a Newton
 * step that crossed 0 at the resolution in a bracket of at most 32 tolerances, and a stalled psi
 * is probed geometrically from the fitting end: at most 90 000 and 75 000 (81 493 and 61 034), eta
 * within 1e-12 of the previous code's (relative), at NLopt's, and the speed at most 32
 * tolerances (3.2e-12 in ln V) below the previous code's, which was bracketed to 1.5. */
static void skid_search_ends_at_psi_resolution(void **state)
{
    (void)state;
    static const double r0[2][8] = {
        {0.50832978539840046, 0.49710974117955686, 0.50026191097691519, 0.49361721057397362,
         0.49505597534063256, 0.50526517802805171, 0.49854005939849033, 0.50462176217097832},
        {0.50727776645507139, 0.4974121846029525, 0.50014587793020071, 0.49485826975812836,
         0.49488695014283407, 0.50785301052069087, 0.50139751240478214, 0.50533122178714407}};
    static const double mu[2][8] = {
        {0.56409821547893668, 0.47253358749302143, 0.70889854035103494, 0.6645126297264583,
         0.56265356947065404, 0.48120932169576386, 0.4659486556114798, 0.57581326871205674},
        {0.59815454377660293, 0.49741895110412954, 0.69324205582261123, 0.72651120764032273,
         0.55982812363897705, 0.46316131965568585, 0.51901465765982047, 0.55939249174099814}};
    static const char *label[2] = {"skid staircase of two values", "skid plateau below a leap"};
    static const int work_max[2] = {90000, 75000};
    static const double eta_before[2] = {2.06087849453561, 3.53625274158082};
    static const double V_before[2] = {9.1852052350821509, 15.785901862464415};
    for (int q = 0; q < 2; ++q) {
        vds_opt_result r;
        skid_course_check(label[q], 8, r0[q], mu[q], 27656.477999999999, (uint64_t)(0x290 + q),
                          work_max[q], eta_before[q], 1e-12, &r);
        assert_int_equal(r.status, VDS_OK);
        const double below = log(V_before[q] / r.state.V_x_m_s);
        printf("  speed %.17g, %.2g in ln V below the previous code's\n", r.state.V_x_m_s, below);
        assert_true(below <= 32e-13);
    }
}

/* Cost phi_i of a wheel at slippage s (the normalizations' costs, docs/optimizer.md: the sum
 * of ratios is -omega_0 sum phi / V for ratio-sum, of inverse ratios V sum phi / omega_0 for
 * mean-speed, the power V sum phi for power), and whether the slip with force F is inside every
 * bound of p at speed V, with a margin of 1e-12 relative (the scan's points strictly inside). */
static double scan_phi(vds_normalization norm, double r, double s, double F)
{
    switch (norm) {
    case VDS_NORM_MEAN_SPEED: return 1.0 / (r * (1.0 - s));
    case VDS_NORM_POWER: return F / (1.0 - s);
    default: return -r * (1.0 - s);
    }
}

static int scan_feasible(const vds_vehicle *v, const vds_opt_problem *p, size_t i, double V,
                         double s, double F)
{
    const double m = 1e-12, u = v->omega0_rad_s * v->wheel[i].r0_m * (1.0 - s) / V;
    const double omega = v->omega0_rad_s / u, T = F * v->wheel[i].r0_m;
    return s < p->s_max && u > 0.0 && u >= p->u_min[i] * (1.0 + m) &&
           u <= p->u_max[i] * (1.0 - m) && omega <= p->omega_max_rad_s[i] * (1.0 - m) &&
           fabs(T) <= p->T_max_N_m[i] * (1.0 - m) && T * omega <= p->P_max_W[i] * (1.0 - m);
}

/* sum phi at the point of the balance sum F_i = F_sum given by the slips s[0 .. n - 2] of all
 * wheels but the last (its slip by the law's inverse), HUGE_VAL where that point leaves a bound
 * at V. */
static double scan_point(const vds_vehicle *v, const vds_opt_problem *p, double V, const double *s)
{
    const size_t last = v->n - 1;
    double F[VDS_MAX_WHEELS], F_last = v->F_sum_N;
    for (size_t i = 0; i < last; ++i) {
        F[i] = vds_traction_force(&v->wheel[i].traction, s[i], NULL);
        F_last -= F[i];
    }
    const double F_max = v->wheel[last].traction.mu_px * v->wheel[last].traction.R_z_N;
    if (!(fabs(F_last) < F_max * (1.0 - 1e-9)))
        return HUGE_VAL;
    const double s_last = vds_traction_slip(&v->wheel[last].traction, F_last);
    double Phi = 0.0;
    for (size_t i = 0; i <= last; ++i) {
        const double si = i < last ? s[i] : s_last, Fi = i < last ? F[i] : F_last;
        if (!scan_feasible(v, p, i, V, si, Fi))
            return HUGE_VAL;
        Phi += scan_phi(p->norm, v->wheel[i].r0_m, si, Fi);
    }
    return Phi;
}

/* The slip range [*a, *b] wheel i's ratio bounds (and s_max) give at speed V. */
static void scan_range(const vds_vehicle *v, const vds_opt_problem *p, size_t i, double V,
                       double *a, double *b)
{
    const double x = V / (v->omega0_rad_s * v->wheel[i].r0_m);
    *a = 1.0 - p->u_max[i] * x;
    *b = fmin(p->s_max, 1.0 - p->u_min[i] * x);
}

/* The skid solve's inner problem, global to its tolerance (docs/optimizer.md, "Allowing skid",
 * item 7), checked by a different method: at the answer's speed V the least sum phi over every
 * slip of the balance curve inside the bounds (n = 2: a scan of 20 000 points of s_1 over the
 * range its ratio bounds give at V, then 2000 around the best of them) is no lower than the
 * answer's, to 1e-10 relative. A lower point there would fit the budget at V with room left, so
 * a faster speed would fit. 120 random problems per normalization (random_problem.h, skid
 * allowed): for ratio-sum and mean-speed among them answers with a wheel braking, some on the
 * flat tail of its law (k |s| > 8); power's answers here do not brake. */
static void skid_inner_optimum_by_scan(void **state)
{
    (void)state;
    const vds_normalization norms[3] = {VDS_NORM_RATIO_SUM, VDS_NORM_MEAN_SPEED, VDS_NORM_POWER};
    uint64_t rng = test_seed(0x5CA7ULL);
    for (int ni = 0; ni < 3; ++ni) {
        int solved = 0, braking = 0, tail = 0;
        double worst = -HUGE_VAL;
        for (int k = 0; k < 120; ++k) {
            vds_vehicle v;
            vds_opt_problem p;
            test_random_problem(&rng, 2, norms[ni], &v, &p);
            if (p.norm == VDS_NORM_POWER && !(p.power_W > 0.0))
                continue;
            p.no_skid = 0;
            vds_opt_result r;
            if (vds_optimize(&v, &p, NULL, &r) != VDS_OK)
                continue;
            ++solved;
            const double V = r.state.V_x_m_s;
            double Phi = 0.0;
            for (size_t i = 0; i < 2; ++i) {
                Phi += scan_phi(p.norm, v.wheel[i].r0_m, r.state.s[i], r.state.F_x_N[i]);
                if (r.state.F_x_N[i] < 0.0) {
                    ++braking;
                    tail += v.wheel[i].traction.k * fabs(r.state.s[i]) > 8.0;
                }
            }
            double a, b;
            scan_range(&v, &p, 0, V, &a, &b);
            double best = HUGE_VAL, s_best = a;
            for (int q = 0; q <= 20000; ++q) {
                const double s1 = a + (b - a) * q / 20000.0, f = scan_point(&v, &p, V, &s1);
                if (f < best) {
                    best = f;
                    s_best = s1;
                }
            }
            const double h = (b - a) / 20000.0;
            for (int q = -1000; q <= 1000; ++q) {
                const double s1 = s_best + h * q / 1000.0;
                best = fmin(best, scan_point(&v, &p, V, &s1));
            }
            const double gap = (Phi - best) / fabs(Phi);
            worst = fmax(worst, gap);
            if (gap > 1e-10)
                printf("  problem %d: scan %.17g below the answer's %.17g\n", k, best, Phi);
            assert_true(gap <= 1e-10);
        }
        printf("skid inner optimum by scan, %s: %d solved (%d braking wheels, %d on the tail), "
               "the scan at most %.2g below the answer (relative)\n",
               vds_normalization_name(norms[ni]), solved, braking, tail, worst);
        assert_true(solved >= 100);
        assert_true(norms[ni] == VDS_NORM_POWER || (braking >= 20 && tail >= 2));
    }
}

/* Power's least sum phi at speed V, n = 3, over a 200 x 200 grid of (s_1, s_2) on the ranges the
 * ratio bounds give at V, s_3 from the balance by the law's inverse (HUGE_VAL if no grid point
 * is inside every bound). */
static double scan_power3(const vds_vehicle *v, const vds_opt_problem *p, double V)
{
    double a[2], b[2];
    for (size_t i = 0; i < 2; ++i)
        scan_range(v, p, i, V, &a[i], &b[i]);
    double best = HUGE_VAL;
    for (int q = 0; q <= 200; ++q)
        for (int w = 0; w <= 200; ++w) {
            const double s[2] = {a[0] + (b[0] - a[0]) * q / 200.0,
                                 a[1] + (b[1] - a[1]) * w / 200.0};
            best = fmin(best, scan_point(v, p, V, s));
        }
    return best;
}

/* Power with skid allowed: the speeds that fit need not form an interval (docs/optimizer.md,
 * "Allowing skid", item 8), and the search above the first speed that does not fit is certified
 * by a sufficient condition or a branch and bound. Checked on answers with a braking wheel
 * (n = 3, random_problem.h, skid allowed: about 12 in 3000 problems), by a different method: at 40 speeds from the answer to twice it, the least
 * power over a grid of the balance surface inside every bound (scan_power3) never fits the
 * budget; the same scan 0.3 % below the answer does fit on most of them (it resolves the
 * answer). */
static void power_skid_no_faster_speed_fits(void **state)
{
    (void)state;
    uint64_t rng = 0x3333ULL;
    int braking = 0, resolved = 0;
    for (int k = 0; k < 3000; ++k) {
        vds_vehicle v;
        vds_opt_problem p;
        test_random_problem(&rng, 3, VDS_NORM_POWER, &v, &p);
        if (!(p.power_W > 0.0))
            continue;
        p.no_skid = 0;
        vds_opt_result r;
        if (vds_optimize(&v, &p, NULL, &r) != VDS_OK)
            continue;
        if (!(r.state.F_x_N[0] < 0.0 || r.state.F_x_N[1] < 0.0 || r.state.F_x_N[2] < 0.0))
            continue;
        ++braking;
        const double V_star = r.state.V_x_m_s, V_below = V_star * (1.0 - 3e-3);
        resolved += V_below * scan_power3(&v, &p, V_below) <= p.power_W;
        for (int q = 1; q <= 40; ++q) {
            const double V = V_star * (1.0 + q / 40.0), P = V * scan_power3(&v, &p, V);
            if (P <= p.power_W * (1.0 - 1e-9))
                printf("  problem %d: answer %.9g m/s, but %.9g m/s fits (%.9g W <= %.9g W)\n", k,
                       V_star, V, P, p.power_W);
            assert_false(P <= p.power_W * (1.0 - 1e-9));
        }
    }
    printf("power, skid: %d braking answers, no faster speed fits on the scan; the scan fits "
           "0.3 %% below %d of them\n",
           braking, resolved);
    assert_true(braking >= 10 && resolved >= braking / 2);
}

/* Power's least sum phi at speed V, n = 2 or 3, by a scan of the balance surface inside every
 * bound: n = 2 2000 points of s_1 over the range its ratio bounds give at V, n = 3 a 100 x 100
 * grid of (s_1, s_2) (s_n from the balance by the law's inverse); then again within two steps of
 * the best point, ten times (a window 2.5e-4 as wide each time) (HUGE_VAL if no point is inside
 * every bound). */
static double scan_power_fine(const vds_vehicle *v, const vds_opt_problem *p, double V)
{
    const int m = v->n == 2 ? 2000 : 100, dims = (int)v->n - 1;
    double lo[2], hi[2], best = HUGE_VAL, at[2] = {0.0, 0.0};
    for (int i = 0; i < dims; ++i)
        scan_range(v, p, (size_t)i, V, &lo[i], &hi[i]);
    for (int pass = 0; pass < 11; ++pass) {
        double step[2] = {0.0, 0.0};
        for (int i = 0; i < dims; ++i)
            step[i] = (hi[i] - lo[i]) / m;
        for (int q = 0; q <= m; ++q)
            for (int w = 0; w <= (dims == 2 ? m : 0); ++w) {
                const double sl[2] = {lo[0] + step[0] * q, lo[1] + step[1] * w};
                const double Phi = scan_point(v, p, V, sl);
                if (Phi < best) {
                    best = Phi;
                    at[0] = sl[0];
                    at[1] = sl[1];
                }
            }
        if (!(best < HUGE_VAL))
            break;
        for (int i = 0; i < dims; ++i) { /* two steps either side of the best, in the range */
            double a, b;
            scan_range(v, p, (size_t)i, V, &a, &b);
            lo[i] = fmax(a, at[i] - 2.0 * step[i]);
            hi[i] = fmin(b, at[i] + 2.0 * step[i]);
        }
    }
    return best;
}

/* The counterexample to the interval property (docs/optimizer.md, "Allowing skid", item 8):
 * n = 3, every r0 0.5 m, omega_0 20 rad/s (V_a* = 10 m/s, eta = V / 10), F_sum 17050 N; wheel
 * A (mu 0.8, R_z 20650 N, k 10.6) never slower than 10 m/s (u_max 1), B (0.5, 1000 N, k 0.5) at
 * 1 .. 5.5 m/s (u_max 10, omega_max 11 rad/s), C (0.8, 29170 N, k 2.7) at 0.1 .. 100 m/s. */
static void island_problem(double P_W, vds_vehicle *v, vds_opt_problem *p)
{
    memset(v, 0, sizeof *v);
    v->n = 3;
    v->u_fd = 1.0;
    v->omega0_rad_s = 20.0;
    v->F_sum_N = 17050.0;
    const double mu[3] = {0.8, 0.5, 0.8}, R_z[3] = {20650.0, 1000.0, 29170.0};
    const double k[3] = {10.6, 0.5, 2.7}, u_max[3] = {1.0, 10.0, 100.0};
    for (size_t i = 0; i < 3; ++i) {
        v->wheel[i].r0_m = 0.5;
        v->wheel[i].K_x_N = 1e5;
        v->wheel[i].traction.law = VDS_TRACTION_EXPONENTIAL;
        v->wheel[i].traction.mu_px = mu[i];
        v->wheel[i].traction.R_z_N = R_z[i];
        v->wheel[i].traction.k = k[i];
    }
    vds_opt_problem_default(v, VDS_NORM_POWER, p);
    p->no_skid = 0;
    p->power_W = P_W;
    for (size_t i = 0; i < 3; ++i)
        p->u_max[i] = u_max[i];
    p->omega_max_rad_s[1] = 11.0;
}

/* The answer fits and is the fastest speed that does: the model at its ratios (vds_evaluate)
 * gives its speed and a power within the budget; with scan > 0, the scan fits at no speed from
 * 0.01 % above it to twice it, and with scan > 1 it fits 0.1 % below it (the scan resolves the
 * answer). (The scan needs finite ratio bounds.) */
static void power_answer_is_the_fastest_fit(const vds_vehicle *v, const vds_opt_problem *p,
                                            const vds_opt_result *r, int scan)
{
    vds_state m;
    assert_int_equal(vds_evaluate(v, r->state.u, NULL, &m), VDS_OK);
    assert_close(m.V_x_m_s, r->state.V_x_m_s, 1e-9 * r->state.V_x_m_s);
    double P_sum = 0.0;
    for (size_t i = 0; i < v->n; ++i)
        P_sum += m.power_W[i];
    assert_true(P_sum <= p->power_W + 1e-9 * fabs(p->power_W));
    const double V = r->state.V_x_m_s;
    if (scan > 1)
        assert_true(0.999 * V * scan_power_fine(v, p, 0.999 * V) <= p->power_W);
    for (int q = 0; q <= 40 && scan > 0; ++q) {
        const double W = V * (1.0001 + q / 40.0);
        assert_false(W * scan_power_fine(v, p, W) <= p->power_W);
    }
}

/* Power with skid allowed: the speeds that fit need not be one interval (docs/optimizer.md,
 * "Allowing skid", item 8), and the answer is found past a gap, or above a slowest speed that
 * does not fit. The island of island_problem at three budgets: eta as a bisection on the least
 * power of an independent evaluator gave it (grid and NLopt checked; the search stopped at the
 * no-skid optimum's 0.29-0.52 before), the answer the fastest fit by the scan. Then n = 2 with
 * a braking load (F_sum -500 N, P 1000 W, wheel 1 at u_max 10, wheel 2 at 1.2), called
 * infeasible before, where the answer is none's (the fastest ratios, which need -50 kW); and a
 * driving load with the no-skid problem infeasible (F_sum 300 N, P 14 kW, wheel 1 at 1 .. 5 m/s,
 * wheel 2 at 8 m/s or more), where 5.75 m/s fits (eta 0.575 by the scan's point). */
static void power_skid_islands(void **state)
{
    (void)state;
    const double budget[3] = {166700.0, 167000.0, 167500.0};
    const double eta[3] = {0.802648472, 0.830361102, 0.847980328};
    for (int j = 0; j < 3; ++j) {
        vds_vehicle v;
        vds_opt_problem p;
        island_problem(budget[j], &v, &p);
        vds_opt_result r;
        assert_int_equal(vds_optimize(&v, &p, NULL, &r), VDS_OK);
        assert_close(r.state.eta_vmp, eta[j], 1e-8);
        power_answer_is_the_fastest_fit(&v, &p, &r, 2);
        vds_opt_problem q = p;
        q.no_skid = 1;
        vds_opt_result r0;
        assert_int_equal(vds_optimize(&v, &q, NULL, &r0), VDS_OK);
        assert_true(r0.state.eta_vmp < 0.53); /* the run the search stopped at */
    }
    for (int j = 0; j < 2; ++j) {
        vds_vehicle v;
        memset(&v, 0, sizeof v);
        v.n = 2;
        v.u_fd = 1.0;
        v.omega0_rad_s = 20.0;
        v.F_sum_N = j == 0 ? -500.0 : 300.0;
        for (size_t i = 0; i < 2; ++i) {
            v.wheel[i].r0_m = 0.5;
            v.wheel[i].K_x_N = 1e5;
            v.wheel[i].traction.law = VDS_TRACTION_EXPONENTIAL;
            v.wheel[i].traction.mu_px = 0.8;
            v.wheel[i].traction.R_z_N = 5000.0;
            v.wheel[i].traction.k = 10.0;
        }
        vds_opt_problem p;
        vds_opt_problem_default(&v, VDS_NORM_POWER, &p);
        p.no_skid = 0;
        p.power_W = j == 0 ? 1000.0 : 14000.0;
        p.u_max[0] = 10.0;
        p.u_max[1] = j == 0 ? 1.2 : 1.25;
        if (j == 1)
            p.omega_max_rad_s[0] = 10.0;
        vds_opt_result r;
        assert_int_equal(vds_optimize(&v, &p, NULL, &r), VDS_OK);
        /* (j = 0: the answer at the top of the admissible speeds, every wheel at u_min, where
         * the scan's grid steps over the sliver of balanced points below it) */
        power_answer_is_the_fastest_fit(&v, &p, &r, j == 1 ? 2 : 1);
        if (j == 0) {
            vds_opt_problem q = p;
            q.norm = VDS_NORM_NONE;
            vds_opt_result rn;
            assert_int_equal(vds_optimize(&v, &q, NULL, &rn), VDS_OK);
            assert_close(r.state.eta_vmp, rn.state.eta_vmp, 1e-9 * rn.state.eta_vmp);
        } else {
            assert_true(r.state.eta_vmp >= 0.575 && r.state.eta_vmp <= 0.6);
        }
    }
}

/* Two power skid problems from the review of the ninth round (every other field the default,
 * K_x 1e5 N): with P = 0 (a braking load, F_sum -5510 N, n = 3) psi had no scale (the gap was
 * divided by 1e-300) and the speed search ended capped, VDS_ERR_NO_CONVERGENCE; the answer is
 * 69.1147643 m/s, where P = 1e-6 W converges too. And two wheels with no u_max and a torque
 * limit (n = 3, P 3375.47 W): the slowest admissible speed, 1e-11 m/s, was searched for across
 * a margin that rounding holds at exactly 0, 200 steps of half a tolerance, and the cap made the
 * answer VDS_ERR_NO_CONVERGENCE; a scan fits at 7.3429 m/s (model-checked by the review). Both
 * now VDS_OK, the answer the fastest fit by the scan. */
static void power_skid_review_cases(void **state)
{
    (void)state;
    for (int j = 0; j < 2; ++j) {
        vds_vehicle v;
        memset(&v, 0, sizeof v);
        v.n = 3;
        static const double r0[2][3] = {{0.64359298126481823, 0.64120832752352663,
                                         0.3827303997191539},
                                        {0.41649365518363701, 0.30618732926690823,
                                         0.34179908880446774}};
        static const double mu[2][3] = {{0.70420011977740005, 0.66119510174725249,
                                         1.1119081261073347},
                                        {0.56223716031136572, 0.85189716028272089,
                                         1.4927055473939841}};
        static const double R_z[2][3] = {{10750.456675959484, 725.29466039662304,
                                          28637.889294735822},
                                         {6127.672610790315, 18513.138248308605,
                                          4712.8303254947805}};
        static const double k[2][3] = {{26.179954851207615, 0.67042895787243295,
                                        4.460380067585775},
                                       {0.55437092918299269, 0.080707241157001119,
                                        42.216046877269868}};
        v.u_fd = j == 0 ? 1.0 : 7.0277819596555835;
        v.omega0_rad_s = j == 0 ? 16.226093432830929 : 278.964909907893;
        v.F_sum_N = j == 0 ? -5510.08653084056 : 293.30437987709274;
        for (size_t i = 0; i < 3; ++i) {
            v.wheel[i].r0_m = r0[j][i];
            v.wheel[i].K_x_N = 1e5;
            v.wheel[i].traction.law = VDS_TRACTION_EXPONENTIAL;
            v.wheel[i].traction.mu_px = mu[j][i];
            v.wheel[i].traction.R_z_N = R_z[j][i];
            v.wheel[i].traction.k = k[j][i];
        }
        vds_opt_problem p;
        vds_opt_problem_default(&v, VDS_NORM_POWER, &p);
        p.no_skid = 0;
        if (j == 0) {
            p.power_W = 0.0;
            p.u_max[0] = 0.86082842881724475;
            p.u_max[1] = 8.4998376453549707;
            p.u_max[2] = 40.45130280687831;
            p.omega_max_rad_s[1] = 6.887352697321381;
        } else {
            p.power_W = 3375.4680559184262;
            static const double u_min[3] = {0.0, 6.1405259460133861, 12.81787291187371};
            static const double T_max[3] = {HUGE_VAL, 332.76868296344668, 143.79906436131284};
            static const double P_max[3] = {HUGE_VAL, 955.53562224654797, 11896.233209622631};
            for (size_t i = 0; i < 3; ++i) {
                p.u_min[i] = u_min[i];
                p.u_max[i] = i == 0 ? 11.911891561043504 : HUGE_VAL;
                p.T_max_N_m[i] = T_max[i];
                p.P_max_W[i] = P_max[i];
            }
        }
        vds_opt_result r;
        assert_int_equal(vds_optimize(&v, &p, NULL, &r), VDS_OK);
        printf("power skid review case %d: V %.10g m/s, work %d\n", j, r.state.V_x_m_s,
               r.iterations);
        if (j == 0)
            assert_close(r.state.V_x_m_s, 69.1147643, 1e-6);
        else
            assert_true(r.state.V_x_m_s >= 7.3429);
        /* (j = 1: no u_max on two wheels, which the scan cannot grid: the model check only) */
        power_answer_is_the_fastest_fit(&v, &p, &r, j == 0 ? 1 : 0);
    }
}

/* The review's skid streams (docs/optimizer.md, "Allowing skid", item 5): family 1 is
 * random_problem.h's problems with skid allowed, n = 2 + id % 7, the normalization (id / 7) % 4;
 * family 2 the same with k in [0.3, 2], braking loads in 30 % of them and ratio, torque, power and
 * motor-speed limits drawn anew (n = 2 + id % 5). Problem id of family fam into *v, *p. */
static void review_skid_problem(int fam, long id, vds_vehicle *v, vds_opt_problem *p)
{
    uint64_t rng = test_seed(1000 + (uint64_t)fam);
    for (long q = 0; q <= id; ++q) {
        const size_t n = 2 + (size_t)(q % (fam == 1 ? 7 : 5));
        const vds_normalization norm = (vds_normalization)((q / (fam == 1 ? 7 : 5)) % 4);
        test_random_problem(&rng, n, norm, v, p);
        if (fam == 2) {
            double cap = 0.0;
            for (size_t i = 0; i < n; ++i) {
                v->wheel[i].traction.k = test_uniform(&rng, 0.3, 2.0);
                cap += v->wheel[i].traction.mu_px * v->wheel[i].traction.R_z_N;
            }
            if (test_uniform(&rng, 0, 1) < 0.3)
                v->F_sum_N = test_uniform(&rng, -0.6, 0.05) * cap;
            vds_opt_problem_default(v, norm, p);
            const double Fa = fabs(v->F_sum_N) > 0.05 * cap ? fabs(v->F_sum_N) : 0.05 * cap;
            test_random_limits(&rng, v, 0.5, 0.5, Fa, p);
        }
        p->no_skid = 0;
    }
}

/* Skid problems the review of the seventh round found (docs/optimizer.md, "Allowing skid"):
 * family 1's 67818, where the flat-stretch rule's balance test and candidate()'s rounded to
 * either side of ftol and the stretch was split until the interval budget ran out (reported
 * VDS_BUDGET_REACHED at 43 173 law evaluations; the previous code's 3209); family 2's 49521,
 * called infeasible at the slowest admissible speed, a power cap an ulp below the lower bound;
 * family 1's 34695 and 82268, where the speed search stopped on a Newton step below the
 * tolerance with psi at -0.24 (a slope of 1e24 at a vertex): eta 0.36 % and 19 % low. From the
 * review of the eighth round, family 1's 127270 (mean-speed), where Newton's steps from above
 * reached psi = 2.2e-16 and the vertex step still ran, giving the bracket a fitting end far below
 * from which Illinois crept up in halvings: 39 847 law evaluations (1953 before the response's
 * rounding changed). From the ninth round, family 1's 144274 (power, n = 6), called infeasible
 * at the slowest admissible speed where faster ones fit (the branch and bound of item 8 finds
 * eta 0.96457648). Each now solved (VDS_OK) at NLopt's eta from vds's answer and three random
 * starts (never better by more than 1e-9), 67818 within 5000 law evaluations and 127270 within
 * 4000 (1965). */
static void skid_review_problems(void **state)
{
    (void)state;
    static const struct { int fam; long id; double eta_min; int work_max; } cases[6] = {
        {1, 67818, 0.0, 5000},          {2, 49521, 0.0, 0},    {1, 34695, 3.80579460694, 0},
        {1, 82268, 9.2749618834, 0}, {1, 127270, 0.0, 4000}, {1, 144274, 0.964576484, 0}};
    for (int q = 0; q < 6; ++q) {
        vds_vehicle v;
        vds_opt_problem p;
        review_skid_problem(cases[q].fam, cases[q].id, &v, &p);
        vds_opt_result r;
        uint64_t rng = 0x5E71EULL + (uint64_t)(unsigned)q;
        const ref_result nl = solve_and_reference(&v, &p, &rng, 3, &r);
        printf("review, family %d problem %ld (%s, n = %zu): work %d, eta vds %.12f, NLopt %.12f\n",
               cases[q].fam, cases[q].id, vds_normalization_name(p.norm), v.n, r.iterations,
               r.state.eta_vmp, nl.eta_vmp);
        assert_true(nl.ok && nl.eta_vmp - r.state.eta_vmp <= 1e-9);
        assert_true(r.state.eta_vmp >= cases[q].eta_min);
        if (cases[q].work_max > 0)
            assert_true(r.iterations <= cases[q].work_max);
    }
}

/* Mean-speed skid problems of the review's low-k family (family 2) where a braking wheel's
 * optimum lies near the lower end of its rising piece (m' = 0 there, k < 2): the response to a
 * multiplier moved from one ulp of lambda to the next by 5e-13 in s (its h carried the rounding
 * of ln lambda), the force sum by 5e-9 N, above the balance tolerance, so no multiplier met it
 * and structures were lost. 117625 stopped its speed search at a probe called infeasible (eta
 * 0.26 % below NLopt's), 116549 kept a worse structure (eta 52 % below), 184346 (4.4 % below),
 * 58706 ended in VDS_ERR_NO_CONVERGENCE (the response wandering within 5e-9 of its root),
 * 109465 in VDS_INFEASIBLE, and 160548, solved once h was relative, stayed 4.6e-6 below (the
 * force sum 4e-8 N apart at neighbouring multipliers). Now h is taken relative to the piece's
 * end, a rising structure whose bracket in asinh(lambda) closes off the balance is bisected in
 * lambda, and where no multiplier meets it, in the slip of its steepest wheel (skid.c): each
 * solved, at NLopt's eta from vds's answer and three random starts (never better by more than
 * 1e-9, absolute), and at least the eta NLopt found with 40 starts less 1e-9 (relative). */
static void mean_speed_skid_flat_marginal(void **state)
{
    (void)state;
    static const struct { long id; double eta_min; } cases[6] = {
        {117625, 0.948690031177}, {116549, 1.493619657774}, {184346, 1.259702201632},
        {58706, 1.707552153044},  {109465, 1.656796802688}, {160548, 1.749137451553}};
    for (int q = 0; q < 6; ++q) {
        vds_vehicle v;
        vds_opt_problem p;
        review_skid_problem(2, cases[q].id, &v, &p);
        assert_int_equal(p.norm, VDS_NORM_MEAN_SPEED);
        vds_opt_result r;
        uint64_t rng = 0xF1A7ULL + (uint64_t)(unsigned)q;
        const ref_result nl = solve_and_reference(&v, &p, &rng, 3, &r);
        printf("flat marginal, family 2 problem %ld (n = %zu): work %d, eta vds %.12f, NLopt "
               "%.12f\n", cases[q].id, v.n, r.iterations, r.state.eta_vmp, nl.eta_vmp);
        assert_true(nl.ok && nl.eta_vmp - r.state.eta_vmp <= 1e-9);
        assert_true(r.state.eta_vmp >= cases[q].eta_min * (1.0 - 1e-9));
    }
}

/* Skid with a looser tol_rel (1e-9): the review of the eighth round found the answers far below
 * the default tolerance's, power's speed 95 % lower on family 2's 12952 and 52 % on family 1's
 * 54643, mean-speed's 19 % on family 1's 58107, 659 of the 400 000 called infeasible: the
 * responses' slips were solved to tol_rel, far more coarsely than the force balance's tolerance
 * asks, and structures were lost. Now the responses keep SKID_RESPONSE_TOL (1e-15) whatever
 * tol_rel is, and tol_rel sets the speed search's tolerance only: each solved, eta within 1e-6
 * (relative) of the default tolerance's (the previous code: 17.750 against 1.026 on 12952). */
static void skid_loose_tolerance(void **state)
{
    (void)state;
    static const struct { int fam; long id; } cases[3] = {{2, 12952}, {1, 54643}, {1, 58107}};
    for (int q = 0; q < 3; ++q) {
        vds_vehicle v;
        vds_opt_problem p;
        review_skid_problem(cases[q].fam, cases[q].id, &v, &p);
        vds_opt_result r_def, r_loose;
        assert_int_equal(vds_optimize(&v, &p, NULL, &r_def), VDS_OK);
        p.tol_rel = 1e-9;
        assert_int_equal(vds_optimize(&v, &p, NULL, &r_loose), VDS_OK);
        const double rel = (r_loose.state.eta_vmp - r_def.state.eta_vmp) / r_def.state.eta_vmp;
        printf("loose tolerance, family %d problem %ld (%s): eta %.12f at 1e-15, %.12f at 1e-9 "
               "(%.2g)\n", cases[q].fam, cases[q].id, vds_normalization_name(p.norm),
               r_def.state.eta_vmp, r_loose.state.eta_vmp, rel);
        assert_true(fabs(rel) <= 1e-6);
    }
}

/* Power with skid allowed and a loose finite u_max: a looser bound never lowers the optimum.
 * At u_max = 150-1000 u_fd the slip range reached k |s| > 709.78, where expm1 overflowed in the
 * marginal cost's sign test, which then labelled the whole range falling: answers 2-7x too slow
 * (0.98 at 100 u_fd, 0.45 at 300, 0.14 at 1000 on the review's first problem). Power's pieces
 * are rising by the proof (wheel_breaks) and are labelled so without a test: over 40 random
 * problems (n = 2..4, half braking) eta at u_max = 1000 u_fd is at least eta at 2 u_fd. */
static void power_skid_loose_u_max(void **state)
{
    (void)state;
    uint64_t rng = test_seed(4242);
    int compared = 0;
    for (int id = 0; id < 40; ++id) {
        const size_t n = 2 + (size_t)(id % 3);
        vds_vehicle v;
        vds_opt_problem p;
        test_random_problem(&rng, n, VDS_NORM_POWER, &v, &p);
        double cap = 0.0;
        for (size_t i = 0; i < n; ++i)
            cap += v.wheel[i].traction.mu_px * v.wheel[i].traction.R_z_N;
        if (id % 2)
            v.F_sum_N = -test_uniform(&rng, 0.05, 0.6) * cap;
        vds_opt_problem_default(&v, VDS_NORM_POWER, &p);
        p.no_skid = 0;
        double eta[2] = {0.0, 0.0};
        int ok = 1;
        for (int w = 0; w < 2; ++w) {
            for (size_t i = 0; i < n; ++i)
                p.u_max[i] = (w == 0 ? 2.0 : 1000.0) * v.u_fd;
            vds_opt_result r;
            ok &= vds_optimize(&v, &p, NULL, &r) == VDS_OK;
            eta[w] = r.state.eta_vmp;
        }
        if (!ok)
            continue;
        ++compared;
        if (eta[1] < eta[0] * (1.0 - 1e-12))
            printf("  problem %d: eta %.17g at 2 u_fd, %.17g at 1000 u_fd\n", id, eta[0], eta[1]);
        assert_true(eta[1] >= eta[0] * (1.0 - 1e-12));
    }
    printf("power, skid, u_max 2 and 1000 u_fd: %d problems, never lower with the looser bound\n",
           compared);
    assert_true(compared >= 10);
}

/* The result is not cleared first (optimize.c): a call that succeeds writes every field and
 * every entry at i < n, one that fails leaves it zeroed but for the status, the normalization,
 * the work and speed_bounded, whatever the caller's struct held. Against calls on a zeroed
 * result, bit for bit, every normalization, with and without skid. */
static void result_written_whatever_it_held(void **state)
{
    (void)state;
    uint64_t rng = test_seed(41);
    int failed = 0, solved = 0;
    for (int t = 0; t < 400; ++t) {
        const size_t n = 2 + (size_t)(t % 5);
        vds_vehicle v = random_vehicle(&rng, n);
        if (t % 7 == 0) /* some immobilized */
            v.F_sum_N *= 3.0;
        vds_opt_problem p;
        vds_opt_problem_default(&v, (vds_normalization)(t % 4), &p);
        p.no_skid = t % 3 != 0;
        vds_opt_result zeroed, garbage;
        memset(&zeroed, 0, sizeof zeroed);
        memset(&garbage, 0xA5, sizeof garbage); /* every double a finite junk value */
        const vds_status st = vds_optimize(&v, &p, NULL, &zeroed);
        assert_int_equal(vds_optimize(&v, &p, NULL, &garbage), st);
        assert_int_equal(garbage.status, st);
        assert_int_equal(garbage.norm, p.norm);
        assert_int_equal(garbage.iterations, zeroed.iterations);
        assert_int_equal(garbage.speed_bounded, zeroed.speed_bounded);
        assert_true(memcmp(&garbage.log_lambda, &zeroed.log_lambda, sizeof(double)) == 0);
        assert_true(memcmp(&garbage.budget_used, &zeroed.budget_used, sizeof(double)) == 0);
        const vds_state *a = &garbage.state, *b = &zeroed.state;
        if (st != VDS_OK && st != VDS_BUDGET_REACHED) {
            ++failed;
            vds_opt_result z;
            memset(&z, 0, sizeof z);
            z.status = st;
            z.norm = p.norm;
            z.iterations = zeroed.iterations;
            z.speed_bounded = zeroed.speed_bounded;
            assert_true(memcmp(&garbage, &z, sizeof z) == 0);
            assert_true(memcmp(&zeroed, &z, sizeof z) == 0);
            continue;
        }
        ++solved;
        assert_int_equal(a->n, n);
        test_assert_same_state(a, b);
        for (size_t i = 0; i < n; ++i)
            assert_int_equal(garbage.active[i], zeroed.active[i]);
    }
    assert_true(failed >= 40 && solved >= 200); /* both kinds, and more than a few */
}

static void bad_problems_and_impossible_states(void **state)
{
    (void)state;
    vds_vehicle_spec s;
    vds_vehicle_preset("paper-4x4", &s);
    vds_opt_problem p;
    vds_opt_result r;
    vds_opt_problem_default(&s.model, VDS_NORM_RATIO_SUM, &p);
    p.ratio_sum = -1.0;
    assert_int_equal(vds_optimize(&s.model, &p, NULL, &r), VDS_ERR_INVALID);
    vds_opt_problem_default(&s.model, VDS_NORM_NONE, &p);
    for (size_t i = 0; i < 4; ++i)
        p.u_min[i] = 0.0;
    assert_int_equal(vds_optimize(&s.model, &p, NULL, &r), VDS_ERR_INVALID); /* unbounded */
    vds_opt_problem_default(&s.model, VDS_NORM_RATIO_SUM, &p);
    p.u_max[2] = NAN;
    assert_int_equal(vds_optimize(&s.model, &p, NULL, &r), VDS_ERR_INVALID);
    /* a ratio-sum budget below 4 u_min cannot be used up: the ratio bounds decide, and the
     * optimum is the one with bounds only (none) */
    vds_opt_problem_default(&s.model, VDS_NORM_RATIO_SUM, &p);
    p.ratio_sum = 4.0 * 0.05 * 4.3;
    assert_int_equal(vds_optimize(&s.model, &p, NULL, &r), VDS_OK);
    assert_true(r.speed_bounded);
    assert_close(r.budget_used, p.ratio_sum / (4.0 * 0.43), 1e-9 * r.budget_used);
    vds_opt_result rn;
    vds_opt_problem q;
    vds_opt_problem_default(&s.model, VDS_NORM_NONE, &q);
    assert_int_equal(vds_optimize(&s.model, &q, NULL, &rn), VDS_OK);
    assert_close(r.state.V_x_m_s, rn.state.V_x_m_s, 1e-12 * rn.state.V_x_m_s);
    for (size_t i = 0; i < 4; ++i)
        assert_close(r.state.u[i], 0.43, 1e-9);
    vds_vehicle stuck = s.model;
    stuck.F_sum_N = 1e6;
    vds_opt_problem_default(&stuck, VDS_NORM_RATIO_SUM, &p);
    assert_int_equal(vds_optimize(&stuck, &p, NULL, &r), VDS_IMMOBILIZED);
    vds_vehicle down = s.model;
    down.F_sum_N = -2000.0;
    vds_opt_problem_default(&s.model, VDS_NORM_RATIO_SUM, &p);
    assert_int_equal(vds_optimize(&down, &p, NULL, &r), VDS_INFEASIBLE); /* no skid: no braking */
    p.no_skid = 0;
    assert_int_equal(vds_optimize(&down, &p, NULL, &r), VDS_OK);
    double sum_F = 0.0;
    for (size_t i = 0; i < 4; ++i)
        sum_F += r.state.F_x_N[i];
    assert_close(sum_F, -2000.0, 1e-6);
    for (size_t i = 0; i < 4; ++i)
        p.u_max[i] = HUGE_VAL; /* skidding without a lowest slip (no u_max, no torque limit) */
    assert_int_equal(vds_optimize(&down, &p, NULL, &r), VDS_ERR_INVALID);
    /* no load: the wheels need no power at any speed, so every budget P >= 0 gives the optimum
     * with bounds only (P = 10 W used to be "infeasible" while P = 0 was ok) */
    vds_vehicle free_rolling = s.model;
    free_rolling.F_sum_N = 0.0;
    vds_opt_problem_default(&free_rolling, VDS_NORM_POWER, &p);
    p.power_W = 0.0;
    assert_int_equal(vds_optimize(&free_rolling, &p, NULL, &rn), VDS_OK);
    const double budgets_W[] = {1e-3, 10.0, 5e4};
    for (size_t b = 0; b < 3; ++b) {
        p.power_W = budgets_W[b];
        assert_int_equal(vds_optimize(&free_rolling, &p, NULL, &r), VDS_OK);
        assert_true(r.speed_bounded);
        assert_close(r.state.V_x_m_s, rn.state.V_x_m_s, 1e-9 * rn.state.V_x_m_s);
    }
    assert_string_equal(vds_normalization_name(VDS_NORM_MEAN_SPEED), "mean-speed");
    vds_normalization nm;
    assert_int_equal(vds_normalization_parse("power", &nm), 0);
    assert_int_equal(nm, VDS_NORM_POWER);
    assert_int_equal(vds_normalization_parse("powe", &nm), -1);
}

/* Open differentials: equal torques, sum of forces F_sum, mean wheel speed omega_0 / u_fd, and
 * the model at the same wheel speeds gives the same vehicle speed. */
static void open_differential_hand_computation(void **state)
{
    (void)state;
    vds_vehicle_spec s;
    vds_vehicle_preset("paper-4x4", &s);
    vds_state o;
    assert_int_equal(vds_open_differential(&s.model, &o), VDS_OK);
    const double T = 13828.239 / (2.0 / 0.5037457 + 2.0 / 0.5);
    double mean_omega = 0.0;
    for (size_t i = 0; i < 4; ++i) {
        assert_close(o.torque_N_m[i], T, 1e-9);
        const double F = T / s.model.wheel[i].r0_m;
        const double M = 0.5 * s.model.wheel[i].traction.R_z_N;
        assert_close(o.s[i], -log(1.0 - F / M) / 4.79915402, 1e-13);
        mean_omega += o.omega_rad_s[i] / 4.0;
    }
    assert_close(mean_omega, s.model.omega0_rad_s / 4.3, 1e-12);
    vds_state m;
    assert_int_equal(vds_evaluate(&s.model, o.u, NULL, &m), VDS_OK);
    assert_close(m.V_x_m_s, o.V_x_m_s, 1e-12);
    for (size_t i = 0; i < 4; ++i)
        assert_close(m.F_x_N[i], o.F_x_N[i], 1e-7);
    assert_close(o.eta_vmp, o.eta_vmp_eq30, 1e-13);
    /* the weakest wheel caps them all */
    vds_vehicle weak = s.model;
    weak.wheel[0].traction.mu_px = 0.1;
    assert_int_equal(vds_open_differential(&weak, &o), VDS_IMMOBILIZED);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(table2_from_the_optimizer),
        cmocka_unit_test(ratio_sum_equalizes_slope_over_radius),
        cmocka_unit_test(random_instances_against_nlopt),
        cmocka_unit_test(large_instances_against_nlopt),
        cmocka_unit_test(once_missed_problems_are_solved),
        cmocka_unit_test(box_edge_is_not_called_infeasible),
        cmocka_unit_test(far_steps_keep_their_direction),
        cmocka_unit_test(mean_speed_slips_next_to_one),
        cmocka_unit_test(edge_search_in_log_distance),
        cmocka_unit_test(optimum_beats_feasible_fixed_ratios),
        cmocka_unit_test(work_is_bounded),
        cmocka_unit_test(ratio_sum_scales),
        cmocka_unit_test(warm_start_same_answer),
        cmocka_unit_test(skid_warm_start_same_answer),
        cmocka_unit_test(skid_answer_at_a_vertex),
        cmocka_unit_test(skid_staircase_ends_at_its_resolution),
        cmocka_unit_test(skid_log_distance_above_a_vertex),
        cmocka_unit_test(skid_search_ends_at_psi_resolution),
        cmocka_unit_test(skid_inner_optimum_by_scan),
        cmocka_unit_test(power_skid_no_faster_speed_fits),
        cmocka_unit_test(power_skid_islands),
        cmocka_unit_test(power_skid_review_cases),
        cmocka_unit_test(skid_review_problems),
        cmocka_unit_test(mean_speed_skid_flat_marginal),
        cmocka_unit_test(skid_loose_tolerance),
        cmocka_unit_test(power_skid_loose_u_max),
        cmocka_unit_test(result_written_whatever_it_held),
        cmocka_unit_test(bad_problems_and_impossible_states),
        cmocka_unit_test(open_differential_hand_computation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
