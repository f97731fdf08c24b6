/* libFuzzer harness: the command line. The input is split at newlines into arguments (at most
 * 24, each at most 255 bytes). Inputs that would write files (--csv, --out, report), read
 * arbitrary paths (--vehicle, --terrain, --course: the readers have their own harnesses) or ask
 * for long work (simulate, --points, --runs) are skipped; `drive` runs with "--distance 0.5
 * --no-steady" appended (half a metre of every driveline; a fuzzed --distance makes it a usage
 * error, which is parsed like the rest). Run it with -close_fd_mask=3: the commands print a
 * lot, and libFuzzer keeps its own report. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../src/cli/commands.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const char *const skip[] = {"--csv", "--out", "report", "simulate", "--vehicle",
                                       "--terrain", "--points", "--course", "--runs"};
    if (size > 4096)
        return 0;
    char buf[4097];
    memcpy(buf, data, size);
    buf[size] = '\0';
    if (memchr(data, '\0', size))
        return 0;
    for (size_t k = 0; k < sizeof skip / sizeof skip[0]; ++k)
        if (strstr(buf, skip[k]))
            return 0;
    char *argv[29];
    int argc = 0;
    argv[argc++] = (char *)"vds";
    char *p = buf;
    while (argc < 25) {
        char *nl = strchr(p, '\n');
        if (nl)
            *nl = '\0';
        if (strlen(p) > 255)
            return 0;
        argv[argc++] = p;
        if (!nl)
            break;
        p = nl + 1;
    }
    if (argc > 1 && strcmp(argv[1], "drive") == 0) {
        argv[argc++] = (char *)"--distance";
        argv[argc++] = (char *)"0.5";
        argv[argc++] = (char *)"--no-steady";
    }
    argv[argc] = NULL;
    const int code = vds_cli_main(argc, argv);
    if (code < 0 || code > 5)
        abort(); /* only the documented exit codes */
    return 0;
}
