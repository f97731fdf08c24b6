/**
 * @file study.h
 * @brief The paper's whole study as data, fair comparisons first: what `vds report` computes
 *        and its writers (Markdown, HTML, JSON, CSV, gnuplot) only format.
 *
 * Parts:
 *   - the three sweeps of Table 1 on their grid (Figs. 2-6), the Case III optimum (Table 2) and
 *     the zero-force ratios of Cases I and II with the readings of the eta increase between
 *     them (the paper's "19 %" and "42 %");
 *   - the course with every driveline and the per-step series (Figs. 8-13, Tables 3-4, Eq. 31
 *     both ways), under the study's normalization (default power: equal power);
 *   - the fair comparison: every driveline under each normalization (power, mean-speed,
 *     ratio-sum; for the paper's vehicle also the ratio sum that gives the paper's mean eta),
 *     the VDS's gain over open differentials, locked ratios and equal slip;
 *   - the paper's +16.61 % explained: the cap at equal mean wheel speed and the split of the
 *     paper's factor into redistribution times extra budget (fair.h);
 *   - a Monte Carlo of the gains over seeds;
 *   - the plausibility warnings of the vehicle and the courses (warnings.h);
 *   - the time-domain vehicle (study_drive.h): every driveline of `vds drive` in each mode on
 *     the nsl straight, a circle and the study's own terrain, with series for the figures;
 *   - for the paper's vehicle (or when asked): the comparison rows, each value the paper prints
 *     (paper_reference.h) beside ours.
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

#include "vds/fair.h"
#include "vds/paper_reference.h"
#include "vds/simulate.h"
#include "vds/study_drive.h"
#include "vds/sweep.h"
#include "vds/warnings.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The model at one point of a sweep's grid (a row of the sweep CSV). */
typedef struct {
    double p, u1, u2;           /**< swept parameter and the groups' ratios */
    vds_status status;          /**< of vds_evaluate there */
    vds_axle_values group[2];   /**< groups 1 and 2; s and F_x NAN unless status is VDS_OK */
    vds_axle_values axle[VDS_MAX_AXLES]; /**< axles 1 .. n_axles, the same way */
    double u_axle[VDS_MAX_AXLES];        /**< each axle's ratio (u_1, u_2 or u_fd) */
    double s_da, eta_vmp, s_dv; /**< NAN unless status is VDS_OK */
} vds_sweep_row;

#define VDS_STUDY_MAX_ZEROS 64

/** One sweep of Table 1: its grid, the maximum of eta along it, the zero-force ratios. */
typedef struct {
    vds_sweep sweep;
    int points;
    int n_axles;         /**< the vehicle's (geometry.n_axles) */
    unsigned held;       /**< the axles in neither group, kept at u_fd (bit a - 1) */
    vds_sweep_row *rows; /**< points rows (allocated) */
    vds_sweep_optimum optimum;
    int n_zero;
    vds_zero_force zero[VDS_STUDY_MAX_ZEROS];
} vds_study_sweep;

/**
 * The paper's sweep of case `which` on `points` grid points (3 .. 1e6), its maximum and
 * zero-force ratios refined to tol_p (Brent). Returns VDS_OK, VDS_ERR_INVALID for NULL
 * pointers, points out of range or groups the vehicle does not have
 * (vds_sweep_check_groups), VDS_ERR_NOMEM. Free with vds_study_sweep_free.
 */
vds_status vds_study_sweep_run(const vds_vehicle_spec *spec, vds_sweep_case which, int points,
                               double tol_p, vds_study_sweep *out);
/** The same for a sweep of one's own (its range, sum and axle groups). */
vds_status vds_study_sweep_run_with(const vds_vehicle_spec *spec, const vds_sweep *sw,
                                    int points, double tol_p, vds_study_sweep *out);
void vds_study_sweep_free(vds_study_sweep *s);

/** The swept parameter of zero force number `nth` (0-based) of a group (1 or 2); NAN if none. */
double vds_study_zero_at(const vds_study_sweep *s, int group, int nth);

/** What the study asks. */
typedef struct {
    vds_sim_config course; /**< distance, step and seed; the rest is set by the study */
    vds_normalization norm; /**< of the course (figures, Tables 3-4) and the Monte Carlo;
                                 default power; ratio-sum is the paper's Case III reading */
    size_t runs;           /**< Monte Carlo runs (seeds seed .. seed + runs - 1); 1: none */
    int threads;           /**< for the Monte Carlo; 0 = the OpenMP default */
    int points;            /**< grid points of the sweeps */
    double tol_p;          /**< tolerance of the optimum and the zero-force ratios in p */
    int compare_paper;     /**< -1: compare with the paper when the vehicle is the paper's
                                (vds_is_paper_vehicle); 0: never; 1: always */
    unsigned group[2];     /**< the sweeps' axle groups (vds_sweep.group); default 1 and 2 */
    vds_study_drive_config drive; /**< the time-domain part; vds_study_run takes its seed and
                                       threads from course.seed and threads */
} vds_study_config;

/** Defaults: the simulation's course, power, 20 runs, all threads, 381 points, tol 1e-10,
 *  compare_paper -1, groups axle 1 and axle 2, the time-domain part's defaults (run). */
vds_study_config vds_study_config_default(void);

/** Every driveline on the course under one normalization (the fair comparison). */
typedef struct {
    const char *name;       /**< "power", "mean-speed", "ratio-sum", "ratio-sum at the paper's scale" */
    const char *key;        /**< the same as a JSON key ("ratio-sum-paper-scale" for the last) */
    vds_normalization norm;
    double target;          /**< U or K; NAN for power (the reference driveline's power per
                                 instant) */
    vds_sim_result result;  /**< every driveline, statistics only; gains over_open, over_locked,
                                 over_equal_slip */
} vds_study_norm;

#define VDS_STUDY_N_NORMS 4

/** The paper's +16.61 % explained (fair.h), and the readings of its Case I/II increases. */
typedef struct {
    double K;                     /**< n / u_fd: the base drivelines' mean wheel speed budget */
    double eta_cap_mean;          /**< the cap at equal mean speed, averaged over the course */
    double eta_open_mean;         /**< our open differentials on the course */
    double cap_gain_over_open_percent;  /**< 100 (eta_cap / eta_open - 1) [%] */
    double cap_gain_over_paper_percent; /**< 100 (eta_cap / the paper's 0.8972 - 1) [%] */
    double paper_factor;          /**< the paper's 1.0462 / 0.8972 */
    vds_fair_split mean_speed;    /**< the paper's factor: our gain at equal mean speed x the rest */
    vds_fair_split power;         /**< the same at equal power */
    double eta_base;              /**< every u_i = u_fd, nominal soil */
    vds_increase_readings case_I; /**< eta from the front axle's zero force to the rear's */
    vds_increase_readings case_II;/**< eta from the rear axle's zero force to the front's */
    double eta_I_from, eta_I_to, eta_II_from, eta_II_to; /**< the etas at those boundaries */
} vds_study_explain;

/** The values the paper prints, as computed here (the "ours" of the comparison rows). */
typedef struct {
    double eta_max, s_dv_min, u1_mo, u2_mo, s1_mo, s2_mo;             /**< Table 2 */
    double zero_I_front, zero_I_rear, zero_II_rear, zero_II_front;    /**< zero-force ratios */
    double increase_I_percent, increase_II_percent;                   /**< eta between them */
    double eta_vds, eta_open, gain_percent;                           /**< Table 3 */
    double V_vds_m_s, V_open_m_s, gain_V_percent;                     /**< Table 4 */
    double dF_LR_max_N, alpha_max_deg;                                /**< Eq. (31), the VDS */
    double yaw_moment_max_N_m, alpha_yaw_deg;  /**< the VDS's yaw moment of all axles and the
                                                    angle it needs (docs/model.md) */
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
    int paper;                  /**< 1: the paper's columns, rows and notes belong (the paper's
                                     vehicle, or compare_paper 1) */
    vds_study_sweep sweeps[3];  /**< Cases I, II, III */
    vds_sim_result course;      /**< every driveline, config.norm, per-step series kept */
    vds_study_norm norms[VDS_STUDY_N_NORMS]; /**< power, mean-speed, ratio-sum[, paper scale] */
    size_t n_norms;
    vds_sim_result *mc_runs;    /**< config.runs results when config.runs > 1, else NULL */
    vds_mc_summary mc;          /**< when config.runs > 1 */
    vds_study_values values;
    vds_study_explain explain;
    vds_warnings warnings;      /**< of the vehicle and of the course under each normalization */
    vds_study_drive drive;      /**< the time-domain part (drive.available: whether it ran) */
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

/** The study's norms[] entry of a normalization (not the paper-scale one); NULL if none. */
const vds_study_norm *vds_study_norm_of(const vds_study *s, vds_normalization norm);

/**
 * Runs the whole study for a vehicle with wheels on the axles of config.group
 * (vds_sweep_check_groups) on a terrain. progress may be NULL. Returns VDS_OK;
 * VDS_ERR_INVALID for NULL pointers or a vehicle without wheels on the groups' axles;
 * VDS_ERR_CONFIG for a normalization other than power, mean-speed or ratio-sum or a time-domain
 * configuration out of range; VDS_ERR_NOMEM; or the failing simulation's status (vds_simulate).
 * With cfg->drive.own_terrain the time-domain part also drives on ter. On success free with
 * vds_study_free; on failure nothing is left to free.
 */
vds_status vds_study_run(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                         const vds_study_config *cfg, const vds_study_progress *progress,
                         vds_study *out);
void vds_study_free(vds_study *s);

#ifdef __cplusplus
}
#endif
#endif
