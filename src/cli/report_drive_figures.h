/* The report's time-domain figures (study_drive.h): for each place, the speed along the course,
 * one wheel's slip and every wheel's torque of the figure drivelines, and on a circle the path;
 * gnuplot scripts next to their data (drive-PLACE-DRIVELINE.csv, out_drive_series_csv).
 *
 * As for the other figures (report_figures.h): every name from an input file (vehicle, wheel,
 * terrain) appears only inside a single-quoted gnuplot string (esc_gnuplot) drawn noenhanced;
 * the data columns are addressed by number. */
#ifndef VDS_REPORT_DRIVE_FIGURES_H
#define VDS_REPORT_DRIVE_FIGURES_H

#include <stddef.h>

#include "vds/study_drive.h"

/* The series file of driveline k (registry index) on place pl: "drive-KEY-NAME.csv". */
void report_drive_series_file(const vds_study_drive_place *pl, size_t k, char *buf, size_t cap);

/* The registry bits of the drivelines whose series a place's figures draw (kept and not empty). */
unsigned report_drive_figure_drivelines(const vds_study_drive *d, const vds_study_drive_place *pl);

/* Number of figures (0 when the part did not run), and the file stem and title of figure
 * `index` (0, or -1 past the end). The title holds the terrain's name (escape it). */
size_t report_drive_figure_count(const vds_study_drive *d);
int report_drive_figure_info(const vds_study_drive *d, size_t index, char *name, size_t cap,
                             char *title, size_t tcap);

/* Figures of one place (they follow each other, place by place, in the figure indices). */
size_t report_drive_place_figure_count(const vds_study_drive_place *pl);

/* Writes the data of the part into dir: drive-drivelines.csv (out_study_drive_csv) and the
 * series of the figures, one file per place and driveline (nothing when the part did not run).
 * Returns an exit code. */
int report_write_drive_data(const char *cmd, const char *dir, const vds_study_drive *d);

/* Writes every figure's script into dir (each atomically). Returns an exit code. */
int report_write_drive_figure_scripts(const char *cmd, const char *dir, const vds_study_drive *d);

#endif
