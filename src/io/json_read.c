#define _POSIX_C_SOURCE 200809L
#include "json_read.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "json_strict.h"

void jr_escape(char *out, size_t cap, const char *s, size_t len, size_t max_in)
{
    size_t o = 0;
    if (cap == 0)
        return;
    for (size_t i = 0; i < len; ++i) {
        const unsigned char c = (unsigned char)s[i];
        char piece[8];
        if (i >= max_in)
            snprintf(piece, sizeof piece, "...");
        else if (c == '"' || c == '\\')
            snprintf(piece, sizeof piece, "\\%c", c);
        else if (c == '\n')
            snprintf(piece, sizeof piece, "\\n");
        else if (c == '\r')
            snprintf(piece, sizeof piece, "\\r");
        else if (c == '\t')
            snprintf(piece, sizeof piece, "\\t");
        else if (c >= 0x20 && c < 0x7F)
            snprintf(piece, sizeof piece, "%c", c);
        else
            snprintf(piece, sizeof piece, "\\x%02X", c);
        const size_t n = strlen(piece);
        if (o + n + 1 > cap) { /* no room: cut, with "..." if it fits */
            if (o + 4 <= cap)
                memcpy(out + o, "...", 3), o += 3;
            break;
        }
        memcpy(out + o, piece, n);
        o += n;
        if (i >= max_in)
            break;
    }
    out[o] = '\0';
}

void jr_escape_source(char *out, size_t cap, const char *source)
{
    jr_escape(out, cap, source, strlen(source), 120);
}

void jr_init(jr_ctx *ctx, const char *source, char *err)
{
    jr_escape_source(ctx->source, sizeof ctx->source, source);
    ctx->err = err;
    ctx->failed = 0;
    err[0] = '\0';
}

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

vds_status jr_parse(jr_ctx *ctx, const char *text, size_t len, cJSON **root)
{
    *root = NULL;
    const js_result r = js_validate(text, len, ctx->source, ctx->err);
    if (r != JS_OK) {
        ctx->failed = 1;
        return r == JS_NOMEM ? VDS_ERR_NOMEM : VDS_ERR_INPUT;
    }
    /* The text is valid JSON without NUL bytes, so cJSON fails only when out of memory. */
    *root = cJSON_ParseWithLength(text, len);
    if (!*root) {
        ctx->failed = 1;
        snprintf(ctx->err, VDS_ERRMSG_LEN, "%s: out of memory while parsing the JSON text",
                 ctx->source);
        return VDS_ERR_NOMEM;
    }
    return VDS_OK;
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
            char p[256], safe[128], allowed[400] = "";
            const char *name = item->string ? item->string : "?";
            jr_escape(safe, sizeof safe, name, strlen(name), 40);
            jr_path(p, sizeof p, path, safe);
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

void jr_shortest(char *buf, size_t cap, double x)
{
    if (x == floor(x) && fabs(x) < 1e4) { /* small whole numbers as such: 1000, not 1e+03 */
        snprintf(buf, cap, "%.0f", x);
        return;
    }
    char g[40];
    for (int prec = 1; prec <= 17; ++prec) {
        snprintf(g, sizeof g, "%.*g", prec, x);
        if (strtod(g, NULL) == x)
            break;
    }
    /* the exponent as the docs write it: 1e+10 -> 1e10, 1e-05 -> 1e-5 */
    char *e = strchr(g, 'e');
    if (e) {
        char *d = e + 1, *q = e + 1;
        if (*q == '+')
            ++q;
        else if (*q == '-')
            *d++ = *q++;
        while (*q == '0' && q[1])
            ++q;
        memmove(d, q, strlen(q) + 1);
    }
    snprintf(buf, cap, "%s", g);
}

int jr_number_value(jr_ctx *ctx, const cJSON *v, const char *p, double lo, int lo_open,
                    double hi, int hi_open, double *out)
{
    if (!cJSON_IsNumber(v)) {
        jr_fail(ctx, p, "is %s; a number is required", v ? type_name(v) : "missing");
        return 0;
    }
    const double x = v->valuedouble;
    const int ok = isfinite(x) && (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
    if (!ok) {
        char xs[32], los[32], his[32];
        jr_shortest(xs, sizeof xs, x);
        jr_shortest(los, sizeof los, lo);
        jr_shortest(his, sizeof his, hi);
        jr_fail(ctx, p, "value %s is out of range; allowed: %s %s value %s %s", xs, los,
                lo_open ? "<" : "<=", hi_open ? "<" : "<=", his);
        return 0;
    }
    *out = x + 0.0; /* -0 + 0 = +0: a file's -0 is stored as 0 */
    return 1;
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
    return jr_number_value(ctx, v, p, lo, lo_open, hi, hi_open, out);
}

/* The string at key: *s is it, or dflt when absent and not required. */
static int get_string(jr_ctx *ctx, const cJSON *obj, const char *p, const char *key,
                      int required, const char *dflt, const char **s)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(obj, key);
    *s = dflt;
    if (!v) {
        if (required) {
            jr_fail(ctx, p, "missing; a string is required");
            return 0;
        }
        return 1;
    }
    if (!cJSON_IsString(v) || !v->valuestring) {
        jr_fail(ctx, p, "is %s; a string is required", type_name(v));
        return 0;
    }
    *s = v->valuestring;
    return 1;
}

int jr_string(jr_ctx *ctx, const cJSON *obj, const char *path, const char *key, int required,
              const char *dflt, char *out, size_t cap)
{
    char p[256];
    const char *s;
    jr_path(p, sizeof p, path, key);
    if (!get_string(ctx, obj, p, key, required, dflt, &s))
        return 0;
    const size_t n = strlen(s);
    if (n >= cap || n == 0) {
        char safe[128];
        jr_escape(safe, sizeof safe, s, n, 40);
        jr_fail(ctx, p, "value \"%s\" has %zu bytes; allowed: 1 to %zu", safe, n, cap - 1);
        return 0;
    }
    memcpy(out, s, n + 1);
    return 1;
}

static int allowed_char(jr_name_kind kind, unsigned char c)
{
    if ((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
        c == '.' || c == '-')
        return 1;
    return kind == JR_TITLE && c != '\0' && strchr(" ,()+", c) != NULL;
}

int jr_name(jr_ctx *ctx, const cJSON *obj, const char *path, const char *key, int required,
            const char *dflt, jr_name_kind kind, char *out, size_t cap)
{
    const size_t max = kind == JR_WHEEL_NAME ? 31 : 63;
    const char *set =
        kind == JR_WHEEL_NAME ? "A-Z a-z 0-9 _ . -" : "A-Z a-z 0-9 space _ . , ( ) + -";
    char p[256], safe[128];
    const char *s;
    jr_path(p, sizeof p, path, key);
    if (!get_string(ctx, obj, p, key, required, dflt, &s))
        return 0;
    const size_t n = strlen(s);
    jr_escape(safe, sizeof safe, s, n, 40);
    for (size_t i = 0; i < n; ++i)
        if (!allowed_char(kind, (unsigned char)s[i])) {
            char c[16];
            jr_escape(c, sizeof c, s + i, 1, 1);
            jr_fail(ctx, p, "value \"%s\" has the character '%s' (byte 0x%02X) at position %zu; "
                    "allowed: 1 to %zu of %s", safe, c, (unsigned char)s[i], i + 1, max, set);
            return 0;
        }
    if (n == 0 || n > max || n + 1 > cap) {
        jr_fail(ctx, p, "value \"%s\" has %zu characters; allowed: 1 to %zu of %s", safe, n, max,
                set);
        return 0;
    }
    memcpy(out, s, n + 1);
    return 1;
}
