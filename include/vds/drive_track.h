/**
 * @file drive_track.h
 * @brief The terrain under each wheel of the time-domain vehicle, along the wheel's own track.
 *
 * The random part of every process (vds_terrain_spec: mu_px, the radius factor, k) is a
 * function of each wheel's own ground coordinate g_i: the arc length its contact point has
 * travelled (plus its start position on the course). On a circle the outer tracks are longer,
 * so an outer wheel passes more of its process per lap, as the ground under it does. The
 * processes are sampled on a grid (step dx, from vds_terrain_generate with the run's seed:
 * one stream per wheel and quantity) and interpolated linearly; they do not depend on dt or on
 * the driveline, so every driveline of a run meets the same ground (a paired comparison).
 *
 * Patches are places: a patch [from, to) applies while the wheel's contact point projects on
 * the course between from and to (the course coordinate p_i), for the wheels it names.
 *
 * Following tracks (rear_in_front_track): a wheel on axle 2 or later runs in the track of the
 * axle-1 wheel of its side: it meets the leader's ground where the leader was at the same
 * course coordinate (looked up in the leader's recorded history of (p, g)), and the leader's
 * patches. (The quasi-static vds_terrain_generate applies the rule to axle 2 only.)
 *
 * Not part of the real-time core (allocates, uses GSL through vds_terrain_generate).
 */
#ifndef VDS_DRIVE_TRACK_H
#define VDS_DRIVE_TRACK_H

#include "vds/terrain.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    size_t n, cap, cursor;
    double *p, *g;
} vds_track_history;

typedef struct {
    size_t n_wheels;
    int uniform;              /**< every process constant, no patches: no grid */
    int has_patches;
    vds_terrain_spec spec;    /**< the processes (means for `uniform`) and their patches */
    vds_terrain grid;         /**< random parts on g = g0 + j dx */
    double g0_m;
    double k_vehicle[VDS_MAX_WHEELS];
    int leader[VDS_MAX_WHEELS];          /**< -1, or the wheel whose track it follows */
    vds_track_history hist[VDS_MAX_WHEELS]; /**< of the leaders */
    size_t cursor[VDS_MAX_WHEELS];       /**< followers' place in their leader's history */
    unsigned beyond_grid;     /**< samples asked beyond the grid (held at its end) */
} vds_track;

/**
 * Checks a terrain spec for vds drive: every process inside the ranges of
 * docs/terrain-file.md (mu_px 0.001 to 5, radius factor 0.5 to 2, k 0.01 to 1000; a constant's
 * value, a Gauss-Markov process's mean, std, correlation length and clip bounds, every patch),
 * has_k and rear_in_front_track 0 or 1. VDS_OK, or VDS_ERR_INVALID with the field named in err
 * (NULL spec or veh; err may be NULL).
 */
vds_status vds_track_check_spec(const vds_terrain_spec *spec, const vds_vehicle_spec *veh,
                                char *err);

/**
 * Samples the terrain for ground coordinates [g_min, g_max] with step dx [m] and seed.
 * @return VDS_OK, VDS_ERR_NOMEM (or more than 1e8 grid points), VDS_ERR_INVALID (NULL
 *         pointer, a spec failing vds_track_check_spec, a bad wheel count or range).
 */
vds_status vds_track_init(vds_track *t, const vds_terrain_spec *spec,
                          const vds_vehicle_spec *veh, double g_min_m, double g_max_m,
                          double dx_m, unsigned long seed);
/** Frees the grid and histories (NULL: nothing). */
void vds_track_free(vds_track *t);

/** 1 if sampling needs the wheels' course coordinates (patches or following tracks); 0 for
 *  NULL. */
int vds_track_needs_course(const vds_track *t);

/** Records a leader's course coordinate p and ground coordinate g (call every step);
 *  VDS_ERR_INVALID for NULL t, a wheel past n_wheels or a non-finite coordinate. */
vds_status vds_track_record(vds_track *t, size_t wheel, double p_m, double g_m);

/**
 * The soil under wheel i at its ground coordinate g and course coordinate p: mu_px, the radius
 * factor and k. NULL outputs: nothing; NULL t or i >= n_wheels: NAN.
 */
void vds_track_sample(vds_track *t, size_t i, double g_m, double p_m, double *mu_px,
                      double *r_factor, double *k);

/** A terrain with every process at its mean (no randomness, no patches): "uniform soil"
 *  (NULL spec or uniform: nothing). */
void vds_track_uniform_spec(const vds_terrain_spec *spec, const vds_vehicle_spec *veh,
                            vds_terrain_spec *uniform);

#ifdef __cplusplus
}
#endif
#endif
