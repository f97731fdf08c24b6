/* The report's figures: gnuplot scripts next to the data, and running them. */
#ifndef VDS_REPORT_FIGURES_H
#define VDS_REPORT_FIGURES_H

#include <stddef.h>

/* What the scripts need besides the CSV files. */
typedef struct {
    size_t n_wheels;
    const char *wheel_names[16];
    const char *terrain;
    const char *norm;
    unsigned long seed;
    double window_m;        /* the first second at V_a* [m] */
    double eta_max, u1_opt; /* Table 2 point, for Fig. 5 */
    double eta_open, eta_vds, V_open, V_vds; /* course means, for Figs. 12-13 */
} report_fig_ctx;

/* Number of figures, and the file stem and title of figure `index`. */
size_t report_figure_count(void);
int report_figure_info(size_t index, char *name, size_t cap, char *title, size_t tcap);

/* Writes every figure's script NAME.gp into dir. 0, or -1 on I/O failure. */
int report_write_figure_scripts(const char *dir, const report_fig_ctx *c);

/* Runs gnuplot NAME.gp in dir; its exit code, 127 if gnuplot is missing, -1 on failure. */
int report_run_gnuplot(const char *dir, const char *name);

#endif
