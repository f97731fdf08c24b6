/* Shared pieces of the vds command line: exit codes, the vehicle and course options, loading
 * them, the status-to-exit-code map and JSON output. */
#ifndef VDS_CLI_COMMON_H
#define VDS_CLI_COMMON_H

#include <cjson/cJSON.h>
#include <stddef.h>

#include "cli_opt.h"
#include "cli_out.h"
#include "vds/simulate.h"
#include "vds/terrain.h"
#include "vds/vehicle.h"
#include "vds/vehicle_file.h"

/* Exit codes of the vds program (README "Exit codes", vds --help). */
enum {
    VDS_EXIT_OK = 0,
    VDS_EXIT_USAGE = 1,      /* bad command line */
    VDS_EXIT_INPUT = 2,      /* a vehicle or terrain file is invalid */
    VDS_EXIT_PHYSICS = 3,    /* the vehicle cannot move (immobilized, no equilibrium, infeasible) */
    VDS_EXIT_IO = 4,         /* a file cannot be read or written */
    VDS_EXIT_NUMERIC = 5     /* a solver or the drive integration did not converge */
};

/* The meanings --help prints for the codes every command shares. */
extern const char cli_exit_ok[], cli_exit_usage[], cli_exit_input[], cli_exit_io[],
    cli_exit_numeric[];

/* Vehicle selection: --vehicle FILE or --preset NAME (default paper-4x4). */
typedef struct {
    const char *file;
    const char *preset;
} cli_vehicle_opt;

#define CLI_VEHICLE_OPTIONS(type, member)                                                        \
    {.name = "vehicle", .kind = CLI_TEXT, .offset = offsetof(type, member.file),                 \
     .metavar = "FILE", .help = "vehicle description (JSON, docs/vehicle-file.md)",              \
     .allowed = "a readable regular file", .group = "vehicle"},                                  \
    {.name = "preset", .kind = CLI_TEXT, .offset = offsetof(type, member.preset),                \
     .metavar = "NAME", .help = "built-in vehicle", .sval = "paper-4x4",                         \
     .names = vds_vehicle_preset_names, .group = "vehicle"}

/* The course: terrain, length, step, seed (vds simulate, vds report); runs and threads are the
 * Monte Carlo's. */
typedef struct {
    const char *terrain_file, *terrain_preset;
    double distance_m, dx_m;
    long seed, runs, threads;
} cli_course_opt;

#define CLI_COURSE_OPTIONS(type, member)                                                         \
    {.name = "terrain", .kind = CLI_TEXT, .offset = offsetof(type, member.terrain_file),         \
     .metavar = "FILE", .help = "terrain description (JSON, docs/terrain-file.md)",              \
     .allowed = "a readable regular file", .group = "terrain"},                                  \
    {.name = "terrain-preset", .kind = CLI_TEXT, .offset = offsetof(type, member.terrain_preset), \
     .metavar = "NAME", .help = "built-in terrain", .sval = "nsl",                               \
     .names = vds_terrain_preset_names, .group = "terrain"},                                     \
    {.name = "distance", .kind = CLI_REAL, .offset = offsetof(type, member.distance_m),          \
     .metavar = "M", .help = "course length [m]", .dval = 1000.0, .lo = 1e-3, .hi = 1e6},        \
    {.name = "step", .kind = CLI_REAL, .offset = offsetof(type, member.dx_m), .metavar = "M",    \
     .help = "step along the course [m]; at most 2e7 steps", .dval = 0.02, .lo = 1e-6,          \
     .hi = 10.0},                                                                                \
    {.name = "seed", .kind = CLI_WHOLE, .offset = offsetof(type, member.seed), .metavar = "S",   \
     .help = "terrain seed", .dval = 1, .lo = 0, .hi = 4294967295.0}

#define CLI_THREADS_OPTION(type, member)                                                         \
    {.name = "threads", .kind = CLI_WHOLE, .offset = offsetof(type, member.threads),             \
     .metavar = "T", .help = "threads for the Monte Carlo (OpenMP); results do not depend on it", \
     .dval = 0, .deflt = "all cores", .lo = 1, .hi = 1024}

/* Parametric overrides of the vehicle's conditions (vds eval, vds optimize). */
typedef struct {
    const char *mu, *radius; /* lists, one value per wheel or one for all */
    double F_sum_N;          /* NAN: the file's */
    double grade_deg;        /* NAN: the file's */
} cli_override_opt;

#define CLI_OVERRIDE_OPTIONS(type, member)                                                       \
    {.name = "mu", .kind = CLI_LIST, .offset = offsetof(type, member.mu), .metavar = "LIST",     \
     .help = "peak friction coefficients mu_px, replacing the file's", .lo = 1e-3, .hi = 5.0},   \
    {.name = "radius", .kind = CLI_LIST, .offset = offsetof(type, member.radius),                \
     .metavar = "LIST", .help = "rolling radii in the driven mode r0 [m], replacing the file's "  \
     "(omega_0 follows when the file gives V_a*)", .lo = 0.01, .hi = 10.0},                       \
    {.name = "F-sum", .kind = CLI_REAL, .offset = offsetof(type, member.F_sum_N), .metavar = "N", \
     .help = "total resistance to motion F_sum [N] (Eq. 2), replacing the file's", .dval = NAN,  \
     .deflt = "the file's", .lo = -1e9, .hi = 1e9},                                              \
    {.name = "grade", .kind = CLI_REAL, .offset = offsetof(type, member.grade_deg),              \
     .metavar = "DEG", .help = "road grade [deg], negative downhill: F_sum changes by m g "      \
     "(sin(grade) - sin(the file's grade, 0 unless given by Eq. 2's parts)); loads unchanged",   \
     .dval = NAN, .deflt = "the file's", .lo = -89.0, .hi = 89.0}

/* Applies the overrides in the order mu, radius, F_sum, grade (docs/simulation.md, "Parametric
 * overrides"). *grade_deg gets the grade the vehicle is on afterwards (NAN: the file's). Returns
 * an exit code after a message naming the option. */
int cli_apply_overrides(const char *cmd, const cli_command *c, const cli_override_opt *o,
                        vds_vehicle_spec *spec, double *grade_deg);

/* Copies distance, step and seed into a simulation configuration. */
void cli_course_to_config(const cli_course_opt *c, vds_sim_config *cfg);
/* Checks the course and loads its terrain for the vehicle; returns an exit code. */
int cli_load_course(const char *cmd, const cli_course_opt *c, const vds_vehicle_spec *veh,
                    vds_terrain_spec *ter);

/* Loads the vehicle; returns an exit code. */
int cli_load_vehicle(const char *cmd, const cli_vehicle_opt *v, vds_vehicle_spec *spec);

/* Maps a library status to an exit code: the one place where that happens. */
/* The Monte Carlo's last seed, seed + runs - 1, within the terrain generator's 32 bits:
 * VDS_EXIT_OK, or VDS_EXIT_USAGE after a message naming --seed and --runs. */
int cli_check_last_seed(const char *cmd, long seed, long runs);

int cli_exit_for_status(vds_status st);

/**
 * The power normalization's default budget, the open differentials' wheel power in the
 * vehicle's conditions, into *P_W. When the open differentials cannot move (immobilized, no
 * equilibrium) there is none: prints a message starting with "vds CMD: " that names their state
 * and the way out (--sum P), prints {schema_version, command, status, message} on o when json
 * is set, and returns VDS_EXIT_PHYSICS; VDS_EXIT_OK otherwise (P = 0 W without load).
 */
int cli_power_reference(const char *cmd, cli_out *o, int json, const vds_vehicle_spec *spec,
                        const char *way_out, double *P_W);

/* Writes a cJSON object followed by a newline, frees it; returns an exit code (VDS_EXIT_IO if
 * out of memory; a failed write is reported when o is closed). */
int cli_print_json(const char *cmd, cli_out *o, cJSON *obj);

/* Adds a number, or null when it is not finite (never NaN in JSON); -0 as 0. */
void cli_json_number(cJSON *obj, const char *key, double v);
/* The same as a value (for arrays). */
cJSON *cli_json_value(double v);

#endif
