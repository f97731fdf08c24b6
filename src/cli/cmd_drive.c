/* vds drive: the time-domain vehicle on a course, every driveline on the same terrain. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <gsl/gsl_errno.h>

#include "../io/decimal.h"
#include "cli_common.h"
#include "commands.h"
#include "escape.h"
#include "outputs.h"
#include "outputs_drive.h"
#include "vds/drive.h"
#include "vds/warnings.h"

/* The latency sweep: the vds driveline at each latency, tcs at these response times beside. */
#define SWEEP_MAX 16
static const double sweep_tcs_response_s[] = {0.100, 0.120};
#define SWEEP_TCS (sizeof sweep_tcs_response_s / sizeof sweep_tcs_response_s[0])

typedef struct {
    cli_vehicle_opt vehicle;
    const char *terrain_file, *terrain_preset, *course, *mode, *csv, *latency_ms;
    double speed, distance, dt, csv_every, tcs_response;
    unsigned drivelines;
    long seed, runs, threads;
    int json, quiet, reference_dynamics, no_steady;
    double latency_s[SWEEP_MAX]; /* from --latency-ms, in s */
    size_t n_latency;
} drive_args;

/* The registry's names with their indices (checked against vds_drivelines() at run time). */
static const cli_choice driveline_choices[] = {
    {"open", 0, 0},      {"locked", 1, 0},  {"lsd", 2, 0},        {"tcs", 3, 0},
    {"ev-torque", 4, 0}, {"ev-slip", 5, 0}, {"vds-oracle", 6, 0}, {"vds", 7, 0},
    {NULL, 0, 0},
};


static const cli_opt drive_opts[] = {
    {.name = "vehicle", .kind = CLI_TEXT, .offset = offsetof(drive_args, vehicle.file),
     .metavar = "FILE", .help = "vehicle description (JSON, docs/vehicle-file.md); needs its "
     "geometry and dynamics", .allowed = "a readable regular file", .group = "vehicle"},
    {.name = "preset", .kind = CLI_TEXT, .offset = offsetof(drive_args, vehicle.preset),
     .metavar = "NAME", .help = "built-in vehicle", .sval = "paper-4x4-ev",
     .names = vds_vehicle_preset_names, .group = "vehicle"},
    {.name = "reference-dynamics", .kind = CLI_SET,
     .offset = offsetof(drive_args, reference_dynamics),
     .help = "fill missing dynamics fields with the reference values of docs/dynamics.md "
             "(otherwise a missing field is an error)"},
    {.name = "terrain", .kind = CLI_TEXT, .offset = offsetof(drive_args, terrain_file),
     .metavar = "FILE", .help = "terrain description (JSON, docs/terrain-file.md)",
     .allowed = "a readable regular file", .group = "terrain"},
    {.name = "terrain-preset", .kind = CLI_TEXT, .offset = offsetof(drive_args, terrain_preset),
     .metavar = "NAME", .help = "built-in terrain", .sval = "nsl",
     .names = vds_terrain_preset_names, .group = "terrain"},
    {.name = "course", .kind = CLI_TEXT, .offset = offsetof(drive_args, course),
     .metavar = "C", .help = "the path of the rear axle centre: straight, circle:R (a left turn, "
     "R in m) or a course file (docs/dynamics.md)", .sval = "straight",
     .allowed = "straight, circle:R with 2 <= R <= 1e6, or a readable course file"},
    {.name = "mode", .kind = CLI_TEXT, .offset = offsetof(drive_args, mode), .metavar = "M",
     .help = "what is held equal: fixed-omega0 (omega_0, the paper's setting), speed (a driver "
             "holds --speed), power:P (the motors' total power held at P W)",
     .sval = "fixed-omega0", .allowed = "fixed-omega0, speed, power:P with 1 <= P <= 1e7"},
    {.name = "speed", .kind = CLI_REAL, .offset = offsetof(drive_args, speed), .metavar = "V",
     .help = "target speed of --mode speed [m/s] (below 0.2 m/s the vehicle would count as "
     "stuck)", .dval = NAN, .deflt = "none", .lo = 0.2, .hi = 30.0},
    {.name = "distance", .kind = CLI_REAL, .offset = offsetof(drive_args, distance),
     .metavar = "M", .help = "course distance [m]", .dval = 1000.0, .lo = 0.0, .lo_open = 1,
     .hi = 1e5},
    {.name = "dt", .kind = CLI_REAL, .offset = offsetof(drive_args, dt), .metavar = "S",
     .help = "plant step [s]", .dval = 0.001, .lo = 1e-5, .hi = 0.01},
    {.name = "drivelines", .kind = CLI_CHOICES, .offset = offsetof(drive_args, drivelines),
     .metavar = "LIST", .help = "the drivelines to compare (docs/dynamics.md)",
     .choices = driveline_choices, .ival = 0, .deflt = "all eight"},
    {.name = "seed", .kind = CLI_WHOLE, .offset = offsetof(drive_args, seed), .metavar = "S",
     .help = "terrain seed", .dval = 1, .lo = 0, .hi = 4294967295.0},
    {.name = "runs", .kind = CLI_WHOLE, .offset = offsetof(drive_args, runs), .metavar = "N",
     .help = "Monte Carlo over seeds S .. S+N-1, every driveline on each seed's terrain",
     .dval = 1, .lo = 1, .hi = 100000},
    {.name = "threads", .kind = CLI_WHOLE, .offset = offsetof(drive_args, threads),
     .metavar = "T", .help = "threads for the Monte Carlo (OpenMP); results do not depend on it",
     .dval = 0, .deflt = "all cores", .lo = 1, .hi = 1024},
    {.name = "csv", .kind = CLI_TEXT, .offset = offsetof(drive_args, csv), .metavar = "FILE",
     .help = "one run: the time series of every driveline; several runs: one row per run and "
             "driveline (written whole or not at all)"},
    {.name = "csv-every", .kind = CLI_REAL, .offset = offsetof(drive_args, csv_every),
     .metavar = "S", .help = "time between series rows [s], at least --dt", .dval = 0.01,
     .lo = 1e-5, .hi = 10.0},
    {.name = "tcs-response", .kind = CLI_REAL, .offset = offsetof(drive_args, tcs_response),
     .metavar = "S", .help = "response time of the tcs driveline [s]", .dval = 0.110,
     .lo = 0.0, .lo_open = 1, .hi = 1.0},
    {.name = "latency-ms", .kind = CLI_TEXT, .offset = offsetof(drive_args, latency_ms),
     .metavar = "LIST", .help = "sense-to-actuate latency of the vds driveline [ms]; several "
     "values (0,25,50,100,150) add a latency sweep: vds at each, tcs at 100 and 120 ms beside "
     "(one run only)", .sval = "10",
     .allowed = "1 to 16 different comma-separated values 0 <= L <= 500"},
    {.name = "no-steady", .kind = CLI_SET, .offset = offsetof(drive_args, no_steady),
     .help = "skip the steady state on uniform soil (V_steady_m_s)"},
    {.name = "json", .kind = CLI_SET, .offset = offsetof(drive_args, json),
     .help = "print one JSON object (docs/dynamics.md, \"Metrics and output\")"},
    {.name = "quiet", .kind = CLI_SET, .offset = offsetof(drive_args, quiet),
     .help = "no progress on the terminal (there is none when stderr is not one)"},
};

static const cli_exit_doc drive_exits[] = {
    {0, cli_exit_ok},
    {1, "bad command line: unknown option, missing or malformed value, value out of range; or a "
        "mode the vehicle cannot run (speed mode with F_sum <= 0, a start beyond the model's "
        "100 m/s domain)"},
    {2, "invalid vehicle, terrain or course file, or a vehicle without the geometry and dynamics "
        "vds drive needs"},
    {3, "the vehicle cannot move on the nominal soil (no state to start from), the mode's start "
        "turns the wheels at or above a motor's speed limit (motor-limited), or every driveline "
        "ended stuck before the end of the course"},
    {4, cli_exit_io},
    {5, "a run diverged (a state not finite, a wheel lifting off, overspeed, energy from nowhere or "
        "an energy balance beyond 1 %): the message says what, when and which vehicle value looks "
        "wrong (docs/dynamics.md, Diverged runs)"},
};

static const cli_command drive_cmd = {
    "drive",
    "Drives the time-domain vehicle (docs/dynamics.md: planar body, wheel spin, relaxed tyre\n"
    "slips with Eq. 25 under combined slip, load transfer, motors with lag and limits) along a\n"
    "course with each driveline, every driveline on the same terrain realization, and reports\n"
    "speed, energy, slip and circulating power, stuck events, path error, the energy balance and\n"
    "the steady speed on uniform soil. Every output says what the mode holds equal.\n",
    drive_opts, CLI_COUNT(drive_opts), drive_exits, CLI_COUNT(drive_exits)};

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
    if (strncmp(text, "power:", 6) == 0 && decimal_syntax(text + 6)) {
        char *end;
        const double P = strtod(text + 6, &end);
        if (end != text + 6 && *end == '\0' && P >= 1.0 && P <= 1e7) {
            cfg->mode = VDS_DRIVE_POWER;
            cfg->power_W = P;
            return 1;
        }
    }
    fprintf(stderr, "vds drive: option --mode: value '%s' is not allowed; allowed: fixed-omega0, "
                    "speed, power:P with 1 <= P <= 1e7 (P in W, a decimal number)\n", cli_text(text).s);
    return 0;
}

/* --latency-ms: comma-separated milliseconds, each 0 <= L <= 500 (the option parser's numbers:
 * no subnormal), no value twice, into seconds. */
static int parse_latencies(drive_args *a)
{
    const cli_opt item_opt = {.name = "latency-ms", .kind = CLI_REAL, .lo = 0.0,
                              .hi = 1000.0 * VDS_DRIVE_LATENCY_MAX_S};
    const char *p = a->latency_ms;
    a->n_latency = 0;
    for (;;) {
        char item[64], label[64];
        const size_t len = strcspn(p, ",");
        if (len == 0 || len >= sizeof item || a->n_latency == SWEEP_MAX)
            break;
        memcpy(item, p, len);
        item[len] = '\0';
        snprintf(label, sizeof label, "--latency-ms (item %zu)", a->n_latency + 1);
        double L;
        if (!cli_parse_real("drive", label, item, &item_opt, &L))
            return 0;
        for (size_t j = 0; j < a->n_latency; ++j)
            if (a->latency_s[j] == 1e-3 * L) {
                fprintf(stderr, "vds drive: option --latency-ms: value %s repeats (items %zu and "
                                "%zu); allowed: 1 to %d different comma-separated numbers "
                                "0 <= L <= %g (ms)\n", cli_text(item).s, j + 1, a->n_latency + 1,
                        SWEEP_MAX, 1000.0 * VDS_DRIVE_LATENCY_MAX_S);
                return 0;
            }
        a->latency_s[a->n_latency++] = 1e-3 * L;
        if (p[len] == '\0')
            return 1;
        p += len + 1;
    }
    fprintf(stderr, "vds drive: option --latency-ms: value '%s' is not allowed; allowed: 1 to %d "
                    "different comma-separated numbers 0 <= L <= %g (ms)\n",
            cli_text(a->latency_ms).s, SWEEP_MAX, 1000.0 * VDS_DRIVE_LATENCY_MAX_S);
    return 0;
}

/* The options into the configuration, with the checks across options; returns an exit code. */
static int configure(drive_args *a, vds_drive_config *cfg)
{
    size_t n;
    const vds_driveline *const *all = vds_drivelines(&n);
    for (size_t k = 0; k < n; ++k) /* the choices table must be the registry */
        if (!driveline_choices[k].name || strcmp(driveline_choices[k].name, all[k]->name) != 0) {
            fprintf(stderr, "vds drive: internal error: driveline %s is not in the option table\n",
                    all[k]->name);
            return VDS_EXIT_NUMERIC;
        }
    if (!parse_mode(a->mode, cfg) || !parse_latencies(a))
        return VDS_EXIT_USAGE;
    if (cli_check_last_seed("drive", a->seed, a->runs) != VDS_EXIT_OK)
        return VDS_EXIT_USAGE;
    if (a->n_latency > 1 && a->runs > 1) {
        fprintf(stderr, "vds drive: option --latency-ms: a sweep (%zu values) needs --runs 1\n",
                a->n_latency);
        return VDS_EXIT_USAGE;
    }
    if (cfg->mode == VDS_DRIVE_SPEED && isnan(a->speed)) {
        fprintf(stderr, "vds drive: --mode speed needs --speed V (the speed the driver holds)\n");
        return VDS_EXIT_USAGE;
    }
    if (cfg->mode != VDS_DRIVE_SPEED && !isnan(a->speed)) {
        fprintf(stderr, "vds drive: option --speed: it is the target of --mode speed; the mode is "
                        "%s\n", vds_drive_mode_name(cfg->mode));
        return VDS_EXIT_USAGE;
    }
    if (a->csv_every < a->dt) {
        fprintf(stderr, "vds drive: option --csv-every: value %s is below the step --dt %s\n",
                cli_general(a->csv_every, 6).s, cli_general(a->dt, 6).s);
        return VDS_EXIT_USAGE;
    }
    cfg->speed_m_s = a->speed;
    cfg->distance_m = a->distance;
    cfg->dt_s = a->dt;
    cfg->seed = (unsigned long)a->seed;
    cfg->series_every_s = a->csv_every;
    cfg->params.tcs_response_s = a->tcs_response;
    cfg->params.latency_s = a->latency_s[0];
    cfg->steady = !a->no_steady;
    if (a->drivelines)
        cfg->drivelines = a->drivelines;
    char err[VDS_ERRMSG_LEN];
    if (vds_drive_check_config(cfg, err) != VDS_OK) {
        fprintf(stderr, "vds drive: %s\n", err);
        return VDS_EXIT_USAGE;
    }
    return VDS_EXIT_OK;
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
                       const vds_drive_result *res, const vds_drive_mc_summary *mc,
                       const vds_warnings *w)
{
    char mode[400];
    vds_drive_mode_describe(cfg, veh, mode, sizeof mode);
    cJSON *o = out_json_object();
    out_warnings_json(o, w);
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
    cli_json_number(o, "vds_latency_ms", 1e3 * cfg->params.latency_s);
    size_t n;
    const vds_driveline *const *all = vds_drivelines(&n);
    cJSON *d = cJSON_AddObjectToObject(o, "drivelines");
    for (size_t k = 0; k < n; ++k)
        if ((cfg->drivelines >> k) & 1u)
            out_drive_metrics_json(cJSON_AddObjectToObject(d, all[k]->name), veh, &res->metrics[k],
                         cfg->steady);
    if (mc)
        cJSON_AddItemToObject(o, "monte_carlo", json_mc(mc, cfg->drivelines));
    return o;
}

static void print_text(cli_out *o, const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                       const vds_course *course, const vds_drive_config *cfg,
                       const vds_drive_result *res, const vds_drive_mc_summary *mc)
{
    char mode[400];
    vds_drive_mode_describe(cfg, veh, mode, sizeof mode);
    cli_out_printf(o, "vehicle %s on terrain %s, course %s: %s m, dt %s s, seed %lu%s\n",
                   cli_text(veh->name).s, cli_text(ter->name).s, cli_text(course->name).s,
                   cli_general(cfg->distance_m, 6).s, cli_general(cfg->dt_s, 3).s, cfg->seed,
                   mc ? " (first run)" : "");
    cli_out_printf(o, "mode %s\n\n", mode);
    cli_out_printf(o, "%-10s %4s %8s %7s %8s %8s %8s %8s %5s %7s %8s %9s\n", "", "done",
                   "V [m/s]", "eta", "Wh/km", "slip [W]", "circ [W]", "lat [W]", "stuck",
                   "path[m]", "V_steady", "balance");
    size_t n;
    const vds_driveline *const *all = vds_drivelines(&n);
    for (size_t k = 0; k < n; ++k) {
        if (!((cfg->drivelines >> k) & 1u))
            continue;
        const vds_drive_metrics *m = &res->metrics[k];
        cli_out_printf(o, "%-10s %4s %8s %7s %8s %8s %8s %8s %5zu %7s %8s %9s\n", all[k]->name,
                       m->completed ? "yes" : "no", cli_fixed(m->V_mean_m_s, 4).s,
                       cli_fixed(m->eta_mean, 4).s, cli_fixed(m->energy_Wh_per_km, 1).s,
                       cli_fixed(m->slip_power_loss_mean_W, 0).s,
                       cli_fixed(m->circulating_power_mean_W, 0).s,
                       cli_fixed(m->lateral_power_loss_mean_W, 0).s, m->stuck_events,
                       cli_fixed(m->path_rms_m, 3).s, cli_fixed(m->V_steady_m_s, 4).s,
                       cli_general(m->energy_balance_error, 2).s);
    }
    if (!mc)
        return;
    cli_out_printf(o, "\nMonte Carlo, %zu runs (means, 95 %% intervals; paired against %s):\n",
                   mc->runs, all[mc->reference]->name);
    for (size_t k = 0; k < n; ++k) {
        if (!((cfg->drivelines >> k) & 1u))
            continue;
        const vds_drive_mc_stats *s = &mc->dl[k];
        cli_out_printf(o, "%-10s V %s [%s, %s] m/s, gain %s [%s, %s] %%, %s Wh/km, stuck %s, "
                          "completed %s %%\n", all[k]->name, cli_fixed(s->V_mean_m_s.mean, 4).s,
                       cli_fixed(s->V_mean_m_s.ci95_lo, 4).s, cli_fixed(s->V_mean_m_s.ci95_hi, 4).s,
                       cli_signed(s->V_gain_percent.mean, 3).s,
                       cli_signed(s->V_gain_percent.ci95_lo, 3).s,
                       cli_signed(s->V_gain_percent.ci95_hi, 3).s,
                       cli_fixed(s->energy_Wh_per_km.mean, 1).s, cli_fixed(s->stuck_events.mean, 2).s,
                       cli_fixed(100.0 * s->completed_fraction, 0).s);
    }
}

/* One run: the series of every driveline in one file, a "driveline" column first. */
static int series_csv(const char *path, const vds_vehicle_spec *veh, const vds_drive_config *cfg,
                      const vds_drive_result *res)
{
    return out_drive_series_csv("drive", path, veh, cfg->mode, res->series, cfg->drivelines);
}

/* Several runs: one row per run and driveline. */
static int runs_csv(const char *path, const vds_drive_config *cfg, const vds_drive_metrics *all_m,
                    size_t runs)
{
    cli_out f;
    if (cli_out_open(&f, "drive", path) != 0)
        return VDS_EXIT_IO;
    size_t n;
    const vds_driveline *const *all = vds_drivelines(&n);
    cli_out_puts(&f, "seed,driveline,mode,completed,distance_m,time_s,V_mean_m_s,eta_mean,"
                     "energy_Wh_per_km,motor_power_mean_W,slip_power_loss_mean_W,"
                     "lateral_power_loss_mean_W,circulating_power_mean_W,brake_power_loss_mean_W,"
                     "path_rms_m,energy_balance_error,stuck_events\n");
    for (size_t r = 0; r < runs; ++r)
        for (size_t k = 0; k < n; ++k) {
            if (!((cfg->drivelines >> k) & 1u))
                continue;
            const vds_drive_metrics *m = &all_m[r * n + k];
            const double v[] = {m->distance_m, m->time_s, m->V_mean_m_s, m->eta_mean,
                                m->energy_Wh_per_km, m->motor_power_mean_W,
                                m->slip_power_loss_mean_W, m->lateral_power_loss_mean_W,
                                m->circulating_power_mean_W, m->brake_power_loss_mean_W,
                                m->path_rms_m, m->energy_balance_error};
            cli_out_printf(&f, "%lu,%s,%s,%d", cfg->seed + r, all[k]->name,
                           vds_drive_mode_name(cfg->mode), m->completed);
            for (size_t j = 0; j < sizeof v / sizeof v[0]; ++j) { /* empty or a number, not "-0" */
                cli_out_putc(&f, ',');
                out_csv_number(&f, v[j], 9);
            }
            cli_out_printf(&f, ",%zu\n", m->stuck_events);
        }
    return cli_out_close(&f);
}

/* ---- the command ------------------------------------------------------------------------- */

/* A library message; one about the vehicle ("vehicle NAME: ...") also names its file, when the
 * vehicle came from one (`context` "latency sweep: " or ""). */
static void vehicle_error(const char *vehicle_file, const char *context, const char *err)
{
    if (vehicle_file && strncmp(err, "vehicle ", 8) == 0)
        fprintf(stderr, "vds drive: %s%s: %s\n", context, cli_text(vehicle_file).s, err);
    else
        fprintf(stderr, "vds drive: %s%s\n", context, err);
}

static int load(const drive_args *a, vds_vehicle_spec *veh, vds_terrain_spec *ter)
{
    vds_vehicle_spec raw;
    int code = cli_load_vehicle("drive", &a->vehicle, &raw);
    if (code != VDS_EXIT_OK)
        return code;
    char err[VDS_ERRMSG_LEN];
    if (vds_drive_prepare_vehicle(&raw, a->reference_dynamics, veh, err) != VDS_OK) {
        /* the library names the vehicle; a file is named by its path too */
        if (a->vehicle.file)
            fprintf(stderr, "vds drive: %s: %s\n", cli_text(a->vehicle.file).s, err);
        else
            fprintf(stderr, "vds drive: %s\n", err);
        return VDS_EXIT_INPUT;
    }
    cli_course_opt co;
    memset(&co, 0, sizeof co);
    co.terrain_file = a->terrain_file;
    co.terrain_preset = a->terrain_file ? NULL : a->terrain_preset;
    co.distance_m = a->distance;
    co.dx_m = 0.02;
    return cli_load_course("drive", &co, veh, ter);
}

static int run_single(const char *vehicle_file, const vds_vehicle_spec *veh,
                      const vds_terrain_spec *ter, const vds_course *course,
                      vds_drive_config *cfg, vds_drive_result *res, progress *p)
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
        if (st == VDS_OK && cfg->steady) /* V_steady_m_s: null in JSON, "n/a" in text unless converged */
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
        vehicle_error(vehicle_file, "", err);
        return cli_exit_for_status(st);
    }
    return VDS_EXIT_OK;
}

/* The Monte Carlo after the first run; returns an exit code. */
static int run_many(const drive_args *a, const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                    const vds_course *course, const vds_drive_config *cfg, progress *p,
                    vds_drive_metrics **per_run, vds_drive_mc_summary *mc)
{
    size_t n_dl;
    vds_drivelines(&n_dl);
    *per_run = calloc((size_t)a->runs * n_dl, sizeof **per_run);
    p->done = 0;
    p->t0 = wall_s();
    char err[VDS_ERRMSG_LEN] = "out of memory";
    vds_status st = *per_run ? VDS_OK : VDS_ERR_NOMEM;
    if (st == VDS_OK)
        st = vds_drive_monte_carlo(veh, ter, course, cfg, (size_t)a->runs, (int)a->threads,
                                   *per_run, mc, p->enabled ? mc_progress : NULL, p, err);
    progress_end(p);
    if (st != VDS_OK) {
        vehicle_error(a->vehicle.file, "", err);
        return cli_exit_for_status(st);
    }
    return VDS_EXIT_OK;
}

/* ---- the latency sweep ------------------------------------------------------------------ */

typedef struct {
    size_t n;                              /* latencies; 0: no sweep */
    double latency_s[SWEEP_MAX];
    vds_drive_metrics vds[SWEEP_MAX];      /* the vds driveline at each latency */
    vds_drive_metrics tcs[SWEEP_TCS];      /* tcs at sweep_tcs_response_s */
} latency_sweep;

/* Every latency on the first run's terrain (steady states are not part of the sweep). */
static int run_sweep(const drive_args *a, const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                     const vds_course *course, const vds_drive_config *cfg, latency_sweep *sw)
{
    char err[VDS_ERRMSG_LEN];
    const int k_vds = vds_driveline_index("vds"), k_tcs = vds_driveline_index("tcs");
    vds_status st = k_vds >= 0 && k_tcs >= 0 ? VDS_OK : VDS_ERR_CONFIG;
    snprintf(err, sizeof err, "internal error: the vds and tcs drivelines are not registered");
    sw->n = a->n_latency;
    for (size_t j = 0; j < sw->n && st == VDS_OK; ++j) {
        vds_drive_config c = *cfg;
        c.params.latency_s = sw->latency_s[j] = a->latency_s[j];
        st = vds_drive_run_one(veh, ter, course, &c, (size_t)k_vds, c.seed, &sw->vds[j], NULL, err);
    }
    for (size_t j = 0; j < SWEEP_TCS && st == VDS_OK; ++j) {
        vds_drive_config c = *cfg;
        c.params.tcs_response_s = sweep_tcs_response_s[j];
        st = vds_drive_run_one(veh, ter, course, &c, (size_t)k_tcs, c.seed, &sw->tcs[j], NULL, err);
    }
    if (st != VDS_OK) {
        vehicle_error(a->vehicle.file, "latency sweep: ", err);
        return cli_exit_for_status(st);
    }
    return VDS_EXIT_OK;
}

static cJSON *json_sweep(const vds_vehicle_spec *veh, const latency_sweep *sw)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "note", "the vds driveline at each sense-to-actuate latency and "
                            "the reactive brake traction control (tcs) at its response times, "
                            "on the first run's terrain and mode");
    cJSON *v = cJSON_AddArrayToObject(o, "vds");
    for (size_t j = 0; j < sw->n; ++j) {
        cJSON *e = cJSON_CreateObject();
        cli_json_number(e, "latency_ms", 1e3 * sw->latency_s[j]);
        out_drive_metrics_json(e, veh, &sw->vds[j], 0);
        cJSON_AddItemToArray(v, e);
    }
    cJSON *t = cJSON_AddArrayToObject(o, "tcs");
    for (size_t j = 0; j < SWEEP_TCS; ++j) {
        cJSON *e = cJSON_CreateObject();
        cli_json_number(e, "response_ms", 1e3 * sweep_tcs_response_s[j]);
        out_drive_metrics_json(e, veh, &sw->tcs[j], 0);
        cJSON_AddItemToArray(t, e);
    }
    return o;
}

static void sweep_row(cli_out *o, const char *what, double ms, const vds_drive_metrics *m)
{
    cli_out_printf(o, "%-4s %6s ms %4s %8s %7s %8s %8s %5zu\n", what, cli_fixed(ms, 0).s,
                   m->completed ? "yes" : "no", cli_fixed(m->V_mean_m_s, 4).s,
                   cli_fixed(m->eta_mean, 4).s, cli_fixed(m->energy_Wh_per_km, 1).s,
                   cli_fixed(m->slip_power_loss_mean_W, 0).s, m->stuck_events);
}

static void print_sweep(cli_out *o, const latency_sweep *sw)
{
    cli_out_printf(o, "\nlatency sweep (vds at each sense-to-actuate latency; tcs at its response "
                      "times):\n%-4s %9s %4s %8s %7s %8s %8s %5s\n", "", "latency", "done",
                   "V [m/s]", "eta", "Wh/km", "slip [W]", "stuck");
    for (size_t j = 0; j < sw->n; ++j)
        sweep_row(o, "vds", 1e3 * sw->latency_s[j], &sw->vds[j]);
    for (size_t j = 0; j < SWEEP_TCS; ++j)
        sweep_row(o, "tcs", 1e3 * sweep_tcs_response_s[j], &sw->tcs[j]);
}

/* 1 when every selected driveline of the first run stopped for good before the end. */
static int every_driveline_stuck(const vds_drive_config *cfg, const vds_drive_result *res)
{
    for (size_t k = 0; k < res->n_drivelines; ++k)
        if (((cfg->drivelines >> k) & 1u) &&
            (res->metrics[k].completed || !res->metrics[k].ended_stuck))
            return 0;
    return 1;
}

int cmd_drive(cli_out *so, int argc, char **argv)
{
    drive_args a;
    const int parsed = cli_parse(&drive_cmd, so, argc, argv, &a);
    if (parsed != CLI_PARSED)
        return parsed == CLI_HELP ? VDS_EXIT_OK : VDS_EXIT_USAGE;
    vds_drive_config cfg = vds_drive_config_default();
    int code = configure(&a, &cfg);
    vds_vehicle_spec veh;
    vds_terrain_spec ter;
    vds_warnings warn;
    vds_warnings_init(&warn);
    if (code != VDS_EXIT_OK || (code = load(&a, &veh, &ter)) != VDS_EXIT_OK)
        return code;
    vds_check_vehicle(&veh, NAN, &warn);
    out_warnings_print("drive", &warn);
    char serr[VDS_ERRMSG_LEN];
    if (vds_drive_check_sensors(&veh, &cfg, serr) != VDS_OK) {
        fprintf(stderr, "vds drive: %s: %s\n",
                a.vehicle.file ? cli_text(a.vehicle.file).s : "the preset", serr);
        return VDS_EXIT_INPUT;
    }
    gsl_set_error_handler_off();
    vds_course course;
    char err[VDS_ERRMSG_LEN];
    const vds_status cst = vds_course_make(a.course, cfg.distance_m,
                                           100.0 + 40.0 * cfg.steering.lookahead_time_s, &course, err);
    if (cst != VDS_OK) {
        /* the library's messages about a course file name its path (escaped) */
        fprintf(stderr, "vds drive: option --course: %s\n", err);
        return cst == VDS_ERR_CONFIG ? VDS_EXIT_USAGE : cli_exit_for_status(cst);
    }
    size_t n_dl, n_sel = 0;
    vds_drivelines(&n_dl);
    for (size_t k = 0; k < n_dl; ++k)
        n_sel += (cfg.drivelines >> k) & 1u;
    progress p = {!a.quiet && isatty(STDERR_FILENO), wall_s(), 0.0, 0, n_sel, 0.0};
    vds_drive_result *res = calloc(1, sizeof *res);
    vds_drive_metrics *per_run = NULL;
    vds_drive_mc_summary mc;
    if (!res) {
        vds_course_free(&course);
        fprintf(stderr, "vds drive: out of memory\n");
        return VDS_EXIT_IO;
    }
    cfg.keep_series = a.csv && a.runs == 1;
    code = run_single(a.vehicle.file, &veh, &ter, &course, &cfg, res, &p);
    if (code == VDS_EXIT_OK && a.runs > 1)
        code = run_many(&a, &veh, &ter, &course, &cfg, &p, &per_run, &mc);
    latency_sweep *sw = calloc(1, sizeof *sw);
    if (!sw)
        code = VDS_EXIT_IO;
    else if (code == VDS_EXIT_OK && a.n_latency > 1)
        code = run_sweep(&a, &veh, &ter, &course, &cfg, sw);
    const vds_drive_mc_summary *mcp = a.runs > 1 ? &mc : NULL;
    if (code == VDS_EXIT_OK && a.csv)
        code = a.runs > 1 ? runs_csv(a.csv, &cfg, per_run, (size_t)a.runs)
                          : series_csv(a.csv, &veh, &cfg, res);
    if (code == VDS_EXIT_OK) {
        if (a.json) {
            cJSON *j = json_all(&veh, &ter, &course, &cfg, res, mcp, &warn);
            if (j && sw->n)
                cJSON_AddItemToObject(j, "latency_sweep", json_sweep(&veh, sw));
            code = cli_print_json("drive", so, j);
        } else {
            print_text(so, &veh, &ter, &course, &cfg, res, mcp);
            if (sw->n)
                print_sweep(so, sw);
        }
    }
    if (code == VDS_EXIT_OK && every_driveline_stuck(&cfg, res)) {
        fprintf(stderr, "vds drive: every driveline ended stuck before the end of the course (the "
                        "vehicle cannot cross this terrain in this mode; distances above)\n");
        code = VDS_EXIT_PHYSICS;
    }
    free(sw);
    free(per_run);
    vds_drive_result_free(res);
    free(res);
    vds_course_free(&course);
    return code;
}
