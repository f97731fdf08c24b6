/* The vds command line: the command table and the top-level --help (main.c calls it; the CLI
 * fuzzer calls it too). */
#include <stdio.h>
#include <string.h>

#include "cli_common.h"
#include "commands.h"
#include "escape.h"

#ifndef VDS_VERSION
#define VDS_VERSION "unknown"
#endif

static const char *const main_help =
    "usage: vds COMMAND [options]      (vds COMMAND --help for each command)\n"
    "\n"
    "Virtual Driveline System for electric vehicles with one motor per wheel.\n"
    "\n"
    "Commands:\n"
    "  eval      one instant: given ratios or a driveline (open, locked, vds; Eqs. 3-30)\n"
    "  sweep     the paper's Table 1 cases: Figs. 2-6 data, Table 2, zero-force ratios\n"
    "  optimize  optimal virtual gear ratios (the VDS, Eqs. 23-30)\n"
    "  simulate  the 1000 m course: the VDS's gain over open, locked and equal slip (Tables 3-4)\n"
    "  report    the whole study in one folder, fair comparisons first: CSV, figures, .md/.html\n"
    "  drive     the time-domain vehicle on a course: every driveline, the VDS on an oracle\n"
    "            and on estimates from simulated sensors, with latency (docs/dynamics.md)\n"
    "\n"
    "Vehicles: --vehicle FILE (JSON, docs/vehicle-file.md) or --preset NAME;\n"
    "built-in presets: paper-4x4 (the default; drive: paper-4x4-ev), paper-4x4-ev (with\n"
    "motor limits). Terrains: --terrain FILE\n"
    "(docs/terrain-file.md) or --terrain-preset nsl (the default).\n"
    "\n"
    "Exit codes:\n"
    "  0  success\n"
    "  1  bad command line (unknown option, malformed or out-of-range value)\n"
    "  2  invalid input file (syntax, unknown key, missing field, value out of range)\n"
    "  3  physically impossible: the vehicle cannot move (immobilized), no equilibrium,\n"
    "     the motors cannot deliver (motor-limited), or no ratios satisfy the constraints\n"
    "  4  a file cannot be read or written (standard output included), or out of memory\n"
    "  5  a solver did not converge, or a vds drive run diverged (the message says\n"
    "     what and where; with valid input, a bug: please report it)\n"
    "\n"
    "  --help      this text\n"
    "  --version   print the version\n";

static const struct {
    const char *name;
    int (*run)(cli_out *so, int argc, char **argv);
} commands[] = {
    {"eval", cmd_eval},         {"sweep", cmd_sweep},   {"optimize", cmd_optimize},
    {"simulate", cmd_simulate}, {"report", cmd_report},
    {"drive", cmd_drive},
};

int vds_cli_main(int argc, char **argv)
{
    if (argc < 2) {
        fputs(main_help, stderr);
        return VDS_EXIT_USAGE;
    }
    const char *cmd = argv[1];
    cli_out so;
    int code = -1;
    for (size_t k = 0; k < sizeof commands / sizeof commands[0] && code < 0; ++k)
        if (strcmp(cmd, commands[k].name) == 0) {
            cli_out_stdout(&so, commands[k].name);
            code = commands[k].run(&so, argc - 1, argv + 1);
        }
    if (code < 0) {
        cli_out_stdout(&so, "");
        if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0 || strcmp(cmd, "help") == 0) {
            cli_out_puts(&so, main_help);
            code = VDS_EXIT_OK;
        } else if (strcmp(cmd, "--version") == 0) {
            cli_out_printf(&so, "vds %s\n", VDS_VERSION);
            code = VDS_EXIT_OK;
        } else {
            fprintf(stderr, "vds: unknown command '%s'; allowed: eval, sweep, optimize, simulate, "
                            "report, drive (see vds --help)\n", cli_text(cmd).s);
            code = VDS_EXIT_USAGE;
        }
    }
    const int io = cli_out_close(&so); /* every byte written to standard output, or exit 4 */
    return io != VDS_EXIT_OK ? io : code;
}
