/* Opening and reading input files without blocking: regular files only, size checked before
 * reading (docs/hardening.md, "Input files"). */
#ifndef VDS_INPUT_FILE_H
#define VDS_INPUT_FILE_H

#include <stddef.h>

#include "vds/status.h"

/**
 * Reads the whole file at path into a malloc'd buffer of *len bytes plus a terminating NUL (the
 * file itself may hold NUL bytes: *len is what counts). The file is opened with
 * O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY, so a FIFO or a device never blocks the open;
 * fstat then rejects anything but a regular file (FIFO, character or block device, directory,
 * socket), and a file of more than max_bytes is rejected before anything is read.
 *
 * @param err  VDS_ERRMSG_LEN bytes: "PATH: cannot open the file: <strerror>", "PATH: is a FIFO
 *             (named pipe); allowed: a regular file", "PATH: is N bytes; allowed: at most ..."
 * @return VDS_OK; VDS_ERR_IO (cannot open, not a regular file, read error); VDS_ERR_INPUT
 *         (more than max_bytes); VDS_ERR_NOMEM
 */
vds_status input_file_read(const char *path, size_t max_bytes, char **text, size_t *len,
                           char *err);

#endif
