/* The report as a document: the study (vds/study.h) laid out once as a sequence of blocks
 * (headings, paragraphs, bullets, tables, figures) for the Markdown and HTML writers, and its
 * summary for report.json. Every number is formatted here (n/a for a value that does not
 * exist, never "-0", the same decimals for a quantity everywhere); the writers only escape and
 * mark up.
 *
 * Every text of the document, the program's own and the names from input files (vehicle,
 * terrain) inside it alike, is escaped by each writer for its format: no text is markup. */
#ifndef VDS_REPORT_DOC_H
#define VDS_REPORT_DOC_H

#include <stddef.h>

#include "vds/study.h"

#define REP_MAX_COLS 11
#define REP_MAX_ROWS 16
#define REP_CELL 72
#define REP_TEXT 1400

typedef struct {
    char title[160];
    char intro[REP_TEXT];               /* a paragraph under the title, or "" */
    size_t n_cols, n_rows;
    char head[REP_MAX_COLS][REP_CELL];
    char cell[REP_MAX_ROWS][REP_MAX_COLS][REP_CELL];
    size_t n_notes;
    char note[REP_MAX_ROWS][REP_TEXT];  /* "quantity: why" */
} rep_table;

typedef enum { REP_H2, REP_H3, REP_PARA, REP_BULLET, REP_TABLE, REP_FIGURE } rep_kind;

typedef struct {
    rep_kind kind;
    size_t index;                       /* REP_TABLE: into tables; REP_FIGURE: into figures */
    char text[REP_TEXT];                /* headings, paragraphs, bullets */
} rep_block;

#define REP_MAX_TABLES 40
#define REP_MAX_BLOCKS 256
#define REP_MAX_FIGURES 48
#define REP_MAX_SUMMARY 12

typedef struct {
    char title[320];
    rep_block block[REP_MAX_BLOCKS];
    size_t n_blocks;
    rep_table tables[REP_MAX_TABLES];
    size_t n_tables;
    size_t n_figures;
    char figure_name[REP_MAX_FIGURES][128], figure_title[REP_MAX_FIGURES][160];
    int figures_drawn;                  /* 0: gnuplot was not run (or failed) */
    size_t summary_first, n_summary;    /* the summary's bullets: block[first .. first + n) */
} rep_doc;

/* What the layout needs besides the study. */
typedef struct {
    const vds_vehicle_spec *veh;
    const vds_terrain_spec *ter;
    size_t envelope_bins;               /* rows of course-envelope.csv */
    int figures_drawn;
} rep_context;

/* Lays the study out. */
void rep_doc_build(rep_doc *doc, const vds_study *s, const rep_context *c);

/* ---- pieces shared by report_doc.c and report_summary.c ---------------------------------- */

/* A block of the given kind with printf-formatted text (the program's format). */
void rep_add(rep_doc *d, rep_kind kind, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* A new table (with its block) of n_cols columns named by head[]. */
rep_table *rep_new_table(rep_doc *d, const char *title, size_t n_cols, const char *const *head);

/* Cell (row, col) of t, printf-formatted. */
void rep_cell(rep_table *t, size_t row, size_t col, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* A figure block: the figure (file stem, title) appended to the document's list. */
void rep_add_figure(rep_doc *d, const char *name, const char *title);

/* The summary and, for the paper's vehicle, what is reproduced (report_summary.c). */
void rep_summary(rep_doc *d, const vds_study *s, const rep_context *c);
void rep_reproduced(rep_doc *d, const vds_study *s);
/* The paper's +16.61 % explained (the cap, the split) and the Case I/II readings. */
void rep_explained(rep_doc *d, const vds_study *s, const rep_context *c);
/* The time-domain section with its tables and figures, and its bullet of the summary
 * (report_drive_doc.c). */
void rep_drive_section(rep_doc *d, const vds_study *s);
void rep_drive_summary(rep_doc *d, const vds_study *s);

#endif
