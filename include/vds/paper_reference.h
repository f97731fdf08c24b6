/**
 * @file paper_reference.h
 * @brief The numbers the paper prints, in one place: the report sets ours beside them, vds
 *        simulate quotes them and the tests compare with them.
 *
 * Source: "A Virtual Driveline Concept to Maximize Mobility Performance of Autonomous Electric
 * Vehicles": Table 2 (the Case III optimum of the mechanical driveline), the zero-force ratios
 * and eta increases of Cases I and II, Tables 3-4 (the 1000 m course), Eq. (31) and the
 * theoretical velocity V_a* that Tables 3 and 4 imply (4.0109 / 0.8972 = 4.6771 / 1.0462).
 * Each value is as printed, with the number of decimals printed.
 *
 * Not part of the real-time core.
 */
#ifndef VDS_PAPER_REFERENCE_H
#define VDS_PAPER_REFERENCE_H

#include "vds/vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    VDS_PAPER_T2_ETA_MAX,       /**< Table 2: eta_vmp^max */
    VDS_PAPER_T2_S_DV_MIN,      /**< Table 2: s_dv^min */
    VDS_PAPER_T2_U1,            /**< Table 2: u_1^mo */
    VDS_PAPER_T2_U2,            /**< Table 2: u_2^mo */
    VDS_PAPER_T2_S1,            /**< Table 2: s_d1^mo */
    VDS_PAPER_T2_S2,            /**< Table 2: s_d2^mo */
    VDS_PAPER_ZERO_I_FRONT,     /**< Case I: u_1 where the front force is zero */
    VDS_PAPER_ZERO_I_REAR,      /**< Case I: u_1 where the rear force is zero */
    VDS_PAPER_ZERO_II_REAR,     /**< Case II: u_2 where the rear force is zero */
    VDS_PAPER_ZERO_II_FRONT,    /**< Case II: u_2 where the front force is zero */
    VDS_PAPER_INCREASE_I,       /**< Case I: eta increase between the boundaries [%] */
    VDS_PAPER_INCREASE_II,      /**< Case II: eta increase between the boundaries [%] */
    VDS_PAPER_T3_ETA_VDS,       /**< Table 3: mean eta_vmp, optimized */
    VDS_PAPER_T3_ETA_OPEN,      /**< Table 3: mean eta_vmp, conventional */
    VDS_PAPER_T3_GAIN,          /**< Table 3: percentage increase [%] */
    VDS_PAPER_T4_V_VDS,         /**< Table 4: mean V_x, optimized [m/s] */
    VDS_PAPER_T4_V_OPEN,        /**< Table 4: mean V_x, conventional [m/s] */
    VDS_PAPER_T4_GAIN,          /**< Table 4: percentage increase [%] */
    VDS_PAPER_EQ31_DF_LR,       /**< Eq. (31): max left/right force difference [N] (3.9 kN) */
    VDS_PAPER_EQ31_ALPHA,       /**< Eq. (31): alpha_max [deg] */
    VDS_PAPER_V_A_STAR,         /**< V_a* of the course [m/s]: Table 4 over Table 3 */
    VDS_PAPER_N
} vds_paper_id;

/** One printed value. */
typedef struct {
    vds_paper_id id;
    const char *source;   /**< "Table 2", "Case I", "Eq. (31)", ... */
    const char *quantity; /**< as the report labels it, e.g. "eta_vmp^max" */
    double value;         /**< as printed, in SI units (3.9 kN is 3900 N) */
    int decimals;         /**< decimals printed (in the unit of value) */
} vds_paper_value;

/** The entry of id; NULL for an id outside the list. */
const vds_paper_value *vds_paper_entry(vds_paper_id id);

/** The printed value of id; NAN for an id outside the list. */
double vds_paper(vds_paper_id id);

/** 1 if |ours - printed| is at most half a unit of the last printed decimal (the printed value
 *  is ours rounded), else 0 (also for a value that is not finite). */
int vds_paper_reproduced(const vds_paper_value *p, double ours);

/**
 * 1 if spec is the paper's vehicle: equal to the preset paper-4x4 in every quantity the study
 * uses (wheel count, axles and sides, r0, K_x, traction law, mu_px, R_z, k, u_fd, omega_0,
 * F_sum, mass, g, tread, wheelbase, C_alpha, axle positions, and no motor limits), each to a
 * relative 1e-9. Names and the time-domain parameters are not compared: data/paper-4x4.json
 * is the paper's vehicle, paper-4x4-ev (with motor limits) and the axle-equivalent
 * data/paper-2x-axle.json are not. 0 for NULL.
 */
int vds_is_paper_vehicle(const vds_vehicle_spec *spec);

#ifdef __cplusplus
}
#endif
#endif
