/* A validating pass over JSON text before cJSON sees it: exactly one JSON text per RFC 8259 and
 * nothing cJSON 1.7 tolerates beyond it (docs/hardening.md, "Strict JSON"). */
#ifndef VDS_JSON_STRICT_H
#define VDS_JSON_STRICT_H

#include <stddef.h>

/** Deepest nesting of objects and arrays accepted (the file formats need 5). */
#define JS_MAX_DEPTH 64

/** Longest number token accepted, in characters. */
#define JS_MAX_NUMBER_CHARS 400

typedef enum { JS_OK = 0, JS_INVALID = 1, JS_NOMEM = 2 } js_result;

/**
 * Checks that text[0, len) is one JSON text: RFC 8259 grammar (whitespace only space, tab, LF,
 * CR; no byte order mark, comments, single quotes, NaN or Infinity; numbers without leading
 * zeros, '+', bare '.'; strings without raw control characters, with valid escapes and valid
 * UTF-8 (RFC 3629), no lone surrogates); nothing after the value (no second value, no NUL byte);
 * each key at most once per object (keys compared after unescaping). Implementation limits: no
 * U+0000 in strings (escaped or not), numbers that fit a double (no overflow to infinity, no
 * underflow to zero), at most JS_MAX_DEPTH nesting levels, JS_MAX_NUMBER_CHARS per number.
 *
 * @param source_safe  the source, already escaped for messages
 * @param err          VDS_ERRMSG_LEN bytes: "SOURCE: not valid JSON at line L, column C (field
 *                     'PATH'): what is wrong; allowed: ..."; or for a repeated key "SOURCE:
 *                     field 'PATH' repeats at line L, column C (first at ...); allowed: ..."
 * @return JS_OK, JS_INVALID (message in err) or JS_NOMEM
 */
js_result js_validate(const char *text, size_t len, const char *source_safe, char *err);

#endif
