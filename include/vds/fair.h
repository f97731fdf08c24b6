/**
 * @file fair.h
 * @brief What a fair comparison holds equal, and the arithmetic that explains the paper's
 *        +16.61 %: the cap at equal mean wheel speed, the split of the paper's factor into
 *        redistribution times extra budget, and the readings of the Case I/II increases.
 *
 * The cap (docs/simulation.md, "The paper's +16.61 % explained"). Without skid every wheel
 * has s_i >= 0, that is V_x <= V_t,i = omega_0 r_i / u_i for every wheel. Holding the mean
 * wheel speed, sum 1/u_i = K, the sum of V_t,i / r_i is omega_0 K; the largest V_x below every
 * V_t,i is reached with every V_t,i equal, V_t = K omega_0 / sum(1/r_i). So at one instant
 *   eta <= eta_cap = K omega_0 / (sum_i 1/r_i) / V_a*
 * whatever the terrain, the forces or the optimizer; with K = n / u_fd (the base driveline's
 * mean wheel speed) eta_cap is the harmonic mean of the rolling radii over the base radius,
 * close to 1.
 *
 * Not part of the real-time core.
 */
#ifndef VDS_FAIR_H
#define VDS_FAIR_H

#include "vds/optimize.h"
#include "vds/simulate.h"
#include "vds/terrain.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A reader's name of driveline d: "open differentials", "locked ratios", "equal slip",
 *  "VDS", "VDS at the locked driveline's power". */
const char *vds_driveline_label(int d);

/**
 * What a gain of the VDS over base driveline `base` (VDS_DRIVELINE_OPEN, _LOCKED or
 * _EQUAL_SLIP) holds equal under normalization norm with budget target (U or K; NAN = the
 * default), as one sentence into buf[cap], e.g. "omega_0 and the wheel power (the open
 * differentials' at each instant)". Returns buf.
 */
const char *vds_fair_held_equal(vds_normalization norm, double target, int base, size_t n,
                                double u_fd, char *buf, size_t cap);

/** The cap at equal mean wheel speed at one instant: K omega_0 / (sum 1/r_i) / V_a* [-]. */
double vds_fair_eta_cap(const vds_vehicle *instant, double K, double V_a_star_m_s);

/**
 * The mean over every step of a sampled course of the cap (the rolling radii r0 times the
 * terrain's factor at each step). Returns NAN for an empty course or bad arguments.
 */
double vds_fair_eta_cap_mean(const vds_vehicle_spec *spec, const vds_terrain *t, double K);

/** A factor split into a measured gain and what remains: factor = (1 + gain/100) remaining. */
typedef struct {
    double factor;         /**< the whole factor, e.g. the paper's 1.0462 / 0.8972 */
    double redistribution; /**< 1 + gain / 100: what the VDS gains at the given budget */
    double remaining;      /**< factor / redistribution: what only a larger budget can give */
} vds_fair_split;

vds_fair_split vds_fair_split_factor(double factor, double gain_percent);

/** The ways to read "an increase of eta between two boundaries" (the paper's Case I "19 %" and
 *  Case II "42 %"), eta going from eta_from to eta_to, the base (every u_i = u_fd) eta_base. */
typedef struct {
    double relative_to_start; /**< 100 (eta_to / eta_from - 1) [%] */
    double relative_to_base;  /**< 100 (eta_to - eta_from) / eta_base [%] */
    double relative_to_end;   /**< 100 (eta_to - eta_from) / eta_to [%] */
    double points;            /**< 100 (eta_to - eta_from): percentage points [-] */
} vds_increase_readings;

vds_increase_readings vds_increase_readings_of(double eta_from, double eta_to, double eta_base);

#ifdef __cplusplus
}
#endif
#endif
