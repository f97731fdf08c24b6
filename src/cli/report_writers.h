/* The report's writers: each formats the study (report.json) or its layout (report.md,
 * report.html) and writes one file atomically (cli_out). Each returns an exit code. */
#ifndef VDS_REPORT_WRITERS_H
#define VDS_REPORT_WRITERS_H

#include "report_doc.h"
#include "vds/study.h"

/* report.md: tables, figures as PNG links. */
int report_write_md(const char *cmd, const char *path, const rep_doc *d);

/* report.html: self-contained, the figures' SVG files of folder dir inline. */
int report_write_html(const char *cmd, const char *path, const char *dir, const rep_doc *d);

/* report.json: every number, in the objects vds sweep --json and vds simulate --json print. */
int report_write_json(const char *cmd, const char *path, const vds_study *s, const rep_doc *d,
                      const vds_vehicle_spec *veh, const vds_terrain_spec *ter);

#endif
