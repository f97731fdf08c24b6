/* Strict reading of JSON objects: every key known, every value checked, every
 * error naming the source, the field path, the value and what is allowed. */
#ifndef VDS_JSON_READ_H
#define VDS_JSON_READ_H

#include <cjson/cJSON.h>
#include <stddef.h>

typedef struct {
    const char *source; /* file name for messages */
    char *err;          /* VDS_ERRMSG_LEN bytes */
    int failed;
} jr_ctx;

/* Formats "source: field 'path': msg" into ctx->err (first error wins). */
void jr_fail(jr_ctx *ctx, const char *path, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Fails on any key of obj that is not in the NULL-terminated list. */
int jr_known_keys(jr_ctx *ctx, const cJSON *obj, const char *path, const char *const *keys);

/* Number in [lo, hi] (open at lo if lo_open, at hi if hi_open); required or default. */
int jr_number(jr_ctx *ctx, const cJSON *obj, const char *path, const char *key, int required,
              double dflt, double lo, int lo_open, double hi, int hi_open, double *out);

/* String of at most cap-1 bytes; required or default. */
int jr_string(jr_ctx *ctx, const cJSON *obj, const char *path, const char *key, int required,
              const char *dflt, char *out, size_t cap);

/* Joins a field path: "wheels[2]" + "mu_px" -> "wheels[2].mu_px". */
void jr_path(char *out, size_t cap, const char *parent, const char *key);

/* Reads a whole file into a malloc'd NUL-terminated buffer; NULL on failure. */
char *jr_slurp(const char *path);

#endif
