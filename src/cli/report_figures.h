/* The report's figures: gnuplot scripts next to their data, and running them.
 *
 * No text from an input file is ever part of a gnuplot command: the vehicle, wheel and terrain
 * names that appear in titles and legends are written as single-quoted gnuplot strings through
 * esc_gnuplot (gnuplot expands nothing inside single quotes; '' is its only escape; control
 * characters, which would end the command, become spaces) and drawn "noenhanced" (no markup).
 * Data columns are addressed by number (out_series_column), never by a header that holds a
 * name. Passing names through data files instead (columnheader) would also keep them out of
 * the script, but a user editing a script could not see the titles, and a name with a comma or
 * quote would need gnuplot's CSV quoting to agree with RFC 4180; one escaper with a test that
 * runs gnuplot on hostile names is simpler to trust. */
#ifndef VDS_REPORT_FIGURES_H
#define VDS_REPORT_FIGURES_H

#include <stddef.h>

#include "cli_out.h"

#include "vds/simulate.h"
#include "vds/study.h"

/* What the scripts need besides the CSV files. */
typedef struct {
    const char *vehicle;                      /* from input: escaped */
    size_t n_wheels;
    const char *wheel_names[VDS_MAX_WHEELS];  /* from input: escaped */
    double r0_m[VDS_MAX_WHEELS];              /* nominal rolling radii (Fig. 9's range) */
    const char *terrain;                      /* from input: escaped */
    const char *norm;
    unsigned long seed;
    const vds_sim_result *course;             /* the layout of course-1s.csv, course-envelope.csv */
    const vds_study_sweep *sweeps;            /* [3], Cases I-III: layout of sweep-case-*.csv,
                                                 zero-force ratios, optima */
    double window_m;        /* the first second at V_a* [m] */
    double eta_max, u1_opt, s_dv_min;         /* the Case III optimum (Table 2), Figs. 5-6 */
    double eta_I_from, eta_I_to, eta_II_from, eta_II_to; /* eta at the zero-force ratios */
} report_fig_ctx;

/* Number of figures, and the file stem and title of figure `index` (0, or -1 past the end). */
size_t report_figure_count(void);
int report_figure_info(size_t index, char *name, size_t cap, char *title, size_t tcap);

/* Writes every figure's script NAME.gp into dir (each atomically). Returns an exit code. */
int report_write_figure_scripts(const char *cmd, const char *dir, const report_fig_ctx *c);

/* ---- pieces for other figure modules (report_drive_figures.c) -------------------------------- */

/* Opens dir/NAME.gp and writes its head: a loop over PNG and SVG of w x h pixels, CSV data.
 * The caller writes the plot commands, then report_script_end. Returns an exit code. */
int report_script_begin(cli_out *f, const char *cmd, const char *dir, const char *name,
                        const char *title, int w, int h);
/* Ends the loop and closes the script (atomically). Returns an exit code. */
int report_script_end(cli_out *f);
/* "set Ytics STEP" and a format for values in [lo, hi]: a 1-2-5 step, about seven ticks, as
 * many decimals as the step needs; nothing when the range is empty. */
void report_axis_ticks(cli_out *f, char axis, double lo, double hi);
/* "set title TEXT noenhanced" with TEXT escaped (esc_gnuplot). */
void report_set_title(cli_out *f, const char *text);

/* Runs gnuplot NAME.gp in dir, its pictures going to temporary names that are renamed to
 * NAME.png and NAME.svg when gnuplot succeeds (and removed when it fails). Returns gnuplot's
 * exit code, 127 if gnuplot is missing, -1 on another failure. */
int report_run_gnuplot(const char *dir, const char *name);

#endif
