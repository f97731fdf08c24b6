/**
 * @file terrain.h
 * @brief Terrain along the course: per-wheel processes for mu_px, the rolling radius and k.
 *
 * Model. Each quantity under each wheel is a stationary Gauss-Markov (Ornstein-Uhlenbeck)
 * process in distance x with mean m, standard deviation sigma and correlation length L:
 * its autocorrelation is exp(-|dx| / L). On a grid of step dx it is sampled exactly,
 *   z_0 ~ N(0, 1),  z_{j+1} = rho z_j + sqrt(1 - rho^2) n_j,  rho = exp(-dx / L),  n_j ~ N(0, 1),
 * and the value is clip(m + sigma z, min, max). The rolling radius is the wheel's r0 times a
 * factor from such a process (mean 1). A process may also be constant. Patches put a fixed
 * value on a stretch of ground [from, to) for some wheels (a mud patch, a dry strip).
 *
 * Positions: x is the position of the first axle; a wheel on axle a is on the ground at
 * x - axle_x_m[a - 1] (the vehicle's geometry: 0 and the wheelbase for two axles, evenly spaced
 * or as the file gives them for more; all at x without a wheelbase). With rear_in_front_track,
 * every wheel of a later axle sees exactly what the first-axle wheel of its side saw when that
 * wheel was where it is now (the same ground), random part and patches alike.
 *
 * Random numbers: GSL's MT19937, one stream per wheel and quantity, seeded from the run's
 * seed by a fixed mixing function, normal deviates by gsl_ran_gaussian: the same seed gives
 * the same terrain on every machine and in any thread.
 *
 * Limits: independent wheels are independent processes (no cross-correlation between
 * wheels); clipping changes the mean and spread when the bounds are within ~3 sigma.
 *
 * Not part of the real-time core (allocates, uses GSL).
 */
#ifndef VDS_TERRAIN_H
#define VDS_TERRAIN_H

#include <stddef.h>

#include "vds/vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

#define VDS_MAX_PATCHES 64

typedef enum { VDS_PROCESS_CONSTANT = 0, VDS_PROCESS_GAUSS_MARKOV = 1 } vds_process_kind;

/** A fixed value on the ground stretch [from_m, to_m) for the wheels in wheel_mask. */
typedef struct {
    double from_m, to_m, value;
    unsigned wheel_mask; /**< bit i: wheel i; all wheels when the file names none */
} vds_patch;

/** One quantity's process along the course. */
typedef struct {
    vds_process_kind kind;
    double mean;                 /**< constant value, or mean */
    double std;                  /**< standard deviation (Gauss-Markov) */
    double correlation_length_m; /**< L [m] (Gauss-Markov), > 0 */
    double min, max;             /**< clip bounds */
    size_t n_patches;
    vds_patch patch[VDS_MAX_PATCHES];
} vds_process;

/** A terrain: processes for mu_px, the radius factor and, optionally, k. */
typedef struct {
    char name[64];
    vds_process mu_px;        /**< absolute mu_px [-] */
    vds_process radius;       /**< factor on each wheel's r0 [-], mean 1 */
    int has_k;                /**< 0: k from the vehicle */
    vds_process k;            /**< absolute k [-] */
    int rear_in_front_track;  /**< 1: wheels of later axles follow the first axle's wheels of
                                   their side */
} vds_terrain_spec;

/** A terrain sampled along a course: values[wheel * n_points + j] at x_j = j dx. */
typedef struct {
    size_t n_wheels, n_points;
    double dx_m;
    double *mu_px;     /**< [n_wheels * n_points] */
    double *r_factor;  /**< [n_wheels * n_points] */
    double *k;         /**< [n_wheels * n_points] */
} vds_terrain;

/** The built-in preset `nsl` (docs/terrain-nsl.md). 0, or -1 if unknown. */
int vds_terrain_preset(const char *name, vds_terrain_spec *spec);
const char *vds_terrain_preset_names(void);

/** A constant process (no randomness, no patches). */
vds_process vds_process_constant(double value);

/**
 * Samples the terrain for vehicle `veh` over [0, distance_m] with step dx_m and seed.
 * @return 0, or -1 on allocation failure or invalid arguments. Free with vds_terrain_free.
 */
int vds_terrain_generate(const vds_terrain_spec *spec, const vds_vehicle_spec *veh,
                         double distance_m, double dx_m, unsigned long seed, vds_terrain *out);
void vds_terrain_free(vds_terrain *t);

#ifdef __cplusplus
}
#endif
#endif
