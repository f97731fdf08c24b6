/* The estimated VDS (the vds driveline: sensors, estimators, controller, latency) in closed loop
 * on the time-domain vehicle, against the oracle VDS and the locked driveline. The figures the
 * assertions hold are in docs/estimation.md ("Results"). */
#include "test_drive_util.h"
#include "test_util.h"

#include <gsl/gsl_errno.h>
#include <string.h>

#include "vds/drive.h"
#include "vds/terrain_file.h"

static vds_vehicle_spec ev;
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
    return vds_terrain_preset("nsl", &nsl);
}

static vds_drive_metrics run(const vds_terrain_spec *t, const vds_course *c,
                             const vds_drive_config *cfg, const char *name)
{
    const int k = vds_driveline_index(name);
    if (k < 0)
        fail_msg("no driveline %s", name);
    vds_drive_metrics m;
    if (vds_drive_run_one(&ev, t, c, cfg, (size_t)k, cfg->seed, &m, NULL, err) != VDS_OK)
        fail_msg("%s: %s", name, err);
    if (!m.completed || m.stuck_events != 0)
        fail_msg("%s: completed %d, stuck events %zu", name, m.completed, m.stuck_events);
    return m;
}

/* On nsl at fixed omega_0 (the paper's setting): within 1 % of the oracle's mean speed and not
 * below locked (measured over 500 m: vds 4.1233, oracle 4.1359, locked 4.1017 m/s). */
static void nsl_fixed_omega0_close_to_the_oracle(void **state)
{
    (void)state;
    vds_course c;
    assert_int_equal(vds_course_make("straight", 500.0, 50.0, &c, err), VDS_OK);
    vds_drive_config cfg = vds_drive_config_default();
    cfg.distance_m = 500.0;
    const vds_drive_metrics vds = run(&nsl, &c, &cfg, "vds");
    const vds_drive_metrics oracle = run(&nsl, &c, &cfg, "vds-oracle");
    const vds_drive_metrics locked = run(&nsl, &c, &cfg, "locked");
    printf("V: vds %.4f, oracle %.4f, locked %.4f m/s\n", vds.V_mean_m_s, oracle.V_mean_m_s,
           locked.V_mean_m_s);
    assert_true(vds.V_mean_m_s >= 0.99 * oracle.V_mean_m_s);
    assert_true(vds.V_mean_m_s >= locked.V_mean_m_s);
    /* the estimator's own figures: speed to 5 cm/s, radius to 3 % (rms over the course) */
    assert_true(extra(&vds, "estimator_speed_rms_error_m_s") < 0.05);
    assert_true(extra(&vds, "estimator_r0_rms_error_rel") < 0.03);
    assert_true(extra(&vds, "controller_held_updates") <= 2.0);
    assert_true(fabs(vds.energy_balance_error) < 1e-6);
    vds_course_free(&c);
}

/* On a circle of 30 m at equal power (50 kW): less slip loss than locked, and faster (measured
 * over 500 m: slip 4215 W against 4732 W; 3.3011 against 3.2653 m/s); at equal speed (3.5 m/s)
 * less slip loss and less energy per km (4475 W against 5075 W; 4209.7 against 4256.9 Wh/km). */
static void circle_loses_less_to_slip_than_locked(void **state)
{
    (void)state;
    vds_course c;
    assert_int_equal(vds_course_make("circle:30", 500.0, 50.0, &c, err), VDS_OK);
    vds_drive_config cfg = vds_drive_config_default();
    cfg.distance_m = 500.0;
    cfg.mode = VDS_DRIVE_POWER;
    cfg.power_W = 50000.0;
    vds_drive_metrics vds = run(&nsl, &c, &cfg, "vds");
    vds_drive_metrics locked = run(&nsl, &c, &cfg, "locked");
    printf("power 50 kW: slip loss vds %.0f W, locked %.0f W\n", vds.slip_power_loss_mean_W,
           locked.slip_power_loss_mean_W);
    assert_true(vds.slip_power_loss_mean_W < locked.slip_power_loss_mean_W);
    assert_true(vds.V_mean_m_s > locked.V_mean_m_s);
    cfg.mode = VDS_DRIVE_SPEED;
    cfg.speed_m_s = 3.5;
    vds = run(&nsl, &c, &cfg, "vds");
    locked = run(&nsl, &c, &cfg, "locked");
    printf("speed 3.5 m/s: slip loss vds %.0f W, locked %.0f W; %.1f and %.1f Wh/km\n",
           vds.slip_power_loss_mean_W, locked.slip_power_loss_mean_W, vds.energy_Wh_per_km,
           locked.energy_Wh_per_km);
    assert_true(vds.slip_power_loss_mean_W < locked.slip_power_loss_mean_W);
    assert_true(vds.energy_Wh_per_km < locked.energy_Wh_per_km);
    vds_course_free(&c);
}

/* A tight turn (12 m circle, fixed omega_0, 300 m): the wheels' own paths differ by several
 * percent; the estimated VDS (steering angles and yaw rate in its path speeds) is faster than
 * locked by more than 2 % with less slip loss and less energy per km, and within 1 % of the
 * oracle (measured: 4.0198 against 3.8686 and 4.0320 m/s; 7376 against 9331 W). */
static void tight_turn_beats_locked(void **state)
{
    (void)state;
    vds_course c;
    assert_int_equal(vds_course_make("circle:12", 300.0, 50.0, &c, err), VDS_OK);
    vds_drive_config cfg = vds_drive_config_default();
    cfg.distance_m = 300.0;
    const vds_drive_metrics vds = run(&nsl, &c, &cfg, "vds");
    const vds_drive_metrics oracle = run(&nsl, &c, &cfg, "vds-oracle");
    const vds_drive_metrics locked = run(&nsl, &c, &cfg, "locked");
    printf("circle 12 m: V vds %.4f, oracle %.4f, locked %.4f m/s; slip %.0f, %.0f, %.0f W\n",
           vds.V_mean_m_s, oracle.V_mean_m_s, locked.V_mean_m_s, vds.slip_power_loss_mean_W,
           oracle.slip_power_loss_mean_W, locked.slip_power_loss_mean_W);
    assert_true(vds.V_mean_m_s > 1.02 * locked.V_mean_m_s);
    assert_true(vds.V_mean_m_s >= 0.99 * oracle.V_mean_m_s);
    assert_true(vds.slip_power_loss_mean_W < locked.slip_power_loss_mean_W);
    assert_true(vds.energy_Wh_per_km < locked.energy_Wh_per_km);
    vds_course_free(&c);
}

/* The mud patch in every mode: never stuck (run() fails on a stuck event). */
static void mud_patch_never_stuck(void **state)
{
    (void)state;
    vds_terrain_spec mud;
    assert_int_equal(vds_terrain_read_file(VDS_SOURCE_DIR "/data/mud-patch.json", &ev, &mud, err),
                     VDS_OK);
    vds_course c;
    assert_int_equal(vds_course_make("straight", 400.0, 50.0, &c, err), VDS_OK);
    vds_drive_config cfg = vds_drive_config_default();
    cfg.distance_m = 400.0; /* through the mud (100-112 m) and the dry strip (300-340 m) */
    (void)run(&mud, &c, &cfg, "vds");
    cfg.mode = VDS_DRIVE_POWER;
    cfg.power_W = 50000.0;
    (void)run(&mud, &c, &cfg, "vds");
    cfg.mode = VDS_DRIVE_SPEED;
    cfg.speed_m_s = 3.5;
    (void)run(&mud, &c, &cfg, "vds");
    vds_course_free(&c);
}

/* The latency is honoured: the same seed and latency give the same bytes, another latency
 * another run; a latency past the queue is refused. */
static void latency_is_a_setting(void **state)
{
    (void)state;
    vds_course c;
    assert_int_equal(vds_course_make("straight", 60.0, 50.0, &c, err), VDS_OK);
    vds_drive_config cfg = vds_drive_config_default();
    cfg.distance_m = 60.0;
    const vds_drive_metrics a = run(&nsl, &c, &cfg, "vds");
    const vds_drive_metrics b = run(&nsl, &c, &cfg, "vds");
    assert_memory_equal(&a, &b, sizeof a);
    cfg.params.latency_s = 0.150;
    const vds_drive_metrics d = run(&nsl, &c, &cfg, "vds");
    assert_true(d.V_mean_m_s != a.V_mean_m_s);
    cfg.params.latency_s = 0.6;
    assert_int_equal(vds_drive_check_config(&cfg, err), VDS_ERR_CONFIG);
    assert_non_null(strstr(err, "latency"));
    /* a ground speed later than the estimator's history: refused, the field named */
    vds_vehicle_spec late = ev;
    late.sensors.ground_latency_s = 0.3;
    assert_int_equal(vds_drive_check_sensors(&late, &cfg, err), VDS_ERR_INPUT);
    assert_non_null(strstr(err, "sensors.ground_latency_s"));
    late.sensors.ground_latency_s = 0.25;
    assert_int_equal(vds_drive_check_sensors(&late, &cfg, err), VDS_OK);
    cfg.drivelines = 1u << vds_driveline_index("locked"); /* not the vds driveline: no limit */
    late.sensors.ground_latency_s = 5.0;
    assert_int_equal(vds_drive_check_sensors(&late, &cfg, err), VDS_OK);
    vds_course_free(&c);
}

/* A start far from the nominal omega_0's speed (speed mode at 10 m/s, the nominal about
 * 4.4 m/s): the estimator starts from the run's initial speed and the controller never holds.
 * It used to start at 4.4 m/s, the controller found no state there and held 311 of 371
 * updates on a stale command, and the vehicle ran away to 16 m/s at 55 597 Wh/km. */
static void a_fast_start_holds_its_speed(void **state)
{
    (void)state;
    vds_course c;
    assert_int_equal(vds_course_make("straight", 60.0, 50.0, &c, err), VDS_OK);
    vds_drive_config cfg = vds_drive_config_default();
    cfg.distance_m = 60.0;
    cfg.mode = VDS_DRIVE_SPEED;
    cfg.speed_m_s = 10.0;
    const vds_drive_metrics locked = run(&nsl, &c, &cfg, "locked");
    const vds_drive_metrics vds = run(&nsl, &c, &cfg, "vds");
    assert_true(fabs(vds.V_mean_m_s - 10.0) < 0.02 * 10.0);
    assert_true(extra(&vds, "controller_held_updates") == 0.0);
    assert_true(vds.energy_Wh_per_km < 1.1 * locked.energy_Wh_per_km);
    vds_course_free(&c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(nsl_fixed_omega0_close_to_the_oracle),
        cmocka_unit_test(circle_loses_less_to_slip_than_locked),
        cmocka_unit_test(tight_turn_beats_locked),
        cmocka_unit_test(mud_patch_never_stuck),
        cmocka_unit_test(latency_is_a_setting),
        cmocka_unit_test(a_fast_start_holds_its_speed),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
