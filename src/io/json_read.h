/* Strict reading of JSON objects: every key known, every value checked, every error naming the
 * source, the field path, the value (escaped, cut when long) and what is allowed. */
#ifndef VDS_JSON_READ_H
#define VDS_JSON_READ_H

#include <cjson/cJSON.h>
#include <stddef.h>

#include "vds/status.h"

/** Room for an escaped source name (a longer one is cut, with "..."). */
#define JR_SOURCE_LEN 200

typedef struct {
    char source[JR_SOURCE_LEN]; /* the file name, escaped for messages */
    char *err;                  /* VDS_ERRMSG_LEN bytes */
    int failed;
} jr_ctx;

/* Prepares ctx for source (escaped) and clears err. */
void jr_init(jr_ctx *ctx, const char *source, char *err);

/*
 * Writes at most max_in bytes of s[0, len) to out (cap bytes, always NUL-terminated) so that
 * they cannot act on a terminal or break a quoted message: printable ASCII stays, '"' and '\'
 * get a backslash, \n \r \t are written so, any other byte as \xHH; "..." marks a cut.
 */
void jr_escape(char *out, size_t cap, const char *s, size_t len, size_t max_in);

/* A source (file path) for messages: escaped, cut after 120 bytes. */
void jr_escape_source(char *out, size_t cap, const char *source);

/* Formats "source: field 'path': msg" into ctx->err (first error wins). path must be safe. */
void jr_fail(jr_ctx *ctx, const char *path, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Strict JSON (json_strict.h) then cJSON: VDS_OK with *root, VDS_ERR_INPUT or VDS_ERR_NOMEM. */
vds_status jr_parse(jr_ctx *ctx, const char *text, size_t len, cJSON **root);

/* Fails on any key of obj that is not in the NULL-terminated list. */
int jr_known_keys(jr_ctx *ctx, const cJSON *obj, const char *path, const char *const *keys);

/* Number in [lo, hi] (open at lo if lo_open, at hi if hi_open); required or default. -0 is read
 * as 0. */
int jr_number(jr_ctx *ctx, const cJSON *obj, const char *path, const char *key, int required,
              double dflt, double lo, int lo_open, double hi, int hi_open, double *out);

/* The same for a value v (an array element) at path p. */
int jr_number_value(jr_ctx *ctx, const cJSON *v, const char *p, double lo, int lo_open,
                    double hi, int hi_open, double *out);

/* String of at most cap-1 bytes (at least 1 when given); required or default. */
int jr_string(jr_ctx *ctx, const cJSON *obj, const char *path, const char *key, int required,
              const char *dflt, char *out, size_t cap);

/* Character sets of names (docs/vehicle-file.md, "Names"). */
typedef enum {
    JR_WHEEL_NAME, /* [A-Za-z0-9_.-], 1 to 31 characters */
    JR_TITLE       /* [A-Za-z0-9 _.,()+-], 1 to 63 characters */
} jr_name_kind;

/* A name: jr_string plus the character set of kind (out must hold the kind's length + 1). */
int jr_name(jr_ctx *ctx, const cJSON *obj, const char *path, const char *key, int required,
            const char *dflt, jr_name_kind kind, char *out, size_t cap);

/* Joins a field path: "wheels[2]" + "mu_px" -> "wheels[2].mu_px". */
void jr_path(char *out, size_t cap, const char *parent, const char *key);

/* Shortest %g form of x that reads back as the same double: -0.6, not -0.59999999999999998. */
void jr_shortest(char *buf, size_t cap, double x);

#endif
