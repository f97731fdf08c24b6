/* report.md from the report's layout: program text as it is, names escaped for Markdown. */
#include <stdio.h>

#include "cli_common.h"
#include "cli_out.h"
#include "escape.h"
#include "report_writers.h"

static void table(cli_out *o, const rep_table *t)
{
    cli_out_printf(o, "\n**%s**\n\n", t->title);
    if (t->intro[0])
        cli_out_printf(o, "%s\n\n", t->intro);
    for (size_t k = 0; k < t->n_cols; ++k)
        cli_out_printf(o, "| %s ", t->head[k]);
    cli_out_puts(o, "|\n");
    for (size_t k = 0; k < t->n_cols; ++k)
        cli_out_puts(o, "|---");
    cli_out_puts(o, "|\n");
    for (size_t j = 0; j < t->n_rows; ++j) {
        for (size_t k = 0; k < t->n_cols; ++k) {
            cli_out_puts(o, "| ");
            out_markdown(o, t->cell[j][k]);
            cli_out_putc(o, ' ');
        }
        cli_out_puts(o, "|\n");
    }
    for (size_t k = 0; k < t->n_notes; ++k)
        cli_out_printf(o, "\n%s\n", t->note[k]);
}

static void figures(cli_out *o, const rep_doc *d)
{
    cli_out_puts(o, "\n## Figures\n");
    for (size_t k = 0; k < d->n_figures; ++k) {
        const char *name = d->figure_name[k], *title = d->figure_title[k];
        if (d->figures_drawn)
            cli_out_printf(o, "\n### %s\n\n![%s](%s.png)\n\nData and script: `%s.gp` (SVG: `%s.svg`).\n",
                           title, title, name, name, name);
        else
            cli_out_printf(o, "\n### %s\n\nNot drawn (gnuplot was not run); script: `%s.gp`.\n",
                           title, name);
    }
}

int report_write_md(const char *cmd, const char *path, const rep_doc *d)
{
    cli_out o;
    if (cli_out_open(&o, cmd, path) != 0)
        return VDS_EXIT_IO;
    cli_out_printf(&o, "# %s\n\nVehicle ", rep_title);
    out_markdown(&o, d->vehicle);
    cli_out_puts(&o, ", terrain ");
    out_markdown(&o, d->terrain);
    cli_out_printf(&o, ", %s\n", d->course);
    int part = -1;
    for (size_t k = 0; k < d->n_tables; ++k) {
        if (d->tables[k].part != part) {
            part = d->tables[k].part;
            cli_out_printf(&o, "\n## %s\n", d->part_title[part]);
        }
        table(&o, &d->tables[k]);
    }
    if (d->monte_carlo[0])
        cli_out_printf(&o, "\n**Monte Carlo**%s\n", d->monte_carlo);
    figures(&o, d);
    cli_out_printf(&o, "\n## Files\n\nCSV: `sweep-case-I.csv`, `sweep-case-II.csv`, "
                       "`sweep-case-III.csv` (Figs. 2-6), `course-1s.csv` (the first second, every "
                       "step), `course-all.csv` (the whole course, every %zu-th step)%s; "
                       "`report.json` holds every number above, as `vds sweep --json` and "
                       "`vds simulate --json` print them.\n",
                   d->stride, d->monte_carlo[0] ? ", `monte-carlo-runs.csv`" : "");
    return cli_out_close(&o);
}
