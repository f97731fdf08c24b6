/* The commands of the vds program; each returns an exit code (cli_common.h). */
#ifndef VDS_COMMANDS_H
#define VDS_COMMANDS_H

int cmd_eval(int argc, char **argv);
int cmd_sweep(int argc, char **argv);
int cmd_optimize(int argc, char **argv);
int cmd_simulate(int argc, char **argv);
int cmd_report(int argc, char **argv);

#endif
