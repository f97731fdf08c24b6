/* Property tests over 100 000 random valid parameter sets (n = 2 .. 8), and the controller's
 * boundary: non-finite inputs are rejected, the last valid output is held and flagged. */
#include "test_util.h"

#include <string.h>

#include "vds/controller.h"
#include "vds/driveline.h"
#include "vds/optimize.h"
#include "vds/vehicle_file.h"

static const test_ranges ranges = {{1.5, 15.0}, {0.2, 0.9},  {1e4, 1e6}, {0.05, 1.2},
                                   {1e3, 6e4},   {1.0, 30.0}, {0.5, 30.0}, {0.0, 0.9}};

static vds_vehicle random_vehicle(uint64_t *rng, size_t n)
{
    return test_random_vehicle(rng, n, &ranges);
}

static void properties_over_100000_random_sets(void **state)
{
    (void)state;
    uint64_t rng = 0x5DEECE66DULL;
    const int sets = 100000;
    int solved = 0, optimized = 0, compared_points = 0, not_optimized[2][3] = {{0}};
    for (int t = 0; t < sets; ++t) {
        const size_t n = 2 + (size_t)(t % 7);
        const vds_vehicle v = random_vehicle(&rng, n);
        double cap = 0.0;
        for (size_t i = 0; i < n; ++i)
            cap += v.wheel[i].traction.mu_px * v.wheel[i].traction.R_z_N;
        double u[VDS_MAX_WHEELS];
        for (size_t i = 0; i < n; ++i)
            u[i] = test_uniform(&rng, 0.1, 2.0) * v.u_fd;
        vds_state st;
        const vds_status s = vds_evaluate(&v, u, NULL, &st);
        if (s == VDS_OK) {
            ++solved;
            /* Eq. (26) residual, Eq. (29) = Eq. (30), finite outputs */
            if (!(fabs(st.residual_N) <= 1e-10 * cap))
                fail_msg("set %d: residual %.3g N of capacity %.3g N", t, st.residual_N, cap);
            if (!(fabs(st.eta_vmp - st.eta_vmp_eq30) <= 1e-12 * st.eta_vmp))
                fail_msg("set %d: Eq. 29 %.17g != Eq. 30 %.17g", t, st.eta_vmp, st.eta_vmp_eq30);
            assert_true(isfinite(st.V_x_m_s) && st.V_x_m_s > 0.0);
            /* V_x increases with each wheel's speed (u_j smaller) */
            const size_t j = (size_t)t % n;
            double uf[VDS_MAX_WHEELS];
            memcpy(uf, u, sizeof uf);
            uf[j] *= 0.9;
            vds_state sf;
            assert_int_equal(vds_evaluate(&v, uf, NULL, &sf), VDS_OK);
            if (!(sf.V_x_m_s >= st.V_x_m_s * (1.0 - 1e-13)))
                fail_msg("set %d: wheel %zu faster, V_x %.17g -> %.17g", t, j, st.V_x_m_s, sf.V_x_m_s);
        } else if (s != VDS_IMMOBILIZED) {
            for (size_t i = 0; i < n; ++i)
                printf("  wheel %zu: u %.17g r %.17g K %.17g mu %.17g Rz %.17g k %.17g\n", i, u[i],
                       v.wheel[i].r0_m, v.wheel[i].K_x_N, v.wheel[i].traction.mu_px,
                       v.wheel[i].traction.R_z_N, v.wheel[i].traction.k);
            fail_msg("set %d: status %s (F_sum %.17g, omega0 %.17g)", t, vds_status_name(s),
                     v.F_sum_N, v.omega0_rad_s);
        }
        /* the optimizer: no skid honoured, at least as good as random feasible points */
        vds_opt_problem p;
        vds_opt_problem_default(&v, (vds_normalization)(t % 3), &p);
        if (p.norm == VDS_NORM_POWER && !(p.power_W > 0.0))
            continue; /* no open-differential reference: those wheels cannot share the torque */
        vds_opt_result r;
        const vds_status so = vds_optimize(&v, &p, NULL, &r);
        if (so != VDS_OK) {
            if (so != VDS_IMMOBILIZED && so != VDS_INFEASIBLE)
                fail_msg("set %d: optimizer status %s", t, vds_status_name(so));
            ++not_optimized[so == VDS_IMMOBILIZED][t % 3];
            continue;
        }
        ++optimized;
        for (size_t i = 0; i < n; ++i) {
            const double M = v.wheel[i].traction.mu_px * v.wheel[i].traction.R_z_N;
            if (!(r.state.F_x_N[i] >= -1e-9 * M))
                fail_msg("set %d: wheel %zu skids with F = %.6g N", t, i, r.state.F_x_N[i]);
            assert_true(r.state.u[i] >= p.u_min[i] * (1.0 - 1e-9) && r.state.u[i] <= p.u_max[i] * (1.0 + 1e-9));
            assert_true(isfinite(r.state.torque_N_m[i]) && isfinite(r.state.omega_rad_s[i]));
        }
        for (int k = 0; k < 2; ++k) { /* random points on the normalization */
            double q[VDS_MAX_WHEELS];
            for (size_t i = 0; i < n; ++i)
                q[i] = u[i] * test_uniform(&rng, 0.9, 1.1);
            vds_state sq;
            if (vds_evaluate(&v, q, NULL, &sq) != VDS_OK)
                continue;
            const double val = vds_normalization_value(p.norm, &sq);
            const double c = p.norm == VDS_NORM_RATIO_SUM ? p.ratio_sum / val
                              : p.norm == VDS_NORM_MEAN_SPEED ? val / p.inv_ratio_sum
                                                              : val / p.power_W;
            int feasible = 1;
            for (size_t i = 0; i < n; ++i) {
                q[i] *= c;
                feasible &= q[i] >= p.u_min[i] && q[i] <= p.u_max[i] && sq.F_x_N[i] >= 0.0;
            }
            if (!feasible)
                continue;
            assert_int_equal(vds_evaluate(&v, q, NULL, &sq), VDS_OK);
            ++compared_points;
            if (!(sq.eta_vmp <= r.state.eta_vmp * (1.0 + 1e-10)))
                fail_msg("set %d (%s): a feasible point has eta %.15f > optimum %.15f", t,
                         vds_normalization_name(p.norm), sq.eta_vmp, r.state.eta_vmp);
        }
    }
    printf("%d sets: %d solved, %d optimized, %d random feasible points compared; infeasible "
           "(ratio-sum, mean-speed, power) %d %d %d, immobilized %d %d %d\n", sets, solved,
           optimized, compared_points, not_optimized[0][0], not_optimized[0][1],
           not_optimized[0][2], not_optimized[1][0], not_optimized[1][1], not_optimized[1][2]);
    assert_true(solved > 90000 && optimized > 50000 && compared_points > 10000);
}

static void controller_holds_last_valid_output_on_bad_input(void **state)
{
    (void)state;
    vds_vehicle_spec spec;
    vds_vehicle_preset("paper-4x4", &spec);
    vds_opt_problem p;
    vds_opt_problem_default(&spec.model, VDS_NORM_POWER, &p);
    p.power_W = 0.0; /* reference from the open differentials at every step */
    vds_controller c;
    assert_int_equal(vds_controller_init(&c, &spec.model, &p), VDS_OK);
    vds_controller_input in;
    memset(&in, 0, sizeof in);
    for (size_t i = 0; i < 4; ++i) {
        in.mu_px[i] = 0.5;
        in.r0_m[i] = spec.model.wheel[i].r0_m;
    }
    in.F_sum_N = spec.model.F_sum_N;
    in.omega0_rad_s = spec.model.omega0_rad_s;
    vds_controller_output out, good;
    /* before any valid step: the conventional command, held */
    in.mu_px[2] = NAN;
    assert_int_equal(vds_controller_update(&c, &in, &out), VDS_ERR_INVALID);
    assert_true(out.held);
    assert_close(out.u[0], 4.3, 0.0);
    assert_close(out.torque_N_m[0], 0.0, 0.0);
    in.mu_px[2] = 0.5;
    assert_int_equal(vds_controller_update(&c, &in, &good), VDS_OK);
    assert_false(good.held);
    assert_close(good.eta_vmp, 0.917955673, 1e-8); /* the power optimum of paper-4x4 */
    /* every kind of bad input: held, flagged, counted, never NaN */
    const double bad[] = {NAN, INFINITY, -INFINITY, -1.0, 0.0};
    unsigned rejected = good.rejected;
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
        for (int field = 0; field < 4; ++field) {
            vds_controller_input b = in;
            if (field == 0) b.mu_px[1] = bad[k];
            if (field == 1) b.r0_m[3] = bad[k];
            if (field == 2) { if (isfinite(bad[k])) continue; b.F_sum_N = bad[k]; }
            if (field == 3) b.omega0_rad_s = bad[k];
            assert_int_equal(vds_controller_update(&c, &b, &out), VDS_ERR_INVALID);
            assert_true(out.held);
            assert_int_equal(out.rejected, ++rejected);
            assert_memory_equal(out.u, good.u, sizeof out.u);
            assert_memory_equal(out.torque_N_m, good.torque_N_m, sizeof out.torque_N_m);
        }
    }
    /* an immobilized step is held too */
    vds_controller_input stuck = in;
    stuck.F_sum_N = 1e7;
    assert_int_equal(vds_controller_update(&c, &stuck, &out), VDS_IMMOBILIZED);
    assert_true(out.held);
    assert_memory_equal(out.u, good.u, sizeof out.u);
    /* and the next good step updates again: the same as a direct optimization of its inputs.
     * (With equal k and the open differentials' power as the reference, the optimal ratios are
     * u_i = u_fd r_i mean(1/r_j) whatever mu is, so a change of mu moves eta, not u.) */
    in.mu_px[0] = 0.45;
    in.r0_m[2] *= 1.004;
    assert_int_equal(vds_controller_update(&c, &in, &out), VDS_OK);
    assert_false(out.held);
    vds_vehicle v = spec.model;
    for (size_t i = 0; i < 4; ++i) {
        v.wheel[i].traction.mu_px = in.mu_px[i];
        v.wheel[i].r0_m = in.r0_m[i];
    }
    vds_state open;
    assert_int_equal(vds_open_differential(&v, &open), VDS_OK);
    p.power_W = 0.0;
    for (size_t i = 0; i < 4; ++i)
        p.power_W += open.power_W[i];
    vds_opt_result direct;
    assert_int_equal(vds_optimize(&v, &p, NULL, &direct), VDS_OK);
    assert_close(out.eta_vmp, direct.state.eta_vmp, 1e-12);
    for (size_t i = 0; i < 4; ++i)
        assert_close(out.u[i], direct.state.u[i], 1e-9);
    assert_true(out.eta_vmp != good.eta_vmp && out.u[2] != good.u[2]);
    assert_int_equal(vds_controller_init(&c, &spec.model, NULL), VDS_ERR_INVALID);
}

/* The core never returns NaN: non-finite inputs anywhere give a status, not a number. */
static void core_rejects_non_finite_inputs(void **state)
{
    (void)state;
    vds_vehicle_spec spec;
    vds_vehicle_preset("paper-4x4", &spec);
    double u[4] = {4.3, 4.3, 4.3, 4.3};
    const double bad[] = {NAN, INFINITY, -INFINITY};
    for (size_t k = 0; k < 3; ++k) {
        for (int field = 0; field < 6; ++field) {
            vds_vehicle v = spec.model;
            double q[4] = {u[0], u[1], u[2], u[3]};
            switch (field) {
            case 0: v.wheel[1].traction.mu_px = bad[k]; break;
            case 1: v.wheel[2].r0_m = bad[k]; break;
            case 2: v.wheel[0].K_x_N = bad[k]; break;
            case 3: v.omega0_rad_s = bad[k]; break;
            case 4: v.F_sum_N = bad[k]; break;
            default: q[3] = bad[k]; break;
            }
            vds_state st;
            assert_int_equal(vds_evaluate(&v, q, NULL, &st), VDS_ERR_INVALID);
            vds_opt_problem p;
            vds_opt_problem_default(&spec.model, VDS_NORM_RATIO_SUM, &p);
            vds_opt_result r;
            if (field < 5)
                assert_int_equal(vds_optimize(&v, &p, NULL, &r), VDS_ERR_INVALID);
            p.ratio_sum = bad[k];
            assert_int_equal(vds_optimize(&spec.model, &p, NULL, &r), VDS_ERR_INVALID);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(properties_over_100000_random_sets),
        cmocka_unit_test(controller_holds_last_valid_output_on_bad_input),
        cmocka_unit_test(core_rejects_non_finite_inputs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
