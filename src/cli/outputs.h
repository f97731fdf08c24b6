/* What the commands write: CSV files, JSON objects, progress on the terminal. Shared by the
 * commands and by vds report, so that the report's numbers are the commands' numbers.
 *
 * CSV follows RFC 4180: a field holding a comma, a double quote, CR or LF is quoted (wheel
 * names are part of the series' column names); a number that is not finite is an empty cell;
 * no "-0". */
#ifndef VDS_OUTPUTS_H
#define VDS_OUTPUTS_H

#include <cjson/cJSON.h>
#include <stddef.h>

#include "cli_out.h"
#include "vds/simulate.h"
#include "vds/study.h"
#include "vds/sweep.h"

/* "I", "II", "III". */
const char *out_case_name(vds_sweep_case c);

/* A CSV number cell: ",%.10g"-style with `digits` significant digits, or an empty cell. */
void out_csv_number(cli_out *o, double v, int digits);

/* The sweep's grid as CSV (docs/json-output.md). Returns an exit code. */
int out_sweep_csv(const char *cmd, const char *path, const vds_study_sweep *sw);

/* The JSON object of vds sweep --json. */
cJSON *out_sweep_json(const vds_vehicle_spec *spec, const vds_study_sweep *sw);

/* The columns of the series CSV. */
typedef enum {
    OUT_COL_X, OUT_COL_MU, OUT_COL_R,                              /* the course, per wheel */
    OUT_COL_STATUS, OUT_COL_ETA, OUT_COL_V_X, OUT_COL_S_DA,        /* per driveline */
    OUT_COL_U, OUT_COL_S, OUT_COL_F, OUT_COL_T, OUT_COL_OMEGA      /* per driveline and wheel */
} out_col;

/* The 1-based column of quantity q (of driveline d and wheel i where it applies) in the series
 * CSV of r; 0 if the file has no such column. gnuplot scripts address columns by this number,
 * so no name from a file is written into a script. */
int out_series_column(const vds_sim_result *r, out_col q, int d, size_t i);

/* Rows j0, j0 + stride, ... < j1 of a simulation's series as CSV. Returns an exit code. */
int out_series_csv(const char *cmd, const char *path, const vds_vehicle_spec *veh,
                   const vds_sim_result *r, size_t j0, size_t j1, size_t stride);

/* One row per Monte Carlo run. Returns an exit code. */
int out_runs_csv(const char *cmd, const char *path, const vds_sim_result *runs, size_t nr);

/* The JSON object of vds simulate --json (mc may be NULL). */
cJSON *out_sim_json(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                    const vds_sim_result *r, const vds_mc_summary *mc);

/* 1 if driveline d was simulated in r and could not move at any step (immobilized or
 * infeasible everywhere). */
int out_driveline_stuck(const vds_sim_result *r, int d);

/* Progress on stderr, only when it is a terminal and not quiet. */
typedef struct {
    int enabled;
    const char *label;
} out_progress;
out_progress out_progress_start(const char *label, int quiet);
/* A callback for vds_monte_carlo (NULL when disabled). */
vds_progress_fn out_progress_fn(const out_progress *p);
void out_progress_step(const out_progress *p, const char *what);
void out_progress_end(const out_progress *p);

#endif
