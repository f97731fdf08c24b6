/**
 * @file optimize.h
 * @brief Optimal virtual gear ratios: maximize eta_vmp over u_1..u_n (Eqs. 23-30).
 *
 * For a fixed omega_0, eta_vmp = V_x / V_a* is maximized by maximizing V_x. Because all ratios
 * times c divide eta by c (scale invariance), the problem needs a normalization: a budget the
 * ratios may not exceed, one of
 *   ratio-sum   sum u_i >= U                    (default U = n u_fd; the paper's Case III is
 *                                                n = 2 with U = 2.1 u_fd)
 *   mean-speed  sum 1/u_i <= K                  (default K = n / u_fd: the motors turn on
 *                                                average no faster than an open differential's)
 *   power       sum T_i omega_i <= P            (default P: the open-differential driveline's
 *                                                wheel power in the same conditions)
 *   none        bounds only
 * At the optimum the budget is used up (equality) unless a bound that depends on V_x (ratio
 * bounds, motor speed or power) stops the vehicle first; then the result says so
 * (speed_bounded) and budget_used < 1. Constraints: u_min_i <= u_i <= u_max_i; no skid
 * F_i >= 0 (default on); per-motor limits |T_i| <= T_max_i, omega_i <= omega_max_i,
 * T_i omega_i <= P_max_i (driving power).
 *
 * Method (docs/optimizer.md). In slip space, u_i = omega_0 r_i (1 - s_i) / V_x, and each
 * normalization turns into "minimize a separable cost sum phi_i(F_i) subject to
 * sum F_i = F_sum" where phi_i is convex in F_i for F_i >= 0. Its optimum equalizes the marginal
 * costs dphi_i/dF_i = lambda over the wheels not at a bound: for ratio-sum in closed form (the
 * breakpoints of the bounds swept in order), for mean-speed and power by Newton steps with a
 * safeguarded fallback. Bounds that depend on V_x make V_x an outer unknown, found by regula
 * falsi on a monotone function. No skid: every loop is capped and the work is O(n^2) per
 * evaluation with a bounded number of evaluations (docs/optimizer.md, "Bounds on the work").
 * With skid allowed (no_skid = 0) the problem is non-convex and is solved globally by an
 * enumeration of piece structures with a branch and bound: exact to the tolerance, or
 * VDS_BUDGET_REACHED when its work budget ends first; it needs a finite u_max or a torque limit,
 * n <= 8, and is the offline path, not the control-loop one.
 *
 * Real-time core: libm only, caller-owned structs, no allocation, no global state.
 */
#ifndef VDS_OPTIMIZE_H
#define VDS_OPTIMIZE_H

#include "vds/model.h"
#include "vds/vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    VDS_NORM_RATIO_SUM = 0,
    VDS_NORM_MEAN_SPEED = 1,
    VDS_NORM_POWER = 2,
    VDS_NORM_NONE = 3
} vds_normalization;

/** "ratio-sum", "mean-speed", "power", "none". */
const char *vds_normalization_name(vds_normalization norm);
/** Parses a name; returns 0, or -1 if unknown. */
int vds_normalization_parse(const char *name, vds_normalization *norm);

/** The optimization problem. Set it with vds_opt_problem_default, then change fields. */
typedef struct {
    vds_normalization norm;
    double ratio_sum;         /**< ratio-sum: U = sum u_i [-] */
    double inv_ratio_sum;     /**< mean-speed: K = sum 1/u_i [-] */
    double power_W;           /**< power: P = sum T_i omega_i [W], >= 0 (0: no load) */
    int no_skid;              /**< 1: every F_i >= 0 */
    double u_min[VDS_MAX_WHEELS];           /**< [-], >= 0 */
    double u_max[VDS_MAX_WHEELS];           /**< [-], > u_min; HUGE_VAL = none */
    double T_max_N_m[VDS_MAX_WHEELS];       /**< |T_i| limit [N m]; HUGE_VAL = none */
    double omega_max_rad_s[VDS_MAX_WHEELS]; /**< omega_i limit [rad/s]; HUGE_VAL = none */
    double P_max_W[VDS_MAX_WHEELS];         /**< T_i omega_i limit [W]; HUGE_VAL = none */
    double s_max;      /**< largest slippage allowed, < 1 (s = 1 is a wheel with V_x = 0); default
                            1 - 1e-12 (the model's immobilization test, s = 1, to 1e-13) */
    double tol_rel;    /**< relative tolerance of the 1-D solves; default 1e-15 (with skid
                            allowed, the speed search's only: the inner responses keep 1e-15,
                            docs/optimizer.md, "Allowing skid", item 7) */
    int max_iter;      /**< iteration cap of each 1-D solve; default 200 */
} vds_opt_problem;

/**
 * Defaults for a vehicle: the normalization's reference (U = n u_fd, K = n / u_fd, P = the
 * open-differential wheel power, 0 if that driveline is immobilized), ratio bounds
 * 0.1 u_fd .. 2 u_fd (the paper's range), no skid, no motor limits. Nothing is written for a
 * NULL argument.
 */
void vds_opt_problem_default(const vds_vehicle *veh, vds_normalization norm, vds_opt_problem *p);

/**
 * The problem for a whole vehicle: vds_opt_problem_default of spec->model plus the motor limits
 * of spec->info (T_max, omega_max, P_max). The one set-up shared by the CLI, the simulation and
 * controller users. Returns VDS_OK or VDS_ERR_INVALID (NULL arguments).
 */
vds_status vds_opt_problem_for_vehicle(const vds_vehicle_spec *spec, vds_normalization norm,
                                       vds_opt_problem *p);

/** Warm-start memory kept by the caller between control steps; zero it before the first call. */
typedef struct {
    int valid;
    double log_lambda;  /**< last multiplier, ln(lambda) */
    double s[VDS_MAX_WHEELS]; /**< last slippages */
} vds_opt_warm;

/** Bits of vds_opt_result.active: the constraints active at a wheel. */
enum {
    VDS_ACTIVE_U_MIN = 1 << 0,
    VDS_ACTIVE_U_MAX = 1 << 1,
    VDS_ACTIVE_NO_SKID = 1 << 2,
    VDS_ACTIVE_T_MAX = 1 << 3,
    VDS_ACTIVE_OMEGA_MAX = 1 << 4,
    VDS_ACTIVE_P_MAX = 1 << 5
};

/** Name of one active-constraint bit ("u_min", ...). */
const char *vds_active_name(unsigned bit);

typedef struct {
    vds_status status;
    vds_normalization norm;
    vds_state state;                  /**< the model (Eqs. 3-30) at the optimal ratios */
    unsigned active[VDS_MAX_WHEELS];  /**< VDS_ACTIVE_* bits per wheel */
    double log_lambda;                /**< ln of the multiplier of sum F_i = F_sum */
    int speed_bounded;                /**< 1: a bound depending on V_x (ratio, motor speed, power) is active */
    double budget_used;               /**< normalization value / budget (1 when used up; for
                                           ratio-sum U / sum u); 0 for none */
    int iterations;                   /**< work: one-wheel law evaluations, all solves together */
} vds_opt_result;

/**
 * Optimal virtual gear ratios.
 * @param[in]     veh   vehicle (omega_0, F_sum, wheels)
 * @param[in]     p     problem
 * @param[in,out] warm  warm start, or NULL
 * @param[out]    res   result; res->state holds u, omega, torque, power, s, F_x, eta, V_x.
 *                      Not cleared first: a call that returns VDS_OK or VDS_BUDGET_REACHED
 *                      writes every field and every array entry at i < n (entries at i >= n
 *                      keep what they held); any other status leaves *res zeroed but for
 *                      status, norm, iterations (the work) and speed_bounded
 * @return VDS_OK; VDS_IMMOBILIZED if no ratios move the vehicle; VDS_INFEASIBLE if the
 *         normalization and constraints exclude every solution; VDS_BUDGET_REACHED (skid
 *         allowed) with a feasible but not certified result; VDS_ERR_INVALID for a bad problem or
 *         a NULL pointer; VDS_ERR_NO_CONVERGENCE if a solve reached its cap. Whenever the status
 *         is VDS_OK or VDS_BUDGET_REACHED every number of res->state is finite.
 */
vds_status vds_optimize(const vds_vehicle *veh, const vds_opt_problem *p, vds_opt_warm *warm,
                        vds_opt_result *res);

/**
 * Normalization value of a set of ratios and the model state at them: sum u, sum 1/u, or
 * sum T omega; 0 for none. Used to check solutions.
 */
double vds_normalization_value(vds_normalization norm, const vds_state *st);

#ifdef __cplusplus
}
#endif
#endif
