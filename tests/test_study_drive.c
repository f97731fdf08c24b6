/* The report's time-domain part (vds/study_drive.h): every number is a run of vds drive's own
 * vds_drive_run_one, made here from the documented configuration; the modes hold what they
 * say; the series are those of the figures; the thread count changes nothing; a vehicle vds
 * drive cannot take leaves the part unavailable, with the reason. */
#include "test_util.h"

#include <gsl/gsl_errno.h>
#include <stdlib.h>

#include "vds/study_drive.h"
#include "vds/terrain_file.h"
#include "vds/vehicle_file.h"

#define DISTANCE_M 12.0
#define SEED 3ul
#define SPEED_M_S 3.2
#define POWER_W 40000.0
#define RADIUS_M 15.0

static vds_vehicle_spec veh;
static vds_terrain_spec mud;
static vds_study_drive part;

static vds_study_drive_config config(void)
{
    vds_study_drive_config c = vds_study_drive_config_default();
    c.distance_m = DISTANCE_M;
    c.seed = SEED;
    c.speed_m_s = SPEED_M_S;
    c.power_W = POWER_W;
    c.circle_radius_m = RADIUS_M;
    c.own_terrain = 1;
    c.threads = 2;
    return c;
}

static int setup(void **state)
{
    (void)state;
    gsl_set_error_handler_off();
    char path[512], err[VDS_ERRMSG_LEN];
    snprintf(path, sizeof path, "%s/data/mud-patch.json", VDS_SOURCE_DIR);
    if (vds_vehicle_preset("paper-4x4", &veh) != VDS_OK ||
        vds_terrain_read_file(path, &veh, &mud, err) != VDS_OK)
        return -1;
    const vds_study_drive_config c = config();
    return vds_study_drive_run(&veh, &mud, &c, &part, err) == VDS_OK && part.available ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    vds_study_drive_free(&part);
    return 0;
}

/* Two runs' metrics are the same numbers. */
static void same_metrics(const vds_drive_metrics *a, const vds_drive_metrics *b)
{
    assert_int_equal(a->status, b->status);
    assert_int_equal(a->completed, b->completed);
    assert_int_equal(a->steps, b->steps);
    const double x[] = {a->V_mean_m_s, a->eta_mean, a->energy_Wh_per_km, a->slip_power_loss_mean_W,
                        a->circulating_power_mean_W, a->path_rms_m, a->time_s,
                        a->energy_balance_error, a->lateral_power_loss_mean_W};
    const double y[] = {b->V_mean_m_s, b->eta_mean, b->energy_Wh_per_km, b->slip_power_loss_mean_W,
                        b->circulating_power_mean_W, b->path_rms_m, b->time_s,
                        b->energy_balance_error, b->lateral_power_loss_mean_W};
    for (size_t j = 0; j < sizeof x / sizeof x[0]; ++j)
        assert_close(x[j], y[j], 0.0);
    assert_int_equal(a->stuck_events, b->stuck_events);
    assert_int_equal(a->n_extras, b->n_extras);
    for (size_t j = 0; j < a->n_extras; ++j) {
        assert_string_equal(a->extra[j].name, b->extra[j].name);
        assert_close(a->extra[j].value, b->extra[j].value, 0.0);
    }
}

static void every_number_is_a_run_of_vds_drive(void **state)
{
    (void)state;
    char err[VDS_ERRMSG_LEN];
    vds_vehicle_spec driven;
    assert_int_equal(vds_drive_prepare_vehicle(&veh, 1, &driven, err), VDS_OK);
    vds_terrain_spec nsl;
    assert_int_equal(vds_terrain_preset("nsl", &nsl), 0);
    static const char *const keys[4] = {"nsl-straight", "nsl-circle", "terrain-straight",
                                        "terrain-circle"};
    static const char *const courses[4] = {"straight", "circle:15", "straight", "circle:15"};
    static const vds_drive_mode modes[3] = {VDS_DRIVE_FIXED_OMEGA0, VDS_DRIVE_SPEED,
                                            VDS_DRIVE_POWER};
    size_t n;
    vds_drivelines(&n);
    assert_int_equal(n, 8);
    assert_int_equal(part.n_drivelines, n);
    assert_int_equal(part.n_places, 4);
    for (size_t p = 0; p < 4; ++p) {
        const vds_study_drive_place *pl = &part.place[p];
        assert_string_equal(pl->key, keys[p]);
        assert_string_equal(pl->course, courses[p]);
        assert_string_equal(pl->terrain, p < 2 ? "nsl" : mud.name);
        assert_int_equal(pl->own_terrain, p >= 2);
        assert_close(pl->radius_m, p % 2 ? RADIUS_M : 0.0, 0.0);
        vds_course course;
        assert_int_equal(vds_course_make(courses[p], DISTANCE_M, 140.0, &course, err), VDS_OK);
        for (size_t m = 0; m < 3; ++m) {
            vds_drive_config c = vds_drive_config_default();
            c.mode = modes[m];
            c.speed_m_s = modes[m] == VDS_DRIVE_SPEED ? SPEED_M_S : NAN;
            c.power_W = modes[m] == VDS_DRIVE_POWER ? POWER_W : NAN;
            c.distance_m = DISTANCE_M;
            c.seed = SEED;
            c.steady = 0;
            assert_int_equal(pl->mode[m].config.mode, modes[m]);
            for (size_t k = 0; k < n; ++k) {
                vds_drive_metrics want;
                const vds_status st = vds_drive_run_one(&driven, p < 2 ? &nsl : &mud, &course, &c,
                                                        k, SEED, &want, NULL, err);
                assert_int_equal(st, VDS_OK);
                same_metrics(&pl->mode[m].metrics[k], &want);
                assert_string_equal(pl->mode[m].message[k], "");
            }
        }
        vds_course_free(&course);
    }
}

/* fixed-omega0 holds omega_0, speed the target speed, power the budget: on the straights every
 * driveline's mean speed (speed mode) and mean motor power (power mode) are within 5 % of the
 * target over these 12 m, and each mode says so in its own words. */
static void modes_hold_what_they_say(void **state)
{
    (void)state;
    for (size_t p = 0; p < part.n_places; ++p)
        for (size_t m = 0; m < VDS_STUDY_DRIVE_N_MODES; ++m) {
            const vds_study_drive_mode *md = &part.place[p].mode[m];
            char want[400];
            vds_drive_mode_describe(&md->config, &part.vehicle, want, sizeof want);
            assert_string_equal(md->holds_equal, want);
            assert_int_equal(md->config.mode, vds_study_drive_mode_at(m));
            assert_int_equal(md->config.seed, SEED);
            assert_close(md->config.distance_m, DISTANCE_M, 0.0);
            for (size_t k = 0; p % 2 == 0 && k < part.n_drivelines; ++k) {
                const vds_drive_metrics *x = &md->metrics[k];
                assert_true(x->completed);
                if (md->config.mode == VDS_DRIVE_SPEED)
                    assert_close(x->V_mean_m_s, SPEED_M_S, 0.05 * SPEED_M_S);
                if (md->config.mode == VDS_DRIVE_POWER)
                    assert_close(x->motor_power_mean_W, POWER_W, 0.05 * POWER_W);
            }
        }
    assert_non_null(strstr(part.place[0].mode[1].holds_equal, "3.2 m/s"));
    assert_non_null(strstr(part.place[0].mode[2].holds_equal, "40000 W"));
    assert_non_null(strstr(part.place[0].mode[0].holds_equal, "omega_0"));
}

/* Series: only for the figure drivelines in the figure mode, sampled every series_every_s over
 * the whole run, from the start to the distance. */
static void series_are_the_figures_and_only_those(void **state)
{
    (void)state;
    const unsigned figs = part.config.figure_drivelines;
    assert_int_equal(figs, (1u << vds_driveline_index("locked")) | (1u << vds_driveline_index("tcs")) |
                               (1u << vds_driveline_index("vds-oracle")) |
                               (1u << vds_driveline_index("vds")));
    const size_t nc = vds_drive_series_columns(4);
    for (size_t p = 0; p < part.n_places; ++p)
        for (size_t m = 0; m < VDS_STUDY_DRIVE_N_MODES; ++m)
            for (size_t k = 0; k < part.n_drivelines; ++k) {
                const vds_drive_series *s = &part.place[p].mode[m].series[k];
                const vds_drive_metrics *x = &part.place[p].mode[m].metrics[k];
                const int kept = m == 0 && ((figs >> k) & 1u);
                if (!kept) {
                    assert_int_equal(s->n_rows, 0);
                    continue;
                }
                assert_int_equal(s->n_cols, nc);
                const double every = part.config.series_every_s;
                assert_true(fabs((double)s->n_rows - x->time_s / every) <= 1.5);
                assert_close(s->data[0], 0.0, 0.0); /* t_s of the first row */
                assert_close(s->data[(s->n_rows - 1) * nc], every * (double)(s->n_rows - 1), 1e-9);
                assert_close(s->data[(s->n_rows - 1) * nc + 1], DISTANCE_M, 4.0 * every);
            }
}

static void the_thread_count_changes_nothing(void **state)
{
    (void)state;
    vds_study_drive_config c = config();
    c.threads = 1;
    vds_study_drive one;
    char err[VDS_ERRMSG_LEN];
    assert_int_equal(vds_study_drive_run(&veh, &mud, &c, &one, err), VDS_OK);
    for (size_t p = 0; p < part.n_places; ++p)
        for (size_t m = 0; m < VDS_STUDY_DRIVE_N_MODES; ++m)
            for (size_t k = 0; k < part.n_drivelines; ++k) {
                same_metrics(&one.place[p].mode[m].metrics[k], &part.place[p].mode[m].metrics[k]);
                const vds_drive_series *a = &one.place[p].mode[m].series[k];
                const vds_drive_series *b = &part.place[p].mode[m].series[k];
                assert_int_equal(a->n_rows, b->n_rows);
                if (a->n_rows)
                    assert_memory_equal(a->data, b->data, a->n_rows * a->n_cols * sizeof(double));
            }
    vds_study_drive_free(&one);
}

/* The vehicle as driven: the preset's own dynamics and no motor limits; a file without
 * dynamics gets the reference values (I_z = m (l^2 + B^2) / 12), named; motor limits seen; no
 * geometry: unavailable with the reason, and not an error. */
static void the_vehicle_as_driven(void **state)
{
    (void)state;
    assert_int_equal(part.filled, 0u);
    assert_false(part.motor_limited);
    assert_close(part.V_a_star_m_s, 4.4705, 1e-9); /* the preset's V_a* */
    vds_study_drive_config c = config();
    c.distance_m = 2.0;
    c.own_terrain = 0;
    vds_vehicle_spec v = veh;
    v.dynamics.h_cg_m = 0.0;
    v.dynamics.yaw_inertia_kg_m2 = NAN;
    v.dynamics.sigma_y_m = 0.0;
    char err[VDS_ERRMSG_LEN];
    vds_study_drive d;
    assert_int_equal(vds_study_drive_run(&v, NULL, &c, &d, err), VDS_OK);
    assert_true(d.available);
    unsigned want = 0;
    for (size_t k = 0; k < VDS_STUDY_DRIVE_N_DYNAMICS; ++k) {
        const char *f = vds_study_drive_dynamics_field(k);
        if (!strcmp(f, "h_cg_m") || !strcmp(f, "yaw_inertia_kg_m2") || !strcmp(f, "sigma_y_m"))
            want |= 1u << k;
    }
    assert_null(vds_study_drive_dynamics_field(VDS_STUDY_DRIVE_N_DYNAMICS));
    assert_int_equal(d.filled, want);
    assert_close(d.vehicle.dynamics.h_cg_m, 1.1, 0.0);
    assert_close(d.vehicle.dynamics.sigma_y_m, 0.6, 0.0);
    const double l = v.geometry.wheelbase_m, B = v.geometry.tread_m;
    assert_close(d.vehicle.dynamics.yaw_inertia_kg_m2, v.mass_kg * (l * l + B * B) / 12.0, 1e-9);
    assert_int_equal(d.n_places, 2);
    vds_study_drive_free(&d);
    assert_int_equal(vds_vehicle_preset("paper-4x4-ev", &v), VDS_OK);
    assert_int_equal(vds_study_drive_run(&v, NULL, &c, &d, err), VDS_OK);
    assert_true(d.motor_limited);
    vds_study_drive_free(&d);
    char path[512];
    snprintf(path, sizeof path, "%s/data/paper-2x-axle.json", VDS_SOURCE_DIR);
    assert_int_equal(vds_vehicle_read_file(path, &v, err), VDS_OK);
    assert_int_equal(vds_study_drive_run(&v, NULL, &c, &d, err), VDS_OK);
    assert_false(d.available);
    assert_non_null(strstr(d.why, "geometry.tread_m"));
    assert_int_equal(d.n_places, 0);
    assert_null(d.place);
    vds_study_drive_free(&d);
}

static void disabled_and_invalid(void **state)
{
    (void)state;
    char err[VDS_ERRMSG_LEN];
    vds_study_drive d;
    vds_study_drive_config c = config();
    c.enabled = 0;
    assert_int_equal(vds_study_drive_run(&veh, NULL, &c, &d, err), VDS_OK);
    assert_false(d.available);
    assert_false(d.config.enabled);
    assert_string_equal(d.why, "");
    assert_int_equal(d.n_places, 0);
    vds_study_drive_free(&d);
    c = config();
    c.distance_m = 0.0;
    assert_int_equal(vds_study_drive_run(&veh, &mud, &c, &d, err), VDS_ERR_CONFIG);
    assert_non_null(strstr(err, "distance"));
    assert_null(d.place); /* nothing to free after a failure */
    c = config();
    c.circle_radius_m = 1.0;
    assert_int_equal(vds_study_drive_run(&veh, &mud, &c, &d, err), VDS_ERR_CONFIG);
    assert_non_null(strstr(err, "circle radius"));
    c = config();
    c.series_every_s = 0.5 * c.dt_s;
    assert_int_equal(vds_study_drive_run(&veh, &mud, &c, &d, err), VDS_ERR_CONFIG);
    c = config();
    assert_int_equal(vds_study_drive_run(&veh, NULL, &c, &d, err), VDS_ERR_INVALID);
    assert_int_equal(vds_study_drive_run(NULL, &mud, &c, &d, err), VDS_ERR_INVALID);
    assert_int_equal(vds_study_drive_run(&veh, &mud, &c, NULL, err), VDS_ERR_INVALID);
    vds_study_drive_free(NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_number_is_a_run_of_vds_drive),
        cmocka_unit_test(modes_hold_what_they_say),
        cmocka_unit_test(series_are_the_figures_and_only_those),
        cmocka_unit_test(the_thread_count_changes_nothing),
        cmocka_unit_test(the_vehicle_as_driven),
        cmocka_unit_test(disabled_and_invalid),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
