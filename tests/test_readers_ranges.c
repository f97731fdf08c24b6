/* Property test of the documented ranges of vehicle and terrain files. For every numeric field:
 * at each bound, just outside each bound (the next double), at the smallest denormal, at
 * DBL_MAX and its negative, at -0 and 0. Inside the range the file must be read and the model
 * (vds_evaluate at u_i = u_fd, the open differential, the optimizer) must return VDS_OK with
 * every number finite, or a physical status; outside it the file must be refused with a message
 * naming the field and the value. The ranges come from the docs' tables (each row is looked up),
 * so code, docs and test cannot drift apart. Then random corners: every field at once at a bound. */
#include "test_util.h"

#include <cjson/cJSON.h>
#include <float.h>
#include <stdlib.h>

#include "vds/driveline.h"
#include "vds/optimize.h"
#include "vds/terrain.h"
#include "vds/terrain_file.h"
#include "vds/vehicle_file.h"

/* ---- checks of results ----------------------------------------------------------------------- */

static int finite_state(const vds_state *s)
{
    const double head[] = {s->r_a0_m, s->r_a0_star_m, s->s_da, s->V_a_m_s, s->V_a_star_m_s,
                           s->V_x_m_s, s->eta_vmp, s->eta_vmp_eq30, s->s_dv, s->residual_N};
    for (size_t k = 0; k < sizeof head / sizeof head[0]; ++k)
        if (!isfinite(head[k]))
            return 0;
    for (size_t i = 0; i < s->n && i < VDS_MAX_WHEELS; ++i) {
        const double w[] = {s->u[i],          s->m_H[i],         s->s[i],
                            s->F_x_N[i],      s->torque_N_m[i],  s->omega_rad_s[i],
                            s->V_t_m_s[i],    s->power_W[i]};
        for (size_t k = 0; k < sizeof w / sizeof w[0]; ++k)
            if (!isfinite(w[k]))
                return 0;
    }
    return 1;
}

/* VDS_OK with every number finite, or a physical status (> 0); never an error or NaN. */
static void check_result(vds_status st, const vds_state *s, const char *what, const char *text)
{
    if (st == VDS_OK && !finite_state(s))
        fail_msg("%s: VDS_OK with a non-finite number (eta %g, V_x %g) for %s", what, s->eta_vmp,
                 s->V_x_m_s, text);
    if (st < 0)
        fail_msg("%s: status %s for %s", what, vds_status_name(st), text);
}

static int optimize_calls;

/* The model at u_fd, the open differential and (when asked) the optimizer on a vehicle. */
static void check_vehicle(const vds_vehicle *veh, int optimize, const char *text)
{
    double u[VDS_MAX_WHEELS];
    for (size_t i = 0; i < veh->n; ++i)
        u[i] = veh->u_fd;
    vds_state s;
    check_result(vds_evaluate(veh, u, NULL, &s), &s, "vds_evaluate", text);
    check_result(vds_open_differential(veh, &s), &s, "vds_open_differential", text);
    if (!optimize)
        return;
    static vds_opt_result r;
    vds_opt_problem p;
    vds_opt_problem_default(veh, VDS_NORM_RATIO_SUM, &p);
    const vds_status st = vds_optimize(veh, &p, NULL, &r);
    ++optimize_calls;
    check_result(st, &r.state, "vds_optimize (ratio-sum)", text);
    if (st == VDS_OK && !isfinite(r.log_lambda) && r.log_lambda != -HUGE_VAL)
        fail_msg("vds_optimize: log_lambda %g for %s", r.log_lambda, text);
}

/* ---- files from a base with one field set ---------------------------------------------------- */

#define SENTINEL 123456789.125
#define SENTINEL_TEXT "123456789.125"

/* Sets every number at path ("a.b[2].c", "wheels[*].k") below node to SENTINEL; 0 if the path
 * is not there. */
static int set_path(cJSON *node, const char *path)
{
    char head[64];
    size_t n = strcspn(path, ".[");
    assert_true(n < sizeof head);
    memcpy(head, path, n);
    head[n] = '\0';
    cJSON *item = cJSON_GetObjectItemCaseSensitive(node, head);
    if (!item)
        return 0;
    const char *rest = path + n;
    if (*rest == '[') {
        const int all = rest[1] == '*';
        const int index = all ? 0 : atoi(rest + 1);
        rest = strchr(rest, ']') + 1;
        for (int k = 0; k < cJSON_GetArraySize(item); ++k) {
            if (!all && k != index)
                continue;
            cJSON *e = cJSON_GetArrayItem(item, k);
            if (*rest == '.') {
                if (!set_path(e, rest + 1))
                    return 0;
            } else {
                cJSON_SetNumberValue(e, SENTINEL);
            }
        }
        return 1;
    }
    if (*rest == '.')
        return set_path(item, rest + 1);
    assert_true(cJSON_IsNumber(item));
    cJSON_SetNumberValue(item, SENTINEL);
    return 1;
}

/* base with the number(s) at path written as x (17 digits, or -0); malloc'd. */
static char *file_with(const char *base, const char *path, double x)
{
    cJSON *root = cJSON_Parse(base);
    assert_non_null(root);
    assert_true(set_path(root, path));
    char *printed = cJSON_PrintUnformatted(root);
    cJSON_Delete(root);
    char num[40];
    if (x == 0.0 && signbit(x))
        snprintf(num, sizeof num, "-0");
    else
        snprintf(num, sizeof num, "%.17g", x);
    char *out = malloc(strlen(printed) * 3 + 64);
    assert_non_null(out);
    out[0] = '\0';
    const char *p = printed, *hit;
    while ((hit = strstr(p, SENTINEL_TEXT)) != NULL) {
        strncat(out, p, (size_t)(hit - p));
        strcat(out, num);
        p = hit + strlen(SENTINEL_TEXT);
    }
    strcat(out, p);
    free(printed);
    return out;
}

/* The message names field (the first index for "[*]") and the value x; returns 1 if so. */
static int names_field_and_value(const char *err, const char *source, const char *path, double x)
{
    char field[128], want[200];
    snprintf(field, sizeof field, "%s", path);
    char *star = strstr(field, "[*]");
    if (star)
        star[1] = '0';
    snprintf(want, sizeof want, "%s: field '%s': value ", source, field);
    const char *v = strstr(err, want);
    if (!v || !strstr(err, "allowed: "))
        return 0;
    char *end;
    const double shown = strtod(v + strlen(want), &end);
    return end != v + strlen(want) && shown == x;
}

/* The docs' row of key holds the range text. */
static void docs_row_has(const char *doc_file, const char *key, const char *range)
{
    static char buf[65536];
    FILE *f = fopen(doc_file, "rb");
    assert_non_null(f);
    const size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    char cell[128];
    snprintf(cell, sizeof cell, "| `%s` |", key);
    const char *row = strstr(buf, cell);
    if (!row)
        fail_msg("%s has no table row %s", doc_file, cell);
    const char *eol = strchr(row, '\n');
    const char *hit = strstr(row, range);
    if (!hit || (eol && hit > eol))
        fail_msg("%s: the row of `%s` does not give the range \"%s\"", doc_file, key, range);
}

/* ---- vehicle fields -------------------------------------------------------------------------- */

/* A full vehicle: F_sum given, motors, geometry, dynamics. */
static const char *const v_total =
    "{\"name\":\"r\",\"mass_kg\":8663,\"g_m_s2\":9.81,\"u_fd\":4.3,\"V_a_star_m_s\":4.4705,"
    "\"resistance\":{\"F_sum_N\":13828.239},"
    "\"geometry\":{\"tread_m\":2,\"wheelbase_m\":3.9,\"cornering_stiffness_N_rad\":179000},"
    "\"dynamics\":{\"h_cg_m\":1.1,\"yaw_inertia_kg_m2\":14000,\"wheel_inertia_kg_m2\":12,"
    "\"sigma_x_m\":0.4,\"sigma_y_m\":0.6,\"motor_time_constant_s\":0.005,\"torque_bias_ratio\":2.5},"
    "\"wheels\":["
    "{\"name\":\"FL\",\"axle\":1,\"side\":\"left\",\"R_z_N\":16364.274,\"r0_m\":0.5037457,"
    "\"K_x_N\":2.9e5,\"mu_px\":0.5,\"k\":4.8,"
    "\"motor\":{\"T_max_N_m\":4000,\"omega_max_rad_s\":60,\"P_max_W\":60000}},"
    "{\"name\":\"FR\",\"axle\":1,\"side\":\"right\",\"R_z_N\":16364.274,\"r0_m\":0.5037457,"
    "\"K_x_N\":2.9e5,\"mu_px\":0.5,\"k\":4.8,"
    "\"motor\":{\"T_max_N_m\":4000,\"omega_max_rad_s\":60,\"P_max_W\":60000}},"
    "{\"name\":\"RL\",\"axle\":2,\"side\":\"left\",\"R_z_N\":26127.741,\"r0_m\":0.5,"
    "\"K_x_N\":2.9e5,\"mu_px\":0.5,\"k\":4.8,"
    "\"motor\":{\"T_max_N_m\":4000,\"omega_max_rad_s\":60,\"P_max_W\":60000}},"
    "{\"name\":\"RR\",\"axle\":2,\"side\":\"right\",\"R_z_N\":26127.741,\"r0_m\":0.5,"
    "\"K_x_N\":2.9e5,\"mu_px\":0.5,\"k\":4.8,"
    "\"motor\":{\"T_max_N_m\":4000,\"omega_max_rad_s\":60,\"P_max_W\":60000}}]}";

/* Variants of v_total: the resistance from its parts (all 0, so that one part at a bound stays
 * within the total's range), omega_0 instead of V_a*, axle positions instead of a wheelbase. */
static char v_parts[4096], v_omega[4096], v_axle_x[4096];

static void replace_into(char *out, size_t cap, const char *from, const char *to)
{
    const char *at = strstr(v_total, from);
    assert_non_null(at);
    snprintf(out, cap, "%.*s%s%s", (int)(at - v_total), v_total, to, at + strlen(from));
}

static int make_variants(void **state)
{
    (void)state;
    replace_into(v_parts, sizeof v_parts, "{\"F_sum_N\":13828.239}",
                 "{\"rolling_resistance_coefficient\":0,\"drawbar_pull_N\":0,"
                 "\"acceleration_m_s2\":0,\"air_drag_N\":0,\"grade_deg\":0}");
    replace_into(v_omega, sizeof v_omega, "\"V_a_star_m_s\":4.4705", "\"omega_0_rad_s\":38.2");
    replace_into(v_axle_x, sizeof v_axle_x, "\"wheelbase_m\":3.9", "\"axle_x_m\":[0,3.9]");
    return 0;
}

typedef struct {
    int base;          /* 0 v_total, 1 v_parts, 2 v_omega, 3 v_axle_x */
    const char *path;  /* in the file */
    const char *doc;   /* the key in docs/vehicle-file.md's tables */
    const char *range; /* "LO to HI" as the docs write it */
    int lo_open, hi_open, whole;
} field;

static const field vehicle_fields[] = {
    {0, "mass_kg", "mass_kg", "1 to 1e7", 0, 0, 0},
    {0, "g_m_s2", "g_m_s2", "0.1 to 100", 0, 0, 0},
    {0, "u_fd", "u_fd", "0.01 to 1000", 0, 0, 0},
    {0, "V_a_star_m_s", "V_a_star_m_s", "0.001 to 1000", 0, 0, 0},
    {2, "omega_0_rad_s", "omega_0_rad_s", "0.001 to 1e5", 0, 0, 0},
    {0, "resistance.F_sum_N", "resistance.F_sum_N", "-1e9 to 1e9", 0, 0, 0},
    {1, "resistance.rolling_resistance_coefficient", "resistance.rolling_resistance_coefficient",
     "0 to 1", 0, 0, 0},
    {1, "resistance.drawbar_pull_N", "resistance.drawbar_pull_N", "-1e9 to 1e9", 0, 0, 0},
    {1, "resistance.acceleration_m_s2", "resistance.acceleration_m_s2", "-100 to 100", 0, 0, 0},
    {1, "resistance.air_drag_N", "resistance.air_drag_N", "0 to 1e9", 0, 0, 0},
    {1, "resistance.grade_deg", "resistance.grade_deg", "-90 to 90", 1, 1, 0},
    {0, "geometry.tread_m", "geometry.tread_m", "0.1 to 20", 0, 0, 0},
    {0, "geometry.wheelbase_m", "geometry.wheelbase_m", "0.1 to 50", 0, 0, 0},
    {0, "geometry.cornering_stiffness_N_rad", "geometry.cornering_stiffness_N_rad", "1 to 1e8", 0,
     0, 0},
    {3, "geometry.axle_x_m[1]", "geometry.axle_x_m", "0.1 to 50", 0, 0, 0},
    {0, "dynamics.h_cg_m", "dynamics.h_cg_m", "0.01 to 20", 0, 0, 0},
    {0, "dynamics.yaw_inertia_kg_m2", "dynamics.yaw_inertia_kg_m2", "0.001 to 1e9", 0, 0, 0},
    {0, "dynamics.wheel_inertia_kg_m2", "dynamics.wheel_inertia_kg_m2", "0.0001 to 1e5", 0, 0, 0},
    {0, "dynamics.sigma_x_m", "dynamics.sigma_x_m", "0.001 to 100", 0, 0, 0},
    {0, "dynamics.sigma_y_m", "dynamics.sigma_y_m", "0.001 to 100", 0, 0, 0},
    {0, "dynamics.motor_time_constant_s", "dynamics.motor_time_constant_s", "1e-5 to 10", 0, 0, 0},
    {0, "dynamics.torque_bias_ratio", "dynamics.torque_bias_ratio", "1 to 100", 0, 0, 0},
    {0, "wheels[*].axle", "wheels[].axle", "1 to 16", 0, 0, 1},
    {0, "wheels[*].R_z_N", "wheels[].R_z_N", "1 to 1e8", 0, 0, 0},
    {0, "wheels[0].R_z_N", "wheels[].R_z_N", "1 to 1e8", 0, 0, 0},
    {0, "wheels[*].r0_m", "wheels[].r0_m", "0.01 to 10", 0, 0, 0},
    {0, "wheels[0].r0_m", "wheels[].r0_m", "0.01 to 10", 0, 0, 0},
    {0, "wheels[*].K_x_N", "wheels[].K_x_N", "1 to 1e10", 0, 0, 0},
    {0, "wheels[3].K_x_N", "wheels[].K_x_N", "1 to 1e10", 0, 0, 0},
    {0, "wheels[*].mu_px", "wheels[].mu_px", "0.001 to 5", 0, 0, 0},
    {0, "wheels[0].mu_px", "wheels[].mu_px", "0.001 to 5", 0, 0, 0},
    {0, "wheels[*].k", "wheels[].k", "0.01 to 1000", 0, 0, 0},
    {0, "wheels[0].k", "wheels[].k", "0.01 to 1000", 0, 0, 0},
    {0, "wheels[*].motor.T_max_N_m", "wheels[].motor.T_max_N_m", "0.01 to 1e7", 0, 0, 0},
    {0, "wheels[*].motor.omega_max_rad_s", "wheels[].motor.omega_max_rad_s", "0.001 to 1e5", 0, 0,
     0},
    {0, "wheels[*].motor.P_max_W", "wheels[].motor.P_max_W", "1 to 1e9", 0, 0, 0},
};

static const char *vehicle_base(int b)
{
    const char *const bases[] = {v_total, v_parts, v_omega, v_axle_x};
    return bases[b];
}

static void range_of(const field *f, double *lo, double *hi)
{
    char *end;
    *lo = strtod(f->range, &end);
    assert_true(strncmp(end, " to ", 4) == 0);
    *hi = strtod(end + 4, NULL);
}

static int inside(const field *f, double x)
{
    double lo, hi;
    range_of(f, &lo, &hi);
    return (f->lo_open ? x > lo : x >= lo) && (f->hi_open ? x < hi : x <= hi) &&
           (!f->whole || x == floor(x));
}

/* The values every field is tried at. */
static size_t probe_values(const field *f, double *v)
{
    double lo, hi;
    range_of(f, &lo, &hi);
    size_t n = 0;
    v[n++] = lo;
    v[n++] = hi;
    v[n++] = nextafter(lo, -HUGE_VAL);
    v[n++] = nextafter(lo, HUGE_VAL);
    v[n++] = nextafter(hi, -HUGE_VAL);
    v[n++] = nextafter(hi, HUGE_VAL);
    v[n++] = 4.9406564584124654e-324; /* the smallest denormal */
    v[n++] = -4.9406564584124654e-324;
    v[n++] = 2.2250738585072009e-308; /* the largest denormal */
    v[n++] = DBL_MAX;
    v[n++] = -DBL_MAX;
    v[n++] = 0.0;
    v[n++] = -0.0;
    v[n++] = sqrt(fabs(lo) * fabs(hi)) * (lo < 0.0 ? -1.0 : 1.0); /* the geometric middle */
    return n;
}

static void vehicle_ranges_hold(void **state)
{
    (void)state;
    size_t accepted = 0, refused = 0;
    for (size_t k = 0; k < sizeof vehicle_fields / sizeof vehicle_fields[0]; ++k) {
        const field *f = &vehicle_fields[k];
        docs_row_has(VDS_SOURCE_DIR "/docs/vehicle-file.md", f->doc, f->range);
        double v[16];
        const size_t nv = probe_values(f, v);
        for (size_t j = 0; j < nv; ++j) {
            char *text = file_with(vehicle_base(f->base), f->path, v[j]);
            vds_vehicle_spec spec;
            char err[VDS_ERRMSG_LEN];
            const vds_status st = vds_vehicle_parse(text, "cars/r.json", &spec, err);
            if (inside(f, v[j])) {
                if (st != VDS_OK)
                    fail_msg("%s = %.17g is inside %s but refused: %s", f->path, v[j], f->range,
                             err);
                assert_int_equal(vds_vehicle_spec_check(&spec), VDS_OK);
                check_vehicle(&spec.model, 1, text);
                ++accepted;
            } else {
                if (st != VDS_ERR_INPUT)
                    fail_msg("%s = %.17g is outside %s but read (status %d)", f->path, v[j],
                             f->range, st);
                if (!f->whole && !names_field_and_value(err, "cars/r.json", f->path, v[j]))
                    fail_msg("%s = %.17g: the message \"%s\" does not name the field and value",
                             f->path, v[j], err);
                if (f->whole && !strstr(err, "field 'wheels[0].axle': value "))
                    fail_msg("axle %.17g: message \"%s\"", v[j], err);
                ++refused;
            }
            free(text);
        }
    }
    printf("vehicle fields: %zu files read and evaluated, %zu refused, %d optimizer calls\n",
           accepted, refused, optimize_calls);
}

/* Every field at a bound at once (random choices of lower, upper or the base value). A file can
 * then break a cross-field rule (the Eq. (2) parts add up to more than 1e9 N): it must be refused
 * with a field named. Whatever is read evaluates to finite numbers. */
static void vehicle_corners_are_finite(void **state)
{
    (void)state;
    uint64_t rng = 0x5eed5eedULL;
    size_t read = 0, refused = 0, ok = 0;
    for (int draw = 0; draw < 1500; ++draw) {
        const int b = draw % 4;
        cJSON *root = cJSON_Parse(vehicle_base(b));
        for (size_t k = 0; k < sizeof vehicle_fields / sizeof vehicle_fields[0]; ++k) {
            const field *f = &vehicle_fields[k];
            if ((f->base != 0 && f->base != b) || f->whole)
                continue;
            double lo, hi;
            range_of(f, &lo, &hi);
            const double r = test_uniform(&rng, 0.0, 1.0);
            if (r > 2.0 / 3.0)
                continue; /* the base value */
            double x = r < 1.0 / 3.0 ? lo : hi;
            if ((x == lo && f->lo_open) || (x == hi && f->hi_open))
                x = nextafter(x, x == lo ? hi : lo);
            /* set through the sentinel, then substitute */
            if (!set_path(root, f->path))
                continue; /* not in this base (F_sum_N in the parts variant, ...) */
            char *printed = cJSON_PrintUnformatted(root);
            cJSON_Delete(root);
            char num[40];
            snprintf(num, sizeof num, "%.17g", x);
            char *text = malloc(strlen(printed) * 3 + 64);
            text[0] = '\0';
            const char *p = printed, *hit;
            while ((hit = strstr(p, SENTINEL_TEXT)) != NULL) {
                strncat(text, p, (size_t)(hit - p));
                strcat(text, num);
                p = hit + strlen(SENTINEL_TEXT);
            }
            strcat(text, p);
            free(printed);
            root = cJSON_Parse(text);
            free(text);
            assert_non_null(root);
        }
        char *text = cJSON_PrintUnformatted(root);
        cJSON_Delete(root);
        vds_vehicle_spec spec;
        char err[VDS_ERRMSG_LEN];
        const vds_status st = vds_vehicle_parse(text, "cars/c.json", &spec, err);
        if (st == VDS_OK) {
            ++read;
            check_vehicle(&spec.model, draw % 5 == 0, text);
            double u[VDS_MAX_WHEELS];
            for (size_t i = 0; i < spec.model.n; ++i)
                u[i] = spec.model.u_fd;
            vds_state s;
            ok += vds_evaluate(&spec.model, u, NULL, &s) == VDS_OK;
        } else {
            if (st != VDS_ERR_INPUT || !strstr(err, "cars/c.json: field '"))
                fail_msg("status %d, message \"%s\" for %s", st, err, text);
            ++refused;
        }
        cJSON_free(text);
    }
    printf("corners: %zu read (%zu move at u_fd), %zu refused by a cross-field rule\n", read, ok,
           refused);
    assert_true(read > 1000);
}

/* ---- terrain fields -------------------------------------------------------------------------- */

/* Gauss-Markov processes whose clip bounds are the quantity's range (so that the mean can go
 * anywhere in it), with patches. */
static const char *const t_random =
    "{\"name\":\"r\","
    "\"mu_px\":{\"process\":\"gauss-markov\",\"mean\":0.5,\"std\":0.1,\"correlation_length_m\":1,"
    "\"min\":0.001,\"max\":5,"
    "\"patches\":[{\"from_m\":1,\"to_m\":2,\"value\":0.1,\"wheels\":[\"FL\"]}]},"
    "\"radius_factor\":{\"process\":\"gauss-markov\",\"mean\":1,\"std\":0.01,"
    "\"correlation_length_m\":1,\"min\":0.5,\"max\":2,"
    "\"patches\":[{\"from_m\":1,\"to_m\":2,\"value\":0.9}]},"
    "\"k\":{\"process\":\"gauss-markov\",\"mean\":5,\"std\":1,\"correlation_length_m\":2,"
    "\"min\":0.01,\"max\":1000,"
    "\"patches\":[{\"from_m\":-1e9,\"to_m\":3,\"value\":8}]},"
    "\"rear_in_front_track\":true}";

/* Constant processes, and clip bounds inside the range (for min and max). */
static const char *const t_constant =
    "{\"mu_px\":{\"process\":\"constant\",\"value\":0.5},"
    "\"radius_factor\":{\"process\":\"constant\",\"value\":1},"
    "\"k\":{\"process\":\"gauss-markov\",\"mean\":5,\"std\":1,\"correlation_length_m\":2,"
    "\"min\":1,\"max\":20}}";

typedef struct {
    int base; /* 0 t_random, 1 t_constant */
    const char *path, *range;
    int lo_open, hi_open;
    const char *doc, *doc_range; /* a docs/terrain-file.md row and what it must say */
} tfield;

static const tfield terrain_fields[] = {
    {0, "mu_px.mean", "0.001 to 5", 0, 0, "mu_px", "0.001 to 5"},
    {0, "mu_px.std", "0 to 4.999", 0, 0, "std", "0 to hi - lo"},
    {0, "mu_px.correlation_length_m", "0.001 to 1e6", 0, 0, "correlation_length_m",
     "0.001 to 1e6"},
    {0, "mu_px.min", "0.001 to 0.5", 0, 0, "min", "lo to mean"},
    {0, "mu_px.max", "0.5 to 5", 0, 0, "max", "mean to hi"},
    {0, "mu_px.patches[0].value", "0.001 to 5", 0, 0, "value", "lo to hi"},
    {0, "mu_px.patches[0].from_m", "-1e9 to 2", 0, 1, "from_m", "-1e9 to 1e9"},
    {0, "mu_px.patches[0].to_m", "1 to 1e9", 1, 0, "to_m", "from_m to 1e9"},
    {0, "radius_factor.mean", "0.5 to 2", 0, 0, "radius_factor", "0.5 to 2"},
    {0, "radius_factor.std", "0 to 1.5", 0, 0, "std", "0 to hi - lo"},
    {0, "radius_factor.min", "0.5 to 1", 0, 0, "min", "lo to mean"},
    {0, "radius_factor.max", "1 to 2", 0, 0, "max", "mean to hi"},
    {0, "radius_factor.patches[0].value", "0.5 to 2", 0, 0, "value", "lo to hi"},
    {0, "k.mean", "0.01 to 1000", 0, 0, "k", "0.01 to 1000"},
    {0, "k.std", "0 to 999.99", 0, 0, "std", "0 to hi - lo"},
    {0, "k.correlation_length_m", "0.001 to 1e6", 0, 0, "correlation_length_m", "0.001 to 1e6"},
    {0, "k.patches[0].value", "0.01 to 1000", 0, 0, "value", "lo to hi"},
    {1, "mu_px.value", "0.001 to 5", 0, 0, "value", "lo to hi"},
    {1, "radius_factor.value", "0.5 to 2", 0, 0, "value", "lo to hi"},
    {1, "k.min", "0.01 to 5", 0, 0, "min", "lo to mean"},
    {1, "k.max", "5 to 1000", 0, 0, "max", "mean to hi"},
};

/* Samples the terrain on 0..6 m and evaluates the vehicle at u_fd at every point with each
 * wheel's mu, r0 (times the factor) and k from the terrain. */
static void check_terrain(const vds_terrain_spec *t, const vds_vehicle_spec *veh,
                          const char *text)
{
    vds_terrain tr;
    assert_int_equal(vds_terrain_generate(t, veh, 6.0, 0.5, 7, &tr), 0);
    const size_t np = tr.n_points;
    for (size_t j = 0; j < np; ++j) {
        vds_vehicle m = veh->model;
        for (size_t i = 0; i < m.n; ++i) {
            const double mu = tr.mu_px[i * np + j], f = tr.r_factor[i * np + j],
                         k = tr.k[i * np + j];
            if (!(mu >= 0.001 && mu <= 5.0 && f >= 0.5 && f <= 2.0 && k >= 0.01 && k <= 1000.0))
                fail_msg("terrain value out of range (mu %g, factor %g, k %g) for %s", mu, f, k,
                         text);
            m.wheel[i].traction.mu_px = mu;
            m.wheel[i].r0_m *= f;
            m.wheel[i].traction.k = k;
        }
        check_vehicle(&m, 0, text);
    }
    vds_terrain_free(&tr);
}

static void terrain_ranges_hold(void **state)
{
    (void)state;
    vds_vehicle_spec veh;
    assert_int_equal(vds_vehicle_preset("paper-4x4", &veh), VDS_OK);
    const char *const bases[] = {t_random, t_constant};
    size_t accepted = 0, refused = 0;
    for (size_t k = 0; k < sizeof terrain_fields / sizeof terrain_fields[0]; ++k) {
        const tfield *tf = &terrain_fields[k];
        docs_row_has(VDS_SOURCE_DIR "/docs/terrain-file.md", tf->doc, tf->doc_range);
        const field f = {0, tf->path, tf->doc, tf->range, tf->lo_open, tf->hi_open, 0};
        double v[16];
        const size_t nv = probe_values(&f, v);
        for (size_t j = 0; j < nv; ++j) {
            char *text = file_with(bases[tf->base], tf->path, v[j]);
            vds_terrain_spec t;
            char err[VDS_ERRMSG_LEN];
            const vds_status st = vds_terrain_parse(text, "t/r.json", &veh, &t, err);
            /* "std" upper bounds like 4.999 are hi - lo in doubles: probe around that value */
            if (inside(&f, v[j])) {
                if (st != VDS_OK)
                    fail_msg("%s = %.17g is inside %s but refused: %s", tf->path, v[j],
                             tf->range, err);
                check_terrain(&t, &veh, text);
                ++accepted;
            } else {
                if (st != VDS_ERR_INPUT)
                    fail_msg("%s = %.17g is outside %s but read", tf->path, v[j], tf->range);
                /* from_m at or above to_m is refused on to_m, the field that breaks the order */
                const char *named = strstr(tf->path, "from_m") && v[j] >= 2.0 && v[j] <= 1e9
                                        ? "mu_px.patches[0].to_m"
                                        : tf->path;
                const int ok = strcmp(named, tf->path) == 0
                                   ? names_field_and_value(err, "t/r.json", named, v[j])
                                   : strstr(err, "field 'mu_px.patches[0].to_m': value 2 ") != NULL;
                if (!ok)
                    fail_msg("%s = %.17g: the message \"%s\" does not name the field and value",
                             tf->path, v[j], err);
                ++refused;
            }
            free(text);
        }
    }
    printf("terrain fields: %zu files read, sampled and evaluated, %zu refused\n", accepted,
           refused);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(vehicle_ranges_hold),
        cmocka_unit_test(vehicle_corners_are_finite),
        cmocka_unit_test(terrain_ranges_hold),
    };
    return cmocka_run_group_tests(tests, make_variants, NULL);
}
