#define _POSIX_C_SOURCE 200809L
#include "json_read.h"

#include <sys/stat.h>

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vds/vehicle.h"

void jr_fail(jr_ctx *ctx, const char *path, const char *fmt, ...)
{
    if (ctx->failed)
        return;
    ctx->failed = 1;
    int m = snprintf(ctx->err, VDS_ERRMSG_LEN, "%s: field '%s': ", ctx->source, path);
    if (m < 0 || m >= VDS_ERRMSG_LEN)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(ctx->err + m, (size_t)(VDS_ERRMSG_LEN - m), fmt, ap);
    va_end(ap);
}

void jr_path(char *out, size_t cap, const char *parent, const char *key)
{
    if (parent && parent[0])
        snprintf(out, cap, "%s.%s", parent, key);
    else
        snprintf(out, cap, "%s", key);
}

int jr_known_keys(jr_ctx *ctx, const cJSON *obj, const char *path, const char *const *keys)
{
    const cJSON *item;
    cJSON_ArrayForEach(item, obj)
    {
        int known = 0;
        for (const char *const *k = keys; *k; ++k)
            if (item->string && strcmp(item->string, *k) == 0)
                known = 1;
        if (!known) {
            char p[256], allowed[400] = "";
            jr_path(p, sizeof p, path, item->string ? item->string : "?");
            for (const char *const *k = keys; *k; ++k) {
                strncat(allowed, *k, sizeof allowed - strlen(allowed) - 1);
                if (k[1])
                    strncat(allowed, ", ", sizeof allowed - strlen(allowed) - 1);
            }
            jr_fail(ctx, p, "unknown key; allowed keys here: %s", allowed);
            return 0;
        }
    }
    return 1;
}

static const char *type_name(const cJSON *v)
{
    if (cJSON_IsNumber(v)) return "a number";
    if (cJSON_IsString(v)) return "a string";
    if (cJSON_IsBool(v)) return "a boolean";
    if (cJSON_IsNull(v)) return "null";
    if (cJSON_IsArray(v)) return "an array";
    if (cJSON_IsObject(v)) return "an object";
    return "an invalid value";
}

/* Shortest %g form that reads back as the same double: -0.6, not -0.59999999999999998. */
static void shortest(char *buf, size_t cap, double x)
{
    for (int prec = 1; prec <= 17; ++prec) {
        snprintf(buf, cap, "%.*g", prec, x);
        if (strtod(buf, NULL) == x)
            return;
    }
}

int jr_number(jr_ctx *ctx, const cJSON *obj, const char *path, const char *key, int required,
              double dflt, double lo, int lo_open, double hi, int hi_open, double *out)
{
    char p[256];
    jr_path(p, sizeof p, path, key);
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(obj, key);
    if (!v) {
        if (required) {
            jr_fail(ctx, p, "missing; a number is required");
            return 0;
        }
        *out = dflt;
        return 1;
    }
    if (!cJSON_IsNumber(v)) {
        jr_fail(ctx, p, "is %s; a number is required", type_name(v));
        return 0;
    }
    const double x = v->valuedouble;
    const int ok = isfinite(x) && (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
    if (!ok) {
        char xs[32], los[32], his[32];
        shortest(xs, sizeof xs, x);
        shortest(los, sizeof los, lo);
        shortest(his, sizeof his, hi);
        if (isinf(hi))
            jr_fail(ctx, p, "value %s is out of range; allowed: value %s %s", xs,
                    lo_open ? ">" : ">=", los);
        else
            jr_fail(ctx, p, "value %s is out of range; allowed: %s %s value %s %s", xs, los,
                    lo_open ? "<" : "<=", hi_open ? "<" : "<=", his);
        return 0;
    }
    *out = x;
    return 1;
}

int jr_string(jr_ctx *ctx, const cJSON *obj, const char *path, const char *key, int required,
              const char *dflt, char *out, size_t cap)
{
    char p[256];
    jr_path(p, sizeof p, path, key);
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(obj, key);
    const char *s = dflt;
    if (!v) {
        if (required) {
            jr_fail(ctx, p, "missing; a string is required");
            return 0;
        }
    } else if (!cJSON_IsString(v) || !v->valuestring) {
        jr_fail(ctx, p, "is %s; a string is required", type_name(v));
        return 0;
    } else {
        s = v->valuestring;
    }
    if (strlen(s) >= cap || (v && s[0] == '\0')) {
        jr_fail(ctx, p, "value \"%.40s\" has %zu characters; allowed: 1 to %zu", s, strlen(s),
                cap - 1);
        return 0;
    }
    snprintf(out, cap, "%s", s);
    return 1;
}

char *jr_slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    struct stat sb;
    if (fstat(fileno(f), &sb) != 0 || !S_ISREG(sb.st_mode)) { /* no FIFOs, devices, folders */
        fclose(f);
        return NULL;
    }
    size_t cap = 4096, len = 0;
    char *buf = malloc(cap);
    while (buf) {
        if (len + 1 >= cap) {
            if (cap > ((size_t)64 << 20)) { /* 64 MiB: not a vehicle or terrain file */
                free(buf);
                buf = NULL;
                break;
            }
            char *nb = realloc(buf, cap * 2);
            if (!nb) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = nb;
            cap *= 2;
        }
        const size_t got = fread(buf + len, 1, cap - len - 1, f);
        len += got;
        if (got == 0)
            break;
    }
    if (buf && ferror(f)) {
        free(buf);
        buf = NULL;
    }
    fclose(f);
    if (buf)
        buf[len] = '\0';
    return buf;
}
