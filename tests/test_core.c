/* The real-time core on its own (links libvds-core only; built and run with VDS_CORE_ONLY=ON):
 * the root steppers on problems with known roots, the presets, the vehicle check, the
 * controller's boundary against hostile inputs, and consistent statuses for the same
 * impossibility. */
#include "test_util.h"

#include <stdint.h>
#include <string.h>

#include "vds/controller.h"
#include "vds/driveline.h"
#include "vds/roots.h"
#include "vds/vehicle.h"

/* ---- roots ---------------------------------------------------------------------------------- */

typedef struct {
    const char *name;
    double a, b, x0, root;
} root_problem;

/* f and f' of problem k (GSL's test style: "high entropy" roots) */
static double root_f(int k, double x, double *df)
{
    switch (k) {
    case 0: *df = -sin(x) - 1.0; return cos(x) - x;          /* 0.7390851332151607 */
    case 1: *df = 3.0 * x * x; return x * x * x - 2.385;     /* cbrt(2.385) */
    case 2: *df = 1.0 / (1.0 + x * x); return atan(x - 0.5); /* an inflection: plain Newton diverges from 3 */
    case 3: *df = exp(x); return exp(x) - 2.0;               /* ln 2 */
    default: /* a square-root edge: the slope grows without bound toward x = 1; root 0.9999 */
        *df = 0.5 / sqrt(1.0 - x);
        return 0.01 - sqrt(1.0 - x);
    }
}

/* Drives a solve of f (f(x) and f'(x) into *df) on [a, b] from x0 to its end; returns the
 * evaluations, the outcome into *out and the root into *root. */
static int solve_with(vds_root_method method, const vds_root_opts *o, double (*f)(double, double *),
                      double a, double b, double x0, vds_root_outcome *out, double *root)
{
    double df;
    vds_root r;
    vds_root_set(&r, method, a, f(a, &df), b, f(b, &df), o);
    double x = x0;
    for (;;) {
        const double fx = f(x, &df);
        vds_root_take(&r, x, fx, df);
        if ((*out = vds_root_test(&r)) != VDS_ROOT_CONTINUE)
            break;
        x = vds_root_next(&r);
    }
    *root = vds_root_x(&r);
    return r.iter;
}

static double ln_x(double x, double *df)
{
    *df = 1.0 / x;
    return log(x);
}

static double x30_minus_half(double x, double *df)
{
    *df = 30.0 * pow(x, 29.0);
    return pow(x, 30.0) - 0.5;
}

static void roots_find_known_roots_with_every_method(void **state)
{
    (void)state;
    const root_problem probs[] = {{"cos x - x", 0.0, 2.0, 1.9, 0.7390851332151607},
                                  {"x^3 - 2.385", 0.0, 3.0, 2.9, 1.3361534},
                                  {"atan(x - 0.5)", -10.0, 20.0, 3.0, 0.5},
                                  {"e^x - 2", -5.0, 5.0, 4.0, 0.6931471805599453},
                                  {"0.01 - sqrt(1 - x)", 0.0, 1.0, 0.5, 0.9999}};
    const vds_root_method methods[] = {VDS_ROOT_NEWTON, VDS_ROOT_ILLINOIS, VDS_ROOT_BISECTION,
                                       VDS_ROOT_NEWTON_ILLINOIS, VDS_ROOT_NEWTON_MONOTONE};
    int evaluations[5][5];
    for (size_t k = 0; k < 5; ++k)
        for (size_t m = 0; m < 5; ++m) {
            double df;
            vds_root_opts o = vds_root_opts_default();
            o.tol_x_abs = 1e-13;
            vds_root r;
            vds_root_set(&r, methods[m], probs[k].a, root_f((int)k, probs[k].a, &df), probs[k].b,
                         root_f((int)k, probs[k].b, &df), &o);
            double x = probs[k].x0;
            vds_root_outcome out;
            for (;;) {
                const double f = root_f((int)k, x, &df);
                vds_root_take(&r, x, f, df);
                if ((out = vds_root_test(&r)) != VDS_ROOT_CONTINUE)
                    break;
                x = vds_root_next(&r);
            }
            assert_int_equal(out, VDS_ROOT_CONVERGED);
            const double want = k == 1 ? cbrt(2.385) : probs[k].root;
            assert_close(vds_root_x(&r), want, 1e-12);
            /* the documented bound: a bisection every second (Newton) or fourth (Illinois) step */
            const double halvings = log2((probs[k].b - probs[k].a) / 1e-13) + 1.0;
            const double bound = methods[m] == VDS_ROOT_ILLINOIS ? 4.0 * halvings
                                 : methods[m] == VDS_ROOT_NEWTON ? 2.0 * halvings + 2.0
                                 : methods[m] == VDS_ROOT_NEWTON_ILLINOIS ? 6.0 * halvings + 2.0
                                 : methods[m] == VDS_ROOT_NEWTON_MONOTONE ? 9.0 * halvings + 2.0
                                                                          : halvings + 1.0;
            if (!((double)r.iter <= bound))
                fail_msg("%s, method %zu: %d evaluations > bound %.0f", probs[k].name, m, r.iter,
                         bound);
            evaluations[k][m] = r.iter;
        }
    /* at the square-root edge Newton's steps from below overshoot the bracket: NEWTON bisects
     * (linear), NEWTON_ILLINOIS takes Illinois points instead and needs fewer evaluations */
    printf("square-root edge: NEWTON %d, NEWTON_ILLINOIS %d evaluations\n", evaluations[4][0],
           evaluations[4][3]);
    assert_true(evaluations[4][3] < evaluations[4][0]);

    /* a concave rising function from its lower end, its bracket's other end far: ln x on
     * [0.01, 1000] from 0.01. Newton's steps rise monotonically to the root and grow at first,
     * so NEWTON's halving rule bisects toward 1000; NEWTON_MONOTONE takes them */
    int concave[2];
    for (int m = 0; m < 2; ++m) {
        vds_root_opts o = vds_root_opts_default();
        o.tol_x_abs = 1e-13;
        vds_root_outcome out;
        double root;
        concave[m] = solve_with(m ? VDS_ROOT_NEWTON_MONOTONE : VDS_ROOT_NEWTON, &o, ln_x, 0.01,
                                1000.0, 0.01, &out, &root);
        assert_int_equal(out, VDS_ROOT_CONVERGED);
        assert_close(root, 1.0, 1e-12);
    }
    printf("ln x from 0.01 in [0.01, 1000]: NEWTON %d, NEWTON_MONOTONE %d evaluations\n",
           concave[0], concave[1]);
    assert_true(concave[1] < concave[0]);

    /* the cap on steps that do not halve: x^30 - 0.5 from 1.5, where Newton's steps shrink by
     * only 1/30 each at first; with max_slow_steps 0 NEWTON_MONOTONE is NEWTON, with the default
     * 8 the ninth slow step is a bisection, and without a cap it creeps */
    int creep[3];
    const int caps[3] = {0, 8, 1000000};
    vds_root_opts o = vds_root_opts_default();
    o.tol_x_abs = 1e-13;
    o.max_iter = 2000;
    vds_root_outcome out;
    double root;
    for (int m = 0; m < 3; ++m) {
        o.max_slow_steps = caps[m];
        creep[m] = solve_with(VDS_ROOT_NEWTON_MONOTONE, &o, x30_minus_half, 0.0, 1.5, 1.5, &out,
                              &root);
        assert_int_equal(out, VDS_ROOT_CONVERGED);
        assert_close(root, pow(0.5, 1.0 / 30.0), 1e-12);
    }
    const int newton_iter =
        solve_with(VDS_ROOT_NEWTON, &o, x30_minus_half, 0.0, 1.5, 1.5, &out, &root);
    printf("x^30 - 0.5 from 1.5: NEWTON %d; NEWTON_MONOTONE with max_slow_steps 0 / 8 / 1e6: "
           "%d / %d / %d evaluations\n",
           newton_iter, creep[0], creep[1], creep[2]);
    assert_int_equal(creep[0], newton_iter);
    assert_true(creep[1] < creep[2]);
}

static void roots_report_the_cap(void **state)
{
    (void)state;
    vds_root_opts o = vds_root_opts_default();
    o.max_iter = 3;
    vds_root r;
    double df;
    vds_root_set(&r, VDS_ROOT_BISECTION, 0.0, root_f(0, 0.0, &df), 2.0, root_f(0, 2.0, &df), &o);
    vds_root_outcome out = VDS_ROOT_CONTINUE;
    double x = 1.0;
    for (int it = 0; it < 10 && out == VDS_ROOT_CONTINUE; ++it) {
        const double f = root_f(0, x, &df); /* df set before it is passed */
        vds_root_take(&r, x, f, df);
        out = vds_root_test(&r);
        x = vds_root_next(&r);
    }
    assert_int_equal(out, VDS_ROOT_CAP);
    assert_int_equal(r.iter, 3);
    /* a point that is not a root of finite value on one side: Illinois bisects there */
    vds_root_set(&r, VDS_ROOT_ILLINOIS, 0.0, -1.0, 1.0, HUGE_VAL, NULL);
    x = vds_root_next(&r);
    assert_close(x, 0.5, 0.0);
}

/* ---- presets and the vehicle check ---------------------------------------------------------- */

static void presets_are_static_and_consistent(void **state)
{
    (void)state;
    vds_vehicle_spec a, b;
    assert_int_equal(vds_vehicle_preset("paper-4x4", &a), VDS_OK);
    assert_int_equal(vds_vehicle_preset("paper-4x4-ev", &b), VDS_OK);
    assert_int_equal(vds_vehicle_spec_check(&a), VDS_OK);
    assert_int_equal(vds_vehicle_spec_check(&b), VDS_OK);
    /* the constant omega_0 of the initializer is Eq. (21) with Eq. (27) */
    assert_close(a.model.omega0_rad_s, vds_omega0_for_V_a_star(&a.model, 4.4705), 0.0);
    assert_close(a.model.omega0_rad_s, 38.302829, 1e-6);
    assert_memory_equal(&a.model, &b.model, sizeof a.model);
    for (size_t i = 0; i < 4; ++i) {
        assert_true(isinf(a.info[i].T_max_N_m) && isinf(a.info[i].P_max_W));
        assert_close(b.info[i].T_max_N_m, 4000.0, 0.0);
        assert_close(b.info[i].omega_max_rad_s, 60.0, 0.0);
        assert_close(b.info[i].P_max_W, 60000.0, 0.0);
        assert_int_equal(vds_vehicle_wheel_at(&a, a.info[i].axle, a.info[i].side), (int)i);
    }
    assert_close(a.geometry.axle_x_m[1], 3.9, 0.0);
    assert_string_equal(vds_side_name(VDS_SIDE_CENTER), "center");
    vds_side side;
    assert_int_equal(vds_side_parse("up", &side), VDS_ERR_UNKNOWN_NAME);
}

static void vehicle_check_names_what_is_wrong(void **state)
{
    (void)state;
    vds_vehicle_spec a, b;
    vds_vehicle_preset("paper-4x4", &a);
    b = a;
    b.info[2].axle = 3; /* beyond n_axles */
    assert_int_equal(vds_vehicle_spec_check(&b), VDS_ERR_INVALID);
    b = a;
    b.info[1].side = (vds_side)7;
    assert_int_equal(vds_vehicle_spec_check(&b), VDS_ERR_INVALID);
    b = a;
    b.info[0].T_max_N_m = 0.0;
    assert_int_equal(vds_vehicle_spec_check(&b), VDS_ERR_INVALID);
    b = a;
    b.geometry.axle_x_m[1] = -1.0;
    assert_int_equal(vds_vehicle_spec_check(&b), VDS_ERR_INVALID);
    b = a;
    b.dynamics.torque_bias_ratio = 0.5;
    assert_int_equal(vds_vehicle_spec_check(&b), VDS_ERR_INVALID);
    b = a;
    b.model.wheel[3].K_x_N = NAN;
    assert_int_equal(vds_vehicle_spec_check(&b), VDS_ERR_INVALID);
    assert_int_equal(vds_vehicle_spec_check(NULL), VDS_ERR_INVALID);
    /* three axles without positions: evenly spaced over the wheelbase */
    b = a;
    b.info[2].axle = 3;
    b.info[3].axle = 3;
    vds_vehicle_finish_geometry(&b);
    assert_int_equal(b.geometry.n_axles, 3);
    assert_close(b.geometry.axle_x_m[1], 1.95, 1e-15);
    assert_close(b.geometry.axle_x_m[2], 3.9, 1e-15);
}

/* ---- the controller's boundary -------------------------------------------------------------- */

static void controller_rejects_hostile_inputs_and_structs(void **state)
{
    (void)state;
    vds_vehicle_spec spec;
    vds_vehicle_preset("paper-4x4", &spec);
    vds_opt_problem p;
    assert_int_equal(vds_opt_problem_for_vehicle(&spec, VDS_NORM_RATIO_SUM, &p), VDS_OK);
    vds_controller c;
    vds_controller_output out;
    vds_controller_input in;
    /* NULL pointers */
    assert_int_equal(vds_controller_init(NULL, &spec.model, &p), VDS_ERR_INVALID);
    assert_int_equal(vds_controller_init(&c, NULL, &p), VDS_ERR_INVALID);
    assert_int_equal(vds_controller_update(NULL, &in, &out), VDS_ERR_INVALID);
    /* an uninitialized struct (garbage bytes) is refused without being used */
    memset(&c, 0xA5, sizeof c);
    vds_controller_input_nominal(&spec.model, &in);
    assert_int_equal(vds_controller_update(&c, &in, &out), VDS_ERR_INVALID);
    assert_int_equal(out.held, 0);
    assert_int_equal(vds_controller_init(&c, &spec.model, &p), VDS_OK);
    assert_int_equal(vds_controller_update(&c, NULL, &out), VDS_ERR_INVALID);
    assert_int_equal(vds_controller_update(&c, &in, NULL), VDS_ERR_INVALID);
    vds_controller_output good;
    assert_int_equal(vds_controller_update(&c, &in, &good), VDS_OK);
    assert_true(vds_state_is_finite(&good.state));
    /* finite inputs outside the documented ranges are rejected and the output held */
    const struct {
        double *field, value;
    } bad[] = {{&in.mu_px[0], 50.0},      {&in.mu_px[1], 1e300},  {&in.mu_px[2], 0.0},
               {&in.r0_m[3], 1e-4},       {&in.r0_m[0], 1e300},   {&in.k[1], 1e4},
               {&in.k[2], -1.0},          {&in.R_z_N[0], 0.5},    {&in.R_z_N[1], 1e300},
               {&in.F_sum_N, 1e300},      {&in.F_sum_N, -1e300},  {&in.omega0_rad_s, 1e9},
               {&in.omega0_rad_s, 1e-9},  {&in.power_W, -1.0},    {&in.power_W, NAN}};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
        vds_controller_input_nominal(&spec.model, &in);
        *bad[k].field = bad[k].value;
        assert_int_equal(vds_controller_update(&c, &in, &out), VDS_ERR_INVALID);
        assert_int_equal(out.held, 1);
        assert_memory_equal(out.u, good.u, sizeof good.u);
    }
    /* a struct corrupted after init: a wheel count beyond the arrays */
    c.nominal.n = 40;
    vds_controller_input_nominal(&spec.model, &in);
    assert_int_equal(vds_controller_update(&c, &in, &out), VDS_ERR_INVALID);
}

/* ---- the same impossibility, the same status ------------------------------------------------ */

static void same_impossibility_same_status(void **state)
{
    (void)state;
    vds_vehicle_spec spec;
    vds_vehicle_preset("paper-4x4", &spec);
    vds_vehicle v = spec.model;
    double u[4] = {4.3, 4.3, 4.3, 4.3};
    vds_state st;
    vds_opt_problem p;
    vds_opt_result r;
    /* beyond the braking capacity: no equilibrium, whatever the normalization; outside the
     * model's domain (|F_sum| <= 1e9 N): invalid, whatever the normalization */
    for (int k = 0; k < 4; ++k) {
        vds_opt_problem_default(&spec.model, (vds_normalization)k, &p);
        v.F_sum_N = -1e9;
        assert_int_equal(vds_evaluate(&v, u, NULL, &st), VDS_NO_EQUILIBRIUM);
        assert_int_equal(vds_optimize(&v, &p, NULL, &r), VDS_NO_EQUILIBRIUM);
        v.F_sum_N = -1e300;
        assert_int_equal(vds_evaluate(&v, u, NULL, &st), VDS_ERR_INVALID);
        assert_int_equal(vds_optimize(&v, &p, NULL, &r), VDS_ERR_INVALID);
    }
    /* just below the traction limit: the model and the optimizer both say it moves */
    double cap = 0.0;
    for (size_t i = 0; i < 4; ++i)
        cap += vds_traction_force(&v.wheel[i].traction, 1.0, NULL);
    v.F_sum_N = (1.0 - 1e-12) * cap;
    assert_int_equal(vds_evaluate(&v, u, NULL, &st), VDS_OK);
    assert_true(st.eta_vmp > 0.0 && vds_state_is_finite(&st));
    vds_opt_problem_default(&spec.model, VDS_NORM_RATIO_SUM, &p);
    assert_int_equal(vds_optimize(&v, &p, NULL, &r), VDS_OK);
    assert_true(r.state.eta_vmp > 0.0);
    /* at it: immobilized for both */
    v.F_sum_N = cap;
    assert_int_equal(vds_evaluate(&v, u, NULL, &st), VDS_IMMOBILIZED);
    assert_int_equal(vds_optimize(&v, &p, NULL, &r), VDS_IMMOBILIZED);
    /* no load and no power: the budget never binds, the ratio bounds decide */
    v.F_sum_N = 0.0;
    vds_opt_problem_default(&v, VDS_NORM_POWER, &p);
    assert_close(p.power_W, 0.0, 0.0);
    assert_int_equal(vds_optimize(&v, &p, NULL, &r), VDS_OK);
    assert_true(r.speed_bounded);
    /* no force, no slip: u_i = omega_0 r_i / V, and the wheel with the smallest radius sits on
     * u_min = 0.1 u_fd */
    for (size_t i = 0; i < 4; ++i) {
        assert_close(r.state.s[i], 0.0, 1e-12);
        assert_close(r.state.u[i], 0.1 * 4.3 * v.wheel[i].r0_m / 0.5, 1e-9);
    }
    /* NULL pointers are errors, not crashes */
    assert_int_equal(vds_evaluate(&v, NULL, NULL, &st), VDS_ERR_INVALID);
    assert_int_equal(vds_evaluate(&v, u, NULL, NULL), VDS_ERR_INVALID);
    assert_int_equal(vds_optimize(&v, NULL, NULL, &r), VDS_ERR_INVALID);
    assert_int_equal(vds_optimize(&v, &p, NULL, NULL), VDS_ERR_INVALID);
    vds_opt_problem_default(NULL, VDS_NORM_POWER, &p);
    vds_opt_problem_default(&v, VDS_NORM_POWER, NULL);
    assert_int_equal(vds_opt_problem_for_vehicle(NULL, VDS_NORM_POWER, &p), VDS_ERR_INVALID);
}

/* Values outside the model's domain are refused, never NaN with VDS_OK: denormals, DBL_MAX,
 * zero, in every field of the model's vehicle. */
static void outside_the_domain_is_invalid_never_nan(void **state)
{
    (void)state;
    vds_vehicle_spec spec;
    vds_vehicle_preset("paper-4x4", &spec);
    const double bad[] = {5e-324, 2.2e-308, 0.0, -0.0, -1.0, 1.7976931348623157e308, NAN, INFINITY};
    double u[4] = {4.3, 4.3, 4.3, 4.3};
    for (size_t f = 0; f < 8; ++f)
        for (size_t k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
            vds_vehicle v = spec.model;
            double *field[] = {&v.wheel[1].r0_m, &v.wheel[2].K_x_N, &v.wheel[0].traction.mu_px,
                               &v.wheel[3].traction.R_z_N, &v.wheel[1].traction.k, &v.u_fd,
                               &v.omega0_rad_s, &u[2]};
            const double keep = *field[f];
            *field[f] = bad[k];
            vds_state st;
            vds_opt_problem p;
            vds_opt_result r;
            vds_opt_problem_default(&spec.model, VDS_NORM_MEAN_SPEED, &p);
            const vds_status a = vds_evaluate(&v, u, NULL, &st);
            const vds_status b = f < 7 ? vds_optimize(&v, &p, NULL, &r) : VDS_ERR_INVALID;
            const vds_status c = f < 7 ? vds_open_differential(&v, &st) : VDS_ERR_INVALID;
            if (a != VDS_ERR_INVALID || b != VDS_ERR_INVALID || c != VDS_ERR_INVALID)
                fail_msg("field %zu = %g: evaluate %d, optimize %d, open %d", f, bad[k], a, b, c);
            *field[f] = keep;
        }
}

/* Table 2 through the core alone: the paper's axle-equivalent vehicle built from the preset
 * (R_z and K_x of an axle added), Case III sum 2.1 u_fd. */
static void table2_through_the_core_alone(void **state)
{
    (void)state;
    vds_vehicle_spec spec;
    vds_vehicle_preset("paper-4x4", &spec);
    vds_vehicle a = spec.model;
    a.n = 2;
    for (size_t k = 0; k < 2; ++k) {
        a.wheel[k] = spec.model.wheel[2 * k];
        a.wheel[k].K_x_N = 2.0 * spec.model.wheel[2 * k].K_x_N;
        a.wheel[k].traction.R_z_N = 2.0 * spec.model.wheel[2 * k].traction.R_z_N;
    }
    vds_opt_problem p;
    vds_opt_problem_default(&a, VDS_NORM_RATIO_SUM, &p);
    p.ratio_sum = 2.1 * 4.3;
    vds_opt_result r;
    assert_int_equal(vds_optimize(&a, &p, NULL, &r), VDS_OK);
    assert_close(r.state.eta_vmp, 0.879812, 1e-6);
    assert_close(r.state.u[0], 4.773896, 1e-6);
    assert_close(r.state.u[1], 4.256104, 1e-6);
    assert_close(r.state.s[0], 0.026857, 1e-6);
    assert_close(r.state.s[1], 0.125907, 1e-6);
    assert_close(r.budget_used, 1.0, 1e-12);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(roots_find_known_roots_with_every_method),
        cmocka_unit_test(roots_report_the_cap),
        cmocka_unit_test(presets_are_static_and_consistent),
        cmocka_unit_test(vehicle_check_names_what_is_wrong),
        cmocka_unit_test(controller_rejects_hostile_inputs_and_structs),
        cmocka_unit_test(same_impossibility_same_status),
        cmocka_unit_test(outside_the_domain_is_invalid_never_nan),
        cmocka_unit_test(table2_through_the_core_alone),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
