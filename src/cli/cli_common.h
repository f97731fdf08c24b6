/* Shared pieces of the vds command line: exit codes, option parsing, vehicle loading. */
#ifndef VDS_CLI_COMMON_H
#define VDS_CLI_COMMON_H

#include <cjson/cJSON.h>
#include <stdio.h>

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
    VDS_EXIT_NUMERIC = 5     /* a solver did not converge (a bug: please report it) */
};

/* Iterates "--name value" / "--name=value" options. */
typedef struct {
    int argc;
    char **argv;
    int i;             /* next argument */
    const char *name;  /* current option, e.g. "--ratios" */
    const char *value; /* its value, when taken */
    const char *inline_value;
    const char *cmd;   /* command name for messages */
    char name_buf[64]; /* the option name of a "--name=value" argument */
} cli_args;

void cli_args_init(cli_args *a, const char *cmd, int argc, char **argv);
/* Next option; 0 at the end. A non-option argument is an error (returns -1). */
int cli_next(cli_args *a);
/* 1 if the current option is `name`. */
int cli_is(const cli_args *a, const char *name);
/* Takes the value of the current option; NULL (and a message) if missing. */
const char *cli_value(cli_args *a);
/* Fails if the current flag was given a value with '='. */
int cli_no_value(cli_args *a);
/* Prints "vds CMD: unknown option"; returns VDS_EXIT_USAGE. */
int cli_unknown(const cli_args *a);

/* Strict number parsing of an option value; messages name the option and value. */
int cli_parse_double(const char *cmd, const char *opt, const char *text, double lo, double hi,
                     double *out);
int cli_parse_int(const char *cmd, const char *opt, const char *text, long lo, long hi, long *out);
/* Comma-separated list of exactly n numbers in (lo, hi]. */
int cli_parse_list(const char *cmd, const char *opt, const char *text, size_t n, double lo,
                   double hi, double *out);

/* Vehicle selection: --vehicle FILE or --preset NAME (default paper-4x4). */
typedef struct {
    const char *file;
    const char *preset;
} cli_vehicle_opt;
/* Handles --vehicle/--preset; 1 if the current option was one of them, -1 on error. */
int cli_vehicle_option(cli_args *a, cli_vehicle_opt *v);
/* The options every command starts with: --vehicle, --preset and --help (printing `help`).
 * Returns 0 if the current option is none of them, 1 if it was handled, 2 if help was printed
 * (the command returns VDS_EXIT_OK), -1 on error (VDS_EXIT_USAGE). */
int cli_common_option(cli_args *a, cli_vehicle_opt *v, const char *help);

/* Options of a course (vds simulate, vds report). */
typedef struct {
    const char *terrain_file, *terrain_preset;
    double distance_m, dx_m;
    long seed, runs, threads;
} cli_course_opt;
/* Defaults: nsl, 1000 m, 0.02 m, seed 1, `runs` runs, all threads. */
cli_course_opt cli_course_defaults(long runs);
/* Handles --terrain, --terrain-preset, --distance, --step, --seed, --runs, --threads with the
 * value `val`: 1 if it was one of them, 0 if not, -1 on a bad value. */
int cli_course_option(cli_args *a, const char *val, cli_course_opt *c);
/* Copies distance, step and seed into a simulation configuration. */
void cli_course_to_config(const cli_course_opt *c, vds_sim_config *cfg);
/* Checks the course and loads its terrain for the vehicle; returns an exit code. */
int cli_load_course(const char *cmd, const cli_course_opt *c, const vds_vehicle_spec *veh,
                    vds_terrain_spec *ter);

/* Loads the vehicle; returns an exit code. */
int cli_load_vehicle(const char *cmd, const cli_vehicle_opt *v, vds_vehicle_spec *spec);

/* Maps a model status to an exit code. */
int cli_exit_for_status(vds_status st);

/* Prints a cJSON object to stdout followed by a newline, frees it; returns an exit code. */
int cli_print_json(cJSON *obj);

/* Adds a number, or null when it is not finite (never NaN in JSON). */
void cli_json_number(cJSON *obj, const char *key, double v);

/* Opens an output file, printing a message on failure. */
FILE *cli_open_output(const char *cmd, const char *path);
/* Closes it; returns VDS_EXIT_OK or VDS_EXIT_IO with a message. */
int cli_close_output(const char *cmd, const char *path, FILE *f);

#endif
