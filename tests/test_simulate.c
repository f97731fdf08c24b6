/* Terrain processes, terrain files and the course simulation (issue 4 acceptance). */
#include "test_util.h"

#include <gsl/gsl_errno.h>
#include <stdlib.h>
#include <string.h>

#include "vds/simulate.h"
#include "vds/terrain_file.h"

static vds_vehicle_spec veh;

static int setup(void **state)
{
    (void)state;
    gsl_set_error_handler_off();
    return vds_vehicle_preset("paper-4x4", &veh);
}

/* Mean, standard deviation and autocorrelation at lag k of x[0..n). */
static void moments(const double *x, size_t n, size_t k, double *mean, double *sd, double *rho)
{
    double m = 0.0, v = 0.0, c = 0.0;
    for (size_t j = 0; j < n; ++j)
        m += x[j] / (double)n;
    for (size_t j = 0; j < n; ++j)
        v += (x[j] - m) * (x[j] - m) / (double)n;
    for (size_t j = 0; j + k < n; ++j)
        c += (x[j] - m) * (x[j + k] - m) / (double)(n - k);
    *mean = m;
    *sd = sqrt(v);
    *rho = c / v;
}

/* A 20 km Gauss-Markov process (bounds far away): mean, std and the autocorrelation at one
 * correlation length (e^-1) within their sampling errors, for each wheel. For an OU process over
 * a length D >> L, the standard error of the mean is about sigma sqrt(2 L / D) (here 0.01 sigma);
 * that of the lag-L autocorrelation is of the same order. */
static void gauss_markov_statistics(void **state)
{
    (void)state;
    vds_terrain_spec spec;
    vds_terrain_preset("nsl", &spec);
    spec.mu_px.min = -10.0;
    spec.mu_px.max = 10.0;
    spec.mu_px.correlation_length_m = 2.385;
    vds_terrain t;
    const double dx = 0.05, D = 20000.0;
    assert_int_equal(vds_terrain_generate(&spec, &veh, D, dx, 42, &t), 0);
    const size_t lag = (size_t)llround(2.385 / dx);
    const double se = 0.1 * sqrt(2.0 * 2.385 / D);
    for (size_t i = 0; i < 4; ++i) {
        double m, sd, rho;
        moments(t.mu_px + i * t.n_points, t.n_points, lag, &m, &sd, &rho);
        assert_close(m, 0.5, 4.0 * se);
        assert_close(sd, 0.1, 4.0 * se);
        assert_close(rho, exp(-1.0), 4.0 * sqrt(2.0 * 2.385 / D));
        moments(t.r_factor + i * t.n_points, t.n_points, (size_t)llround(1.0 / dx), &m, &sd, &rho);
        assert_close(m, 1.0, 4.0 * 0.01 * sqrt(2.0 / D));
        assert_close(sd, 0.01, 4.0 * 0.01 * sqrt(2.0 / D));
        assert_close(rho, exp(-1.0), 4.0 * sqrt(2.0 / D));
    }
    /* independent wheels are uncorrelated */
    double c = 0.0;
    for (size_t j = 0; j < t.n_points; ++j)
        c += (t.mu_px[j] - 0.5) * (t.mu_px[t.n_points + j] - 0.5) / (0.01 * (double)t.n_points);
    assert_close(c, 0.0, 4.0 * sqrt(2.0 * 2.385 / D));
    vds_terrain_free(&t);
}

static void same_seed_same_terrain(void **state)
{
    (void)state;
    vds_terrain_spec spec;
    vds_terrain_preset("nsl", &spec);
    vds_terrain a, b, c;
    assert_int_equal(vds_terrain_generate(&spec, &veh, 100.0, 0.02, 7, &a), 0);
    assert_int_equal(vds_terrain_generate(&spec, &veh, 100.0, 0.02, 7, &b), 0);
    assert_int_equal(vds_terrain_generate(&spec, &veh, 100.0, 0.02, 8, &c), 0);
    const size_t bytes = a.n_wheels * a.n_points * sizeof(double);
    assert_memory_equal(a.mu_px, b.mu_px, bytes);
    assert_memory_equal(a.r_factor, b.r_factor, bytes);
    assert_memory_not_equal(a.mu_px, c.mu_px, bytes);
    /* the values are fixed by GSL's MT19937 and the process (docs/terrain-nsl.md): pinned, so a
     * change of the generator, the seeding or the process fails here (the last digits may move
     * with the compiler's floating-point contraction, hence 1e-12) */
    assert_close(a.mu_px[0], 0.53363602856143777, 1e-12);
    assert_close(a.mu_px[1], 0.5535772834313224, 1e-12);
    assert_close(a.mu_px[a.n_points + 5], 0.44975636106575589, 1e-12);
    assert_close(a.r_factor[0], 1.000034582627743, 1e-12);
    vds_terrain_free(&a);
    vds_terrain_free(&b);
    vds_terrain_free(&c);
}

static void rear_wheels_follow_front_tracks_and_patches_stay_on_the_ground(void **state)
{
    (void)state;
    vds_terrain_spec spec;
    char err[VDS_ERRMSG_LEN];
    assert_int_equal(vds_terrain_read_file(VDS_SOURCE_DIR "/data/mud-patch.json", &veh, &spec, err),
                     VDS_OK);
    vds_terrain t;
    const double dx = 0.02;
    assert_int_equal(vds_terrain_generate(&spec, &veh, 400.0, dx, 3, &t), 0);
    const size_t n = t.n_points, lag = (size_t)llround(3.9 / dx);
    for (size_t j = lag; j < n; ++j) {
        assert_close(t.mu_px[2 * n + j], t.mu_px[0 * n + j - lag], 0.0); /* RL follows FL */
        assert_close(t.mu_px[3 * n + j], t.mu_px[1 * n + j - lag], 0.0); /* RR follows FR */
        assert_close(t.r_factor[2 * n + j], t.r_factor[j - lag], 0.0);
    }
    /* mud patch [100, 112) m under the left wheels: FL at x in it, RL at x - 3.9 in it */
    for (size_t j = 0; j < n; ++j) {
        const double x = (double)j * dx;
        if (x >= 100.0 + 1e-9 && x < 112.0 - 1e-9) {
            assert_close(t.mu_px[j], 0.12, 0.0);
            assert_true(t.mu_px[n + j] != 0.12); /* FR is not in the patch */
        }
        if (x - 3.9 >= 100.0 + 1e-9 && x - 3.9 < 112.0 - 1e-9)
            assert_close(t.mu_px[2 * n + j], 0.12, 0.0);
        if (x >= 300.0 + 1e-9 && x < 340.0 - 1e-9)
            for (size_t i = 0; i < 2; ++i)
                assert_close(t.mu_px[i * n + j], 0.8, 0.0);
    }
    vds_terrain_free(&t);
}

static void terrain_files_shipped_and_invalid(void **state)
{
    (void)state;
    vds_terrain_spec f, p;
    char err[VDS_ERRMSG_LEN];
    assert_int_equal(vds_terrain_read_file(VDS_SOURCE_DIR "/data/nsl.json", &veh, &f, err), VDS_OK);
    vds_terrain_preset("nsl", &p);
    assert_memory_equal(&f.mu_px, &p.mu_px, sizeof f.mu_px);
    assert_memory_equal(&f.radius, &p.radius, sizeof f.radius);
    assert_int_equal(f.has_k, p.has_k);
    const char *bad_wheel = "{\"mu_px\":{\"process\":\"constant\",\"value\":0.5,\"patches\":"
                            "[{\"from_m\":1,\"to_m\":2,\"value\":0.1,\"wheels\":[\"XX\"]}]},"
                            "\"radius_factor\":{\"process\":\"constant\",\"value\":1}}";
    assert_int_equal(vds_terrain_parse(bad_wheel, "t.json", &veh, &f, err), VDS_ERR_INPUT);
    assert_non_null(strstr(err, "t.json: field 'mu_px.patches[0].wheels': value XX is not a wheel"));
    assert_non_null(strstr(err, "allowed: FL, FR, RL, RR"));
    const char *bad_std = "{\"mu_px\":{\"process\":\"gauss-markov\",\"mean\":0.5,\"std\":-1,"
                          "\"correlation_length_m\":1,\"min\":0.1,\"max\":1},"
                          "\"radius_factor\":{\"process\":\"constant\",\"value\":1}}";
    assert_int_equal(vds_terrain_parse(bad_std, "t.json", &veh, &f, err), VDS_ERR_INPUT);
    assert_non_null(strstr(err, "'mu_px.std': value -1"));
    const char *no_radius = "{\"mu_px\":{\"process\":\"constant\",\"value\":0.5}}";
    assert_int_equal(vds_terrain_parse(no_radius, "t.json", &veh, &f, err), VDS_ERR_INPUT);
    assert_non_null(strstr(err, "radius_factor"));
    const char *bad_kind = "{\"mu_px\":{\"process\":\"white\",\"value\":0.5},"
                           "\"radius_factor\":{\"process\":\"constant\",\"value\":1}}";
    assert_int_equal(vds_terrain_parse(bad_kind, "t.json", &veh, &f, err), VDS_ERR_INPUT);
    assert_non_null(strstr(err, "allowed: \"gauss-markov\", \"constant\""));
}

/* A constant course with a low-friction patch under FL: the open differentials are immobilized
 * exactly while FL is in it (the weakest wheel caps all four), the VDS and locked never. */
static void immobilization_is_detected_and_counted(void **state)
{
    (void)state;
    vds_terrain_spec spec;
    memset(&spec, 0, sizeof spec);
    snprintf(spec.name, sizeof spec.name, "test");
    spec.mu_px = vds_process_constant(0.5);
    spec.mu_px.n_patches = 1;
    spec.mu_px.patch[0].from_m = 10.0;
    spec.mu_px.patch[0].to_m = 20.0;
    spec.mu_px.patch[0].value = 0.05;
    spec.mu_px.patch[0].wheel_mask = 1u; /* FL */
    spec.radius = vds_process_constant(1.0);
    vds_sim_config c = vds_sim_config_default();
    c.distance_m = 50.0;
    c.dx_m = 0.02;
    c.keep_series = 1;
    vds_sim_result r;
    assert_int_equal(vds_simulate(&veh, &spec, &c, &r), 0);
    size_t in_patch = 0;
    for (size_t j = 0; j < r.n_points; ++j) {
        const double x = (double)j * c.dx_m;
        const int in = x >= 10.0 && x < 20.0;
        in_patch += (size_t)in;
        assert_int_equal(r.status[VDS_DRIVELINE_OPEN][j] != 0, in);
        assert_int_equal(r.status[VDS_DRIVELINE_VDS][j], 0);
        assert_int_equal(r.status[VDS_DRIVELINE_LOCKED][j], 0);
        if (in)
            assert_true(r.F[VDS_DRIVELINE_VDS][j] <= 0.05 * 16364.274); /* FL within its grip */
    }
    assert_close(r.stats[VDS_DRIVELINE_OPEN].immobilized_fraction,
                 (double)in_patch / (double)r.n_points, 1e-15);
    assert_int_equal(r.stats[VDS_DRIVELINE_OPEN].mobile, r.n_points - in_patch);
    assert_int_equal(r.paired_steps, r.n_points - in_patch);
    /* outside the patch every instant is the nominal one: the open driveline's eta there */
    assert_close(r.stats[VDS_DRIVELINE_OPEN].eta_std, 0.0, 1e-12);
    vds_sim_result_free(&r);
}

/* Open-differential instants against a hand computation; VDS at least as good as locked where
 * the locked ratios satisfy the same normalization (ratio-sum n u_fd) and constraints (no skid). */
static void open_split_and_vds_versus_locked(void **state)
{
    (void)state;
    vds_terrain_spec spec;
    vds_terrain_preset("nsl", &spec);
    vds_sim_config c = vds_sim_config_default();
    c.distance_m = 200.0;
    c.keep_series = 1;
    c.norm = VDS_NORM_RATIO_SUM; /* locked ratios meet the ratio-sum budget n u_fd exactly */
    vds_sim_result r;
    assert_int_equal(vds_simulate(&veh, &spec, &c, &r), 0);
    const size_t n = r.n_points;
    size_t compared = 0;
    for (size_t j = 0; j < n; j += 7) {
        if (r.status[VDS_DRIVELINE_OPEN][j] == 0) {
            double sum_F = 0.0, mean_omega = 0.0;
            const double T0 = r.T[VDS_DRIVELINE_OPEN][j];
            for (size_t i = 0; i < 4; ++i) {
                assert_close(r.T[VDS_DRIVELINE_OPEN][i * n + j], T0, 1e-9 * fabs(T0));
                sum_F += r.F[VDS_DRIVELINE_OPEN][i * n + j];
                mean_omega += r.omega[VDS_DRIVELINE_OPEN][i * n + j] / 4.0;
                const double mu = r.terrain.mu_px[i * n + j];
                const double M = mu * veh.model.wheel[i].traction.R_z_N;
                const double F = r.F[VDS_DRIVELINE_OPEN][i * n + j];
                assert_close(r.s[VDS_DRIVELINE_OPEN][i * n + j], -log(1.0 - F / M) / 4.79915402, 1e-12);
            }
            assert_close(sum_F, veh.model.F_sum_N, 1e-8);
            assert_close(mean_omega, veh.model.omega0_rad_s / 4.3, 1e-12);
        }
        int locked_feasible = r.status[VDS_DRIVELINE_LOCKED][j] == 0;
        for (size_t i = 0; i < 4; ++i)
            locked_feasible &= r.F[VDS_DRIVELINE_LOCKED][i * n + j] >= 0.0;
        if (locked_feasible) {
            ++compared;
            assert_true(r.eta[VDS_DRIVELINE_VDS][j] >= r.eta[VDS_DRIVELINE_LOCKED][j] - 1e-10);
        }
    }
    assert_true(compared > 100);
    /* the paired gain from the series: the mean speed of each over the steps where both move
     * (eta = V_x / V_a*, V_a* constant) */
    double eta_v = 0.0, eta_o = 0.0;
    size_t both = 0;
    for (size_t j = 0; j < n; ++j)
        if (r.status[VDS_DRIVELINE_OPEN][j] == 0 && r.status[VDS_DRIVELINE_VDS][j] == 0 &&
            r.V[VDS_DRIVELINE_OPEN][j] > 0.0 && r.V[VDS_DRIVELINE_VDS][j] > 0.0) {
            eta_v += r.V[VDS_DRIVELINE_VDS][j];
            eta_o += r.V[VDS_DRIVELINE_OPEN][j];
            ++both;
        }
    assert_int_equal(both, r.paired_steps);
    assert_close(r.gain_percent, 100.0 * (eta_v / eta_o - 1.0), 1e-9);
    assert_close(r.gain_V_percent, r.gain_percent, 1e-9); /* V_a* is constant */
    vds_sim_result_free(&r);
}

/* Under the power budget: the VDS at the locked driveline's power is never slower than locked
 * ratios, the VDS at the open differentials' power never slower than equal slip at that power
 * (both are feasible points of the VDS's problem), and the equal-slip wheels share one slip. */
static void power_budget_comparisons_are_paired_and_dominate(void **state)
{
    (void)state;
    vds_terrain_spec spec;
    vds_terrain_preset("nsl", &spec);
    vds_sim_config c = vds_sim_config_default();
    assert_int_equal(c.norm, VDS_NORM_POWER);
    c.distance_m = 120.0;
    c.keep_series = 1;
    vds_sim_result r;
    assert_int_equal(vds_simulate(&veh, &spec, &c, &r), VDS_OK);
    const size_t n = r.n_points;
    size_t compared = 0;
    for (size_t j = 0; j < n; ++j) {
        const int L = VDS_DRIVELINE_LOCKED, VL = VDS_DRIVELINE_VDS_LOCKED_POWER;
        const int E = VDS_DRIVELINE_EQUAL_SLIP, V = VDS_DRIVELINE_VDS;
        if (r.status[L][j] == 0 && r.status[VL][j] == 0) {
            ++compared;
            assert_true(r.eta[VL][j] >= r.eta[L][j] - 1e-10);
            double P_l = 0.0, P_v = 0.0; /* the same power */
            for (size_t i = 0; i < 4; ++i) {
                P_l += r.T[L][i * n + j] * r.omega[L][i * n + j];
                P_v += r.T[VL][i * n + j] * r.omega[VL][i * n + j];
            }
            assert_close(P_v, P_l, 1e-9 * P_l);
        }
        if (r.status[E][j] == 0 && r.status[V][j] == 0) {
            assert_true(r.eta[V][j] >= r.eta[E][j] - 1e-10);
            for (size_t i = 1; i < 4; ++i)
                assert_close(r.s[E][i * n + j], r.s[E][j], 1e-12);
        }
    }
    assert_true(compared > n / 2);
    /* the gains are the paired means of the series */
    assert_true(r.over_locked.steps > 0 && r.over_open.steps > 0 && r.over_equal_slip.steps > 0);
    assert_true(r.over_locked.gain_percent >= -1e-9 && r.over_equal_slip.gain_percent >= -1e-9);
    vds_sim_result_free(&r);
}

static void monte_carlo_independent_of_thread_count(void **state)
{
    (void)state;
    vds_terrain_spec spec;
    vds_terrain_preset("nsl", &spec);
    vds_sim_config c = vds_sim_config_default();
    c.distance_m = 40.0;
    c.seed = 11;
    const size_t runs = 6;
    vds_sim_result a[6], b[6];
    vds_mc_summary ma, mb;
    assert_int_equal(vds_monte_carlo(&veh, &spec, &c, runs, 1, a, &ma, NULL, NULL), 0);
    assert_int_equal(vds_monte_carlo(&veh, &spec, &c, runs, 2, b, &mb, NULL, NULL), 0);
    assert_memory_equal(&ma, &mb, sizeof ma);
    for (size_t k = 0; k < runs; ++k) {
        assert_memory_equal(a[k].stats, b[k].stats, sizeof a[k].stats);
        assert_int_equal(a[k].config.seed, 11 + k);
    }
    /* each run equals the same seed run alone */
    vds_sim_config one = c;
    one.seed = 13;
    vds_sim_result r;
    assert_int_equal(vds_simulate(&veh, &spec, &one, &r), 0);
    assert_memory_equal(r.stats, a[2].stats, sizeof r.stats);
    vds_sim_result_free(&r);
    assert_true(ma.gain_ci95_lo < ma.gain_mean && ma.gain_mean < ma.gain_ci95_hi);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(gauss_markov_statistics),
        cmocka_unit_test(same_seed_same_terrain),
        cmocka_unit_test(rear_wheels_follow_front_tracks_and_patches_stay_on_the_ground),
        cmocka_unit_test(terrain_files_shipped_and_invalid),
        cmocka_unit_test(immobilization_is_detected_and_counted),
        cmocka_unit_test(open_split_and_vds_versus_locked),
        cmocka_unit_test(power_budget_comparisons_are_paired_and_dominate),
        cmocka_unit_test(monte_carlo_independent_of_thread_count),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
