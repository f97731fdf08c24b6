/* What the commands write: CSV files, JSON objects, warnings, progress on the terminal. Shared
 * by the commands and by vds report, so that the report's numbers are the commands' numbers.
 *
 * Every JSON object carries "schema_version" (OUT_SCHEMA_VERSION) and every key with a unit
 * names it (docs/json-output.md lists the keys and the mapping from version 1). CSV follows
 * RFC 4180: a field holding a comma, a double quote, CR or LF is quoted (wheel names are part of
 * the series' column names); a number that is not finite is an empty cell; no "-0". */
#ifndef VDS_OUTPUTS_H
#define VDS_OUTPUTS_H

#include <cjson/cJSON.h>
#include <stddef.h>

#include "cli_out.h"
#include "vds/simulate.h"
#include "vds/study.h"
#include "vds/sweep.h"
#include "vds/warnings.h"

/* The version of every JSON output's keys (1: before units were in every key). */
#define OUT_SCHEMA_VERSION 2

/* A new JSON object with its "schema_version". */
cJSON *out_json_object(void);

/* "I", "II", "III". */
const char *out_case_name(vds_sweep_case c);

/* A label for axle a (1-based) of a vehicle with n_axles axles: "front axle" and "rear axle"
 * for two axles, "axle 3" beyond. Returns buf. */
const char *out_axle_label(int a, int n_axles, char *buf, size_t cap);

/* 1 if axle a (1-based) of the vehicle has a left and a right wheel (a left/right difference
 * exists); 0 for axle-equivalent (center) wheels. */
int out_axle_has_pair(const vds_vehicle_spec *veh, int a);

/* 1 if the vehicle gives what Eq. (31) needs: tread, wheelbase and cornering stiffness. */
int out_has_eq31_geometry(const vds_vehicle_spec *veh);

/* An option's text for a message: as given, or its first 60 characters and its length. */
typedef struct {
    char s[128];
} out_quoted;
out_quoted out_quote(const char *text);

/* "axle 1", "axles 1, 2" or "no axle" for a set of axles (bit a - 1). Returns buf. */
const char *out_axles_text(unsigned axles, char *buf, size_t cap);

/* A CSV number cell: ",%.10g"-style with `digits` significant digits, or an empty cell. */
void out_csv_number(cli_out *o, double v, int digits);

/* The sweep's grid as CSV (docs/json-output.md): p,u1,u2,status, per axle k
 * u_axle<k>,m_H_axle<k>,s_axle<k>,F_axle<k>_N, per group g (1: u1, 2: u2)
 * m_H_group<g>,s_group<g>,F_group<g>_N (mean m_H and s, summed F of the group's wheels), then
 * s_da,eta_vmp,s_dv. Returns an exit code. */
int out_sweep_csv(const char *cmd, const char *path, const vds_study_sweep *sw);

/* The 1-based column of the sweep CSV: per axle quantity q in 0..3 (u, m_H, s, F) of axle a,
 * or the tail (q 4 s_da, 5 eta_vmp, 6 s_dv; a ignored). */
int out_sweep_column(const vds_study_sweep *sw, int q, int a);

/* The 1-based column of quantity q in 1..3 (m_H, s, F) of group g (1 or 2); 0 if none. */
int out_sweep_group_column(const vds_study_sweep *sw, int q, int g);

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

/* The whole course as envelopes: n_bins bins of consecutive steps, each row the bin's first and
 * last position and, per quantity, the min, max and mean over every step of the bin (per
 * driveline: over its mobile steps; empty cells where it moves at none). Quantities: per wheel
 * mu and r_m; per driveline its mobile fraction, eta, V_x_m_s, s_da and per wheel F_N and s.
 * Returns an exit code. */
int out_envelope_csv(const char *cmd, const char *path, const vds_vehicle_spec *veh,
                     const vds_sim_result *r, size_t n_bins);

/* Statistics of an envelope column. */
typedef enum { OUT_MIN = 0, OUT_MAX = 1, OUT_MEAN = 2 } out_stat;

/* The 1-based column of the envelope CSV: q one of OUT_COL_X (the bin's start; stat OUT_MAX:
 * its end, OUT_MEAN: its middle), OUT_COL_MU, OUT_COL_R (wheel i), OUT_COL_STATUS (the
 * driveline's mobile fraction, stat ignored), OUT_COL_ETA, OUT_COL_V_X, OUT_COL_S_DA, OUT_COL_F,
 * OUT_COL_S (driveline d, wheel i); 0 if there is none. */
int out_envelope_column(const vds_sim_result *r, out_col q, int d, size_t i, out_stat stat);

/* One row per Monte Carlo run. Returns an exit code. */
int out_runs_csv(const char *cmd, const char *path, const vds_sim_result *runs, size_t nr);

/* The JSON object of vds simulate --json (mc may be NULL, w may be NULL). */
cJSON *out_sim_json(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                    const vds_sim_result *r, const vds_mc_summary *mc, const vds_warnings *w);

/* What a gain over base driveline d held equal in r, into buf. Returns buf. */
const char *out_held_equal(const vds_sim_result *r, const vds_vehicle_spec *veh, int base,
                           char *buf, size_t cap);

/* The gain of r over base driveline d (over_open, over_locked, over_equal_slip); NULL for
 * another d. */
const vds_sim_gain *out_gain(const vds_sim_result *r, int base);

/* 1 if driveline d was simulated in r and could not move at any step (immobilized or
 * infeasible everywhere). */
int out_driveline_stuck(const vds_sim_result *r, int d);

/* "warnings": [{code, message}] into o. */
void out_warnings_json(cJSON *o, const vds_warnings *w);

/* Each warning on stderr as "vds CMD: warning: MESSAGE" (control characters as '?'), except
 * cannot_move, which the commands' exit-3 message states. */
void out_warnings_print(const char *cmd, const vds_warnings *w);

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
