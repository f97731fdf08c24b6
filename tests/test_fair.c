/* The analysis modules of the fair study on their own: the plausibility warnings on crafted
 * vehicles and results (warnings.h), the motor-limit flags, the cap at equal mean wheel speed
 * against the optimizer, the split of a factor and the readings of an increase (fair.h), the
 * paper-vehicle test (paper_reference.h) and the sweep's axle groups (sweep.h). */
#include "test_util.h"

#include <stdlib.h>

#include "vds/fair.h"
#include "vds/paper_reference.h"
#include "vds/sweep.h"
#include "vds/vehicle_file.h"
#include "vds/warnings.h"

static vds_vehicle_spec paper(void)
{
    vds_vehicle_spec v;
    assert_int_equal(vds_vehicle_preset("paper-4x4", &v), VDS_OK);
    return v;
}

static vds_vehicle_spec from_file(const char *name)
{
    char path[512], err[VDS_ERRMSG_LEN];
    snprintf(path, sizeof path, "%s/data/%s", VDS_SOURCE_DIR, name);
    vds_vehicle_spec v;
    if (vds_vehicle_read_file(path, &v, err) != VDS_OK)
        fail_msg("%s", err);
    return v;
}

/* The codes of w, as one string, for messages. */
static const char *codes(const vds_warnings *w)
{
    static char buf[1024];
    buf[0] = '\0';
    for (size_t k = 0; k < w->n; ++k) {
        const size_t len = strlen(buf);
        snprintf(buf + len, sizeof buf - len, "%s%s", k ? "," : "", w->w[k].code);
    }
    return buf;
}

static void expect(const vds_warnings *w, const char *code, int present)
{
    if (vds_warnings_has(w, code) != present)
        fail_msg("warning %s %s; got [%s]", code, present ? "missing" : "unexpected", codes(w));
}

static vds_warnings check(const vds_vehicle_spec *v, double grade)
{
    vds_warnings w;
    vds_warnings_init(&w);
    vds_check_vehicle(v, grade, &w);
    return w;
}

/* ---- the vehicle ------------------------------------------------------------------------------ */

static void plausible_vehicles_give_no_warning(void **state)
{
    (void)state;
    const vds_vehicle_spec p = paper();
    vds_warnings w = check(&p, NAN);
    assert_int_equal(w.n, 0);
    static const char *const files[] = {"paper-4x4.json", "paper-2x-axle.json",
                                        "paper-4x4-ev.json", "example-6x6.json", "example-8x8.json"};
    for (size_t k = 0; k < sizeof files / sizeof files[0]; ++k) {
        const vds_vehicle_spec v = from_file(files[k]);
        w = check(&v, NAN);
        if (w.n)
            fail_msg("%s: [%s] %s", files[k], codes(&w), w.w[0].message);
    }
}

/* sum R_z against m g cos(grade), and what the ratio of the two says about units */
static void loads_against_the_weight_and_their_units(void **state)
{
    (void)state;
    vds_vehicle_spec v = paper();
    v.mass_kg = 30000.0; /* the case: a heavier mass with the 4x4 loads */
    vds_warnings w = check(&v, NAN);
    expect(&w, "load_sum", 1);
    expect(&w, "units_mass_t", 0);
    expect(&w, "units_load_kN", 0);
    assert_non_null(strstr(w.w[0].message, "allowed 1 %"));
    /* just inside and just outside 1 %: the weight is 84 984 N */
    v = paper();
    const double W = v.mass_kg * v.g_m_s2, sum = vds_vehicle_sum_R_z(&v.model);
    v.mass_kg *= sum / W / 1.0099;
    w = check(&v, NAN);
    expect(&w, "load_sum", 0);
    v.mass_kg = paper().mass_kg * sum / W / 1.0101;
    w = check(&v, NAN);
    expect(&w, "load_sum", 1);

    v = paper(); /* loads in kN */
    for (size_t i = 0; i < v.model.n; ++i)
        v.model.wheel[i].traction.R_z_N /= 1000.0;
    w = check(&v, NAN);
    expect(&w, "load_sum", 1);
    expect(&w, "units_load_kN", 1);
    expect(&w, "units_light_load", 1); /* 26 kN on a 0.5 m wheel reads as 2.7 kg */

    v = paper(); /* mass in tonnes */
    v.mass_kg = 8.663;
    w = check(&v, NAN);
    expect(&w, "units_mass_t", 1);
    expect(&w, "units_light_load", 0);

    v = paper(); /* loads as masses in kg */
    for (size_t i = 0; i < v.model.n; ++i)
        v.model.wheel[i].traction.R_z_N /= v.g_m_s2;
    w = check(&v, NAN);
    expect(&w, "units_load_kg", 1);

    v = paper(); /* both in the wrong unit: their ratio is right, the wheel size gives it away */
    v.mass_kg = 8.663;
    for (size_t i = 0; i < v.model.n; ++i)
        v.model.wheel[i].traction.R_z_N /= 1000.0;
    w = check(&v, NAN);
    expect(&w, "load_sum", 0);
    expect(&w, "units_light_load", 1);
}

static void the_grade_reduces_the_normal_load(void **state)
{
    (void)state;
    vds_vehicle_spec v = paper();
    const double c = cos(30.0 * 3.14159265358979323846 / 180.0);
    for (size_t i = 0; i < v.model.n; ++i) /* the loads of a vehicle on a 30 deg slope */
        v.model.wheel[i].traction.R_z_N *= c;
    vds_warnings w = check(&v, NAN);
    expect(&w, "load_sum", 1); /* the file's grade is 0 */
    w = check(&v, 30.0);
    expect(&w, "load_sum", 0);
    v.resistance_from_parts = 1; /* the same grade given by Eq. (2)'s parts */
    v.resistance.grade_deg = 30.0;
    w = check(&v, NAN);
    expect(&w, "load_sum", 0);
}

static void radii_in_centimetres_and_overlapping_wheels(void **state)
{
    (void)state;
    vds_vehicle_spec v = paper();
    v.model.wheel[2].r0_m = 5.0; /* 5 cm written as 5 */
    vds_warnings w = check(&v, NAN);
    expect(&w, "units_radius", 1);
    assert_non_null(strstr(w.w[0].message, "wheel RL"));
    expect(&w, "wheel_overlap", 1); /* 0.504 + 5 m on axles 3.9 m apart */
    v = paper();
    v.model.wheel[0].r0_m = v.model.wheel[1].r0_m = 2.4; /* large, but a real tyre size */
    w = check(&v, NAN);
    expect(&w, "units_radius", 0);
    expect(&w, "wheel_overlap", 0); /* 2.4 + 0.5 < 3.9 */
    vds_vehicle_spec six = from_file("example-6x6.json");
    six.geometry.axle_x_given = 1; /* a tandem closer than two wheels */
    six.geometry.axle_x_m[1] = 1.0;
    w = check(&six, NAN);
    expect(&w, "wheel_overlap", 1);
    assert_non_null(strstr(w.w[0].message, "axles 1 and 2 are 1 m apart"));
}

static void warnings_keep_the_first_and_count_the_rest(void **state)
{
    (void)state;
    vds_warnings w;
    vds_warnings_init(&w);
    for (int k = 0; k < VDS_MAX_WARNINGS + 5; ++k)
        vds_warn(&w, "x", "number %d", k);
    vds_warn(&w, "x", "number %d", 0); /* a repeat is not added (nor counted) */
    assert_int_equal(w.n, VDS_MAX_WARNINGS);
    assert_int_equal(w.dropped, 5);
    assert_string_equal(w.w[3].message, "number 3");
    vds_warnings_init(&w);
    vds_warn(&w, "y", "a");
    vds_warn(&w, "y", "a");
    assert_int_equal(w.n, 1);
}

/* ---- results ------------------------------------------------------------------------------------ */

static void a_result_that_exploits_its_normalization(void **state)
{
    (void)state;
    const vds_vehicle_spec v = paper();
    vds_opt_problem p;
    vds_opt_result r;
    vds_warnings w;
    /* --norm none: only the bounds */
    assert_int_equal(vds_opt_problem_for_vehicle(&v, VDS_NORM_NONE, &p), VDS_OK);
    assert_int_equal(vds_optimize(&v.model, &p, NULL, &r), VDS_OK);
    assert_true(r.state.eta_vmp > 1.0);
    vds_warnings_init(&w);
    vds_check_optimum(&v, &p, &r, &w);
    expect(&w, "norm_none", 1);
    /* a ratio sum below n u_fd lets every wheel turn faster: eta > 1 */
    assert_int_equal(vds_opt_problem_for_vehicle(&v, VDS_NORM_RATIO_SUM, &p), VDS_OK);
    p.ratio_sum = 0.8 * 4.0 * v.model.u_fd;
    assert_int_equal(vds_optimize(&v.model, &p, NULL, &r), VDS_OK);
    assert_true(r.state.eta_vmp > 1.0);
    vds_warnings_init(&w);
    vds_check_optimum(&v, &p, &r, &w);
    expect(&w, "eta_above_one", 1);
    expect(&w, "ratio_sum_braking", 0);
    /* the default budgets: nothing to say */
    static const vds_normalization fair[2] = {VDS_NORM_POWER, VDS_NORM_MEAN_SPEED};
    for (int k = 0; k < 2; ++k) {
        assert_int_equal(vds_opt_problem_for_vehicle(&v, fair[k], &p), VDS_OK);
        assert_int_equal(vds_optimize(&v.model, &p, NULL, &r), VDS_OK);
        vds_warnings_init(&w);
        vds_check_optimum(&v, &p, &r, &w);
        assert_int_equal(w.n, 0);
    }
    /* a braking wheel under ratio-sum (a state as the skid solve returns it) */
    assert_int_equal(vds_opt_problem_for_vehicle(&v, VDS_NORM_RATIO_SUM, &p), VDS_OK);
    assert_int_equal(vds_optimize(&v.model, &p, NULL, &r), VDS_OK);
    r.state.F_x_N[3] = -1e-3 * v.model.wheel[3].traction.mu_px * v.model.wheel[3].traction.R_z_N;
    vds_warnings_init(&w);
    vds_check_optimum(&v, &p, &r, &w);
    expect(&w, "ratio_sum_braking", 1);
    assert_non_null(strstr(w.w[0].message, "wheels RR brake"));
    r.state.F_x_N[3] = -1e-17; /* rounding is not braking */
    vds_warnings_init(&w);
    vds_check_optimum(&v, &p, &r, &w);
    expect(&w, "ratio_sum_braking", 0);
}

/* The slip loss share is 1 - F_sum V_x / P: the warning comes exactly beyond 30 %. */
static void slip_loss_beyond_thirty_percent(void **state)
{
    (void)state;
    vds_vehicle_spec v = paper();
    double u[4];
    for (int i = 0; i < 4; ++i)
        u[i] = v.model.u_fd;
    int seen[2] = {0, 0};
    for (double f = 0.1; f < 0.99; f += 0.02) {
        v.model.F_sum_N = f * 0.5 * vds_vehicle_sum_R_z(&v.model);
        vds_state st;
        if (vds_evaluate(&v.model, u, NULL, &st) != VDS_OK)
            continue;
        double loss = 0.0, P = 0.0;
        for (int i = 0; i < 4; ++i) {
            loss += st.F_x_N[i] * (st.V_t_m_s[i] - st.V_x_m_s);
            P += st.power_W[i];
        }
        assert_close(loss / P, 1.0 - v.model.F_sum_N * st.V_x_m_s / P, 1e-12);
        vds_warnings w;
        vds_warnings_init(&w);
        vds_check_state(&v, &st, "these ratios", &w);
        const int over = loss > 0.3 * P;
        expect(&w, "slip_loss", over);
        seen[over] = 1;
    }
    assert_true(seen[0] && seen[1]); /* both sides of the threshold were tried */
}

static void courses_that_cannot_move_or_exploit_a_budget(void **state)
{
    (void)state;
    vds_vehicle_spec v;
    assert_int_equal(vds_vehicle_preset("paper-4x4-ev", &v), VDS_OK);
    for (size_t i = 0; i < v.model.n; ++i)
        v.info[i].T_max_N_m = 1.2; /* the small-robot limit on a truck */
    vds_terrain_spec ter;
    assert_int_equal(vds_terrain_preset("nsl", &ter), 0);
    vds_sim_config cfg = vds_sim_config_default();
    cfg.distance_m = 2.0;
    vds_sim_result r;
    assert_int_equal(vds_simulate(&v, &ter, &cfg, &r), VDS_OK);
    vds_warnings w;
    vds_warnings_init(&w);
    vds_check_simulation(&v, &r, &w);
    expect(&w, "motor_limited", 0); /* said with cannot_move */
    expect(&w, "cannot_move", 1);
    /* every driveline is limited: the mechanical ones by their central motor */
    int central = 0, per_wheel = 0;
    for (size_t k = 0; k < w.n; ++k) {
        central += strstr(w.w[k].message, "one central motor") != NULL;
        per_wheel += strstr(w.w[k].message, "one per wheel") != NULL;
    }
    assert_int_equal(central, 2);
    assert_true(per_wheel >= 3);
    for (int d = 0; d < VDS_N_DRIVELINES; ++d)
        if (r.stats[d].steps)
            assert_close(r.stats[d].motor_limited_fraction, 1.0, 0.0);
    vds_sim_result_free(&r);
    /* limited at some steps only: a steep patch the central motor cannot climb */
    assert_int_equal(vds_vehicle_preset("paper-4x4-ev", &v), VDS_OK);
    double r_mean = 0.0;
    for (size_t i = 0; i < v.model.n; ++i)
        r_mean += v.model.wheel[i].r0_m / 4.0;
    for (size_t i = 0; i < v.model.n; ++i) /* summed: the open differentials' torque on average */
        v.info[i].T_max_N_m = 0.25 * v.model.F_sum_N * r_mean;
    assert_int_equal(vds_simulate(&v, &ter, &cfg, &r), VDS_OK);
    vds_warnings_init(&w);
    vds_check_simulation(&v, &r, &w);
    const vds_sim_stats *open = &r.stats[VDS_DRIVELINE_OPEN];
    assert_true(open->motor_limited_fraction > 0.1 && open->motor_limited_fraction < 0.9);
    expect(&w, "motor_limited", 1);
    assert_non_null(strstr(w.w[0].message, "the open driveline is motor-limited at "));
    vds_sim_result_free(&r);
    /* the ratio sum at the paper's scale: a mean eta above 1 */
    v = paper();
    cfg.norm = VDS_NORM_RATIO_SUM;
    cfg.norm_target = 0.8 * 4.0 * v.model.u_fd;
    assert_int_equal(vds_simulate(&v, &ter, &cfg, &r), VDS_OK);
    vds_warnings_init(&w);
    vds_check_simulation(&v, &r, &w);
    expect(&w, "eta_above_one", 1);
    expect(&w, "motor_limited", 0);
    vds_sim_result_free(&r);
}

static void motor_limit_flags_per_wheel(void **state)
{
    (void)state;
    vds_vehicle_spec v;
    assert_int_equal(vds_vehicle_preset("paper-4x4-ev", &v), VDS_OK);
    const double u[4] = {4.3, 4.3, 4.3, 4.3};
    vds_state st;
    assert_int_equal(vds_evaluate(&v.model, u, NULL, &st), VDS_OK);
    unsigned f[VDS_MAX_WHEELS];
    assert_int_equal(vds_motor_limit_flags(&v, &st, f), 0);
    v.info[0].T_max_N_m = 0.99 * fabs(st.torque_N_m[0]);
    v.info[1].omega_max_rad_s = 0.99 * st.omega_rad_s[1];
    v.info[2].P_max_W = 0.99 * st.power_W[2];
    v.info[3].T_max_N_m = fabs(st.torque_N_m[3]); /* at the limit: not beyond it */
    assert_int_equal(vds_motor_limit_flags(&v, &st, f), 3);
    assert_int_equal(f[0], VDS_LIMIT_TORQUE);
    assert_int_equal(f[1], VDS_LIMIT_SPEED);
    assert_int_equal(f[2], VDS_LIMIT_POWER);
    assert_int_equal(f[3], 0);
    assert_string_equal(vds_limit_name(VDS_LIMIT_SPEED), "speed");
    assert_null(vds_limit_name(3));
    st.status = VDS_IMMOBILIZED; /* no torque without motion: only the speed counts */
    assert_int_equal(vds_motor_limit_flags(&v, &st, f), 1);
    assert_int_equal(f[1], VDS_LIMIT_SPEED);
}

/* ---- fair.h ------------------------------------------------------------------------------------- */

/* With equal radii the cap is K u_fd / n; unequal radii give the harmonic mean over the base. */
static void the_cap_on_constructed_cases(void **state)
{
    (void)state;
    vds_vehicle_spec v = paper();
    for (size_t i = 0; i < 4; ++i)
        v.model.wheel[i].r0_m = 0.5;
    const double V_a_star = v.model.omega0_rad_s * vds_rolling_radius_base(&v.model);
    const double K = 4.0 / v.model.u_fd;
    assert_close(vds_fair_eta_cap(&v.model, K, V_a_star), 1.0, 1e-15);
    assert_close(vds_fair_eta_cap(&v.model, 1.2 * K, V_a_star), 1.2, 1e-15);
    const double r[4] = {0.45, 0.5, 0.55, 0.6};
    vds_vehicle inst = v.model;
    double inv = 0.0;
    for (size_t i = 0; i < 4; ++i) {
        inst.wheel[i].r0_m = r[i];
        inv += 1.0 / r[i];
    }
    /* V_a* stays the nominal one (every K_x equal: r_a*^0 = 0.5 / u_fd) */
    assert_close(vds_fair_eta_cap(&inst, K, V_a_star), (4.0 / inv) / 0.5, 1e-14);
    assert_true(isnan(vds_fair_eta_cap(&inst, K, 0.0)));
}

/* No optimizer at equal mean wheel speed exceeds the cap, whatever the soil and radii; it
 * reaches it when every wheel can be at the same V_t (no force at all). */
static void the_optimizer_never_exceeds_the_cap(void **state)
{
    (void)state;
    const vds_vehicle_spec v = paper();
    const double V_a_star = v.model.omega0_rad_s * vds_rolling_radius_base(&v.model);
    uint64_t rng = 0x1234567ULL;
    int tried = 0;
    for (int k = 0; k < 300; ++k) {
        vds_vehicle inst = v.model;
        for (size_t i = 0; i < 4; ++i) {
            inst.wheel[i].traction.mu_px = test_uniform(&rng, 0.2, 0.9);
            inst.wheel[i].r0_m = v.model.wheel[i].r0_m * test_uniform(&rng, 0.95, 1.05);
        }
        inst.F_sum_N = test_uniform(&rng, 0.0, 0.3) * 0.5 * vds_vehicle_sum_R_z(&inst);
        vds_opt_problem p;
        vds_opt_problem_default(&inst, VDS_NORM_MEAN_SPEED, &p);
        vds_opt_result res;
        if (vds_optimize(&inst, &p, NULL, &res) != VDS_OK)
            continue;
        ++tried;
        const double cap = vds_fair_eta_cap(&inst, p.inv_ratio_sum, V_a_star);
        const double eta = res.state.V_x_m_s / V_a_star;
        if (!(eta <= cap * (1.0 + 1e-12)))
            fail_msg("eta %.15g above the cap %.15g", eta, cap);
    }
    assert_true(tried > 250);
    vds_vehicle inst = v.model; /* no load: every wheel at zero slip, on the cap */
    inst.F_sum_N = 0.0;
    vds_opt_problem p;
    vds_opt_problem_default(&inst, VDS_NORM_MEAN_SPEED, &p);
    vds_opt_result res;
    assert_int_equal(vds_optimize(&inst, &p, NULL, &res), VDS_OK);
    assert_close(res.state.V_x_m_s / V_a_star, vds_fair_eta_cap(&inst, p.inv_ratio_sum, V_a_star),
                 1e-9);
}

static void the_cap_over_a_course_is_the_mean_of_its_steps(void **state)
{
    (void)state;
    const vds_vehicle_spec v = paper();
    vds_terrain_spec ter;
    assert_int_equal(vds_terrain_preset("nsl", &ter), 0);
    vds_terrain t;
    assert_int_equal(vds_terrain_generate(&ter, &v, 3.0, 0.02, 7, &t), 0);
    const double V_a_star = v.model.omega0_rad_s * vds_rolling_radius_base(&v.model);
    const double K = 4.0 / v.model.u_fd;
    double sum = 0.0;
    for (size_t j = 0; j < t.n_points; ++j) {
        double inv = 0.0;
        for (size_t i = 0; i < 4; ++i)
            inv += 1.0 / (v.model.wheel[i].r0_m * t.r_factor[i * t.n_points + j]);
        sum += K * v.model.omega0_rad_s / inv / V_a_star;
    }
    assert_close(vds_fair_eta_cap_mean(&v, &t, K), sum / (double)t.n_points, 1e-14);
    vds_terrain_free(&t);
    assert_true(isnan(vds_fair_eta_cap_mean(&v, NULL, K)));
}

static void a_factor_splits_into_gain_and_remainder(void **state)
{
    (void)state;
    const vds_fair_split s = vds_fair_split_factor(1.25, 2.47);
    assert_close(s.redistribution, 1.0247, 1e-15);
    assert_close(s.redistribution * s.remaining, s.factor, 1e-15);
    assert_close(s.remaining, 1.25 / 1.0247, 1e-15);
    const vds_increase_readings r = vds_increase_readings_of(0.5, 0.75, 0.625);
    assert_close(r.relative_to_start, 50.0, 1e-12);
    assert_close(r.relative_to_base, 40.0, 1e-12);
    assert_close(r.relative_to_end, 100.0 / 3.0, 1e-12);
    assert_close(r.points, 25.0, 1e-12);
}

static void what_each_budget_holds_equal(void **state)
{
    (void)state;
    char buf[320];
    assert_non_null(strstr(vds_fair_held_equal(VDS_NORM_POWER, NAN, VDS_DRIVELINE_LOCKED, 4, 4.3,
                                               buf, sizeof buf), "the locked driveline's"));
    assert_non_null(strstr(buf, "omega_0"));
    vds_fair_held_equal(VDS_NORM_MEAN_SPEED, NAN, VDS_DRIVELINE_OPEN, 4, 4.3, buf, sizeof buf);
    assert_non_null(strstr(buf, "mean wheel speed: sum 1/u_i = K = n / u_fd = 0.930233"));
    vds_fair_held_equal(VDS_NORM_MEAN_SPEED, 1.1, VDS_DRIVELINE_OPEN, 4, 4.3, buf, sizeof buf);
    assert_non_null(strstr(buf, "a higher mean wheel speed"));
    vds_fair_held_equal(VDS_NORM_RATIO_SUM, 15.224, VDS_DRIVELINE_OPEN, 4, 4.3, buf, sizeof buf);
    assert_non_null(strstr(buf, "U = 15.224 (0.8851 n u_fd"));
    assert_string_equal(vds_driveline_label(VDS_DRIVELINE_EQUAL_SLIP), "equal slip");
}

/* ---- the paper's vehicle, printed precision, axle groups ----------------------------------------- */

static void the_paper_vehicle_is_recognized(void **state)
{
    (void)state;
    vds_vehicle_spec v = paper();
    assert_true(vds_is_paper_vehicle(&v));
    snprintf(v.name, sizeof v.name, "renamed");
    assert_true(vds_is_paper_vehicle(&v)); /* the name does not count */
    v.model.wheel[2].traction.mu_px = 0.6;
    assert_false(vds_is_paper_vehicle(&v));
    v = from_file("paper-4x4.json");
    assert_true(vds_is_paper_vehicle(&v));
    v = from_file("paper-4x4-ev.json"); /* motor limits the paper did not have */
    assert_false(vds_is_paper_vehicle(&v));
    v = from_file("paper-2x-axle.json");
    assert_false(vds_is_paper_vehicle(&v));
    v = from_file("example-6x6.json");
    assert_false(vds_is_paper_vehicle(&v));
    assert_false(vds_is_paper_vehicle(NULL));
}

static void reproduced_means_rounds_to_the_printed_value(void **state)
{
    (void)state;
    const vds_paper_value *p = vds_paper_entry(VDS_PAPER_T2_ETA_MAX); /* 0.880, 3 decimals */
    assert_true(vds_paper_reproduced(p, 0.87981));
    assert_true(vds_paper_reproduced(p, 0.8804));
    assert_false(vds_paper_reproduced(p, 0.8806));
    assert_false(vds_paper_reproduced(p, NAN));
    p = vds_paper_entry(VDS_PAPER_INCREASE_I); /* 19, no decimals */
    assert_true(vds_paper_reproduced(p, 18.62));
    assert_false(vds_paper_reproduced(p, 18.4));
}

static void axle_groups_parse_and_hold_the_rest(void **state)
{
    (void)state;
    unsigned g[2];
    char err[256];
    assert_int_equal(vds_sweep_parse_groups("1:2", 2, g, err, sizeof err), 0);
    assert_true(g[0] == 1u && g[1] == 2u);
    assert_int_equal(vds_sweep_parse_groups("1,2:3,4", 4, g, err, sizeof err), 0);
    assert_true(g[0] == 3u && g[1] == 12u);
    assert_int_equal(vds_sweep_parse_groups("4:1,3", 4, g, err, sizeof err), 0);
    assert_true(g[0] == 8u && g[1] == 5u);
    static const struct {
        const char *text, *why;
    } bad[] = {
        {"1:1", "axles 1 are in both groups"}, {"1,1:2", "names axle 1 twice"},
        {"0:1", "'0' is not an axle"},         {"1:5", "'5' is not an axle of the vehicle (whole numbers 1 to 4)"},
        {"1", "not two groups"},               {"1:2:3", "not two groups"},
        {":2", "empty"},                       {"1,:2", "empty"},
        {"a:b", "'a' is not an axle"},         {"+1:2", "'+1' is not an axle"},
        {" 1:2", "' 1' is not an axle"},       {"1:2e0", "'2e0' is not an axle"},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
        if (vds_sweep_parse_groups(bad[k].text, 4, g, err, sizeof err) != -1)
            fail_msg("'%s' accepted", bad[k].text);
        if (!strstr(err, bad[k].why))
            fail_msg("'%s': message '%s' lacks '%s'", bad[k].text, err, bad[k].why);
    }
    const vds_vehicle_spec six = from_file("example-6x6.json");
    vds_sweep sw = vds_sweep_paper(&six, VDS_CASE_I);
    assert_int_equal(vds_sweep_check_groups(&six, &sw), 0);
    assert_int_equal(vds_sweep_held_axles(&six, &sw), 4u); /* axle 3 keeps u_fd */
    double u[VDS_MAX_WHEELS];
    vds_sweep_ratios(&sw, &six, 2.0, u);
    assert_true(u[0] == 2.0 && u[2] == six.model.u_fd && u[4] == six.model.u_fd);
    sw.group[1] = 6u; /* axles 2 and 3 as u_2 */
    assert_int_equal(vds_sweep_held_axles(&six, &sw), 0u);
    sw.group[1] = 8u; /* axle 4: the vehicle has none */
    assert_int_equal(vds_sweep_check_groups(&six, &sw), -1);
    char list[64];
    assert_string_equal(vds_axle_list(0xAu, list, sizeof list), "2, 4");
    assert_string_equal(vds_axle_list(0u, list, sizeof list), "none");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(plausible_vehicles_give_no_warning),
        cmocka_unit_test(loads_against_the_weight_and_their_units),
        cmocka_unit_test(the_grade_reduces_the_normal_load),
        cmocka_unit_test(radii_in_centimetres_and_overlapping_wheels),
        cmocka_unit_test(warnings_keep_the_first_and_count_the_rest),
        cmocka_unit_test(a_result_that_exploits_its_normalization),
        cmocka_unit_test(slip_loss_beyond_thirty_percent),
        cmocka_unit_test(courses_that_cannot_move_or_exploit_a_budget),
        cmocka_unit_test(motor_limit_flags_per_wheel),
        cmocka_unit_test(the_cap_on_constructed_cases),
        cmocka_unit_test(the_optimizer_never_exceeds_the_cap),
        cmocka_unit_test(the_cap_over_a_course_is_the_mean_of_its_steps),
        cmocka_unit_test(a_factor_splits_into_gain_and_remainder),
        cmocka_unit_test(what_each_budget_holds_equal),
        cmocka_unit_test(the_paper_vehicle_is_recognized),
        cmocka_unit_test(reproduced_means_rounds_to_the_printed_value),
        cmocka_unit_test(axle_groups_parse_and_hold_the_rest),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
