/* What vds drive and vds report write of the time-domain vehicle (drive.h, study_drive.h): a
 * driveline's metrics as JSON, the time series and the report's table as CSV (RFC 4180; wheel
 * and terrain names are escaped fields). Shared so that the report's numbers are in the objects
 * vds drive --json prints. */
#ifndef VDS_OUTPUTS_DRIVE_H
#define VDS_OUTPUTS_DRIVE_H

#include <cjson/cJSON.h>

#include "cli_out.h"
#include "vds/drive.h"
#include "vds/study_drive.h"

/* A driveline's metrics into o (docs/dynamics.md "Metrics and output"): status, the numbers,
 * with_steady: the steady state; the driveline's extras under "extra", its estimator's under
 * "estimator" (per wheel by name under estimator.wheels). */
void out_drive_metrics_json(cJSON *o, const vds_vehicle_spec *veh, const vds_drive_metrics *m,
                            int with_steady);

/* The time series of the drivelines of mask (registry bits) in one file: "driveline" and "mode"
 * columns, then vds_drive_series_column_name's (so column j of the series is CSV column j + 3).
 * Returns an exit code. */
int out_drive_series_csv(const char *cmd, const char *path, const vds_vehicle_spec *veh,
                         vds_drive_mode mode, const vds_drive_series *series, unsigned mask);

/* The 1-based CSV column of out_drive_series_csv holding the series column `what` (a global
 * column such as "s_m" when wheel < 0, else wheel's "<wheel name>_<what>"); 0 if none. */
int out_drive_series_column(const vds_vehicle_spec *veh, int wheel, const char *what);

/* The report's time-domain table: one row per place, mode and driveline. Returns an exit code. */
int out_study_drive_csv(const char *cmd, const char *path, const vds_study_drive *d);

/* The time-domain part of report.json (docs/json-output.md). */
cJSON *out_study_drive_json(const vds_study_drive *d);

#endif
