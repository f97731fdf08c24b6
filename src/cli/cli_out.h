/* Where the vds program writes: standard output and files, every write checked.
 *
 * A file is written atomically: into a temporary file made by mkstemp in the target's folder,
 * then flushed, synced and renamed over the target. If anything fails the temporary is removed
 * and the previous file (if any) is left as it was: no run leaves a partial file. The first
 * failing write's errno is kept, so the message carries the operating system's reason.
 *
 * Messages start with "vds CMD:" and name the file (or "standard output") and strerror(errno).
 */
#ifndef VDS_CLI_OUT_H
#define VDS_CLI_OUT_H

#include <stddef.h>
#include <stdio.h>

#if defined(__GNUC__)
#define CLI_PRINTF(fmt, args) __attribute__((format(printf, fmt, args)))
#else
#define CLI_PRINTF(fmt, args)
#endif

/* Longest path the program writes (target or temporary). */
#define CLI_PATH_MAX 4096

typedef struct {
    FILE *f;
    const char *cmd;          /* command name for messages */
    int err;                  /* errno of the first failed write; 0 if none */
    int is_stdout;
    int atomic;               /* 1: tmp is renamed over path at close */
    char path[CLI_PATH_MAX];  /* the target ("standard output" for stdout) */
    char tmp[CLI_PATH_MAX];   /* the temporary file, when atomic */
} cli_out;

/* Opens `path` for writing (atomically when it is a regular file or does not exist; a device
 * or FIFO is written directly). Returns 0, or -1 with a message ("vds CMD: PATH: ...: reason"). */
int cli_out_open(cli_out *o, const char *cmd, const char *path);

/* Standard output behind the same checks. */
void cli_out_stdout(cli_out *o, const char *cmd);

/* Formatted and plain writes; a failure is remembered (the first errno) and later writes are
 * skipped. */
void cli_out_printf(cli_out *o, const char *fmt, ...) CLI_PRINTF(2, 3);
void cli_out_puts(cli_out *o, const char *s);
void cli_out_write(cli_out *o, const char *s, size_t n);
void cli_out_putc(cli_out *o, char c);

/* Finishes: flush, (fsync and rename for files). Returns VDS_EXIT_OK, or VDS_EXIT_IO after a
 * message; on failure the temporary is removed and the target is untouched. Standard output
 * is flushed, not closed. */
int cli_out_close(cli_out *o);

/* Abandons a file: the temporary is removed, the target untouched. Standard output: nothing. */
void cli_out_discard(cli_out *o);

/* Creates a folder and its parents (mode 0777 & ~umask). Returns 0, or -1 with errno set
 * (ENAMETOOLONG for a path of CLI_PATH_MAX or more characters). */
int cli_mkdir_p(const char *path);

/* dir/file into out[cap]; -1 with errno = ENAMETOOLONG if it does not fit. */
int cli_join_path(char *out, size_t cap, const char *dir, const char *file);

/* ---- numbers in text ----------------------------------------------------------------------- */

/* A number formatted for text output. */
typedef struct {
    char s[48];
} cli_num;

/* v with `decimals` decimals ("%.*f"); "n/a" if v is not finite; never "-0.000" (a value that
 * rounds to zero is written without a sign). */
cli_num cli_fixed(double v, int decimals);
/* The same with a sign always written ("%+.*f"); a value that rounds to zero is "+0.00". */
cli_num cli_signed(double v, int decimals);
/* "%.*g" with the same rules. */
cli_num cli_general(double v, int digits);

#endif
