/**
 * @file roots.h
 * @brief One-dimensional root finding for the whole library, as steppers the caller drives.
 *
 * In the manner of GSL's gsl_root_fsolver: a solver is a small caller-owned state; the caller
 * owns the loop and the function evaluations:
 *
 *     vds_root r;
 *     vds_root_set(&r, VDS_ROOT_NEWTON, a, f(a), b, f(b), &opts);   // a bracket
 *     double x = x0;                                                // first point (any in (a, b))
 *     for (;;) {
 *         double df, fx = f(x, &df);
 *         vds_root_take(&r, x, fx, df);        // record the evaluation, shrink the bracket
 *         if (vds_root_test(&r) != VDS_ROOT_CONTINUE) break;
 *         x = vds_root_next(&r);               // where to evaluate next
 *     }
 *     // vds_root_test(&r) == VDS_ROOT_CAP: the iteration cap was reached (report it)
 *
 * Methods (every one keeps a bracket [a, b] whose ends have opposite signs, so it cannot leave
 * it; a zero value is a root):
 *   VDS_ROOT_NEWTON     safeguarded Newton: the Newton step from the last point, replaced by
 *                       the bisection of the bracket when it leaves the bracket or does not at
 *                       least halve the step before last (a function with an inflection, such
 *                       as the force sum at s = 0, cannot make it cycle);
 *   VDS_ROOT_ILLINOIS   regula falsi with the Illinois weight halving, and a bisection every
 *                       fourth step (for functions without a derivative, or with infinite values
 *                       at one side: a non-finite end value gives a bisection);
 *   VDS_ROOT_NEWTON_ILLINOIS  Newton where VDS_ROOT_NEWTON would take its step; where it would
 *                       bisect, the Illinois point instead, and a bisection on every fourth such
 *                       fallback (for a function whose slope grows steeply toward one end, such
 *                       as a square-root edge, where Newton steps overshoot the bracket and
 *                       bisection alone converges only linearly);
 *   VDS_ROOT_NEWTON_MONOTONE  Newton where VDS_ROOT_NEWTON would take its step, and also where
 *                       its step does not halve the step before last, up to max_slow_steps
 *                       such steps in a row (the next such is a bisection); a step leaving
 *                       the bracket is a bisection. For a function convex or concave on the
 *                       bracket, where
 *                       Newton's iterates approach the root from one side (after at most one
 *                       step past it) with steps that can shrink slowly, or grow, while the
 *                       slope changes: there the halving rule bisects toward a far end
 *                       (measured: a multiplier search on a segment 59 wide at n = 16 took 12
 *                       evaluations where these steps take 7);
 *   VDS_ROOT_BISECTION  the middle of the bracket.
 * Which end a point replaces is decided by the sign of its value: a value < 0 replaces the end
 * whose value is < 0. Callers that classify points otherwise (for example "feasible" against
 * "not") pass any negative number for one class and any non-negative one for the other.
 *
 * Stopping (vds_root_test): converged when the last value is exactly 0, |f| <= tol_f, the last
 * Newton step is at most tol_x, the bracket is at most tol_x wide or holds no double between
 * its ends, where tol_x =
 * tol_x_abs + tol_x_rel |x|; VDS_ROOT_CAP after max_iter evaluations. Every tolerance and cap is a
 * field with a documented default (vds_root_opts_default); nothing is hidden in the loops.
 *
 * Worst case: a bisection at least every second Newton step and every fourth Illinois step, so
 * a bracket of width W reaches width tol_x in at most 2 log2(W / tol_x) (Newton) or
 * 4 log2(W / tol_x) (Illinois) evaluations (docs/optimizer.md, "Bounds on the work"); with
 * NEWTON_ILLINOIS every fourth fallback is a bisection and each Newton step is at most half the
 * step before last (tests/test_core.c holds it to 6 log2(W / tol_x) + 2 evaluations on its
 * problems). NEWTON_MONOTONE gives the halving rule up for up to max_slow_steps Newton steps in a
 * row, so it has no such bound of its own (tests/test_core.c measures it within
 * 9 log2(W / tol_x) + 2 on its problems). The cap max_iter is the guarantee for every method.
 *
 * Real-time core: libm only, no allocation, no global state.
 */
#ifndef VDS_ROOTS_H
#define VDS_ROOTS_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    VDS_ROOT_NEWTON = 0,
    VDS_ROOT_ILLINOIS = 1,
    VDS_ROOT_BISECTION = 2,
    VDS_ROOT_NEWTON_ILLINOIS = 3,
    VDS_ROOT_NEWTON_MONOTONE = 4
} vds_root_method;

/** Stopping rules of a solve. */
typedef struct {
    double tol_x_abs; /**< absolute tolerance on x; default 0 */
    double tol_x_rel; /**< relative tolerance on x; default 1e-15 */
    double tol_f;     /**< |f(x)| at or below this is converged; default 0 (only f = 0) */
    int max_iter;     /**< evaluations before VDS_ROOT_CAP; default 200 */
    int max_slow_steps; /**< NEWTON_MONOTONE: Newton steps in a row that need not halve the step
                             before last; default 8 */
} vds_root_opts;

/** The defaults above. */
vds_root_opts vds_root_opts_default(void);

/** Outcome of vds_root_test. */
typedef enum {
    VDS_ROOT_CONTINUE = 0,
    VDS_ROOT_CONVERGED = 1,
    VDS_ROOT_CAP = -1 /**< max_iter evaluations without convergence */
} vds_root_outcome;

/** A solver's state (caller-owned; set with vds_root_set). */
typedef struct {
    vds_root_method method;
    vds_root_opts opts;
    double a, b, fa, fb;   /**< the bracket and its values (signs opposite, or one zero) */
    double x, fx, dfx;     /**< the last point taken, its value and derivative */
    double step, step_old; /**< the last two step lengths (Newton safeguard) */
    int side;              /**< Illinois: which end was replaced last (-1 a, +1 b, 0 none) */
    int fallbacks;         /**< NEWTON_ILLINOIS: points taken that were not Newton steps */
    int slow;              /**< steps in a row that did not halve the step before them */
    int iter;              /**< evaluations taken */
    int have_x;            /**< 1 once a point was taken */
} vds_root;

/** Starts a solve on the bracket [a, b] with values fa, fb (opposite signs). */
void vds_root_set(vds_root *r, vds_root_method method, double a, double fa, double b, double fb,
                  const vds_root_opts *opts);

/** Records the evaluation f(x) = f (and f'(x) = df for Newton; ignored otherwise). */
void vds_root_take(vds_root *r, double x, double f, double df);

/** Convergence test of the last point taken (see above). */
vds_root_outcome vds_root_test(const vds_root *r);

/** The next point to evaluate, strictly inside the bracket when it has room. */
double vds_root_next(const vds_root *r);

/** The best estimate of the root: the last point taken (the bracket's middle before any). */
double vds_root_x(const vds_root *r);

#ifdef __cplusplus
}
#endif
#endif
