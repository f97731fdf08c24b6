#include "vds/terrain_file.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "json_read.h"

/* Allowed values of each quantity: mu_px, the radius factor, k. */
typedef struct {
    const char *key;
    double lo, hi;
} quantity;

static const quantity quantities[3] = {
    {"mu_px", 0.0, 5.0}, {"radius_factor", 0.0, 2.0}, {"k", 0.0, 1000.0}};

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
            !jr_number(c, o, pp, "from_m", 1, 0, -1e9, 0, 1e9, 0, &pa->from_m) ||
            !jr_number(c, o, pp, "to_m", 1, 0, pa->from_m, 1, 1e9, 0, &pa->to_m) ||
            !jr_number(c, o, pp, "value", 1, 0, qty->lo, 1, qty->hi, 0, &pa->value))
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
                char names[256] = "";
                for (size_t j = 0; j < veh->model.n; ++j) {
                    strncat(names, veh->info[j].name, sizeof names - strlen(names) - 1);
                    if (j + 1 < veh->model.n)
                        strncat(names, ", ", sizeof names - strlen(names) - 1);
                }
                jr_fail(c, wp, "value %s is not a wheel of vehicle %s; allowed: %s",
                        cJSON_IsString(name) ? name->valuestring : "(not a string)", veh->name, names);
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
            !jr_number(c, o, path, "value", 1, 0, qty->lo, 1, qty->hi, 0, &p->mean))
            return 0;
    } else if (strcmp(kind, "gauss-markov") == 0) {
        p->kind = VDS_PROCESS_GAUSS_MARKOV;
        if (!jr_known_keys(c, o, path, gm_keys) ||
            !jr_number(c, o, path, "mean", 1, 0, qty->lo, 1, qty->hi, 0, &p->mean) ||
            !jr_number(c, o, path, "std", 1, 0, 0, 0, qty->hi, 0, &p->std) ||
            !jr_number(c, o, path, "correlation_length_m", 1, 0, 0, 1, 1e6, 0,
                       &p->correlation_length_m) ||
            !jr_number(c, o, path, "min", 1, 0, qty->lo, 1, p->mean, 0, &p->min) ||
            !jr_number(c, o, path, "max", 1, 0, p->mean, 0, qty->hi, 0, &p->max))
            return 0;
    } else {
        char pp[80];
        snprintf(pp, sizeof pp, "%s.process", path);
        jr_fail(c, pp, "value \"%s\"; allowed: \"gauss-markov\", \"constant\"", kind);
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

vds_status vds_terrain_parse(const char *text, const char *source, const vds_vehicle_spec *veh,
                             vds_terrain_spec *spec, char *err)
{
    if (!text || !source || !veh || !spec || !err)
        return VDS_ERR_INVALID;
    memset(spec, 0, sizeof *spec);
    err[0] = '\0';
    jr_ctx c = {source, err, 0};
    cJSON *root = cJSON_Parse(text);
    if (!root) {
        snprintf(err, VDS_ERRMSG_LEN, "%s: not valid JSON (syntax error near byte %ld)", source,
                 cJSON_GetErrorPtr() ? (long)(cJSON_GetErrorPtr() - text) : -1L);
        return VDS_ERR_INPUT;
    }
    static const char *const keys[] = {"name", "mu_px", "radius_factor", "k",
                                       "rear_in_front_track", NULL};
    int ok = cJSON_IsObject(root);
    if (!ok)
        jr_fail(&c, "(top level)", "must be a JSON object describing a terrain");
    ok = ok && jr_known_keys(&c, root, "", keys) &&
         jr_string(&c, root, "", "name", 0, "unnamed", spec->name, sizeof spec->name);
    vds_process *procs[3] = {&spec->mu_px, &spec->radius, &spec->k};
    for (int q = 0; ok && q < 3; ++q) {
        const cJSON *o = cJSON_GetObjectItemCaseSensitive(root, quantities[q].key);
        if (!o) {
            if (q == 2)
                continue; /* k: from the vehicle */
            jr_fail(&c, quantities[q].key, "missing; a process object is required");
            ok = 0;
            break;
        }
        ok = read_process(&c, o, &quantities[q], veh, procs[q]);
        if (q == 2)
            spec->has_k = ok;
    }
    const cJSON *track = ok ? cJSON_GetObjectItemCaseSensitive(root, "rear_in_front_track") : NULL;
    if (track) {
        if (!cJSON_IsBool(track)) {
            jr_fail(&c, "rear_in_front_track", "must be true or false");
            ok = 0;
        } else {
            spec->rear_in_front_track = cJSON_IsTrue(track);
            if (spec->rear_in_front_track && !(veh->geometry.wheelbase_m > 0.0)) {
                jr_fail(&c, "rear_in_front_track", "is true, but vehicle %s gives no "
                        "geometry.wheelbase_m; allowed: false, or a vehicle with a wheelbase", veh->name);
                ok = 0;
            }
        }
    }
    cJSON_Delete(root);
    if (!ok && !c.failed)
        snprintf(err, VDS_ERRMSG_LEN, "%s: the terrain is not valid", source);
    return ok ? VDS_OK : VDS_ERR_INPUT;
}

vds_status vds_terrain_read_file(const char *path, const vds_vehicle_spec *veh,
                                 vds_terrain_spec *spec, char *err)
{
    if (!path || !veh || !spec || !err)
        return VDS_ERR_INVALID;
    char *text = jr_slurp(path);
    if (!text) {
        memset(spec, 0, sizeof *spec);
        snprintf(err, VDS_ERRMSG_LEN, "%s: cannot read the file", path);
        return VDS_ERR_IO;
    }
    const vds_status st = vds_terrain_parse(text, path, veh, spec, err);
    free(text);
    return st;
}
