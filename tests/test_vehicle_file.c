/* Vehicle files: the shipped file equals the built-in preset; every kind of bad input gets a
 * message naming the source, the field, the value and what is allowed. */
#include "test_util.h"

#include <string.h>

#include "vds/vehicle_file.h"

static void file_equals_preset(const char *path, const char *preset)
{
    vds_vehicle_spec f, p;
    char err[VDS_ERRMSG_LEN];
    assert_int_equal(vds_vehicle_read_file(path, &f, err), VDS_OK);
    assert_int_equal(vds_vehicle_preset(preset, &p), VDS_OK);
    assert_int_equal(f.model.n, p.model.n);
    assert_close(f.model.u_fd, p.model.u_fd, 0.0);
    assert_close(f.model.F_sum_N, p.model.F_sum_N, 0.0);
    /* the preset's omega_0 is a constant expression; the file's is computed by the model */
    assert_close(f.model.omega0_rad_s, p.model.omega0_rad_s, 0.0);
    assert_close(f.mass_kg, p.mass_kg, 0.0);
    assert_memory_equal(&f.geometry, &p.geometry, sizeof f.geometry);
    assert_memory_equal(&f.dynamics, &p.dynamics, sizeof f.dynamics);
    for (size_t i = 0; i < p.model.n; ++i) {
        assert_memory_equal(&f.model.wheel[i], &p.model.wheel[i], sizeof(vds_wheel));
        assert_memory_equal(&f.info[i], &p.info[i], sizeof f.info[i]);
    }
    /* and the whole struct, padding and unused wheels included */
    assert_memory_equal(&f, &p, sizeof f);
}

static void shipped_files_equal_presets(void **state)
{
    (void)state;
    file_equals_preset(VDS_SOURCE_DIR "/data/paper-4x4.json", "paper-4x4");
    file_equals_preset(VDS_SOURCE_DIR "/data/paper-4x4-ev.json", "paper-4x4-ev");
    vds_vehicle_spec p;
    assert_int_equal(vds_vehicle_preset("no-such", &p), VDS_ERR_UNKNOWN_NAME);
    assert_int_equal(vds_vehicle_preset(NULL, &p), VDS_ERR_INVALID);
    assert_int_equal(vds_vehicle_preset("paper-4x4", NULL), VDS_ERR_INVALID);
}

static const char *const good =
    "{\"name\":\"t\",\"mass_kg\":2000,\"u_fd\":4,\"omega_0_rad_s\":30,"
    "\"resistance\":{\"F_sum_N\":1500},"
    "\"wheels\":[{\"name\":\"a\",\"axle\":1,\"side\":\"center\",\"R_z_N\":9000,\"r0_m\":0.4,"
    "\"K_x_N\":1e5,\"mu_px\":0.6,\"k\":5},"
    "{\"name\":\"b\",\"axle\":2,\"side\":\"center\",\"R_z_N\":9000,\"r0_m\":0.4,"
    "\"K_x_N\":1e5,\"mu_px\":0.6,\"k\":5,\"motor\":{\"T_max_N_m\":800}}]}";

/* Replaces the first occurrence of `from` in `good` by `to` and parses the result. */
static vds_status parse_edit(const char *from, const char *to, char *err)
{
    char text[2048];
    const char *at = strstr(good, from);
    assert_non_null(at);
    const size_t head = (size_t)(at - good);
    snprintf(text, sizeof text, "%.*s%s%s", (int)head, good, to, at + strlen(from));
    vds_vehicle_spec spec;
    return vds_vehicle_parse(text, "cars/t.json", &spec, err);
}

static void expect_error(const char *from, const char *to, const char *needle1,
                         const char *needle2)
{
    char err[VDS_ERRMSG_LEN];
    assert_int_equal(parse_edit(from, to, err), VDS_ERR_INPUT);
    if (!strstr(err, "cars/t.json") || !strstr(err, needle1) || (needle2 && !strstr(err, needle2)))
        fail_msg("message \"%s\" lacks \"%s\" / \"%s\"", err, needle1, needle2 ? needle2 : "");
}

static void good_file_parses(void **state)
{
    (void)state;
    vds_vehicle_spec spec;
    char err[VDS_ERRMSG_LEN];
    assert_int_equal(vds_vehicle_parse(good, "t", &spec, err), VDS_OK);
    assert_int_equal(spec.model.n, 2);
    assert_close(spec.info[1].T_max_N_m, 800.0, 0.0);
    assert_true(isinf(spec.info[0].T_max_N_m));
    assert_close(spec.V_a_star_m_s, 30.0 * 0.4 / 4.0, 1e-15);
}

/* The sensors section: given keys read, the others at their defaults; bad ones named. */
static void sensors_section(void **state)
{
    (void)state;
    char text[2048], err[VDS_ERRMSG_LEN];
    const char *at = strstr(good, "\"wheels\"");
    assert_non_null(at);
    snprintf(text, sizeof text, "%.*s\"sensors\":{\"encoder_counts_per_rev\":2048,"
             "\"ground_latency_s\":0.05},%s", (int)(at - good), good, at);
    vds_vehicle_spec spec;
    assert_int_equal(vds_vehicle_parse(text, "t", &spec, err), VDS_OK);
    const vds_sensors d = vds_sensors_default();
    assert_close(spec.sensors.encoder_counts_per_rev, 2048.0, 0.0);
    assert_close(spec.sensors.ground_latency_s, 0.05, 0.0);
    assert_close(spec.sensors.imu_accel_noise_m_s2, d.imu_accel_noise_m_s2, 0.0);
    assert_close(spec.sensors.ground_rate_hz, d.ground_rate_hz, 0.0);
    assert_int_equal(vds_vehicle_parse(good, "t", &spec, err), VDS_OK); /* no section: defaults */
    assert_memory_equal(&spec.sensors, &d, sizeof d);
    expect_error("\"wheels\"", "\"sensors\":{\"encoder_rate_hz\":0},\"wheels\"",
                 "sensors.encoder_rate_hz", "out of range");
    expect_error("\"wheels\"", "\"sensors\":{\"lidar\":1},\"wheels\"", "sensors.lidar",
                 "unknown key");
    expect_error("\"wheels\"", "\"sensors\":[1],\"wheels\"", "sensors", "object");
    expect_error("\"wheels\"", "\"sensors\":{\"torque_noise_rel\":\"low\"},\"wheels\"",
                 "sensors.torque_noise_rel", "a number is required");
}

static void bad_values_are_named(void **state)
{
    (void)state;
    expect_error("\"mu_px\":0.6", "\"mu_px\":-0.6", "wheels[0].mu_px", "-0.6");
    expect_error("\"mu_px\":0.6", "\"mu_px\":\"high\"", "wheels[0].mu_px", "a number is required");
    expect_error("\"mass_kg\":2000,", "", "mass_kg", "missing");
    expect_error("\"k\":5}", "\"k\":5,\"colour\":1}", "wheels[0].colour", "unknown key");
    expect_error("\"side\":\"center\"", "\"side\":\"up\"", "wheels[0].side", "\"left\"");
    expect_error("\"axle\":1", "\"axle\":1.5", "wheels[0].axle", "whole number");
    expect_error("\"name\":\"b\"", "\"name\":\"a\"", "wheels[1].name", "unique");
    expect_error("\"omega_0_rad_s\":30", "\"omega_0_rad_s\":30,\"V_a_star_m_s\":3",
                 "V_a_star_m_s", "exactly one");
    expect_error("{\"F_sum_N\":1500}", "{\"F_sum_N\":1500,\"grade_deg\":2}", "resistance", "one of");
    expect_error("{\"F_sum_N\":1500}", "{}", "resistance", "empty");
    expect_error("\"motor\":{\"T_max_N_m\":800}", "\"motor\":{\"T_max_N_m\":0}",
                 "wheels[1].motor.T_max_N_m", "out of range");
    expect_error("\"u_fd\":4", "\"u_fd\":1e999", "(field 'u_fd')", "overflows to infinity");
    expect_error("\"u_fd\":4", "\"u_fd\":1e-5", "field 'u_fd': value 1e-5 is out of range",
                 "allowed: 0.01 <= value <= 1000");
    expect_error("\"k\":5}", "\"k\":5", "not valid JSON", NULL);
}

static void wheel_count_is_checked(void **state)
{
    (void)state;
    char err[VDS_ERRMSG_LEN];
    vds_vehicle_spec spec;
    const char *one = "{\"mass_kg\":1,\"u_fd\":4,\"omega_0_rad_s\":30,\"resistance\":{\"F_sum_N\":1},"
                      "\"wheels\":[{\"name\":\"a\",\"axle\":1,\"side\":\"center\",\"R_z_N\":9000,"
                      "\"r0_m\":0.4,\"K_x_N\":1e5,\"mu_px\":0.6,\"k\":5}]}";
    assert_int_equal(vds_vehicle_parse(one, "one.json", &spec, err), VDS_ERR_INPUT);
    assert_non_null(strstr(err, "has 1 wheels; allowed: 2 to 16"));
    assert_int_equal(vds_vehicle_parse("[1,2]", "arr.json", &spec, err), VDS_ERR_INPUT);
    assert_non_null(strstr(err, "must be a JSON object"));
    assert_int_equal(vds_vehicle_read_file("/nonexistent/v.json", &spec, err), VDS_ERR_IO);
    assert_non_null(
        strstr(err, "/nonexistent/v.json: cannot open the file: No such file or directory"));
}

static void resistance_from_parts(void **state)
{
    (void)state;
    char err[VDS_ERRMSG_LEN];
    char text[2048];
    const char *at = strstr(good, "{\"F_sum_N\":1500}");
    snprintf(text, sizeof text, "%.*s%s%s", (int)(at - good),
             good, "{\"rolling_resistance_coefficient\":0.05,\"drawbar_pull_N\":300}",
             at + strlen("{\"F_sum_N\":1500}"));
    vds_vehicle_spec spec;
    assert_int_equal(vds_vehicle_parse(text, "t", &spec, err), VDS_OK);
    assert_true(spec.resistance_from_parts);
    assert_close(spec.model.F_sum_N, 0.05 * 18000.0 + 300.0, 1e-9);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(shipped_files_equal_presets),
        cmocka_unit_test(good_file_parses),
        cmocka_unit_test(bad_values_are_named),
        cmocka_unit_test(sensors_section),
        cmocka_unit_test(wheel_count_is_checked),
        cmocka_unit_test(resistance_from_parts),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
