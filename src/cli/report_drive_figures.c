/* gnuplot scripts of the report's time-domain figures (report_drive_figures.h). */
#include "report_drive_figures.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli_common.h"
#include "escape.h"
#include "outputs_drive.h"
#include "report_figures.h"

/* Each driveline's colour and dash, the same in every figure. */
static const struct {
    const char *name, *color, *style;
} dl_style[] = {
    {"open", "#d62728", "lw 1.6 dt 1"},   {"locked", "#2ca02c", "lw 1.8 dt 2"},
    {"lsd", "#8c564b", "lw 1.5 dt 3"},    {"tcs", "#ff7f0e", "lw 1.6 dt 4"},
    {"ev-torque", "#e377c2", "lw 1.5 dt 5"}, {"ev-slip", "#7f7f7f", "lw 1.5 dt 3"},
    {"vds-oracle", "#9467bd", "lw 1.6 dt 1"}, {"vds", "#1f77b4", "lw 2.2 dt 1"},
};

static const char *const wheel_colors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                           "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"};

static void style_of(const char *name, const char **color, const char **style)
{
    *color = "#000000";
    *style = "lw 1.5 dt 1";
    for (size_t j = 0; j < sizeof dl_style / sizeof dl_style[0]; ++j)
        if (strcmp(dl_style[j].name, name) == 0) {
            *color = dl_style[j].color;
            *style = dl_style[j].style;
        }
}

enum { FIG_SPEED, FIG_SLIP, FIG_TORQUE, FIG_PATH, FIG_KINDS };

static const char *const kind_stem[FIG_KINDS] = {"speed", "slip", "torque", "path"};

void report_drive_series_file(const vds_study_drive_place *pl, size_t k, char *buf, size_t cap)
{
    size_t n;
    const vds_driveline *const *all = vds_drivelines(&n);
    snprintf(buf, cap, "drive-%s-%s.csv", pl->key, k < n ? all[k]->name : "none");
}

/* The entry of the figure mode in pl->mode (0 if it is not there). */
static size_t figure_mode_index(const vds_study_drive *d)
{
    for (size_t m = 0; m < VDS_STUDY_DRIVE_N_MODES; ++m)
        if (vds_study_drive_mode_at(m) == d->config.figure_mode)
            return m;
    return 0;
}

unsigned report_drive_figure_drivelines(const vds_study_drive *d, const vds_study_drive_place *pl)
{
    const vds_study_drive_mode *md = &pl->mode[figure_mode_index(d)];
    unsigned bits = 0;
    for (size_t k = 0; k < d->n_drivelines && k < VDS_DRIVE_MAX_DRIVELINES; ++k)
        if (((d->config.figure_drivelines >> k) & 1u) && md->series[k].n_rows > 0)
            bits |= 1u << k;
    return bits;
}

static size_t kinds_of(const vds_study_drive_place *pl) { return pl->radius_m > 0.0 ? 4 : 3; }

size_t report_drive_place_figure_count(const vds_study_drive_place *pl) { return kinds_of(pl); }

size_t report_drive_figure_count(const vds_study_drive *d)
{
    size_t n = 0;
    for (size_t p = 0; d->available && p < d->n_places; ++p)
        n += kinds_of(&d->place[p]);
    return n;
}

/* Figure `index` as (place, kind); 0, or -1 past the end. */
static int locate(const vds_study_drive *d, size_t index, size_t *place, int *kind)
{
    for (size_t p = 0; d->available && p < d->n_places; ++p) {
        const size_t nk = kinds_of(&d->place[p]);
        if (index < nk) {
            *place = p;
            *kind = (int)index;
            return 0;
        }
        index -= nk;
    }
    return -1;
}

/* The stem "drive_KEY_KIND" with the key's '-' as '_'. */
static void stem(const vds_study_drive_place *pl, int kind, char *name, size_t cap)
{
    snprintf(name, cap, "drive_%s_%s", pl->key, kind_stem[kind]);
    for (char *c = name; *c; ++c)
        if (*c == '-')
            *c = '_';
}

/* What the figure shows, without any name from input (the script's comment line). */
static void what(const vds_study_drive *d, const vds_study_drive_place *pl, int kind, char *buf,
                 size_t cap)
{
    static const char *const text[FIG_KINDS] = {
        "speed of the centre of mass along the course", "slip of the first wheel",
        "wheel torques", "the path on the circle and the offset from it"};
    snprintf(buf, cap, "Time domain, %s: %s (%s)", pl->key, text[kind],
             vds_drive_mode_name(d->config.figure_mode));
}

int report_drive_figure_info(const vds_study_drive *d, size_t index, char *name, size_t cap,
                             char *title, size_t tcap)
{
    size_t p;
    int kind;
    if (locate(d, index, &p, &kind) != 0)
        return -1;
    const vds_study_drive_place *pl = &d->place[p];
    stem(pl, kind, name, cap);
    static const char *const text[FIG_KINDS] = {"speed along the course", "slip of one wheel",
                                                "wheel torques", "the path"};
    snprintf(title, tcap, "Time domain, terrain %s, %s: %s (%s)", pl->terrain, pl->course,
             text[kind], vds_drive_mode_name(d->config.figure_mode));
    return 0;
}

int report_write_drive_data(const char *cmd, const char *dir, const vds_study_drive *d)
{
    char path[CLI_PATH_MAX], name[160];
    if (!d->available)
        return VDS_EXIT_OK;
    int code = VDS_EXIT_OK;
    if (cli_join_path(path, sizeof path, dir, "drive-drivelines.csv") != 0) {
        fprintf(stderr, "vds %s: %s/drive-drivelines.csv: path too long\n", cmd, dir);
        return VDS_EXIT_IO;
    }
    code = out_study_drive_csv(cmd, path, d);
    const size_t m = figure_mode_index(d);
    for (size_t p = 0; p < d->n_places && code == VDS_EXIT_OK; ++p) {
        const vds_study_drive_place *pl = &d->place[p];
        const unsigned mask = report_drive_figure_drivelines(d, pl);
        for (size_t k = 0; k < d->n_drivelines && code == VDS_EXIT_OK; ++k) {
            if (!((mask >> k) & 1u))
                continue;
            report_drive_series_file(pl, k, name, sizeof name);
            if (cli_join_path(path, sizeof path, dir, name) != 0) {
                fprintf(stderr, "vds %s: %s/%s: path too long\n", cmd, dir, name);
                return VDS_EXIT_IO;
            }
            code = out_drive_series_csv(cmd, path, &d->vehicle, d->config.figure_mode,
                                        pl->mode[m].series, 1u << k);
        }
    }
    return code;
}

/* ---- the scripts ------------------------------------------------------------------------------ */

typedef struct {
    const vds_study_drive *d;
    const vds_study_drive_place *pl;
    const vds_study_drive_mode *md;
    unsigned mask;                   /* the drivelines drawn */
} fig;

/* The range of series column j (0-based; j2 >= 0: the hypotenuse with column j2) of the drawn
 * drivelines, times scale. */
static void series_range(const fig *g, size_t k_only, int j, int j2, double scale, double *lo,
                         double *hi)
{
    const size_t nc = vds_drive_series_columns(g->d->vehicle.model.n);
    for (size_t k = 0; k < g->d->n_drivelines; ++k) {
        if (!((g->mask >> k) & 1u) || (k_only != (size_t)-1 && k != k_only) || j < 0)
            continue;
        const vds_drive_series *s = &g->md->series[k];
        for (size_t r = 0; r < s->n_rows; ++r) {
            double v = s->data[r * nc + (size_t)j];
            if (j2 >= 0)
                v = hypot(v, s->data[r * nc + (size_t)j2]);
            v *= scale;
            if (isfinite(v)) {
                *lo = fmin(*lo, v);
                *hi = fmax(*hi, v);
            }
        }
    }
}

/* The 0-based series column of what (wheel < 0: a global column), -1 if none. */
static int series_col(const fig *g, int wheel, const char *what_col)
{
    return out_drive_series_column(&g->d->vehicle, wheel, what_col) - 3;
}

/* "set xlabel" and ticks of the distance along the course. */
static void distance_axis(cli_out *f, const fig *g)
{
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    series_range(g, (size_t)-1, series_col(g, -1, "s_m"), -1, 1.0, &lo, &hi);
    cli_out_puts(f, "set xlabel 'distance of the rear reference point along the course, s [m]'\n");
    report_axis_ticks(f, 'x', lo, hi);
}

/* The title: what, the vehicle, the terrain (both escaped), the course and the mode. */
static void title(cli_out *f, const fig *g, const char *what_text, const char *extra)
{
    char t[400];
    snprintf(t, sizeof t, "Time domain - %s%s, vehicle %s, terrain %s, %s, %s", what_text, extra,
             g->d->vehicle.name, g->pl->terrain, g->pl->course,
             vds_drive_mode_name(g->md->config.mode));
    report_set_title(f, t);
}

/* One line per drawn driveline of y = expr (gnuplot, of column numbers) against x column. */
static void plot_drivelines(cli_out *f, const fig *g, int x_col, const char *y_expr)
{
    size_t n;
    const vds_driveline *const *all = vds_drivelines(&n);
    cli_out_puts(f, "plot ");
    int first = 1;
    for (size_t k = 0; k < n; ++k) {
        if (!((g->mask >> k) & 1u))
            continue;
        char file[160];
        const char *color, *style;
        report_drive_series_file(g->pl, k, file, sizeof file);
        style_of(all[k]->name, &color, &style);
        cli_out_printf(f, "%s'%s' using %d:%s with lines %s lc rgb '%s' title ", first ? "" : ", \\\n     ",
                       file, x_col, y_expr, style, color);
        out_gnuplot_string(f, all[k]->name);
        cli_out_puts(f, " noenhanced");
        first = 0;
    }
    if (first) /* nothing to draw: an empty plot */
        cli_out_puts(f, "'+' using (0):(NaN) every ::0::0 notitle");
    cli_out_puts(f, "\n");
}

static void draw_speed(cli_out *f, const fig *g)
{
    const int vx = series_col(g, -1, "V_x_m_s"), vy = series_col(g, -1, "V_y_m_s");
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    series_range(g, (size_t)-1, vx, vy, 1.0, &lo, &hi);
    title(f, g, "speed along the course", "");
    distance_axis(f, g);
    report_axis_ticks(f, 'y', lo, hi);
    cli_out_puts(f, "set ylabel 'speed of the centre of mass, |V| [m/s]'\n");
    char y[96];
    snprintf(y, sizeof y, "(sqrt(column(%d)**2 + column(%d)**2))", vx + 3, vy + 3);
    plot_drivelines(f, g, series_col(g, -1, "s_m") + 3, y);
}

static void draw_slip(cli_out *f, const fig *g)
{
    const int s = series_col(g, 0, "s");
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    series_range(g, (size_t)-1, s, -1, 1.0, &lo, &hi);
    title(f, g, "slip of wheel ", g->d->vehicle.info[0].name);
    distance_axis(f, g);
    report_axis_ticks(f, 'y', lo, hi);
    cli_out_puts(f, "set ylabel 'slip s (the relaxed slip state) [-]'\n");
    char y[32];
    snprintf(y, sizeof y, "%d", s + 3);
    plot_drivelines(f, g, series_col(g, -1, "s_m") + 3, y);
}

/* One panel per drawn driveline, one line per wheel, the same torque range in every panel. */
static void draw_torque(cli_out *f, const fig *g)
{
    const vds_vehicle_spec *veh = &g->d->vehicle;
    size_t n, panels = 0;
    const vds_driveline *const *all = vds_drivelines(&n);
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (size_t i = 0; i < veh->model.n; ++i)
        series_range(g, (size_t)-1, series_col(g, (int)i, "T_N_m"), -1, 1e-3, &lo, &hi);
    for (size_t k = 0; k < n; ++k)
        panels += (g->mask >> k) & 1u;
    const size_t cols = panels > 1 ? 2 : 1, rows = panels > 0 ? (panels + cols - 1) / cols : 1;
    char t[400];
    snprintf(t, sizeof t, "Time domain - wheel torques, vehicle %s, terrain %s, %s, %s", veh->name,
             g->pl->terrain, g->pl->course, vds_drive_mode_name(g->md->config.mode));
    cli_out_printf(f, "set multiplot layout %zu,%zu title ", rows, cols);
    out_gnuplot_string(f, t);
    cli_out_puts(f, " noenhanced\n");
    distance_axis(f, g);
    report_axis_ticks(f, 'y', lo, hi);
    if (hi > lo)
        cli_out_printf(f, "set yrange [%.10g:%.10g]\n", lo - 0.05 * (hi - lo), hi + 0.05 * (hi - lo));
    cli_out_puts(f, "set ylabel 'wheel torque T [kN m]'\nset key outside right top box\n");
    const int x = series_col(g, -1, "s_m") + 3;
    for (size_t k = 0; k < n; ++k) {
        if (!((g->mask >> k) & 1u))
            continue;
        char file[160];
        report_drive_series_file(g->pl, k, file, sizeof file);
        cli_out_puts(f, "set title ");
        out_gnuplot_string(f, all[k]->name);
        cli_out_puts(f, " noenhanced\nplot ");
        for (size_t i = 0; i < veh->model.n; ++i) {
            cli_out_printf(f, "%s'%s' using %d:(column(%d)*1e-3) with lines lw 1.3 lc rgb '%s' "
                              "title ", i ? ", \\\n     " : "", file, x,
                           series_col(g, (int)i, "T_N_m") + 3, wheel_colors[i % 8]);
            out_gnuplot_string(f, veh->info[i].name);
            cli_out_puts(f, " noenhanced");
        }
        cli_out_puts(f, "\n");
    }
    if (panels == 0)
        cli_out_puts(f, "plot '+' using (0):(NaN) every ::0::0 notitle\n");
    cli_out_puts(f, "unset multiplot\n");
}

/* The path of the centre of mass in the plane with the course (of the rear reference point),
 * and the reference point's offset from the course along it. */
static void draw_path(cli_out *f, const fig *g)
{
    const double R = g->pl->radius_m;
    char t[400];
    snprintf(t, sizeof t, "Time domain - the path, vehicle %s, terrain %s, %s, %s",
             g->d->vehicle.name, g->pl->terrain, g->pl->course,
             vds_drive_mode_name(g->md->config.mode));
    cli_out_puts(f, "set multiplot layout 1,2 title ");
    out_gnuplot_string(f, t);
    cli_out_puts(f, " noenhanced\n");
    double xlo = HUGE_VAL, xhi = -HUGE_VAL, ylo = HUGE_VAL, yhi = -HUGE_VAL;
    series_range(g, (size_t)-1, series_col(g, -1, "X_m"), -1, 1.0, &xlo, &xhi);
    series_range(g, (size_t)-1, series_col(g, -1, "Y_m"), -1, 1.0, &ylo, &yhi);
    cli_out_puts(f, "set title 'the centre of mass; grey: the course'\nset size ratio -1\n"
                    "set xlabel 'X [m]'\n"
                    "set ylabel 'Y [m]'\nunset key\n");
    report_axis_ticks(f, 'x', fmin(xlo, -R), fmax(xhi, R));
    report_axis_ticks(f, 'y', fmin(ylo, 0.0), fmax(yhi, 2.0 * R));
    cli_out_printf(f, "set samples 721\nplot sample [t=0:2*pi] '+' using (%.10g*sin($1)):(%.10g*(1-cos($1))) "
                      "with lines lw 4 lc rgb '#cccccc' notitle, \\\n     ", R, R);
    char y[32];
    snprintf(y, sizeof y, "%d", series_col(g, -1, "Y_m") + 3);
    /* the drivelines after the course: plot_drivelines starts its own plot, so write them here */
    size_t n;
    const vds_driveline *const *all = vds_drivelines(&n);
    int first = 1;
    for (size_t k = 0; k < n; ++k) {
        if (!((g->mask >> k) & 1u))
            continue;
        char file[160];
        const char *color, *style;
        report_drive_series_file(g->pl, k, file, sizeof file);
        style_of(all[k]->name, &color, &style);
        cli_out_printf(f, "%s'%s' using %d:%s with lines %s lc rgb '%s' title ",
                       first ? "" : ", \\\n     ", file, series_col(g, -1, "X_m") + 3, y, style,
                       color);
        out_gnuplot_string(f, all[k]->name);
        cli_out_puts(f, " noenhanced");
        first = 0;
    }
    if (first)
        cli_out_puts(f, "NaN notitle");
    cli_out_puts(f, "\nset size noratio\nset samples 100\nset key outside right top box\n"
                    "set title 'offset of the rear reference point from the course'\n");
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    const int off = series_col(g, -1, "path_offset_m");
    series_range(g, (size_t)-1, off, -1, 1.0, &lo, &hi);
    distance_axis(f, g);
    report_axis_ticks(f, 'y', lo, hi);
    cli_out_puts(f, "set ylabel 'path offset (left > 0) [m]'\n");
    snprintf(y, sizeof y, "%d", off + 3);
    plot_drivelines(f, g, series_col(g, -1, "s_m") + 3, y);
    cli_out_puts(f, "unset multiplot\n");
}

int report_write_drive_figure_scripts(const char *cmd, const char *dir, const vds_study_drive *d)
{
    static const int size[FIG_KINDS][2] = {{1100, 550}, {1100, 550}, {1200, 800}, {1300, 620}};
    for (size_t index = 0; index < report_drive_figure_count(d); ++index) {
        size_t p;
        int kind;
        if (locate(d, index, &p, &kind) != 0)
            break;
        const fig g = {d, &d->place[p], &d->place[p].mode[figure_mode_index(d)],
                       report_drive_figure_drivelines(d, &d->place[p])};
        char name[128], comment[200];
        stem(g.pl, kind, name, sizeof name);
        what(d, g.pl, kind, comment, sizeof comment);
        cli_out f;
        int code = report_script_begin(&f, cmd, dir, name, comment, size[kind][0], size[kind][1]);
        if (code != VDS_EXIT_OK)
            return code;
        switch (kind) {
        case FIG_SPEED: draw_speed(&f, &g); break;
        case FIG_SLIP: draw_slip(&f, &g); break;
        case FIG_TORQUE: draw_torque(&f, &g); break;
        default: draw_path(&f, &g); break;
        }
        if ((code = report_script_end(&f)) != VDS_EXIT_OK)
            return code;
    }
    return VDS_EXIT_OK;
}
