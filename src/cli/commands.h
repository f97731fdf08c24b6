/* The commands of the vds program; each returns an exit code (cli_common.h). */
#ifndef VDS_COMMANDS_H
#define VDS_COMMANDS_H

#include "cli_out.h"

/* The whole command line: argv[0] is the program, argv[1] the command. */
int vds_cli_main(int argc, char **argv);

/* argv[0] is the command's name; standard output is `so` (vds_cli_main closes it and turns a
 * failed write into exit code 4). */
int cmd_eval(cli_out *so, int argc, char **argv);
int cmd_sweep(cli_out *so, int argc, char **argv);
int cmd_optimize(cli_out *so, int argc, char **argv);
int cmd_simulate(cli_out *so, int argc, char **argv);
int cmd_report(cli_out *so, int argc, char **argv);
int cmd_drive(cli_out *so, int argc, char **argv);

#endif
