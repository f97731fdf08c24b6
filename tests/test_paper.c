/* The paper's mechanical-driveline study with the paper-4x4 vehicle: Table 2, the zero-force
 * ratios of Cases I and II, and every model value of ../shared/reference/paper-4x4.md. */
#include "test_util.h"

#include <gsl/gsl_errno.h>

#include "vds/paper_reference.h"
#include "vds/sweep.h"

static vds_vehicle_spec spec;

static int setup(void **state)
{
    (void)state;
    gsl_set_error_handler_off();
    return vds_vehicle_preset("paper-4x4", &spec);
}

/* Rounds to the number of decimals the paper prints and compares with the printed value (the
 * one table of them: paper_reference.h). */
static void assert_printed(double value, vds_paper_id id)
{
    const vds_paper_value *p = vds_paper_entry(id);
    assert_non_null(p);
    const double scale = pow(10.0, p->decimals);
    if (!(fabs(round(value * scale) / scale - p->value) <= 0.5 / scale))
        fail_msg("%s (%s): ours %.10g prints as %.*f, the paper prints %.*f", p->quantity,
                 p->source, value, p->decimals, value, p->decimals, p->value);
}

static double eta_at(double u1, double u2)
{
    const double u[4] = {u1, u1, u2, u2};
    vds_state st;
    assert_int_equal(vds_evaluate(&spec.model, u, NULL, &st), VDS_OK);
    return st.eta_vmp;
}

static void table2_case3_optimum(void **state)
{
    (void)state;
    const vds_sweep sw = vds_sweep_paper(&spec, VDS_CASE_III);
    const vds_sweep_optimum o = vds_sweep_maximize(&spec, &sw, 381, 1e-10);
    assert_int_equal(o.status, VDS_OK);
    assert_false(o.at_bound);
    /* printed values, Table 2 */
    assert_printed(o.eta_vmp, VDS_PAPER_T2_ETA_MAX);
    assert_printed(o.s_dv, VDS_PAPER_T2_S_DV_MIN);
    assert_printed(o.u1, VDS_PAPER_T2_U1);
    assert_printed(o.u2, VDS_PAPER_T2_U2);
    assert_printed(o.s1, VDS_PAPER_T2_S1);
    assert_printed(o.s2, VDS_PAPER_T2_S2);
    /* the reference model column, to 1e-4 */
    assert_close(o.eta_vmp, 0.87981, 1e-4);
    assert_close(o.s_dv, 0.12019, 1e-4);
    assert_close(o.u1, 4.77390, 1e-4);
    assert_close(o.u2, 4.25610, 1e-4);
    assert_close(o.s1, 0.026857, 1e-4);
    assert_close(o.s2, 0.125907, 1e-4);
    /* a maximum: both neighbours on the line u1 + u2 = 9.03 are lower */
    assert_true(eta_at(o.u1 + 1e-3, o.u2 - 1e-3) < o.eta_vmp);
    assert_true(eta_at(o.u1 - 1e-3, o.u2 + 1e-3) < o.eta_vmp);
}

static double zero_at(const vds_zero_force *z, int nz, int axle)
{
    for (int i = 0; i < nz; ++i)
        if (z[i].group == axle)
            return z[i].p;
    fail_msg("no zero-force ratio for axle %d", axle);
    return NAN;
}

static void zero_force_ratios_cases_1_and_2(void **state)
{
    (void)state;
    vds_zero_force z[8];
    vds_sweep sw = vds_sweep_paper(&spec, VDS_CASE_I);
    int nz = vds_sweep_zero_forces(&spec, &sw, 381, 1e-12, z, 8);
    assert_int_equal(nz, 2);
    const double c1_front = zero_at(z, nz, 1), c1_rear = zero_at(z, nz, 2);
    assert_printed(c1_front, VDS_PAPER_ZERO_I_FRONT);
    assert_printed(c1_rear, VDS_PAPER_ZERO_I_REAR);
    assert_close(c1_front, 5.13901, 1e-4);
    assert_close(c1_rear, 2.64912, 1e-4);

    sw = vds_sweep_paper(&spec, VDS_CASE_II);
    nz = vds_sweep_zero_forces(&spec, &sw, 381, 1e-12, z, 8);
    assert_int_equal(nz, 2);
    const double c2_rear = zero_at(z, nz, 2), c2_front = zero_at(z, nz, 1);
    assert_printed(c2_rear, VDS_PAPER_ZERO_II_REAR);
    assert_printed(c2_front, VDS_PAPER_ZERO_II_FRONT);
    assert_close(c2_rear, 6.97967, 1e-4);
    assert_close(c2_front, 3.59797, 1e-4);

    /* the force really is zero there, and changes sign */
    const double u[4] = {c1_front, c1_front, 4.3, 4.3};
    vds_state st;
    assert_int_equal(vds_evaluate(&spec.model, u, NULL, &st), VDS_OK);
    assert_close(st.F_x_N[0] + st.F_x_N[1], 0.0, 1e-6);

    /* the eta increases between those boundaries (reference: +18.6 % and +63.5 %) */
    assert_close(eta_at(c1_front, 4.3), 0.83986, 1e-4);
    assert_close(eta_at(c1_rear, 4.3), 0.99627, 1e-4);
    assert_close(eta_at(4.3, c2_rear), 0.61378, 1e-4);
    assert_close(eta_at(4.3, c2_front), 1.00373, 1e-4);
    const double inc_I = 100.0 * (eta_at(c1_rear, 4.3) / eta_at(c1_front, 4.3) - 1.0);
    const double inc_II = 100.0 * (eta_at(4.3, c2_front) / eta_at(4.3, c2_rear) - 1.0);
    assert_close(inc_I, 18.6, 0.05);
    assert_printed(inc_I, VDS_PAPER_INCREASE_I); /* the paper's "19 %" */
    /* the paper's "42 %" does not follow from its own boundaries 3.60 and 6.98 (docs/model.md):
     * the model gives 63.5 % between them */
    assert_close(inc_II, 63.5, 0.05);
    assert_true(fabs(inc_II - vds_paper(VDS_PAPER_INCREASE_II)) > 20.0);
}

static void base_driveline_values(void **state)
{
    (void)state;
    const double u[4] = {4.3, 4.3, 4.3, 4.3};
    vds_state st;
    assert_int_equal(vds_evaluate(&spec.model, u, NULL, &st), VDS_OK);
    assert_close(st.eta_vmp, 0.91714, 1e-4);
    assert_close(st.s_da, 0.082857, 1e-6);
    assert_close(st.s[0], 0.086267, 1e-6);
    assert_close(st.s[2], 0.079422, 1e-6);
    assert_close(st.r_a0_star_m, 0.1167146, 1e-7);
    assert_close(spec.model.omega0_rad_s, 38.3028, 1e-4);
    assert_close(st.V_a_star_m_s, vds_paper(VDS_PAPER_V_A_STAR), 1e-12);
    assert_close(vds_vehicle_sum_R_z(&spec.model), 84984.03, 1e-6);
}

/* Cases I and II turn one axle faster as its ratio falls: eta_vmp falls monotonically with the
 * swept ratio (Fig. 5), so the maximum along those sweeps is at the range's lower end. */
static void cases_1_and_2_eta_falls_with_the_swept_ratio(void **state)
{
    (void)state;
    for (int c = 1; c <= 2; ++c) {
        const vds_sweep sw = vds_sweep_paper(&spec, (vds_sweep_case)c);
        double prev = HUGE_VAL;
        for (int k = 0; k < 381; ++k) {
            vds_state st;
            assert_int_equal(vds_sweep_evaluate(&spec, &sw, vds_sweep_grid_point(&sw, k, 381), &st), VDS_OK);
            assert_true(st.eta_vmp < prev);
            prev = st.eta_vmp;
        }
        const vds_sweep_optimum o = vds_sweep_maximize(&spec, &sw, 381, 1e-10);
        assert_true(o.at_bound);
        assert_close(o.p, sw.p_min, 0.0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(table2_case3_optimum),
        cmocka_unit_test(zero_force_ratios_cases_1_and_2),
        cmocka_unit_test(base_driveline_values),
        cmocka_unit_test(cases_1_and_2_eta_falls_with_the_swept_ratio),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
