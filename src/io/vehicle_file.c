#include "vds/vehicle_file.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "json_read.h"

double vds_vehicle_sum_R_z(const vds_vehicle *veh)
{
    double s = 0.0;
    for (size_t i = 0; i < veh->n; ++i)
        s += veh->wheel[i].traction.R_z_N;
    return s;
}

static void spec_init(vds_vehicle_spec *spec)
{
    memset(spec, 0, sizeof *spec);
    for (size_t i = 0; i < VDS_MAX_WHEELS; ++i) {
        spec->info[i].T_max_N_m = HUGE_VAL;
        spec->info[i].omega_max_rad_s = HUGE_VAL;
        spec->info[i].P_max_W = HUGE_VAL;
    }
}

static int read_motor(jr_ctx *c, const cJSON *m, const char *path, vds_wheel_info *info)
{
    static const char *const keys[] = {"T_max_N_m", "omega_max_rad_s", "P_max_W", NULL};
    if (!cJSON_IsObject(m)) {
        jr_fail(c, path, "must be an object with keys T_max_N_m, omega_max_rad_s, P_max_W");
        return 0;
    }
    return jr_known_keys(c, m, path, keys) &&
           jr_number(c, m, path, "T_max_N_m", 0, HUGE_VAL, 0, 1, HUGE_VAL, 0, &info->T_max_N_m) &&
           jr_number(c, m, path, "omega_max_rad_s", 0, HUGE_VAL, 0, 1, HUGE_VAL, 0,
                     &info->omega_max_rad_s) &&
           jr_number(c, m, path, "P_max_W", 0, HUGE_VAL, 0, 1, HUGE_VAL, 0, &info->P_max_W);
}

static int read_wheel(jr_ctx *c, const cJSON *w, const char *path, vds_wheel *wheel,
                      vds_wheel_info *info)
{
    static const char *const keys[] = {"name",  "axle", "side", "R_z_N", "r0_m",  "K_x_N",
                                       "mu_px", "k",    "traction_law", "motor", NULL};
    if (!cJSON_IsObject(w)) {
        jr_fail(c, path, "must be an object describing one wheel");
        return 0;
    }
    double axle;
    char law[32], p[256];
    if (!jr_known_keys(c, w, path, keys) ||
        !jr_string(c, w, path, "name", 1, NULL, info->name, sizeof info->name) ||
        !jr_number(c, w, path, "axle", 1, 0, 1, 0, VDS_MAX_WHEELS, 0, &axle) ||
        !jr_string(c, w, path, "side", 1, NULL, info->side, sizeof info->side) ||
        !jr_number(c, w, path, "R_z_N", 1, 0, 0, 1, 1e8, 0, &wheel->traction.R_z_N) ||
        !jr_number(c, w, path, "r0_m", 1, 0, 0, 1, 10, 0, &wheel->r0_m) ||
        !jr_number(c, w, path, "K_x_N", 1, 0, 0, 1, 1e10, 0, &wheel->K_x_N) ||
        !jr_number(c, w, path, "mu_px", 1, 0, 0, 1, 5, 0, &wheel->traction.mu_px) ||
        !jr_number(c, w, path, "k", 1, 0, 0, 1, 1000, 0, &wheel->traction.k) ||
        !jr_string(c, w, path, "traction_law", 0, "exponential", law, sizeof law))
        return 0;
    if (axle != floor(axle)) {
        jr_path(p, sizeof p, path, "axle");
        jr_fail(c, p, "value %.17g is not a whole number; allowed: 1 to %d", axle, VDS_MAX_WHEELS);
        return 0;
    }
    info->axle = (int)axle;
    if (strcmp(info->side, "left") && strcmp(info->side, "right") && strcmp(info->side, "center")) {
        jr_path(p, sizeof p, path, "side");
        jr_fail(c, p, "value \"%s\"; allowed: \"left\", \"right\", \"center\"", info->side);
        return 0;
    }
    if (strcmp(law, "exponential") == 0) {
        wheel->traction.law = VDS_TRACTION_EXPONENTIAL;
    } else {
        jr_path(p, sizeof p, path, "traction_law");
        jr_fail(c, p, "value \"%s\"; allowed: \"exponential\"", law);
        return 0;
    }
    const cJSON *m = cJSON_GetObjectItemCaseSensitive(w, "motor");
    if (m) {
        jr_path(p, sizeof p, path, "motor");
        return read_motor(c, m, p, info);
    }
    return 1;
}

static int read_resistance(jr_ctx *c, const cJSON *r, vds_vehicle_spec *spec)
{
    static const char *const keys[] = {"F_sum_N", "rolling_resistance_coefficient",
                                       "drawbar_pull_N", "acceleration_m_s2", "air_drag_N",
                                       "grade_deg", NULL};
    if (!cJSON_IsObject(r)) {
        jr_fail(c, "resistance", "must be an object: {\"F_sum_N\": ...} or the parts of Eq. (2)");
        return 0;
    }
    if (!jr_known_keys(c, r, "resistance", keys))
        return 0;
    const int has_total = cJSON_GetObjectItemCaseSensitive(r, "F_sum_N") != NULL;
    int parts = 0;
    for (int i = 1; keys[i]; ++i)
        parts += cJSON_GetObjectItemCaseSensitive(r, keys[i]) != NULL;
    if (has_total && parts) {
        jr_fail(c, "resistance", "gives both F_sum_N and parts of Eq. (2); allowed: one of the two");
        return 0;
    }
    if (has_total)
        return jr_number(c, r, "resistance", "F_sum_N", 1, 0, -1e9, 0, 1e9, 0,
                         &spec->model.F_sum_N);
    if (!parts) {
        jr_fail(c, "resistance", "is empty; give F_sum_N or the parts of Eq. (2)");
        return 0;
    }
    vds_resistance *res = &spec->resistance;
    spec->resistance_from_parts = 1;
    return jr_number(c, r, "resistance", "rolling_resistance_coefficient", 0, 0, 0, 0, 1, 0,
                     &res->rolling_resistance_coefficient) &&
           jr_number(c, r, "resistance", "drawbar_pull_N", 0, 0, -1e9, 0, 1e9, 0,
                     &res->drawbar_pull_N) &&
           jr_number(c, r, "resistance", "acceleration_m_s2", 0, 0, -100, 0, 100, 0,
                     &res->acceleration_m_s2) &&
           jr_number(c, r, "resistance", "air_drag_N", 0, 0, 0, 0, 1e9, 0, &res->air_drag_N) &&
           jr_number(c, r, "resistance", "grade_deg", 0, 0, -90, 1, 90, 1, &res->grade_deg);
}

static int read_geometry(jr_ctx *c, const cJSON *g, vds_vehicle_spec *spec)
{
    static const char *const keys[] = {"tread_m", "wheelbase_m", "cornering_stiffness_N_rad",
                                       NULL};
    if (!cJSON_IsObject(g)) {
        jr_fail(c, "geometry", "must be an object with tread_m, wheelbase_m, cornering_stiffness_N_rad");
        return 0;
    }
    return jr_known_keys(c, g, "geometry", keys) &&
           jr_number(c, g, "geometry", "tread_m", 1, 0, 0, 1, 20, 0, &spec->tread_m) &&
           jr_number(c, g, "geometry", "wheelbase_m", 1, 0, 0, 1, 50, 0, &spec->wheelbase_m) &&
           jr_number(c, g, "geometry", "cornering_stiffness_N_rad", 1, 0, 0, 1, 1e8, 0,
                     &spec->cornering_stiffness_N_rad);
}

static int read_vehicle(jr_ctx *c, const cJSON *root, vds_vehicle_spec *spec)
{
    static const char *const keys[] = {"name",          "mass_kg",    "g_m_s2", "u_fd",
                                       "V_a_star_m_s",  "omega_0_rad_s", "resistance",
                                       "geometry",      "wheels",     NULL};
    if (!cJSON_IsObject(root)) {
        jr_fail(c, "(top level)", "must be a JSON object describing a vehicle");
        return 0;
    }
    vds_vehicle *veh = &spec->model;
    if (!jr_known_keys(c, root, "", keys) ||
        !jr_string(c, root, "", "name", 0, "unnamed", spec->name, sizeof spec->name) ||
        !jr_number(c, root, "", "mass_kg", 1, 0, 0, 1, 1e7, 0, &spec->mass_kg) ||
        !jr_number(c, root, "", "g_m_s2", 0, 9.81, 0, 1, 100, 0, &spec->g_m_s2) ||
        !jr_number(c, root, "", "u_fd", 1, 0, 0, 1, 1000, 0, &veh->u_fd))
        return 0;

    const cJSON *wheels = cJSON_GetObjectItemCaseSensitive(root, "wheels");
    if (!wheels) {
        jr_fail(c, "wheels", "missing; an array of 2 to %d wheels is required", VDS_MAX_WHEELS);
        return 0;
    }
    const int nw = cJSON_IsArray(wheels) ? cJSON_GetArraySize(wheels) : -1;
    if (nw < 2 || nw > VDS_MAX_WHEELS) {
        if (nw < 0)
            jr_fail(c, "wheels", "is not an array; an array of 2 to %d wheels is required",
                    VDS_MAX_WHEELS);
        else
            jr_fail(c, "wheels", "has %d wheels; allowed: 2 to %d", nw, VDS_MAX_WHEELS);
        return 0;
    }
    veh->n = (size_t)nw;
    for (int i = 0; i < nw; ++i) {
        char p[64];
        snprintf(p, sizeof p, "wheels[%d]", i);
        if (!read_wheel(c, cJSON_GetArrayItem(wheels, i), p, &veh->wheel[i], &spec->info[i]))
            return 0;
        for (int j = 0; j < i; ++j)
            if (strcmp(spec->info[i].name, spec->info[j].name) == 0) {
                char q[80];
                snprintf(q, sizeof q, "%s.name", p);
                jr_fail(c, q, "value \"%s\" repeats wheels[%d].name; allowed: unique names",
                        spec->info[i].name, j);
                return 0;
            }
    }

    const cJSON *res = cJSON_GetObjectItemCaseSensitive(root, "resistance");
    if (!res) {
        jr_fail(c, "resistance", "missing; give {\"F_sum_N\": ...} or the parts of Eq. (2)");
        return 0;
    }
    if (!read_resistance(c, res, spec))
        return 0;
    if (spec->resistance_from_parts)
        veh->F_sum_N = vds_resistance_total(&spec->resistance, spec->mass_kg, spec->g_m_s2,
                                            vds_vehicle_sum_R_z(veh));

    const int has_V = cJSON_GetObjectItemCaseSensitive(root, "V_a_star_m_s") != NULL;
    const int has_w = cJSON_GetObjectItemCaseSensitive(root, "omega_0_rad_s") != NULL;
    if (has_V == has_w) {
        jr_fail(c, "V_a_star_m_s", "%s; allowed: exactly one of V_a_star_m_s and omega_0_rad_s",
                has_V ? "given together with omega_0_rad_s" : "missing, and so is omega_0_rad_s");
        return 0;
    }
    if (has_V) {
        if (!jr_number(c, root, "", "V_a_star_m_s", 1, 0, 0, 1, 1000, 0, &spec->V_a_star_m_s))
            return 0;
        spec->speed_from_V_a_star = 1;
        veh->omega0_rad_s = vds_omega0_for_V_a_star(veh, spec->V_a_star_m_s);
    } else {
        if (!jr_number(c, root, "", "omega_0_rad_s", 1, 0, 0, 1, 1e5, 0, &veh->omega0_rad_s))
            return 0;
        spec->V_a_star_m_s = veh->omega0_rad_s * vds_rolling_radius_base(veh);
    }

    const cJSON *geo = cJSON_GetObjectItemCaseSensitive(root, "geometry");
    if (geo && !read_geometry(c, geo, spec))
        return 0;
    return vds_vehicle_check(veh) == VDS_OK;
}

vds_read_status vds_vehicle_parse(const char *text, const char *source, vds_vehicle_spec *spec,
                                  char *err)
{
    spec_init(spec);
    err[0] = '\0';
    jr_ctx c = {source, err, 0};
    cJSON *root = cJSON_Parse(text);
    if (!root) {
        const char *at = cJSON_GetErrorPtr();
        long off = (at && at >= text) ? (long)(at - text) : -1;
        int line = 1;
        for (long i = 0; i < off; ++i)
            line += text[i] == '\n';
        snprintf(err, VDS_ERRMSG_LEN, "%s: not valid JSON (syntax error near line %d, byte %ld)",
                 source, line, off);
        return VDS_READ_INVALID;
    }
    const int ok = read_vehicle(&c, root, spec);
    cJSON_Delete(root);
    if (!ok && !c.failed)
        snprintf(err, VDS_ERRMSG_LEN, "%s: the vehicle is not valid", source);
    return ok ? VDS_READ_OK : VDS_READ_INVALID;
}

vds_read_status vds_vehicle_read_file(const char *path, vds_vehicle_spec *spec, char *err)
{
    char *text = jr_slurp(path);
    if (!text) {
        spec_init(spec);
        snprintf(err, VDS_ERRMSG_LEN, "%s: cannot read the file", path);
        return VDS_READ_IO;
    }
    const vds_read_status st = vds_vehicle_parse(text, path, spec, err);
    free(text);
    return st;
}

/* The reference vehicle of ../shared/reference/paper-4x4.md; data/paper-4x4.json is the
 * same set as a file, and a test checks that both agree. */
static void preset_paper_4x4(vds_vehicle_spec *spec)
{
    spec_init(spec);
    snprintf(spec->name, sizeof spec->name, "paper-4x4");
    spec->mass_kg = 8663.0;
    spec->g_m_s2 = 9.81;
    vds_vehicle *veh = &spec->model;
    veh->n = 4;
    veh->u_fd = 4.3;
    veh->F_sum_N = 13828.239;
    static const char *const names[] = {"FL", "FR", "RL", "RR"};
    for (size_t i = 0; i < 4; ++i) {
        const int front = i < 2;
        vds_wheel *w = &veh->wheel[i];
        w->r0_m = front ? 0.5037457 : 0.5;
        w->K_x_N = 2.9e5;
        w->traction.law = VDS_TRACTION_EXPONENTIAL;
        w->traction.mu_px = 0.5;
        w->traction.R_z_N = front ? 16364.274 : 26127.741;
        w->traction.k = 4.79915402;
        snprintf(spec->info[i].name, sizeof spec->info[i].name, "%s", names[i]);
        spec->info[i].axle = front ? 1 : 2;
        snprintf(spec->info[i].side, sizeof spec->info[i].side, "%s", i % 2 ? "right" : "left");
    }
    spec->speed_from_V_a_star = 1;
    spec->V_a_star_m_s = 4.4705;
    veh->omega0_rad_s = vds_omega0_for_V_a_star(veh, spec->V_a_star_m_s);
    spec->tread_m = 2.0;
    spec->wheelbase_m = 3.9;
    spec->cornering_stiffness_N_rad = 179000.0;
}

int vds_vehicle_preset(const char *name, vds_vehicle_spec *spec)
{
    if (strcmp(name, "paper-4x4") == 0) {
        preset_paper_4x4(spec);
        return 0;
    }
    return -1;
}

const char *vds_vehicle_preset_names(void) { return "paper-4x4"; }
