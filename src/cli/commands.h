/* The commands of the vds program; each returns an exit code (cli_common.h). */
#ifndef VDS_COMMANDS_H
#define VDS_COMMANDS_H

/* The whole command line: argv[0] is the program, argv[1] the command. */
int vds_cli_main(int argc, char **argv);

int cmd_eval(int argc, char **argv);
int cmd_sweep(int argc, char **argv);
int cmd_optimize(int argc, char **argv);
int cmd_simulate(int argc, char **argv);
int cmd_report(int argc, char **argv);
int cmd_drive(int argc, char **argv);

#endif
