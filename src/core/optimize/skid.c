/*
 * Exact optimum when skid is allowed (docs/optimizer.md, "Allowing skid").
 *
 * At a fixed speed V the inner problem is: minimize sum phi_i(F_i) subject to sum F_i = F_sum,
 * lo_i <= s_i <= hi_i. With skid allowed phi_i is no longer convex in F_i: its marginal cost
 * m_i = dphi_i/dF_i rises on some slip intervals ("rising pieces", phi_i convex there) and
 * falls on others ("falling pieces", phi_i concave). The pieces of the exponential law are
 * known in closed form (wheel_breaks). Three facts make the global minimum computable:
 *
 *  1. Two wheels strictly inside falling pieces cannot both be at a minimum: moving force from
 *     one to the other keeps sum F and is concave along that segment, so one of them can be
 *     pushed to an end of its piece without raising the cost. Hence some global minimizer has
 *     at most one wheel strictly inside a falling piece, and every other wheel on a rising
 *     piece or at a bound next to a falling piece ("pinned").
 *  2. For such a "structure", the global minimizer is a KKT point of the structure's problem:
 *     one multiplier lambda, every rising wheel at the unique slip of its piece where m = lambda
 *     (clipped to the piece), the falling wheel j (if any) with m_j(s_j) = lambda. Without a
 *     falling wheel sum F(lambda) is non-decreasing, so the KKT point is unique; with one, the
 *     force sum as a function of s_j is the sum of an increasing part F_j(s_j) and a
 *     non-increasing part (the others at lambda = m_j(s_j)), so every root in an interval is
 *     enclosed by the two parts' values at its ends: a branch and bound finds all roots.
 *  3. Any lambda gives a lower bound on a structure's minimum (weak duality): lambda F_sum +
 *     sum_i min over the wheel's piece of (phi_i - lambda F_i). The structures are enumerated
 *     depth first and a branch is cut when that bound, at the incumbent's multiplier, cannot
 *     beat the incumbent.
 *
 * In V: the answer is the largest V with psi(V) <= 0, and the speeds that fit form an interval
 * [V_low, V*] for ratio-sum and mean-speed. (Not because the global minimum of sum phi rises
 * with V: with skid the lower slip bound 1 - u_max V / (omega_0 r) falls as V rises, and so can
 * the minimum.) A fitting solution at V2 gives one at any V1 in [V_low, V2]: the same slips with
 * every ratio scaled by V2 / V1; the wheels whose ratio would pass u_max are put at u_max (their
 * slip and force rise, and stay within the bounds at V1, whose upper ones, the power cap
 * included, are looser at V1), and the other wheels' slips are lowered until sum F = F_sum again
 * (possible above V_low, where sum F(lo) <= F_sum). Every ratio only rose, so sum u >= U
 * (ratio-sum) and sum 1/u <= K (mean-speed) still hold. For power the argument does not close,
 * and the property is false (docs/optimizer.md, "Allowing skid", item 8: a counterexample with
 * the answer 2.3x the no-skid optimum's speed past a gap): the top of the run found is checked
 * by a sufficient condition (power_run_bound), and where that fails a branch and bound over
 * ln V (power_island, with power_floor's lower bound) looks for a faster run.
 *
 * The search (opt_skid_solve): from a fitting start (the no-skid optimum's speed), Newton steps
 * on psi with its slope from the envelope theorem (opt_psi_slope), aimed a little beyond the root
 * so that the first probe that does not fit brackets it tightly; then safeguarded Newton in ln V
 * with Illinois fallbacks (roots.h) to max(tol_rel, OPT_SPEED_TOL), in ln(ln V - t_v) above the
 * speed t_v where a vertex balances F_sum (vertex_event). The answer is the fastest
 * fitting probe, with its own solution (no new solve). When skidding does not pay and the
 * start's psi is within about a tolerance of 0, one probe a tolerance above it decides it.
 *
 * Work: the structure that held the last solution (the previous step's, then the previous
 * probe's) is solved first, so the pruning starts from a good incumbent; branches are cut when
 * the wheels left cannot balance F_sum on any of their options (cached end forces) or by the
 * bound of 3 (cached suffix sums); the marginal costs and forces at the ends of every piece are
 * computed once per bound set; mean-speed responses (m = lambda on a rising piece) take Newton
 * steps on ln m from the option's last response, one log each; the multiplier of a structure
 * without a falling wheel is found by Newton in asinh(lambda / sigma), close to ln lambda.
 * Certified: no point of the box that meets the balance exactly costs less than the answer by
 * more than about the prune tolerance (one meeting it to ftol can cost lambda ftol less);
 * solve_falling loses no point meeting it to ftol / 2: it drops an interval only when its force
 * enclosure misses the balance, its monotone cost bound cannot beat the incumbent, or it is a
 * flat stretch with an end that was no candidate; power's marginal cost rises everywhere, so
 * power has no falling structure (wheel_breaks). The search examines at
 * most SKID_BB_INTERVALS intervals per falling structure and SKID_STRUCTURES structures per inner
 * solve. Reaching either budget is reported (VDS_BUDGET_REACHED: the point returned is feasible,
 * the best found, but not certified).
 *
 * Real-time core: libm only, fixed-size arrays, every loop capped; the time is bounded but
 * grows as 2^n (n <= 8), so this is the offline path, not the control-loop one.
 */
#include <math.h>
#include <string.h>

#include "optimize_impl.h"

#define PIECES_MAX 4            /* pieces of one wheel's slip range (<= 3, exponential law) */
#define OPTIONS_MAX 6           /* rising pieces and pins of one wheel */
#define BB_STACK 96             /* intervals pending in the root branch and bound */
#define SKID_BB_INTERVALS 20000 /* intervals examined per falling structure */
#define SKID_STRUCTURES 200000  /* structures solved per inner solve */
#define SKID_WIDTH 0.01         /* the speed search's first step up without a slope, in ln V */
#define SKID_OVERSHOOT 0.02     /* its Newton steps aim this much beyond the root */
#define SKID_BRACKET_TOLS 1.5   /* a bracket this many tolerances wide ends it */
#define SKID_VERTEX_AFTER 3     /* bracketed probes before a vertex's balance is tried */
#define SKID_PSI_NOISE 1e-6     /* psi this small may be the global solve's resolution */
#define SKID_LOG_STEPS 8        /* Newton steps in ln(t - t_v) above a vertex's balance */
#define SKID_LEAP_TOLS 32       /* a leap of psi bracketed this many tolerances wide ends it */
#define SKID_POLISH_STEPS 64    /* halvings of lambda where solve_rising's bracket missed ftol */
#define SKID_ISLAND_NODES 4000  /* power: intervals of the branch and bound over the speeds */
#define SKID_ISLAND_DEPTH 96    /* its stack */
#define SKID_ISLAND_RES 1e-9    /* its resolution in ln V */
#define SKID_ISLAND_NEAR 1e-6   /* it does not look this close above the run's top, in ln V */
#define SKID_ISLAND_MARGIN 1e-9 /* its floor beats the budget by this much, relative, to prune */
#define SKID_ISLAND_RUNS 8      /* runs of fitting speeds it may start */
#define SKID_ISLAND_COARSE 16   /* its first probes, evenly in ln V from the top */
#define SKID_RESPONSE_TOL 1e-15 /* the responses' slips at least this fine, whatever tol_rel:
                                 * solved to a looser tol_rel (1e-9) they missed the balance
                                 * tolerance ftol and structures were lost (power's speed 95 %
                                 * low, 659 of a review's 400 000 problems called infeasible) */

typedef struct {
    double a, b;   /* slip interval; a == b for a pinned wheel */
    double ma, mb; /* signed marginal costs at a and b (rising pieces; cached) */
    double Fa, Fb; /* forces at a and b [N] (cached) */
} piece;

typedef struct {
    opt_ctx *c;
    size_t n;
    double F_sum, ftol;
    piece rise[VDS_MAX_WHEELS][OPTIONS_MAX]; /* rising pieces and pins */
    int n_rise[VDS_MAX_WHEELS];
    piece fall[VDS_MAX_WHEELS][PIECES_MAX]; /* falling pieces */
    int n_fall[VDS_MAX_WHEELS];
    /* the structure being solved */
    const piece *on[VDS_MAX_WHEELS];
    int choice[VDS_MAX_WHEELS]; /* index of on[i] in rise[i] (or in fall[i] for wheel j) */
    int j; /* wheel on a falling piece, -1 if none */
    double s[VDS_MAX_WHEELS];
    /* incumbent */
    int found;
    double best, lambda_best, s_best[VDS_MAX_WHEELS];
    int unique_best; /* 1: lambda_best is the incumbent's only multiplier */
    /* Lagrangian bounds at lambda_best: min over each option of sign phi - lambda F */
    double L_rise[VDS_MAX_WHEELS][OPTIONS_MAX], L_fall[VDS_MAX_WHEELS][PIECES_MAX];
    double L_any[VDS_MAX_WHEELS]; /* smallest of a wheel's options */
    double L_tail[VDS_MAX_WHEELS + 1]; /* sum of L_any over the wheels from i on */
    double F_lo_tail[VDS_MAX_WHEELS + 1], F_hi_tail[VDS_MAX_WHEELS + 1];
                                  /* the least and most force of the wheels from i on [N] */
    long structures;              /* structures solved, against SKID_STRUCTURES */
    /* mean-speed: each rising option's last response (ln lambda - ln m(0), s, ds/d that), the
     * next one's start; ok 0: none yet */
    double pr_L[VDS_MAX_WHEELS][OPTIONS_MAX], pr_s[VDS_MAX_WHEELS][OPTIONS_MAX];
    double pr_ds[VDS_MAX_WHEELS][OPTIONS_MAX];
    unsigned char pr_ok[VDS_MAX_WHEELS][OPTIONS_MAX];
    unsigned char pr_rel[VDS_MAX_WHEELS][OPTIONS_MAX]; /* 1: that L relative to m(a) (response) */
    double lambda_ln, ln_lambda; /* the last multiplier whose log was taken, and the log */
    double lam_scale; /* a thousandth of the smallest m_i(0): solve_rising's scale */
    double lam_start; /* the last solve's multiplier (NaN: none), solve_rising's start */
} global_ctx;

/* ln lambda, one log per multiplier (every wheel's response at one lambda shares it). */
static double log_lambda(global_ctx *g, double lambda)
{
    if (!(lambda == g->lambda_ln)) {
        g->lambda_ln = lambda;
        g->ln_lambda = log(lambda);
    }
    return g->ln_lambda;
}

static double force(const global_ctx *g, size_t i, double s, double *dF)
{
    return opt_force(g->c, i, s, dF);
}

static double cost(const global_ctx *g, size_t i, double s)
{
    return opt_phi(g->c, i, s);
}

/* Marginal cost sign dphi_i/dF_i at slippage s and its derivative in s (any sign of s), for
 * the exponential law: F' = mu R_z k e^{-k|s|}, so ln(F'(0) / F'(s)) = k |s|, F'' / F' =
 * -k sign(s), and F / F' = sign(s) (e^{k|s|} - 1) / k (power only); one transcendental call
 * for ratio-sum and power, two (exp, log) for mean-speed. */
static double marginal(const global_ctx *g, size_t i, double s, double *dm_ds)
{
    opt_ctx *c = g->c;
    const opt_wheel *w = &c->w[i];
    ++c->iterations;
    const double ks = w->k * fabs(s), d2 = s < 0.0 ? w->k : -w->k; /* k |s|, F''/F' */
    const double q = 1.0 - s;
    double m;
    switch (c->cost) {
    case VDS_NORM_MEAN_SPEED: /* m = 1 / (r q^2 F') = m(0) e^{k|s|} / q^2 */
        m = exp(w->log_m0 - 2.0 * log(q) + ks);
        *dm_ds = m * (2.0 / q - d2);
        break;
    case VDS_NORM_POWER: { /* m = 1/q + (F/F') / q^2, d(F/F')/ds = 1 - (F/F')(F''/F') */
        const double R = (s < 0.0 ? -1.0 : 1.0) * expm1(ks) / w->k;
        m = (q + R) / (q * q);
        *dm_ds = (-R * d2 * q + 2.0 * (q + R)) / (q * q * q);
        break;
    }
    default: /* ratio-sum: m = r / F' = m(0) e^{k|s|} */
        m = exp(w->log_m0 + ks);
        *dm_ds = -m * d2;
        break;
    }
    return m;
}

/* The slips where a wheel's dm/ds can change sign, from k alone: computed once per call. */
static void law_breaks(opt_ctx *c)
{
    if (c->breaks_ready)
        return;
    c->breaks_ready = 1;
    for (size_t i = 0; i < c->n; ++i) {
        const double k = c->w[i].k;
        double *t = c->breaks[i];
        int nt = 0;
        switch (c->cost) {
        case VDS_NORM_MEAN_SPEED: t[nt++] = k < 2.0 ? 1.0 - 2.0 / k : 0.0; break;
        case VDS_NORM_POWER: break; /* m rises everywhere (wheel_breaks) */
        default: t[nt++] = 0.0; break;
        }
        c->n_breaks[i] = nt;
    }
}

/*
 * Slippages in (lo, hi) where dm/ds changes sign, ascending; returns their number. For the
 * exponential law (F''/F' = -k for s > 0, +k for s < 0):
 *   ratio-sum   d ln m/ds = -F''/F': falls for s < 0, rises for s > 0, break at 0;
 *   mean-speed  d ln m/ds = 2/(1 - s) - F''/F': rises for s > 0; for s < 0 it falls below
 *               s = 1 - 2/k (if k < 2; else below 0);
 *   power       rises everywhere: for s > 0 both terms of dm/ds = (k R q + 2 (q + R)) / q^3
 *               (R = F / F', q = 1 - s) are positive; for s = -z < 0 its sign is that of
 *               h(z) = (1 + e^-t) + (t (1 + e^-t) - 2 (1 - e^-t)) / k,  t = k z,
 *               whose second term is 0 at t = 0 with the slope 1 - (1 + t) e^-t >= 0, so that
 *               h > 1 for every k: no falling piece, and the branch and bound (solve_falling)
 *               never runs for power.
 * The pieces are labelled afterwards by the sign of dm/ds at their middle.
 */
static int wheel_breaks(const global_ctx *g, size_t i, double lo, double hi, double *br)
{
    int nb = 0;
    for (int q = 0; q < g->c->n_breaks[i]; ++q)
        if (g->c->breaks[i][q] > lo && g->c->breaks[i][q] < hi)
            br[nb++] = g->c->breaks[i][q];
    return nb;
}

/* Splits wheel i's slip range [lo, hi] into options: rising pieces, pins at bounds next to a
 * falling piece, and falling pieces. Returns 0 if the wheel has no option. */
static int wheel_options(global_ctx *g, size_t i)
{
    const double lo = g->c->lo[i], hi = g->c->hi[i];
    g->n_rise[i] = g->n_fall[i] = 0;
    if (!(lo <= hi))
        return 0;
    if (lo == hi) {
        const double F = force(g, i, lo, NULL);
        g->rise[i][g->n_rise[i]++] = (piece){lo, lo, 0.0, 0.0, F, F};
        return 1;
    }
    double br[3], ends[PIECES_MAX + 1];
    const int nb = wheel_breaks(g, i, lo, hi, br);
    int ne = 0;
    ends[ne++] = lo;
    for (int q = 0; q < nb; ++q)
        ends[ne++] = br[q];
    ends[ne++] = hi;
    /* label the pieces and merge neighbours with the same label */
    piece pc[PIECES_MAX];
    int rising[PIECES_MAX], np = 0;
    for (int q = 0; q + 1 < ne; ++q) {
        /* power's marginal cost rises everywhere (wheel_breaks): no evaluation, where at a
         * deep slip (k |s| > 709.78, a large u_max) expm1 overflowed, dm/ds came out NaN and the
         * whole range was labelled falling (answers 2-7x too slow at u_max = 150-1000 u_fd) */
        double dm = 1.0;
        if (g->c->cost != VDS_NORM_POWER)
            marginal(g, i, 0.5 * (ends[q] + ends[q + 1]), &dm);
        const int r = dm >= 0.0;
        if (np > 0 && rising[np - 1] == r) {
            pc[np - 1].b = ends[q + 1];
        } else {
            pc[np] = (piece){ends[q], ends[q + 1], 0.0, 0.0, 0.0, 0.0};
            rising[np++] = r;
        }
    }
    /* pins first (the deepest skid), then falling / rising pieces; rising last so that the
     * depth-first search meets the driving structure first */
    for (int q = 0; q < np; ++q) {
        pc[q].Fa = force(g, i, pc[q].a, NULL);
        pc[q].Fb = force(g, i, pc[q].b, NULL);
    }
    if (!rising[0])
        g->rise[i][g->n_rise[i]++] = (piece){lo, lo, 0.0, 0.0, pc[0].Fa, pc[0].Fa};
    if (!rising[np - 1])
        g->rise[i][g->n_rise[i]++] =
            (piece){hi, hi, 0.0, 0.0, pc[np - 1].Fb, pc[np - 1].Fb};
    for (int q = np - 1; q >= 0; --q) {
        if (rising[q]) {
            double dm;
            pc[q].ma = marginal(g, i, pc[q].a, &dm);
            pc[q].mb = marginal(g, i, pc[q].b, &dm);
            g->rise[i][g->n_rise[i]++] = pc[q];
        } else {
            g->fall[i][g->n_fall[i]++] = pc[q];
        }
    }
    return 1;
}

/* Slippage of wheel i on rising option o at multiplier lambda: m(s) = lambda, clipped. */
static double response(global_ctx *g, size_t i, const piece *o, double lambda)
{
    const double a = o->a, b = o->b;
    if (a == b)
        return g->s[i] = a;
    double dm;
    if (!(lambda > o->ma))
        return g->s[i] = a;
    if (!(lambda < o->mb))
        return g->s[i] = b;
    opt_ctx *c = g->c;
    const opt_wheel *w = &c->w[i];
    if (c->cost == VDS_NORM_RATIO_SUM && (a >= 0.0 || b <= 0.0)) {
        /* ratio-sum, exponential law: m = (r / (mu R_z k)) e^(k |s|) in closed form */
        const double z = (log_lambda(g, lambda) - w->log_m0) / w->k;
        return g->s[i] = fmin(fmax(a >= 0.0 ? z : -z, a), b);
    }
    if (c->cost == VDS_NORM_MEAN_SPEED) {
        /* mean-speed: h(s) = ln m(s) - ln lambda = log_m0 + k|s| - 2 ln(1 - s) - ln lambda is
         * convex on a rising piece (h'' = 2 / (1 - s)^2 > 0, and the kink at 0 turns upwards),
         * so Newton's iterates from the right of the root fall to it monotonically and a first
         * step from its left lands on its right: no safeguard needed beyond the clip to
         * [a, b], one log per step. From the right, on one branch of |s|, a step d leaves an
         * error e' = h''(xi) e^2 / (2 h'(s)) with e <= 2 d when 4 C d < 1, C = 1 / ((1 - s)^2
         * h'(s)) bounding h'' / (2 h'): e' <= 4 C d^2, and the iteration stops without another
         * step when that is within the tolerance (and, from s > 0, keeps the root above 0).
         * h is taken relative to the piece's lower end a, h = k (|s| - |a|) - 2 ln((1 - s) /
         * (1 - a)) - ln(lambda / m(a)), with log1p for both logs. Written as ln m - ln lambda
         * (each about -8.5 on the review's problems) h carried their rounding, 2e-15, that of
         * ln lambda changing from one ulp of lambda to the next; where a is the end of a falling
         * piece (m' = 0 there: a braking wheel with k < 2) h' at the root was 4e-3, so s jumped
         * by 5e-13 between neighbouring multipliers and the force sum by 5e-9 N, above the
         * balance tolerance (1.9e-9 N): no multiplier met it, the structure was lost, and the
         * speed search stopped at a probe wrongly called infeasible (0.26 % below NLopt's eta
         * on one problem, 110 % on another), and where the root lies within 4e-8 of a (h' =
         * 1e-7 there) the iterates wandered within 5e-9 of it without a step below tol_rel to
         * max_iter (5 of the review's 200 000 low-k problems: NO_CONVERGENCE). Relative to a,
         * h is exact to about eps in its terms. It is taken so only where lambda < 1.0625
         * m(a): log1p is slower than log and sits on the iteration's chain (taken everywhere
         * it made mean-speed's skid solves 40 % slower on a benchmark course, +6 % instructions);
         * farther from a, ln(lambda / m(a)) > 0.06, s - a > 0.2 (1 - a) and h' > 0.2, where the
         * absolute form's 2e-15 moves s by 1e-14 and the force sum by 1e-10 N, below ftol */
        const int rel = lambda < 1.0625 * o->ma;
        const double L = rel ? log1p((lambda - o->ma) / o->ma) /* lambda > m(a) = o->ma > 0 */
                             : log_lambda(g, lambda) - w->log_m0;
        const double a_abs = fabs(a), inv_qa = rel ? 1.0 / (1.0 - a) : 0.0;
        const int q_o = (int)(o - g->rise[i]);
        const double tol = fmin(c->p->tol_rel, SKID_RESPONSE_TOL);
        double s = 0.5 * (a + b), ds = 0.0, s_before = NAN;
        if (g->pr_ok[i][q_o] && g->pr_rel[i][q_o] == rel) /* the last response, moved along its
                                                           * slope (its L in the same form) */
            s = opt_min(opt_max(g->pr_s[i][q_o] + (L - g->pr_L[i][q_o]) * g->pr_ds[i][q_o], a), b);
        for (int it = 0;; ++it) {
            ++c->iterations;
            const double q = 1.0 - s;
            const double h = rel ? w->k * (fabs(s) - a_abs) - 2.0 * log1p((a - s) * inv_qa) - L
                                 : w->k * fabs(s) - 2.0 * log(q) - L;
            const double dh = (s < 0.0 ? -w->k : w->k) + 2.0 / q;
            const double d = h / dh, s_raw = s - d;
            const double s_new = opt_min(opt_max(s_raw, a), b);
            ds = 1.0 / dh;
            const double C4 = 4.0 / (q * q * dh), err = C4 * d * d;
            /* or back at the point before the last: at h's rounding the iterates can alternate
             * between two points 2e-15 apart, one of them a clipped end, where tol_rel (1 + |s|)
             * is below the noise of s (measured with k < 2, braking: to max_iter, reported as no
             * convergence); the cycle's points are the root to rounding */
            const int done = fabs(s_new - s) <= tol * (1.0 + fabs(s_new)) || s_new == s_before ||
                             (h > 0.0 && s_new == s_raw && C4 * d < 1.0 &&
                              err <= tol * (1.0 + fabs(s_new)) && (s < 0.0 || s_new > err));
            s_before = s;
            s = s_new;
            if (done)
                break;
            if (it >= c->roots.max_iter) {
                c->capped = 1;
                break;
            }
        }
        g->pr_ok[i][q_o] = 1;
        g->pr_rel[i][q_o] = (unsigned char)rel;
        g->pr_L[i][q_o] = L;
        g->pr_s[i][q_o] = s;
        g->pr_ds[i][q_o] = ds;
        return g->s[i] = s;
    }
    /* power: safeguarded Newton on m(s) - lambda, increasing on [a, b] (roots.h) */
    vds_root_opts ro = c->roots;
    ro.tol_x_abs = ro.tol_x_rel = fmin(c->p->tol_rel, SKID_RESPONSE_TOL);
    vds_root r;
    vds_root_set(&r, VDS_ROOT_NEWTON, a, o->ma - lambda, b, o->mb - lambda, &ro);
    double s = g->s[i];
    if (!(s > a && s < b))
        s = 0.5 * (a + b);
    for (;;) {
        const double h = marginal(g, i, s, &dm) - lambda;
        vds_root_take(&r, s, h, dm);
        const vds_root_outcome out = vds_root_test(&r);
        if (out == VDS_ROOT_CAP)
            c->capped = 1;
        if (out != VDS_ROOT_CONTINUE)
            break;
        s = vds_root_next(&r);
    }
    return g->s[i] = vds_root_x(&r);
}

/* Sum of the forces of the wheels on rising options (all but j) at lambda; their slopes
 * d(sum F)/d lambda into *dT if not NULL. */
static double others_force(global_ctx *g, double lambda, double *dT)
{
    double T = 0.0, slope = 0.0;
    for (size_t i = 0; i < g->n; ++i) {
        if ((int)i == g->j)
            continue;
        const double s = response(g, i, g->on[i], lambda);
        double dF;
        T += force(g, i, s, &dF);
        if (dT && s > g->on[i]->a && s < g->on[i]->b) {
            double dm;
            marginal(g, i, s, &dm);
            slope += dF / dm;
        }
    }
    if (dT)
        *dT = slope;
    return T;
}

/* The current slippages g->s are a point of the structure with sum F = F_sum: keep the best.
 * Returns 1 if the point meets the force balance to ftol (its forces summed in wheel order) with
 * a finite cost, a candidate whether or not it beats the incumbent; 0 if not. */
static int candidate(global_ctx *g, double lambda, int unique)
{
    double Phi = 0.0, F = 0.0;
    for (size_t i = 0; i < g->n; ++i) {
        Phi += cost(g, i, g->s[i]);
        F += force(g, i, g->s[i], NULL);
    }
    if (!(fabs(F - g->F_sum) <= g->ftol) || !(Phi == Phi))
        return 0;
    if (!g->found || Phi < g->best) {
        g->found = 1;
        g->best = Phi;
        g->lambda_best = lambda;
        g->unique_best = unique;
        memcpy(g->s_best, g->s, g->n * sizeof g->s[0]);
    }
    return 1;
}

/* A point of a structure without a falling wheel, parameterised by x: the multiplier itself
 * (g->j < 0), or the slip of wheel g->j with lambda = m_j(x) there and the others' responses at
 * it (falling_point's evaluation; solve_rising's last resort). The slips into g->s, lambda into
 * *lambda; returns sum F - F_sum, which rises with x either way. */
static double falling_point(global_ctx *g, double s_j, double *F_j, double *O, double *P);

static double rising_point(global_ctx *g, double x, double *lambda)
{
    if (g->j < 0) {
        *lambda = x;
        return others_force(g, x, NULL) - g->F_sum;
    }
    double F_j, O;
    *lambda = falling_point(g, x, &F_j, &O, NULL);
    g->s[g->j] = x;
    return F_j + O - g->F_sum;
}

/* Bisection of that force sum over [xa, xb] until a point is a candidate (at most
 * SKID_POLISH_STEPS halvings, or until no double lies between the ends); 1 if one was. */
static int rising_bisect(global_ctx *g, double xa, double xb)
{
    for (int it = 0; it < SKID_POLISH_STEPS; ++it) {
        const double xm = 0.5 * (xa + xb);
        if (!(xm > xa && xm < xb))
            return 0;
        double lambda;
        const double T = rising_point(g, xm, &lambda);
        if (candidate(g, lambda, 1))
            return 1;
        if (T < 0.0)
            xa = xm;
        else
            xb = xm;
    }
    return 0;
}

/* Structure without a falling wheel: the unique lambda with sum F(lambda) = F_sum. At the
 * smallest of the pieces' lower-end marginal costs every wheel sits at its lower end, at the
 * largest upper-end one at its upper end: the force sums there are the pieces' cached end
 * forces, F_lo and F_hi (the enumeration's). */
static void solve_rising(global_ctx *g, double F_lo, double F_hi)
{
    double lam_a = HUGE_VAL, lam_b = -HUGE_VAL;
    ++g->structures;
    for (size_t i = 0; i < g->n; ++i) {
        const piece *o = g->on[i];
        if (o->a == o->b)
            continue;
        lam_a = fmin(lam_a, o->ma);
        lam_b = fmax(lam_b, o->mb);
    }
    if (!(lam_a < lam_b)) { /* every wheel pinned */
        others_force(g, 0.0, NULL);
        (void)candidate(g, g->found ? g->lambda_best : 0.0, 0);
        return;
    }
    const double Tx = F_lo - g->F_sum, Ty = F_hi - g->F_sum;
    if (Tx > g->ftol || Ty < -g->ftol)
        return; /* the structure cannot carry F_sum */
    if (Tx >= 0.0 || Ty <= 0.0) { /* every wheel at an end: any lambda beyond it fits */
        others_force(g, Tx >= 0.0 ? lam_a : lam_b, NULL);
        (void)candidate(g, Tx >= 0.0 ? lam_a : lam_b, 0);
        return;
    }
    /* safeguarded Newton in y = asinh(lambda / sigma) (roots.h), sigma a thousandth of the
     * smallest m_i(0): like ln lambda where lambda is well above sigma (T is then close to
     * linear in y, as the slips are in ln lambda), and its bisections halve a bracket that
     * spans decades, or both signs, geometrically */
    const double sigma = g->lam_scale;
    vds_root_opts ro = g->c->roots;
    ro.tol_x_abs = 0.0;
    ro.tol_x_rel = 1e-16; /* relative in y: lambda itself to about one ulp */
    ro.tol_f = 0.25 * g->ftol;
    vds_root r;
    vds_root_set(&r, VDS_ROOT_NEWTON, asinh(fmax(lam_a, -1e300) / sigma), Tx,
                 asinh(fmin(lam_b, 1e300) / sigma), Ty, &ro);
    /* from the incumbent's multiplier, else the last solve's (lam_start), else the middle */
    const double lam_0 = g->found ? g->lambda_best : g->lam_start;
    double lam = lam_0 > lam_a && lam_0 < lam_b ? lam_0 : sigma * sinh(vds_root_next(&r));
    for (;;) {
        double dT;
        const double T = others_force(g, lam, &dT) - g->F_sum; /* the slips at lam into g->s */
        const double yv = asinh(lam / sigma);
        vds_root_take(&r, yv, T, dT * sigma * cosh(yv));
        const vds_root_outcome out = vds_root_test(&r);
        if (out == VDS_ROOT_CAP)
            g->c->capped = 1;
        if (out != VDS_ROOT_CONTINUE)
            break;
        lam = sigma * sinh(vds_root_next(&r));
    }
    if (candidate(g, lam, 1) || !(r.fa < 0.0 && r.fb > 0.0))
        return;
    /* y's resolution is coarser than lambda's (at y = 8.5 one ulp of y is 8 ulps of lambda):
     * where the force sum rises steeply in lambda (1.25e10 N per unit on a traced problem,
     * 2.7e-9 N per ulp of y) the bracket in y closed with neither end meeting the balance.
     * Bisection in lambda itself, between the bracket's ends, until a point meets it (the
     * bracket left is a few ulps of y wide, which four or five halvings close; at most
     * SKID_POLISH_STEPS) */
    if (rising_bisect(g, sigma * sinh(r.a), sigma * sinh(r.b)))
        return;
    /* The bracket closed to neighbouring doubles of lambda with neither meeting the balance:
     * the force sum too steep in lambda for any double (measured: -2.1e-8 and +1.9e-8 N at
     * neighbouring multipliers, a braking wheel 3.7e-5 above the flat end of its rising piece,
     * family 2's 160548, whose answer was 4.6e-6 below NLopt's). Solved instead in the slip of
     * the wheel it is steepest in (the largest dF / dm), lambda = m(s) there, the others'
     * responses at it: the sum rises with that slip, by its own force and by the others' at a
     * rising lambda. Bisection over the wheel's piece until a point meets the balance (at
     * most SKID_POLISH_STEPS halvings) */
    size_t i_s = g->n;
    double steepest = 0.0;
    for (size_t i = 0; i < g->n; ++i) {
        const piece *o = g->on[i];
        if (!(g->s[i] > o->a && g->s[i] < o->b))
            continue;
        double dm, dF;
        marginal(g, i, g->s[i], &dm);
        force(g, i, g->s[i], &dF);
        if (dm > 0.0 && dF / dm > steepest) {
            steepest = dF / dm;
            i_s = i;
        }
    }
    if (i_s == g->n)
        return;
    g->j = (int)i_s; /* rising_point's variable, which others_force skips */
    (void)rising_bisect(g, g->on[i_s]->a, g->on[i_s]->b);
    g->j = -1;
}

/* Structure with wheel j on falling piece fp: every root of
 * T(s_j) = F_j(s_j) + others(m_j(s_j)) = F_sum in [fp.a, fp.b] by branch and bound. An interval
 * keeps the forces F_j and the others' force O at its ends, the others' cost P there, and
 * whether each end was taken as a candidate (bx, by: candidate()'s own balance test). */
typedef struct {
    double x, y, Fx, Fy, Ox, Oy, Px, Py;
    int bx, by;
} bb_interval;

/* F_j(s_j), the others' force at lambda = m_j(s_j) and their cost; returns lambda. */
static double falling_point(global_ctx *g, double s_j, double *F_j, double *O, double *P)
{
    const size_t j = (size_t)g->j;
    double dm;
    const double lambda = marginal(g, j, s_j, &dm);
    *F_j = force(g, j, s_j, NULL);
    *O = others_force(g, lambda, NULL);
    double cost_others = 0.0;
    for (size_t i = 0; P && i < g->n; ++i)
        if (i != j)
            cost_others += cost(g, i, g->s[i]);
    if (P)
        *P = cost_others;
    return lambda;
}

/* The point s_j of the falling wheel just evaluated by falling_point (the others' slips in g->s,
 * multiplier lambda, force sum T) as a candidate, if it meets the force balance; returns 1 if it
 * was taken (candidate()'s test, whose sum in wheel order can round to the other side of ftol
 * than T's). */
static int balanced_candidate(global_ctx *g, double s_j, double lambda, double T)
{
    if (!(fabs(T - g->F_sum) <= g->ftol))
        return 0;
    g->s[g->j] = s_j;
    return candidate(g, lambda, 1);
}

static void falling_candidate(global_ctx *g, double s_j)
{
    double F_j, O;
    const double lambda = falling_point(g, s_j, &F_j, &O, NULL);
    g->s[g->j] = s_j;
    (void)candidate(g, lambda, 1);
}

/* The root of T(s_j) - F_sum in [x, y] (values hx, hy of opposite signs) by regula falsi to the
 * force tolerance (roots.h). */
static double falling_root(global_ctx *g, double x, double hx, double y, double hy)
{
    vds_root_opts ro = g->c->roots;
    ro.tol_f = 0.25 * g->ftol;
    ro.tol_x_abs = 0.0;
    ro.tol_x_rel = 1e-16;
    vds_root r;
    vds_root_set(&r, VDS_ROOT_ILLINOIS, x, hx, y, hy, &ro);
    for (;;) {
        const double s = vds_root_next(&r);
        double F_j, O;
        falling_point(g, s, &F_j, &O, NULL);
        vds_root_take(&r, s, F_j + O - g->F_sum, 0.0);
        const vds_root_outcome out = vds_root_test(&r);
        if (out == VDS_ROOT_CAP)
            g->c->capped = 1;
        if (out != VDS_ROOT_CONTINUE)
            break;
    }
    return vds_root_x(&r);
}

static void solve_falling(global_ctx *g, const piece *fp)
{
    bb_interval st[BB_STACK];
    int top = 0;
    bb_interval w = {fp->a, fp->b, 0, 0, 0, 0, 0, 0, 0, 0};
    ++g->structures;
    const double c0 = g->F_sum, tol = g->ftol;
    /* falling pieces exist for ratio-sum and mean-speed only (wheel_breaks: power's marginal cost
     * rises everywhere), whose every phi_i rises with s_i: the cost of the falling wheel and that
     * of the others are each monotone along an interval, and their smallest end values bound the
     * structure's cost there. Every point evaluated that meets the force balance is a
     * candidate, once */
    const size_t j = (size_t)g->j;
    const double lam_x = falling_point(g, w.x, &w.Fx, &w.Ox, &w.Px);
    w.bx = balanced_candidate(g, w.x, lam_x, w.Fx + w.Ox);
    const double lam_y = falling_point(g, w.y, &w.Fy, &w.Oy, &w.Py);
    w.by = balanced_candidate(g, w.y, lam_y, w.Fy + w.Oy);
    st[top++] = w;
    int examined = 0;
    for (; top > 0 && examined < SKID_BB_INTERVALS; ++examined) {
        const bb_interval v = st[--top];
        /* F_j rises and the others' force falls with s_j: T is enclosed by these */
        if (v.Fx + v.Oy > c0 + tol || v.Fy + v.Ox < c0 - tol)
            continue;
        if (g->found &&
            fmin(cost(g, j, v.x), cost(g, j, v.y)) + fmin(v.Px, v.Py) >=
                g->best - 1e-13 * (fabs(g->best) + 1.0))
            continue; /* nothing in the interval beats the incumbent */
        const double hx = v.Fx + v.Ox - c0, hy = v.Fy + v.Oy - c0;
        if ((v.Fy + v.Ox) - (v.Fx + v.Oy) <= 0.5 * tol && !(v.bx && v.by))
            /* a flat stretch (a wheel on the saturated tail of its law): T varies by at most
             * tol / 2 over the interval and an end was no candidate, missing the balance by more
             * than tol (to rounding: candidate() sums the forces in wheel order, T otherwise, and
             * the two can fall on either side of tol; keyed on T alone, such a stretch was split
             * to the resolution until the interval budget ran out), so every point inside
             * misses it by more than tol / 2: nothing here to find. With both ends candidates it
             * is split like any other interval: its balanced points become candidates as they
             * are evaluated and the monotone bound above prunes it */
            continue;
        if (v.y - v.x <= 1e-13 * (1.0 + fabs(v.x)) || top + 2 > BB_STACK) {
            if (hx * hy < 0.0) /* a root inside */
                falling_candidate(g, falling_root(g, v.x, hx, v.y, hy));
            else
                falling_candidate(g, fabs(hx) <= fabs(hy) ? v.x : v.y);
            continue;
        }
        const double m = 0.5 * (v.x + v.y);
        bb_interval left = {v.x, m, v.Fx, 0, v.Ox, 0, v.Px, 0, v.bx, 0};
        bb_interval right = {m, v.y, 0, v.Fy, 0, v.Oy, 0, v.Py, 0, v.by};
        const double lam_m = falling_point(g, m, &left.Fy, &left.Oy, &left.Py);
        left.by = balanced_candidate(g, m, lam_m, left.Fy + left.Oy);
        right.Fx = left.Fy;
        right.Ox = left.Oy;
        right.Px = left.Py;
        right.bx = left.by;
        st[top++] = right;
        st[top++] = left;
    }
    if (top > 0)
        g->c->budget_reached = 1; /* intervals left unexamined: not certified */
}

/* Lagrangian bounds of every option at lambda = lambda_best (fact 3 above). */
static void bound_table(global_ctx *g)
{
    const double lam = g->lambda_best;
    for (size_t i = 0; i < g->n; ++i) {
        g->L_any[i] = HUGE_VAL;
        for (int o = 0; o < g->n_rise[i]; ++o) {
            const double s = response(g, i, &g->rise[i][o], lam); /* convex: the minimum */
            g->L_rise[i][o] = cost(g, i, s) - lam * force(g, i, s, NULL);
            g->L_any[i] = fmin(g->L_any[i], g->L_rise[i][o]);
        }
        for (int o = 0; o < g->n_fall[i]; ++o) { /* concave: the smaller end */
            const piece *f = &g->fall[i][o];
            g->L_fall[i][o] =
                fmin(cost(g, i, f->a) - lam * f->Fa, cost(g, i, f->b) - lam * f->Fb);
            g->L_any[i] = fmin(g->L_any[i], g->L_fall[i][o]);
        }
    }
    g->L_tail[g->n] = 0.0;
    for (size_t i = g->n; i-- > 0;)
        g->L_tail[i] = g->L_tail[i + 1] + g->L_any[i];
}

/* Can a structure completing the choices of wheels < i beat the incumbent? The bound is
 * evaluated at one multiplier for all wheels, as weak duality requires (the chosen options'
 * bounds for the wheels < i, the smallest of each wheel's options from i on). */
static int may_improve(const global_ctx *g, size_t i)
{
    if (!g->found)
        return 1;
    double L = g->lambda_best * g->F_sum + g->L_tail[i];
    for (size_t q = 0; q < i; ++q)
        L += (int)q == g->j ? g->L_fall[q][g->choice[q]] : g->L_rise[q][g->choice[q]];
    return L < g->best - 1e-13 * (fabs(g->best) + 1.0);
}

static void enumerate(global_ctx *g, size_t i, double F_lo, double F_hi)
{
    if (!may_improve(g, i))
        return;
    if (g->structures >= SKID_STRUCTURES) {
        g->c->budget_reached = 1; /* structures left unexamined: not certified */
        return;
    }
    /* the wheels from i on, on any of their options, cannot balance F_sum */
    if (F_lo + g->F_lo_tail[i] > g->F_sum + g->ftol || F_hi + g->F_hi_tail[i] < g->F_sum - g->ftol)
        return;
    if (i == g->n) {
        const int found_before = g->found;
        const double best_before = g->best;
        if (g->j < 0)
            solve_rising(g, F_lo, F_hi);
        else
            solve_falling(g, g->on[g->j]);
        if (g->found && (!found_before || g->best < best_before))
            bound_table(g);
        return;
    }
    for (int o = 0; o < g->n_rise[i]; ++o) {
        const piece *p = &g->rise[i][o];
        g->on[i] = p;
        g->choice[i] = o;
        enumerate(g, i + 1, F_lo + p->Fa, F_hi + p->Fb);
    }
    if (g->j >= 0)
        return;
    for (int o = 0; o < g->n_fall[i]; ++o) {
        const piece *p = &g->fall[i][o];
        g->on[i] = p;
        g->choice[i] = o;
        g->j = (int)i;
        enumerate(g, i + 1, F_lo + p->Fa, F_hi + p->Fb);
        g->j = -1;
    }
}

/* The structure that holds the slips s0 (the previous optimum), solved before the enumeration
 * so that its pruning starts from a good incumbent: each wheel on the option whose interval
 * holds its slip (the nearest one otherwise); at most one on a falling piece. */
static void solve_seed(global_ctx *g, const double *s0)
{
    g->j = -1;
    double F_lo = 0.0, F_hi = 0.0;
    for (size_t i = 0; i < g->n; ++i) {
        double d_best = HUGE_VAL;
        for (int o = 0; o < g->n_rise[i]; ++o) {
            const piece *p = &g->rise[i][o];
            const double d = fmax(p->a - s0[i], s0[i] - p->b);
            if (d < d_best) {
                d_best = d;
                g->on[i] = p;
                g->choice[i] = o;
            }
        }
        for (int o = 0; g->j < 0 && o < g->n_fall[i]; ++o) {
            const piece *p = &g->fall[i][o];
            if (s0[i] > p->a && s0[i] < p->b && d_best > 0.0) {
                g->on[i] = p;
                g->choice[i] = o;
                g->j = (int)i;
            }
        }
        F_lo += g->on[i]->Fa;
        F_hi += g->on[i]->Fb;
    }
    if (g->j < 0)
        solve_rising(g, F_lo, F_hi);
    else
        solve_falling(g, g->on[g->j]);
    g->j = -1;
    if (g->found)
        bound_table(g);
}

/* Global minimum of sum phi over the current bounds c->lo, c->hi with sum F = F_sum; the
 * minimizer into c->s, its multiplier into *lambda (c->unique_mu: whether it is unique). */
static vds_status global_inner(opt_ctx *c, double *lambda)
{
    /* not memset: the context is 12.6 kB, and zeroing it took 8.6 % of mean-speed's skid
     * instructions; every field is written before it is read (the incumbent's and the bound
     * table's once found, the responses' once pr_ok is set), but for these */
    global_ctx g;
    g.found = 0;
    g.structures = 0;
    g.best = g.lambda_best = 0.0;
    g.unique_best = 0;
    g.F_lo_tail[c->n] = g.F_hi_tail[c->n] = 0.0;
    memset(g.pr_ok, 0, sizeof g.pr_ok);
    g.c = c;
    g.n = c->n;
    g.F_sum = c->veh->F_sum_N;
    g.ftol = c->ftol_N;
    g.j = -1;
    law_breaks(c);
    for (size_t i = 0; i < c->n; ++i) {
        if (!wheel_options(&g, i))
            return VDS_INFEASIBLE;
        g.s[i] = fmin(fmax(c->s[i], c->lo[i]), c->hi[i]);
    }
    g.lam_start = c->have_mu ? exp(c->mu) : NAN;
    g.lambda_ln = NAN; /* no log taken yet */
    g.lam_scale = HUGE_VAL;
    for (size_t i = 0; i < c->n; ++i)
        g.lam_scale = fmin(g.lam_scale, 1e-3 * exp(c->w[i].log_m0));
    for (size_t i = c->n; i-- > 0;) { /* the wheels' force ranges, from each wheel on */
        double F_lo = HUGE_VAL, F_hi = -HUGE_VAL;
        for (int o = 0; o < g.n_rise[i]; ++o) {
            F_lo = fmin(F_lo, g.rise[i][o].Fa);
            F_hi = fmax(F_hi, g.rise[i][o].Fb);
        }
        for (int o = 0; o < g.n_fall[i]; ++o) {
            F_lo = fmin(F_lo, g.fall[i][o].Fa);
            F_hi = fmax(F_hi, g.fall[i][o].Fb);
        }
        g.F_lo_tail[i] = g.F_lo_tail[i + 1] + F_lo;
        g.F_hi_tail[i] = g.F_hi_tail[i + 1] + F_hi;
    }
    if (c->have_seed)
        solve_seed(&g, c->s_seed);
    enumerate(&g, 0, 0.0, 0.0);
    if (!g.found)
        return VDS_INFEASIBLE;
    memcpy(c->s, g.s_best, c->n * sizeof c->s[0]);
    memcpy(c->s_seed, g.s_best, c->n * sizeof c->s[0]); /* the next probe's incumbent */
    c->have_seed = 1;
    c->mu = g.lambda_best > 0.0 ? log(g.lambda_best) : -HUGE_VAL;
    c->have_mu = g.lambda_best > 0.0;
    c->unique_mu = g.unique_best;
    *lambda = g.lambda_best;
    return VDS_OK;
}

/* The fastest speed probed where psi <= 0 and the solution there: the answer, taken without a
 * new solve (whose rounding could fall on the other side of psi = 0). */
typedef struct {
    double V, mu;
    int have_mu;
    double s[VDS_MAX_WHEELS];
} skid_fit;

/* psi(V) with the global inner minimum (HUGE_VAL where the inner problem is infeasible) and its
 * slope d psi / d ln V into *slope (0 where the multiplier is not unique); a point that fits and
 * is faster than fit->V replaces it. */
static double psi(opt_ctx *c, double V, skid_fit *fit, double *slope)
{
    *slope = 0.0;
    opt_bounds_at_speed(c, V, 1);
    double lambda;
    if (global_inner(c, &lambda) != VDS_OK)
        return HUGE_VAL;
    const double f = c->p->norm == VDS_NORM_NONE ? 0.0 : opt_budget_gap(c, V);
    if (c->unique_mu && c->p->norm != VDS_NORM_NONE)
        *slope = opt_psi_slope(c, V, lambda, 1);
    if (f <= 0.0 && V > fit->V) {
        fit->V = V;
        fit->mu = c->mu;
        fit->have_mu = c->have_mu;
        memcpy(fit->s, c->s, c->n * sizeof c->s[0]);
    }
    return f;
}

/* The force balance of a vertex at t = ln V: every wheel at the bound at_hi names (its upper one
 * if set, else its lower one), sum F - F_sum, and its slope in t into *dG. */
static double vertex_gap(opt_ctx *c, double t, const int *at_hi, double *dG)
{
    opt_bounds_at_speed(c, exp(t), 1);
    double G = -c->veh->F_sum_N, d = 0.0;
    for (size_t i = 0; i < c->n; ++i) {
        double dF;
        G += opt_force(c, i, at_hi[i] ? c->hi[i] : c->lo[i], &dF);
        d += dF * (at_hi[i] ? c->dhi[i] : c->dlo[i]);
    }
    *dG = d;
    return G;
}

/* After SKID_VERTEX_AFTER bracketed probes that did not close the bracket [r->a, r->b]: the
 * answer sitting where psi leaps. Measured (ratio-sum, n = 4 and 8): the braking wheels at u_max
 * on the saturated tail of the law, a driving wheel free below its upper bound that it reaches
 * as V rises; a little above the speed where the vertex (every wheel at its nearer bound)
 * balances F_sum a braking wheel must climb the tail, whose force varies there below the
 * double's resolution, psi leaps over the budget, and the search bisected toward the leap:
 * 20-40 probes of the global solve. The vertex's force balance (the fastest fitting probe's
 * wheels each at its nearer bound) is a 1-D Newton solve on the bounds alone (n law evaluations
 * per step; capped at max_iter, where it just ends: only global probes enter the bracket).
 * Global probes 0.45 tolerance below and above that speed are taken into r. Measured on the six
 * benchmark courses (632 such steps, n = 4 and 8): the lower one always fitted and the upper
 * one fitted too on all but one (the leap lies a little above the balance: about 4e-10 in ln V
 * on a traced step); the saving is the bracket's fitting end moved up to the balance speed,
 * from where the search goes on. (Tried: the upper probe first, the lower only where it does
 * not fit, and only where a braking wheel sits on the tail: no better.) The answer is always a
 * global probe. Returns the balance t_v (NaN where there is none in the bracket), above which
 * the search steps in ln(t - t_v), and into *t_end where the vertex misses the balance by ftol
 * (NaN if not found): the end of the plateau where psi can stay at the vertex's own value,
 * the far search's first probe (opt_skid_solve). */
static double vertex_event(opt_ctx *c, vds_root *r, skid_fit *fit, double tol, double *t_end)
{
    *t_end = NAN;
    const double t_fit = log(fit->V);
    if (!(t_fit >= r->a && t_fit < r->b))
        return NAN;
    int at_hi[VDS_MAX_WHEELS];
    opt_bounds_at_speed(c, fit->V, 1);
    for (size_t i = 0; i < c->n; ++i)
        at_hi[i] = fabs(fit->s[i] - c->hi[i]) < fabs(fit->s[i] - c->lo[i]);
    double d_a, d_b, d;
    const double G_a = vertex_gap(c, t_fit, at_hi, &d_a), G_b = vertex_gap(c, r->b, at_hi, &d_b);
    if (!(G_a >= 0.0 && G_b < 0.0))
        return NAN; /* no balance of that vertex in the bracket */
    vds_root_opts ro = c->roots;
    ro.tol_x_abs = 0.25 * tol;
    ro.tol_x_rel = 0.0;
    ro.tol_f = c->ftol_N;
    vds_root v;
    vds_root_set(&v, VDS_ROOT_NEWTON, t_fit, G_a, r->b, G_b, &ro);
    vds_root_take(&v, t_fit, G_a, d_a);
    while (vds_root_test(&v) == VDS_ROOT_CONTINUE) {
        const double t = vds_root_next(&v);
        /* the slope d after the call that sets it (as arguments of one call the two were
         * evaluated in an unspecified order: d, read first, was the previous point's slope, or
         * indeterminate the first time, and the answer depended on the compiler's choice) */
        const double G = vertex_gap(c, t, at_hi, &d);
        vds_root_take(&v, t, G, d);
    }
    const double t_v = vds_root_x(&v);
    /* where the vertex misses the balance by ftol: up to there it still meets it (to ftol) and
     * psi can stay at the vertex's own value, a plateau; Newton's steps on G + ftol from t_v
     * (G falls with t; at most 4, each n law evaluations) */
    double t_e = t_v;
    for (int it = 0; it < 4; ++it) {
        const double G_e = vertex_gap(c, t_e, at_hi, &d) + c->ftol_N;
        if (!(G_e > 0.0) || !(d < 0.0))
            break;
        t_e -= G_e / d;
    }
    if (t_e > t_v && t_e < r->b)
        *t_end = t_e;
    const double t_below = t_v - 0.45 * tol, t_above = t_v + 0.45 * tol; /* within tol apart */
    if (t_below > r->a && t_below < r->b) {
        const double f = psi(c, exp(t_below), fit, &d);
        vds_root_take(r, t_below, f <= 0.0 ? f - 1e-300 : f, d); /* fitting: negative */
    }
    if (t_above > r->a && t_above < r->b) {
        const double f = psi(c, exp(t_above), fit, &d);
        vds_root_take(r, t_above, f <= 0.0 ? f - 1e-300 : f, d);
    }
    return t_v;
}

/* 1 where the speed search's next probe is a far one (opt_skid_solve): roots.h's test (its
 * outcome out) ends it by a Newton step below the tolerance although psi is not small and the
 * bracket is wider than SKID_BRACKET_TOLS tolerances (a psi that leaps, or rises steeply, at the
 * last point: its slope says nothing of the distance to the root), or psi stalled on a plateau
 * (stalled) and the search goes on in such a bracket. */
static int far_from_root(const vds_root *r, vds_root_outcome out, double tol, int stalled)
{
    const double mid = 0.5 * (r->a + r->b);
    if (!(r->b - r->a > SKID_BRACKET_TOLS * tol))
        return 0;
    if (stalled && out == VDS_ROOT_CONTINUE)
        return 1;
    return out == VDS_ROOT_CONVERGED && r->have_x && r->fx != 0.0 &&
           fabs(r->fx) > SKID_PSI_NOISE && mid > r->a && mid < r->b;
}

/* psi at an end V_end of the admissible speeds, stepped inside it while psi is not finite (by
 * 1e-15 relative, doubling, at most OPT_EDGE_STEPS times; inward +1 at the lower end, -1 at the
 * upper): an end is exact to rounding, and a power cap's slip there to its own (its Newton
 * iteration starts from the last cap's), so that the inner box can come out crossed by an ulp
 * where the margins held. *V_used (if not NULL): the speed of the last probe. */
static double psi_inside_end(opt_ctx *c, double V_end, double inward, skid_fit *fit, double *d,
                             double *V_used)
{
    double V = V_end, f = psi(c, V, fit, d);
    for (int it = 0; !isfinite(f) && it < OPT_EDGE_STEPS; ++it) {
        V = V_end * (1.0 + inward * 1e-15 * (double)(1 << (it < 30 ? it : 30)));
        f = psi(c, V, fit, d);
    }
    if (V_used)
        *V_used = V;
    return f;
}

/* The top of a run of fitting speeds: from a fitting start (the hint, when it fits; else down
 * from it, or from the top, to the slowest admissible speed, V_low), up to the first speed that
 * does not fit, into fit (which keeps the fastest fitting point of every call); VDS_INFEASIBLE
 * where no speed down to V_low fits. */
static vds_status skid_search(opt_ctx *c, double V_hint, double V_low, double V_high,
                              skid_fit *fit)
{
    double d;
    /* The top of the run of fitting speeds (for ratio-sum and mean-speed the one run: the
     * header; for power the caller looks above it). From a fitting start (the no-skid
     * optimum's speed, or the top speed when that optimum sits at it; else down from there to
     * the slowest admissible speed), up to a probe that does not fit: Newton's step on psi
     * (its slope by the envelope theorem, opt_psi_slope) aimed SKID_OVERSHOOT beyond the root,
     * so that it lands above it, plus one tolerance, so that one probe decides when skidding
     * does not pay and the start's psi is within about a tolerance of 0; without a slope,
     * steps of SKID_WIDTH in ln V, 4x wider each time. Then safeguarded Newton in the bracket,
     * Illinois where a step is not safe (roots.h). Every loop is capped (OPT_EDGE_STEPS probes;
     * reaching it is reported as a capped solve). */
    const double tol = fmax(c->p->tol_rel, OPT_SPEED_TOL);
    const double t_top = log(V_high), t_low = log(V_low);
    double t_a = t_low, f_a, d_a = 0.0, t_b = HUGE_VAL, f_b = HUGE_VAL, d_b = 0.0;
    const int hinted = V_hint > V_low;
    const double V_start = fmin(V_hint, V_high);
    if (!hinted || (f_a = psi(c, V_start, fit, &d_a)) > 0.0) {
        /* no hint, or it does not fit (by the inner solve's noise, typically): down from it
         * (one tolerance, then SKID_WIDTH, 4x wider each time) to the slowest admissible speed */
        t_b = hinted ? log(V_start) : HUGE_VAL;
        f_b = hinted ? f_a : HUGE_VAL;
        d_b = d_a;
        double w = tol;
        for (int k = 0;; ++k, w = w < SKID_WIDTH ? SKID_WIDTH : 4.0 * w) {
            const double t = hinted && t_b - w > t_low && k < OPT_EDGE_STEPS ? t_b - w : t_low;
            f_a = t == t_low ? psi_inside_end(c, V_low, 1.0, fit, &d_a, NULL)
                             : psi(c, exp(t), fit, &d_a);
            if (f_a <= 0.0) {
                t_a = t;
                break;
            }
            if (t == t_low)
                return VDS_INFEASIBLE; /* over the budget at the slowest admissible speed */
            t_b = t;
            f_b = f_a;
            d_b = d_a;
        }
    } else {
        t_a = log(V_start);
        if (V_start == V_high) /* the top fits */
            t_b = -HUGE_VAL; /* no search */
    }
    double step = SKID_WIDTH / 4.0;
    for (int k = 0; t_b == HUGE_VAL; ++k) { /* up from t_a until a probe does not fit */
        if (k >= OPT_EDGE_STEPS) {
            c->capped = 1;
            break;
        }
        double t;
        if (d_a > 0.0) { /* Newton's step, beyond the root */
            t = t_a + (1.0 + SKID_OVERSHOOT) * (-f_a / d_a) + tol;
        } else {
            step *= 4.0;
            t = t_a + step;
        }
        const int top = t >= t_top;
        const double f = psi(c, top ? V_high : exp(t), fit, &d);
        if (f <= 0.0) {
            t_a = top ? t_top : t;
            f_a = f;
            d_a = d;
            if (top)
                break;
        } else {
            t_b = top ? t_top : t;
            f_b = f;
            d_b = d;
        }
    }
    if (t_b < HUGE_VAL && t_b > -HUGE_VAL && t_b - t_a > SKID_BRACKET_TOLS * tol) {
        /* (else bracketed to the tolerance, or the top fits) */
        vds_root_opts ro = c->roots;
        ro.tol_x_abs = tol; /* near its root psi is the inner solve's noise */
        ro.tol_x_rel = 0.0;
        vds_root r;
        /* fitting points (psi <= 0) are negative values, never zero (psi = 0 ends the search) */
        vds_root_set(&r, VDS_ROOT_NEWTON_ILLINOIS, t_a, f_a - 1e-300, t_b, f_b, &ro);
        const int from_b = fabs(f_b) < fabs(f_a) && d_b > 0.0;
        if (from_b || d_a > 0.0) /* Newton's step from an end with a slope, the closer one */
            vds_root_take(&r, from_b ? t_b : t_a, from_b ? f_b : f_a - 1e-300, from_b ? d_b : d_a);
        double t_v = NAN; /* the vertex's balance (vertex_event), once found */
        int log_steps = 0, vertex_tried = 0, far_steps = 0, stalled = 0;
        double t_end = NAN; /* the end of the vertex's plateau (vertex_event), once found */
        for (int k = 0;; ++k) {
            /* (not where the search has converged: Newton's steps from above came to psi =
             * 2.2e-16 there on a traced problem, family 1's 127270; the vertex's probes far
             * below then gave the bracket a new fitting end, and Illinois crept up from it, each
             * probe halving the distance, the retained end's psi halved too: 38 probes, 20x the
             * work; the step down after the loop finds the fitting point in one or two) */
            vds_root_outcome out = vds_root_test(&r);
            if (k == SKID_VERTEX_AFTER && fit->V > 0.0 && !vertex_tried &&
                out == VDS_ROOT_CONTINUE) {
                t_v = vertex_event(c, &r, fit, tol, &t_end);
                vertex_tried = 1;
                out = vds_root_test(&r);
            }
            /* a Newton step below the tolerance ends roots.h's solve; here not while psi is
             * far from 0 in a wide bracket. Where a structure ends at a vertex's balance psi's
             * slope there can be 1e14-1e24 with psi = -0.05 or -0.24: psi may leap over the
             * budget right above it (the vertex is the answer) or still fit there, crossing 0
             * a percent above (measured: the search stopped at the vertex, eta 0.36 % low).
             * The vertex's own balance decides which (vertex_event, which probes both sides of
             * it); where it does not close the bracket, a probe just past the end of the
             * vertex's plateau (where the vertex misses the balance by ftol: 1.5e-12 in ln V
             * above its balance on a traced step), then probes 2 SKID_BRACKET_TOLS tolerances
             * above the fitting end, 8x farther each time up to the bracket's middle (psi leaps
             * just above a vertex: measured 9e-13 in ln V above it, where bisections took 16
             * probes), until a leap is bracketed to SKID_LEAP_TOLS tolerances (the answer then
             * within 3.2e-12 in ln V of it) or psi is smooth there again */
            /* (or psi stalled on a plateau, below: probed the same way) */
            int far = far_from_root(&r, out, tol, stalled);
            if (far && !vertex_tried && fit->V > 0.0) {
                t_v = vertex_event(c, &r, fit, tol, &t_end);
                vertex_tried = 1;
                out = vds_root_test(&r);
                far = far_from_root(&r, out, tol, stalled);
            }
            if (far)
                out = VDS_ROOT_CONTINUE;
            if (out == VDS_ROOT_CAP)
                c->capped = 1;
            if (out != VDS_ROOT_CONTINUE)
                break;
            double t = vds_root_next(&r);
            if (far) {
                /* the first probe just past the vertex's plateau where it is known */
                const double t_plateau = t_end + SKID_BRACKET_TOLS * tol;
                const double t_near =
                    far_steps == 0 && t_plateau > r.a && t_plateau < r.b
                        ? t_plateau
                        : r.a + 2.0 * SKID_BRACKET_TOLS * tol * pow(8.0, (double)far_steps);
                ++far_steps;
                t = r.fa < 0.0 && t_near < 0.5 * (r.a + r.b) ? t_near : 0.5 * (r.a + r.b);
            }
            const double f_before = r.fx;
            int newton = r.have_x && r.dfx != 0.0 && t == r.x - r.fx / r.dfx;
            /* above the vertex's balance t_v psi rises like a logarithm of the distance to it
             * (traced: over distances 5e-3 to 1.5e-9 in ln V, psi about 0.017 per decade), where
             * Newton's steps in t fall short one after the other (each slope 10-30x the last):
             * Newton's step in x = ln(t - t_v) instead, from the last point, where it stays
             * inside the bracket (at most SKID_LOG_STEPS; roots.h's step otherwise) */
            if (!far && isfinite(t_v) && r.x > t_v && r.dfx > 0.0 && log_steps < SKID_LOG_STEPS) {
                const double e = r.x - t_v, t_log = t_v + e * exp(-r.fx / (r.dfx * e));
                if (t_log > r.a && t_log < r.b) {
                    t = t_log;
                    newton = 1; /* Newton's, in x */
                    ++log_steps;
                }
            }
            const double h_up = t - r.a; /* the step up from the fitting end */
            const double f = psi(c, exp(t), fit, &d);
            if (f == 0.0)
                break; /* the root itself (it fits: the answer) */
            vds_root_take(&r, t, f < 0.0 ? f - 1e-300 : f, d);
            if (far && r.b - r.a <= SKID_LEAP_TOLS * tol)
                break; /* psi's leap bracketed to SKID_LEAP_TOLS tolerances: the fitting end */
            /* psi stalled: a step of at most SKID_LEAP_TOLS tolerances up from the fitting end
             * (Newton's or a far probe) fitted again with psi moved by at most a thousandth.
             * Measured (step 294 of the benchmark's skid course 4, n = 8): psi at -1.55e-6 on
             * a plateau 6 tolerances wide below a leap, its slope 1.4e7 from the envelope
             * theorem, so that each Newton step went up about one tolerance, psi unchanged:
             * five such probes, then roots.h's bisection from the bracket's middle, six more.
             * The next probes are the far ones (geometric from the fitting end), which bracket
             * the leap to SKID_LEAP_TOLS tolerances in two */
            stalled = (newton || far) && f < 0.0 && f_before < 0.0 &&
                      fabs(f - f_before) <= 1e-3 * fabs(f_before) && h_up <= SKID_LEAP_TOLS * tol;
            /* psi at the global solve's resolution: a Newton step that left psi small and more
             * than half as large (a smooth psi falls quadratically there), of the same sign, or
             * of the other sign in a bracket of at most SKID_LEAP_TOLS tolerances (psi jumped
             * across 0 by more than Newton's step could: the answer then within 32 tolerances
             * of the jump in ln V, 3.2e-12 at the default tol_rel, as for a leap). Measured:
             * where a braking wheel climbs the saturated tail, psi is a staircase of about 4e-7
             * over 1e-13 in ln V, and the search bisected it (about 13 probes of the global
             * solve); at the answer of step 290 of course 4 (n = 8) the last five probes,
             * within 7.2e-13 in ln V, found psi at only two values, 6.7e-11 and -1.1e-10 (a
             * staircase again), while the bracket was halved to 1.5 tolerances: four of them
             * after one of the other sign. The fastest fitting probe is the answer */
            if (newton && fabs(f) <= SKID_PSI_NOISE && fabs(f) > 0.5 * fabs(f_before) &&
                ((f > 0.0) == (f_before > 0.0) || r.b - r.a <= SKID_LEAP_TOLS * tol))
                break;
        }
        /* Newton converges from one side, often from above (every probe just over the
         * budget): step down from its root by its own error, 10x more each time, until a
         * point fits */
        double delta = fmax(r.dfx > 0.0 && r.fx > 0.0 ? 2.0 * r.fx / r.dfx : 0.0, tol);
        for (int k = 0; k < OPT_EDGE_STEPS && log(fit->V) < r.x - SKID_BRACKET_TOLS * tol &&
                        r.x - delta > log(fit->V);
             ++k, delta *= 10.0)
            if (psi(c, exp(r.x - delta), fit, &d) <= 0.0)
                break;
    }
    return fit->V > 0.0 ? VDS_OK : VDS_INFEASIBLE;
}

/* Power: a lower bound of the least wheel power sum P_i over the speeds [V_a, V_b]. At a speed V
 * the power is V phi(s) (phi_i = F_i / (1 - s_i) depends on the slip alone), and the bounds on
 * each slip fall as V rises (speed.c): the lower one is least at V_b, the upper one (with the
 * power cap, phi_i <= P_max,i / V) greatest at V_a. So the inner problem on the box
 * [lo(V_b), hi(V_a)] holds every speed's in [V_a, V_b], and its least sum phi, Phi, bounds
 * theirs from below: sum P_i >= V Phi >= min(V_a Phi, V_b Phi). HUGE_VAL where that box holds
 * no balanced point (then none of the speeds has one). The bound tends to the least power at V
 * as the interval shrinks to V. */
static double power_floor(opt_ctx *c, double V_a, double V_b)
{
    double lo[VDS_MAX_WHEELS];
    opt_bounds_at_speed(c, V_b, 1);
    memcpy(lo, c->lo, c->n * sizeof lo[0]);
    opt_bounds_at_speed(c, V_a, 1);
    memcpy(c->lo, lo, c->n * sizeof lo[0]);
    double lambda;
    if (global_inner(c, &lambda) != VDS_OK) {
        /* no balanced point: a proof only where the force sums at the box's ends miss F_sum
         * (the review found the inner solve calling a balancing box infeasible, at 1.9e7 m/s),
         * else no bound */
        double F_lo = 0.0, F_hi = 0.0;
        int empty = 0;
        for (size_t i = 0; i < c->n; ++i) {
            empty |= !(c->lo[i] <= c->hi[i]);
            F_lo += opt_force(c, i, c->lo[i], NULL);
            F_hi += opt_force(c, i, c->hi[i], NULL);
        }
        const double F_sum = c->veh->F_sum_N;
        return empty || F_lo > F_sum + c->ftol_N || F_hi < F_sum - c->ftol_N ? HUGE_VAL
                                                                             : -HUGE_VAL;
    }
    double Phi = 0.0;
    for (size_t i = 0; i < c->n; ++i)
        Phi += opt_phi(c, i, c->s[i]);
    return Phi >= 0.0 ? V_a * Phi : V_b * Phi;
}

/* Power: the speed up to which no faster run than V0's can start, when V0 fits and the speed just
 * above it does not (V0 the top of a run of fitting speeds), by the sufficient condition proved
 * in docs/optimizer.md ("Allowing skid", item 8): in x = 1/V the slip bounds as forces, l_i(x) =
 * max(F(lo0_i), F(1 - 1/(alpha_i x))) and h_i(x) = min(F(hi0_i), F(1 - 1/(beta_i x))), with
 * alpha_i = omega_0 r_i / u_max,i and beta_i = omega_0 r_i / u_lo,i the wheel's slowest and
 * fastest speeds, convex and concave on [1/V2, 1/V0]; with phi_i convex in F_i, a convex
 * combination of fitting points at V0 and V2 then fits at every speed between, so no V2 in that
 * range fits. F(1 - 1/(c x)) is concave where the wheel drives (V < c) and, where it brakes,
 * convex for k V / c >= 2 and concave for k V / c <= 2. So: (L) for every wheel, above V0 it is
 * not made to drive by its u_max and k V0 >= 2 alpha (V0 >= alpha max(1, 2 / k)), or its torque
 * bound holds its lowest slip instead (V0 >= alpha (1 - lo0)); then (U) holds up to the least
 * beta max(1, 2 / k), the speed returned. V0 where (L) fails. */
static double power_run_bound(const opt_ctx *c, double V0)
{
    double V_U = HUGE_VAL;
    for (size_t i = 0; i < c->n; ++i) {
        const opt_wheel *w = &c->w[i];
        const double wr = c->veh->omega0_rad_s * w->r, k_term = fmax(1.0, 2.0 / w->k);
        const double alpha = wr / w->u_max, beta = w->u_lo > 0.0 ? wr / w->u_lo : HUGE_VAL;
        if (!(V0 >= alpha * k_term || V0 >= alpha * (1.0 - w->lo0)))
            return V0; /* (L) fails */
        V_U = fmin(V_U, beta * k_term);
    }
    return fmax(V_U, V0);
}

/* Power: a speed in [V_from, V_high] that fits, the fastest of those probed, by a branch and
 * bound in ln V, after SKID_ISLAND_COARSE probes down from the top: an interval is dropped when
 * power_floor proves every speed in it over the budget, else its top is probed and, where that
 * does not fit, it is halved, the upper half first (so the first top that fits is the fastest
 * fitting probe). With near (V_from the top of a run), an interval within SKID_ISLAND_NEAR above
 * V_from is dropped: right above the top of a run psi rises from 0, and the floor of an interval
 * there falls short of the budget by about as much as psi rises over it (measured on the
 * counterexample: intervals of 1e-9 undecided up to 2.7e-8 above the top), so that a fit that
 * close is not looked for. An interval narrower than SKID_ISLAND_RES whose ends do not fit is
 * not resolved: its top goes into *t_open (the same happens right above the top of a run not
 * yet found, from above, and is harmless there: the caller reports VDS_BUDGET_REACHED only for
 * one more than SKID_ISLAND_NEAR above the answer), and reaching SKID_ISLAND_NODES intervals
 * is reported so. Returns 1 with the probe in fit (psi's own update), else 0. */
static int power_island(opt_ctx *c, double V_from, int near, double V_high, skid_fit *fit,
                        double *t_open)
{
    double a_st[SKID_ISLAND_DEPTH], b_st[SKID_ISLAND_DEPTH], d;
    int tried_st[SKID_ISLAND_DEPTH]; /* the interval's top already probed (it did not fit) */
    const double t_from = log(V_from), t_top = log(V_high), P = c->p->power_W;
    /* first SKID_ISLAND_COARSE probes down from the top, evenly in ln V: a fit among them starts
     * a run at once (the review: depth first, the branch and bound spent its budget above a run
     * it had not found; a run found this way is searched above like any other) */
    for (int j = 0; j < SKID_ISLAND_COARSE; ++j) {
        const double t = t_top - (t_top - t_from) * (double)j / SKID_ISLAND_COARSE;
        const double f = j == 0 ? psi_inside_end(c, V_high, -1.0, fit, &d, NULL)
                                : psi(c, exp(t), fit, &d);
        if (f <= 0.0 && (!near || t > t_from + SKID_ISLAND_NEAR))
            return 1;
    }
    int top = 0, nodes = 0;
    a_st[top] = t_from;
    b_st[top] = t_top;
    tried_st[top++] = 1; /* the top, by the first coarse probe */
    while (top > 0) {
        --top;
        const double a = a_st[top], b = b_st[top];
        const int tried = tried_st[top];
        if (near && b <= t_from + SKID_ISLAND_NEAR)
            continue; /* a fit there is within SKID_ISLAND_NEAR of V_from */
        if (++nodes > SKID_ISLAND_NODES) {
            c->budget_reached = 1;
            return 0;
        }
        const double V_b = b >= t_top ? V_high : exp(b); /* the top itself, not its log's exp */
        const double floor_W = power_floor(c, exp(a), V_b);
        if (floor_W - P > SKID_ISLAND_MARGIN * (fabs(P) + fabs(floor_W)))
            continue; /* every speed in [a, b] over the budget */
        if (!tried && psi(c, V_b, fit, &d) <= 0.0)
            return 1;
        if (b - a <= SKID_ISLAND_RES || top + 2 > SKID_ISLAND_DEPTH) {
            if (psi(c, exp(a), fit, &d) <= 0.0)
                return 1;
            *t_open = fmax(*t_open, b); /* not resolved (the caller decides) */
            continue;
        }
        const double mid = 0.5 * (a + b);
        a_st[top] = a; /* the lower half, below */
        b_st[top] = mid;
        tried_st[top++] = 0;
        a_st[top] = mid; /* the upper half, next: its top is this one's */
        b_st[top] = b;
        tried_st[top++] = 1;
    }
    return 0;
}

vds_status opt_skid_solve(opt_ctx *c, double V_hint, double *V_out)
{
    double V_low, V_high, d;
    vds_status st = opt_speed_interval(c, HUGE_VAL, 1, &V_low, &V_high);
    if (st != VDS_OK)
        return st;
    skid_fit fit;
    fit.V = 0.0;
    if (c->p->norm == VDS_NORM_NONE) { /* psi = 0 wherever the inner problem is feasible */
        if (!isfinite(psi_inside_end(c, V_high, -1.0, &fit, &d, V_out)))
            return VDS_INFEASIBLE;
        return VDS_OK;
    }
    st = skid_search(c, V_hint, V_low, V_high, &fit);
    /* For ratio-sum and mean-speed the fitting speeds are an interval (the header), and the top
     * of the run found is the answer. For power they need not be (docs/optimizer.md, "Allowing
     * skid", item 8: a counterexample where the no-skid optimum sat 57 % below the answer, and
     * the slowest admissible speed can fail where faster ones fit): unless the sufficient
     * condition holds, the branch and bound looks above the run (or, where none fitted, over
     * every admissible speed), and a fit found starts a new run, at most SKID_ISLAND_RUNS */
    double t_open = -HUGE_VAL; /* the highest interval the branch and bound left open */
    for (int run = 0; c->p->norm == VDS_NORM_POWER && run < SKID_ISLAND_RUNS; ++run) {
        /* above the run's top: nothing fits up to power_run_bound; beyond it, the search */
        const double V_from = st == VDS_OK ? power_run_bound(c, fit.V) : V_low;
        if (st == VDS_OK && V_from >= V_high)
            break;
        if (!power_island(c, V_from, st == VDS_OK && V_from == fit.V, V_high, &fit, &t_open))
            break;
        st = skid_search(c, fit.V, V_low, V_high, &fit);
        if (fit.V > 0.0)
            st = VDS_OK; /* (a restart that went down from a hint in the noise keeps its fit) */
        if (run + 1 == SKID_ISLAND_RUNS)
            c->budget_reached = 1;
    }
    if (st != VDS_OK) /* nothing fits, certified; or not, where power's search left it open */
        return c->p->norm == VDS_NORM_POWER && (c->budget_reached || t_open > -HUGE_VAL)
                   ? VDS_ERR_NO_CONVERGENCE
                   : st;
    if (t_open > log(fit.V) + SKID_ISLAND_NEAR)
        c->budget_reached = 1; /* a fit there not excluded */
    memcpy(c->s, fit.s, c->n * sizeof c->s[0]);
    c->mu = fit.mu;
    c->have_mu = fit.have_mu;
    *V_out = fit.V;
    return VDS_OK;
}
