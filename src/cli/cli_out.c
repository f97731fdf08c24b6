#define _XOPEN_SOURCE 700
#include "cli_out.h"
#include "escape.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli_common.h"

static void remember(cli_out *o)
{
    if (!o->err)
        o->err = errno ? errno : EIO;
}

static void message(const cli_out *o, const char *what, int err)
{
    fprintf(stderr, "vds%s%s: %s: %s: %s\n", o->cmd[0] ? " " : "", o->cmd, cli_text(o->path).s,
            what, strerror(err));
}

/* The folder part of path ("." if none) into dir[cap]. */
static void folder_of(const char *path, char *dir, size_t cap)
{
    const char *slash = strrchr(path, '/');
    if (!slash)
        snprintf(dir, cap, ".");
    else if (slash == path)
        snprintf(dir, cap, "/");
    else
        snprintf(dir, cap, "%.*s", (int)(slash - path), path);
}

/* The temporary's name "DIR/.BASE.XXXXXX" for target path (".vds-tmp.XXXXXX" when BASE is so
 * long that the name would pass the file system's limit); -1 if too long. */
static int temp_name(const char *path, char *tmp, size_t cap)
{
    const char *slash = strrchr(path, '/');
    const char *base = slash ? slash + 1 : path;
    if (strlen(base) > 200)
        base = "vds-tmp";
    const int n = slash ? snprintf(tmp, cap, "%.*s/.%s.XXXXXX", (int)(slash - path), path, base)
                        : snprintf(tmp, cap, ".%s.XXXXXX", base);
    return n < 0 || (size_t)n >= cap ? -1 : 0;
}

static mode_t file_mode(const struct stat *existing)
{
    if (existing)
        return existing->st_mode & 07777;
    const mode_t mask = umask(0);
    umask(mask);
    return 0666 & ~mask;
}

/* Where a symbolic link leads: its target's real path when it exists, or (a dangling link) the
 * path it names, resolved against the link's folder. 0, or -1 with errno. */
static int follow_link(const char *path, char *out, size_t cap)
{
    char resolved[PATH_MAX];
    if (realpath(path, resolved)) {
        if (strlen(resolved) >= cap)
            return errno = ENAMETOOLONG, -1;
        snprintf(out, cap, "%s", resolved);
        return 0;
    }
    char target[PATH_MAX];
    const ssize_t n = readlink(path, target, sizeof target - 1);
    if (n < 0)
        return -1;
    target[n] = '\0';
    char dir[CLI_PATH_MAX];
    folder_of(path, dir, sizeof dir);
    const int len = target[0] == '/' ? snprintf(out, cap, "%s", target)
                                     : snprintf(out, cap, "%s/%s", dir, target);
    return len < 0 || (size_t)len >= cap ? (errno = ENAMETOOLONG, -1) : 0;
}

/* A device or FIFO, written in place. Opened without blocking, so that a FIFO nobody reads is
 * an error (ENXIO) rather than a hang; then blocking again for the writes. */
static int open_direct(cli_out *o)
{
    const int fd = open(o->path, O_WRONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        message(o, errno == ENXIO ? "cannot open for writing (a FIFO that no process reads)"
                                  : "cannot open for writing", errno);
        return -1;
    }
    const int fl = fcntl(fd, F_GETFL);
    if (fl < 0 || fcntl(fd, F_SETFL, fl & ~O_NONBLOCK) != 0 || !(o->f = fdopen(fd, "w"))) {
        message(o, "cannot open for writing", errno);
        close(fd);
        return -1;
    }
    return 0;
}

int cli_out_open(cli_out *o, const char *cmd, const char *path)
{
    memset(o, 0, sizeof o[0]);
    o->cmd = cmd;
    if (!path[0]) {
        fprintf(stderr, "vds %s: an empty file name; allowed: a path to write\n", cmd);
        return -1;
    }
    if (strlen(path) >= sizeof o->path) {
        snprintf(o->path, sizeof o->path, "%.60s...", path);
        message(o, "cannot open for writing", ENAMETOOLONG);
        return -1;
    }
    snprintf(o->path, sizeof o->path, "%s", path);
    struct stat st;
    int exists = lstat(path, &st) == 0;
    if (exists && S_ISLNK(st.st_mode)) {
        exists = stat(path, &st) == 0;
        if (exists && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode))
            return open_direct(o); /* e.g. /dev/stdout on a pipe */
        if (follow_link(path, o->path, sizeof o->path) != 0) { /* write next to its target */
            message(o, "cannot follow the symbolic link", errno);
            return -1;
        }
        if (!exists && lstat(o->path, &st) == 0) { /* a link to a link that leads nowhere */
            message(o, "cannot follow the symbolic link", ENOENT);
            return -1;
        }
    }
    if (exists && S_ISDIR(st.st_mode)) {
        message(o, "cannot open for writing", EISDIR);
        return -1;
    }
    if (exists && !S_ISREG(st.st_mode)) /* a device or FIFO: no rename possible */
        return open_direct(o);
    if (temp_name(o->path, o->tmp, sizeof o->tmp) != 0) {
        message(o, "cannot open for writing", ENAMETOOLONG);
        return -1;
    }
    const int fd = mkstemp(o->tmp);
    if (fd < 0) {
        char dir[CLI_PATH_MAX];
        folder_of(o->path, dir, sizeof dir);
        const int e = errno;
        fprintf(stderr, "vds %s: %s: cannot create a temporary file in %s: %s\n", cmd,
                cli_text(o->path).s, cli_text(dir).s, strerror(e));
        return -1;
    }
    o->atomic = 1;
    if (fchmod(fd, file_mode(exists ? &st : NULL)) != 0 || !(o->f = fdopen(fd, "w"))) {
        message(o, "cannot open for writing", errno);
        close(fd);
        unlink(o->tmp);
        return -1;
    }
    return 0;
}

void cli_out_stdout(cli_out *o, const char *cmd)
{
    memset(o, 0, sizeof o[0]);
    o->cmd = cmd;
    o->f = stdout;
    o->is_stdout = 1;
    clearerr(stdout); /* this command's writes only (the fuzzer runs many in one process) */
    snprintf(o->path, sizeof o->path, "standard output");
}

void cli_out_printf(cli_out *o, const char *fmt, ...)
{
    if (o->err)
        return;
    va_list ap;
    va_start(ap, fmt);
    errno = 0;
    if (vfprintf(o->f, fmt, ap) < 0)
        remember(o);
    va_end(ap);
}

void cli_out_write(cli_out *o, const char *s, size_t n)
{
    if (o->err || n == 0)
        return;
    errno = 0;
    if (fwrite(s, 1, n, o->f) != n)
        remember(o);
}

void cli_out_puts(cli_out *o, const char *s) { cli_out_write(o, s, strlen(s)); }

void cli_out_putc(cli_out *o, char c) { cli_out_write(o, &c, 1); }

int cli_out_close(cli_out *o)
{
    if (!o->f)
        return VDS_EXIT_IO;
    errno = 0;
    if (fflush(o->f) != 0 || ferror(o->f))
        remember(o);
    if (o->is_stdout) {
        if (o->err) {
            message(o, "cannot write", o->err);
            return VDS_EXIT_IO;
        }
        return VDS_EXIT_OK;
    }
    /* fsync where the file system has it (EINVAL/ENOTSUP: a device or a special file system) */
    if (!o->err && o->atomic && fsync(fileno(o->f)) != 0 && errno != EINVAL && errno != ENOTSUP)
        remember(o);
    errno = 0;
    if (fclose(o->f) != 0)
        remember(o);
    o->f = NULL;
    if (!o->err && o->atomic && rename(o->tmp, o->path) != 0)
        remember(o);
    if (o->err) {
        if (o->atomic)
            unlink(o->tmp);
        message(o, "cannot write", o->err);
        return VDS_EXIT_IO;
    }
    return VDS_EXIT_OK;
}

void cli_out_discard(cli_out *o)
{
    if (!o->f || o->is_stdout)
        return;
    fclose(o->f);
    o->f = NULL;
    if (o->atomic)
        unlink(o->tmp);
}

int cli_mkdir_p(const char *path)
{
    char buf[CLI_PATH_MAX];
    if (strlen(path) >= sizeof buf) {
        errno = ENAMETOOLONG;
        return -1;
    }
    snprintf(buf, sizeof buf, "%s", path);
    for (char *p = buf + 1; *p; ++p)
        if (*p == '/') {
            *p = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST)
                return -1;
            *p = '/';
        }
    if (mkdir(buf, 0777) != 0) {
        if (errno != EEXIST)
            return -1;
        struct stat st;
        if (stat(buf, &st) != 0)
            return -1;
        if (!S_ISDIR(st.st_mode)) {
            errno = ENOTDIR;
            return -1;
        }
    }
    return 0;
}

int cli_join_path(char *out, size_t cap, const char *dir, const char *file)
{
    const int n = snprintf(out, cap, "%s/%s", dir, file);
    if (n < 0 || (size_t)n >= cap) {
        errno = ENAMETOOLONG;
        return -1;
    }
    return 0;
}

/* Drops the sign of a formatted number that is all zeros ("-0.00" -> "0.00", "+0.00" kept). */
static void unsign_zero(char *s, int plus)
{
    if (s[0] != '-')
        return;
    for (const char *p = s + 1; *p; ++p)
        if (*p != '0' && *p != '.')
            return;
    if (plus)
        s[0] = '+';
    else
        memmove(s, s + 1, strlen(s));
}

static cli_num format(const char *fmt, double v, int digits, int plus)
{
    cli_num n;
    if (!isfinite(v)) {
        snprintf(n.s, sizeof n.s, "n/a");
        return n;
    }
    if (digits < 0)
        digits = 0;
    if (digits > 17)
        digits = 17;
    if (fabs(v) >= 1e30) /* the format below cannot overflow n.s */
        snprintf(n.s, sizeof n.s, plus ? "%+.*e" : "%.*e", digits > 6 ? 6 : digits, v);
    else
        snprintf(n.s, sizeof n.s, fmt, digits, v);
    unsign_zero(n.s, plus);
    return n;
}

cli_num cli_fixed(double v, int decimals) { return format("%.*f", v, decimals, 0); }

cli_num cli_signed(double v, int decimals) { return format("%+.*f", v, decimals, 1); }

cli_num cli_general(double v, int digits) { return format("%.*g", v, digits, 0); }
