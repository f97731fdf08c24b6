/* The report as a document: the study (vds/study.h) laid out as text, tables and figures, once,
 * for the Markdown and HTML writers. Every number is formatted here (n/a for a value that does
 * not exist, never "-0"); the writers only escape and mark up.
 *
 * Text from input files (the vehicle's and terrain's names) is kept apart (rep_doc.vehicle,
 * rep_doc.terrain) so that each writer escapes it for its format; everything else is the
 * program's own text. */
#ifndef VDS_REPORT_DOC_H
#define VDS_REPORT_DOC_H

#include <stddef.h>

#include "vds/study.h"

#define REP_MAX_COLS 11
#define REP_MAX_ROWS 16
#define REP_CELL 64
#define REP_TEXT 640

typedef struct {
    const char *title;
    int part;                           /* index into rep_doc.part_title */
    char intro[REP_TEXT];               /* a paragraph under the title, or "" */
    size_t n_cols, n_rows;
    const char *head[REP_MAX_COLS];
    char cell[REP_MAX_ROWS][REP_MAX_COLS][REP_CELL];
    size_t n_notes;
    char note[REP_MAX_ROWS][REP_TEXT];  /* "quantity: why" */
} rep_table;

#define REP_MAX_TABLES 8
#define REP_MAX_FIGURES 32

typedef struct {
    const char *vehicle, *terrain;      /* names from input: escape them */
    char course[REP_TEXT];              /* the intro after "Vehicle NAME, terrain NAME, " */
    char part_title[2][128];
    rep_table tables[REP_MAX_TABLES];
    size_t n_tables;
    char monte_carlo[REP_TEXT];         /* after the words "Monte Carlo", or "" */
    size_t n_figures;
    char figure_name[REP_MAX_FIGURES][128], figure_title[REP_MAX_FIGURES][160];
    int figures_drawn;                  /* 0: gnuplot was not run (or failed) */
    size_t stride;                      /* course-all.csv holds every stride-th step */
} rep_doc;

/* Lays the study out. stride: the step of course-all.csv; figures_drawn as above. */
void rep_doc_build(rep_doc *doc, const vds_study *s, const vds_vehicle_spec *veh,
                   const vds_terrain_spec *ter, size_t stride, int figures_drawn);

/* The report's title. */
extern const char rep_title[];

#endif
