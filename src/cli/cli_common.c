#include "cli_common.h"

#include "vds/terrain_file.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void cli_args_init(cli_args *a, const char *cmd, int argc, char **argv)
{
    memset(a, 0, sizeof *a);
    a->argc = argc;
    a->argv = argv;
    a->i = 0;
    a->cmd = cmd;
}

int cli_next(cli_args *a)
{
    if (a->i >= a->argc)
        return 0;
    const char *arg = a->argv[a->i++];
    a->value = NULL;
    a->inline_value = NULL;
    if (strncmp(arg, "--", 2) != 0 || arg[2] == '\0') {
        fprintf(stderr, "vds %s: unexpected argument '%s' (options start with --; see vds %s --help)\n",
                a->cmd, arg, a->cmd);
        return -1;
    }
    const char *eq = strchr(arg, '=');
    if (eq) {
        size_t len = (size_t)(eq - arg);
        if (len >= sizeof a->name_buf)
            len = sizeof a->name_buf - 1;
        memcpy(a->name_buf, arg, len);
        a->name_buf[len] = '\0';
        a->name = a->name_buf;
        a->inline_value = eq + 1;
    } else {
        a->name = arg;
    }
    return 1;
}

int cli_is(const cli_args *a, const char *name) { return strcmp(a->name, name) == 0; }

const char *cli_value(cli_args *a)
{
    if (a->inline_value)
        return a->value = a->inline_value;
    if (a->i >= a->argc) {
        fprintf(stderr, "vds %s: option %s needs a value (see vds %s --help)\n", a->cmd, a->name,
                a->cmd);
        return NULL;
    }
    return a->value = a->argv[a->i++];
}

int cli_no_value(cli_args *a)
{
    if (a->inline_value) {
        fprintf(stderr, "vds %s: option %s takes no value (got '%s')\n", a->cmd, a->name,
                a->inline_value);
        return 0;
    }
    return 1;
}

int cli_unknown(const cli_args *a)
{
    fprintf(stderr, "vds %s: unknown option '%s' (see vds %s --help)\n", a->cmd, a->name, a->cmd);
    return VDS_EXIT_USAGE;
}

int cli_parse_double(const char *cmd, const char *opt, const char *text, double lo, double hi,
                     double *out)
{
    char *end = NULL;
    errno = 0;
    const double v = strtod(text, &end);
    if (end == text || *end != '\0' || errno == ERANGE || !isfinite(v)) {
        fprintf(stderr, "vds %s: option %s: value '%s' is not a finite number\n", cmd, opt, text);
        return 0;
    }
    if (!(v > lo && v <= hi)) {
        fprintf(stderr, "vds %s: option %s: value %s is out of range; allowed: %.10g < value <= %.10g\n",
                cmd, opt, text, lo, hi);
        return 0;
    }
    *out = v;
    return 1;
}

int cli_parse_int(const char *cmd, const char *opt, const char *text, long lo, long hi, long *out)
{
    char *end = NULL;
    errno = 0;
    const long v = strtol(text, &end, 10);
    if (end == text || *end != '\0' || errno == ERANGE || v < lo || v > hi) {
        fprintf(stderr, "vds %s: option %s: value '%s' is not allowed; allowed: a whole number from %ld to %ld\n",
                cmd, opt, text, lo, hi);
        return 0;
    }
    *out = v;
    return 1;
}

int cli_parse_list(const char *cmd, const char *opt, const char *text, size_t n, double lo,
                   double hi, double *out)
{
    size_t count = 0;
    const char *p = text;
    char item[64];
    for (;;) {
        const char *comma = strchr(p, ',');
        const size_t len = comma ? (size_t)(comma - p) : strlen(p);
        if (len == 0 || len >= sizeof item) {
            fprintf(stderr, "vds %s: option %s: '%s' is not a comma-separated list of %zu numbers\n",
                    cmd, opt, text, n);
            return 0;
        }
        memcpy(item, p, len);
        item[len] = '\0';
        if (count < n) {
            char label[96];
            snprintf(label, sizeof label, "%s (item %zu)", opt, count + 1);
            if (!cli_parse_double(cmd, label, item, lo, hi, &out[count]))
                return 0;
        }
        ++count;
        if (!comma)
            break;
        p = comma + 1;
    }
    if (count != n) {
        fprintf(stderr, "vds %s: option %s: %zu values given; the vehicle has %zu wheels, one value each\n",
                cmd, opt, count, n);
        return 0;
    }
    return 1;
}

int cli_vehicle_option(cli_args *a, cli_vehicle_opt *v)
{
    if (cli_is(a, "--vehicle")) {
        if (!(v->file = cli_value(a)))
            return -1;
        return 1;
    }
    if (cli_is(a, "--preset")) {
        if (!(v->preset = cli_value(a)))
            return -1;
        return 1;
    }
    return 0;
}

int cli_common_option(cli_args *a, cli_vehicle_opt *v, const char *help)
{
    const int r = cli_vehicle_option(a, v);
    if (r != 0)
        return r;
    if (cli_is(a, "--help")) {
        fputs(help, stdout);
        return 2;
    }
    return 0;
}

cli_course_opt cli_course_defaults(long runs)
{
    cli_course_opt c = {NULL, NULL, 1000.0, 0.02, 1, runs, 0};
    return c;
}

int cli_course_option(cli_args *a, const char *val, cli_course_opt *c)
{
    const char *cmd = a->cmd;
    if (cli_is(a, "--terrain"))
        c->terrain_file = val;
    else if (cli_is(a, "--terrain-preset"))
        c->terrain_preset = val;
    else if (cli_is(a, "--distance"))
        return cli_parse_double(cmd, "--distance", val, 0.0, 1e6, &c->distance_m) ? 1 : -1;
    else if (cli_is(a, "--step"))
        return cli_parse_double(cmd, "--step", val, 0.0, 10.0, &c->dx_m) ? 1 : -1;
    else if (cli_is(a, "--seed"))
        return cli_parse_int(cmd, "--seed", val, 0, 4294967295L, &c->seed) ? 1 : -1;
    else if (cli_is(a, "--runs"))
        return cli_parse_int(cmd, "--runs", val, 1, 100000, &c->runs) ? 1 : -1;
    else if (cli_is(a, "--threads"))
        return cli_parse_int(cmd, "--threads", val, 1, 1024, &c->threads) ? 1 : -1;
    else
        return 0;
    return 1;
}

void cli_course_to_config(const cli_course_opt *c, vds_sim_config *cfg)
{
    cfg->seed = (unsigned long)c->seed;
    cfg->distance_m = c->distance_m;
    cfg->dx_m = c->dx_m;
}

int cli_load_course(const char *cmd, const cli_course_opt *c, const vds_vehicle_spec *veh,
                    vds_terrain_spec *ter)
{
    if (c->distance_m / c->dx_m > 2e7) {
        fprintf(stderr, "vds %s: --distance / --step = %.3g steps; allowed: at most 2e7\n", cmd,
                c->distance_m / c->dx_m);
        return VDS_EXIT_USAGE;
    }
    if (c->terrain_file && c->terrain_preset) {
        fprintf(stderr, "vds %s: give --terrain or --terrain-preset, not both\n", cmd);
        return VDS_EXIT_USAGE;
    }
    if (c->terrain_file) {
        char err[VDS_ERRMSG_LEN];
        const vds_status st = vds_terrain_read_file(c->terrain_file, veh, ter, err);
        if (st != VDS_OK) {
            fprintf(stderr, "vds %s: %s\n", cmd, err);
            return cli_exit_for_status(st);
        }
    } else if (vds_terrain_preset(c->terrain_preset ? c->terrain_preset : "nsl", ter) != 0) {
        fprintf(stderr, "vds %s: option --terrain-preset: unknown preset '%s'; allowed: %s\n", cmd,
                c->terrain_preset, vds_terrain_preset_names());
        return VDS_EXIT_USAGE;
    }
    return VDS_EXIT_OK;
}

int cli_load_vehicle(const char *cmd, const cli_vehicle_opt *v, vds_vehicle_spec *spec)
{
    if (v->file && v->preset) {
        fprintf(stderr, "vds %s: give --vehicle or --preset, not both\n", cmd);
        return VDS_EXIT_USAGE;
    }
    if (v->file) {
        char err[VDS_ERRMSG_LEN];
        const vds_status st = vds_vehicle_read_file(v->file, spec, err);
        if (st != VDS_OK) {
            fprintf(stderr, "vds %s: %s\n", cmd, err);
            return cli_exit_for_status(st);
        }
        return VDS_EXIT_OK;
    }
    const char *name = v->preset ? v->preset : "paper-4x4";
    if (vds_vehicle_preset(name, spec) != VDS_OK) {
        fprintf(stderr, "vds %s: option --preset: unknown preset '%s'; allowed: %s\n", cmd, name,
                vds_vehicle_preset_names());
        return VDS_EXIT_USAGE;
    }
    return VDS_EXIT_OK;
}

/* The one place where library statuses become the README's exit codes. */
int cli_exit_for_status(vds_status st)
{
    switch (st) {
    case VDS_OK: return VDS_EXIT_OK;
    case VDS_IMMOBILIZED:
    case VDS_NO_EQUILIBRIUM:
    case VDS_INFEASIBLE:
    case VDS_MOTOR_LIMITED: return VDS_EXIT_PHYSICS;
    case VDS_BUDGET_REACHED: return VDS_EXIT_NUMERIC;
    case VDS_ERR_NO_CONVERGENCE: return VDS_EXIT_NUMERIC;
    case VDS_ERR_IO:
    case VDS_ERR_NOMEM: return VDS_EXIT_IO;
    case VDS_ERR_UNKNOWN_NAME:
    case VDS_ERR_CONFIG: return VDS_EXIT_USAGE;
    case VDS_ERR_INPUT:
    case VDS_ERR_INVALID:
    case VDS_ERR_WHEEL_COUNT: return VDS_EXIT_INPUT;
    }
    return VDS_EXIT_NUMERIC;
}

int cli_print_json(cJSON *obj)
{
    char *text = obj ? cJSON_Print(obj) : NULL;
    cJSON_Delete(obj);
    if (!text) {
        fprintf(stderr, "vds: out of memory while writing JSON\n");
        return VDS_EXIT_IO;
    }
    fputs(text, stdout);
    fputc('\n', stdout);
    free(text);
    return VDS_EXIT_OK;
}

void cli_json_number(cJSON *obj, const char *key, double v)
{
    if (isfinite(v))
        cJSON_AddNumberToObject(obj, key, v);
    else
        cJSON_AddNullToObject(obj, key);
}

FILE *cli_open_output(const char *cmd, const char *path)
{
    FILE *f = fopen(path, "w");
    if (!f)
        fprintf(stderr, "vds %s: %s: cannot open for writing: %s\n", cmd, path, strerror(errno));
    return f;
}

int cli_close_output(const char *cmd, const char *path, FILE *f)
{
    const int bad = ferror(f);
    if (fclose(f) != 0 || bad) {
        fprintf(stderr, "vds %s: %s: write failed\n", cmd, path);
        return VDS_EXIT_IO;
    }
    return VDS_EXIT_OK;
}
