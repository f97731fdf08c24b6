/* report.html from the report's layout: everything HTML-escaped, the figures' SVG inline. */
#include <stdio.h>
#include <string.h>

#include "cli_common.h"
#include "cli_out.h"
#include "escape.h"
#include "report_writers.h"

static const char style[] =
    "body{font-family:sans-serif;max-width:1150px;margin:2em auto;padding:0 1em;color:#222}"
    "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:4px 10px;"
    "text-align:right}td:first-child,th:first-child{text-align:left}th{background:#eee}"
    ".note{color:#555;font-size:90%}figure{margin:1.5em 0}svg{max-width:100%;height:auto}"
    "figcaption{font-weight:bold}li{margin:0.3em 0}";

static void element(cli_out *o, const char *tag, const char *attr, const char *text)
{
    cli_out_printf(o, "<%s%s>", tag, attr);
    out_html(o, text);
    cli_out_printf(o, "</%s>", tag);
}

static void table(cli_out *o, const rep_table *t)
{
    element(o, "h3", "", t->title);
    cli_out_putc(o, '\n');
    if (t->intro[0]) {
        element(o, "p", "", t->intro);
        cli_out_putc(o, '\n');
    }
    cli_out_puts(o, "<table><tr>");
    for (size_t k = 0; k < t->n_cols; ++k)
        element(o, "th", "", t->head[k]);
    cli_out_puts(o, "</tr>\n");
    for (size_t j = 0; j < t->n_rows; ++j) {
        cli_out_puts(o, "<tr>");
        for (size_t k = 0; k < t->n_cols; ++k)
            element(o, "td", "", t->cell[j][k]);
        cli_out_puts(o, "</tr>\n");
    }
    cli_out_puts(o, "</table>\n");
    for (size_t k = 0; k < t->n_notes; ++k) {
        element(o, "p", " class=\"note\"", t->note[k]);
        cli_out_putc(o, '\n');
    }
}

/* Copies an SVG file's <svg ...> element (gnuplot's output) into o; 0 if it was there. */
static int inline_svg(cli_out *o, const char *path)
{
    FILE *in = fopen(path, "r");
    if (!in)
        return -1;
    char line[8192];
    int started = 0;
    while (fgets(line, sizeof line, in)) {
        const char *at = started ? line : strstr(line, "<svg");
        if (!at)
            continue;
        started = 1;
        cli_out_puts(o, at);
    }
    const int bad = ferror(in);
    fclose(in);
    return started && !bad ? 0 : -1;
}

static void figure(cli_out *o, const char *dir, const rep_doc *d, size_t k)
{
    cli_out_puts(o, "<figure>");
    element(o, "figcaption", "", d->figure_title[k]);
    cli_out_putc(o, '\n');
    char svg[CLI_PATH_MAX], file[160];
    snprintf(file, sizeof file, "%s.svg", d->figure_name[k]);
    if (!d->figures_drawn || cli_join_path(svg, sizeof svg, dir, file) != 0 ||
        inline_svg(o, svg) != 0)
        cli_out_printf(o, "<p>Not drawn (gnuplot was not run); script: %s.gp</p>\n",
                       d->figure_name[k]);
    cli_out_puts(o, "</figure>\n");
}

int report_write_html(const char *cmd, const char *path, const char *dir, const rep_doc *d)
{
    cli_out o;
    if (cli_out_open(&o, cmd, path) != 0)
        return VDS_EXIT_IO;
    cli_out_printf(&o, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
                       "<title>vds report</title>\n<style>%s</style></head><body>\n", style);
    element(&o, "h1", "", d->title);
    cli_out_putc(&o, '\n');
    int in_list = 0;
    for (size_t k = 0; k < d->n_blocks; ++k) {
        const rep_block *b = &d->block[k];
        if (b->kind != REP_BULLET && in_list) {
            cli_out_puts(&o, "</ul>\n");
            in_list = 0;
        }
        switch (b->kind) {
        case REP_H2: element(&o, "h2", "", b->text); break;
        case REP_H3: element(&o, "h3", "", b->text); break;
        case REP_PARA: element(&o, "p", "", b->text); break;
        case REP_BULLET:
            if (!in_list)
                cli_out_puts(&o, "<ul>\n");
            in_list = 1;
            element(&o, "li", "", b->text);
            break;
        case REP_TABLE: table(&o, &d->tables[b->index]); break;
        case REP_FIGURE: figure(&o, dir, d, b->index); break;
        }
        cli_out_putc(&o, '\n');
    }
    if (in_list)
        cli_out_puts(&o, "</ul>\n");
    cli_out_puts(&o, "</body></html>\n");
    return cli_out_close(&o);
}
