/* RFC 8259 validation (json_strict.h): a recursive-descent pass that builds nothing but the
 * keys of the objects it is inside, to find repeated ones. */
#include "json_strict.h"

#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "json_read.h"
#include "vds/status.h"

/* A key of an open object: its decoded text in the arena and where it starts in the text. */
typedef struct {
    size_t off, pos;
    const char *key; /* set when the object closes (the arena may move before) */
} js_key;

typedef struct {
    const unsigned char *s;
    size_t len, pos;
    const char *src;
    char *err;
    js_result res;
    int depth;
    char path[200];
    js_key *keys;
    size_t n_keys, cap_keys;
    char *arena;
    size_t arena_len, arena_cap;
} js;

static void line_col(const js *j, size_t pos, int *line, int *col)
{
    int l = 1;
    size_t start = 0;
    for (size_t i = 0; i < pos && i < j->len; ++i)
        if (j->s[i] == '\n') {
            ++l;
            start = i + 1;
        }
    *line = l;
    *col = (int)(pos - start) + 1;
}

/* "SOURCE: not valid JSON at line L, column C (field 'P'): ..." for what RFC 8259 forbids, or
 * "SOURCE: line L, column C (field 'P'): ..." for the limits of this reader (first error wins). */
static void vfail(js *j, size_t pos, int grammar, const char *fmt, va_list ap)
{
    if (j->res != JS_OK)
        return;
    j->res = JS_INVALID;
    int line, col;
    line_col(j, pos, &line, &col);
    char where[240] = "";
    if (j->path[0])
        snprintf(where, sizeof where, " (field '%s')", j->path);
    int m = snprintf(j->err, VDS_ERRMSG_LEN, "%s: %sline %d, column %d%s: ", j->src,
                     grammar ? "not valid JSON at " : "", line, col, where);
    if (m < 0 || m >= VDS_ERRMSG_LEN)
        return;
    vsnprintf(j->err + m, (size_t)(VDS_ERRMSG_LEN - m), fmt, ap);
}

#if defined(__GNUC__)
#define JS_PRINTF __attribute__((format(printf, 3, 4)))
#else
#define JS_PRINTF
#endif
static void fail_at(js *j, size_t pos, const char *fmt, ...) JS_PRINTF;
static void fail_limit(js *j, size_t pos, const char *fmt, ...) JS_PRINTF;

static void fail_at(js *j, size_t pos, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vfail(j, pos, 1, fmt, ap);
    va_end(ap);
}

static void fail_limit(js *j, size_t pos, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vfail(j, pos, 0, fmt, ap);
    va_end(ap);
}

static int at_end(const js *j) { return j->pos >= j->len; }
static int peek(const js *j) { return at_end(j) ? -1 : j->s[j->pos]; }

static void skip_ws(js *j)
{
    while (!at_end(j)) {
        const unsigned char c = j->s[j->pos];
        if (c != ' ' && c != '\t' && c != '\n' && c != '\r')
            return;
        ++j->pos;
    }
}

/* What the byte at pos is, for messages: 'x', or a name for the bytes people trip over. */
static void describe(const js *j, size_t pos, char *out, size_t cap)
{
    if (pos >= j->len) {
        snprintf(out, cap, "the end of the text");
        return;
    }
    const unsigned char c = j->s[pos];
    const size_t rest = j->len - pos;
    if (c == 0)
        snprintf(out, cap, "a NUL byte (JSON text holds no NUL bytes)");
    else if (pos == 0 && rest >= 3 && memcmp(j->s, "\xEF\xBB\xBF", 3) == 0)
        snprintf(out, cap, "a UTF-8 byte order mark (JSON text must not start with one)");
    else if (c == '/')
        snprintf(out, cap, "'/' (JSON has no comments)");
    else if (c == '\'')
        snprintf(out, cap, "a single quote (JSON strings use double quotes)");
    else if ((rest >= 3 && memcmp(j->s + pos, "NaN", 3) == 0) ||
             (rest >= 3 && (memcmp(j->s + pos, "Inf", 3) == 0 || memcmp(j->s + pos, "inf", 3) == 0)) ||
             (rest >= 3 && memcmp(j->s + pos, "nan", 3) == 0))
        snprintf(out, cap, "'%c' (NaN and Infinity are not JSON numbers)", c);
    else if (c >= 0x21 && c <= 0x7E)
        snprintf(out, cap, "'%c'", c);
    else
        snprintf(out, cap, "the byte 0x%02X", c);
}

/* "found X; allowed: <allowed>" at the current position. */
static void unexpected(js *j, const char *allowed)
{
    char what[96];
    describe(j, j->pos, what, sizeof what);
    fail_at(j, j->pos, "found %s; allowed: %s", what, allowed);
}

/* --- strings --------------------------------------------------------------------------------- */

static int arena_put(js *j, const char *bytes, size_t n)
{
    if (j->arena_len + n + 1 > j->arena_cap) {
        size_t cap = j->arena_cap ? j->arena_cap : 256;
        while (cap < j->arena_len + n + 1)
            cap *= 2;
        char *a = realloc(j->arena, cap);
        if (!a) {
            j->res = JS_NOMEM;
            return 0;
        }
        j->arena = a;
        j->arena_cap = cap;
    }
    memcpy(j->arena + j->arena_len, bytes, n);
    j->arena_len += n;
    j->arena[j->arena_len] = '\0';
    return 1;
}

static int hex4(js *j, size_t at, unsigned *out)
{
    unsigned v = 0;
    for (size_t k = 0; k < 4; ++k) {
        const int c = at + k < j->len ? j->s[at + k] : -1;
        unsigned d;
        if (c >= '0' && c <= '9') d = (unsigned)(c - '0');
        else if (c >= 'a' && c <= 'f') d = (unsigned)(c - 'a' + 10);
        else if (c >= 'A' && c <= 'F') d = (unsigned)(c - 'A' + 10);
        else {
            fail_at(j, at + k, "\\u needs four hexadecimal digits; allowed: \\u0001 to \\uFFFF");
            return 0;
        }
        v = v * 16u + d;
    }
    *out = v;
    return 1;
}

/* One \u escape (the backslash at j->pos - 1, 'u' at j->pos) as UTF-8 into buf; its length. */
static size_t unicode_escape(js *j, char *buf)
{
    const size_t start = j->pos - 1;
    unsigned cp;
    if (!hex4(j, j->pos + 1, &cp))
        return 0;
    j->pos += 5;
    if (cp >= 0xDC00 && cp <= 0xDFFF) {
        fail_at(j, start, "\\u%04X is a lone low surrogate; allowed: a high surrogate "
                          "\\uD800-\\uDBFF followed by a low one", cp);
        return 0;
    }
    if (cp >= 0xD800 && cp <= 0xDBFF) {
        unsigned lo;
        if (j->pos + 1 >= j->len || j->s[j->pos] != '\\' || j->s[j->pos + 1] != 'u' ||
            !hex4(j, j->pos + 2, &lo) || lo < 0xDC00 || lo > 0xDFFF) {
            fail_at(j, start, "\\u%04X is a high surrogate without a low one; allowed: "
                              "\\uD800-\\uDBFF followed by \\uDC00-\\uDFFF", cp);
            return 0;
        }
        j->pos += 6;
        cp = 0x10000u + ((cp - 0xD800u) << 10) + (lo - 0xDC00u);
    }
    if (cp == 0) {
        fail_limit(j, start, "\\u0000 (a NUL character) in a string; allowed: strings without "
                             "U+0000");
        return 0;
    }
    size_t n;
    if (cp < 0x80) {
        buf[0] = (char)cp;
        n = 1;
    } else if (cp < 0x800) {
        buf[0] = (char)(0xC0 | (cp >> 6));
        buf[1] = (char)(0x80 | (cp & 0x3F));
        n = 2;
    } else if (cp < 0x10000) {
        buf[0] = (char)(0xE0 | (cp >> 12));
        buf[1] = (char)(0x80 | ((cp >> 6) & 0x3F));
        buf[2] = (char)(0x80 | (cp & 0x3F));
        n = 3;
    } else {
        buf[0] = (char)(0xF0 | (cp >> 18));
        buf[1] = (char)(0x80 | ((cp >> 12) & 0x3F));
        buf[2] = (char)(0x80 | ((cp >> 6) & 0x3F));
        buf[3] = (char)(0x80 | (cp & 0x3F));
        n = 4;
    }
    return n;
}

/* Length of the valid UTF-8 sequence (RFC 3629: shortest form, no surrogates, <= U+10FFFF)
 * starting at pos, or 0. */
static size_t utf8_length(const js *j, size_t pos)
{
    const unsigned char *p = j->s + pos;
    const size_t rest = j->len - pos;
    const unsigned c = p[0];
    size_t n;
    unsigned lo = 0x80, hi = 0xBF; /* allowed range of the second byte */
    if (c >= 0xC2 && c <= 0xDF) n = 2;
    else if (c >= 0xE0 && c <= 0xEF) {
        n = 3;
        if (c == 0xE0) lo = 0xA0;      /* no overlong forms */
        else if (c == 0xED) hi = 0x9F; /* no UTF-16 surrogates */
    } else if (c >= 0xF0 && c <= 0xF4) {
        n = 4;
        if (c == 0xF0) lo = 0x90;
        else if (c == 0xF4) hi = 0x8F; /* nothing above U+10FFFF */
    } else
        return 0;
    if (rest < n || p[1] < lo || p[1] > hi)
        return 0;
    for (size_t k = 2; k < n; ++k)
        if (p[k] < 0x80 || p[k] > 0xBF)
            return 0;
    return n;
}

/* A string at j->pos (the opening quote). With keep, its decoded text goes to the arena. */
static int string(js *j, int keep)
{
    const size_t open = j->pos++;
    for (;;) {
        if (at_end(j)) {
            fail_at(j, open, "the string that starts here has no closing '\"'");
            return 0;
        }
        const unsigned char c = j->s[j->pos];
        if (c == '"') {
            ++j->pos;
            return 1;
        }
        if (c < 0x20) {
            if (c == 0)
                fail_at(j, j->pos, "a NUL byte inside a string; allowed: strings without NUL");
            else
                fail_at(j, j->pos, "the control character 0x%02X inside a string; allowed: "
                                   "escape it (\\n, \\t, \\u%04X)", c, c);
            return 0;
        }
        char buf[4];
        size_t n = 1;
        if (c == '\\') {
            const int e = j->pos + 1 < j->len ? j->s[j->pos + 1] : -1;
            static const char from[] = "\"\\/bfnrt", to[] = "\"\\/\b\f\n\r\t";
            const char *hit = e > 0 ? strchr(from, e) : NULL;
            if (e == 'u') {
                ++j->pos;
                n = unicode_escape(j, buf);
                if (!n)
                    return 0;
            } else if (hit) {
                buf[0] = to[hit - from];
                j->pos += 2;
            } else {
                fail_at(j, j->pos, "an unknown escape; allowed: \\\" \\\\ \\/ \\b \\f \\n \\r "
                                   "\\t \\uXXXX");
                return 0;
            }
        } else if (c >= 0x80) {
            n = utf8_length(j, j->pos);
            if (!n) {
                fail_at(j, j->pos, "the byte 0x%02X is not valid UTF-8; allowed: UTF-8 text "
                                   "(RFC 3629)", c);
                return 0;
            }
            memcpy(buf, j->s + j->pos, n);
            j->pos += n;
        } else {
            buf[0] = (char)c;
            ++j->pos;
        }
        if (keep && !arena_put(j, buf, n))
            return 0;
    }
}

/* --- numbers --------------------------------------------------------------------------------- */

static int digits(js *j)
{
    const size_t start = j->pos;
    while (!at_end(j) && j->s[j->pos] >= '0' && j->s[j->pos] <= '9')
        ++j->pos;
    return j->pos > start;
}

/* A number at j->pos: -? (0 | [1-9][0-9]*) (. [0-9]+)? ([eE] [+-]? [0-9]+)?, finite and not
 * underflowing to zero as a double. */
static int number(js *j)
{
    const size_t start = j->pos;
    int nonzero = 0; /* a non-zero digit in the mantissa */
    if (peek(j) == '-')
        ++j->pos;
    if (peek(j) == '0') {
        ++j->pos;
        if (peek(j) >= '0' && peek(j) <= '9') {
            fail_at(j, start, "a number with a leading zero; allowed: 0, or digits 1-9 first "
                              "(write 8663, not 08663)");
            return 0;
        }
    } else if (!digits(j)) {
        unexpected(j, "a digit after '-'");
        return 0;
    }
    if (peek(j) == '.') {
        ++j->pos;
        if (!digits(j)) {
            unexpected(j, "a digit after the decimal point (write 1.0, not 1.)");
            return 0;
        }
    }
    const size_t mant_end = j->pos;
    for (size_t i = start; i < mant_end; ++i)
        nonzero |= j->s[i] >= '1' && j->s[i] <= '9';
    if (peek(j) == 'e' || peek(j) == 'E') {
        ++j->pos;
        if (peek(j) == '+' || peek(j) == '-')
            ++j->pos;
        if (!digits(j)) {
            unexpected(j, "a digit in the exponent");
            return 0;
        }
    }
    const size_t n = j->pos - start;
    if (n > JS_MAX_NUMBER_CHARS) {
        fail_limit(j, start, "a number of %zu characters; allowed: at most %d (use an exponent)", n,
                JS_MAX_NUMBER_CHARS);
        return 0;
    }
    char buf[JS_MAX_NUMBER_CHARS + 1];
    memcpy(buf, j->s + start, n);
    buf[n] = '\0';
    const char point = localeconv()->decimal_point[0]; /* as cJSON: strtod follows the locale */
    char *dot = strchr(buf, '.');
    if (dot && point)
        *dot = point;
    const double x = strtod(buf, NULL);
    if (isinf(x) || (x == 0.0 && nonzero)) {
        char shown[64];
        jr_escape(shown, sizeof shown, (const char *)j->s + start, n, 40);
        fail_limit(j, start, "the number %s %s; allowed: numbers a double holds "
                          "(magnitude 4.9e-324 to 1.8e308, or 0)", shown,
                isinf(x) ? "overflows to infinity" : "underflows to zero");
        return 0;
    }
    return 1;
}

/* --- values ---------------------------------------------------------------------------------- */

static int value(js *j);

/* Appends ".key" or "[i]" to the path (cut when long), returns the old length. */
static size_t path_push(js *j, const char *fmt, const char *key, size_t key_len, long index)
{
    const size_t old = strlen(j->path);
    char part[120];
    if (key) {
        char safe[100];
        jr_escape(safe, sizeof safe, key, key_len, 40);
        snprintf(part, sizeof part, fmt, safe);
    } else {
        snprintf(part, sizeof part, fmt, index);
    }
    if (old + strlen(part) < sizeof j->path)
        memcpy(j->path + old, part, strlen(part) + 1);
    return old;
}

static int key_cmp(const void *a, const void *b)
{
    const js_key *x = a, *y = b;
    const int c = strcmp(x->key, y->key);
    return c ? c : (x->pos < y->pos ? -1 : x->pos > y->pos);
}

/* At the end of an object whose keys are keys[base, n_keys): the earliest repeated key. */
static int no_repeats(js *j, size_t base)
{
    js_key *k = j->keys + base;
    const size_t m = j->n_keys - base;
    for (size_t i = 0; i < m; ++i)
        k[i].key = j->arena + k[i].off;
    qsort(k, m, sizeof *k, key_cmp);
    size_t worst = m;
    for (size_t i = 1; i < m; ++i)
        if (strcmp(k[i].key, k[i - 1].key) == 0 && (worst == m || k[i].pos < k[worst].pos))
            worst = i;
    if (worst == m)
        return 1;
    size_t first = worst; /* the first occurrence: sorted by position within equal keys */
    while (first > 0 && strcmp(k[first - 1].key, k[worst].key) == 0)
        --first;
    int l2, c2, l1, c1;
    line_col(j, k[worst].pos, &l2, &c2);
    line_col(j, k[first].pos, &l1, &c1);
    path_push(j, j->path[0] ? ".%s" : "%s", k[worst].key, strlen(k[worst].key), 0);
    snprintf(j->err, VDS_ERRMSG_LEN, "%s: field '%s' repeats at line %d, column %d (first at "
             "line %d, column %d); allowed: each key once per object", j->src, j->path, l2, c2,
             l1, c1);
    j->res = JS_INVALID;
    return 0;
}

static int object(js *j)
{
    const size_t open = j->pos++, base = j->n_keys, arena_base = j->arena_len;
    skip_ws(j);
    int ok = 1;
    if (peek(j) == '}') {
        ++j->pos;
        return 1;
    }
    for (;;) {
        if (peek(j) != '"') {
            unexpected(j, "a key in double quotes");
            return 0;
        }
        if (j->n_keys == j->cap_keys) {
            const size_t cap = j->cap_keys ? 2 * j->cap_keys : 16;
            js_key *nk = realloc(j->keys, cap * sizeof *nk);
            if (!nk) {
                j->res = JS_NOMEM;
                return 0;
            }
            j->keys = nk;
            j->cap_keys = cap;
        }
        const size_t key_pos = j->pos, key_off = j->arena_len;
        if (!string(j, 1) || !arena_put(j, "", 1)) /* keep the terminating NUL */
            return 0;
        j->keys[j->n_keys++] = (js_key){key_off, key_pos, NULL};
        skip_ws(j);
        if (peek(j) != ':') {
            unexpected(j, "':' after the key");
            return 0;
        }
        ++j->pos;
        skip_ws(j);
        const size_t old = path_push(j, j->path[0] ? ".%s" : "%s", j->arena + key_off,
                                     strlen(j->arena + key_off), 0);
        ok = value(j);
        if (ok)
            j->path[old] = '\0';
        if (!ok)
            return 0;
        skip_ws(j);
        if (peek(j) == ',') {
            ++j->pos;
            skip_ws(j);
            continue;
        }
        if (peek(j) == '}') {
            ++j->pos;
            break;
        }
        if (at_end(j))
            fail_at(j, open, "the object that starts here has no closing '}'");
        else
            unexpected(j, "',' or '}' after a member");
        return 0;
    }
    ok = no_repeats(j, base);
    j->n_keys = base;
    j->arena_len = arena_base;
    return ok;
}

static int array(js *j)
{
    const size_t open = j->pos++;
    skip_ws(j);
    if (peek(j) == ']') {
        ++j->pos;
        return 1;
    }
    for (long i = 0;; ++i) {
        const size_t old = path_push(j, "[%ld]", NULL, 0, i);
        if (!value(j))
            return 0;
        j->path[old] = '\0';
        skip_ws(j);
        if (peek(j) == ',') {
            ++j->pos;
            skip_ws(j);
            continue;
        }
        if (peek(j) == ']') {
            ++j->pos;
            return 1;
        }
        if (at_end(j))
            fail_at(j, open, "the array that starts here has no closing ']'");
        else
            unexpected(j, "',' or ']' after an element");
        return 0;
    }
}

#define VALUE_ALLOWED                                                                       \
    "a JSON value: an object, an array, a string in double quotes, a number, true, false or null"

static int literal(js *j, const char *word)
{
    const size_t n = strlen(word);
    if (j->len - j->pos >= n && memcmp(j->s + j->pos, word, n) == 0) {
        j->pos += n;
        return 1;
    }
    unexpected(j, VALUE_ALLOWED);
    return 0;
}

static int value(js *j)
{
    const int c = peek(j);
    if (c == '{' || c == '[') {
        if (j->depth >= JS_MAX_DEPTH) {
            fail_limit(j, j->pos, "nesting deeper than %d objects and arrays; allowed: at most %d",
                    JS_MAX_DEPTH, JS_MAX_DEPTH);
            return 0;
        }
        ++j->depth;
        const int ok = c == '{' ? object(j) : array(j);
        --j->depth;
        return ok;
    }
    if (c == '"')
        return string(j, 0);
    if (c == '-' || (c >= '0' && c <= '9'))
        return number(j);
    if (c == 't')
        return literal(j, "true");
    if (c == 'f')
        return literal(j, "false");
    if (c == 'n')
        return literal(j, "null");
    if (c == '+' || c == '.') {
        fail_at(j, j->pos, "a number starting with '%c'; allowed: a digit or '-' first (write "
                           "0.5, not .5 or +0.5)", c);
        return 0;
    }
    unexpected(j, VALUE_ALLOWED);
    return 0;
}

js_result js_validate(const char *text, size_t len, const char *source_safe, char *err)
{
    js j;
    memset(&j, 0, sizeof j);
    j.s = (const unsigned char *)text;
    j.len = len;
    j.src = source_safe;
    j.err = err;
    skip_ws(&j);
    if (at_end(&j)) {
        snprintf(err, VDS_ERRMSG_LEN, "%s: not valid JSON: the text is empty; allowed: one JSON "
                 "object", source_safe);
        return JS_INVALID;
    }
    if (value(&j)) {
        skip_ws(&j);
        if (!at_end(&j))
            unexpected(&j, "nothing but whitespace after the top-level value (one JSON text "
                           "per file)");
    }
    free(j.keys);
    free(j.arena);
    if (j.res == JS_NOMEM)
        snprintf(err, VDS_ERRMSG_LEN, "%s: out of memory while checking the JSON text",
                 source_safe);
    return j.res;
}
