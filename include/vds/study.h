/**
 * @file study.h
 * @brief The paper's whole study as data: what `vds report` computes and its writers
 *        (Markdown, HTML, JSON, CSV, gnuplot) only format.
 *
 * Parts:
 *   - the three sweeps of Table 1 on their grid (Figs. 2-6), the Case III optimum (Table 2) and
 *     the zero-force ratios of Cases I and II with the eta increase between them;
 *   - the course with every driveline and the per-step series (Figs. 8-13, Tables 3-4, Eq. 31),
 *     the VDS normalized by the ratio sum as in the paper's Case III reading;
 *   - the VDS under each normalization on the same course, and at the ratio sum that gives the
 *     paper's mean eta;
 *   - a Monte Carlo of the gain over seeds;
 *   - the comparison rows: each value the paper prints (paper_reference.h) beside ours.
 *
 * To add a comparison row: an entry in paper_reference.h, a field in vds_study_values, one line
 * in the row list of study.c. A driveline added to the simulation (simulate.h) appears in the
 * course and Monte Carlo parts without change here.
 *
 * Not part of the real-time core (GSL through the sweeps, OpenMP through the Monte Carlo).
 */
#ifndef VDS_STUDY_H
#define VDS_STUDY_H

#include <stddef.h>

#include "vds/paper_reference.h"
#include "vds/simulate.h"
#include "vds/sweep.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The model at one point of a sweep's grid (a row of the sweep CSV). */
typedef struct {
    double p, u1, u2;           /**< swept parameter and axle ratios */
    vds_status status;          /**< of vds_evaluate there */
    vds_axle_values axle[2];    /**< axles 1 and 2; s and F_x NAN unless status is VDS_OK */
    double s_da, eta_vmp, s_dv; /**< NAN unless status is VDS_OK */
} vds_sweep_row;

#define VDS_STUDY_MAX_ZEROS 64

/** One sweep of Table 1: its grid, the maximum of eta along it, the zero-force ratios. */
typedef struct {
    vds_sweep sweep;
    int points;
    vds_sweep_row *rows; /**< points rows (allocated) */
    vds_sweep_optimum optimum;
    int n_zero;
    vds_zero_force zero[VDS_STUDY_MAX_ZEROS];
} vds_study_sweep;

/**
 * The paper's sweep of case `which` on `points` grid points (3 .. 1e6), its maximum and
 * zero-force ratios refined to tol_p (Brent). Returns VDS_OK, VDS_ERR_INVALID for NULL
 * pointers or points out of range, VDS_ERR_NOMEM. Free with vds_study_sweep_free.
 */
vds_status vds_study_sweep_run(const vds_vehicle_spec *spec, vds_sweep_case which, int points,
                               double tol_p, vds_study_sweep *out);
void vds_study_sweep_free(vds_study_sweep *s);

/** The swept parameter of zero force number `nth` (0-based) of an axle; NAN if none. */
double vds_study_zero_at(const vds_study_sweep *s, int axle, int nth);

/** What the study asks. */
typedef struct {
    vds_sim_config course; /**< distance, step and seed; the rest is set by the study */
    size_t runs;           /**< Monte Carlo runs (seeds seed .. seed + runs - 1); 1: none */
    int threads;           /**< for the Monte Carlo; 0 = the OpenMP default */
    int points;            /**< grid points of the sweeps */
    double tol_p;          /**< tolerance of the optimum and the zero-force ratios in p */
} vds_study_config;

/** Defaults: the simulation's course, 20 runs, all threads, 381 points, tol 1e-10. */
vds_study_config vds_study_config_default(void);

/** The VDS on the course under one normalization. */
typedef struct {
    const char *name;       /**< "ratio-sum", "mean-speed", "power", "ratio-sum at the paper's scale" */
    const char *key;        /**< the same as a JSON key ("ratio-sum-paper-scale" for the last) */
    vds_normalization norm;
    double target;          /**< U or K; NAN for power (the open driveline's power per instant) */
    vds_sim_result result;  /**< open and vds drivelines, statistics only */
} vds_study_norm;

#define VDS_STUDY_N_NORMS 4

/** The values the paper prints, as computed here (the "ours" of the comparison rows). */
typedef struct {
    double eta_max, s_dv_min, u1_mo, u2_mo, s1_mo, s2_mo;             /**< Table 2 */
    double zero_I_front, zero_I_rear, zero_II_rear, zero_II_front;    /**< zero-force ratios */
    double increase_I_percent, increase_II_percent;                   /**< eta between them */
    double eta_vds, eta_open, gain_percent;                           /**< Table 3 */
    double V_vds_m_s, V_open_m_s, gain_V_percent;                     /**< Table 4 */
    double dF_LR_max_N, alpha_max_deg;                                /**< Eq. (31), the VDS */
    double V_a_star_m_s;                                              /**< of the vehicle */
} vds_study_values;

/** One line of a comparison table: the paper's value and ours. */
typedef struct {
    const vds_paper_value *paper;
    double ours;
    const char *note; /**< why they differ, or NULL */
} vds_study_row;

/** Which part of the paper a comparison table belongs to. */
typedef enum { VDS_STUDY_PART_DRIVELINE = 0, VDS_STUDY_PART_COURSE = 1 } vds_study_part;

/** A comparison table: rows[first .. first + count). */
typedef struct {
    const char *title;
    vds_study_part part;
    size_t first, count;
} vds_study_table;

#define VDS_STUDY_MAX_ROWS 32
#define VDS_STUDY_MAX_TABLES 8

typedef struct {
    vds_study_config config;
    vds_study_sweep sweeps[3];  /**< Cases I, II, III */
    vds_sim_result course;      /**< every driveline, ratio-sum, per-step series kept */
    vds_study_norm norms[VDS_STUDY_N_NORMS];
    size_t n_norms;
    vds_sim_result *mc_runs;    /**< config.runs results when config.runs > 1, else NULL */
    vds_mc_summary mc;          /**< when config.runs > 1 */
    vds_study_values values;
    vds_study_row rows[VDS_STUDY_MAX_ROWS];
    size_t n_rows;
    vds_study_table tables[VDS_STUDY_MAX_TABLES];
    size_t n_tables;
} vds_study;

/** Progress of a study: a stage as it starts, and the Monte Carlo's runs (either may be NULL). */
typedef struct {
    void (*stage)(const char *what, void *ctx);
    void *stage_ctx;
    vds_progress_fn runs;
    void *runs_ctx;
} vds_study_progress;

/**
 * Runs the whole study for a vehicle with wheels on axles 1 and 2 (vds_sweep_check_axles) on a
 * terrain. progress may be NULL. Returns VDS_OK; VDS_ERR_INVALID for NULL pointers or a vehicle
 * without axles 1 and 2; VDS_ERR_NOMEM; or the failing simulation's status (vds_simulate). On
 * success free with vds_study_free; on failure nothing is left to free.
 */
vds_status vds_study_run(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                         const vds_study_config *cfg, const vds_study_progress *progress,
                         vds_study *out);
void vds_study_free(vds_study *s);

#ifdef __cplusplus
}
#endif
#endif
