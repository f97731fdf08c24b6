/* Escaping for every format the vds program writes, so that no name (of a vehicle, wheel or
 * terrain: text from input files) reaches a reader of the output as anything but text.
 *
 * The readers accept only a small character set in names (docs/vehicle-file.md), but these
 * writers do not rely on it: each is safe for any byte string. Each function writes the escaped
 * form of s into dst[cap] (always terminated, truncated at a character boundary of the escaped
 * form when it does not fit) and returns the length the full result needs, like snprintf. */
#ifndef VDS_CLI_ESCAPE_H
#define VDS_CLI_ESCAPE_H

#include <stddef.h>

#include "cli_out.h"

/* A CSV field per RFC 4180: quoted when it holds a comma, a double quote, CR or LF, with every
 * double quote doubled. Other bytes are kept. */
size_t esc_csv(char *dst, size_t cap, const char *s);

/* HTML text or attribute value: & < > " ' as entities; control characters other than tab
 * become spaces. */
size_t esc_html(char *dst, size_t cap, const char *s);

/* Markdown text and table cells: \ | and ` are backslash-escaped (no cell break, no code span),
 * a ( after ] too (no inline link or image), & < > become entities (no raw HTML, no autolink),
 * CR, LF and other control characters become spaces (a cell or paragraph stays on its line).
 * Emphasis characters (* _) are kept: they cannot break out of the text. */
size_t esc_markdown(char *dst, size_t cap, const char *s);

/* A gnuplot string literal, quotes included: single-quoted (gnuplot expands neither backquotes
 * nor @macros nor backslash escapes inside single quotes; its one escape is '' for '), with
 * control characters (newline ends a gnuplot command) replaced by spaces. */
size_t esc_gnuplot(char *dst, size_t cap, const char *s);

/* A name for plain text on a terminal: control characters (escape sequences, line breaks)
 * become '?'; at most 127 bytes. */
typedef struct {
    char s[128];
} cli_text_name;
cli_text_name cli_text(const char *name);

/* The same, written to a stream. */
void out_csv_field(cli_out *o, const char *s);
void out_html(cli_out *o, const char *s);
void out_markdown(cli_out *o, const char *s);
void out_gnuplot_string(cli_out *o, const char *s);

#endif
