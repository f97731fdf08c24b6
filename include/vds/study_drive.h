/**
 * @file study_drive.h
 * @brief The time-domain part of the study (`vds report`, docs/report.md "The time-domain
 *        vehicle"): the study's vehicle driven in time (drive.h) with every driveline, in each
 *        mode, on places (a terrain and a course), with the series its figures draw.
 *
 * The vehicle: the study's own, with its motor limits (none for paper-4x4, as in the paper's
 * study), its geometry and the dynamics it gives; a dynamics field it lacks is filled with the
 * reference value of docs/dynamics.md, as `vds drive --reference-dynamics` does, and `filled`
 * names those fields. A vehicle `vds drive` cannot take (no tread, wheelbase or cornering
 * stiffness, one axle, F_sum < 0, a sensors section the vds driveline's estimator cannot take)
 * leaves the part unavailable, with the reason: not an error of the study. Fields: `filled`
 * names the ones given reference values (bit k: vds_study_drive_dynamics_field(k)).
 *
 * Places: the nsl preset on a straight and on a circle of circle_radius_m (a left turn), and,
 * with own_terrain, the study's terrain on the same two courses. Modes: fixed-omega0 (the
 * paper's setting), speed (a driver holds speed_m_s), power (the motors' total power held at
 * power_W). Every (place, mode) runs every driveline of the registry on the terrain of `seed`
 * (vds_drive_run_one, paired), without steady states (`vds drive` gives those). The series are
 * kept for figure_drivelines in figure_mode, every series_every_s.
 *
 * The runs are OpenMP tasks; each writes only its own entry, so the result does not depend on
 * the thread count.
 *
 * Not part of the real-time core.
 */
#ifndef VDS_STUDY_DRIVE_H
#define VDS_STUDY_DRIVE_H

#include <stddef.h>

#include "vds/drive.h"

#ifdef __cplusplus
extern "C" {
#endif

#define VDS_STUDY_DRIVE_N_MODES 3
#define VDS_STUDY_DRIVE_MAX_PLACES 4

/** What the time-domain part asks. */
typedef struct {
    int enabled;                 /**< 0: not run; default 1 */
    double distance_m;           /**< of each run along its course; default 300 */
    double speed_m_s;            /**< the speed mode's target; default 3.5 */
    double power_W;              /**< the power mode's budget; default 50 000 */
    double circle_radius_m;      /**< the turning course, 2 .. 1e6; default 12 */
    double dt_s;                 /**< plant step; default 0.001 */
    double series_every_s;       /**< series sampling, >= dt_s; default 0.05 */
    unsigned long seed;          /**< terrain seed (vds_study_run: the course's); default 1 */
    int own_terrain;             /**< 1: also on the study's terrain (the user gave one) */
    vds_drive_mode figure_mode;  /**< the mode whose series are kept; default fixed-omega0 */
    unsigned figure_drivelines;  /**< registry bits of the series kept; default locked, tcs,
                                      vds-oracle and vds */
    int threads;                 /**< OpenMP threads, 0 = the default (vds_study_run: the
                                      study's) */
} vds_study_drive_config;

vds_study_drive_config vds_study_drive_config_default(void);

#define VDS_STUDY_DRIVE_N_DYNAMICS 7

/** The name of dynamics field k of the vehicle file ("h_cg_m", ..., "torque_bias_ratio";
 *  NULL past the end). */
const char *vds_study_drive_dynamics_field(size_t k);

/** The mode of entry k (0 fixed-omega0, 1 speed, 2 power) of vds_study_drive_place.mode. */
vds_drive_mode vds_study_drive_mode_at(size_t k);

/** Every driveline in one mode on one place. */
typedef struct {
    vds_drive_config config;     /**< what was run (mode, target, distance, dt, seed) */
    char holds_equal[400];       /**< vds_drive_mode_describe */
    vds_drive_metrics metrics[VDS_DRIVE_MAX_DRIVELINES];  /**< by registry index; status is
                                      the run's (VDS_IMMOBILIZED: it could not start) */
    char message[VDS_DRIVE_MAX_DRIVELINES][VDS_ERRMSG_LEN]; /**< a failed run's message, or "" */
    vds_drive_series series[VDS_DRIVE_MAX_DRIVELINES];    /**< figure_mode and
                                      figure_drivelines only; else empty */
} vds_study_drive_mode;

/** A terrain and a course. */
typedef struct {
    char key[32];                /**< "nsl-straight", "nsl-circle", "terrain-straight",
                                      "terrain-circle": file names and JSON keys */
    int own_terrain;             /**< 1: the study's terrain */
    char terrain[64];            /**< its name (from an input file when own_terrain) */
    char course[64];             /**< "straight" or "circle:R" */
    double radius_m;             /**< the circle's; 0 for the straight */
    vds_study_drive_mode mode[VDS_STUDY_DRIVE_N_MODES];  /**< vds_study_drive_mode_at order */
} vds_study_drive_place;

typedef struct {
    vds_study_drive_config config;
    int available;               /**< 1: run; 0: not (config.enabled 0, or `why`) */
    char why[VDS_ERRMSG_LEN];    /**< why it is unavailable ("" when disabled) */
    vds_vehicle_spec vehicle;    /**< as driven (vds_drive_prepare_vehicle) */
    unsigned filled;             /**< bit k: dynamics field k (vds_study_drive_dynamics_field)
                                      was given its reference value */
    int motor_limited;           /**< 1: some wheel has a torque, speed or power limit */
    double V_a_star_m_s;         /**< omega_0 r_a*^0 of the vehicle */
    size_t n_drivelines;         /**< entries of the registry */
    size_t n_places;
    vds_study_drive_place *place; /**< n_places (allocated) */
} vds_study_drive;

/**
 * Runs the time-domain part for a vehicle; own is the study's terrain (used with
 * cfg->own_terrain; may be NULL otherwise). err (VDS_ERRMSG_LEN) gets a message on failure.
 * @return VDS_OK (also when the part is disabled or unavailable: out->available says);
 *         VDS_ERR_INVALID for NULL pointers or own_terrain without a terrain; VDS_ERR_CONFIG
 *         for a configuration out of range; VDS_ERR_NOMEM. On success free with
 *         vds_study_drive_free; on failure nothing is left to free.
 */
vds_status vds_study_drive_run(const vds_vehicle_spec *veh, const vds_terrain_spec *own,
                               const vds_study_drive_config *cfg, vds_study_drive *out,
                               char *err);
void vds_study_drive_free(vds_study_drive *d);

#ifdef __cplusplus
}
#endif
#endif
