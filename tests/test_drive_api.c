/* vds drive's library boundary: diverged runs are reported as such, every public function of
 * include/vds/drive*.h checks its pointers and inputs, the time series is capped and the rates a
 * run uses are the ones it reports. */
#include "test_drive_util.h"
#include "test_util.h"

#include <gsl/gsl_errno.h>
#include <stdlib.h>
#include <string.h>

#include "vds/drive.h"
#include "vds/drive_driver.h"
#include "vds/drive_track.h"
#include "vds/drive_tyre.h"
#include "vds/terrain_file.h"
#include "vds/vehicle_file.h"

static vds_vehicle_spec ev;
static vds_terrain_spec nsl;
static char err[VDS_ERRMSG_LEN];
static char *ev_text; /* data/paper-4x4-ev.json */

static char *read_text(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    char *buf = calloc(1, 1 << 16);
    const size_t n = buf ? fread(buf, 1, (1 << 16) - 1, f) : 0;
    fclose(f);
    if (buf)
        buf[n] = '\0';
    return buf;
}

static int setup(void **state)
{
    (void)state;
    gsl_set_error_handler_off();
    ev_text = read_text(VDS_SOURCE_DIR "/data/paper-4x4-ev.json");
    vds_vehicle_spec a;
    if (!ev_text || vds_vehicle_parse(ev_text, "ev", &a, err) != VDS_OK ||
        vds_drive_prepare_vehicle(&a, 0, &ev, err) != VDS_OK)
        return -1;
    return vds_terrain_preset("nsl", &nsl);
}

static int teardown(void **state)
{
    (void)state;
    free(ev_text);
    return 0;
}

/* data/paper-4x4-ev.json with the text `from` replaced by `to` (it must occur), prepared. */
static vds_vehicle_spec edited(const char *from, const char *to)
{
    const char *at = strstr(ev_text, from);
    if (!at)
        fail_msg("'%s' is not in the vehicle file", from);
    const size_t n = strlen(ev_text) + strlen(to) + 1;
    char *t = malloc(n);
    assert_non_null(t);
    snprintf(t, n, "%.*s%s%s", (int)(at - ev_text), ev_text, to, at + strlen(from));
    vds_vehicle_spec raw, out;
    if (vds_vehicle_parse(t, "edited", &raw, err) != VDS_OK ||
        vds_drive_prepare_vehicle(&raw, 0, &out, err) != VDS_OK)
        fail_msg("%s -> %s: %s", from, to, err);
    free(t);
    return out;
}

/* A run that says ok keeps the promise: every metric finite, the balance within its bound. */
static void assert_sound(const vds_drive_metrics *m, const char *what)
{
    const double v[] = {m->distance_m, m->time_s, m->V_mean_m_s, m->eta_mean, m->energy_Wh_per_km,
                        m->motor_power_mean_W, m->slip_power_loss_mean_W,
                        m->lateral_power_loss_mean_W, m->circulating_power_mean_W,
                        m->kinetic_energy_change_J, m->energy_balance_error, m->path_max_m};
    for (size_t k = 0; k < sizeof v / sizeof v[0]; ++k)
        if (!isfinite(v[k]))
            fail_msg("%s: metric %zu is %g with status ok", what, k, v[k]);
    if (!(fabs(m->energy_balance_error) <= VDS_DRIVE_BALANCE_MAX) || !(m->motor_power_mean_W > 0.0))
        fail_msg("%s: ok with balance %g, motor power %g W", what, m->energy_balance_error,
                 m->motor_power_mean_W);
}

/* Every value the reader accepts, each run of the hostile pass: `V drive --vehicle F
 * --distance 10 --course circle:20 --seed 3 --no-steady`. Before, every driveline said ok with
 * speeds of 9 km/s, negative energies or a balance of -2.2e14. Now the open driveline (the first
 * the command runs) fails in each, every driveline fails where the hostile pass saw every one
 * diverge (all = 1), the message says what diverged, when and the value that looks wrong, and a
 * driveline that stays inside the model (lsd with a 0.1 m wheelbase, its differentials keep the
 * pitch below the 0.34 m/s^2 that lifts a wheel) is ok only with sound metrics. */
static void diverged_runs_are_not_ok(void **state)
{
    (void)state;
    const struct {
        const char *from, *to;
        vds_status status;
        const char *names; /* the value the message must name */
        int all;
    } c[] = {
        {"\"yaw_inertia_kg_m2\": 14000", "\"yaw_inertia_kg_m2\": 0.001", VDS_ERR_NO_CONVERGENCE,
         "yaw_inertia_kg_m2", 1},
        {"\"yaw_inertia_kg_m2\": 14000", "\"yaw_inertia_kg_m2\": 1", VDS_ERR_NO_CONVERGENCE,
         "yaw_inertia_kg_m2", 1},
        {"\"h_cg_m\": 1.1", "\"h_cg_m\": 20", VDS_ERR_NO_CONVERGENCE, "h_cg_m", 1},
        {"\"mass_kg\": 8663", "\"mass_kg\": 1e7", VDS_ERR_NO_CONVERGENCE, "mass_kg", 1},
        {"\"wheelbase_m\": 3.9", "\"wheelbase_m\": 0.1", VDS_ERR_NO_CONVERGENCE, "wheelbase_m", 0},
        {"\"V_a_star_m_s\": 4.4705", "\"V_a_star_m_s\": 1000", VDS_MOTOR_LIMITED, "omega_max", 1},
    };
    vds_course circle;
    assert_int_equal(vds_course_make("circle:20", 10.0, 140.0, &circle, err), VDS_OK);
    vds_drive_config cfg = vds_drive_config_default();
    cfg.distance_m = 10.0;
    cfg.seed = 3;
    cfg.steady = 0;
    size_t n_dl;
    const vds_driveline *const *all = vds_drivelines(&n_dl);
    for (size_t j = 0; j < sizeof c / sizeof c[0]; ++j) {
        const vds_vehicle_spec v = edited(c[j].from, c[j].to);
        for (size_t k = 0; k < n_dl; ++k) {
            vds_drive_metrics m;
            const vds_status st = vds_drive_run_one(&v, &nsl, &circle, &cfg, k, 3, &m, NULL, err);
            char what[96];
            snprintf(what, sizeof what, "%s, %s", c[j].to, all[k]->name);
            if (st == VDS_OK && k > 0 && !c[j].all) {
                assert_sound(&m, what);
                continue;
            }
            if (st != c[j].status || m.status != st || !strstr(err, c[j].names))
                fail_msg("%s, %s: status %s (want %s): %s", c[j].to, all[k]->name,
                         vds_status_name(st), vds_status_name(c[j].status), err);
            if (st == VDS_ERR_NO_CONVERGENCE &&
                (!strstr(err, all[k]->name) || !strstr(err, " at t = ") || !strstr(err, "(step ") ||
                 (!strstr(err, "diverged") && !strstr(err, "left the model"))))
                fail_msg("%s, %s: the message does not say what and when: %s", c[j].to,
                         all[k]->name, err);
        }
    }
    /* r0 = 0.01 on every wheel (V_a* kept): the start turns the wheels at 447 rad/s, beyond the
     * motors' 60 rad/s: motor-limited, not a coast-down reported as ok */
    char *t = malloc(strlen(ev_text) + 1);
    assert_non_null(t);
    size_t n = 0;
    for (const char *p = ev_text; *p;) { /* every "r0_m": value becomes 0.01 */
        if (strncmp(p, "\"r0_m\": ", 8) == 0) {
            memcpy(t + n, "\"r0_m\": 0.01", 12);
            n += 12;
            p += 8;
            while (*p && *p != ',' && *p != '\n')
                ++p;
        } else {
            t[n++] = *p++;
        }
    }
    t[n] = '\0';
    vds_vehicle_spec raw, v;
    assert_int_equal(vds_vehicle_parse(t, "small", &raw, err), VDS_OK);
    free(t);
    assert_int_equal(vds_drive_prepare_vehicle(&raw, 0, &v, err), VDS_OK);
    vds_drive_metrics m;
    assert_int_equal(vds_drive_run_one(&v, &nsl, &circle, &cfg, 0, 3, &m, NULL, err),
                     VDS_MOTOR_LIMITED);
    assert_non_null(strstr(err, "r0_m"));
    /* the steady state is watched too */
    const vds_vehicle_spec light = edited("\"yaw_inertia_kg_m2\": 14000", "\"yaw_inertia_kg_m2\": 0.001");
    vds_drive_steady_state q;
    assert_int_equal(vds_drive_steady(&light, &nsl, &circle, &cfg, 1, &q, err),
                     VDS_ERR_NO_CONVERGENCE);
    assert_false(q.converged);
    assert_non_null(strstr(err, "steady state of locked"));
    vds_course_free(&circle);
}

/* A speed the motors cannot reach (30 m/s: 65 rad/s at the wheels, the limit 60) and a power
 * they cannot give are motor-limited at the start. */
static void a_start_beyond_the_motors_is_motor_limited(void **state)
{
    (void)state;
    vds_course c;
    assert_int_equal(vds_course_make("straight", 20.0, 100.0, &c, err), VDS_OK);
    vds_drive_config cfg = vds_drive_config_default();
    cfg.distance_m = 20.0;
    cfg.steady = 0;
    cfg.mode = VDS_DRIVE_SPEED;
    cfg.speed_m_s = 30.0;
    vds_drive_metrics m;
    assert_int_equal(vds_drive_run_one(&ev, &nsl, &c, &cfg, 1, 1, &m, NULL, err), VDS_MOTOR_LIMITED);
    assert_non_null(strstr(err, "omega_max = 60"));
    cfg.speed_m_s = 8.0; /* 17 rad/s: runs */
    assert_int_equal(vds_drive_run_one(&ev, &nsl, &c, &cfg, 1, 1, &m, NULL, err), VDS_OK);
    cfg.mode = VDS_DRIVE_POWER;
    cfg.power_W = 1e7;
    assert_int_equal(vds_drive_run_one(&ev, &nsl, &c, &cfg, 1, 1, &m, NULL, err), VDS_MOTOR_LIMITED);
    vds_course_free(&c);
}

/* Normal runs pass the watch: every driveline on the tightest case measured (circle:8, dt 10 ms,
 * a few steps, where the tyres' deflections are a large part of the energy) and a longer run
 * whose balance closes to 1e-4, far inside the 1 % bound. */
static void normal_runs_pass_the_watch(void **state)
{
    (void)state;
    size_t n_dl;
    vds_drivelines(&n_dl);
    const double dist[2] = {0.05, 40.0};
    for (int d = 0; d < 2; ++d) {
        vds_course c;
        assert_int_equal(vds_course_make("circle:8", dist[d], 140.0, &c, err), VDS_OK);
        vds_drive_config cfg = vds_drive_config_default();
        cfg.distance_m = dist[d];
        cfg.dt_s = 0.01;
        cfg.steady = 0;
        for (size_t k = 0; k < n_dl; ++k) {
            vds_drive_metrics m;
            if (vds_drive_run_one(&ev, &nsl, &c, &cfg, k, 1, &m, NULL, err) != VDS_OK)
                fail_msg("%g m, driveline %zu: %s", dist[d], k, err);
            assert_true(m.completed);
            assert_true(fabs(m.energy_balance_error) < (d ? 1e-4 : VDS_DRIVE_BALANCE_MAX));
        }
        vds_course_free(&c);
    }
}

/* Monte Carlo: a diverged task fails the whole with its own status and the first failing seed's
 * message, the same at 1 and 3 threads; threads are checked. */
static void monte_carlo_reports_the_first_failure(void **state)
{
    (void)state;
    const vds_vehicle_spec v = edited("\"h_cg_m\": 1.1", "\"h_cg_m\": 20");
    vds_course c;
    assert_int_equal(vds_course_make("circle:20", 5.0, 140.0, &c, err), VDS_OK);
    vds_drive_config cfg = vds_drive_config_default();
    cfg.distance_m = 5.0;
    cfg.steady = 0;
    cfg.drivelines = 3u; /* open, locked */
    vds_drive_mc_summary mc;
    char e1[VDS_ERRMSG_LEN], e3[VDS_ERRMSG_LEN];
    assert_int_equal(vds_drive_monte_carlo(&v, &nsl, &c, &cfg, 3, 1, NULL, &mc, NULL, NULL, e1),
                     VDS_ERR_NO_CONVERGENCE);
    assert_int_equal(vds_drive_monte_carlo(&v, &nsl, &c, &cfg, 3, 3, NULL, &mc, NULL, NULL, e3),
                     VDS_ERR_NO_CONVERGENCE);
    assert_string_equal(e1, e3);
    assert_true(strncmp(e1, "seed 1: driveline open:", 23) == 0);
    assert_int_equal(vds_drive_monte_carlo(&ev, &nsl, &c, &cfg, 2, 100000, NULL, &mc, NULL, NULL, err),
                     VDS_ERR_CONFIG);
    assert_non_null(strstr(err, "threads 100000"));
    assert_int_equal(vds_drive_monte_carlo(&ev, &nsl, &c, &cfg, 2, -5, NULL, &mc, NULL, NULL, err),
                     VDS_ERR_CONFIG);
    assert_int_equal(vds_drive_monte_carlo(&ev, &nsl, &c, &cfg, 2, VDS_DRIVE_MAX_THREADS, NULL, &mc,
                                           NULL, NULL, err), VDS_OK); /* as many as there are tasks */
    assert_int_equal(mc.dl[0].V_mean_m_s.n, 2);
    vds_course_free(&c);
}

/* Every pointer of every public function: NULL is VDS_ERR_INVALID (or NaN, or nothing), never a
 * crash; err may be NULL. */
static void null_pointers(void **state)
{
    (void)state;
    vds_course c;
    assert_int_equal(vds_course_make("straight", 10.0, 100.0, &c, err), VDS_OK);
    vds_drive_config cfg = vds_drive_config_default();
    cfg.distance_m = 10.0;
    cfg.steady = 0;
    cfg.drivelines = 1u;
    vds_drive_result *res = malloc(sizeof *res);
    assert_non_null(res);
    vds_drive_metrics m;
    vds_drive_steady_state q;
    vds_drive_mc_summary mc;
    const vds_drive_config *const nc = NULL;
    assert_int_equal(vds_drive_run(NULL, &nsl, &c, &cfg, res, err), VDS_ERR_INVALID);
    assert_non_null(strstr(err, "vehicle"));
    assert_int_equal(vds_drive_run(&ev, NULL, &c, &cfg, res, err), VDS_ERR_INVALID);
    assert_int_equal(vds_drive_run(&ev, &nsl, NULL, &cfg, res, err), VDS_ERR_INVALID);
    assert_int_equal(vds_drive_run(&ev, &nsl, &c, nc, res, err), VDS_ERR_INVALID);
    assert_int_equal(vds_drive_run(&ev, &nsl, &c, &cfg, NULL, err), VDS_ERR_INVALID);
    assert_int_equal(vds_drive_run(&ev, &nsl, &c, &cfg, res, NULL), VDS_OK);
    vds_drive_result_free(res);
    assert_int_equal(vds_drive_run(NULL, &nsl, &c, &cfg, res, NULL), VDS_ERR_INVALID);
    assert_int_equal(vds_drive_run_one(&ev, &nsl, &c, &cfg, 0, 1, NULL, NULL, err), VDS_ERR_INVALID);
    assert_int_equal(vds_drive_run_one(NULL, &nsl, &c, &cfg, 0, 1, &m, NULL, err), VDS_ERR_INVALID);
    assert_int_equal(m.status, VDS_ERR_INVALID);
    assert_int_equal(vds_drive_run_one(&ev, &nsl, &c, &cfg, 99, 1, &m, NULL, err), VDS_ERR_INVALID);
    assert_int_equal(vds_drive_steady(&ev, &nsl, &c, &cfg, 0, NULL, err), VDS_ERR_INVALID);
    assert_int_equal(vds_drive_steady(&ev, NULL, &c, &cfg, 0, &q, err), VDS_ERR_INVALID);
    assert_int_equal(vds_drive_steady_metrics(&ev, &nsl, &c, &cfg, 0, NULL, err), VDS_ERR_INVALID);
    assert_int_equal(vds_drive_monte_carlo(&ev, &nsl, &c, &cfg, 2, 1, NULL, NULL, NULL, NULL, err),
                     VDS_ERR_INVALID);
    assert_int_equal(vds_drive_monte_carlo(&ev, &nsl, NULL, &cfg, 2, 1, NULL, &mc, NULL, NULL, err),
                     VDS_ERR_INVALID);
    assert_int_equal(vds_drive_check_config(NULL, err), VDS_ERR_INVALID);
    assert_int_equal(vds_drive_check_config(NULL, NULL), VDS_ERR_INVALID);
    assert_int_equal(vds_drive_check_sensors(NULL, &cfg, err), VDS_ERR_INVALID);
    assert_int_equal(vds_drive_check_sensors(&ev, NULL, err), VDS_ERR_INVALID);
    vds_vehicle_spec out;
    assert_int_equal(vds_drive_prepare_vehicle(NULL, 0, &out, err), VDS_ERR_INVALID);
    assert_int_equal(vds_drive_prepare_vehicle(&ev, 0, NULL, err), VDS_ERR_INVALID);
    assert_int_equal(vds_drive_prepare_vehicle(&ev, 0, &out, NULL), VDS_OK);
    char buf[64] = "x";
    vds_drive_mode_describe(NULL, &ev, buf, sizeof buf);
    assert_string_equal(buf, "");
    vds_drive_mode_describe(&cfg, NULL, buf, sizeof buf);
    vds_drive_mode_describe(&cfg, &ev, NULL, 10);
    vds_drive_series_column_name(&ev, 20, NULL, 10);
    vds_drive_series_column_name(NULL, 20, buf, sizeof buf);
    assert_string_equal(buf, "");
    vds_drive_series_column_name(NULL, 0, buf, sizeof buf);
    assert_string_equal(buf, "t_s");
    vds_drive_series_column_name(&ev, 14, buf, sizeof buf);
    assert_string_equal(buf, "FL_omega_rad_s");
    vds_drive_result_free(NULL);
    vds_drive_series_free(NULL);
    vds_course_free(NULL);
    /* courses */
    vds_course d;
    assert_int_equal(vds_course_make(NULL, 10.0, 100.0, &d, err), VDS_ERR_INVALID);
    assert_int_equal(vds_course_make("straight", 10.0, 100.0, NULL, err), VDS_ERR_INVALID);
    assert_int_equal(vds_course_parse(NULL, "src", 10.0, 100.0, &d, err), VDS_ERR_INVALID);
    assert_int_equal(vds_course_parse("{}", NULL, 10.0, 100.0, &d, err), VDS_ERR_INVALID);
    assert_int_equal(vds_course_parse("{}", "src", 10.0, 100.0, NULL, NULL), VDS_ERR_INVALID);
    double x = 0.0, y = 0.0, off = 0.0;
    vds_course_at(NULL, 1.0, &x, &y, NULL, NULL);
    assert_true(isnan(x) && isnan(y));
    size_t hint = SIZE_MAX;
    assert_true(isnan(vds_course_project(&c, 1.0, 0.0, NULL, &off)) && isnan(off));
    assert_true(isnan(vds_course_project(NULL, 1.0, 0.0, &hint, &off)));
    assert_true(isnan(vds_course_project(&c, 1.0, 0.0, &hint, NULL)));
    assert_close(vds_course_project(&c, 1.0, 0.5, &hint, &off), 1.0, 1e-12);
    assert_close(off, 0.5, 1e-12);
    /* the parts: registry, plant, tyre, motor, differentials, driver, steering, track */
    assert_int_equal(vds_driveline_index(NULL), -1);
    assert_null(vds_driveline_find(NULL));
    assert_non_null(vds_drivelines(NULL));
    assert_int_equal(vds_plant_init(NULL, &ev), VDS_ERR_INVALID);
    vds_plant p;
    assert_int_equal(vds_plant_init(&p, NULL), VDS_ERR_INVALID);
    assert_int_equal(vds_plant_init(&p, &ev), VDS_OK);
    vds_plant_state ps;
    memset(&ps, 0, sizeof ps);
    vds_plant_step(NULL, &ps, NULL, NULL, 0.001, NULL);
    vds_plant_step(&p, &ps, NULL, NULL, 0.001, NULL);
    assert_true(isnan(vds_plant_kinetic_energy(NULL, &ps)));
    assert_close(vds_plant_kinetic_energy(&p, &ps), 0.0, 0.0);
    vds_plant_contact_velocity(&p, NULL, 0, &x, &y);
    assert_true(isnan(x) && isnan(y));
    vds_plant_steer(NULL, 0.1, ps.delta_rad);
    vds_tyre_force tf;
    vds_tyre_forces(NULL, 1e5, 0.1, 0.0, &tf);
    assert_true(isnan(tf.F_x_N));
    vds_tyre_forces(&ev.model.wheel[0].traction, 1e5, 0.1, 0.0, NULL);
    assert_true(isnan(vds_tyre_slip_limit(NULL)));
    vds_tyre_relax_coefficients(0.0, 1.0, 0.5, 1.0, 0.4, 0.001, NULL, NULL);
    const vds_motor none = vds_motor_of_wheel(NULL, 0), past = vds_motor_of_wheel(&ev, 4);
    assert_close(none.T_max_N_m, 0.0, 0.0);
    assert_close(past.T_max_N_m, 0.0, 0.0);
    assert_close(vds_motor_central(NULL).T_max_N_m, 0.0, 0.0);
    assert_true(isnan(vds_motor_limit(NULL, 1.0, 1.0)));
    assert_true(isnan(vds_motor_step(NULL, 1.0, 1.0, 1.0, 0.001)));
    vds_diff_tree tree;
    assert_int_equal(vds_diff_tree_build(NULL, 1.0, &tree), VDS_ERR_INVALID);
    assert_int_equal(vds_diff_tree_build(&ev, 1.0, NULL), VDS_ERR_INVALID);
    double w4[4] = {1, 1, 1, 1};
    assert_true(isnan(vds_diff_tree_solve(NULL, w4, w4, 1.0, w4, w4)));
    assert_true(isnan(vds_diff_tree_root_speed(NULL, w4)));
    assert_true(isnan(vds_diff_tree_loss(NULL, w4)));
    vds_driver_init(NULL, VDS_DRIVE_SPEED, 1.0, 1.0, 1.0, 1.0, 0.001);
    vds_driver_step(NULL, 0, 1.0, 1.0);
    vds_steering_reference_point(NULL, &ps, &x, &y);
    assert_true(isnan(x));
    const vds_steering st = vds_steering_default();
    assert_true(isnan(vds_steering_update(&st, NULL, &p, &ps, 0.0)));
    vds_track tr;
    assert_int_equal(vds_track_init(NULL, &nsl, &ev, -30, 100, 0.02, 1), VDS_ERR_INVALID);
    assert_int_equal(vds_track_init(&tr, NULL, &ev, -30, 100, 0.02, 1), VDS_ERR_INVALID);
    assert_int_equal(vds_track_init(&tr, &nsl, NULL, -30, 100, 0.02, 1), VDS_ERR_INVALID);
    vds_track_free(NULL);
    assert_int_equal(vds_track_needs_course(NULL), 0);
    assert_int_equal(vds_track_record(NULL, 0, 1.0, 1.0), VDS_ERR_INVALID);
    double mu, rf, k;
    vds_track_sample(NULL, 0, 1.0, 1.0, &mu, &rf, &k);
    assert_true(isnan(mu) && isnan(rf) && isnan(k));
    vds_track_uniform_spec(NULL, &ev, NULL);
    assert_int_equal(vds_track_check_spec(NULL, &ev, err), VDS_ERR_INVALID);
    free(res);
    vds_course_free(&c);
}

/* Inputs checked at the boundary, the field named: a vehicle with 1000 wheels (it overflowed
 * the stack), a zeroed terrain and course (they crashed), a mode of 99 or -1 (accepted), NaN
 * limits (blamed on stuck_abort_s), a NaN course margin (blamed on the length). */
static void inputs_are_checked(void **state)
{
    (void)state;
    vds_course c;
    assert_int_equal(vds_course_make("straight", 10.0, 100.0, &c, err), VDS_OK);
    vds_drive_config cfg = vds_drive_config_default();
    cfg.distance_m = 10.0;
    cfg.steady = 0;
    vds_drive_metrics m;
    vds_vehicle_spec big = ev;
    big.model.n = 1000;
    assert_int_equal(vds_drive_run_one(&big, &nsl, &c, &cfg, 0, 1, &m, NULL, err), VDS_ERR_WHEEL_COUNT);
    assert_non_null(strstr(err, "1000 wheels"));
    vds_vehicle_spec out;
    assert_int_equal(vds_drive_prepare_vehicle(&big, 1, &out, err), VDS_ERR_WHEEL_COUNT);
    vds_vehicle_spec bad = ev;
    bad.model.wheel[2].r0_m = NAN;
    assert_int_equal(vds_drive_run_one(&bad, &nsl, &c, &cfg, 0, 1, &m, NULL, err), VDS_ERR_CONFIG);
    assert_non_null(strstr(err, "wheels[2].r0_m"));
    bad = ev;
    bad.dynamics.h_cg_m = 0.0; /* not prepared */
    assert_int_equal(vds_drive_run_one(&bad, &nsl, &c, &cfg, 0, 1, &m, NULL, err), VDS_ERR_CONFIG);
    assert_non_null(strstr(err, "dynamics.h_cg_m"));
    bad = ev;
    bad.dynamics.yaw_inertia_kg_m2 = HUGE_VAL;
    assert_int_equal(vds_drive_prepare_vehicle(&bad, 1, &out, err), VDS_ERR_CONFIG);
    assert_non_null(strstr(err, "dynamics.yaw_inertia_kg_m2"));
    bad = ev;
    bad.info[1].axle = 40;
    assert_int_equal(vds_drive_run_one(&bad, &nsl, &c, &cfg, 0, 1, &m, NULL, err), VDS_ERR_CONFIG);
    assert_non_null(strstr(err, "wheels[1]"));
    /* terrain */
    vds_terrain_spec zt;
    memset(&zt, 0, sizeof zt);
    assert_int_equal(vds_drive_run_one(&ev, &zt, &c, &cfg, 0, 1, &m, NULL, err), VDS_ERR_INVALID);
    assert_non_null(strstr(err, "mu_px"));
    vds_terrain_spec t = nsl;
    t.radius.std = NAN;
    assert_int_equal(vds_drive_run_one(&ev, &t, &c, &cfg, 0, 1, &m, NULL, err), VDS_ERR_INVALID);
    assert_non_null(strstr(err, "radius_factor.std"));
    t = nsl;
    t.mu_px.n_patches = 1;
    t.mu_px.patch[0].from_m = 5.0;
    t.mu_px.patch[0].to_m = 1.0;
    t.mu_px.patch[0].value = 0.3;
    assert_int_equal(vds_drive_run_one(&ev, &t, &c, &cfg, 0, 1, &m, NULL, err), VDS_ERR_INVALID);
    assert_non_null(strstr(err, "mu_px.patches[0]"));
    /* course */
    vds_course zc;
    memset(&zc, 0, sizeof zc);
    assert_int_equal(vds_drive_run_one(&ev, &nsl, &zc, &cfg, 0, 1, &m, NULL, err), VDS_ERR_INVALID);
    assert_non_null(strstr(err, "not a course table"));
    vds_drive_steady_state q;
    assert_int_equal(vds_drive_steady(&ev, &nsl, &zc, &cfg, 0, &q, err), VDS_ERR_INVALID);
    cfg.distance_m = 500.0; /* longer than the table (10 + 100 m) */
    assert_int_equal(vds_drive_run_one(&ev, &nsl, &c, &cfg, 0, 1, &m, NULL, err), VDS_ERR_CONFIG);
    assert_non_null(strstr(err, "before the distance"));
    cfg.distance_m = 10.0;
    /* configuration: each field named */
    vds_drive_config k = cfg;
    k.mode = (vds_drive_mode)99;
    assert_int_equal(vds_drive_check_config(&k, err), VDS_ERR_CONFIG);
    assert_non_null(strstr(err, "mode: value 99"));
    k.mode = (vds_drive_mode)-1;
    assert_int_equal(vds_drive_check_config(&k, err), VDS_ERR_CONFIG);
    struct {
        double *field;
        const char *name;
    } f[] = {{&k.distance_m, "distance_m"}, {&k.dt_s, "dt_s"}, {&k.terrain_dx_m, "terrain_dx_m"},
             {&k.stuck_abort_s, "stuck_abort_s"}, {&k.steady_max_s, "steady_max_s"},
             {&k.time_limit_s, "time_limit_s"}, {&k.series_every_s, "series_every_s"},
             {&k.params.speed_loop_rate_hz, "speed_loop_rate_hz"},
             {&k.params.speed_loop_bandwidth_hz, "speed_loop_bandwidth_hz"},
             {&k.params.slip_threshold, "slip_threshold"},
             {&k.params.tcs_response_s, "tcs_response_s"},
             {&k.params.ev_slip_response_s, "ev_slip_response_s"},
             {&k.params.brake_max_N_m, "brake_max_N_m"}, {&k.params.vds_rate_hz, "vds_rate_hz"},
             {&k.params.latency_s, "latency_s"},
             {&k.steering.lookahead_min_m, "lookahead_min_m"},
             {&k.steering.lookahead_time_s, "lookahead_time_s"},
             {&k.steering.delta_max_rad, "delta_max_rad"}};
    const double hostile[3] = {NAN, HUGE_VAL, -1.0};
    for (size_t j = 0; j < sizeof f / sizeof f[0]; ++j)
        for (int h = 0; h < 3; ++h) {
            k = cfg;
            *f[j].field = hostile[h];
            if (vds_drive_check_config(&k, err) != VDS_ERR_CONFIG || !strstr(err, f[j].name))
                fail_msg("%s = %g: %s", f[j].name, hostile[h], err);
        }
    k = cfg;
    k.series_every_s = 0.5 * k.dt_s;
    assert_int_equal(vds_drive_check_config(&k, err), VDS_ERR_CONFIG);
    k = cfg;
    k.drivelines = 1u << 20;
    assert_int_equal(vds_drive_check_config(&k, err), VDS_ERR_CONFIG);
    assert_non_null(strstr(err, "drivelines"));
    k = cfg;
    k.series_max_values = VDS_DRIVE_SERIES_MAX_VALUES + 1;
    assert_int_equal(vds_drive_check_config(&k, err), VDS_ERR_CONFIG);
    /* a speed target below twice the stuck criterion (0.1 m/s) is refused */
    k = cfg;
    k.mode = VDS_DRIVE_SPEED;
    k.speed_m_s = 0.19;
    assert_int_equal(vds_drive_check_config(&k, err), VDS_ERR_CONFIG);
    assert_non_null(strstr(err, "0.2 <= V <= 30"));
    k.speed_m_s = 0.2;
    assert_int_equal(vds_drive_check_config(&k, err), VDS_OK);
    /* speed mode without a resistance: the VDS's power budget would never bind */
    vds_vehicle_spec no_load = ev;
    no_load.model.F_sum_N = 0.0;
    k.speed_m_s = 1.0;
    assert_int_equal(vds_drive_run_one(&no_load, &nsl, &c, &k, 0, 1, &m, NULL, err), VDS_ERR_CONFIG);
    assert_non_null(strstr(err, "needs F_sum_N > 0"));
    /* a start beyond the model's speed domain (no motor limits, 10 MW: 664 m/s) is refused */
    vds_vehicle_spec unlimited;
    assert_int_equal(vds_vehicle_preset("paper-4x4", &unlimited), VDS_OK);
    assert_int_equal(vds_drive_prepare_vehicle(&unlimited, 1, &unlimited, err), VDS_OK);
    k = cfg;
    k.mode = VDS_DRIVE_POWER;
    k.power_W = 1e7;
    assert_int_equal(vds_drive_run_one(&unlimited, &nsl, &c, &k, 0, 1, &m, NULL, err), VDS_ERR_CONFIG);
    assert_non_null(strstr(err, "beyond the model's domain of 100 m/s"));
    /* a power budget below 1 W is refused, as in the CLI's power:P */
    k = cfg;
    k.mode = VDS_DRIVE_POWER;
    k.power_W = 0.5;
    assert_int_equal(vds_drive_check_config(&k, err), VDS_ERR_CONFIG);
    assert_non_null(strstr(err, "1 <= P"));
    k.power_W = 1.0;
    assert_int_equal(vds_drive_check_config(&k, err), VDS_OK);
    /* course text */
    vds_course d;
    const char *radius[] = {"circle: 5", "circle:0x10", "circle:inf", "circle:+5", "circle:5 ",
                            "circle:", "circle:1.5", "circle:nan"};
    for (size_t j = 0; j < sizeof radius / sizeof radius[0]; ++j)
        if (vds_course_make(radius[j], 10.0, 10.0, &d, err) != VDS_ERR_CONFIG ||
            !strstr(err, "2 <= R <= 1e6"))
            fail_msg("'%s' accepted or not named: %s", radius[j], err);
    assert_int_equal(vds_course_make("circle:2.5e1", 10.0, 10.0, &d, err), VDS_OK);
    assert_true(d.radius_m == 25.0);
    vds_course_free(&d);
    assert_int_equal(vds_course_make("straight", 10.0, NAN, &d, err), VDS_ERR_CONFIG);
    assert_non_null(strstr(err, "margin"));
    assert_int_equal(vds_course_make("straight", NAN, 10.0, &d, err), VDS_ERR_CONFIG);
    assert_non_null(strstr(err, "length"));
    assert_int_equal(vds_course_parse("{\"waypoints\": [{\"x_m\": 0, \"y_m\": 0}, {\"x_m\": 1, "
                                      "\"y_m\": 0}]}", "src", 10.0, NAN, &d, err), VDS_ERR_CONFIG);
    /* sensors */
    vds_vehicle_spec s = ev;
    s.sensors.encoder_rate_hz = NAN;
    assert_int_equal(vds_drive_check_sensors(&s, &cfg, err), VDS_ERR_INPUT);
    assert_non_null(strstr(err, "sensors.encoder_rate_hz"));
    vds_course_free(&c);
}

/* Waypoints 0.1 m apart up to rounding (0.2 -> 0.3 is 0.09999999999999998 m) are accepted; a
 * spacing below it is refused with enough digits to see why. */
static void waypoint_spacing(void **state)
{
    (void)state;
    vds_course c;
    assert_int_equal(vds_course_parse("{\"waypoints\": [{\"x_m\": 0, \"y_m\": 0}, {\"x_m\": 0.2, "
                                      "\"y_m\": 0}, {\"x_m\": 0.3, \"y_m\": 0}, {\"x_m\": 9, "
                                      "\"y_m\": 0}]}", "wp.json", 10.0, 10.0, &c, err), VDS_OK);
    vds_course_free(&c);
    assert_int_equal(vds_course_parse("{\"waypoints\": [{\"x_m\": 0, \"y_m\": 0}, {\"x_m\": 0.2, "
                                      "\"y_m\": 0}, {\"x_m\": 0.2999, \"y_m\": 0}]}", "wp.json", 10.0,
                                      10.0, &c, err), VDS_ERR_INPUT);
    assert_non_null(strstr(err, "0.0999"));
    assert_non_null(strstr(err, "at least 0.1 m"));
    /* a path that doubles back at waypoint 1 is refused there (it used to run to the time limit
     * at 0.008 m/s with exit 0); a right angle is the largest turn accepted */
    assert_int_equal(vds_course_parse("{\"waypoints\": [{\"x_m\": 0, \"y_m\": 0}, {\"x_m\": 5, "
                                      "\"y_m\": 0}, {\"x_m\": 0, \"y_m\": 0}]}", "back.json", 10.0,
                                      10.0, &c, err), VDS_ERR_INPUT);
    assert_non_null(strstr(err, "waypoints[1]"));
    assert_non_null(strstr(err, "turns by 180 degrees"));
    assert_int_equal(vds_course_parse("{\"waypoints\": [{\"x_m\": 0, \"y_m\": 0}, {\"x_m\": 5, "
                                      "\"y_m\": 0}, {\"x_m\": 5, \"y_m\": 20}]}", "right.json",
                                      10.0, 10.0, &c, err), VDS_OK);
    vds_course_free(&c);
    assert_int_equal(vds_course_parse("{\"waypoints\": [{\"x_m\": 0, \"y_m\": 0}, {\"x_m\": 5, "
                                      "\"y_m\": 0}, {\"x_m\": 4, \"y_m\": 1}, {\"x_m\": 4, "
                                      "\"y_m\": 20}]}", "sharp.json", 10.0, 10.0, &c, err),
                     VDS_ERR_INPUT);
    assert_non_null(strstr(err, "at most 90 degrees"));
    /* waypoints anywhere, heading anywhere: moved and turned so the path starts at the origin
     * along +x, where the vehicle starts (a file starting at (1000, 1000) used to leave the
     * vehicle 1000 m beside its path until the time limit) */
    vds_course ref, moved;
    assert_int_equal(vds_course_parse("{\"waypoints\": [{\"x_m\": 0, \"y_m\": 0}, {\"x_m\": 30, "
                                      "\"y_m\": 0}, {\"x_m\": 50, \"y_m\": 3.5}]}", "ref.json", 60.0,
                                      10.0, &ref, err), VDS_OK);
    assert_int_equal(vds_course_parse("{\"waypoints\": [{\"x_m\": 1000, \"y_m\": 1000}, {\"x_m\": "
                                      "1000, \"y_m\": 970}, {\"x_m\": 1003.5, \"y_m\": 950}]}",
                                      "moved.json", 60.0, 10.0, &moved, err), VDS_OK);
    assert_int_equal(ref.n, moved.n);
    for (size_t j = 0; j < ref.n; ++j) {
        assert_close(moved.x_m[j], ref.x_m[j], 1e-9);
        assert_close(moved.y_m[j], ref.y_m[j], 1e-9);
        assert_close(moved.kappa_1_m[j], ref.kappa_1_m[j], 1e-9);
    }
    vds_course_free(&ref);
    vds_course_free(&moved);
}

/* The series is capped: asking for terabytes is a configuration error at once (the hostile
 * pass: 1e5 m at dt = every = 1e-5 s), and a run that outgrows its cap stops with the same
 * error; below the cap the series is whole. */
static void the_series_is_capped(void **state)
{
    (void)state;
    vds_course c;
    assert_int_equal(vds_course_make("straight", 1e5, 100.0, &c, err), VDS_OK);
    vds_drive_config cfg = vds_drive_config_default();
    cfg.distance_m = 1e5;
    cfg.dt_s = 1e-5;
    cfg.series_every_s = 1e-5;
    cfg.steady = 0;
    cfg.keep_series = 1;
    vds_drive_metrics m;
    vds_drive_series s;
    assert_int_equal(vds_drive_run_one(&ev, &nsl, &c, &cfg, 1, 1, &m, &s, err), VDS_ERR_CONFIG);
    assert_non_null(strstr(err, "--csv-every"));
    assert_non_null(strstr(err, "distance"));
    assert_null(s.data);
    vds_course_free(&c);
    /* the mud patch stops the open driveline at 108 m and it stands 20 s: more rows than its
     * start speed promised */
    vds_terrain_spec mud;
    assert_int_equal(vds_terrain_read_file(VDS_SOURCE_DIR "/data/mud-patch.json", &ev, &mud, err),
                     VDS_OK);
    assert_int_equal(vds_course_make("straight", 120.0, 100.0, &c, err), VDS_OK);
    cfg = vds_drive_config_default();
    cfg.distance_m = 120.0;
    cfg.steady = 0;
    cfg.series_every_s = 0.01;
    const size_t cols = vds_drive_series_columns(4);
    cfg.series_max_values = 3500 * cols; /* 120 m at 4.1 m/s: 2930 rows expected */
    assert_int_equal(vds_drive_run_one(&ev, &mud, &c, &cfg, 0, 1, &m, &s, err), VDS_ERR_CONFIG);
    assert_non_null(strstr(err, "3500 rows"));
    assert_int_equal(s.n_rows, 3500);
    vds_drive_series_free(&s);
    cfg.series_max_values = 0; /* the default cap */
    assert_int_equal(vds_drive_run_one(&ev, &mud, &c, &cfg, 0, 1, &m, &s, err), VDS_OK);
    assert_true(m.ended_stuck);
    assert_true(s.n_rows > 3500);
    vds_drive_series_free(&s);
    vds_course_free(&c);
}

/* Rates are whole steps of dt, and the results say which: with dt 1 ms an encoder at 1e6 Hz
 * runs at 1 kHz, 666 Hz at 500 Hz (1.5015 steps round to 2), 667 Hz at 1 kHz (1.4993 to 1), a
 * series every 0.0015 s every 0.002 s. */
static void effective_rates_are_reported(void **state)
{
    (void)state;
    vds_course c;
    assert_int_equal(vds_course_make("straight", 2.0, 100.0, &c, err), VDS_OK);
    vds_drive_config cfg = vds_drive_config_default();
    cfg.distance_m = 2.0;
    cfg.steady = 0;
    cfg.series_every_s = 0.0015;
    cfg.params.speed_loop_rate_hz = 666.0; /* 1.5015 steps: 2 */
    cfg.params.tcs_response_s = 0.0105; /* 5.25 loop periods of 2 ms: 5 */
    vds_drive_metrics m;
    vds_drive_series s;
    vds_vehicle_spec v = ev;
    const double rate[3] = {1e6, 666.0, 667.0}, want[3] = {1000.0, 500.0, 1000.0};
    for (int j = 0; j < 3; ++j) {
        v.sensors.encoder_rate_hz = rate[j];
        assert_int_equal(vds_drive_run_one(&v, &nsl, &c, &cfg, (size_t)vds_driveline_index("vds"),
                                           1, &m, NULL, err), VDS_OK);
        assert_close(extra(&m, "encoder_rate_effective_hz"), want[j], 1e-9);
        assert_close(extra(&m, "control_rate_effective_hz"), 100.0, 1e-9);
        assert_close(extra(&m, "speed_loop_rate_effective_hz"), 500.0, 1e-9);
        assert_close(extra(&m, "latency_effective_s"), 0.010, 1e-12);
    }
    assert_int_equal(vds_drive_run_one(&ev, &nsl, &c, &cfg, (size_t)vds_driveline_index("tcs"), 1,
                                       &m, &s, err), VDS_OK);
    assert_close(extra(&m, "speed_loop_rate_effective_hz"), 500.0, 1e-9);
    assert_close(extra(&m, "tcs_response_effective_s"), 0.010, 1e-12);
    assert_close(s.every_s, 0.002, 1e-15);
    assert_close(s.data[s.n_cols], 0.002, 1e-12); /* t_s of the second row */
    vds_drive_series_free(&s);
    assert_int_equal(vds_drive_run_one(&ev, &nsl, &c, &cfg, (size_t)vds_driveline_index("vds-oracle"),
                                       1, &m, NULL, err), VDS_OK);
    assert_close(extra(&m, "control_rate_effective_hz"), 100.0, 1e-9);
    assert_int_equal(vds_drive_run_one(&ev, &nsl, &c, &cfg, (size_t)vds_driveline_index("ev-slip"),
                                       1, &m, NULL, err), VDS_OK);
    assert_close(extra(&m, "ev_slip_response_effective_s"), 0.010, 1e-12);
    vds_course_free(&c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(diverged_runs_are_not_ok),
        cmocka_unit_test(a_start_beyond_the_motors_is_motor_limited),
        cmocka_unit_test(normal_runs_pass_the_watch),
        cmocka_unit_test(monte_carlo_reports_the_first_failure),
        cmocka_unit_test(null_pointers),
        cmocka_unit_test(inputs_are_checked),
        cmocka_unit_test(waypoint_spacing),
        cmocka_unit_test(the_series_is_capped),
        cmocka_unit_test(effective_rates_are_reported),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
