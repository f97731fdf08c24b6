/* The estimators against known synthetic signals (issue 14): a constant soil they converge to,
 * a step in mu they follow within the documented time, a case they report as not identifiable,
 * and hostile samples. The signals are exact: a wheel's speed follows a prescribed slip on the
 * law F = mu R_z (1 - e^{-k s}), its torque is r F + J omega', the encoder counts are the
 * integrated angle rounded down, the ground speed is delayed and noisy. */
#include "test_util.h"

#include <string.h>

#include "vds/estimator.h"

typedef struct {
    double mu, k, r;    /* the true soil and radius of every wheel */
    double V;           /* true speed [m/s] */
    double s_lo, s_hi;  /* the slip swings between these (excitation) */
    double period_s;    /* of the swing */
} truth;

/* Runs `seconds` of samples; calls back after each with the true values at that time. */
typedef void (*check_fn)(double t, const truth *tr, const vds_estimate *est, void *ctx);

static uint64_t rng = 0x243F6A8885A308D3ULL;
static double gauss(void)
{
    const double u1 = test_uniform(&rng, 1e-12, 1.0), u2 = test_uniform(&rng, 0.0, 1.0);
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

static void run(vds_estimator *e, const vds_vehicle_spec *spec, truth tr, double seconds,
                double step_at, double mu_after, check_fn check, void *ctx)
{
    const double dt = e->p.dt_s, J = e->p.wheel_inertia_kg_m2, cpr = e->p.counts_per_rev;
    const int delay = e->p.ground_delay_samples, every = (int)lround(0.1 / dt);
    double theta[VDS_MAX_WHEELS] = {0}, V_hist[VDS_EST_MAX_DELAY] = {0};
    double omega_prev[VDS_MAX_WHEELS];
    const size_t n = spec->model.n;
    const long steps = lround(seconds / dt);
    for (long j = 0; j <= steps; ++j) {
        const double t = (double)j * dt;
        if (step_at > 0.0 && t >= step_at)
            tr.mu = mu_after;
        vds_sensor_sample z;
        memset(&z, 0, sizeof z);
        for (size_t i = 0; i < n; ++i) {
            /* each wheel's own phase: wheels of the same vehicle at different slips */
            const double ph = 6.283185307179586 * (t / tr.period_s + 0.25 * (double)i);
            const double s = tr.s_lo + (tr.s_hi - tr.s_lo) * 0.5 * (1.0 + sin(ph));
            const double omega = tr.V / (tr.r * (1.0 - s));
            const double R_z = spec->model.wheel[i].traction.R_z_N;
            const double F = tr.mu * R_z * (1.0 - exp(-tr.k * s));
            const double domega = j > 0 ? (omega - omega_prev[i]) / dt : 0.0;
            theta[i] += omega * dt;
            omega_prev[i] = omega;
            z.counts[i] = floor(theta[i] * cpr / 6.283185307179586);
            z.torque_N_m[i] = tr.r * F + J * domega + 0.01 * tr.r * R_z * gauss();
        }
        z.a_x_m_s2 = 0.02 + 0.05 * gauss(); /* a bias and noise, no acceleration */
        V_hist[j % VDS_EST_MAX_DELAY] = tr.V;
        if (j >= delay && j % every == 0) {
            z.ground_valid = 1;
            z.ground_speed_m_s = V_hist[(j - delay) % VDS_EST_MAX_DELAY] + 0.05 * gauss();
        }
        vds_estimate est;
        assert_int_equal(vds_estimator_update(e, &z, &est), VDS_OK);
        if (check)
            check(t, &tr, &est, ctx);
    }
}

static void setup_estimator(vds_estimator *e, vds_vehicle_spec *spec, double forgetting)
{
    assert_int_equal(vds_vehicle_preset("paper-4x4", spec), VDS_OK);
    vds_estimator_params p;
    assert_int_equal(vds_estimator_params_default(spec, 0.001, &p), VDS_OK);
    if (forgetting > 0.0)
        p.forgetting = forgetting;
    assert_int_equal(vds_estimator_init(e, spec, &p, 4.0), VDS_OK);
}

typedef struct {
    double V_err2, F_err2, count;
} errors;

static void collect(double t, const truth *tr, const vds_estimate *est, void *ctx)
{
    errors *er = ctx;
    if (t < 5.0)
        return;
    er->V_err2 += (est->V_x_m_s - tr->V) * (est->V_x_m_s - tr->V);
    ++er->count;
}

static void constant_soil_is_found(void **state)
{
    (void)state;
    vds_vehicle_spec spec;
    static vds_estimator e;
    setup_estimator(&e, &spec, 0.0);
    const truth tr = {0.37, 6.2, 0.496, 4.1, 0.01, 0.30, 1.7};
    errors er = {0, 0, 0};
    run(&e, &spec, tr, 12.0, -1.0, 0.0, collect, &er);
    const vds_estimate *est = &e.last;
    /* the accuracy documented in docs/estimation.md: mu to 0.08, k to 35 %, r0 to 1 %, with
     * 1024-count encoders and 1 % torque noise (the force observer's lag behind the slip is the
     * main error) */
    for (size_t i = 0; i < 4; ++i) {
        assert_close(est->mu_px[i], 0.37, 0.08);
        assert_close(est->k[i], 6.2, 0.35 * 6.2);
        assert_close(est->r0_m[i], 0.496, 0.01 * 0.496);
        assert_true(est->identifiable[i]);
        assert_true(isfinite(est->F_sum_N) && isfinite(est->slope_N[i]));
    }
    assert_close(sqrt(er.V_err2 / er.count), 0.0, 0.03); /* speed RMS error < 3 cm/s */
    assert_close(est->a_x_bias_m_s2, 0.02, 0.01);
}

typedef struct {
    double step_at, mu_after, reached_at;
} follow;

static void follow_step(double t, const truth *tr, const vds_estimate *est, void *ctx)
{
    (void)tr;
    follow *f = ctx;
    if (t < f->step_at || f->reached_at > 0.0)
        return;
    int all = 1;
    for (size_t i = 0; i < 4; ++i)
        all &= fabs(est->mu_px[i] - f->mu_after) <= 0.05;
    if (all)
        f->reached_at = t;
}

/* The documented time to follow a step in mu (docs/estimation.md): 1.5 s with the default
 * forgetting (0.99 per 10 ms update: a memory of 1 s), the swing of slips above. */
#define STEP_FOLLOW_S 1.5

static void a_step_in_mu_is_followed(void **state)
{
    (void)state;
    vds_vehicle_spec spec;
    static vds_estimator e;
    setup_estimator(&e, &spec, 0.0);
    const truth tr = {0.55, 5.0, 0.5, 4.4, 0.02, 0.30, 0.9};
    follow f = {6.0, 0.30, -1.0};
    run(&e, &spec, tr, 9.0, f.step_at, f.mu_after, follow_step, &f);
    assert_true(f.reached_at > 0.0);
    printf("step 0.55 -> 0.30 followed within 0.05 after %.3f s\n", f.reached_at - f.step_at);
    assert_true(f.reached_at - f.step_at <= STEP_FOLLOW_S);
}

static void small_slips_are_not_identifiable(void **state)
{
    (void)state;
    vds_vehicle_spec spec;
    static vds_estimator e;
    setup_estimator(&e, &spec, 0.0);
    /* slips of 0.5 to 3 %: y ~ mu k s, only the slope mu k R_z is observed */
    const truth tr = {0.42, 5.5, 0.5, 4.2, 0.005, 0.03, 1.3};
    run(&e, &spec, tr, 8.0, -1.0, 0.0, NULL, NULL);
    const vds_estimate *est = &e.last;
    vds_controller_input in;
    assert_int_equal(vds_estimate_to_input(&e, est, 38.3, &in), VDS_OK);
    for (size_t i = 0; i < 4; ++i) {
        assert_false(est->identifiable[i]);
        assert_true(est->mu_std[i] > e.p.mu_std_max);
        /* the slope is found, roughly: within a factor 2.5 (measured +54 % on three wheels,
         * +126 % on the fourth: at 0.5-3 % slip the slip is a few counts of V / omega, within
         * the speed estimate's error; docs/estimation.md) */
        const double R = est->R_z_N[i], C = 0.42 * 5.5 * R;
        assert_true(est->slope_N[i] > 0.4 * C && est->slope_N[i] < 2.5 * C);
        /* the fallback: the conservative mu and the observed slope */
        assert_close(in.mu_px[i], e.p.mu_fallback, 0.0);
        assert_close(in.mu_px[i] * in.k[i] * in.R_z_N[i], est->slope_N[i], 1e-9 * est->slope_N[i]);
    }
}

static void hostile_samples_are_rejected(void **state)
{
    (void)state;
    vds_vehicle_spec spec;
    static vds_estimator e;
    setup_estimator(&e, &spec, 0.0);
    vds_sensor_sample z;
    memset(&z, 0, sizeof z);
    vds_estimate est, good;
    assert_int_equal(vds_estimator_update(&e, &z, &good), VDS_OK);
    const double bad[] = {NAN, INFINITY, 0.5, 1e300};
    for (size_t k = 0; k < 4; ++k) {
        vds_sensor_sample b = z;
        b.counts[1] = bad[k]; /* not a whole finite count */
        assert_int_equal(vds_estimator_update(&e, &b, &est), VDS_ERR_INVALID);
        assert_memory_equal(&est, &good, sizeof est);
    }
    vds_sensor_sample b = z;
    b.torque_N_m[0] = NAN;
    assert_int_equal(vds_estimator_update(&e, &b, &est), VDS_ERR_INVALID);
    b = z;
    b.ground_valid = 1;
    b.ground_speed_m_s = -1.0;
    assert_int_equal(vds_estimator_update(&e, &b, &est), VDS_ERR_INVALID);
    assert_int_equal(vds_estimator_update(&e, NULL, &est), VDS_ERR_INVALID);
    assert_int_equal(vds_estimator_update(NULL, &z, &est), VDS_ERR_INVALID);
    static vds_estimator garbage;
    memset(&garbage, 0x5A, sizeof garbage);
    assert_int_equal(vds_estimator_update(&garbage, &z, &est), VDS_ERR_INVALID);
    vds_estimator_params p;
    assert_int_equal(vds_estimator_params_default(&spec, 0.001, &p), VDS_OK);
    p.forgetting = 1.5;
    assert_int_equal(vds_estimator_init(&garbage, &spec, &p, 4.0), VDS_ERR_INVALID);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(constant_soil_is_found),
        cmocka_unit_test(a_step_in_mu_is_followed),
        cmocka_unit_test(small_slips_are_not_identifiable),
        cmocka_unit_test(hostile_samples_are_rejected),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
