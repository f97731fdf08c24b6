/* report.md from the report's layout: every text escaped for Markdown (escape.h), the program
 * adding only the markup. */
#include <stdio.h>

#include "cli_common.h"
#include "cli_out.h"
#include "escape.h"
#include "report_writers.h"

static void table(cli_out *o, const rep_table *t)
{
    cli_out_puts(o, "\n**");
    out_markdown(o, t->title);
    cli_out_puts(o, "**\n\n");
    if (t->intro[0]) {
        out_markdown(o, t->intro);
        cli_out_puts(o, "\n\n");
    }
    for (size_t k = 0; k < t->n_cols; ++k) {
        cli_out_puts(o, "| ");
        out_markdown(o, t->head[k]);
        cli_out_putc(o, ' ');
    }
    cli_out_puts(o, "|\n");
    for (size_t k = 0; k < t->n_cols; ++k)
        cli_out_puts(o, k ? "|---:" : "|---");
    cli_out_puts(o, "|\n");
    for (size_t j = 0; j < t->n_rows; ++j) {
        for (size_t k = 0; k < t->n_cols; ++k) {
            cli_out_puts(o, "| ");
            out_markdown(o, t->cell[j][k]);
            cli_out_putc(o, ' ');
        }
        cli_out_puts(o, "|\n");
    }
    for (size_t k = 0; k < t->n_notes; ++k) {
        cli_out_puts(o, "\n");
        out_markdown(o, t->note[k]);
        cli_out_puts(o, "\n");
    }
}

static void figure(cli_out *o, const rep_doc *d, size_t k)
{
    const char *name = d->figure_name[k];
    cli_out_puts(o, "\n### ");
    out_markdown(o, d->figure_title[k]);
    if (d->figures_drawn) {
        cli_out_puts(o, "\n\n![");
        out_markdown(o, d->figure_title[k]);
        cli_out_printf(o, "](%s.png)\n\nData and script: %s.gp (SVG: %s.svg).\n", name, name, name);
    } else {
        cli_out_printf(o, "\n\nNot drawn (gnuplot was not run); script: %s.gp.\n", name);
    }
}

int report_write_md(const char *cmd, const char *path, const rep_doc *d)
{
    cli_out o;
    if (cli_out_open(&o, cmd, path) != 0)
        return VDS_EXIT_IO;
    cli_out_puts(&o, "# ");
    out_markdown(&o, d->title);
    cli_out_puts(&o, "\n");
    int in_list = 0;
    for (size_t k = 0; k < d->n_blocks; ++k) {
        const rep_block *b = &d->block[k];
        if (b->kind != REP_BULLET && in_list) {
            in_list = 0;
        }
        switch (b->kind) {
        case REP_H2:
        case REP_H3:
            cli_out_puts(&o, b->kind == REP_H2 ? "\n## " : "\n### ");
            out_markdown(&o, b->text);
            cli_out_puts(&o, "\n");
            break;
        case REP_PARA:
            cli_out_puts(&o, "\n");
            out_markdown(&o, b->text);
            cli_out_puts(&o, "\n");
            break;
        case REP_BULLET:
            cli_out_puts(&o, in_list ? "- " : "\n- ");
            out_markdown(&o, b->text);
            cli_out_puts(&o, "\n");
            in_list = 1;
            break;
        case REP_TABLE:
            table(&o, &d->tables[b->index]);
            break;
        case REP_FIGURE:
            figure(&o, d, b->index);
            break;
        }
    }
    return cli_out_close(&o);
}
