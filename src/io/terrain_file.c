#include "vds/terrain_file.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "input_file.h"
#include "json_read.h"

/* Allowed values of each quantity, closed ranges (docs/terrain-file.md, "Ranges"): mu_px and k
 * as in vehicle files, the radius factor within a factor of two of r0. */
typedef struct {
    const char *key;
    double lo, hi;
} quantity;

static const quantity quantities[3] = {
    {"mu_px", 0.001, 5.0}, {"radius_factor", 0.5, 2.0}, {"k", 0.01, 1000.0}};

#define R_POSITION -1e9, 0, 1e9, 0            /* patches: from_m [m] */
#define R_CORRELATION 1e-3, 0, 1e6, 0         /* correlation_length_m [m] */

static int read_patches(jr_ctx *c, const cJSON *arr, const char *path, const quantity *qty,
                        const vds_vehicle_spec *veh, vds_process *p)
{
    if (!cJSON_IsArray(arr)) {
        jr_fail(c, path, "must be an array of {from_m, to_m, value[, wheels]}");
        return 0;
    }
    const int np = cJSON_GetArraySize(arr);
    if (np > VDS_MAX_PATCHES) {
        jr_fail(c, path, "has %d patches; allowed: at most %d", np, VDS_MAX_PATCHES);
        return 0;
    }
    static const char *const keys[] = {"from_m", "to_m", "value", "wheels", NULL};
    for (int k = 0; k < np; ++k) {
        char pp[160];
        snprintf(pp, sizeof pp, "%s[%d]", path, k);
        const cJSON *o = cJSON_GetArrayItem(arr, k);
        vds_patch *pa = &p->patch[k];
        if (!cJSON_IsObject(o)) {
            jr_fail(c, pp, "must be an object {from_m, to_m, value[, wheels]}");
            return 0;
        }
        if (!jr_known_keys(c, o, pp, keys) ||
            !jr_number(c, o, pp, "from_m", 1, 0, R_POSITION, &pa->from_m) ||
            !jr_number(c, o, pp, "to_m", 1, 0, pa->from_m, 1, 1e9, 0, &pa->to_m) ||
            !jr_number(c, o, pp, "value", 1, 0, qty->lo, 0, qty->hi, 0, &pa->value))
            return 0;
        const cJSON *w = cJSON_GetObjectItemCaseSensitive(o, "wheels");
        if (!w) {
            pa->wheel_mask = (1u << veh->model.n) - 1u;
            continue;
        }
        char wp[180];
        snprintf(wp, sizeof wp, "%s.wheels", pp);
        if (!cJSON_IsArray(w) || cJSON_GetArraySize(w) == 0) {
            jr_fail(c, wp, "must be a non-empty array of wheel names");
            return 0;
        }
        pa->wheel_mask = 0;
        const cJSON *name;
        cJSON_ArrayForEach(name, w)
        {
            size_t i = 0;
            while (i < veh->model.n && !(cJSON_IsString(name) && strcmp(veh->info[i].name, name->valuestring) == 0))
                ++i;
            if (i == veh->model.n) {
                char names[256] = "", safe[128] = "(not a string)", vname[128];
                for (size_t j = 0; j < veh->model.n; ++j) {
                    strncat(names, veh->info[j].name, sizeof names - strlen(names) - 1);
                    if (j + 1 < veh->model.n)
                        strncat(names, ", ", sizeof names - strlen(names) - 1);
                }
                if (cJSON_IsString(name))
                    jr_escape(safe, sizeof safe, name->valuestring, strlen(name->valuestring), 40);
                jr_escape(vname, sizeof vname, veh->name, strlen(veh->name), 63);
                jr_fail(c, wp, "value %s is not a wheel of vehicle %s; allowed: %s", safe, vname,
                        names);
                return 0;
            }
            pa->wheel_mask |= 1u << i;
        }
    }
    p->n_patches = (size_t)np;
    return 1;
}

static int read_process(jr_ctx *c, const cJSON *o, const quantity *qty, const vds_vehicle_spec *veh,
                        vds_process *p)
{
    const char *path = qty->key;
    static const char *const gm_keys[] = {"process", "mean", "std", "correlation_length_m", "min",
                                          "max", "patches", NULL};
    static const char *const const_keys[] = {"process", "value", "patches", NULL};
    if (!cJSON_IsObject(o)) {
        jr_fail(c, path, "must be an object with \"process\": \"gauss-markov\" or \"constant\"");
        return 0;
    }
    char kind[32];
    if (!jr_string(c, o, path, "process", 1, NULL, kind, sizeof kind))
        return 0;
    memset(p, 0, sizeof *p);
    if (strcmp(kind, "constant") == 0) {
        p->kind = VDS_PROCESS_CONSTANT;
        p->min = -HUGE_VAL;
        p->max = HUGE_VAL;
        p->correlation_length_m = 1.0;
        if (!jr_known_keys(c, o, path, const_keys) ||
            !jr_number(c, o, path, "value", 1, 0, qty->lo, 0, qty->hi, 0, &p->mean))
            return 0;
    } else if (strcmp(kind, "gauss-markov") == 0) {
        p->kind = VDS_PROCESS_GAUSS_MARKOV;
        if (!jr_known_keys(c, o, path, gm_keys) ||
            !jr_number(c, o, path, "mean", 1, 0, qty->lo, 0, qty->hi, 0, &p->mean) ||
            !jr_number(c, o, path, "std", 1, 0, 0, 0, qty->hi - qty->lo, 0, &p->std) ||
            !jr_number(c, o, path, "correlation_length_m", 1, 0, R_CORRELATION,
                       &p->correlation_length_m) ||
            !jr_number(c, o, path, "min", 1, 0, qty->lo, 0, p->mean, 0, &p->min) ||
            !jr_number(c, o, path, "max", 1, 0, p->mean, 0, qty->hi, 0, &p->max))
            return 0;
    } else {
        char pp[80], safe[64];
        snprintf(pp, sizeof pp, "%s.process", path);
        jr_escape(safe, sizeof safe, kind, strlen(kind), 40);
        jr_fail(c, pp, "value \"%s\"; allowed: \"gauss-markov\", \"constant\"", safe);
        return 0;
    }
    const cJSON *patches = cJSON_GetObjectItemCaseSensitive(o, "patches");
    if (patches) {
        char pp[80];
        snprintf(pp, sizeof pp, "%s.patches", path);
        return read_patches(c, patches, pp, qty, veh, p);
    }
    return 1;
}

/* The terrain object at root. */
static int read_terrain(jr_ctx *c, const cJSON *root, const vds_vehicle_spec *veh,
                        vds_terrain_spec *spec)
{
    static const char *const keys[] = {"name", "mu_px", "radius_factor", "k",
                                       "rear_in_front_track", NULL};
    if (!cJSON_IsObject(root)) {
        jr_fail(c, "(top level)", "must be a JSON object describing a terrain");
        return 0;
    }
    if (!jr_known_keys(c, root, "", keys) ||
        !jr_name(c, root, "", "name", 0, "unnamed", JR_TITLE, spec->name, sizeof spec->name))
        return 0;
    vds_process *procs[3] = {&spec->mu_px, &spec->radius, &spec->k};
    for (int q = 0; q < 3; ++q) {
        const cJSON *o = cJSON_GetObjectItemCaseSensitive(root, quantities[q].key);
        if (!o) {
            if (q == 2)
                continue; /* k: from the vehicle */
            jr_fail(c, quantities[q].key, "missing; a process object is required");
            return 0;
        }
        if (!read_process(c, o, &quantities[q], veh, procs[q]))
            return 0;
        if (q == 2)
            spec->has_k = 1;
    }
    const cJSON *track = cJSON_GetObjectItemCaseSensitive(root, "rear_in_front_track");
    if (!track)
        return 1;
    if (!cJSON_IsBool(track)) {
        jr_fail(c, "rear_in_front_track", "must be true or false");
        return 0;
    }
    spec->rear_in_front_track = cJSON_IsTrue(track);
    if (spec->rear_in_front_track && !(veh->geometry.wheelbase_m > 0.0)) {
        char vname[128];
        jr_escape(vname, sizeof vname, veh->name, strlen(veh->name), 63);
        jr_fail(c, "rear_in_front_track", "is true, but vehicle %s gives no "
                "geometry.wheelbase_m; allowed: false, or a vehicle with a wheelbase", vname);
        return 0;
    }
    return 1;
}

vds_status vds_terrain_parse_buffer(const char *text, size_t len, const char *source,
                                    const vds_vehicle_spec *veh, vds_terrain_spec *spec,
                                    char *err)
{
    if (!text || !source || !veh || !spec || !err) {
        if (err)
            snprintf(err, VDS_ERRMSG_LEN, "vds_terrain_parse: a NULL argument");
        return VDS_ERR_INVALID;
    }
    memset(spec, 0, sizeof *spec);
    jr_ctx c;
    jr_init(&c, source, err);
    const vds_status vst = vds_vehicle_spec_check(veh);
    if (vst != VDS_OK) { /* the wheel masks below need 2..16 wheels */
        snprintf(err, VDS_ERRMSG_LEN, "%s: the vehicle given to vds_terrain_parse is not valid "
                 "(vds_vehicle_spec_check: %s)", c.source, vds_status_name(vst));
        return VDS_ERR_INVALID;
    }
    cJSON *root;
    const vds_status st = jr_parse(&c, text, len, &root);
    if (st != VDS_OK)
        return st;
    const int ok = read_terrain(&c, root, veh, spec);
    cJSON_Delete(root);
    if (!ok)
        memset(spec, 0, sizeof *spec);
    return ok ? VDS_OK : VDS_ERR_INPUT;
}

vds_status vds_terrain_parse(const char *text, const char *source, const vds_vehicle_spec *veh,
                             vds_terrain_spec *spec, char *err)
{
    return vds_terrain_parse_buffer(text, text ? strlen(text) : 0, source, veh, spec, err);
}

vds_status vds_terrain_read_file(const char *path, const vds_vehicle_spec *veh,
                                 vds_terrain_spec *spec, char *err)
{
    if (!path || !veh || !spec || !err) {
        if (err)
            snprintf(err, VDS_ERRMSG_LEN, "vds_terrain_read_file: a NULL argument");
        return VDS_ERR_INVALID;
    }
    memset(spec, 0, sizeof *spec);
    char *text;
    size_t len;
    vds_status st = input_file_read(path, VDS_INPUT_FILE_MAX_BYTES, &text, &len, err);
    if (st != VDS_OK)
        return st;
    st = vds_terrain_parse_buffer(text, len, path, veh, spec, err);
    free(text);
    return st;
}
