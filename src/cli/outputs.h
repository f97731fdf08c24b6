/* What the commands write: CSV files, JSON objects, progress on the terminal. Shared by the
 * commands and by vds report, so that the report's numbers are the commands' numbers. */
#ifndef VDS_OUTPUTS_H
#define VDS_OUTPUTS_H

#include <cjson/cJSON.h>
#include <stddef.h>

#include "vds/simulate.h"
#include "vds/sweep.h"

/* "I", "II", "III". */
const char *out_case_name(vds_sweep_case c);

/* The sweep's grid as CSV (docs/json-output.md). Returns an exit code. */
int out_sweep_csv(const char *path, const vds_vehicle_spec *spec, const vds_sweep *sw, int points);

/* The JSON object of vds sweep --json. */
cJSON *out_sweep_json(const vds_vehicle_spec *spec, const vds_sweep *sw, int np,
                      const vds_sweep_optimum *opt, const vds_zero_force *zf, int nz);

/* Rows j0, j0 + stride, ... < j1 of a simulation's series as CSV. Returns an exit code. */
int out_series_csv(const char *path, const vds_vehicle_spec *veh, const vds_sim_result *r,
                   size_t j0, size_t j1, size_t stride);

/* One row per Monte Carlo run. Returns an exit code. */
int out_runs_csv(const char *path, const vds_sim_result *runs, size_t nr);

/* The JSON object of vds simulate --json (mc may be NULL). */
cJSON *out_sim_json(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                    const vds_sim_result *r, const vds_mc_summary *mc);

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
