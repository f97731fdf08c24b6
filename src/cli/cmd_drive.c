/* vds drive: the time-domain vehicle on a course, every driveline on the same terrain. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <gsl/gsl_errno.h>

#include "cli_common.h"
#include "commands.h"
#include "vds/drive.h"

static const char *const drive_help =
    "usage: vds drive [--vehicle FILE | --preset NAME] [--terrain FILE | --terrain-preset nsl]\n"
    "                 [--course straight | circle:R | FILE] [--mode fixed-omega0 | speed | power:P]\n"
    "                 [--speed V] [--distance M] [--dt S] [--drivelines LIST] [--seed S]\n"
    "                 [--runs N] [--threads T] [--csv FILE] [--csv-every S] [--json] [--quiet]\n"
    "                 [--reference-dynamics] [--tcs-response S] [--no-steady]\n"
    "\n"
    "Drives the time-domain vehicle (docs/dynamics.md: planar body, wheel spin, relaxed tyre\n"
    "slips with Eq. 25 under combined slip, load transfer, motors with lag and limits) along a\n"
    "course with each driveline, every driveline on the same terrain realization, and reports\n"
    "speed, energy, slip and circulating power, stuck events, path error, the energy balance and\n"
    "the steady speed on uniform soil. Every output says what the mode holds equal.\n"
    "\n"
    "  --vehicle FILE        vehicle description (docs/vehicle-file.md; needs geometry and\n"
    "                        dynamics)\n"
    "  --preset NAME         built-in vehicle; default paper-4x4-ev\n"
    "  --reference-dynamics  fill missing dynamics fields with the reference values of\n"
    "                        docs/dynamics.md (otherwise a missing field is an error)\n"
    "  --terrain FILE        terrain description (docs/terrain-file.md)\n"
    "  --terrain-preset NAME built-in terrain; default nsl\n"
    "  --course C            straight, circle:R (left turn of radius R m at the rear axle,\n"
    "                        2 <= R <= 1e6) or a course file (docs/dynamics.md); default straight\n"
    "  --mode M              fixed-omega0 (omega_0 held, the paper's setting), speed (a driver\n"
    "                        holds --speed), power:P (the motors' total power held at P W);\n"
    "                        default fixed-omega0\n"
    "  --speed V             target speed of --mode speed [m/s], 0 < V <= 30\n"
    "  --distance M          course distance [m], 0 < M <= 1e5; default 1000\n"
    "  --dt S                plant step [s], 1e-5 < S <= 0.01; default 0.001\n"
    "  --drivelines LIST     comma-separated, any of open, locked, lsd, tcs, ev-torque, ev-slip,\n"
    "                        vds-oracle; default all\n"
    "  --seed S              terrain seed, 0 to 4294967295; default 1\n"
    "  --runs N              Monte Carlo over seeds S .. S+N-1 (1 to 100000); default 1\n"
    "  --threads T           threads for --runs (OpenMP); default all cores; results do not\n"
    "                        depend on it\n"
    "  --csv FILE            one run: the time series of every driveline; several runs: one\n"
    "                        row per run and driveline\n"
    "  --csv-every S         time between series rows [s], dt <= S <= 10; default 0.01\n"
    "  --tcs-response S      response time of tcs [s], 0 < S <= 1; default 0.110\n"
    "  --no-steady           skip the steady state on uniform soil (V_steady_m_s)\n"
    "  --json                print one JSON object (docs/dynamics.md, \"Output\")\n"
    "  --quiet               no progress on the terminal (there is none when stderr is not one)\n"
    "  --help                this text\n"
    "\n"
    "Exit codes: 0 ok, 1 usage, 2 invalid input, 3 cannot move, 4 I/O.\n";

typedef struct {
    const char *vehicle_file, *preset, *terrain_file, *terrain_preset, *course, *mode;
    const char *csv;
    int json, quiet, reference_dynamics;
    long runs, threads, seed;
    double speed;
} drive_opts;

static int parse_drivelines(const char *text, unsigned *mask)
{
    size_t n;
    const vds_driveline *const *all = vds_drivelines(&n);
    *mask = 0;
    for (const char *p = text;;) {
        const char *comma = strchr(p, ',');
        const size_t len = comma ? (size_t)(comma - p) : strlen(p);
        int found = -1;
        for (size_t k = 0; k < n; ++k)
            if (strlen(all[k]->name) == len && strncmp(p, all[k]->name, len) == 0)
                found = (int)k;
        if (found < 0) {
            fprintf(stderr, "vds drive: option --drivelines: '%.*s' is not allowed; allowed: ",
                    (int)(len > 40 ? 40 : len), p);
            for (size_t k = 0; k < n; ++k)
                fprintf(stderr, "%s%s", all[k]->name, k + 1 < n ? ", " : "\n");
            return 0;
        }
        *mask |= 1u << found;
        if (!comma)
            return 1;
        p = comma + 1;
    }
}

static int parse_mode(const char *text, vds_drive_config *cfg)
{
    if (strcmp(text, "fixed-omega0") == 0) {
        cfg->mode = VDS_DRIVE_FIXED_OMEGA0;
        return 1;
    }
    if (strcmp(text, "speed") == 0) {
        cfg->mode = VDS_DRIVE_SPEED;
        return 1;
    }
    if (strncmp(text, "power:", 6) == 0) {
        cfg->mode = VDS_DRIVE_POWER;
        return cli_parse_double("drive", "--mode power:P", text + 6, 0.0, 1e7, &cfg->power_W);
    }
    fprintf(stderr, "vds drive: option --mode: value '%.40s' is not allowed; allowed: "
                    "fixed-omega0, speed, power:P (P in W, 0 < P <= 1e7)\n", text);
    return 0;
}

/* One option with its value; 1 handled, 0 unknown, -1 bad value. */
static int value_option(cli_args *a, const char *val, drive_opts *o, vds_drive_config *cfg)
{
    if (cli_is(a, "--terrain"))
        o->terrain_file = val;
    else if (cli_is(a, "--terrain-preset"))
        o->terrain_preset = val;
    else if (cli_is(a, "--course"))
        o->course = val;
    else if (cli_is(a, "--mode"))
        o->mode = val;
    else if (cli_is(a, "--csv"))
        o->csv = val;
    else if (cli_is(a, "--speed"))
        return cli_parse_double("drive", "--speed", val, 0.0, 30.0, &o->speed) ? 1 : -1;
    else if (cli_is(a, "--distance"))
        return cli_parse_double("drive", "--distance", val, 0.0, 1e5, &cfg->distance_m) ? 1 : -1;
    else if (cli_is(a, "--dt"))
        return cli_parse_double("drive", "--dt", val, 1e-5, 0.01, &cfg->dt_s) ? 1 : -1;
    else if (cli_is(a, "--csv-every"))
        return cli_parse_double("drive", "--csv-every", val, 1e-5, 10.0, &cfg->series_every_s) ? 1 : -1;
    else if (cli_is(a, "--tcs-response"))
        return cli_parse_double("drive", "--tcs-response", val, 0.0, 1.0,
                                &cfg->params.tcs_response_s) ? 1 : -1;
    else if (cli_is(a, "--drivelines"))
        return parse_drivelines(val, &cfg->drivelines) ? 1 : -1;
    else if (cli_is(a, "--seed"))
        return cli_parse_int("drive", "--seed", val, 0, 4294967295L, &o->seed) ? 1 : -1;
    else if (cli_is(a, "--runs"))
        return cli_parse_int("drive", "--runs", val, 1, 100000, &o->runs) ? 1 : -1;
    else if (cli_is(a, "--threads"))
        return cli_parse_int("drive", "--threads", val, 1, 1024, &o->threads) ? 1 : -1;
    else
        return 0;
    return 1;
}

/* Parses the command line; returns -1 to go on, else the exit code. */
static int parse(int argc, char **argv, drive_opts *o, vds_drive_config *cfg)
{
    cli_args a;
    cli_vehicle_opt vo = {NULL, NULL};
    int r;
    cli_args_init(&a, "drive", argc, argv);
    while ((r = cli_next(&a)) > 0) {
        const int v = cli_common_option(&a, &vo, drive_help);
        if (v < 0)
            return VDS_EXIT_USAGE;
        if (v == 2)
            return VDS_EXIT_OK;
        if (v > 0)
            continue;
        if (cli_is(&a, "--json") || cli_is(&a, "--quiet") || cli_is(&a, "--reference-dynamics") ||
            cli_is(&a, "--no-steady")) {
            if (!cli_no_value(&a))
                return VDS_EXIT_USAGE;
            if (cli_is(&a, "--json"))
                o->json = 1;
            else if (cli_is(&a, "--quiet"))
                o->quiet = 1;
            else if (cli_is(&a, "--no-steady"))
                cfg->steady = 0;
            else
                o->reference_dynamics = 1;
            continue;
        }
        const char *val = cli_value(&a);
        if (!val)
            return VDS_EXIT_USAGE;
        const int h = value_option(&a, val, o, cfg);
        if (h < 0)
            return VDS_EXIT_USAGE;
        if (h == 0)
            return cli_unknown(&a);
    }
    if (r < 0)
        return VDS_EXIT_USAGE;
    o->vehicle_file = vo.file;
    o->preset = vo.preset;
    return -1;
}

/* The checks across options; returns -1 to go on, else the exit code. */
static int check(drive_opts *o, vds_drive_config *cfg)
{
    if (o->mode && !parse_mode(o->mode, cfg))
        return VDS_EXIT_USAGE;
    if (cfg->mode == VDS_DRIVE_SPEED && !(o->speed > 0.0)) {
        fprintf(stderr, "vds drive: --mode speed needs --speed V (the speed the driver holds)\n");
        return VDS_EXIT_USAGE;
    }
    if (cfg->mode != VDS_DRIVE_SPEED && o->speed > 0.0) {
        fprintf(stderr, "vds drive: --speed is the target of --mode speed; the mode is %s\n",
                vds_drive_mode_name(cfg->mode));
        return VDS_EXIT_USAGE;
    }
    if (cfg->series_every_s < cfg->dt_s) {
        fprintf(stderr, "vds drive: --csv-every %g is below the step --dt %g\n",
                cfg->series_every_s, cfg->dt_s);
        return VDS_EXIT_USAGE;
    }
    cfg->speed_m_s = o->speed;
    cfg->seed = (unsigned long)o->seed;
    char err[VDS_ERRMSG_LEN];
    if (vds_drive_check_config(cfg, err) != VDS_OK) {
        fprintf(stderr, "vds drive: %s\n", err);
        return VDS_EXIT_USAGE;
    }
    return -1;
}

/* ---- progress on a terminal ------------------------------------------------------------ */

typedef struct {
    int enabled;
    double t0, simulated_s; /* wall start; simulated time of the finished drivelines */
    size_t done, total;     /* drivelines (one run) or tasks (Monte Carlo) */
    double last;
} progress;

static double wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void progress_show(progress *p, double fraction, const char *rate)
{
    const double now = wall_s(), el = now - p->t0;
    if (now - p->last < 0.2 && fraction < 1.0)
        return;
    p->last = now;
    char left[32] = "?";
    if (fraction > 0.0)
        snprintf(left, sizeof left, "%.0f s", el * (1.0 - fraction) / fraction);
    fprintf(stderr, "\rvds drive: %5.1f %%, %s, %s left   ", 100.0 * fraction, rate, left);
    fflush(stderr);
}

static void run_progress(double fraction, double t_s, void *ctx)
{
    progress *p = ctx;
    char rate[64];
    const double el = wall_s() - p->t0;
    snprintf(rate, sizeof rate, "driveline %zu of %zu, %.0f s simulated per s", p->done + 1,
             p->total, el > 0.0 ? (p->simulated_s + t_s) / el : 0.0);
    progress_show(p, ((double)p->done + fraction) / (double)p->total, rate);
}

static void mc_progress(size_t done, size_t total, void *ctx)
{
    progress *p = ctx;
    char rate[64];
    const double el = wall_s() - p->t0;
    snprintf(rate, sizeof rate, "%zu/%zu runs of a driveline, %.2f per s", done, total,
             el > 0.0 ? (double)done / el : 0.0);
    progress_show(p, (double)done / (double)total, rate);
}

static void progress_end(const progress *p)
{
    if (p->enabled)
        fputc('\n', stderr);
}

/* ---- outputs ----------------------------------------------------------------------------- */

/* The steady state on uniform soil, per wheel by name. */
static void json_steady(cJSON *o, const vds_vehicle_spec *veh, const vds_drive_steady_state *s)
{
    cJSON_AddBoolToObject(o, "converged", s->converged);
    cli_json_number(o, "t_s", s->t_s);
    cli_json_number(o, "V_m_s", s->V_m_s);
    cli_json_number(o, "yaw_rate_rad_s", s->yaw_rate_rad_s);
    cli_json_number(o, "motor_power_W", s->motor_power_W);
    cli_json_number(o, "circulating_power_W", s->circulating_power_W);
    cJSON *w = cJSON_AddObjectToObject(o, "wheels");
    for (size_t i = 0; i < veh->model.n; ++i) {
        cJSON *e = cJSON_AddObjectToObject(w, veh->info[i].name);
        cli_json_number(e, "s", s->s[i]);
        cli_json_number(e, "F_x_N", s->F_x_N[i]);
        cli_json_number(e, "F_y_N", s->F_y_N[i]);
        cli_json_number(e, "R_z_N", s->R_z_N[i]);
        cli_json_number(e, "T_N_m", s->T_N_m[i]);
        cli_json_number(e, "omega_rad_s", s->omega_rad_s[i]);
    }
}

static void json_metrics(cJSON *o, const vds_vehicle_spec *veh, const vds_drive_metrics *m,
                         int with_steady)
{
    cJSON_AddStringToObject(o, "status", vds_status_word(m->status));
    cJSON_AddBoolToObject(o, "completed", m->completed);
    cJSON_AddBoolToObject(o, "ended_stuck", m->ended_stuck);
    const struct {
        const char *key;
        double v;
    } f[] = {
        {"distance_m", m->distance_m},
        {"time_s", m->time_s},
        {"V_mean_m_s", m->V_mean_m_s},
        {"eta_mean", m->eta_mean},
        {"energy_Wh_per_km", m->energy_Wh_per_km},
        {"motor_power_mean_W", m->motor_power_mean_W},
        {"slip_power_loss_mean_W", m->slip_power_loss_mean_W},
        {"lateral_power_loss_mean_W", m->lateral_power_loss_mean_W},
        {"circulating_power_mean_W", m->circulating_power_mean_W},
        {"brake_power_loss_mean_W", m->brake_power_loss_mean_W},
        {"differential_power_loss_mean_W", m->differential_power_loss_mean_W},
        {"resistance_power_mean_W", m->resistance_power_mean_W},
        {"kinetic_energy_change_J", m->kinetic_energy_change_J},
        {"energy_balance_error", m->energy_balance_error},
        {"stuck_events", (double)m->stuck_events},
        {"path_rms_m", m->path_rms_m},
        {"path_max_m", m->path_max_m},
        {"V_steady_m_s", m->V_steady_m_s},
        {"steps", (double)m->steps},
        {"differential_unresolved", (double)m->differential_unresolved},
        {"terrain_beyond_grid", (double)m->terrain_beyond_grid},
    };
    for (size_t k = 0; k < sizeof f / sizeof f[0]; ++k)
        cli_json_number(o, f[k].key, f[k].v);
    cJSON_AddBoolToObject(o, "steady_converged", m->steady_converged);
    if (with_steady)
        json_steady(cJSON_AddObjectToObject(o, "steady"), veh, &m->steady);
    cJSON *x = cJSON_AddObjectToObject(o, "extra");
    for (size_t k = 0; k < m->n_extras; ++k)
        cli_json_number(x, m->extra[k].name, m->extra[k].value);
}

static void json_stat(cJSON *o, const char *key, const vds_drive_stat *s)
{
    cJSON *j = cJSON_AddObjectToObject(o, key);
    cli_json_number(j, "mean", s->mean);
    cli_json_number(j, "std", s->std);
    cli_json_number(j, "ci95_lo", s->ci95_lo);
    cli_json_number(j, "ci95_hi", s->ci95_hi);
    cli_json_number(j, "n", (double)s->n);
}

static cJSON *json_mc(const vds_drive_mc_summary *mc, unsigned mask)
{
    size_t n;
    const vds_driveline *const *all = vds_drivelines(&n);
    cJSON *o = cJSON_CreateObject();
    cli_json_number(o, "runs", (double)mc->runs);
    cJSON_AddStringToObject(o, "paired_reference", all[mc->reference]->name);
    cJSON *d = cJSON_AddObjectToObject(o, "drivelines");
    for (size_t k = 0; k < n; ++k) {
        if (!((mask >> k) & 1u))
            continue;
        const vds_drive_mc_stats *s = &mc->dl[k];
        cJSON *e = cJSON_AddObjectToObject(d, all[k]->name);
        json_stat(e, "V_mean_m_s", &s->V_mean_m_s);
        json_stat(e, "eta_mean", &s->eta_mean);
        json_stat(e, "energy_Wh_per_km", &s->energy_Wh_per_km);
        json_stat(e, "slip_power_loss_mean_W", &s->slip_power_loss_mean_W);
        json_stat(e, "circulating_power_mean_W", &s->circulating_power_mean_W);
        json_stat(e, "stuck_events", &s->stuck_events);
        json_stat(e, "path_rms_m", &s->path_rms_m);
        json_stat(e, "V_gain_percent_vs_reference", &s->V_gain_percent);
        json_stat(e, "energy_change_percent_vs_reference", &s->energy_change_percent);
        cli_json_number(e, "completed_fraction", s->completed_fraction);
        cli_json_number(e, "energy_balance_error_max", s->energy_balance_error_max);
    }
    return o;
}

static cJSON *json_all(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                       const vds_course *course, const vds_drive_config *cfg,
                       const vds_drive_result *res, const vds_drive_mc_summary *mc)
{
    char mode[400];
    vds_drive_mode_describe(cfg, veh, mode, sizeof mode);
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "command", "drive");
    cJSON_AddStringToObject(o, "vehicle", veh->name);
    cJSON_AddStringToObject(o, "terrain", ter->name);
    cJSON_AddStringToObject(o, "course", course->name);
    cJSON *m = cJSON_AddObjectToObject(o, "mode");
    cJSON_AddStringToObject(m, "name", vds_drive_mode_name(cfg->mode));
    cJSON_AddStringToObject(m, "holds_equal", mode);
    cli_json_number(m, "omega0_rad_s", cfg->mode == VDS_DRIVE_FIXED_OMEGA0 ? veh->model.omega0_rad_s : NAN);
    cli_json_number(m, "speed_m_s", cfg->mode == VDS_DRIVE_SPEED ? cfg->speed_m_s : NAN);
    cli_json_number(m, "power_W", cfg->mode == VDS_DRIVE_POWER ? cfg->power_W : NAN);
    cli_json_number(m, "F_sum_N", veh->model.F_sum_N);
    cli_json_number(o, "distance_m", cfg->distance_m);
    cli_json_number(o, "dt_s", cfg->dt_s);
    cli_json_number(o, "seed", (double)cfg->seed);
    cli_json_number(o, "V_a_star_m_s", res->V_a_star_m_s);
    size_t n;
    const vds_driveline *const *all = vds_drivelines(&n);
    cJSON *d = cJSON_AddObjectToObject(o, "drivelines");
    for (size_t k = 0; k < n; ++k)
        if ((cfg->drivelines >> k) & 1u)
            json_metrics(cJSON_AddObjectToObject(d, all[k]->name), veh, &res->metrics[k],
                         cfg->steady);
    if (mc)
        cJSON_AddItemToObject(o, "monte_carlo", json_mc(mc, cfg->drivelines));
    return o;
}

/* A number in a fixed format, or "-" when it is not finite (never "nan" in output). */
static void fixed_or_dash(char *buf, size_t cap, const char *fmt, double v)
{
    if (isfinite(v))
        snprintf(buf, cap, fmt, v);
    else
        snprintf(buf, cap, "%8s", "-");
}

static void print_text(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                       const vds_course *course, const vds_drive_config *cfg,
                       const vds_drive_result *res, const vds_drive_mc_summary *mc)
{
    char mode[400];
    vds_drive_mode_describe(cfg, veh, mode, sizeof mode);
    printf("vehicle %s on terrain %s, course %s: %.6g m, dt %.3g s, seed %lu%s\n", veh->name,
           ter->name, course->name, cfg->distance_m, cfg->dt_s, cfg->seed,
           mc ? " (first run)" : "");
    printf("mode %s\n\n", mode);
    printf("%-10s %4s %8s %7s %8s %8s %8s %8s %5s %7s %8s %9s\n", "", "done", "V [m/s]", "eta",
           "Wh/km", "slip [W]", "circ [W]", "lat [W]", "stuck", "path[m]", "V_steady", "balance");
    size_t n;
    const vds_driveline *const *all = vds_drivelines(&n);
    for (size_t k = 0; k < n; ++k) {
        if (!((cfg->drivelines >> k) & 1u))
            continue;
        const vds_drive_metrics *m = &res->metrics[k];
        char Wh[32], Vs[32];
        fixed_or_dash(Wh, sizeof Wh, "%8.1f", m->energy_Wh_per_km);
        fixed_or_dash(Vs, sizeof Vs, "%8.4f", m->V_steady_m_s);
        printf("%-10s %4s %8.4f %7.4f %8s %8.0f %8.0f %8.0f %5zu %7.3f %8s %9.1e\n",
               all[k]->name, m->completed ? "yes" : "no", m->V_mean_m_s, m->eta_mean, Wh,
               m->slip_power_loss_mean_W, m->circulating_power_mean_W,
               m->lateral_power_loss_mean_W, m->stuck_events, m->path_rms_m, Vs,
               m->energy_balance_error);
    }
    if (!mc)
        return;
    printf("\nMonte Carlo, %zu runs (means, 95 %% intervals; paired against %s):\n", mc->runs,
           all[mc->reference]->name);
    for (size_t k = 0; k < n; ++k) {
        if (!((cfg->drivelines >> k) & 1u))
            continue;
        const vds_drive_mc_stats *s = &mc->dl[k];
        printf("%-10s V %.4f [%.4f, %.4f] m/s, gain %+.3f [%+.3f, %+.3f] %%, %.1f Wh/km, "
               "stuck %.2f, completed %.0f %%\n", all[k]->name, s->V_mean_m_s.mean,
               s->V_mean_m_s.ci95_lo, s->V_mean_m_s.ci95_hi, s->V_gain_percent.mean,
               s->V_gain_percent.ci95_lo, s->V_gain_percent.ci95_hi, s->energy_Wh_per_km.mean,
               s->stuck_events.mean, 100.0 * s->completed_fraction);
    }
}

/* One run: the series of every driveline in one file, a "driveline" column first. */
static int series_csv(const char *path, const vds_vehicle_spec *veh, const vds_drive_config *cfg,
                      const vds_drive_result *res)
{
    FILE *f = cli_open_output("drive", path);
    if (!f)
        return VDS_EXIT_IO;
    const size_t nc = vds_drive_series_columns(veh->model.n);
    fprintf(f, "driveline,mode");
    for (size_t j = 0; j < nc; ++j) {
        char name[96];
        vds_drive_series_column_name(veh, j, name, sizeof name);
        fprintf(f, ",%s", name);
    }
    fputc('\n', f);
    size_t n;
    const vds_driveline *const *all = vds_drivelines(&n);
    for (size_t k = 0; k < n; ++k) {
        const vds_drive_series *s = &res->series[k];
        if (!((cfg->drivelines >> k) & 1u))
            continue;
        for (size_t r = 0; r < s->n_rows; ++r) {
            fprintf(f, "%s,%s", all[k]->name, vds_drive_mode_name(cfg->mode));
            for (size_t j = 0; j < nc; ++j)
                fprintf(f, ",%.9g", s->data[r * nc + j]);
            fputc('\n', f);
        }
    }
    return cli_close_output("drive", path, f);
}

/* Several runs: one row per run and driveline. */
static int runs_csv(const char *path, const vds_drive_config *cfg, const vds_drive_metrics *all_m,
                    size_t runs)
{
    FILE *f = cli_open_output("drive", path);
    if (!f)
        return VDS_EXIT_IO;
    size_t n;
    const vds_driveline *const *all = vds_drivelines(&n);
    fprintf(f, "seed,driveline,mode,completed,distance_m,time_s,V_mean_m_s,eta_mean,"
               "energy_Wh_per_km,motor_power_mean_W,slip_power_loss_mean_W,"
               "lateral_power_loss_mean_W,circulating_power_mean_W,brake_power_loss_mean_W,"
               "stuck_events,path_rms_m,energy_balance_error\n");
    for (size_t r = 0; r < runs; ++r)
        for (size_t k = 0; k < n; ++k) {
            if (!((cfg->drivelines >> k) & 1u))
                continue;
            const vds_drive_metrics *m = &all_m[r * n + k];
            const double v[] = {m->distance_m, m->time_s, m->V_mean_m_s, m->eta_mean,
                                m->energy_Wh_per_km, m->motor_power_mean_W,
                                m->slip_power_loss_mean_W, m->lateral_power_loss_mean_W,
                                m->circulating_power_mean_W, m->brake_power_loss_mean_W};
            fprintf(f, "%lu,%s,%s,%d", cfg->seed + r, all[k]->name, vds_drive_mode_name(cfg->mode),
                    m->completed);
            for (size_t j = 0; j < sizeof v / sizeof v[0]; ++j)
                isfinite(v[j]) ? fprintf(f, ",%.9g", v[j]) : fprintf(f, ",");
            fprintf(f, ",%zu,%.9g,%.9g\n", m->stuck_events, m->path_rms_m,
                    m->energy_balance_error);
        }
    return cli_close_output("drive", path, f);
}

/* ---- the command ------------------------------------------------------------------------- */

static int load(const drive_opts *o, vds_vehicle_spec *veh, vds_terrain_spec *ter)
{
    cli_vehicle_opt vo = {o->vehicle_file, o->preset};
    if (!vo.file && !vo.preset)
        vo.preset = "paper-4x4-ev";
    vds_vehicle_spec raw;
    int code = cli_load_vehicle("drive", &vo, &raw);
    if (code != VDS_EXIT_OK)
        return code;
    char err[VDS_ERRMSG_LEN];
    if (vds_drive_prepare_vehicle(&raw, o->reference_dynamics, veh, err) != VDS_OK) {
        fprintf(stderr, "vds drive: %s\n", err);
        return VDS_EXIT_INPUT;
    }
    cli_course_opt co = cli_course_defaults(1);
    co.terrain_file = o->terrain_file;
    co.terrain_preset = o->terrain_preset;
    return cli_load_course("drive", &co, veh, ter);
}

static int run_single(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                      const vds_course *course, vds_drive_config *cfg, vds_drive_result *res,
                      progress *p)
{
    char err[VDS_ERRMSG_LEN];
    memset(res, 0, sizeof *res);
    res->config = *cfg;
    vds_drivelines(&res->n_drivelines);
    res->V_a_star_m_s = veh->model.omega0_rad_s * vds_rolling_radius_base(&veh->model);
    if (p->enabled) {
        cfg->progress = run_progress;
        cfg->progress_ctx = p;
    }
    vds_status st = VDS_OK;
    for (size_t k = 0; k < res->n_drivelines && st == VDS_OK; ++k) {
        if (!((cfg->drivelines >> k) & 1u))
            continue;
        vds_drive_metrics *m = &res->metrics[k];
        st = vds_drive_run_one(veh, ter, course, cfg, k, cfg->seed, m,
                               cfg->keep_series ? &res->series[k] : NULL, err);
        if (st == VDS_OK && cfg->steady) /* V_steady_m_s: null in JSON, "-" in text unless converged */
            st = vds_drive_steady_metrics(veh, ter, course, cfg, k, m, err);
        ++p->done;
        p->simulated_s += m->time_s;
    }
    cfg->progress = NULL;
    if (p->enabled) {
        char rate[64];
        snprintf(rate, sizeof rate, "%zu drivelines, %.0f s simulated", p->total, p->simulated_s);
        p->last = 0.0;
        progress_show(p, 1.0, rate);
    }
    progress_end(p);
    if (st != VDS_OK) {
        fprintf(stderr, "vds drive: %s\n", err);
        return cli_exit_for_status(st);
    }
    return VDS_EXIT_OK;
}

int cmd_drive(int argc, char **argv)
{
    drive_opts o;
    memset(&o, 0, sizeof o);
    o.runs = 1;
    o.seed = 1;
    o.course = "straight";
    vds_drive_config cfg = vds_drive_config_default();
    int code = parse(argc, argv, &o, &cfg);
    if (code < 0)
        code = check(&o, &cfg);
    if (code >= 0)
        return code;
    vds_vehicle_spec veh;
    vds_terrain_spec ter;
    if ((code = load(&o, &veh, &ter)) != VDS_EXIT_OK)
        return code;
    gsl_set_error_handler_off();
    vds_course course;
    char err[VDS_ERRMSG_LEN];
    const vds_status cst = vds_course_make(o.course, cfg.distance_m, 100.0 + 40.0 * cfg.steering.lookahead_time_s,
                                           &course, err);
    if (cst != VDS_OK) {
        fprintf(stderr, "vds drive: option --course: %s\n", err);
        return cst == VDS_ERR_CONFIG ? VDS_EXIT_USAGE : cli_exit_for_status(cst);
    }
    size_t n_dl, n_sel = 0;
    vds_drivelines(&n_dl);
    for (size_t k = 0; k < n_dl; ++k)
        n_sel += (cfg.drivelines >> k) & 1u;
    progress p = {!o.quiet && isatty(STDERR_FILENO), wall_s(), 0.0, 0, n_sel, 0.0};
    vds_drive_result *res = calloc(1, sizeof *res);
    vds_drive_metrics *per_run = NULL;
    vds_drive_mc_summary mc;
    if (!res) {
        vds_course_free(&course);
        fprintf(stderr, "vds drive: out of memory\n");
        return VDS_EXIT_IO;
    }
    cfg.keep_series = o.csv && o.runs == 1;
    code = run_single(&veh, &ter, &course, &cfg, res, &p);
    if (code == VDS_EXIT_OK && o.runs > 1) {
        per_run = calloc((size_t)o.runs * n_dl, sizeof *per_run);
        p.done = 0;
        p.t0 = wall_s();
        vds_status st = per_run ? VDS_OK : VDS_ERR_NOMEM;
        if (st == VDS_OK)
            st = vds_drive_monte_carlo(&veh, &ter, &course, &cfg, (size_t)o.runs, (int)o.threads,
                                       per_run, &mc, p.enabled ? mc_progress : NULL, &p, err);
        progress_end(&p);
        if (st != VDS_OK) {
            fprintf(stderr, "vds drive: %s\n", st == VDS_ERR_NOMEM ? "out of memory" : err);
            code = cli_exit_for_status(st);
        }
    }
    const vds_drive_mc_summary *mcp = o.runs > 1 ? &mc : NULL;
    if (code == VDS_EXIT_OK && o.csv)
        code = o.runs > 1 ? runs_csv(o.csv, &cfg, per_run, (size_t)o.runs)
                          : series_csv(o.csv, &veh, &cfg, res);
    if (code == VDS_EXIT_OK) {
        if (o.json)
            code = cli_print_json(json_all(&veh, &ter, &course, &cfg, res, mcp));
        else
            print_text(&veh, &ter, &course, &cfg, res, mcp);
    }
    free(per_run);
    vds_drive_result_free(res);
    free(res);
    vds_course_free(&course);
    return code;
}
