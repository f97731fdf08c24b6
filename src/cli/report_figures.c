/* gnuplot scripts of the report's figures, written next to their data so that users can edit
 * and rerun them (gnuplot FILE.gp in the report folder). Each script draws one figure as PNG and
 * as SVG. How names are kept out of gnuplot's reach: report_figures.h. */
#define _POSIX_C_SOURCE 200809L
#include "report_figures.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli_common.h"
#include "cli_out.h"
#include "escape.h"
#include "outputs.h"

static const char *const wheel_colors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                           "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"};

/* ---- axes: tick steps and decimals from the data, the same decimals on every tick ---------- */

typedef struct {
    double lo, hi;
} value_range;

static value_range range_empty(void) { return (value_range){HUGE_VAL, -HUGE_VAL}; }

static void range_add(value_range *r, double v)
{
    if (isfinite(v)) {
        r->lo = fmin(r->lo, v);
        r->hi = fmax(r->hi, v);
    }
}

/* "set Ytics STEP" and "set format Y '%.Df'" for values in r: a 1-2-5 step giving about seven
 * ticks, and as many decimals as the step needs (never a repeated label, never "-0"). */
static void axis_ticks(cli_out *f, char axis, value_range r)
{
    report_axis_ticks(f, axis, r.lo, r.hi);
}

void report_axis_ticks(cli_out *f, char axis, double lo, double hi)
{
    const value_range r = {lo, hi};
    if (!(r.hi > r.lo) || !isfinite(r.hi - r.lo))
        return; /* gnuplot's own choice */
    const double raw = (r.hi - r.lo) / 7.0, p = pow(10.0, floor(log10(raw))), m = raw / p;
    const double step = (m < 1.5 ? 1.0 : m < 3.5 ? 2.0 : m < 7.5 ? 5.0 : 10.0) * p;
    int dec = (int)-floor(log10(step) + 1e-9);
    if (dec < 0)
        dec = 0;
    cli_out_printf(f, "set %ctics %.10g\nset format %c '%%.%df'\n", axis, step, axis, dec);
}

/* The steps a course figure shows: the first second (variant 0) or all. */
static size_t course_steps(const report_fig_ctx *c, int variant)
{
    const size_t n = c->course->n_points;
    if (variant)
        return n;
    const size_t w = (size_t)ceil(c->window_m / c->course->config.dx_m) + 1;
    return w < n ? w : n;
}

/* Adds the values of quantity q (driveline d, wheel i) over the figure's steps to r; for
 * per-wheel quantities i = n_wheels means every wheel. */
static void course_range(const report_fig_ctx *c, int variant, out_col q, int d, size_t i,
                         double scale, value_range *r)
{
    const vds_sim_result *res = c->course;
    const size_t n = res->n_points, nw = res->n_wheels, steps = course_steps(c, variant);
    const size_t i0 = i < nw ? i : 0, i1 = i < nw ? i + 1 : nw;
    if (d >= 0 && (d >= VDS_N_DRIVELINES || !res->eta[d]))
        return;
    for (size_t j = 0; j < steps; ++j) {
        if (d >= 0 && res->status[d][j] != 0)
            continue;
        for (size_t w = i0; w < i1; ++w) {
            double v = NAN;
            switch (q) {
            case OUT_COL_MU: v = res->terrain.mu_px[w * n + j]; break;
            case OUT_COL_R: v = c->r0_m[w] * res->terrain.r_factor[w * n + j]; break;
            case OUT_COL_ETA: v = res->eta[d][j]; break;
            case OUT_COL_V_X: v = res->V[d][j]; break;
            case OUT_COL_S_DA: v = res->s_da[d][j]; break;
            case OUT_COL_F: v = res->F[d][w * n + j]; break;
            case OUT_COL_S: v = res->s[d][w * n + j]; break;
            default: break;
            }
            range_add(r, v * scale);
        }
    }
}

static void course_x_axis(cli_out *f, const report_fig_ctx *c, int variant)
{
    value_range r = {0.0, variant ? (double)(c->course->n_points - 1) * c->course->config.dx_m
                                  : c->window_m};
    axis_ticks(f, 'x', r);
}

/* One figure: a draw function writes the plot commands; figure() wraps them in a loop over the
 * two formats, with a reset before each, so both files show the same figure. */
typedef void (*draw_fn)(cli_out *f, const report_fig_ctx *c, int variant);

static void set_title(cli_out *f, const char *text) { report_set_title(f, text); }

void report_set_title(cli_out *f, const char *text)
{
    cli_out_puts(f, "set title ");
    out_gnuplot_string(f, text);
    cli_out_puts(f, " noenhanced\n");
}

int report_script_begin(cli_out *f, const char *cmd, const char *dir, const char *name,
                        const char *title, int w, int h)
{
    char path[CLI_PATH_MAX], file[160];
    snprintf(file, sizeof file, "%s.gp", name);
    if (cli_join_path(path, sizeof path, dir, file) != 0) {
        fprintf(stderr, "vds %s: %s/%s: path too long\n", cmd, dir, file);
        return VDS_EXIT_IO;
    }
    if (cli_out_open(f, cmd, path) != 0)
        return VDS_EXIT_IO;
    cli_out_puts(f, "# "); /* a comment: a line break in it would end it, so none is kept */
    for (const char *p = title; *p; ++p)
        cli_out_putc(f, (unsigned char)*p < 0x20 || *p == 0x7f ? ' ' : *p);
    cli_out_printf(f, "\n# Draws %s.png and %s.svg from the CSV files in this folder.\n"
                      "# Edit and rerun with: gnuplot %s.gp\n", name, name, name);
    cli_out_printf(f, "if (!exists(\"vds_output\")) vds_output = '%s'\n", name);
    cli_out_puts(f, "do for [ext in \"png svg\"] {\nreset\n");
    cli_out_printf(f, "if (ext eq \"png\") { set terminal pngcairo size %d,%d enhanced font "
                      "'DejaVu Sans,11' linewidth 1.5 } else { set terminal svg size %d,%d "
                      "enhanced font 'DejaVu Sans,11' linewidth 1.5 background rgb 'white' }\n",
                   w, h, w, h);
    cli_out_puts(f, "set output vds_output.'.'.ext\n");
    cli_out_puts(f, "set encoding utf8\nset datafile separator ','\nset grid lc rgb '#dddddd'\n"
                    "set key outside right top box spacing 1.2\n");
    return VDS_EXIT_OK;
}

int report_script_end(cli_out *f)
{
    cli_out_puts(f, "set output\n}\n");
    return cli_out_close(f);
}

static int figure(const char *cmd, const char *dir, const char *name, const char *title, int w,
                  int h, draw_fn draw, const report_fig_ctx *c, int variant)
{
    cli_out f;
    const int code = report_script_begin(&f, cmd, dir, name, title, w, h);
    if (code != VDS_EXIT_OK)
        return code;
    draw(&f, c, variant);
    return report_script_end(&f);
}

/* ---- Figs. 2-6: the three sweeps ------------------------------------------------------------ */

static const char *const case_color[3] = {"#1f77b4", "#d62728", "#2ca02c"};
/* Case I wide and solid under Case II dashed under Case III dash-dotted, each with its own
 * marker: overlapping curves stay distinguishable. */
static const char *const case_style[3] = {"lw 4 dt 1 pt 6 ps 1.3", "lw 2.2 dt 2 pt 2 ps 1.3",
                                          "lw 1.5 dt 4 pt 8 ps 1.3"};
static const char *const case_file[3] = {"sweep-case-I.csv", "sweep-case-II.csv",
                                         "sweep-case-III.csv"};
static const char *const case_label[3] = {"Case I (u_2 = u_fd)", "Case II (u_1 = u_fd)",
                                          "Case III (u_1 + u_2 = 2.1 u_fd)"};

/* Markers every few grid points, at different points for each case. */
static int marker_interval(const report_fig_ctx *c, int k)
{
    const int n = c->sweeps[k].points;
    const int base = n / 9 > 1 ? n / 9 : 1;
    return base + k * (n / 40 > 0 ? n / 40 : 1);
}

/* The range of sweep column q (1 m_H, 2 s, 3 F of every axle; 5 eta_vmp, 6 s_dv) over the three
 * cases, times scale. */
static value_range sweep_range(const report_fig_ctx *c, int q, double scale)
{
    value_range r = range_empty();
    for (int k = 0; k < 3; ++k) {
        const vds_study_sweep *s = &c->sweeps[k];
        for (int j = 0; j < s->points; ++j) {
            const vds_sweep_row *row = &s->rows[j];
            if (q == 5 || q == 6)
                range_add(&r, (q == 5 ? row->eta_vmp : row->s_dv) * scale);
            for (int a = 0; q <= 3 && a < s->n_axles; ++a)
                range_add(&r, (q == 1 ? row->axle[a].m_H : q == 2 ? row->axle[a].s
                                                                   : row->axle[a].F_x_N) * scale);
        }
    }
    return r;
}

static void sweep_axes(cli_out *f, const report_fig_ctx *c, const char *ylabel, value_range y)
{
    cli_out_puts(f, "set xlabel 'swept gear ratio: u_1 (Cases I, III) or u_2 (Case II) [-]'\n");
    cli_out_printf(f, "set ylabel \"%s\"\n", ylabel);
    axis_ticks(f, 'x', (value_range){c->sweeps[0].sweep.p_min, c->sweeps[0].sweep.p_max});
    axis_ticks(f, 'y', y);
}

/* Vertical dotted lines at the zero-force ratios of every case, labelled in the top margin
 * (outside the data); plot_zero_key adds their legend entry. */
static void zero_force_marks(cli_out *f, const report_fig_ctx *c)
{
    int tag = 10;
    double placed[3 * VDS_STUDY_MAX_ZEROS];
    int n_placed = 0;
    const double width = c->sweeps[0].sweep.p_max - c->sweeps[0].sweep.p_min;
    cli_out_puts(f, "set tmargin 7\nset title offset 0,3.2\n");
    for (int k = 0; k < 3; ++k) {
        const vds_study_sweep *s = &c->sweeps[k];
        for (int i = 0; i < s->n_zero; ++i, ++tag) {
            const double p = s->zero[i].p;
            int clash = 0; /* labels closer than their height are moved apart sideways */
            for (int j = 0; j < n_placed; ++j)
                clash += fabs(placed[j] - p) < 0.02 * width;
            if (n_placed < 3 * VDS_STUDY_MAX_ZEROS)
                placed[n_placed++] = p;
            cli_out_printf(f, "set arrow %d from %.10g, graph 0 to %.10g, graph 1 nohead dt 3 lw 1.5 "
                              "lc rgb '%s' back\n", tag, p, p, case_color[k]);
            cli_out_printf(f, "set label %d '%s %.3f' at %.10g, graph 1.01 rotate by 90 left "
                              "font ',9' tc rgb '%s' noenhanced offset %.1f,0\n", tag,
                           out_case_name(s->sweep.which), p, p, case_color[k], 1.1 * clash);
        }
    }
}

static void plot_zero_key(cli_out *f)
{
    cli_out_puts(f, ", \\\n     NaN with lines dt 3 lw 1.5 lc rgb '#555555' title 'zero force (case, ratio above)'");
}

/* One curve per case and swept group of quantity q (1 m_H, 2 s, 3 F) of the sweep CSVs, and one
 * per axle held at u_fd; zero_key: the legend entry of the zero-force marks. With the default
 * groups (axle 1, axle 2) the groups are the axles: "front axle", "rear axle". */
static void per_axle_plot(cli_out *f, const report_fig_ctx *c, int q, double scale, int zero_key)
{
    cli_out_puts(f, "plot ");
    int first = 1;
    for (int k = 0; k < 3; ++k) {
        const vds_study_sweep *s = &c->sweeps[k];
        int color = 0;
        for (int g = 1; g <= 2; ++g, ++color) {
            const unsigned m = s->sweep.group[g - 1];
            char label[96];
            int axle = 1;
            while (axle < 32 && !((m >> (axle - 1)) & 1u))
                ++axle;
            if (!(m & (m - 1))) /* one axle */
                out_axle_label(axle, s->n_axles, label, sizeof label);
            else
                out_axles_text(m, label, sizeof label);
            cli_out_printf(f, "%s'%s' using 1:(column(%d)*%g) with linespoints %s pi %d lc rgb '%s' "
                              "title 'Case %s, %s (u_%d)' noenhanced",
                           first ? "" : ", \\\n     ", case_file[k],
                           out_sweep_group_column(s, q, g), scale, case_style[k],
                           marker_interval(c, k), wheel_colors[color], out_case_name(s->sweep.which),
                           label, g);
            first = 0;
        }
        for (int a = 1; a <= s->n_axles; ++a)
            if ((s->held >> (a - 1)) & 1u) {
                char label[64];
                out_axle_label(a, s->n_axles, label, sizeof label);
                cli_out_printf(f, ", \\\n     '%s' using 1:(column(%d)*%g) with linespoints %s pi %d "
                                  "lc rgb '%s' title 'Case %s, %s (at u_fd)' noenhanced",
                               case_file[k], out_sweep_column(s, q, a), scale, case_style[k],
                               marker_interval(c, k), wheel_colors[(color++) % 8],
                               out_case_name(s->sweep.which), label);
            }
    }
    if (zero_key)
        plot_zero_key(f);
    cli_out_puts(f, "\n");
}

/* One curve per case of column q (4 s_da, 5 eta_vmp, 6 s_dv). */
static void per_case_plot(cli_out *f, const report_fig_ctx *c, int q)
{
    cli_out_puts(f, "plot ");
    for (int k = 0; k < 3; ++k)
        cli_out_printf(f, "%s'%s' using 1:%d with linespoints %s pi %d lc rgb '%s' title '%s' "
                          "noenhanced", k ? ", \\\n     " : "", case_file[k],
                       out_sweep_column(&c->sweeps[k], q, 0), case_style[k], marker_interval(c, k),
                       case_color[k], case_label[k]);
    cli_out_puts(f, "\n");
}

/* A sweep figure's title with the vehicle's name. */
static void sweep_title(cli_out *f, const char *what, const report_fig_ctx *c)
{
    char t[256];
    snprintf(t, sizeof t, "%s, %s", what, c->vehicle);
    set_title(f, t);
}

static void fig02(cli_out *f, const report_fig_ctx *c, int v)
{
    (void)v;
    sweep_title(f, "Fig. 2 - Kinematic discrepancy factors (Eq. 10)", c);
    sweep_axes(f, c, "m_H [-]", sweep_range(c, 1, 1.0));
    per_axle_plot(f, c, 1, 1.0, 0);
}
static void fig03(cli_out *f, const report_fig_ctx *c, int v)
{
    (void)v;
    sweep_title(f, "Fig. 3 - Tire slippages of the axles (Eq. 16)", c);
    sweep_axes(f, c, "s_{/Symbol d} [-]", sweep_range(c, 2, 1.0));
    cli_out_puts(f, "set xzeroaxis lt -1 lw 1\n");
    zero_force_marks(f, c);
    per_axle_plot(f, c, 2, 1.0, 1);
}
static void fig04(cli_out *f, const report_fig_ctx *c, int v)
{
    (void)v;
    sweep_title(f, "Fig. 4 - Circumferential forces of the axles (Eq. 25)", c);
    sweep_axes(f, c, "F_x [kN]", sweep_range(c, 3, 1e-3));
    cli_out_puts(f, "set xzeroaxis lt -1 lw 1\n");
    zero_force_marks(f, c);
    per_axle_plot(f, c, 3, 1e-3, 1);
}
/* Figs. 5-6: the plot on the left two thirds, the legend and the annotations to its right,
 * outside the data; each annotated point carries a marker on its curve. */
static void annotated_layout(cli_out *f)
{
    cli_out_puts(f, "set rmargin at screen 0.64\nset key at screen 0.99, screen 0.92 right top box\n");
}

/* Annotation `tag` at screen height y: a marker at (x, y_data) and the text to the right. */
static void annotate(cli_out *f, int tag, double x, double y, const char *color, int pt,
                     double screen_y, const char *text)
{
    cli_out_printf(f, "set label %d '' at %.10g, %.10g point pt %d ps 2.2 lc rgb '%s' front\n", tag,
                   x, y, pt, pt == 13 ? "black" : color);
    /* double quotes for the line break: the text is the program's own (numbers, no quotes) */
    cli_out_printf(f, "set label %d \"%s\" at screen 0.655, screen %.3f left font ',10' tc rgb "
                      "'%s' noenhanced\n", tag + 1, text, screen_y, color);
}

static void fig05(cli_out *f, const report_fig_ctx *c, int v)
{
    (void)v;
    annotated_layout(f);
    char text[200];
    snprintf(text, sizeof text, "diamond: Table 2, eta_max = %.4f at u_1 = %.3f", c->eta_max, c->u1_opt);
    annotate(f, 1, c->u1_opt, c->eta_max, case_color[2], 13, 0.62, text);
    const double pts[2][2][2] = {
        {{vds_study_zero_at(&c->sweeps[0], 1, 0), c->eta_I_from},
         {vds_study_zero_at(&c->sweeps[0], 2, 0), c->eta_I_to}},
        {{vds_study_zero_at(&c->sweeps[1], 2, 0), c->eta_II_from},
         {vds_study_zero_at(&c->sweeps[1], 1, 0), c->eta_II_to}}};
    for (int k = 0; k < 2; ++k)
        if (isfinite(pts[k][0][0]) && isfinite(pts[k][1][0]) && isfinite(pts[k][0][1]) &&
            isfinite(pts[k][1][1])) {
            snprintf(text, sizeof text, "squares: Case %s at its zero-force ratios,\\n"
                     "u = %.3f to %.3f: eta %.4f to %.4f (%+.1f %%)", k ? "II" : "I",
                     pts[k][0][0], pts[k][1][0], pts[k][0][1], pts[k][1][1],
                     100.0 * (pts[k][1][1] / pts[k][0][1] - 1.0));
            annotate(f, 3 + 3 * k, pts[k][0][0], pts[k][0][1], case_color[k], 5,
                     0.52 - 0.1 * k, text);
            cli_out_printf(f, "set label %d '' at %.10g, %.10g point pt 5 ps 1.8 lc rgb '%s' front\n",
                           5 + 3 * k, pts[k][1][0], pts[k][1][1], case_color[k]);
        }
    sweep_title(f, "Fig. 5 - Velocity-based mobility performance index (Eq. 19)", c);
    sweep_axes(f, c, "{/Symbol h}_{vmp} [-]", sweep_range(c, 5, 1.0));
    per_case_plot(f, c, 5);
}
static void fig06(cli_out *f, const report_fig_ctx *c, int v)
{
    (void)v;
    annotated_layout(f);
    char text[200];
    snprintf(text, sizeof text, "diamond: Table 2, s_dv,min = %.4f at u_1 = %.3f", c->s_dv_min,
             c->u1_opt);
    annotate(f, 1, c->u1_opt, c->s_dv_min, case_color[2], 13, 0.62, text);
    sweep_title(f, "Fig. 6 - Generalized slippage factor for velocity losses (Eq. 22)", c);
    sweep_axes(f, c, "s_{{/Symbol d}v} [-]", sweep_range(c, 6, 1.0));
    per_case_plot(f, c, 6);
}

/* ---- Figs. 8-13: the course ----------------------------------------------------------------- */

static const char *data_file(int variant) { return variant ? "course-envelope.csv" : "course-1s.csv"; }

static void course_axes(cli_out *f, const report_fig_ctx *c, int variant, value_range y)
{
    cli_out_printf(f, "set xlabel 'distance travelled by the first axle, x [m]%s'\n",
                   variant ? " (per bin: the band from min to max over every step, the line the "
                             "mean)" : " (the first second at V_{a*})");
    course_x_axis(f, c, variant);
    axis_ticks(f, 'y', y);
    if (!variant)
        cli_out_printf(f, "set xrange [0:%.10g]\n", c->window_m);
}

/* The range of quantity q of driveline d over every wheel (and, with s_da, its s_da too). */
static value_range wheels_range(const report_fig_ctx *c, int variant, out_col q, int d,
                                double scale, int with_s_da)
{
    value_range r = range_empty();
    course_range(c, variant, q, d, c->n_wheels, scale, &r);
    if (with_s_da)
        course_range(c, variant, OUT_COL_S_DA, d, 0, 1.0, &r);
    return r;
}

/* Driveline d's line or band of envelope quantity q (wheel i) with a color and title; s is the
 * scale. variant 0: every step (masked where it does not move); 1: band and mean. */
static void series_item(cli_out *f, const report_fig_ctx *c, int variant, out_col q, int d,
                        size_t i, double scale, const char *color, const char *style,
                        const char *title, int first)
{
    const char *sep = first ? "" : ", \\\n     ";
    if (!variant) {
        const int x = out_series_column(c->course, OUT_COL_X, -1, 0);
        const int col = out_series_column(c->course, q, d, i);
        const int status = d >= 0 ? out_series_column(c->course, OUT_COL_STATUS, d, 0) : 0;
        cli_out_printf(f, "%s'%s' using %d:", sep, data_file(0), x);
        if (status)
            cli_out_printf(f, "(strcol(%d) eq \"ok\" ? column(%d)*%g : NaN)", status, col, scale);
        else
            cli_out_printf(f, "(column(%d)*%g)", col, scale);
        cli_out_printf(f, " with lines %s lc rgb '%s' title ", style, color);
    } else {
        const int x = out_envelope_column(c->course, OUT_COL_X, -1, 0, OUT_MEAN);
        const int lo = out_envelope_column(c->course, q, d, i, OUT_MIN);
        const int hi = out_envelope_column(c->course, q, d, i, OUT_MAX);
        const int mean = out_envelope_column(c->course, q, d, i, OUT_MEAN);
        /* the band, its edges drawn (a one-bin dip shows as a spike), the mean */
        cli_out_printf(f, "%s'%s' using %d:(column(%d)*%g):(column(%d)*%g) with filledcurves "
                          "fs transparent solid 0.2 noborder lc rgb '%s' notitle, \\\n     "
                          "'%s' using %d:(column(%d)*%g) with lines lw 0.7 lc rgb '%s' notitle, \\\n     "
                          "'%s' using %d:(column(%d)*%g) with lines lw 0.7 lc rgb '%s' notitle, \\\n     "
                          "'%s' using %d:(column(%d)*%g) with lines %s lc rgb '%s' title ",
                       sep, data_file(1), x, lo, scale, hi, scale, color, data_file(1), x, lo,
                       scale, color, data_file(1), x, hi, scale, color, data_file(1), x, mean,
                       scale, style, color);
    }
    out_gnuplot_string(f, title);
    cli_out_puts(f, " noenhanced");
}

/* One line (or band) per wheel of quantity q (of driveline d, where it moves, when d >= 0). */
static void per_wheel(cli_out *f, const report_fig_ctx *c, int variant, out_col q, int d,
                      double scale)
{
    cli_out_puts(f, "plot ");
    for (size_t i = 0; i < c->n_wheels; ++i)
        series_item(f, c, variant, q, d, i, scale, wheel_colors[i % 8], "lw 1.5", c->wheel_names[i],
                    i == 0);
}

static void fig08(cli_out *f, const report_fig_ctx *c, int variant)
{
    char t[256];
    snprintf(t, sizeof t, "Fig. 8 - Peak friction coefficient under each wheel (terrain %s, seed %lu)",
             c->terrain, c->seed);
    set_title(f, t);
    course_axes(f, c, variant, wheels_range(c, variant, OUT_COL_MU, -1, 1.0, 0));
    cli_out_puts(f, "set ylabel '{/Symbol m}_{px} [-]'\n");
    per_wheel(f, c, variant, OUT_COL_MU, -1, 1.0);
    cli_out_puts(f, "\n");
}

static void fig09(cli_out *f, const report_fig_ctx *c, int variant)
{
    char t[256];
    snprintf(t, sizeof t, "Fig. 9 - Rolling radius in the driven mode of each wheel (terrain %s)",
             c->terrain);
    set_title(f, t);
    course_axes(f, c, variant, wheels_range(c, variant, OUT_COL_R, -1, 1000.0, 0));
    cli_out_puts(f, "set ylabel 'r^0 [mm]'\n");
    per_wheel(f, c, variant, OUT_COL_R, -1, 1000.0);
    cli_out_puts(f, "\n");
}

static void forces_slippage(cli_out *f, const report_fig_ctx *c, int variant, int d,
                            const char *title)
{
    cli_out_puts(f, "set multiplot layout 2,1 title ");
    out_gnuplot_string(f, title);
    cli_out_puts(f, " noenhanced\n");
    course_axes(f, c, variant, wheels_range(c, variant, OUT_COL_F, d, 1e-3, 0));
    cli_out_puts(f, "set title 'circumferential wheel forces (Eq. 25)'\nset ylabel 'F_x [kN]'\n");
    per_wheel(f, c, variant, OUT_COL_F, d, 1e-3);
    cli_out_puts(f, "\n");
    axis_ticks(f, 'y', wheels_range(c, variant, OUT_COL_S, d, 1.0, 1));
    cli_out_puts(f, "set title 'tire slippages (Eq. 16) and generalized slippage of the vehicle (Eq. 26)'\n"
                    "set ylabel 's [-]'\n");
    per_wheel(f, c, variant, OUT_COL_S, d, 1.0);
    series_item(f, c, variant, OUT_COL_S_DA, d, 0, 1.0, "black", "lw 2 dt 2", "s_da (Eq. 26)", 0);
    cli_out_puts(f, "\nunset multiplot\n");
}

static void fig10(cli_out *f, const report_fig_ctx *c, int variant)
{
    forces_slippage(f, c, variant, VDS_DRIVELINE_OPEN,
                    "Fig. 10 - Conventional driveline (three open differentials) on soil");
}

static void fig11(cli_out *f, const report_fig_ctx *c, int variant)
{
    char t[160];
    snprintf(t, sizeof t, "Fig. 11 - Virtual Driveline System (optimized, %s) on soil", c->norm);
    forces_slippage(f, c, variant, VDS_DRIVELINE_VDS, t);
}

/* The drivelines of Figs. 12-13: line style and color of each. */
static const struct {
    int d;
    const char *color, *style, *title;
} compared[] = {
    {VDS_DRIVELINE_OPEN, "#d62728", "lw 2 dt 1", "open differentials"},
    {VDS_DRIVELINE_LOCKED, "#2ca02c", "lw 1.6 dt 2", "locked ratios (u_fd)"},
    {VDS_DRIVELINE_EQUAL_SLIP, "#9467bd", "lw 1.4 dt 4", "equal slip"},
    {VDS_DRIVELINE_VDS, "#1f77b4", "lw 1.6 dt 1", "VDS (optimized)"},
};

static void compare(cli_out *f, const report_fig_ctx *c, int variant, const char *title,
                    out_col q, const char *ylabel, int means_V)
{
    cli_out_printf(f, "set multiplot title \"%s, normalization %s\"\n", title, c->norm);
    cli_out_puts(f, "set lmargin at screen 0.07\nset rmargin at screen 0.68\n"
                    "set bmargin at screen 0.22\nset tmargin at screen 0.86\n");
    value_range y = range_empty();
    for (size_t k = 0; k < sizeof compared / sizeof compared[0]; ++k)
        course_range(c, variant, q, compared[k].d, 0, 1.0, &y);
    course_axes(f, c, variant, y);
    cli_out_printf(f, "set title 'along the course'\nset ylabel \"%s\"\n"
                      "set key at screen 0.375, screen 0.06 center bottom horizontal box\n", ylabel);
    cli_out_puts(f, "plot ");
    int first = 1;
    for (size_t m = sizeof compared / sizeof compared[0]; m-- > 0;) { /* open drawn last, on top */
        const size_t k = m;
        const int d = compared[k].d;
        if (!c->course->eta[d] || (variant && d == VDS_DRIVELINE_EQUAL_SLIP))
            continue; /* not simulated; the whole course: equal slip lies under the others */
        series_item(f, c, variant, q, d, 0, 1.0, compared[k].color, compared[k].style,
                    compared[k].title, first);
        first = 0;
    }
    cli_out_puts(f, "\nset lmargin at screen 0.76\nset rmargin at screen 0.98\nunset xrange\n"
                    "set xrange [-0.6:3.6]\n"
                    "set title 'mean over the whole course'\nunset xlabel\nset format y '%.2f'\n"
                    "set ytics autofreq\n"
                    "set xtics ('open' 0, 'locked' 1, 'eq. slip' 2, 'VDS' 3) rotate by -30\n"
                    "set style fill solid 0.6\nset boxwidth 0.6\nset yrange [0:*]\nunset key\n"
                    "set samples 2\nplot ");
    first = 1;
    for (size_t k = 0; k < sizeof compared / sizeof compared[0]; ++k) {
        const vds_sim_stats *s = &c->course->stats[compared[k].d];
        const double m = means_V ? s->V_mean : s->eta_mean;
        if (s->steps == 0 || !isfinite(m))
            continue;
        cli_out_printf(f, "%s'+' using (%zu):(%.10g) every ::0::0 with boxes lc rgb '%s' notitle, \\\n"
                          "     '+' using (%zu):(%.10g):(sprintf('%%.4f', %.10g)) every ::0::0 with "
                          "labels offset 0,0.8 font ',9' notitle",
                       first ? "" : ", \\\n     ", k, m, compared[k].color, k, m, m);
        first = 0;
    }
    if (first) /* nothing moved: an empty panel */
        cli_out_puts(f, "'+' using (0):(NaN) every ::0::0 notitle");
    cli_out_puts(f, "\nunset multiplot\n");
}

static void fig12(cli_out *f, const report_fig_ctx *c, int variant)
{
    compare(f, c, variant, "Fig. 12 - Velocity-based mobility performance index", OUT_COL_ETA,
            "{/Symbol h}_{vmp} [-]", 0);
}

static void fig13(cli_out *f, const report_fig_ctx *c, int variant)
{
    compare(f, c, variant, "Fig. 13 - Actual velocity of the vehicle", OUT_COL_V_X, "V_x [m/s]", 1);
}

static const struct {
    const char *name;
    const char *title;
    draw_fn draw;
    int course; /* 1: drawn for the 1 s window and for the whole course */
    int w, h;
} figures[] = {
    {"fig02_kinematic_discrepancy", "Fig. 2 - Kinematic discrepancy factors", fig02, 0, 1100, 650},
    {"fig03_tire_slippage", "Fig. 3 - Tire slippages", fig03, 0, 1100, 650},
    {"fig04_circumferential_force", "Fig. 4 - Circumferential forces", fig04, 0, 1100, 650},
    {"fig05_mobility_index", "Fig. 5 - Velocity-based mobility performance index", fig05, 0, 1100, 650},
    {"fig06_velocity_loss_slippage", "Fig. 6 - Generalized slippage factor", fig06, 0, 1100, 650},
    {"fig08_peak_friction", "Fig. 8 - Peak friction coefficient", fig08, 1, 1100, 550},
    {"fig09_rolling_radius", "Fig. 9 - Rolling radius in the driven mode", fig09, 1, 1100, 550},
    {"fig10_open_forces_slippage", "Fig. 10 - Conventional driveline", fig10, 1, 1100, 900},
    {"fig11_vds_forces_slippage", "Fig. 11 - Virtual Driveline System", fig11, 1, 1100, 900},
    {"fig12_mobility_index", "Fig. 12 - Mobility index, every driveline", fig12, 1, 1300, 620},
    {"fig13_velocity", "Fig. 13 - Actual velocity, every driveline", fig13, 1, 1300, 620},
};

enum { N_FIGURES = sizeof figures / sizeof figures[0] };

/* Figure k's file stem for variant v. */
static void stem(size_t k, int v, char *name, size_t cap)
{
    if (figures[k].course)
        snprintf(name, cap, "%s_%s", figures[k].name, v ? "course" : "1s");
    else
        snprintf(name, cap, "%s", figures[k].name);
}

size_t report_figure_count(void)
{
    size_t n = 0;
    for (size_t k = 0; k < N_FIGURES; ++k)
        n += figures[k].course ? 2 : 1;
    return n;
}

int report_figure_info(size_t index, char *name, size_t cap, char *title, size_t tcap)
{
    size_t n = 0;
    for (size_t k = 0; k < N_FIGURES; ++k)
        for (int v = 0; v < (figures[k].course ? 2 : 1); ++v, ++n) {
            if (n != index)
                continue;
            stem(k, v, name, cap);
            if (figures[k].course)
                snprintf(title, tcap, "%s (%s)", figures[k].title,
                         v ? "the whole course" : "the first second");
            else
                snprintf(title, tcap, "%s", figures[k].title);
            return 0;
        }
    return -1;
}

int report_write_figure_scripts(const char *cmd, const char *dir, const report_fig_ctx *c)
{
    for (size_t k = 0; k < N_FIGURES; ++k)
        for (int v = 0; v < (figures[k].course ? 2 : 1); ++v) {
            char name[128];
            stem(k, v, name, sizeof name);
            const int code = figure(cmd, dir, name, figures[k].title, figures[k].w, figures[k].h,
                                    figures[k].draw, c, v);
            if (code != VDS_EXIT_OK)
                return code;
        }
    return VDS_EXIT_OK;
}

/* Renames the temporary pictures to NAME.png and NAME.svg (keep) or removes them. */
static int finish_pictures(const char *dir, const char *tmp, const char *name, int keep)
{
    int rc = 0;
    static const char *const ext[2] = {"png", "svg"};
    for (int e = 0; e < 2; ++e) {
        char from[CLI_PATH_MAX], to[CLI_PATH_MAX];
        if (snprintf(from, sizeof from, "%s/%s.%s", dir, tmp, ext[e]) >= (int)sizeof from ||
            snprintf(to, sizeof to, "%s/%s.%s", dir, name, ext[e]) >= (int)sizeof to)
            return -1;
        if (keep && rename(from, to) != 0)
            rc = -1;
        if (!keep || rc != 0)
            unlink(from);
    }
    return rc;
}

int report_run_gnuplot(const char *dir, const char *name)
{
    /* the pictures' temporary stem: the program's own characters only (it is gnuplot code) */
    char tmp[200], setting[260];
    snprintf(tmp, sizeof tmp, ".%s.tmp%ld", name, (long)getpid());
    snprintf(setting, sizeof setting, "vds_output='%s'", tmp);
    const pid_t pid = fork();
    if (pid < 0)
        return -1;
    if (pid == 0) {
        char script[160];
        snprintf(script, sizeof script, "%s.gp", name);
        if (chdir(dir) != 0)
            _exit(126);
        execlp("gnuplot", "gnuplot", "-e", setting, script, (char *)NULL);
        _exit(127);
    }
    int status = 0;
    if (waitpid(pid, &status, 0) < 0)
        return -1;
    const int rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (finish_pictures(dir, tmp, name, rc == 0) != 0 && rc == 0)
        return -1;
    return rc;
}
