/* gnuplot scripts of the report's figures, written next to their data so that users can edit
 * and rerun them (gnuplot FILE.gp in the report folder). Each script draws one figure as PNG and
 * as SVG. How names are kept out of gnuplot's reach: report_figures.h. */
#define _POSIX_C_SOURCE 200809L
#include "report_figures.h"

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

/* One figure: a draw function writes the plot commands; figure() wraps them in a loop over the
 * two formats, with a reset before each, so both files show the same figure. */
typedef void (*draw_fn)(cli_out *f, const report_fig_ctx *c, int variant);

/* "set title TEXT noenhanced" with TEXT escaped. */
static void set_title(cli_out *f, const char *text)
{
    cli_out_puts(f, "set title ");
    out_gnuplot_string(f, text);
    cli_out_puts(f, " noenhanced\n");
}

static int figure(const char *cmd, const char *dir, const char *name, const char *title, int w,
                  int h, draw_fn draw, const report_fig_ctx *c, int variant)
{
    char path[CLI_PATH_MAX], file[160];
    snprintf(file, sizeof file, "%s.gp", name);
    cli_out f;
    if (cli_join_path(path, sizeof path, dir, file) != 0) {
        fprintf(stderr, "vds %s: %s/%s: path too long\n", cmd, dir, file);
        return VDS_EXIT_IO;
    }
    if (cli_out_open(&f, cmd, path) != 0)
        return VDS_EXIT_IO;
    cli_out_printf(&f, "# %s\n# Draws %s.png and %s.svg from the CSV files in this folder.\n"
                       "# Edit and rerun with: gnuplot %s.gp\n", title, name, name, name);
    cli_out_printf(&f, "if (!exists(\"vds_output\")) vds_output = '%s'\n", name);
    cli_out_puts(&f, "do for [ext in \"png svg\"] {\nreset\n");
    cli_out_printf(&f, "if (ext eq \"png\") { set terminal pngcairo size %d,%d enhanced font "
                       "'DejaVu Sans,11' linewidth 1.5 } else { set terminal svg size %d,%d "
                       "enhanced font 'DejaVu Sans,11' linewidth 1.5 background rgb 'white' }\n",
                   w, h, w, h);
    cli_out_puts(&f, "set output vds_output.'.'.ext\n");
    cli_out_puts(&f, "set encoding utf8\nset datafile separator ','\nset grid lc rgb '#dddddd'\n"
                     "set key outside right top box opaque\n");
    draw(&f, c, variant);
    cli_out_puts(&f, "set output\n}\n");
    return cli_out_close(&f);
}

/* ---- Figs. 2-6: the three sweeps ------------------------------------------------------------ */

static void sweep_plot(cli_out *f, const char *title, const char *ylabel, const char *c1,
                       const char *c2, double scale)
{
    set_title(f, title);
    cli_out_puts(f, "set xlabel 'swept gear ratio: u_1 (Cases I, III) or u_2 (Case II) [-]'\n");
    cli_out_printf(f, "set ylabel \"%s\"\n", ylabel);
    static const char *const file[3] = {"sweep-case-I.csv", "sweep-case-II.csv", "sweep-case-III.csv"};
    static const char *const color[3] = {"#1f77b4", "#d62728", "#2ca02c"};
    static const char *const label[3] = {"Case I (u_2 = u_{fd})", "Case II (u_1 = u_{fd})",
                                         "Case III (u_1 + u_2 = 2.1 u_{fd})"};
    static const char *const cases[3] = {"I", "II", "III"};
    cli_out_puts(f, "plot ");
    for (int k = 0; k < 3; ++k) {
        const char *sep = k ? ", \\\n     " : "";
        if (c2)
            cli_out_printf(f, "%s'%s' using \"p\":(column(\"%s\")*%g) with lines lw 2 lc rgb '%s' "
                              "title 'Case %s, front axle', \\\n     '%s' using \"p\":(column(\"%s\")*%g) "
                              "with lines lw 2 dt 2 lc rgb '%s' title 'Case %s, rear axle'",
                           sep, file[k], c1, scale, color[k], cases[k], file[k], c2, scale,
                           color[k], cases[k]);
        else
            cli_out_printf(f, "%s'%s' using \"p\":\"%s\" with lines lw 2 lc rgb '%s' title '%s'",
                           sep, file[k], c1, color[k], label[k]);
    }
    cli_out_puts(f, "\n");
}

/* A sweep figure's title with the vehicle's name. */
static void sweep_title(char *buf, size_t cap, const char *what, const report_fig_ctx *c)
{
    snprintf(buf, cap, "%s, %s", what, c->vehicle);
}

static void fig02(cli_out *f, const report_fig_ctx *c, int v)
{
    char t[256];
    (void)v;
    sweep_title(t, sizeof t, "Fig. 2 - Kinematic discrepancy factors (Eq. 10)", c);
    sweep_plot(f, t, "m_H [-]", "m_H1", "m_H2", 1.0);
}
static void fig03(cli_out *f, const report_fig_ctx *c, int v)
{
    char t[256];
    (void)v;
    sweep_title(t, sizeof t, "Fig. 3 - Tire slippages of the front and rear wheels (Eq. 16)", c);
    sweep_plot(f, t, "s_{/Symbol d} [-]", "s1", "s2", 1.0);
}
static void fig04(cli_out *f, const report_fig_ctx *c, int v)
{
    char t[256];
    (void)v;
    sweep_title(t, sizeof t, "Fig. 4 - Circumferential forces of the front and rear axles (Eq. 25)", c);
    sweep_plot(f, t, "F_x [kN]", "F1_N", "F2_N", 1e-3);
}
static void fig05(cli_out *f, const report_fig_ctx *c, int v)
{
    char t[256];
    (void)v;
    cli_out_printf(f, "set label 1 sprintf('Table 2: {/Symbol h}_{max} = %%.4f at u_1 = %%.3f', %.10g, %.10g) "
                      "at %.10g, %.10g point pt 7 ps 1.5 offset 1,-1\n",
                   c->eta_max, c->u1_opt, c->u1_opt, c->eta_max);
    sweep_title(t, sizeof t, "Fig. 5 - Velocity-based mobility performance index (Eq. 19)", c);
    sweep_plot(f, t, "{/Symbol h}_{vmp} [-]", "eta_vmp", NULL, 1.0);
}
static void fig06(cli_out *f, const report_fig_ctx *c, int v)
{
    char t[256];
    (void)v;
    sweep_title(t, sizeof t, "Fig. 6 - Generalized slippage factor for velocity losses (Eq. 22)", c);
    sweep_plot(f, t, "s_{{/Symbol d}v} [-]", "s_dv", NULL, 1.0);
}

/* ---- Figs. 8-13: the course ----------------------------------------------------------------- */

static const char *data_file(int variant) { return variant ? "course-all.csv" : "course-1s.csv"; }

static void course_axes(cli_out *f, const report_fig_ctx *c, int variant)
{
    cli_out_printf(f, "set xlabel 'distance travelled x [m]%s'\n",
                   variant ? "" : " (the first second at V_{a*})");
    if (!variant)
        cli_out_printf(f, "set xrange [0:%.10g]\n", c->window_m);
}

/* One line per wheel of quantity q (of driveline d), where that driveline moves when d >= 0. */
static void per_wheel(cli_out *f, const report_fig_ctx *c, int variant, out_col q, int d,
                      double scale)
{
    const int x = out_series_column(c->course, OUT_COL_X, -1, 0);
    const int status = d >= 0 ? out_series_column(c->course, OUT_COL_STATUS, d, 0) : 0;
    cli_out_puts(f, "plot ");
    for (size_t i = 0; i < c->n_wheels; ++i) {
        const int col = out_series_column(c->course, q, d, i);
        cli_out_printf(f, "%s'%s' using %d:", i ? ", \\\n     " : "", data_file(variant), x);
        if (status)
            cli_out_printf(f, "(strcol(%d) eq \"ok\" ? column(%d)*%g : NaN)", status, col, scale);
        else
            cli_out_printf(f, "(column(%d)*%g)", col, scale);
        cli_out_printf(f, " with lines lw 1.5 lc rgb '%s' title ", wheel_colors[i % 8]);
        out_gnuplot_string(f, c->wheel_names[i]);
        cli_out_puts(f, " noenhanced");
    }
}

static void fig08(cli_out *f, const report_fig_ctx *c, int variant)
{
    char t[256];
    snprintf(t, sizeof t, "Fig. 8 - Peak friction coefficient under each wheel (terrain %s, seed %lu)",
             c->terrain, c->seed);
    set_title(f, t);
    course_axes(f, c, variant);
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
    course_axes(f, c, variant);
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
    course_axes(f, c, variant);
    cli_out_puts(f, "set title 'circumferential wheel forces (Eq. 25)'\nset ylabel 'F_x [kN]'\n");
    per_wheel(f, c, variant, OUT_COL_F, d, 1e-3);
    cli_out_puts(f, "\nset title 'tire slippages (Eq. 16) and generalized slippage of the vehicle (Eq. 26)'\n"
                    "set ylabel 's [-]'\n");
    per_wheel(f, c, variant, OUT_COL_S, d, 1.0);
    cli_out_printf(f, ", \\\n     '%s' using %d:(strcol(%d) eq \"ok\" ? column(%d) : NaN) "
                      "with lines lw 2.5 lc rgb 'black' title 's_{{/Symbol d}a}'\n",
                   data_file(variant), out_series_column(c->course, OUT_COL_X, -1, 0),
                   out_series_column(c->course, OUT_COL_STATUS, d, 0),
                   out_series_column(c->course, OUT_COL_S_DA, d, 0));
    cli_out_puts(f, "unset multiplot\n");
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

static void compare(cli_out *f, const report_fig_ctx *c, int variant, const char *title,
                    out_col q, const char *ylabel, double open_mean, double vds_mean)
{
    const int x = out_series_column(c->course, OUT_COL_X, -1, 0);
    const int so = out_series_column(c->course, OUT_COL_STATUS, VDS_DRIVELINE_OPEN, 0);
    const int sv = out_series_column(c->course, OUT_COL_STATUS, VDS_DRIVELINE_VDS, 0);
    const int co = out_series_column(c->course, q, VDS_DRIVELINE_OPEN, 0);
    const int cv = out_series_column(c->course, q, VDS_DRIVELINE_VDS, 0);
    cli_out_printf(f, "set multiplot layout 1,2 title \"%s\"\n", title);
    cli_out_puts(f, "set size 0.68,0.93\nset origin 0,0\n");
    course_axes(f, c, variant);
    cli_out_printf(f, "set title 'along the course'\nset ylabel \"%s\"\nset key inside bottom right box opaque\n", ylabel);
    cli_out_printf(f, "plot '%s' using %d:(strcol(%d) eq \"ok\" ? column(%d) : NaN) with lines lw 1.5 lc rgb '#d62728' title 'conventional (open differentials)', \\\n"
                      "     '%s' using %d:(strcol(%d) eq \"ok\" ? column(%d) : NaN) with lines lw 1.5 lc rgb '#1f77b4' title 'VDS (optimized)'\n",
                   data_file(variant), x, so, co, data_file(variant), x, sv, cv);
    cli_out_puts(f, "set size 0.32,0.93\nset origin 0.68,0\nunset xrange\nset xrange [-0.6:1.6]\n"
                    "set title 'mean over the whole course'\nunset xlabel\nset xtics ('conventional' 0, 'VDS' 1)\n"
                    "set style fill solid 0.6\nset boxwidth 0.6\nset yrange [0:*]\nunset key\n");
    cli_out_puts(f, "set samples 2\n");
    cli_out_printf(f, "plot '+' using (0):(%.10g) every ::0::0 with boxes lc rgb '#d62728' notitle, \\\n"
                      "     '+' using (1):(%.10g) every ::0::0 with boxes lc rgb '#1f77b4' notitle, \\\n"
                      "     '+' using (0):(%.10g):(sprintf('%%.4f', %.10g)) every ::0::0 with labels offset 0,1 notitle, \\\n"
                      "     '+' using (1):(%.10g):(sprintf('%%.4f', %.10g)) every ::0::0 with labels offset 0,1 notitle\n",
                   open_mean, vds_mean, open_mean, open_mean, vds_mean, vds_mean);
    cli_out_puts(f, "unset multiplot\n");
}

static void fig12(cli_out *f, const report_fig_ctx *c, int variant)
{
    compare(f, c, variant, "Fig. 12 - Velocity-based mobility performance index, two drivelines",
            OUT_COL_ETA, "{/Symbol h}_{vmp} [-]", c->eta_open, c->eta_vds);
}

static void fig13(cli_out *f, const report_fig_ctx *c, int variant)
{
    compare(f, c, variant, "Fig. 13 - Actual velocity of the vehicle, two drivelines", OUT_COL_V_X,
            "V_x [m/s]", c->V_open, c->V_vds);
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
    {"fig12_mobility_index", "Fig. 12 - Mobility index, two drivelines", fig12, 1, 1300, 550},
    {"fig13_velocity", "Fig. 13 - Actual velocity, two drivelines", fig13, 1, 1300, 550},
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
