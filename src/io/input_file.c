#define _POSIX_C_SOURCE 200809L
#include "input_file.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "json_read.h"

/* What a non-regular file is, for "PATH: is ...; allowed: a regular file". */
static const char *kind_of(mode_t m)
{
    if (S_ISDIR(m)) return "a directory";
    if (S_ISFIFO(m)) return "a FIFO (named pipe)";
    if (S_ISCHR(m)) return "a character device";
    if (S_ISBLK(m)) return "a block device";
    if (S_ISSOCK(m)) return "a socket";
    return "not a regular file";
}

/* Reads fd to its end into *text (at most max_bytes); the file had size0 bytes at fstat. */
static vds_status read_all(int fd, const char *shown, size_t size0, size_t max_bytes, char **text,
                           size_t *len, char *err)
{
    size_t cap = size0 + 1, n = 0; /* + 1: room to see the end, then the NUL */
    char *buf = malloc(cap + 1);
    if (!buf) {
        snprintf(err, VDS_ERRMSG_LEN, "%s: out of memory for a file of %zu bytes", shown, size0);
        return VDS_ERR_NOMEM;
    }
    for (;;) {
        if (n == cap) { /* the file grew while we read it */
            if (cap > max_bytes) {
                free(buf);
                snprintf(err, VDS_ERRMSG_LEN, "%s: the file grew beyond %zu bytes while being "
                         "read; allowed: at most %zu bytes", shown, max_bytes, max_bytes);
                return VDS_ERR_INPUT;
            }
            const size_t ncap = cap * 2 > max_bytes + 1 ? max_bytes + 1 : cap * 2;
            char *nb = realloc(buf, ncap + 1);
            if (!nb) {
                free(buf);
                snprintf(err, VDS_ERRMSG_LEN, "%s: out of memory while reading", shown);
                return VDS_ERR_NOMEM;
            }
            buf = nb;
            cap = ncap;
        }
        const ssize_t got = read(fd, buf + n, cap - n);
        if (got < 0 && errno == EINTR)
            continue;
        if (got < 0) {
            const int e = errno;
            free(buf);
            snprintf(err, VDS_ERRMSG_LEN, "%s: cannot read the file: %s", shown, strerror(e));
            return VDS_ERR_IO;
        }
        if (got == 0)
            break;
        n += (size_t)got;
    }
    buf[n] = '\0';
    *text = buf;
    *len = n;
    return VDS_OK;
}

vds_status input_file_read(const char *path, size_t max_bytes, char **text, size_t *len,
                           char *err)
{
    char shown[JR_SOURCE_LEN];
    jr_escape_source(shown, sizeof shown, path);
    *text = NULL;
    *len = 0;
    /* O_NONBLOCK: opening a FIFO without a writer (or a device) returns at once */
    const int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (fd < 0) {
        const int e = errno;
        struct stat sb;
        if (e == ENXIO && stat(path, &sb) == 0 && !S_ISREG(sb.st_mode)) /* a socket */
            snprintf(err, VDS_ERRMSG_LEN, "%s: is %s; allowed: a regular file", shown,
                     kind_of(sb.st_mode));
        else
            snprintf(err, VDS_ERRMSG_LEN, "%s: cannot open the file: %s", shown, strerror(e));
        return VDS_ERR_IO;
    }
    struct stat sb;
    vds_status st = VDS_OK;
    if (fstat(fd, &sb) != 0) {
        snprintf(err, VDS_ERRMSG_LEN, "%s: cannot examine the file (fstat): %s", shown,
                 strerror(errno));
        st = VDS_ERR_IO;
    } else if (!S_ISREG(sb.st_mode)) {
        snprintf(err, VDS_ERRMSG_LEN, "%s: is %s; allowed: a regular file", shown,
                 kind_of(sb.st_mode));
        st = VDS_ERR_IO;
    } else if (sb.st_size < 0 || (unsigned long long)sb.st_size > max_bytes) {
        snprintf(err, VDS_ERRMSG_LEN, "%s: the file has %lld bytes; allowed: at most %zu bytes",
                 shown, (long long)sb.st_size, max_bytes);
        st = VDS_ERR_INPUT; /* readable, but not a vehicle or terrain file */
    } else {
        st = read_all(fd, shown, (size_t)sb.st_size, max_bytes, text, len, err);
    }
    close(fd); /* read-only: nothing is lost if close fails */
    return st;
}
