#include "escape.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

/* The escaped text grows piece by piece; a piece that does not fit is dropped whole, so a
 * truncated result never ends inside an entity or an escape. */
typedef struct {
    char *dst;
    size_t cap, len;
    int full;
} builder;

static void add(builder *b, const char *piece, size_t n)
{
    if (!b->full && b->cap > 0 && b->len + n < b->cap) {
        memcpy(b->dst + b->len, piece, n);
        b->dst[b->len + n] = '\0';
    } else {
        b->full = 1;
    }
    b->len += n;
}

static builder start(char *dst, size_t cap)
{
    builder b = {dst, cap, 0, 0};
    if (cap > 0)
        dst[0] = '\0';
    return b;
}

static int is_control(unsigned char c) { return c < 0x20 || c == 0x7f; }

size_t esc_csv(char *dst, size_t cap, const char *s)
{
    builder b = start(dst, cap);
    const int quote = strpbrk(s, ",\"\r\n") != NULL;
    if (quote)
        add(&b, "\"", 1);
    for (const char *p = s; *p; ++p)
        add(&b, *p == '"' ? "\"\"" : p, *p == '"' ? 2 : 1);
    if (quote)
        add(&b, "\"", 1);
    return b.len;
}

size_t esc_html(char *dst, size_t cap, const char *s)
{
    builder b = start(dst, cap);
    for (const char *p = s; *p; ++p) {
        const unsigned char c = (unsigned char)*p;
        switch (c) {
        case '&': add(&b, "&amp;", 5); break;
        case '<': add(&b, "&lt;", 4); break;
        case '>': add(&b, "&gt;", 4); break;
        case '"': add(&b, "&quot;", 6); break;
        case '\'': add(&b, "&#39;", 5); break;
        default: add(&b, is_control(c) && c != '\t' ? " " : p, 1);
        }
    }
    return b.len;
}

size_t esc_markdown(char *dst, size_t cap, const char *s)
{
    builder b = start(dst, cap);
    for (const char *p = s; *p; ++p) {
        const unsigned char c = (unsigned char)*p;
        char pair[2] = {'\\', *p};
        if (c == '&')
            add(&b, "&amp;", 5);
        else if (c == '<')
            add(&b, "&lt;", 4);
        else if (c == '>')
            add(&b, "&gt;", 4);
        else if (c == '|' || c == '\\' || c == '`' || (c == '(' && p > s && p[-1] == ']'))
            add(&b, pair, 2);
        else
            add(&b, is_control(c) ? " " : p, 1);
    }
    return b.len;
}

size_t esc_gnuplot(char *dst, size_t cap, const char *s)
{
    builder b = start(dst, cap);
    add(&b, "'", 1);
    for (const char *p = s; *p; ++p) {
        const unsigned char c = (unsigned char)*p;
        if (c == '\'')
            add(&b, "''", 2);
        else
            add(&b, is_control(c) ? " " : p, 1);
    }
    add(&b, "'", 1);
    return b.len;
}

cli_text_name cli_text(const char *name)
{
    cli_text_name t;
    size_t k = 0;
    for (; name[k] && k < sizeof t.s - 1; ++k)
        t.s[k] = is_control((unsigned char)name[k]) ? '?' : name[k];
    t.s[k] = '\0';
    return t;
}

/* Streams: escape into a stack buffer, or a heap one for long texts. */
typedef size_t (*escaper)(char *, size_t, const char *);

static void out_escaped(cli_out *o, escaper esc, const char *s)
{
    char buf[1024];
    const size_t need = esc(buf, sizeof buf, s);
    if (need < sizeof buf) {
        cli_out_write(o, buf, need);
        return;
    }
    char *big = malloc(need + 1); /* names are short: only long texts come here */
    if (!big) {
        if (!o->err)
            o->err = ENOMEM;
        return;
    }
    esc(big, need + 1, s);
    cli_out_write(o, big, need);
    free(big);
}

void out_csv_field(cli_out *o, const char *s) { out_escaped(o, esc_csv, s); }
void out_html(cli_out *o, const char *s) { out_escaped(o, esc_html, s); }
void out_markdown(cli_out *o, const char *s) { out_escaped(o, esc_markdown, s); }
void out_gnuplot_string(cli_out *o, const char *s) { out_escaped(o, esc_gnuplot, s); }
