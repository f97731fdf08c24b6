/* vds drive's parts: tyre, relaxation, motors, differential tree, courses, tracks, steering. */
#include "test_util.h"

#include <gsl/gsl_errno.h>
#include <stdlib.h>
#include <string.h>

#include "vds/drive_course.h"
#include "vds/drive_differential.h"
#include "vds/drive_motor.h"
#include "vds/drive_plant.h"
#include "vds/drive_steering.h"
#include "vds/drive_track.h"
#include "vds/drive_tyre.h"
#include "vds/vehicle_file.h"

static const vds_traction soil = {VDS_TRACTION_EXPONENTIAL, 0.5, 16364.274, 4.79915402};
static const double C_alpha = 179000.0;

/* With no lateral slip the combined law is Eq. (25) itself, skid and lock included. */
static void tyre_pure_longitudinal_is_eq25(void **state)
{
    (void)state;
    const double s[] = {-40.0, -2.0, -0.3, -1e-6, 0.0, 1e-6, 0.05, 0.086, 0.5, 1.0};
    for (size_t j = 0; j < sizeof s / sizeof s[0]; ++j) {
        vds_tyre_force f;
        vds_tyre_forces(&soil, C_alpha, s[j], 0.0, &f);
        double dF;
        const double F = vds_traction_force(&soil, s[j], &dF);
        assert_close(f.F_x_N, F, 1e-9 * fabs(F) + 1e-9);
        assert_close(f.dFx_ds_N, dF, 1e-9 * dF + 1e-6);
        assert_close(f.F_y_N, 0.0, 0.0);
    }
}

/* Combined slip: bounded by mu R_z, initial lateral slope C_alpha, force opposite the lateral
 * sliding, dF_x/ds against a central difference. */
static void tyre_combined(void **state)
{
    (void)state;
    const double bound = soil.mu_px * soil.R_z_N;
    uint64_t rng = 42;
    for (int k = 0; k < 2000; ++k) {
        const double s = test_uniform(&rng, -3.0, 1.0), a = test_uniform(&rng, -0.5, 0.5);
        vds_tyre_force f, fp, fm;
        vds_tyre_forces(&soil, C_alpha, s, a, &f);
        if (!(hypot(f.F_x_N, f.F_y_N) <= bound * (1.0 + 1e-12)))
            fail_msg("|F| = %g above mu R_z = %g at s = %g, alpha = %g", hypot(f.F_x_N, f.F_y_N),
                     bound, s, a);
        assert_true(f.F_y_N * a <= 0.0);
        const double h = 1e-6;
        vds_tyre_forces(&soil, C_alpha, s + h, a, &fp);
        vds_tyre_forces(&soil, C_alpha, s - h, a, &fm);
        assert_close(f.dFx_ds_N, (fp.F_x_N - fm.F_x_N) / (2.0 * h), 1e-4 * bound);
    }
    vds_tyre_force f;
    vds_tyre_forces(&soil, C_alpha, 0.0, 1e-7, &f);
    assert_close(f.F_y_N, -C_alpha * 1e-7, 1e-5 * C_alpha * 1e-7);
}

/* The relaxation steps hold the paper's slip at steady state (V_t in the denominator), relax
 * with the time constant sigma / V_t, and the lateral one to v_c / |v_l|. */
static void relaxation(void **state)
{
    (void)state;
    const double r = 0.5, omega = 10.0, v = 4.6, sigma = 0.4, dt = 1e-4;
    double s = 0.0;
    const double target = (omega * r - v) / (omega * r), tau = sigma / (omega * r);
    const int steps = (int)floor(tau / dt + 0.5);
    for (int k = 0; k < steps; ++k) {
        double p, q;
        vds_tyre_relax_coefficients(s, omega, r, v, sigma, dt, &p, &q);
        s = p + q * omega;
    }
    assert_close(s, target * (1.0 - exp(-1.0)), 2e-3 * target);
    for (int k = 0; k < 100 * steps; ++k) {
        double p, q;
        vds_tyre_relax_coefficients(s, omega, r, v, sigma, dt, &p, &q);
        s = p + q * omega;
    }
    assert_close(s, target, 1e-12);
    double a = 0.0;
    for (int k = 0; k < 100000; ++k)
        a = vds_tyre_relax_lateral(a, 0.1, 4.0, 0.6, dt);
    assert_close(a, 0.1 / 4.0, 1e-12);
    /* at rest (omega = 0) the slip state is a deflection: the contact moving back 1 cm under a
     * still wheel builds s = 0.01 / sigma, and it stays while nothing moves */
    double p, q;
    vds_tyre_relax_coefficients(0.0, 0.0, r, -0.01 / 0.01, sigma, 0.01, &p, &q);
    assert_close(p + q * 0.0, 0.01 / sigma, 1e-15);
    vds_tyre_relax_coefficients(0.01 / sigma, 0.0, r, 0.0, sigma, 0.01, &p, &q);
    assert_close(p + q * 0.0, 0.01 / sigma, 1e-15);
}

static void motor_limits_and_lag(void **state)
{
    (void)state;
    const vds_motor m = {4000.0, 60.0, 60000.0, 0.005};
    assert_close(vds_motor_limit(&m, 9000.0, 1.0), 4000.0, 0.0);
    assert_close(vds_motor_limit(&m, -9000.0, 1.0), -4000.0, 0.0);
    assert_close(vds_motor_limit(&m, 4000.0, 30.0), 2000.0, 1e-9); /* 60 kW at 30 rad/s */
    assert_close(vds_motor_limit(&m, -4000.0, 30.0), -4000.0, 0.0); /* braking: not limited */
    assert_close(vds_motor_limit(&m, 500.0, 60.0), 0.0, 0.0);      /* speed limit */
    assert_close(vds_motor_limit(&m, 500.0, 59.1), 500.0 * 0.9 / 1.2, 1e-9);
    double T = 0.0;
    const double dt = 1e-3;
    for (int k = 0; k < 5; ++k)
        T = vds_motor_step(&m, T, 1000.0, 1.0, dt);
    assert_close(T, 1000.0 * (1.0 - exp(-1.0)), 1e-9);
    vds_vehicle_spec v;
    vds_vehicle_preset("paper-4x4-ev", &v);
    const vds_motor c = vds_motor_central(&v);
    assert_close(c.T_max_N_m, 16000.0, 0.0);
    assert_close(c.P_max_W, 240000.0, 0.0);
    assert_close(c.omega_max_rad_s, 60.0, 0.0);
}

/* Wheel responses omega_i = c_i + d_i T_i for a test: unequal wheels. */
static const double c4[4] = {10.0, 10.5, 9.8, 9.9}, d4[4] = {1e-3, 5e-3, 5e-4, 8e-4};

static void differential_open_and_locked(void **state)
{
    (void)state;
    vds_vehicle_spec v;
    vds_vehicle_preset("paper-4x4", &v);
    vds_diff_tree t;
    assert_int_equal(vds_diff_tree_build(&v, 1.0, &t), VDS_OK);
    assert_int_equal((int)t.n_nodes, 3); /* centre, front, rear */
    double T[4], w[4];
    const double root = vds_diff_tree_solve(&t, c4, d4, 4000.0, T, w);
    for (int i = 0; i < 4; ++i) {
        assert_close(T[i], 1000.0, 1e-9); /* equal torque */
        assert_close(w[i], c4[i] + d4[i] * 1000.0, 1e-12);
    }
    assert_close(root, (w[0] + w[1] + w[2] + w[3]) / 4.0, 1e-12);
    assert_close(vds_diff_tree_loss(&t, w), 0.0, 1e-9);
    assert_int_equal(vds_diff_tree_build(&v, HUGE_VAL, &t), VDS_OK);
    const double wl = vds_diff_tree_solve(&t, c4, d4, 4000.0, T, w);
    double sum = 0.0;
    for (int i = 0; i < 4; ++i) {
        assert_close(w[i], wl, 1e-12); /* one speed */
        assert_close(w[i], c4[i] + d4[i] * T[i], 1e-9);
        sum += T[i];
    }
    assert_close(sum, 4000.0, 1e-9);
}

/* A Torsen with bias ratio 2.5: a free-spinning wheel (large d) gets its share, the other wheel
 * of the axle 2.5 times that; a locked state is kept while within the bias; never negative loss. */
static void differential_torque_bias(void **state)
{
    (void)state;
    vds_vehicle_spec v;
    vds_vehicle_preset("paper-4x4", &v);
    vds_diff_tree t;
    assert_int_equal(vds_diff_tree_build(&v, 2.5, &t), VDS_OK);
    const double c[4] = {10.0, 10.0, 10.0, 10.0};
    const double d[4] = {0.5, 1e-3, 1e-3, 1e-3}; /* FL on ice */
    double T[4], w[4];
    vds_diff_tree_solve(&t, c, d, 4000.0, T, w);
    assert_close(T[1] / T[0], 2.5, 1e-9);
    assert_true(w[0] > w[1]);
    const double w_mid[4] = {w[0], w[1], w[2], w[3]};
    assert_true(vds_diff_tree_loss(&t, w_mid) >= 0.0);
    /* equal wheels: every differential stays locked, equal torques */
    const double d_eq[4] = {1e-3, 1e-3, 1e-3, 1e-3};
    vds_diff_tree_build(&v, 2.5, &t);
    vds_diff_tree_solve(&t, c, d_eq, 4000.0, T, w);
    for (int i = 0; i < 4; ++i)
        assert_close(T[i], 1000.0, 1e-9);
    assert_int_equal(t.node[0].state, VDS_DIFF_LOCKED);
    assert_int_equal((int)t.unresolved, 0);
}

/* A 6x6: axle 1 against axles 2-3 (1/3, 2/3 of the torque), then axle 2 against 3. */
static void differential_six_wheels(void **state)
{
    (void)state;
    vds_vehicle_spec v;
    char err[VDS_ERRMSG_LEN];
    assert_int_equal(vds_vehicle_read_file(VDS_SOURCE_DIR "/data/example-6x6.json", &v, err), VDS_OK);
    vds_diff_tree t;
    assert_int_equal(vds_diff_tree_build(&v, 1.0, &t), VDS_OK);
    assert_int_equal((int)t.n_nodes, 5);
    assert_close(t.node[0].p[0], 1.0 / 3.0, 1e-15);
    const double c[6] = {9, 9.5, 10, 10.5, 11, 11.5}, d[6] = {1e-3, 2e-3, 3e-3, 4e-3, 5e-3, 6e-3};
    double T[6], w[6];
    const double root = vds_diff_tree_solve(&t, c, d, 6000.0, T, w);
    double mean = 0.0;
    for (int i = 0; i < 6; ++i) {
        assert_close(T[i], 1000.0, 1e-9);
        mean += w[i] / 6.0;
    }
    assert_close(root, mean, 1e-12);
}

static void course_circle_and_projection(void **state)
{
    (void)state;
    vds_course c;
    char err[VDS_ERRMSG_LEN];
    assert_int_equal(vds_course_make("circle:10", 200.0, 20.0, &c, err), VDS_OK);
    for (int j = 0; j <= 27; ++j) {
        const double s = 7.3 * j;
        double x, y, psi, k;
        vds_course_at(&c, s, &x, &y, &psi, &k);
        assert_close(hypot(x, y - 10.0), 10.0, 1e-9);
        assert_close(psi, s / 10.0, 1e-9);
        assert_close(k, 0.1, 1e-15);
    }
    size_t hint = SIZE_MAX;
    double off;
    /* a point 1 m outside the circle (to the right of a left turn) at 30 degrees */
    const double th = 3.14159265358979323846 / 6.0;
    const double s = vds_course_project(&c, 11.0 * sin(th), 10.0 - 11.0 * cos(th), &hint, &off);
    assert_close(s, 10.0 * th, 2e-3); /* to a fraction of a 5 cm table step */
    assert_close(off, -1.0, 1e-4 + 1e-3);
    vds_course_free(&c);
    assert_int_equal(vds_course_make("circle:1", 100.0, 0.0, &c, err), VDS_ERR_CONFIG);
    assert_non_null(strstr(err, "2 <= R"));
    assert_int_equal(vds_course_make("circle:ten", 100.0, 0.0, &c, err), VDS_ERR_CONFIG);
    assert_int_equal(vds_course_make("/nonexistent/course.json", 100.0, 0.0, &c, err), VDS_ERR_IO);
    assert_non_null(strstr(err, "/nonexistent/course.json"));
}

/* A file with constant curvature 0.1 is circle:10; waypoints give their polyline. */
static void course_files(void **state)
{
    (void)state;
    vds_course a, b;
    char err[VDS_ERRMSG_LEN];
    const char *curv = "{\"name\": \"ring\", \"curvature\": [{\"s_m\": 0, \"kappa_1_m\": 0.1}]}";
    assert_int_equal(vds_course_parse(curv, "ring.json", 100.0, 10.0, &a, err), VDS_OK);
    assert_int_equal(vds_course_make("circle:10", 100.0, 10.0, &b, err), VDS_OK);
    assert_int_equal((int)a.n, (int)b.n);
    for (size_t j = 0; j < a.n; ++j) {
        assert_close(a.x_m[j], b.x_m[j], 1e-9);
        assert_close(a.y_m[j], b.y_m[j], 1e-9);
    }
    assert_string_equal(a.name, "ring");
    vds_course_free(&a);
    vds_course_free(&b);
    const char *wp = "{\"waypoints\": [{\"x_m\": 0, \"y_m\": 0}, {\"x_m\": 30, \"y_m\": 0}, "
                     "{\"x_m\": 30, \"y_m\": 40}]}";
    assert_int_equal(vds_course_parse(wp, "wp.json", 100.0, 10.0, &a, err), VDS_OK);
    double x, y;
    vds_course_at(&a, 50.0, &x, &y, NULL, NULL); /* 30 m along x, then 20 m up */
    assert_close(x, 30.0, 1e-9);
    assert_close(y, 20.0, 1e-9);
    vds_course_at(&a, -10.0, &x, &y, NULL, NULL); /* straight lead-in before the start */
    assert_close(x, -10.0, 1e-9);
    vds_course_free(&a);
    struct {
        const char *json, *needle;
    } bad[] = {
        {"{\"curvature\": [{\"s_m\": 0, \"kappa_1_m\": 0}], \"waypoints\": []}", "exactly one"},
        {"{\"curvatures\": []}", "unknown key"},
        {"{\"curvature\": [{\"s_m\": 0, \"kappa_1_m\": 0}, {\"s_m\": 0, \"kappa_1_m\": 0.1}]}",
         "curvature[1].s_m"},
        {"{\"curvature\": [{\"s_m\": 1, \"kappa_1_m\": 0}]}", "curvature[0].s_m"},
        {"{\"curvature\": [{\"s_m\": 0, \"kappa_1_m\": 0.9}]}", "kappa_1_m"},
        {"{\"curvature\": [{\"s_m\": 0, \"kappa_1_m\": 0, \"kappa_1_m\": 0}]}", "repeats"},
        {"{\"name\": \"a;b\", \"curvature\": [{\"s_m\": 0, \"kappa_1_m\": 0}]}", "character"},
        {"{\"waypoints\": [{\"x_m\": 0, \"y_m\": 0}, {\"x_m\": 0, \"y_m\": 0.01}]}", "waypoints[1]"},
        {"{\"waypoints\": [{\"x_m\": 0, \"y_m\": 0}]}", "waypoints"},
        {"[1, 2]", "must be a JSON object"},
        {"{\"curvature\": [{\"s_m\": 0, \"kappa_1_m\": 0}]", "line 1"},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
        assert_int_equal(vds_course_parse(bad[k].json, "bad.json", 100.0, 10.0, &a, err),
                         VDS_ERR_INPUT);
        if (!strstr(err, bad[k].needle) || !strstr(err, "bad.json"))
            fail_msg("case %zu: message '%s' lacks '%s'", k, err, bad[k].needle);
    }
}

/* The example course files: the s-bend turns left by 1.75 rad (a 10 m ramp and a 30 m arc of
 * curvature 0.05) and right back to its start heading; the lane change is 3.5 m to the left at
 * 50 to 75 m along x. */
static void course_examples(void **state)
{
    (void)state;
    vds_course c;
    char err[VDS_ERRMSG_LEN];
    assert_int_equal(vds_course_make(VDS_SOURCE_DIR "/data/course-s-bend.json", 200.0, 10.0, &c, err),
                     VDS_OK);
    double psi;
    vds_course_at(&c, 60.0, NULL, NULL, &psi, NULL);
    assert_close(psi, 0.5 * 10.0 * 0.05 + 30.0 * 0.05, 1e-6); /* ramp, then arc */
    vds_course_at(&c, 150.0, NULL, NULL, &psi, NULL);
    assert_close(psi, 0.0, 1e-9);
    vds_course_free(&c);
    assert_int_equal(vds_course_make(VDS_SOURCE_DIR "/data/course-lane-change.json", 200.0, 10.0,
                                     &c, err), VDS_OK);
    size_t hint = SIZE_MAX;
    double off;
    const double s = vds_course_project(&c, 60.0, 3.5, &hint, &off);
    assert_close(off, 0.0, 1e-9);
    assert_close(s, 30.0 + hypot(20.0, 3.5) + 10.0, 1e-9);
    vds_course_free(&c);
}

/* Tracks: deterministic by seed, independent of the sampling order; a patch is a place on the
 * course; a follower meets its leader's ground where the leader was at the same course point. */
static void tracks(void **state)
{
    (void)state;
    vds_vehicle_spec v;
    vds_vehicle_preset("paper-4x4", &v);
    vds_terrain_spec ter;
    vds_terrain_preset("nsl", &ter);
    ter.mu_px.n_patches = 1;
    ter.mu_px.patch[0] = (vds_patch){100.0, 112.0, 0.12, 1u << 0}; /* FL */
    ter.rear_in_front_track = 1;
    vds_track a, b;
    assert_int_equal(vds_track_init(&a, &ter, &v, -30.0, 400.0, 0.02, 7), VDS_OK);
    assert_int_equal(vds_track_init(&b, &ter, &v, -30.0, 400.0, 0.02, 7), VDS_OK);
    assert_int_equal(a.leader[2], 0);
    assert_int_equal(a.leader[3], 1);
    assert_int_equal(a.leader[0], -1);
    double mu, rf, k, mu2, rf2, k2;
    vds_track_sample(&a, 1, 55.5, 55.5, &mu, &rf, &k);
    vds_track_sample(&b, 1, 55.5, 55.5, &mu2, &rf2, &k2);
    assert_close(mu, mu2, 0.0);
    assert_close(k, v.model.wheel[1].traction.k, 0.0);
    vds_track_sample(&a, 0, 20.0, 105.0, &mu, &rf, &k); /* on the patch by place */
    assert_close(mu, 0.12, 0.0);
    vds_track_sample(&a, 0, 105.0, 20.0, &mu, &rf, &k); /* not by track length */
    assert_true(mu != 0.12);
    /* the leader (FL) travels a longer track than the course (factor 1.1) */
    for (int j = 0; j <= 2000; ++j) {
        const double p = 0.1 * j;
        assert_int_equal(vds_track_record(&a, 0, p, 1.1 * p), VDS_OK);
    }
    double mu_l, mu_f;
    vds_track_sample(&a, 0, 1.1 * 80.0, 80.0, &mu_l, &rf, &k);
    vds_track_sample(&a, 2, 0.0, 80.0, &mu_f, &rf, &k); /* RL at the same course point */
    assert_close(mu_f, mu_l, 1e-12);
    vds_track_sample(&a, 2, 0.0, 106.0, &mu_f, &rf, &k); /* the leader's patch */
    assert_close(mu_f, 0.12, 0.0);
    vds_track_free(&a);
    vds_track_free(&b);
    vds_terrain_spec u;
    vds_track_uniform_spec(&ter, &v, &u);
    assert_int_equal(vds_track_init(&a, &u, &v, -30.0, 400.0, 0.02, 7), VDS_OK);
    assert_true(a.uniform);
    vds_track_sample(&a, 3, 123.0, 17.0, &mu, &rf, &k);
    assert_close(mu, 0.5, 0.0);
    assert_close(rf, 1.0, 0.0);
    vds_track_free(&a);
}

/* Pure pursuit on a circle at the kinematic pose asks for the circle's curvature; the Ackermann
 * angles put the turn centre on the rear-axle line. */
static void steering_on_circle(void **state)
{
    (void)state;
    vds_vehicle_spec v;
    vds_vehicle_preset("paper-4x4", &v);
    vds_plant p;
    assert_int_equal(vds_plant_init(&p, &v), VDS_OK);
    assert_close(p.L_m, 3.9, 1e-12);
    vds_course c;
    char err[VDS_ERRMSG_LEN];
    vds_course_make("circle:20", 200.0, 50.0, &c, err);
    vds_plant_state s;
    memset(&s, 0, sizeof s);
    const double th = 1.0; /* rear reference at angle 1 rad on the circle, tangent heading */
    s.psi_rad = th;
    const double xr = 20.0 * sin(th), yr = 20.0 - 20.0 * cos(th);
    s.X_m = xr - p.x_ref_m * cos(th);
    s.Y_m = yr - p.x_ref_m * sin(th);
    s.V_x_m_s = 4.0;
    const vds_steering st = vds_steering_default();
    const double kappa = vds_steering_update(&st, &c, &p, &s, 20.0 * th);
    assert_close(kappa, 0.05, 1e-4);
    /* FL steers more than FR (inner wheel), both point away from the centre on the rear line */
    assert_true(s.delta_rad[0] > s.delta_rad[1]);
    assert_close(tan(s.delta_rad[0]), 3.9 / (20.0 - 1.0), 1e-3 * 3.9 / 19.0);
    assert_close(s.delta_rad[2], 0.0, 0.0);
    vds_course_free(&c);
}

int main(void)
{
    gsl_set_error_handler_off();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(tyre_pure_longitudinal_is_eq25),
        cmocka_unit_test(tyre_combined),
        cmocka_unit_test(relaxation),
        cmocka_unit_test(motor_limits_and_lag),
        cmocka_unit_test(differential_open_and_locked),
        cmocka_unit_test(differential_torque_bias),
        cmocka_unit_test(differential_six_wheels),
        cmocka_unit_test(course_circle_and_projection),
        cmocka_unit_test(course_files),
        cmocka_unit_test(course_examples),
        cmocka_unit_test(tracks),
        cmocka_unit_test(steering_on_circle),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
