/*
 * Internals shared by the optimizer's modules: optimize.c (the convex KKT solve, the real-time
 * path) and optimize_skid.c (the exact global solve when skid is allowed). Not installed.
 * Notation as in optimize.c and docs/optimizer.md.
 */
#ifndef VDS_OPTIMIZE_INTERNAL_H
#define VDS_OPTIMIZE_INTERNAL_H

#include "vds/optimize.h"

typedef struct {
    const vds_vehicle *veh;
    const vds_opt_problem *p;
    vds_normalization cost;            /* the phi in use (ratio-sum for "none") */
    size_t n;
    double lo0[VDS_MAX_WHEELS];        /* slip bounds independent of V */
    double hi0[VDS_MAX_WHEELS];
    double u_lo[VDS_MAX_WHEELS];       /* effective ratio bounds: u_min and omega_max */
    double lo[VDS_MAX_WHEELS];         /* slip bounds of the current solve */
    double hi[VDS_MAX_WHEELS];
    double lnm_lo[VDS_MAX_WHEELS];     /* ln m_i at lo, hi */
    double lnm_hi[VDS_MAX_WHEELS];
    double s[VDS_MAX_WHEELS];          /* slippages of the current solution */
    double mu;                         /* ln lambda of the current solution */
    int have_mu;
    double log_r[VDS_MAX_WHEELS];      /* ln r_i, once per call */
    double log_dF0[VDS_MAX_WHEELS];    /* ln dF/ds at s = 0 (exponential law: ln mu R_z k) */
    double scale_N;                    /* sum mu R_z, for force tolerances */
    int iterations;
} solve_ctx;

/* ln(dF/ds), F/(dF/ds) (only if R is not NULL) and (d2F/ds2)/(dF/ds) of wheel i at s. */
double vds_opt_wheel_law(const solve_ctx *c, size_t i, double s, double *R, double *d2);
/* The wheel's share phi_i(s) of the normalization (optimize.c's header comment). */
double vds_opt_phi(const solve_ctx *c, size_t i, double s);
/* psi(V) for the slippages in c->s: <= 0 where V can satisfy the normalization from below. */
double vds_opt_normalization_gap(const solve_ctx *c, double V);
/* Slip bounds of speed V into c->lo, c->hi; wheels of skid_set may skid (bit i: wheel i). */
void vds_opt_bounds_at_speed(solve_ctx *c, double V, unsigned skid_set, double *L0, double *Lv);
/* Margin of the box feasibility at V (wheels of skid_set may skid), >= 0 where it holds: the
 * smallest of monotone quantities (slip gaps [-], force gaps relative to the capacity), so it
 * is continuous and monotone in V (both slip bounds fall as V rises) and its zero is found by
 * regula falsi.
 *   upper = 0, lower-type, holds above a threshold speed: the ratio bound's lower slip
 *              1 - u_max x below the upper bound, and sum F(lo) <= F_sum;
 *   upper = 1, upper-type, holds below a threshold speed: the V-free lower bound below the
 *              upper bound, and sum F(hi) >= F_sum. */
double vds_opt_box_margin(solve_ctx *c, double V, unsigned skid_set, int upper);
/* The switch of the margin (upper-type if upper) between V_a and V_b (margins of opposite
 * signs), by regula falsi in ln V; returns the end where it holds. */
double vds_opt_bisect_speed(solve_ctx *c, int upper, unsigned skid_set, double V_a, double V_b);
/* With psi < 0 at slippages S_a and psi >= 0 at S_b, both meeting the force balance and the
 * bounds of speed V, the point of the force-space segment between them where the
 * normalization holds exactly, into c->s. */
void vds_opt_reach_on_segment(solve_ctx *c, double V, const double *S_a, const double *S_b);

/* Illinois regula falsi on a bracket [a, b] whose ends have opposite outcomes, with a
 * bisection every fourth step: the caller evaluates at vds_opt_illinois_next() and reports with
 * vds_opt_illinois_take() which end the point replaces. */
typedef struct {
    double a, b, fa, fb;
    int side, it;
} vds_opt_illinois;
double vds_opt_illinois_next(const vds_opt_illinois *r);
void vds_opt_illinois_take(vds_opt_illinois *r, double t, double f, int replaces_a);

/* Exact optimum when skid is allowed: the largest V whose global inner minimum meets the
 * normalization (optimize_skid.c). V_hint > 0 is a speed known to be feasible (the no-skid
 * optimum), or 0. Leaves the slippages in c->s. */
vds_status vds_opt_skid_outer(solve_ctx *c, double V_hint, double *V_out);

#endif
