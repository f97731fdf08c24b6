/* vds: the Virtual Driveline System command line. */
#include "commands.h"

int main(int argc, char **argv) { return vds_cli_main(argc, argv); }
