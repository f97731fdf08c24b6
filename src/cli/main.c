/* vds: the Virtual Driveline System command line. */
#include <signal.h>

#include "commands.h"

int main(int argc, char **argv)
{
#ifdef SIGXFSZ
    signal(SIGXFSZ, SIG_IGN); /* a file-size limit is a write error (exit 4), not a crash */
#endif
    return vds_cli_main(argc, argv);
}
