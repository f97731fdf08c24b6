/* vds drive: the checks of the time-domain vehicle against the quasi-static model and physics. */
#include "test_util.h"

#include <gsl/gsl_errno.h>
#include <stdlib.h>
#include <string.h>

#include "vds/drive.h"
#include "vds/driveline.h"
#include "vds/optimize.h"
#include "vds/terrain_file.h"
#include "vds/vehicle_file.h"

static vds_vehicle_spec ev, paper;
static vds_terrain_spec nsl;
static char err[VDS_ERRMSG_LEN];

static int setup(void **state)
{
    (void)state;
    gsl_set_error_handler_off();
    vds_vehicle_spec a;
    if (vds_vehicle_preset("paper-4x4-ev", &a) != VDS_OK ||
        vds_drive_prepare_vehicle(&a, 0, &ev, err) != VDS_OK)
        return -1;
    if (vds_vehicle_preset("paper-4x4", &a) != VDS_OK ||
        vds_drive_prepare_vehicle(&a, 0, &paper, err) != VDS_OK)
        return -1;
    return vds_terrain_preset("nsl", &nsl);
}

static size_t dl(const char *name)
{
    const int k = vds_driveline_index(name);
    if (k < 0)
        fail_msg("no driveline %s", name);
    return (size_t)k;
}

static vds_drive_metrics run(const vds_vehicle_spec *v, const vds_terrain_spec *t,
                             const vds_course *c, const vds_drive_config *cfg, const char *name)
{
    vds_drive_metrics m;
    if (vds_drive_run_one(v, t, c, cfg, dl(name), cfg->seed, &m, NULL, err) != VDS_OK)
        fail_msg("%s: %s", name, err);
    return m;
}

static void steady(const vds_vehicle_spec *v, const vds_course *c, const vds_drive_config *cfg,
                   const char *name, double *V, double *s, double *F)
{
    vds_drive_steady_state q;
    if (vds_drive_steady(v, &nsl, c, cfg, dl(name), &q, err) != VDS_OK)
        fail_msg("%s: %s", name, err);
    if (!q.converged)
        fail_msg("%s: no steady state", name);
    *V = q.V_m_s;
    memcpy(s, q.s, sizeof q.s);
    memcpy(F, q.F_x_N, sizeof q.F_x_N);
}

/* On uniform soil in fixed-omega0 the time-domain steady state is the quasi-static one: Eq. (26)
 * for locked (and lsd, whose differentials lock), the open-differential solve for open, ev-torque
 * and the traction controls (no slip above their threshold), vds_optimize (ratio-sum, motor
 * limits) for vds-oracle: speed, slips and forces to 0.1 %. */
static void steady_state_is_quasi_static(void **state)
{
    (void)state;
    const vds_vehicle_spec *vs[2] = {&ev, &paper};
    for (int iv = 0; iv < 2; ++iv) {
        const vds_vehicle_spec *v = vs[iv];
        vds_course c;
        assert_int_equal(vds_course_make("straight", 1000.0, 50.0, &c, err), VDS_OK);
        vds_drive_config cfg = vds_drive_config_default();
        double u[VDS_MAX_WHEELS];
        for (size_t i = 0; i < v->model.n; ++i)
            u[i] = v->model.u_fd;
        vds_state locked, open;
        assert_int_equal(vds_evaluate(&v->model, u, NULL, &locked), VDS_OK);
        assert_int_equal(vds_open_differential(&v->model, &open), VDS_OK);
        vds_opt_problem p;
        vds_opt_problem_default(&v->model, VDS_NORM_RATIO_SUM, &p);
        for (size_t i = 0; i < v->model.n; ++i) {
            p.T_max_N_m[i] = v->info[i].T_max_N_m;
            p.omega_max_rad_s[i] = v->info[i].omega_max_rad_s;
            p.P_max_W[i] = v->info[i].P_max_W;
        }
        vds_opt_result opt;
        assert_int_equal(vds_optimize(&v->model, &p, NULL, &opt), VDS_OK);
        const struct {
            const char *name;
            const vds_state *q;
        } cases[] = {{"locked", &locked}, {"lsd", &locked},   {"open", &open},
                     {"tcs", &open},      {"ev-torque", &open}, {"ev-slip", &open},
                     {"vds-oracle", &opt.state}};
        for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
            double V, s[VDS_MAX_WHEELS], F[VDS_MAX_WHEELS];
            steady(v, &c, &cfg, cases[k].name, &V, s, F);
            const vds_state *q = cases[k].q;
            if (!(fabs(V / q->V_x_m_s - 1.0) < 1e-3))
                fail_msg("%s on %s: V %.6f against %.6f", cases[k].name, v->name, V, q->V_x_m_s);
            for (size_t i = 0; i < v->model.n; ++i) {
                assert_close(s[i], q->s[i], 1e-3 * fabs(q->s[i]) + 1e-5);
                assert_close(F[i], q->F_x_N[i], 1e-3 * fabs(q->F_x_N[i]) + 1.0);
            }
        }
        vds_course_free(&c);
    }
}

/* The energy balance closes for every driveline on nsl, on a circle and on the patch: the issue
 * asks for 0.5 %; the step's bookkeeping (mid-step speeds, the forces it applied) closes it to
 * about 1e-6, so 1e-4 is asserted: a missing term (brakes, differential friction) shows. */
static void energy_balance(void **state)
{
    (void)state;
    vds_terrain_spec mud;
    assert_int_equal(vds_terrain_read_file(VDS_SOURCE_DIR "/data/mud-patch.json", &ev, &mud, err),
                     VDS_OK);
    const char *courses[3] = {"straight", "circle:8", "straight"};
    const vds_terrain_spec *ters[3] = {&nsl, &nsl, &mud};
    const double dist[3] = {150.0, 100.0, 130.0};
    size_t n;
    const vds_driveline *const *all = vds_drivelines(&n);
    for (int j = 0; j < 3; ++j) {
        vds_course c;
        assert_int_equal(vds_course_make(courses[j], dist[j], 50.0, &c, err), VDS_OK);
        vds_drive_config cfg = vds_drive_config_default();
        cfg.distance_m = dist[j];
        for (size_t k = 0; k < n; ++k) {
            const vds_drive_metrics m = run(&ev, ters[j], &c, &cfg, all[k]->name);
            if (!(fabs(m.energy_balance_error) < 1e-4))
                fail_msg("%s on %s: energy balance error %g", all[k]->name, courses[j],
                         m.energy_balance_error);
            assert_true(m.slip_power_loss_mean_W > 0.0);
            assert_true(m.motor_energy_J > 0.0);
        }
        vds_course_free(&c);
    }
}

/* On a circle a locked driveline makes the outer front wheel brake: power circulates. Open
 * differentials give every wheel the same positive torque: none. The oracle VDS loses less to
 * slip than locked. */
static void circle(void **state)
{
    (void)state;
    vds_course c;
    assert_int_equal(vds_course_make("circle:8", 150.0, 50.0, &c, err), VDS_OK);
    vds_drive_config cfg = vds_drive_config_default();
    cfg.distance_m = 150.0;
    const vds_drive_metrics locked = run(&ev, &nsl, &c, &cfg, "locked");
    const vds_drive_metrics open = run(&ev, &nsl, &c, &cfg, "open");
    const vds_drive_metrics vds = run(&ev, &nsl, &c, &cfg, "vds-oracle");
    if (!(locked.circulating_power_mean_W > 100.0))
        fail_msg("locked: circulating power %g W", locked.circulating_power_mean_W);
    assert_close(open.circulating_power_mean_W, 0.0, 1e-9);
    if (!(vds.slip_power_loss_mean_W < locked.slip_power_loss_mean_W))
        fail_msg("slip loss: vds-oracle %g W, locked %g W", vds.slip_power_loss_mean_W,
                 locked.slip_power_loss_mean_W);
    assert_true(locked.completed && open.completed && vds.completed);
    assert_true(locked.path_rms_m < 0.3 && vds.path_rms_m < 0.3);
    vds_course_free(&c);
}

/* The mud patch (mu 0.12 under the left wheels for 12 m): an open driveline is limited by its
 * weakest wheel, 4 mu R_z (1 - e^-k) of the front-left wheel, below F_sum: it stops and stays.
 * Locked and both VDS (oracle and estimated) carry the load on the other wheels and never
 * stop. */
static void mud_patch(void **state)
{
    (void)state;
    vds_terrain_spec mud;
    assert_int_equal(vds_terrain_read_file(VDS_SOURCE_DIR "/data/mud-patch.json", &ev, &mud, err),
                     VDS_OK);
    const vds_wheel *fl = &ev.model.wheel[0];
    const double weakest = 4.0 * 0.12 * fl->traction.R_z_N * (1.0 - exp(-fl->traction.k));
    assert_true(weakest < ev.model.F_sum_N); /* the physics says: open cannot cross */
    vds_course c;
    assert_int_equal(vds_course_make("straight", 200.0, 50.0, &c, err), VDS_OK);
    vds_drive_config cfg = vds_drive_config_default();
    cfg.distance_m = 200.0;
    const vds_drive_metrics open = run(&ev, &mud, &c, &cfg, "open");
    assert_true(open.stuck_events >= 1 && open.ended_stuck && !open.completed);
    assert_true(open.distance_m > 95.0 && open.distance_m < 112.0); /* stopped in the patch */
    const char *through[] = {"locked", "lsd", "vds-oracle", "vds"};
    for (size_t k = 0; k < 4; ++k) {
        const vds_drive_metrics m = run(&ev, &mud, &c, &cfg, through[k]);
        if (!(m.completed && m.stuck_events == 0))
            fail_msg("%s: completed %d, stuck events %zu", through[k], m.completed, m.stuck_events);
    }
    vds_course_free(&c);
}

/* Halving dt changes the means by less than 0.2 %; dt = 10 ms (twice the wheel-slip time
 * constant) stays stable and close: the implicit wheel update. */
static void dt_convergence(void **state)
{
    (void)state;
    vds_course c;
    assert_int_equal(vds_course_make("circle:12", 150.0, 50.0, &c, err), VDS_OK);
    size_t n;
    const vds_driveline *const *all = vds_drivelines(&n);
    for (size_t k = 0; k < n; ++k) {
        vds_drive_config a = vds_drive_config_default(), b = a, coarse = a;
        a.distance_m = b.distance_m = coarse.distance_m = 150.0;
        b.dt_s = 0.0005;
        coarse.dt_s = 0.01;
        const vds_drive_metrics ma = run(&ev, &nsl, &c, &a, all[k]->name);
        const vds_drive_metrics mb = run(&ev, &nsl, &c, &b, all[k]->name);
        const vds_drive_metrics mc = run(&ev, &nsl, &c, &coarse, all[k]->name);
        const double dV = fabs(mb.V_mean_m_s / ma.V_mean_m_s - 1.0);
        const double dE = fabs(mb.energy_Wh_per_km / ma.energy_Wh_per_km - 1.0);
        const double dS = fabs(mb.slip_power_loss_mean_W / ma.slip_power_loss_mean_W - 1.0);
        /* the estimated VDS's noisy sensors and encoder quantization are drawn at its sample
         * times, which move with dt: its slip loss (a sum of small differences) moves by up to
         * 2.5 % (measured), its speed and energy as the others' */
        const double tol_S = strcmp(all[k]->name, "vds") == 0 ? 4e-2 : 2e-3;
        const double tol_E = strcmp(all[k]->name, "vds") == 0 ? 5e-3 : 2e-3;
        if (!(dV < 2e-3 && dE < tol_E && dS < tol_S))
            fail_msg("%s: halving dt changes V by %.2e, energy by %.2e, slip loss by %.2e",
                     all[k]->name, dV, dE, dS);
        /* at dt = 10 ms the estimated VDS samples its sensors at 100 Hz instead of 1 kHz (the
         * plant's step bounds the rate): another, worse estimator (2-5 % slower on this circle,
         * measured, and sensitive to rounding: docs/estimation.md), so only the plant's part is
         * checked for it: it completes, stuck-free, and
         * its energy balance closes */
        if (strcmp(all[k]->name, "vds") == 0) {
            if (!(mc.completed && mc.stuck_events == 0 && fabs(mc.energy_balance_error) < 5e-3))
                fail_msg("vds at dt = 10 ms: completed %d, stuck %zu, balance %g", mc.completed,
                         mc.stuck_events, mc.energy_balance_error);
            continue;
        }
        if (!(mc.completed && fabs(mc.V_mean_m_s / ma.V_mean_m_s - 1.0) < 0.01))
            fail_msg("%s at dt = 10 ms: V %g against %g", all[k]->name, mc.V_mean_m_s, ma.V_mean_m_s);
    }
    vds_course_free(&c);
}

/* The same seed gives the same bytes; another seed another terrain. */
static void determinism(void **state)
{
    (void)state;
    vds_course c;
    assert_int_equal(vds_course_make("straight", 80.0, 50.0, &c, err), VDS_OK);
    vds_drive_config cfg = vds_drive_config_default();
    cfg.distance_m = 80.0;
    const vds_drive_metrics a = run(&ev, &nsl, &c, &cfg, "vds-oracle");
    const vds_drive_metrics b = run(&ev, &nsl, &c, &cfg, "vds-oracle");
    assert_memory_equal(&a, &b, sizeof a);
    cfg.seed = 2;
    const vds_drive_metrics d = run(&ev, &nsl, &c, &cfg, "vds-oracle");
    assert_true(d.V_mean_m_s != a.V_mean_m_s);
    vds_course_free(&c);
}

/* Paired: every driveline meets the same ground (the same soil at the same place). */
static void paired_terrain(void **state)
{
    (void)state;
    vds_course c;
    assert_int_equal(vds_course_make("straight", 30.0, 50.0, &c, err), VDS_OK);
    vds_drive_config cfg = vds_drive_config_default();
    cfg.distance_m = 30.0;
    cfg.series_every_s = 0.001;
    vds_drive_metrics m;
    vds_drive_series sa, sb;
    assert_int_equal(vds_drive_run_one(&ev, &nsl, &c, &cfg, dl("open"), 1, &m, &sa, err), VDS_OK);
    assert_int_equal(vds_drive_run_one(&ev, &nsl, &c, &cfg, dl("vds-oracle"), 1, &m, &sb, err),
                     VDS_OK);
    /* mu under FR (column FR_mu_px) against the FR wheel's ground position (X + x_front) */
    size_t col_mu = 0, col_X = 0;
    char name[64];
    for (size_t j = 0; j < sa.n_cols; ++j) {
        vds_drive_series_column_name(&ev, j, name, sizeof name);
        if (strcmp(name, "FR_mu_px") == 0)
            col_mu = j;
        if (strcmp(name, "X_m") == 0)
            col_X = j;
    }
    assert_true(col_mu > 0 && col_X > 0);
    size_t jb = 0, compared = 0;
    for (size_t ja = 0; ja < sa.n_rows; ja += 97) {
        const double X = sa.data[ja * sa.n_cols + col_X];
        while (jb + 1 < sb.n_rows && sb.data[(jb + 1) * sb.n_cols + col_X] <= X)
            ++jb;
        const double X0 = sb.data[jb * sb.n_cols + col_X], X1 = sb.data[(jb + 1) * sb.n_cols + col_X];
        const double f = (X - X0) / (X1 - X0);
        const double mu_b = sb.data[jb * sb.n_cols + col_mu] +
                            f * (sb.data[(jb + 1) * sb.n_cols + col_mu] - sb.data[jb * sb.n_cols + col_mu]);
        assert_close(sa.data[ja * sa.n_cols + col_mu], mu_b, 0.02); /* grid 2 cm, mu per m ~0.1 */
        ++compared;
    }
    assert_true(compared > 50);
    vds_drive_series_free(&sa);
    vds_drive_series_free(&sb);
    vds_course_free(&c);
}

/* Monte Carlo: the summary and every run do not depend on the thread count. */
static void thread_independence(void **state)
{
    (void)state;
    vds_course c;
    assert_int_equal(vds_course_make("straight", 40.0, 50.0, &c, err), VDS_OK);
    vds_drive_config cfg = vds_drive_config_default();
    cfg.distance_m = 40.0;
    cfg.drivelines = (1u << dl("locked")) | (1u << dl("open")) | (1u << dl("vds-oracle"));
    size_t n;
    vds_drivelines(&n);
    const size_t runs = 4;
    vds_drive_metrics *a = calloc(runs * n, sizeof *a), *b = calloc(runs * n, sizeof *b);
    vds_drive_mc_summary sa, sb;
    assert_int_equal(vds_drive_monte_carlo(&ev, &nsl, &c, &cfg, runs, 1, a, &sa, NULL, NULL, err),
                     VDS_OK);
    assert_int_equal(vds_drive_monte_carlo(&ev, &nsl, &c, &cfg, runs, 2, b, &sb, NULL, NULL, err),
                     VDS_OK);
    assert_memory_equal(&sa, &sb, sizeof sa);
    assert_memory_equal(a, b, runs * n * sizeof *a);
    assert_int_equal(sa.reference, (int)dl("locked"));
    const vds_drive_mc_stats *s = &sa.dl[dl("vds-oracle")];
    assert_int_equal((int)s->V_mean_m_s.n, (int)runs);
    assert_true(s->V_mean_m_s.ci95_lo < s->V_mean_m_s.mean && s->V_mean_m_s.mean < s->V_mean_m_s.ci95_hi);
    /* the paired gain is the mean of the per-run gains */
    double g = 0.0;
    for (size_t r = 0; r < runs; ++r)
        g += 100.0 * (a[r * n + dl("vds-oracle")].V_mean_m_s / a[r * n + dl("locked")].V_mean_m_s - 1.0) / (double)runs;
    assert_close(s->V_gain_percent.mean, g, 1e-9);
    free(a);
    free(b);
    vds_course_free(&c);
}

/* The missions hold what they say: speed mode the speed, power mode the motors' power. */
static void modes_hold_their_quantity(void **state)
{
    (void)state;
    vds_course c;
    assert_int_equal(vds_course_make("straight", 200.0, 50.0, &c, err), VDS_OK);
    size_t n;
    const vds_driveline *const *all = vds_drivelines(&n);
    vds_drive_config sp = vds_drive_config_default(), pw = sp;
    sp.distance_m = pw.distance_m = 200.0;
    sp.mode = VDS_DRIVE_SPEED;
    sp.speed_m_s = 3.5;
    pw.mode = VDS_DRIVE_POWER;
    pw.power_W = 50000.0;
    for (size_t k = 0; k < n; ++k) {
        const vds_drive_metrics a = run(&ev, &nsl, &c, &sp, all[k]->name);
        const vds_drive_metrics b = run(&ev, &nsl, &c, &pw, all[k]->name);
        if (!(fabs(a.V_mean_m_s / 3.5 - 1.0) < 0.01))
            fail_msg("%s, speed mode: V_mean %g", all[k]->name, a.V_mean_m_s);
        if (!(fabs(b.motor_power_mean_W / 50000.0 - 1.0) < 0.01))
            fail_msg("%s, power mode: motor power %g", all[k]->name, b.motor_power_mean_W);
    }
    vds_course_free(&c);
}

/* A vehicle without dynamics is refused with the missing fields named; the reference values
 * are an explicit option; then a 6x6 drives (three axles, five differentials). */
static void vehicle_requirements(void **state)
{
    (void)state;
    vds_vehicle_spec in, out;
    assert_int_equal(vds_vehicle_read_file(VDS_SOURCE_DIR "/data/example-6x6.json", &in, err), VDS_OK);
    assert_int_equal(vds_drive_prepare_vehicle(&in, 0, &out, err), VDS_ERR_CONFIG);
    const char *fields[] = {"h_cg_m", "yaw_inertia_kg_m2", "wheel_inertia_kg_m2", "sigma_x_m",
                            "sigma_y_m", "motor_time_constant_s", "--reference-dynamics"};
    for (size_t k = 0; k < sizeof fields / sizeof fields[0]; ++k)
        if (!strstr(err, fields[k]))
            fail_msg("message '%s' lacks %s", err, fields[k]);
    assert_int_equal(vds_drive_prepare_vehicle(&in, 1, &out, err), VDS_OK);
    assert_close(out.dynamics.yaw_inertia_kg_m2, 14500.0 * (4.2 * 4.2 + 2.1 * 2.1) / 12.0, 1e-9);
    assert_close(out.dynamics.torque_bias_ratio, 2.5, 0.0);
    vds_course c;
    assert_int_equal(vds_course_make("circle:15", 60.0, 50.0, &c, err), VDS_OK);
    vds_drive_config cfg = vds_drive_config_default();
    cfg.distance_m = 60.0;
    const char *names[] = {"open", "lsd", "vds-oracle"};
    for (size_t k = 0; k < 3; ++k) {
        const vds_drive_metrics m = run(&out, &nsl, &c, &cfg, names[k]);
        assert_true(m.completed);
        assert_true(fabs(m.energy_balance_error) < 5e-3);
    }
    vds_course_free(&c);
    in.geometry.tread_m = 0.0;
    assert_int_equal(vds_drive_prepare_vehicle(&in, 1, &out, err), VDS_ERR_CONFIG);
    assert_non_null(strstr(err, "geometry.tread_m"));
    vds_drive_config bad = vds_drive_config_default();
    bad.mode = VDS_DRIVE_SPEED; /* no speed given */
    assert_int_equal(vds_drive_check_config(&bad, err), VDS_ERR_CONFIG);
    assert_non_null(strstr(err, "speed"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(steady_state_is_quasi_static),
        cmocka_unit_test(energy_balance),
        cmocka_unit_test(circle),
        cmocka_unit_test(mud_patch),
        cmocka_unit_test(dt_convergence),
        cmocka_unit_test(determinism),
        cmocka_unit_test(paired_terrain),
        cmocka_unit_test(thread_independence),
        cmocka_unit_test(modes_hold_their_quantity),
        cmocka_unit_test(vehicle_requirements),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
