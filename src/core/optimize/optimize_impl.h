/*
 * Internals of the optimizer (not installed). The modules and which way they call:
 *
 *   optimize.c  problem check, dispatch, result and warm start      -> kkt.c, skid.c, the
 *               (none's answer: the Eq. 26 solve at the fastest ratios)   model (model_impl.h)
 *   kkt.c       no skid: the convex KKT solve at one speed and the
 *               outer search in the speed V                          -> speed.c, context.c
 *   skid.c      skid allowed: the exact global solve                 -> speed.c, context.c
 *   speed.c     slip bounds of a speed, the interval of speeds where
 *               the bounds admit sum F = F_sum, the speed searches    -> context.c
 *   context.c   per-wheel constants, the law, the normalization's
 *               cost phi and marginal cost m, the budget gap psi     -> traction, roots
 *   problem.c   problem defaults, from a vehicle, names, values      -> driveline
 *
 * No file calls into one above it, and nothing recurses. Notation (docs/optimizer.md):
 *   s_i      tire slippage of wheel i (the inner unknowns)
 *   V        the vehicle speed V_x [m/s]; u_i = omega_0 r_i (1 - s_i) / V
 *   phi_i    the wheel's share of the normalization, a function of s_i:
 *              ratio-sum   phi_i = -r_i (1 - s_i)      budget  sum phi <= -U V / omega_0
 *              mean-speed  phi_i = 1 / (r_i (1 - s_i)) budget  sum phi <= K omega_0 / V
 *              power       phi_i = F_i / (1 - s_i)     budget  sum phi <= P / V
 *            so that, at fixed F_sum, the largest V is the smallest sum phi.
 *   m_i      marginal cost dphi_i / dF_i, increasing in s_i >= 0 (phi_i convex in F_i);
 *            at the optimum every wheel not at a bound has m_i = lambda, mu = ln lambda.
 */
#ifndef VDS_OPTIMIZE_IMPL_H
#define VDS_OPTIMIZE_IMPL_H

#include "vds/optimize.h"
#include "vds/roots.h"

/* Caps of the loops that are not 1-D root solves (those take vds_root_opts from the problem). */
#define OPT_JOINT_NEWTON_STEPS 8   /* joint iteration steps (plus 2n) before the safeguarded
                                      solve */
#define OPT_EDGE_STEPS 60          /* steps inside the rounding edge of a speed interval */
#define OPT_BUDGET_TOL 1e-12       /* the budget met to this relative accuracy ends the V search */
#define OPT_SPEED_TOL 1e-13        /* or the speed bracketed to this in ln V (also the switches') */
#define OPT_PSI_NOISE 1e-9         /* psi this small may be the inner solves' noise (kkt.c) */

/* fmax and fmin for the hot loops, where libm's are calls (the C standard's NaN rules keep the
 * compiler from inlining them): the larger (smaller) of a and b, a NaN b ignored as fmax does;
 * a must not be NaN (an accumulator, or a value the problem check bounds). */
static inline double opt_max(double a, double b) { return b > a ? b : a; }
static inline double opt_min(double a, double b) { return b < a ? b : a; }
#define OUTER_PSI_AIM 0.2          /* the outer search's Newton steps on psi aim this far beyond */
#define OUTER_MARGIN_AIM 0.1       /* the root, and on the bounds' margin this far into the box */
#define OUTER_FACTOR_MIN 0.2       /* the smallest factor on V of those Newton steps (see kkt.c) */

/* Per-wheel constants of the exponential law (Eq. 25) and of the problem, once per call. */
typedef struct {
    double r;               /* rolling radius r_i^0 [m] */
    double k, F_max;        /* law coefficient, mu_px R_z [N] */
    double slope0;          /* dF/ds at s = 0: mu_px R_z k [N] */
    double log_m0;          /* ln m_i(0), the cost's marginal at zero slip: ln(r / slope0)
                               (ratio-sum), -ln(r slope0) (mean-speed), 0 (power); one log */
    double lo0, hi0;        /* slip bounds that do not depend on V */
    double u_lo;            /* lowest ratio: max(u_min, omega_0 / omega_max) */
    double u_max, P_max;    /* highest ratio, driving-power limit [W] */
} opt_wheel;

typedef struct {
    const vds_vehicle *veh;
    const vds_opt_problem *p;
    vds_normalization cost;         /* the phi in use (ratio-sum for "none") */
    size_t n;
    opt_wheel w[VDS_MAX_WHEELS];
    vds_root_opts roots;            /* tolerances and cap of every 1-D solve (from p) */
    double ftol_N;                  /* force-balance tolerance [N]: 1e-13 sum mu R_z */
    double scale_N;                 /* sum mu R_z [N] */
    /* the current solve */
    double lo[VDS_MAX_WHEELS], hi[VDS_MAX_WHEELS];     /* slip bounds */
    double F_lo[VDS_MAX_WHEELS], F_hi[VDS_MAX_WHEELS]; /* forces there [N] */
    double dF_lo[VDS_MAX_WHEELS], dF_hi[VDS_MAX_WHEELS]; /* and their slopes [N] */
    int forces_ready;               /* 1: F_lo .. dF_hi belong to the current lo, hi */
    double dlo[VDS_MAX_WHEELS], dhi[VDS_MAX_WHEELS]; /* d lo / d ln V, d hi / d ln V (speed.c) */
    double lo_u[VDS_MAX_WHEELS]; /* 1 - u_max x_i at the last bounds' speed (speed.c) */
    double ws_mu[VDS_MAX_WHEELS], ws_s[VDS_MAX_WHEELS], ws_ds[VDS_MAX_WHEELS];
                                    /* kkt.c: each wheel's last slip solve (mu, s, ds/dmu), the
                                       next one's start; ws_mu NaN: none yet */
    double L_lo[VDS_MAX_WHEELS], L_hi[VDS_MAX_WHEELS]; /* ln m there */
    double s[VDS_MAX_WHEELS];       /* slippages of the current solution */
    double s_F[VDS_MAX_WHEELS], F_s[VDS_MAX_WHEELS], dF_s[VDS_MAX_WHEELS];
                                    /* opt_force's last slip, force and slope per wheel (a
                                       repeated call costs no law evaluation); s_F NaN: none */
    double mu;                      /* ln lambda of the current solution */
    int have_mu;
    int unique_mu;                  /* 0: every wheel at a bound, any mu in an interval fits */
    int iterations;                 /* work: one-wheel law evaluations (force, marginal cost, or
                                       both), counted where they happen (opt_force, opt_ln_m,
                                       skid.c's marginal) */
    int capped;                     /* 1: a 1-D solve reached its cap (reported as a status) */
    int budget_reached;             /* 1: the global (skid) search reached its work budget */
    double s_P[VDS_MAX_WHEELS];     /* speed.c: the last power-cap slip of each wheel (warm), */
    double V_P[VDS_MAX_WHEELS], dsP_dV[VDS_MAX_WHEELS]; /* its speed and slope there */
    double F_P[VDS_MAX_WHEELS], dF_P[VDS_MAX_WHEELS];   /* the force and F' at that slip */
    double V_fit, mu_fit, s_fit[VDS_MAX_WHEELS]; /* kkt.c: the fastest fitting speed probed */
    int box_empty;                  /* kkt.c: a probe found the speed interval empty */
    int last_side;                  /* kkt.c: opt_speed_side of the last probe */
    /* skid.c: slips where a wheel's marginal cost turns (they depend on k only) */
    double breaks[VDS_MAX_WHEELS][2];
    int n_breaks[VDS_MAX_WHEELS];
    int breaks_ready;
    double s_seed[VDS_MAX_WHEELS];  /* skid.c: slips whose structure is solved first (the
                                       incumbent): the last step's optimum, then each speed
                                       probe's */
    int have_seed;
    double side_slope;              /* speed.c: d margin / d ln V of opt_speed_side's last margin */
} opt_ctx;

/* ---- context.c ---------------------------------------------------------------------------- */
void opt_ctx_init(opt_ctx *c, const vds_vehicle *veh, const vds_opt_problem *p);
/* Each wheel's log_m0 (one log per wheel), before the KKT or skid solve reads it: not for the
 * "none" normalization's answer at the fastest ratios, which needs none. */
void opt_ctx_costs(opt_ctx *c);
/* F_i(s) [N] and dF_i/ds into *dF (if not NULL): one transcendental call, none at s = 0 or
 * at the wheel's last slip (cached). Any sign of s. */
double opt_force(opt_ctx *c, size_t i, double s, double *dF);
/* Stores F(s) = F and F'(s) = dF, computed otherwise, as wheel i's last evaluation. */
void opt_force_set(opt_ctx *c, size_t i, double s, double F, double dF);
/* ln m_i(s) for s >= 0 and d ln m_i / ds (if not NULL), for the cost of c. */
double opt_ln_m(opt_ctx *c, size_t i, double s, double *dlnm);
/* phi_i(s), any sign of s. */
double opt_phi(opt_ctx *c, size_t i, double s);
/* The speed V at which the slippages in c->s meet the budget exactly; 0 for none. */
double opt_speed_from_budget(opt_ctx *c);
/* psi(V) for the slippages in c->s, scaled to be relative: <= 0 where they fit the budget at V. */
double opt_budget_gap(opt_ctx *c, double V);
/* d psi / d ln V at the inner solution in c->s with multiplier lambda (unique), by the envelope
 * theorem: only the bounds that move with V change the minimum, d(min sum phi) = sum over wheels
 * on such a bound of (phi_i' - lambda F_i') db_i (the bound's multiplier), with db_i / d ln V =
 * -u_max x_i (lower ratio bound), -u_lo x_i (upper ratio or motor-speed bound) or
 * -F_i V / (F_i' V + P_max,i) (the power cap: F V = P_max (1 - s)). skid: the V-free lower
 * bound is lo0 (else max(lo0, 0)). The bounds of V in c->lo, c->hi. */
double opt_psi_slope(opt_ctx *c, double V, double lambda, int skid);

/* ---- speed.c ------------------------------------------------------------------------------ */
/* Slip bounds at speed V into c->lo, c->hi (skid: the V-free lower bounds may be negative). */
void opt_bounds_at_speed(opt_ctx *c, double V, int skid);
/* Where the bounds at speed V stand: -1 too slow (a lower-type condition fails: some wheel
 * would need u > u_max, or sum F(lo) > F_sum), +1 too fast (an upper-type one fails), 2 both
 * (then no speed fits: V_high < V < V_low), 0 they admit sum F = F_sum; the governing margin
 * into *margin, its slope in ln V (of its smallest term) into c->side_slope. Leaves V's bounds
 * in c->lo, c->hi and the forces there in c->F_lo .. dF_hi. */
int opt_speed_side(opt_ctx *c, double V, int skid, double *margin);
/* The switch of the lower-type (upper = 0) or upper-type (upper = 1) box conditions between
 * V_a and V_b (where they differ), by regula falsi in ln V; returns the end where they hold. */
double opt_switch_speed(opt_ctx *c, int upper, int skid, double V_a, double V_b);
/* The speeds [*V_low, *V_high] (V_high <= V_top) where the bounds admit sum F = F_sum;
 * VDS_INFEASIBLE if there are none. */
vds_status opt_speed_interval(opt_ctx *c, double V_top, int skid, double *V_low, double *V_high);

/* ---- kkt.c -------------------------------------------------------------------------------- */
/* Minimizes sum phi subject to sum F = F_sum within c->lo, c->hi (s >= 0): slippages in c->s,
 * ln lambda in c->mu. VDS_OK, VDS_INFEASIBLE, or VDS_ERR_NO_CONVERGENCE. */
vds_status opt_kkt_inner(opt_ctx *c);
/* The no-skid optimum: the largest V whose inner minimum fits the budget. Slippages in c->s.
 * *speed_bounded is set when a bound depending on V decides it. */
vds_status opt_kkt_solve(opt_ctx *c, double *V, int *speed_bounded);

/* ---- skid.c ------------------------------------------------------------------------------- */
/* The optimum with skid allowed (global). V_hint > 0: a speed known to be feasible (the no-skid
 * optimum), or 0. Slippages in c->s. */
vds_status opt_skid_solve(opt_ctx *c, double V_hint, double *V);

#endif
