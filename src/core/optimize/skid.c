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
 * In V, every V-dependent bound tightens as V rises, so the global minimum of sum phi is
 * non-decreasing in V and psi(V) is increasing: the optimum is the largest V with psi <= 0,
 * found by a grid from the no-skid optimum's speed and regula falsi (roots.h).
 *
 * Work: a branch is pruned when both ends of an interval already meet the force balance to the
 * tolerance (their candidates are taken, nothing between them can be better by more than the
 * tolerance), the marginal costs at the ends of every piece are computed once per bound set,
 * and the search examines at most SKID_BB_INTERVALS intervals per falling structure and
 * SKID_STRUCTURES structures per inner solve. Reaching either budget is reported
 * (VDS_BUDGET_REACHED: the point returned is feasible, the best found, but not certified).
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
#define SPEED_GRID 8            /* grid of the outer search in V above the no-skid optimum */

typedef struct {
    double a, b;   /* slip interval; a == b for a pinned wheel */
    double ma, mb; /* signed marginal costs at a and b (rising pieces; cached) */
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
    /* Lagrangian bounds at lambda_best: min over each option of sign phi - lambda F */
    double L_rise[VDS_MAX_WHEELS][OPTIONS_MAX], L_fall[VDS_MAX_WHEELS][PIECES_MAX];
    double L_any[VDS_MAX_WHEELS]; /* smallest of a wheel's options */
    long structures;              /* structures solved, against SKID_STRUCTURES */
} global_ctx;

static double force(const global_ctx *g, size_t i, double s, double *dF)
{
    return opt_force(g->c, i, s, dF);
}

static double cost(const global_ctx *g, size_t i, double s)
{
    return opt_phi(g->c, i, s);
}

/* ln(F'(0) / F'(s)) = k |s|, F/(dF/ds) and (d2F/ds2)/(dF/ds) of wheel i at s, any sign
 * (exponential law): F' = mu R_z k e^{-k|s|}, F / F' = sign(s) (e^{k|s|} - 1) / k,
 * F'' / F' = -k sign(s). */
static double law_ratios(opt_ctx *c, size_t i, double s, double *R, double *d2)
{
    const opt_wheel *w = &c->w[i];
    ++c->iterations;
    const double ks = w->k * fabs(s);
    *R = (s < 0.0 ? -1.0 : 1.0) * expm1(ks) / w->k;
    *d2 = s < 0.0 ? w->k : -w->k;
    return ks;
}

/* Marginal cost sign dphi_i/dF_i at slippage s and its derivative in s (any sign of s). */
static double marginal(const global_ctx *g, size_t i, double s, double *dm_ds)
{
    opt_ctx *c = g->c;
    double R, d2, m;
    const double q = 1.0 - s;
    /* ln F'(0)/F'(s), F/F', F''/F'; with ln m(0) = log_m0 of the cost (context.c) */
    const double ks = law_ratios(c, i, s, &R, &d2);
    switch (c->cost) {
    case VDS_NORM_MEAN_SPEED: /* m = 1 / (r q^2 F') = m(0) e^{k|s|} / q^2 */
        m = exp(c->w[i].log_m0 - 2.0 * log(q) + ks);
        *dm_ds = m * (2.0 / q - d2);
        break;
    case VDS_NORM_POWER: /* m = 1/q + (F/F') / q^2, d(F/F')/ds = 1 - (F/F')(F''/F') */
        m = (q + R) / (q * q);
        *dm_ds = (-R * d2 * q + 2.0 * (q + R)) / (q * q * q);
        break;
    default: /* ratio-sum: m = r / F' = m(0) e^{k|s|} */
        m = exp(c->w[i].log_m0 + ks);
        *dm_ds = -m * d2;
        break;
    }
    return m;
}

/*
 * Slippages in (lo, hi) where dm/ds changes sign, ascending; returns their number. For the
 * exponential law (F''/F' = -k for s > 0, +k for s < 0):
 *   ratio-sum   d ln m/ds = -F''/F': falls for s < 0, rises for s > 0, break at 0;
 *   mean-speed  d ln m/ds = 2/(1 - s) - F''/F': rises for s > 0; for s < 0 it falls below
 *               s = 1 - 2/k (if k < 2; else below 0);
 *   power       rises for s > 0; for s = -z < 0 the sign is that of
 *               h(z) = (1 + z)(1 + e^-kz) - (2/k)(1 - e^-kz), positive at 0 and at infinity,
 *               with one minimum (h' = 1 - e^-kz (1 + k + kz) rises): falling between its two
 *               roots when the minimum is negative (only for k < 2).
 * The pieces are labelled afterwards by the sign of dm/ds at their middle.
 */
/* The power cost's functions of z = -s > 0 for a law coefficient k: which = 0 gives
 * h'(z) = 1 - e^{-kz} (1 + k + kz), which = 1 gives h(z). */
static double power_h(int which, double k, double z)
{
    if (which == 0)
        return 1.0 - exp(-k * z) * (1.0 + k + k * z);
    return (1.0 + z) * (1.0 + exp(-k * z)) - (2.0 / k) * (-expm1(-k * z));
}

/* The sign change of power_h(which) on [a, b] by bisection (roots.h). */
static double power_root(opt_ctx *c, int which, double k, double a, double b)
{
    vds_root_opts ro = c->roots;
    ro.tol_x_abs = 0.0;
    ro.tol_x_rel = 1e-15;
    vds_root r;
    vds_root_set(&r, VDS_ROOT_BISECTION, a, power_h(which, k, a), b, power_h(which, k, b), &ro);
    for (;;) {
        const double z = vds_root_next(&r);
        vds_root_take(&r, z, power_h(which, k, z), 0.0);
        const vds_root_outcome out = vds_root_test(&r);
        if (out == VDS_ROOT_CAP)
            c->capped = 1;
        if (out != VDS_ROOT_CONTINUE)
            break;
    }
    return vds_root_x(&r);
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
        case VDS_NORM_POWER: {
            double b = 1.0;
            while (power_h(0, k, b) < 0.0 && b < 1e6)
                b *= 2.0;
            const double z_m = power_root(c, 0, k, 0.0, b); /* the minimum of h */
            if (power_h(1, k, z_m) < 0.0) {
                const double z1 = power_root(c, 1, k, 0.0, z_m); /* h falls through 0 */
                double y = 2.0 * z_m + 2.0 / k;
                while (power_h(1, k, y) < 0.0 && y < 1e6)
                    y *= 2.0;
                t[nt++] = -power_root(c, 1, k, z_m, y); /* and rises through 0 */
                t[nt++] = -z1;
            }
            break;
        }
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
 *   power       rises for s > 0; for s = -z < 0 the sign is that of
 *               h(z) = (1 + z)(1 + e^-kz) - (2/k)(1 - e^-kz), positive at 0 and at infinity,
 *               with one minimum (h' = 1 - e^-kz (1 + k + kz) rises): falling between its two
 *               roots when the minimum is negative (only for k < 2).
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
        g->rise[i][g->n_rise[i]++] = (piece){lo, lo, 0.0, 0.0};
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
        double dm;
        marginal(g, i, 0.5 * (ends[q] + ends[q + 1]), &dm);
        const int r = dm >= 0.0;
        if (np > 0 && rising[np - 1] == r) {
            pc[np - 1].b = ends[q + 1];
        } else {
            pc[np] = (piece){ends[q], ends[q + 1], 0.0, 0.0};
            rising[np++] = r;
        }
    }
    /* pins first (the deepest skid), then falling / rising pieces; rising last so that the
     * depth-first search meets the driving structure first */
    if (!rising[0])
        g->rise[i][g->n_rise[i]++] = (piece){lo, lo, 0.0, 0.0};
    if (!rising[np - 1])
        g->rise[i][g->n_rise[i]++] = (piece){hi, hi, 0.0, 0.0};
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
        const double z = (log(lambda) - w->log_m0) / w->k;
        return g->s[i] = fmin(fmax(a >= 0.0 ? z : -z, a), b);
    }
    /* safeguarded Newton on m(s) - lambda, increasing on [a, b] (roots.h) */
    vds_root_opts ro = c->roots;
    ro.tol_x_abs = c->p->tol_rel;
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

/* The current slippages g->s are a point of the structure with sum F = F_sum: keep the best. */
static void candidate(global_ctx *g, double lambda)
{
    double Phi = 0.0, F = 0.0;
    for (size_t i = 0; i < g->n; ++i) {
        Phi += cost(g, i, g->s[i]);
        F += force(g, i, g->s[i], NULL);
    }
    if (!(fabs(F - g->F_sum) <= g->ftol) || !(Phi == Phi))
        return;
    if (!g->found || Phi < g->best) {
        g->found = 1;
        g->best = Phi;
        g->lambda_best = lambda;
        memcpy(g->s_best, g->s, g->n * sizeof g->s[0]);
    }
}

/* A point between two multipliers for bisection: the middle in asinh(lambda), so that a
 * bracket spanning decades (or both signs) shrinks geometrically. */
static double lambda_mid(double a, double b)
{
    return sinh(0.5 * (asinh(a) + asinh(b)));
}

/* Structure without a falling wheel: the unique lambda with sum F(lambda) = F_sum. */
static void solve_rising(global_ctx *g)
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
        candidate(g, g->found ? g->lambda_best : 0.0);
        return;
    }
    lam_a = fmax(lam_a, -1e300); /* finite ends for the asinh middle */
    lam_b = fmin(lam_b, 1e300);
    double x = lam_a, y = lam_b;
    double Tx = others_force(g, x, NULL) - g->F_sum;
    double Ty = others_force(g, y, NULL) - g->F_sum;
    if (Tx > g->ftol || Ty < -g->ftol)
        return; /* the structure cannot carry F_sum */
    if (Tx >= 0.0 || Ty <= 0.0) {
        others_force(g, Tx >= 0.0 ? x : y, NULL);
        candidate(g, Tx >= 0.0 ? x : y);
        return;
    }
    /* safeguarded Newton in y = asinh(lambda) (roots.h): its bisections halve a bracket that
     * spans decades, or both signs, geometrically */
    vds_root_opts ro = g->c->roots;
    ro.tol_x_abs = 0.0;
    ro.tol_x_rel = 1e-16; /* relative in asinh(lambda): lambda itself to about one ulp */
    ro.tol_f = 0.25 * g->ftol;
    vds_root r;
    vds_root_set(&r, VDS_ROOT_NEWTON, asinh(x), Tx, asinh(y), Ty, &ro);
    double lam = g->found && g->lambda_best > x && g->lambda_best < y ? g->lambda_best
                                                                       : lambda_mid(x, y);
    for (;;) {
        double dT;
        const double T = others_force(g, lam, &dT) - g->F_sum;
        const double yv = asinh(lam);
        vds_root_take(&r, yv, T, dT * cosh(yv));
        const vds_root_outcome out = vds_root_test(&r);
        if (out == VDS_ROOT_CAP)
            g->c->capped = 1;
        if (out != VDS_ROOT_CONTINUE)
            break;
        lam = sinh(vds_root_next(&r));
    }
    others_force(g, lam, NULL);
    candidate(g, lam);
}

/* Structure with wheel j on falling piece fp: every root of
 * T(s_j) = F_j(s_j) + others(m_j(s_j)) = F_sum in [fp.a, fp.b] by branch and bound. An interval
 * keeps the forces F_j and the others' force O at its ends, and the others' cost P there. */
typedef struct {
    double x, y, Fx, Fy, Ox, Oy, Px, Py;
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

static void falling_candidate(global_ctx *g, double s_j)
{
    double F_j, O;
    const double lambda = falling_point(g, s_j, &F_j, &O, NULL);
    g->s[g->j] = s_j;
    candidate(g, lambda);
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
    bb_interval w = {fp->a, fp->b, 0, 0, 0, 0, 0, 0};
    ++g->structures;
    falling_point(g, w.x, &w.Fx, &w.Ox, &w.Px);
    falling_point(g, w.y, &w.Fy, &w.Oy, &w.Py);
    st[top++] = w;
    const double c0 = g->F_sum, tol = g->ftol;
    /* every phi_i rises with s_i for ratio-sum and mean-speed, so the cost of the falling wheel
     * and that of the others are each monotone along the interval: their smallest end values
     * bound the structure's cost there */
    const int monotone = g->c->cost != VDS_NORM_POWER;
    const size_t j = (size_t)g->j;
    int examined = 0;
    for (; top > 0 && examined < SKID_BB_INTERVALS; ++examined) {
        const bb_interval v = st[--top];
        /* F_j rises and the others' force falls with s_j: T is enclosed by these */
        if (v.Fx + v.Oy > c0 + tol || v.Fy + v.Ox < c0 - tol)
            continue;
        if (monotone && g->found &&
            fmin(cost(g, j, v.x), cost(g, j, v.y)) + fmin(v.Px, v.Py) >=
                g->best - 1e-13 * (fabs(g->best) + 1.0))
            continue; /* nothing in the interval beats the incumbent */
        const double hx = v.Fx + v.Ox - c0, hy = v.Fy + v.Oy - c0;
        if ((v.Fy + v.Ox) - (v.Fx + v.Oy) <= tol || (fabs(hx) <= tol && fabs(hy) <= tol)) {
            /* T varies by less than the tolerance over the interval (a flat stretch: a wheel
             * on the saturated tail of its law), or both ends meet the balance: the ends'
             * candidates stand for the interval; candidate() keeps only balanced ones */
            falling_candidate(g, v.x);
            falling_candidate(g, v.y);
            continue;
        }
        if (v.y - v.x <= 1e-13 * (1.0 + fabs(v.x)) || top + 2 > BB_STACK) {
            if (hx * hy < 0.0) /* a root inside */
                falling_candidate(g, falling_root(g, v.x, hx, v.y, hy));
            else
                falling_candidate(g, fabs(hx) <= fabs(hy) ? v.x : v.y);
            continue;
        }
        const double m = 0.5 * (v.x + v.y);
        bb_interval left = {v.x, m, v.Fx, 0, v.Ox, 0, v.Px, 0};
        bb_interval right = {m, v.y, 0, v.Fy, 0, v.Oy, 0, v.Py};
        falling_point(g, m, &left.Fy, &left.Oy, &left.Py);
        right.Fx = left.Fy;
        right.Ox = left.Oy;
        right.Px = left.Py;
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
            g->L_fall[i][o] = fmin(cost(g, i, f->a) - lam * force(g, i, f->a, NULL),
                                   cost(g, i, f->b) - lam * force(g, i, f->b, NULL));
            g->L_any[i] = fmin(g->L_any[i], g->L_fall[i][o]);
        }
    }
}

/* Can a structure completing the choices of wheels < i beat the incumbent? The bound is
 * evaluated at one multiplier for all wheels, as weak duality requires. */
static int may_improve(const global_ctx *g, size_t i)
{
    if (!g->found)
        return 1;
    double L = g->lambda_best * g->F_sum;
    for (size_t q = 0; q < g->n; ++q)
        L += q >= i ? g->L_any[q]
                    : (int)q == g->j ? g->L_fall[q][g->choice[q]] : g->L_rise[q][g->choice[q]];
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
    if (i == g->n) {
        if (F_lo > g->F_sum + g->ftol || F_hi < g->F_sum - g->ftol)
            return;
        const int found_before = g->found;
        const double best_before = g->best;
        if (g->j < 0)
            solve_rising(g);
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
        enumerate(g, i + 1, F_lo + force(g, i, p->a, NULL), F_hi + force(g, i, p->b, NULL));
    }
    if (g->j >= 0)
        return;
    for (int o = 0; o < g->n_fall[i]; ++o) {
        const piece *p = &g->fall[i][o];
        g->on[i] = p;
        g->choice[i] = o;
        g->j = (int)i;
        enumerate(g, i + 1, F_lo + force(g, i, p->a, NULL), F_hi + force(g, i, p->b, NULL));
        g->j = -1;
    }
}

/* Global minimum of sum phi over the current bounds c->lo, c->hi with sum F = F_sum; the
 * minimizer into c->s. */
static vds_status global_inner(opt_ctx *c)
{
    global_ctx g;
    memset(&g, 0, sizeof g);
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
    enumerate(&g, 0, 0.0, 0.0);
    if (!g.found)
        return VDS_INFEASIBLE;
    memcpy(c->s, g.s_best, c->n * sizeof c->s[0]);
    c->mu = g.lambda_best > 0.0 ? log(g.lambda_best) : -HUGE_VAL;
    c->have_mu = g.lambda_best > 0.0;
    return VDS_OK;
}

/* psi(V) with the global inner minimum (HUGE_VAL where the inner problem is infeasible). */
static double psi(opt_ctx *c, double V)
{
    opt_bounds_at_speed(c, V, 1);
    if (global_inner(c) != VDS_OK)
        return HUGE_VAL;
    return c->p->norm == VDS_NORM_NONE ? 0.0 : opt_budget_gap(c, V);
}

/* The largest V in [V_a, V_b] with psi <= 0 (psi(V_a) <= 0 < psi(V_b)): regula falsi (roots.h),
 * the feasible end of the final bracket. */
static double budget_root(opt_ctx *c, double V_a, double f_a, double V_b, double f_b)
{
    vds_root_opts ro = c->roots;
    ro.tol_x_abs = 0.0;
    vds_root r;
    /* feasible points (psi <= 0) are negative values, never zero */
    vds_root_set(&r, VDS_ROOT_ILLINOIS, V_a, f_a - 1e-300, V_b, f_b, &ro);
    for (;;) {
        const double V = vds_root_next(&r);
        const double f = psi(c, V);
        vds_root_take(&r, V, f <= 0.0 ? f - 1e-300 : f, 0.0);
        const vds_root_outcome out = vds_root_test(&r);
        if (out == VDS_ROOT_CAP)
            c->capped = 1;
        if (out != VDS_ROOT_CONTINUE)
            break;
    }
    return r.fa < 0.0 ? r.a : r.b;
}

vds_status opt_skid_solve(opt_ctx *c, double V_hint, double *V_out)
{
    double V_low, V_high;
    const vds_status st = opt_speed_interval(c, HUGE_VAL, 1, &V_low, &V_high);
    if (st != VDS_OK)
        return st;
    double f_high = psi(c, V_high);
    for (int it = 0; !isfinite(f_high) && it < OPT_EDGE_STEPS; ++it) /* inside the rounding edge */
        f_high = psi(c, V_high *= 1.0 - 1e-15 * (double)(1 << (it < 30 ? it : 30)));
    if (!isfinite(f_high))
        return VDS_INFEASIBLE;
    if (f_high <= 0.0) { /* the top speed fits the budget (always for none) */
        *V_out = V_high;
        return VDS_OK;
    }
    /* the largest speed with psi <= 0: psi on a geometric grid from the top down, from the
     * no-skid optimum's speed (psi <= 0 there) or V_low, then regula falsi in the first
     * bracket found */
    double V_from = V_low, f_from = HUGE_VAL;
    if (V_hint > V_low && V_hint < V_high && (f_from = psi(c, V_hint)) <= 0.0)
        V_from = V_hint;
    else
        f_from = psi(c, V_low);
    double V_b = V_high, f_b = f_high, V_a = -1.0, f_a = HUGE_VAL;
    for (int k = SPEED_GRID - 1; k >= 1; --k) {
        const double V = V_from * pow(V_high / V_from, (double)k / SPEED_GRID);
        const double f = psi(c, V);
        if (f <= 0.0) {
            V_a = V;
            f_a = f;
            break;
        }
        V_b = V;
        f_b = f;
    }
    if (V_a < 0.0) {
        if (!(f_from <= 0.0))
            return VDS_INFEASIBLE;
        V_a = V_from;
        f_a = f_from;
    }
    *V_out = budget_root(c, V_a, f_a, V_b, f_b);
    return isfinite(psi(c, *V_out)) ? VDS_OK : VDS_ERR_NO_CONVERGENCE; /* leaves c->s there */
}
