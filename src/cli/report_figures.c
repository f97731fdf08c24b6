/* gnuplot scripts of the report's figures, written next to their data so that users can edit
 * and rerun them (gnuplot FILE.gp in the report folder). Each script draws one figure as PNG and
 * as SVG. */
#define _POSIX_C_SOURCE 200809L
#include "report_figures.h"

#include <stdio.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

static const char *const wheel_colors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                           "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"};

/* One figure: a draw function writes the plot commands; figure() wraps them in a loop over the
 * two formats, with a reset before each, so both files show the same figure. */
typedef void (*draw_fn)(FILE *f, const report_fig_ctx *c, int variant);

static int figure(const char *dir, const char *name, const char *title, int w, int h, draw_fn draw,
                  const report_fig_ctx *c, int variant)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s.gp", dir, name);
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    fprintf(f, "# %s\n# Draws %s.png and %s.svg from the CSV files in this folder.\n"
               "# Edit and rerun with: gnuplot %s.gp\n", title, name, name, name);
    fprintf(f, "do for [ext in \"png svg\"] {\n");
    fprintf(f, "reset\n");
    fprintf(f, "if (ext eq \"png\") { set terminal pngcairo size %d,%d enhanced font 'DejaVu Sans,11' "
               "linewidth 1.5 } else { set terminal svg size %d,%d enhanced font 'DejaVu Sans,11' "
               "linewidth 1.5 background rgb 'white' }\n", w, h, w, h);
    fprintf(f, "set output '%s.'.ext\n", name);
    fprintf(f, "set encoding utf8\nset datafile separator ','\nset grid lc rgb '#dddddd'\n"
               "set key outside right top box opaque\n");
    draw(f, c, variant);
    fprintf(f, "set output\n}\n");
    return fclose(f) == 0 ? 0 : -1;
}

/* ---- Figs. 2-6: the three sweeps ------------------------------------------------------------ */

static void sweep_plot(FILE *f, const char *title, const char *ylabel, const char *c1,
                       const char *c2, double scale)
{
    fprintf(f, "set title \"%s\"\n", title);
    fprintf(f, "set xlabel 'swept gear ratio: u_1 (Cases I, III) or u_2 (Case II) [-]'\n");
    fprintf(f, "set ylabel \"%s\"\n", ylabel);
    if (c2) {
        fprintf(f, "plot 'sweep-case-I.csv' using \"p\":(column(\"%s\")*%g) with lines lw 2 lc rgb '#1f77b4' title 'Case I, front axle', \\\n", c1, scale);
        fprintf(f, "     'sweep-case-I.csv' using \"p\":(column(\"%s\")*%g) with lines lw 2 dt 2 lc rgb '#1f77b4' title 'Case I, rear axle', \\\n", c2, scale);
        fprintf(f, "     'sweep-case-II.csv' using \"p\":(column(\"%s\")*%g) with lines lw 2 lc rgb '#d62728' title 'Case II, front axle', \\\n", c1, scale);
        fprintf(f, "     'sweep-case-II.csv' using \"p\":(column(\"%s\")*%g) with lines lw 2 dt 2 lc rgb '#d62728' title 'Case II, rear axle', \\\n", c2, scale);
        fprintf(f, "     'sweep-case-III.csv' using \"p\":(column(\"%s\")*%g) with lines lw 2 lc rgb '#2ca02c' title 'Case III, front axle', \\\n", c1, scale);
        fprintf(f, "     'sweep-case-III.csv' using \"p\":(column(\"%s\")*%g) with lines lw 2 dt 2 lc rgb '#2ca02c' title 'Case III, rear axle'\n", c2, scale);
    } else {
        fprintf(f, "plot 'sweep-case-I.csv' using \"p\":\"%s\" with lines lw 2 lc rgb '#1f77b4' title 'Case I (u_2 = u_{fd})', \\\n", c1);
        fprintf(f, "     'sweep-case-II.csv' using \"p\":\"%s\" with lines lw 2 lc rgb '#d62728' title 'Case II (u_1 = u_{fd})', \\\n", c1);
        fprintf(f, "     'sweep-case-III.csv' using \"p\":\"%s\" with lines lw 2 lc rgb '#2ca02c' title 'Case III (u_1 + u_2 = 2.1 u_{fd})'\n", c1);
    }
}

static void fig02(FILE *f, const report_fig_ctx *c, int v)
{
    (void)c; (void)v;
    sweep_plot(f, "Fig. 2 - Kinematic discrepancy factors (Eq. 10), paper-4x4", "m_H [-]", "m_H1", "m_H2", 1.0);
}
static void fig03(FILE *f, const report_fig_ctx *c, int v)
{
    (void)c; (void)v;
    sweep_plot(f, "Fig. 3 - Tire slippages of the front and rear wheels (Eq. 16)", "s_{/Symbol d} [-]", "s1", "s2", 1.0);
}
static void fig04(FILE *f, const report_fig_ctx *c, int v)
{
    (void)c; (void)v;
    sweep_plot(f, "Fig. 4 - Circumferential forces of the front and rear axles (Eq. 25)", "F_x [kN]", "F1_N", "F2_N", 1e-3);
}
static void fig05(FILE *f, const report_fig_ctx *c, int v)
{
    (void)v;
    fprintf(f, "set label 1 sprintf('Table 2: {/Symbol h}_{max} = %%.4f at u_1 = %%.3f', %.10g, %.10g) "
               "at %.10g, %.10g point pt 7 ps 1.5 offset 1,-1\n", c->eta_max, c->u1_opt, c->u1_opt, c->eta_max);
    sweep_plot(f, "Fig. 5 - Velocity-based mobility performance index (Eq. 19)", "{/Symbol h}_{vmp} [-]", "eta_vmp", NULL, 1.0);
}
static void fig06(FILE *f, const report_fig_ctx *c, int v)
{
    (void)c; (void)v;
    sweep_plot(f, "Fig. 6 - Generalized slippage factor for velocity losses (Eq. 22)", "s_{{/Symbol d}v} [-]", "s_dv", NULL, 1.0);
}

/* ---- Figs. 8-13: the course ----------------------------------------------------------------- */

static const char *data_file(int variant) { return variant ? "course-all.csv" : "course-1s.csv"; }

static void course_axes(FILE *f, const report_fig_ctx *c, int variant)
{
    fprintf(f, "set xlabel 'distance travelled x [m]%s'\n",
            variant ? "" : " (the first second at V_{a*})");
    if (!variant)
        fprintf(f, "set xrange [0:%.10g]\n", c->window_m);
}

static void per_wheel(FILE *f, const report_fig_ctx *c, int variant, const char *prefix,
                      double scale, const char *status)
{
    fprintf(f, "plot ");
    for (size_t i = 0; i < c->n_wheels; ++i) {
        if (status)
            fprintf(f, "%s'%s' using \"x_m\":(strcol(\"%s\") eq \"ok\" ? column(\"%s%s\")*%g : NaN) "
                       "with lines lw 1.5 lc rgb '%s' title '%s'",
                    i ? ", \\\n     " : "", data_file(variant), status, prefix, c->wheel_names[i],
                    scale, wheel_colors[i % 8], c->wheel_names[i]);
        else
            fprintf(f, "%s'%s' using \"x_m\":(column(\"%s%s\")*%g) with lines lw 1.5 lc rgb '%s' title '%s'",
                    i ? ", \\\n     " : "", data_file(variant), prefix, c->wheel_names[i], scale,
                    wheel_colors[i % 8], c->wheel_names[i]);
    }
}

static void fig08(FILE *f, const report_fig_ctx *c, int variant)
{
    fprintf(f, "set title \"Fig. 8 - Peak friction coefficient under each wheel (terrain %s, seed %lu)\"\n",
            c->terrain, c->seed);
    course_axes(f, c, variant);
    fprintf(f, "set ylabel '{/Symbol m}_{px} [-]'\n");
    per_wheel(f, c, variant, "mu_", 1.0, NULL);
    fprintf(f, "\n");
}

static void fig09(FILE *f, const report_fig_ctx *c, int variant)
{
    fprintf(f, "set title \"Fig. 9 - Rolling radius in the driven mode of each wheel (terrain %s)\"\n",
            c->terrain);
    course_axes(f, c, variant);
    fprintf(f, "set ylabel 'r^0 [mm]'\n");
    per_wheel(f, c, variant, "r_", 1000.0, NULL);
    fprintf(f, "\n");
}

static void forces_slippage(FILE *f, const report_fig_ctx *c, int variant, const char *d,
                            const char *title)
{
    char prefix[32], status[32], sda[32];
    snprintf(prefix, sizeof prefix, "%s_F_", d);
    snprintf(status, sizeof status, "%s_status", d);
    snprintf(sda, sizeof sda, "%s_s_da", d);
    fprintf(f, "set multiplot layout 2,1 title \"%s\"\n", title);
    course_axes(f, c, variant);
    fprintf(f, "set title 'circumferential wheel forces (Eq. 25)'\nset ylabel 'F_x [kN]'\n");
    per_wheel(f, c, variant, prefix, 1e-3, status);
    fprintf(f, "\nset title 'tire slippages (Eq. 16) and generalized slippage of the vehicle (Eq. 26)'\n"
               "set ylabel 's [-]'\n");
    snprintf(prefix, sizeof prefix, "%s_s_", d);
    per_wheel(f, c, variant, prefix, 1.0, status);
    fprintf(f, ", \\\n     '%s' using \"x_m\":(strcol(\"%s\") eq \"ok\" ? column(\"%s\") : NaN) "
               "with lines lw 2.5 lc rgb 'black' title 's_{{/Symbol d}a}'\n",
            data_file(variant), status, sda);
    fprintf(f, "unset multiplot\n");
}

static void fig10(FILE *f, const report_fig_ctx *c, int variant)
{
    forces_slippage(f, c, variant, "open",
                    "Fig. 10 - Conventional driveline (three open differentials) on soil");
}

static void fig11(FILE *f, const report_fig_ctx *c, int variant)
{
    char t[160];
    snprintf(t, sizeof t, "Fig. 11 - Virtual Driveline System (optimized, %s) on soil", c->norm);
    forces_slippage(f, c, variant, "vds", t);
}

static void compare(FILE *f, const report_fig_ctx *c, int variant, const char *title,
                    const char *col, const char *ylabel, double open_mean, double vds_mean,
                    double scale)
{
    fprintf(f, "set multiplot layout 1,2 title \"%s\"\n", title);
    fprintf(f, "set size 0.68,0.93\nset origin 0,0\n");
    course_axes(f, c, variant);
    fprintf(f, "set title 'along the course'\nset ylabel \"%s\"\nset key inside bottom right box opaque\n", ylabel);
    fprintf(f, "plot '%s' using \"x_m\":(strcol(\"open_status\") eq \"ok\" ? column(\"open_%s\")*%g : NaN) with lines lw 1.5 lc rgb '#d62728' title 'conventional (open differentials)', \\\n"
               "     '%s' using \"x_m\":(strcol(\"vds_status\") eq \"ok\" ? column(\"vds_%s\")*%g : NaN) with lines lw 1.5 lc rgb '#1f77b4' title 'VDS (optimized)'\n",
            data_file(variant), col, scale, data_file(variant), col, scale);
    fprintf(f, "set size 0.32,0.93\nset origin 0.68,0\nunset xrange\nset xrange [-0.6:1.6]\n"
               "set title 'mean over the whole course'\nunset xlabel\nset xtics ('conventional' 0, 'VDS' 1)\n"
               "set style fill solid 0.6\nset boxwidth 0.6\nset yrange [0:*]\nunset key\n");
    fprintf(f, "set samples 2\n");
    fprintf(f, "plot '+' using (0):(%.10g) every ::0::0 with boxes lc rgb '#d62728' notitle, \\\n"
               "     '+' using (1):(%.10g) every ::0::0 with boxes lc rgb '#1f77b4' notitle, \\\n"
               "     '+' using (0):(%.10g):(sprintf('%%.4f', %.10g)) every ::0::0 with labels offset 0,1 notitle, \\\n"
               "     '+' using (1):(%.10g):(sprintf('%%.4f', %.10g)) every ::0::0 with labels offset 0,1 notitle\n",
            open_mean, vds_mean, open_mean, open_mean, vds_mean, vds_mean);
    fprintf(f, "unset multiplot\n");
}

static void fig12(FILE *f, const report_fig_ctx *c, int variant)
{
    compare(f, c, variant, "Fig. 12 - Velocity-based mobility performance index, two drivelines",
            "eta", "{/Symbol h}_{vmp} [-]", c->eta_open, c->eta_vds, 1.0);
}

static void fig13(FILE *f, const report_fig_ctx *c, int variant)
{
    compare(f, c, variant, "Fig. 13 - Actual velocity of the vehicle, two drivelines", "V_x",
            "V_x [m/s]", c->V_open, c->V_vds, 1.0);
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

size_t report_figure_count(void)
{
    size_t n = 0;
    for (size_t k = 0; k < sizeof figures / sizeof figures[0]; ++k)
        n += figures[k].course ? 2 : 1;
    return n;
}

int report_figure_info(size_t index, char *name, size_t cap, char *title, size_t tcap)
{
    size_t n = 0;
    for (size_t k = 0; k < sizeof figures / sizeof figures[0]; ++k) {
        for (int v = 0; v < (figures[k].course ? 2 : 1); ++v, ++n) {
            if (n != index)
                continue;
            if (figures[k].course) {
                snprintf(name, cap, "%s_%s", figures[k].name, v ? "course" : "1s");
                snprintf(title, tcap, "%s (%s)", figures[k].title,
                         v ? "the whole course" : "the first second");
            } else {
                snprintf(name, cap, "%s", figures[k].name);
                snprintf(title, tcap, "%s", figures[k].title);
            }
            return v;
        }
    }
    return -1;
}

int report_write_figure_scripts(const char *dir, const report_fig_ctx *c)
{
    for (size_t k = 0; k < sizeof figures / sizeof figures[0]; ++k)
        for (int v = 0; v < (figures[k].course ? 2 : 1); ++v) {
            char name[128];
            if (figures[k].course)
                snprintf(name, sizeof name, "%s_%s", figures[k].name, v ? "course" : "1s");
            else
                snprintf(name, sizeof name, "%s", figures[k].name);
            if (figure(dir, name, figures[k].title, figures[k].w, figures[k].h, figures[k].draw, c, v) != 0)
                return -1;
        }
    return 0;
}

int report_run_gnuplot(const char *dir, const char *name)
{
    const pid_t pid = fork();
    if (pid < 0)
        return -1;
    if (pid == 0) {
        char script[160];
        snprintf(script, sizeof script, "%s.gp", name);
        if (chdir(dir) != 0)
            _exit(126);
        execlp("gnuplot", "gnuplot", script, (char *)NULL);
        _exit(127);
    }
    int status = 0;
    if (waitpid(pid, &status, 0) < 0)
        return -1;
    if (!WIFEXITED(status))
        return -1;
    return WEXITSTATUS(status);
}
