/*
 * The no-skid optimum (docs/optimizer.md, "Method"): at a fixed speed V the problem
 *   minimize sum phi_i(s_i)  subject to  sum F_i(s_i) = F_sum,  lo_i <= s_i <= hi_i
 * is convex in the forces, so its optimum equalizes the marginal costs m_i = lambda over the
 * wheels not at a bound (KKT). With mu = ln lambda, each wheel's slip is a non-decreasing
 * function s_i(mu), clipped at its bounds where mu passes the breakpoints L_lo,i = ln m_i(lo_i)
 * and L_hi,i = ln m_i(hi_i), and G(mu) = sum F_i(s_i(mu)) - F_sum rises from G < 0 below every
 * breakpoint to G > 0 above them.
 *
 * ratio-sum (and none), exponential law: a free wheel has s_i = (mu - ln r_i + ln(mu R_z k)_i)
 * / k_i and F_i = mu_px R_z,i - (r_i / k_i) e^{-mu}, so on each segment between breakpoints
 * G = A - B e^{-mu} - F_sum in closed form. vds tries the segment with every wheel free first
 * (lambda = sum(r_i / k_i) / (sum mu_px R_z,i - F_sum), O(n), no exp), then sorts the 2n
 * breakpoints and sweeps them: exact, O(n^2) comparisons for the sort (n <= 16) and O(n)
 * arithmetic, no iteration.
 * mean-speed and power: s_i(mu) has no closed form. A joint iteration on (s, mu) with
 * third-order steps (Chebyshev's, or Halley's far from the root; joint_newton: a quick start at
 * the V-free bounds, else the active set of the current mu; at most OPT_JOINT_NEWTON_STEPS + 2n
 * steps, from the warm start or a proportional split) usually converges in 1-2 evaluations;
 * otherwise the safeguarded
 * method runs:
 * a bisection over the sorted breakpoints for the segment where G changes sign (at most
 * log2(2n) + 1 evaluations of G; a breakpoint is decided without one where bounds on G from the
 * forces at the wheels' bounds settle its sign, or skipped where a warm mu lies in the bracket
 * found so far), then Newton in mu (roots.h: VDS_ROOT_NEWTON_MONOTONE on one segment, where G
 * is concave, else VDS_ROOT_NEWTON), each evaluation solving every free wheel by safeguarded
 * Newton; every wheel at one of its bounds within the force tolerance is the answer without a
 * search. Both give the same KKT point.
 *
 * The outer problem: the bounds tighten as V rises and the budget c(V) falls, so
 * psi(V) = min sum phi(V) - c(V), relative to the budget, rises with V and the optimum is its
 * root, or the top of the speed interval where the budget is not used up (a bound depending on V
 * decides then). outer_search brackets it from the V-free optimum's speed down (Newton steps on
 * psi and on the bounds' margin, the box's switch speeds where the bracket jumps), then takes
 * Newton steps aimed at psi = -OPT_BUDGET_TOL / 2, so that it converges on a point that fits,
 * and stops at psi's noise (OPT_PSI_NOISE); docs/optimizer.md, "Bounds that depend on the
 * speed".
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "optimize_impl.h"

/* Forces, slopes (unless opt_speed_side left them) and ln m at the bounds, into c. */
static void bound_values(opt_ctx *c)
{
    for (size_t i = 0; i < c->n; ++i) {
        if (!c->forces_ready) {
            c->F_lo[i] = opt_force(c, i, c->lo[i], &c->dF_lo[i]);
            c->F_hi[i] = opt_force(c, i, c->hi[i], &c->dF_hi[i]);
        }
        c->L_lo[i] = opt_ln_m(c, i, c->lo[i], NULL);
        c->L_hi[i] = opt_ln_m(c, i, c->hi[i], NULL);
    }
    c->forces_ready = 1;
}

/* ratio-sum with every wheel free: the closed form; 0 if a slip leaves its bounds. */
static int ratio_sum_all_free(opt_ctx *c)
{
    double A = 0.0, B = 0.0;
    for (size_t i = 0; i < c->n; ++i) {
        A += c->w[i].F_max;
        B += c->w[i].r / c->w[i].k;
    }
    c->iterations += (int)c->n; /* one closed-form slip per wheel */
    const double e = (A - c->veh->F_sum_N) / B; /* e^{-mu} = 1 / lambda */
    if (!(e > 0.0))
        return 0;
    const double mu = -log(e);
    double s[VDS_MAX_WHEELS];
    for (size_t i = 0; i < c->n; ++i) {
        const opt_wheel *w = &c->w[i];
        s[i] = (mu - w->log_m0) / w->k;
        if (!(s[i] >= c->lo[i] && s[i] <= c->hi[i]))
            return 0;
    }
    memcpy(c->s, s, c->n * sizeof s[0]);
    c->mu = mu;
    c->have_mu = 1;
    return 1;
}

/* A breakpoint of the sweep: value, wheel, +1 where the wheel becomes free, -1 where it leaves. */
typedef struct {
    double L;
    int wheel, enter;
} breakpoint;

/* The 2n breakpoints in ascending order (insertion sort: n <= 16, at most 496 comparisons). */
static size_t sorted_breakpoints(const opt_ctx *c, breakpoint *bp)
{
    size_t m = 0;
    for (size_t i = 0; i < c->n; ++i) {
        bp[m++] = (breakpoint){c->L_lo[i], (int)i, 1};
        bp[m++] = (breakpoint){c->L_hi[i], (int)i, -1};
    }
    for (size_t a = 1; a < m; ++a) {
        const breakpoint t = bp[a];
        size_t b = a;
        while (b > 0 && (bp[b - 1].L > t.L || (bp[b - 1].L == t.L && bp[b - 1].enter < t.enter))) {
            bp[b] = bp[b - 1];
            --b;
        }
        bp[b] = t;
    }
    return m;
}

/* mean-speed where the slip is near 1 (q = 1 - s below about e^{-3}): in z = -ln q,
 * ln m = log_m0 + 2 z + k (1 - e^{-z}), increasing and concave in z and nearly linear, where in s
 * the -2 ln q term makes Newton's steps short one after the other (traced: about 19 law
 * evaluations per wheel at mu = 50, next to s_max). From z0 = (mu - log_m0 - k) / 2, where
 * ln m - mu = -k e^{-z0} < 0, Newton's steps rise to the root without passing it (the tangent
 * of a concave function lies above it); each step one exp, at most max_iter (reaching that cap
 * sets c->capped). Called with L_lo < mu < L_hi, so the root lies inside the bounds (the result
 * is clipped to them against rounding). */
#define MEAN_SPEED_TAIL 6.0 /* mu - log_m0 - k above which slip_near_one solves (q < e^-3) */
static double slip_near_one(opt_ctx *c, size_t i, double mu, double *ds)
{
    const opt_wheel *w = &c->w[i];
    /* |g| <= tol, or within the rounding of its terms (a tol_rel far below the double's
     * resolution would otherwise run every step); z that no longer moves ends it too */
    const double tol = 4.0 * c->p->tol_rel * (1.0 + fabs(mu));
    double z = 0.5 * (mu - w->log_m0 - w->k), q = exp(-z); /* z > 3: 1 - q loses no digits */
    ++c->iterations;
    int it = 0;
    for (;; ++it) {
        const double g = w->log_m0 + 2.0 * z + w->k * (1.0 - q) - mu;
        const double rounding = 8.0 * DBL_EPSILON * (fabs(w->log_m0) + 2.0 * z + w->k + fabs(mu));
        if (!(fabs(g) > fmax(tol, rounding)))
            break;
        if (it == c->p->max_iter) {
            c->capped = 1; /* reported: VDS_ERR_NO_CONVERGENCE */
            break;
        }
        const double z_next = z - g / (2.0 + w->k * q); /* d ln m / dz = 2 + k q */
        if (z_next == z)
            break;
        z = z_next;
        q = exp(-z);
        ++c->iterations;
    }
    double s = 1.0 - q;
    if (!(s >= c->lo[i] && s <= c->hi[i])) { /* rounding at a bound */
        s = fmin(fmax(s, c->lo[i]), c->hi[i]);
        q = 1.0 - s;
    }
    *ds = 1.0 / (2.0 / q + w->k);
    c->ws_mu[i] = mu;
    c->ws_s[i] = s;
    c->ws_ds[i] = *ds;
    return s;
}

/* Slippage of wheel i at multiplier mu, clipped: lo below L_lo, hi above L_hi, else the root of
 * ln m_i(s) = mu (closed form for ratio-sum, safeguarded Newton otherwise). ds/dmu into *ds. */
static double wheel_slip_at(opt_ctx *c, size_t i, double mu, double *ds)
{
    *ds = 0.0;
    if (mu <= c->L_lo[i])
        return c->lo[i];
    if (mu >= c->L_hi[i])
        return c->hi[i];
    const opt_wheel *w = &c->w[i];
    if (c->cost == VDS_NORM_RATIO_SUM) {
        *ds = 1.0 / w->k;
        return fmin(fmax((mu - w->log_m0) / w->k, c->lo[i]), c->hi[i]);
    }
    if (c->cost == VDS_NORM_MEAN_SPEED && mu - w->log_m0 - w->k > MEAN_SPEED_TAIL)
        return slip_near_one(c, i, mu, ds);
    /* converged at |ln m_i - mu| <= 4 tol_rel (1 + |mu|), the joint iteration's criterion: ln m
     * carries rounding of that order, so a tolerance on s alone (1e-15 s) is out of reach and
     * the safeguard would bisect to the last double (about 20 more evaluations) */
    vds_root_opts ro = c->roots;
    ro.tol_f = 4.0 * c->p->tol_rel * (1.0 + fabs(mu));
    vds_root r;
    vds_root_set(&r, VDS_ROOT_NEWTON, c->lo[i], c->L_lo[i] - mu, c->hi[i], c->L_hi[i] - mu, &ro);
    /* the start: the wheel's last solve moved to this mu by its slope (the multiplier searches
     * move mu little), else the current slip, else ln m's linearization at s = 0 (slope 2 + k
     * for mean-speed, 2 for power) */
    double s = isnan(c->ws_mu[i]) ? c->s[i] : c->ws_s[i] + (mu - c->ws_mu[i]) * c->ws_ds[i];
    double d = 1.0;
    if (!(s > c->lo[i] && s < c->hi[i]))
        s = c->s[i];
    if (!(s > c->lo[i] && s < c->hi[i]))
        s = fmin(fmax((mu - w->log_m0) / (c->cost == VDS_NORM_MEAN_SPEED ? w->k + 2.0 : 2.0),
                      c->lo[i]),
                 c->hi[i]);
    for (;;) {
        const double g = opt_ln_m(c, i, s, &d) - mu;
        vds_root_take(&r, s, g, d);
        const vds_root_outcome o = vds_root_test(&r);
        if (o == VDS_ROOT_CAP)
            c->capped = 1;
        if (o != VDS_ROOT_CONTINUE)
            break;
        s = vds_root_next(&r);
    }
    *ds = 1.0 / d;
    c->ws_mu[i] = mu;
    c->ws_s[i] = vds_root_x(&r);
    c->ws_ds[i] = *ds;
    return c->ws_s[i];
}

/* G(mu) = sum F_i(s_i(mu)) - F_sum with the slips into c->s; dG/dmu into *dG. */
static double force_gap(opt_ctx *c, double mu, double *dG)
{
    double G = -c->veh->F_sum_N, d = 0.0;
    for (size_t i = 0; i < c->n; ++i) {
        double ds, dF;
        c->s[i] = wheel_slip_at(c, i, mu, &ds);
        G += opt_force(c, i, c->s[i], &dF);
        d += dF * ds;
    }
    *dG = d;
    return G;
}

/* ratio-sum with bounds: sweep the sorted breakpoints; on the segment where G changes sign,
 * G = A - B e^{-mu} - F_sum gives mu in closed form. */
static void ratio_sum_sweep(opt_ctx *c, const double *dF_lo, const double *dF_hi)
{
    breakpoint bp[2 * VDS_MAX_WHEELS];
    const size_t m = sorted_breakpoints(c, bp);
    const double F_sum = c->veh->F_sum_N;
    int state[VDS_MAX_WHEELS]; /* -1 at lo, 0 free, +1 at hi */
    double C = 0.0, A = 0.0, B = 0.0;
    for (size_t i = 0; i < c->n; ++i) {
        state[i] = -1;
        C += c->F_lo[i];
    }
    double mu = bp[m - 1].L;
    for (size_t j = 0; j < m; ++j) {
        const size_t i = (size_t)bp[j].wheel;
        /* e^{-mu} at this breakpoint: F'_i(bound) / r_i (ratio-sum: m_i = r_i / F'_i) */
        const double e = (bp[j].enter > 0 ? dF_lo[i] : dF_hi[i]) / c->w[i].r;
        if (C + A - B * e - F_sum >= 0.0) {
            mu = B > 0.0 ? -log((C + A - F_sum) / B) : bp[j].L;
            if (!(mu <= bp[j].L)) /* rounding at the breakpoint */
                mu = bp[j].L;
            break;
        }
        if (bp[j].enter > 0) {
            state[i] = 0;
            C -= c->F_lo[i];
            A += c->w[i].F_max;
            B += c->w[i].r / c->w[i].k;
        } else {
            state[i] = 1;
            A -= c->w[i].F_max;
            B -= c->w[i].r / c->w[i].k;
            C += c->F_hi[i];
        }
    }
    double ds;
    for (size_t i = 0; i < c->n; ++i)
        c->s[i] = state[i] < 0 ? c->lo[i] : state[i] > 0 ? c->hi[i] : wheel_slip_at(c, i, mu, &ds);
    c->mu = mu;
    c->have_mu = 1;
}

/* KKT sign of wheel i fixed at its lower (side < 0) or upper bound: mu <= ln m there (lower),
 * mu >= ln m there (upper). ln m from the box's values when they are ready (informed). */
static int kkt_sign_holds(opt_ctx *c, size_t i, int side, double mu, int informed)
{
    const double L = informed ? (side < 0 ? c->L_lo[i] : c->L_hi[i])
                              : opt_ln_m(c, i, side < 0 ? c->lo[i] : c->hi[i], NULL);
    return side < 0 ? !(mu > L) : !(mu < L);
}

static int kkt_signs_hold(opt_ctx *c, const int *fixed, double mu, int informed)
{
    for (size_t i = 0; i < c->n; ++i)
        if (fixed[i] && !kkt_sign_holds(c, i, fixed[i], mu, informed))
            return 0;
    return 1;
}

/* |d^2 ln m_i / ds^2| at s > 0 with F'(s) = dF known (no transcendental call): mean-speed 2/q^2;
 * power k((1 + k R) q + R) / (q + R)^2 + 2/q^2 with R = F/F' (opt_force's cached value). */
static double ln_m_curvature(opt_ctx *c, size_t i, double s, double dF)
{
    const double q = 1.0 - s, k = c->w[i].k;
    switch (c->cost) {
    case VDS_NORM_MEAN_SPEED: return 2.0 / (q * q);
    case VDS_NORM_POWER: {
        const double R = opt_force(c, i, s, NULL) / dF;
        return k * ((1.0 + k * R) * q + R) / ((q + R) * (q + R)) + 2.0 / (q * q);
    }
    case VDS_NORM_RATIO_SUM:
    case VDS_NORM_NONE: break;
    }
    return 0.0;
}

/* How joint_newton starts. */
typedef enum {
    JN_QUICK_WARM, /* from c->s and mu; no values at the bounds: gives up at any bound */
    JN_QUICK_COLD, /* the same from cold slips, mu from the first step */
    JN_INFORMED    /* from mu with the box's values (bound_values): the active set of mu */
} jn_start;

/*
 * Active-set Newton on (s_free, mu): ln m_i(s_i) = mu for the free wheels and sum F_i = F_sum,
 * linearized together (one law evaluation per wheel per step).
 *  - Quick starts (the first solve of a call, at the bounds that do not depend on V): from the
 *    slips in c->s and, warm, the multiplier mu; cold, the first step takes mu as the mean of the
 *    wheels' ln m_i weighted by their force sensitivities (a start whose slips are optimal, as
 *    equal slips are for power with a common k, then converges at once). No value at a bound is
 *    computed; a wheel on a bound at the start is fixed there, and the quick start gives up
 *    (returns 0) when a step reaches a bound or a fixed wheel's KKT sign is wrong: the active
 *    set is changing, a job for the informed start.
 *  - The informed start: the active set of mu from the box's values; a free wheel that a step
 *    takes past a bound is fixed there, and at convergence a fixed wheel whose KKT sign is wrong
 *    (mu above ln m at its lower bound, below it at its upper one) is freed again.
 * Each step is Chebyshev's (third order: the Newton step plus the Newton step of its own
 * second-order residual, from the exact curvatures of the law and of ln m; no law evaluation),
 * or, from the informed start where that correction takes back more than half of the Newton
 * step, Halley's rational form of it.
 * Converged when |G| <= ftol and every |ln m_i - mu| <= 4 tol_rel (1 + |mu|), or when a bound of
 * the last step's remainder (its cross and third-order terms, with |F'''| = k^2 F' and
 * |ln m'''| <= 3 (2/q + k) ln m'') is within a tenth of those: accepted then without another
 * evaluation. Accepted only with every KKT sign right, within
 * OPT_JOINT_NEWTON_STEPS + 2n steps; otherwise 0 and the safeguarded method runs (the same KKT
 * point: the problem is strictly convex in the forces). Converging implies feasibility.
 */
static int joint_newton(opt_ctx *c, double mu, jn_start start)
{
    const int quick = start != JN_INFORMED;
    const double F_sum = c->veh->F_sum_N, g_tol = 4.0 * c->p->tol_rel;
    double s[VDS_MAX_WHEELS], F_fix[VDS_MAX_WHEELS], ds_dummy;
    int fixed[VDS_MAX_WHEELS];
    for (size_t i = 0; i < c->n; ++i) {
        if (quick) {
            s[i] = opt_min(opt_max(c->lo[i], c->s[i]), c->hi[i]); /* a NaN start is lo */
            fixed[i] = s[i] <= c->lo[i] ? -1 : s[i] >= c->hi[i] ? 1 : 0;
            F_fix[i] = fixed[i] ? opt_force(c, i, s[i], NULL) : 0.0;
            continue;
        }
        fixed[i] = mu <= c->L_lo[i] ? -1 : mu >= c->L_hi[i] ? 1 : 0;
        s[i] = fixed[i] < 0 ? c->lo[i] : fixed[i] > 0 ? c->hi[i] : c->s[i];
        F_fix[i] = fixed[i] < 0 ? c->F_lo[i] : c->F_hi[i];
        if (!fixed[i] && !(s[i] > c->lo[i] && s[i] < c->hi[i]))
            s[i] = wheel_slip_at(c, i, mu, &ds_dummy);
    }
    const int steps = OPT_JOINT_NEWTON_STEPS + 2 * (int)c->n;
    for (int it = 0; it < steps; ++it) {
        /* per free wheel: g = ln m (then minus mu), its slope's inverse inv_d, F' and
         * e = F' / (d ln m / ds), the force's rate along the linearized slip: one division */
        double G = -F_sum, A = 0.0, B = 0.0, g[VDS_MAX_WHEELS], inv_d[VDS_MAX_WHEELS],
               dF[VDS_MAX_WHEELS], e[VDS_MAX_WHEELS], worst = 0.0;
        for (size_t i = 0; i < c->n; ++i) {
            if (fixed[i]) {
                G += F_fix[i];
                continue;
            }
            G += opt_force(c, i, s[i], &dF[i]);
            double d;
            g[i] = opt_ln_m(c, i, s[i], &d); /* ln m_i; minus mu below */
            inv_d[i] = 1.0 / d;
            e[i] = dF[i] * inv_d[i];
            A += e[i]; /* d(sum F)/d(mu) along the linearized slips */
        }
        if (!(A > 0.0))
            return 0; /* every wheel fixed, or a degenerate slope */
        if (it == 0 && start == JN_QUICK_COLD) {
            mu = 0.0;
            for (size_t i = 0; i < c->n; ++i)
                if (!fixed[i])
                    mu += e[i] * g[i] / A;
        }
        for (size_t i = 0; i < c->n; ++i) {
            if (fixed[i])
                continue;
            g[i] -= mu;
            B += e[i] * g[i];
            worst = opt_max(worst, fabs(g[i]));
        }
        if (fabs(G) <= c->ftol_N && worst <= g_tol * (1.0 + fabs(mu))) {
            if (kkt_signs_hold(c, fixed, mu, !quick))
                break;
            if (quick)
                return 0;
            for (size_t i = 0; i < c->n; ++i) /* free the wheels whose sign is wrong */
                if (fixed[i] && !kkt_sign_holds(c, i, fixed[i], mu, 1))
                    fixed[i] = 0;
            continue;
        }
        /* the third-order step (Chebyshev's, its correction scaled below): the Newton step of the
         * linearization,
         *   delta s_i = (delta mu - g_i) / d_i,  sum F'_i delta s_i = -G,
         * plus the same linear solve for its second-order residuals h_i = g_i'' ds_i^2 / 2 and
         * H = sum F_i'' ds_i^2 / 2 (F'' = -k F', Eq. 25): no law evaluation */
        const double dmu1 = (B - G) / A;
        double ds1[VDS_MAX_WHEELS], h[VDS_MAX_WHEELS], c2[VDS_MAX_WHEELS], H = 0.0, Bh = 0.0;
        for (size_t i = 0; i < c->n; ++i) {
            if (fixed[i])
                continue;
            ds1[i] = (dmu1 - g[i]) * inv_d[i];
            c2[i] = ln_m_curvature(c, i, s[i], dF[i]);
            h[i] = 0.5 * c2[i] * ds1[i] * ds1[i];
            H -= 0.5 * c->w[i].k * dF[i] * ds1[i] * ds1[i];
            Bh += e[i] * h[i];
        }
        /* the correction, scaled by theta: Chebyshev's theta = 1 is the series' next term, valid
         * while it is small against the Newton step. Where it takes back more than half of that
         * step (L = dmu2 / dmu1 < -1/2: far from the root, where the Newton step overshoots), the
         * informed start takes Halley's rational form instead, dmu1 + theta dmu2 = dmu1 / (1 - L)
         * (theta = 1 / (1 - L), the same order near the root): Chebyshev's step had turned
         * around there (measured at n = 16, power: dmu1 = -5.5, dmu2 = +10.2, the root 1.9
         * below), fixed every wheel and left the problem to the safeguarded method (up to about
         * 500 law evaluations). The quick starts keep theta = 1 (they give up at any bound): with
         * Halley's form there too, 20 694 of 100 000 problems (power, n = 16) took more work than
         * with Chebyshev's step everywhere, against 2147 with the quick starts left alone. L
         * compares the multiplier's parts of the step only: where dmu1 is near 0 and the slips
         * are far off, L can be large and theta small (the correction then nearly dropped: a
         * Newton step; measured on 445 of 450 101 informed steps, theta < 0.1), which the
         * convergence test and the safeguarded method still cover */
        const double dmu2_c = (Bh - H) / A, L = dmu1 != 0.0 ? dmu2_c / dmu1 : 0.0;
        const double theta = !quick && L < -0.5 ? 1.0 / (1.0 - L) : 1.0;
        const double dmu2 = theta * dmu2_c;
        mu += dmu1 + dmu2;
        int clipped = 0;
        double G_rest = 0.0, g_rest = 0.0; /* bounds of the step's remainders */
        for (size_t i = 0; i < c->n; ++i) {
            if (fixed[i])
                continue;
            const double ds2 = theta * (dmu2_c - h[i]) * inv_d[i], ds = ds1[i] + ds2;
            const double cross = fabs(2.0 * ds1[i] * ds2 + ds2 * ds2), cube = fabs(ds * ds * ds);
            const double q = 1.0 - s[i], k = c->w[i].k;
            /* |F'''| = k^2 F'; |ln m'''| <= 3 (2/q + k) ln m'' (mean-speed and power, s >= 0);
             * theta < 1 leaves (1 - theta) of the second-order residuals h_i, H uncancelled */
            G_rest += 0.5 * k * dF[i] * cross + k * k * dF[i] * cube / 6.0 +
                      (1.0 - theta) * 0.5 * k * dF[i] * ds1[i] * ds1[i];
            g_rest = opt_max(g_rest, 0.5 * c2[i] * cross + 0.5 * (2.0 / q + k) * c2[i] * cube +
                                         (1.0 - theta) * h[i]);
            s[i] += ds;
            if (!(s[i] > c->lo[i]) || !(s[i] < c->hi[i])) { /* past a bound: fixed there */
                if (quick)
                    return 0;
                fixed[i] = s[i] < c->hi[i] ? -1 : 1;
                s[i] = fixed[i] < 0 ? c->lo[i] : c->hi[i];
                F_fix[i] = fixed[i] < 0 ? c->F_lo[i] : c->F_hi[i];
                clipped = 1;
            }
        }
        /* the step lands within a tenth of the tolerances: accepted without another evaluation,
         * unless it changed the active set or a fixed wheel's KKT sign is wrong */
        if (!clipped && G_rest <= 0.1 * c->ftol_N && g_rest <= 0.1 * g_tol * (1.0 + fabs(mu)) &&
            kkt_signs_hold(c, fixed, mu, !quick))
            break;
        if (it == steps - 1)
            return 0;
    }
    memcpy(c->s, s, c->n * sizeof s[0]);
    c->mu = mu;
    c->have_mu = 1;
    return 1;
}

/* Bounds on G at a multiplier mu without a slip solve: a wheel is at its upper bound where
 * mu >= L_hi, at its lower one where mu <= L_lo, and in between its force lies between the two
 * (F rises with s); returns -1 where the upper bound proves G < 0, +1 where the lower bound
 * proves G >= 0, 0 where they do not decide. */
static int force_gap_sign(const opt_ctx *c, double mu)
{
    double G_low = -c->veh->F_sum_N, G_up = -c->veh->F_sum_N;
    for (size_t i = 0; i < c->n; ++i) {
        G_low += mu >= c->L_hi[i] ? c->F_hi[i] : c->F_lo[i];
        G_up += mu <= c->L_lo[i] ? c->F_lo[i] : c->F_hi[i];
    }
    return G_up < 0.0 ? -1 : G_low >= 0.0 ? 1 : 0;
}

/* The safeguarded method: safeguarded Newton in mu on G, which is monotone (bisection where a
 * step is not safe). From a warm mu inside [mu_a, mu_b] directly; otherwise first the
 * breakpoint segment where G changes sign, by bisection over the sorted breakpoints, each
 * decided by force_gap_sign's bounds where they can (no work) and else by an evaluation of G
 * (slow slip solves at far breakpoints: measured, up to about 390 law evaluations at n = 16),
 * then Newton on it from its evaluated lower end. */
static vds_status bracketed_solve(opt_ctx *c, double mu_a, double G_a, double mu_b, double G_b)
{
    breakpoint bp[2 * VDS_MAX_WHEELS];
    const size_t m = sorted_breakpoints(c, bp);
    double dG, dG_a = 0.0;
    size_t lo = 0, hi = m; /* G(bp[lo-1]) < 0 <= G(bp[hi]) in index terms, lo..hi-1 unknown */
    int a_evaluated = 0, warm = 0;
    while (lo < hi) {
        const size_t mid = lo + (hi - lo) / 2;
        const int sign = force_gap_sign(c, bp[mid].L);
        if (sign != 0) {
            if (sign < 0) {
                mu_a = bp[mid].L;
                a_evaluated = 0;
                lo = mid + 1;
            } else {
                mu_b = bp[mid].L;
                G_b = 1.0; /* the sign is all the bracket needs of the upper end */
                hi = mid;
            }
            continue;
        }
        /* an evaluation is needed: none if the warm mu lies in the bracket found so far */
        if ((warm = c->have_mu && c->mu > mu_a && c->mu < mu_b))
            break;
        const double G = force_gap(c, bp[mid].L, &dG);
        if (G == 0.0) {
            c->mu = bp[mid].L;
            c->have_mu = 1;
            return VDS_OK;
        }
        if (G < 0.0) {
            mu_a = bp[mid].L;
            G_a = G;
            dG_a = dG;
            a_evaluated = 1;
            lo = mid + 1;
        } else {
            mu_b = bp[mid].L;
            G_b = G;
            hi = mid;
        }
    }
    const int segment = lo >= hi; /* the bracket is one segment between neighbouring breakpoints */
    warm = warm || (c->have_mu && c->mu > mu_a && c->mu < mu_b);
    if (!warm && !a_evaluated) { /* G < 0 there by the bounds: its value for Newton's start */
        G_a = force_gap(c, mu_a, &dG_a);
        if (!(G_a < 0.0)) { /* rounding of the bounds' sums: the root is at mu_a (its slips in
                               c->s from force_gap) */
            c->mu = mu_a;
            c->have_mu = 1;
            return isnan(G_a) ? VDS_ERR_NO_CONVERGENCE : VDS_OK;
        }
    }
    vds_root_opts o = c->roots;
    o.tol_x_abs = c->p->tol_rel;
    o.tol_f = c->ftol_N;
    vds_root r;
    vds_root_set(&r, segment ? VDS_ROOT_NEWTON_MONOTONE : VDS_ROOT_NEWTON, mu_a, G_a, mu_b, G_b,
                 &o);
    /* the start: the warm mu when it is inside (a bracket of several segments may hold
     * breakpoints: the safeguard handles the kinks), else the segment's lower end, which is
     * evaluated: between two neighbouring breakpoints every free wheel stays free and G is
     * concave in mu (F concave in s, s concave in mu: ln m convex in s), so the Newton steps
     * from there rise to the root monotonically (the slope at a breakpoint is one-sided: the
     * first step may overshoot, into the bracket's other part); else the middle */
    double mu = warm ? c->mu : 0.5 * (mu_a + mu_b);
    if (!warm && dG_a > 0.0) {
        vds_root_take(&r, mu_a, G_a, dG_a);
        mu = vds_root_next(&r);
    }
    for (;;) {
        const double G = force_gap(c, mu, &dG);
        vds_root_take(&r, mu, G, dG);
        const vds_root_outcome out = vds_root_test(&r);
        if (out == VDS_ROOT_CAP)
            return VDS_ERR_NO_CONVERGENCE;
        if (out != VDS_ROOT_CONTINUE)
            break;
        mu = vds_root_next(&r);
    }
    c->mu = mu;
    c->have_mu = 1;
    return VDS_OK;
}

/* Cold starting slips: a force split in proportion to capacity (equal slips), clipped. */
static void cold_slips(opt_ctx *c)
{
    const double ks = -log1p(-c->veh->F_sum_N / c->scale_N); /* F_i / F_max,i = F_sum / scale */
    for (size_t i = 0; i < c->n; ++i)
        c->s[i] = fmin(fmax(ks / c->w[i].k, c->lo[i]), c->hi[i]);
}

/* A cold starting multiplier for the informed start: the mean ln m at the cold slips. */
static double cold_mu(opt_ctx *c)
{
    cold_slips(c);
    double mu = 0.0;
    for (size_t i = 0; i < c->n; ++i)
        mu += opt_ln_m(c, i, c->s[i], NULL) / (double)c->n;
    return mu;
}

vds_status opt_kkt_inner(opt_ctx *c)
{
    c->unique_mu = 1;
    for (size_t i = 0; i < c->n; ++i)
        if (!(c->lo[i] <= c->hi[i]))
            return VDS_INFEASIBLE;
    if (c->cost == VDS_NORM_RATIO_SUM && ratio_sum_all_free(c))
        return VDS_OK;
    if (c->cost != VDS_NORM_RATIO_SUM && !c->forces_ready) {
        /* mean-speed, power at the V-free bounds: the quick joint iteration first */
        const int cold = !(c->have_mu && isfinite(c->mu));
        if (cold)
            cold_slips(c);
        if (joint_newton(c, c->mu, cold ? JN_QUICK_COLD : JN_QUICK_WARM))
            return VDS_OK;
    }
    bound_values(c);
    const double F_sum = c->veh->F_sum_N;
    double F_lo = 0.0, F_hi = 0.0, mu_a = HUGE_VAL, mu_b = -HUGE_VAL;
    for (size_t i = 0; i < c->n; ++i) {
        F_lo += c->F_lo[i];
        F_hi += c->F_hi[i];
        mu_a = fmin(mu_a, c->L_lo[i]);
        mu_b = fmax(mu_b, c->L_hi[i]);
    }
    if (F_sum < F_lo - c->ftol_N || F_sum > F_hi + c->ftol_N)
        return VDS_INFEASIBLE;
    if (F_sum <= F_lo + c->ftol_N || F_sum >= F_hi - c->ftol_N) {
        /* every wheel at one of its bounds meets the force balance to its tolerance: the KKT
         * point, its multiplier the end of the breakpoints (unique unless the balance is exact
         * there). A search for the root next to that end bisected toward it: about 40
         * evaluations of G (measured at n = 2 and 16) */
        const int low = F_sum <= F_lo + c->ftol_N;
        c->unique_mu = !(F_sum <= F_lo || F_sum >= F_hi);
        for (size_t i = 0; i < c->n; ++i)
            c->s[i] = low ? c->lo[i] : c->hi[i];
        c->mu = low ? mu_a : mu_b;
        c->have_mu = 1;
        return VDS_OK;
    }
    if (c->cost == VDS_NORM_RATIO_SUM) {
        ratio_sum_sweep(c, c->dF_lo, c->dF_hi);
        return VDS_OK;
    }
    const double mu0 = c->have_mu && c->mu > mu_a && c->mu < mu_b ? c->mu : cold_mu(c);
    if (joint_newton(c, mu0, JN_INFORMED))
        return VDS_OK;
    /* at mu_a every wheel is at its lower bound, at mu_b at its upper one */
    return bracketed_solve(c, mu_a, F_lo - F_sum, mu_b, F_hi - F_sum);
}

/* Do the V-dependent bounds hold at the V-free solution (c->s, V)? */
static int speed_bounds_hold(opt_ctx *c, double V)
{
    const double tol = 1e-12;
    for (size_t i = 0; i < c->n; ++i) {
        const opt_wheel *w = &c->w[i];
        const double u = c->veh->omega0_rad_s * w->r * (1.0 - c->s[i]) / V;
        if (u < w->u_lo * (1.0 - tol) || u > w->u_max * (1.0 + tol))
            return 0;
        if (isfinite(w->P_max) &&
            opt_force(c, i, c->s[i], NULL) * V / (1.0 - c->s[i]) > w->P_max * (1.0 + tol))
            return 0;
    }
    return 1;
}

/* The search value at speed V: negative at or below the optimum speed, positive above it
 * (too fast for the bounds, or over the budget); never zero. Leaves V's solution in c->s when
 * *fits is set (the bounds admit F_sum and the inner minimum fits the budget). */
static double probe(opt_ctx *c, double V, int *fits, double *slope)
{
    double m;
    *fits = 0;
    *slope = 0.0;
    const int side = opt_speed_side(c, V, 0, &m);
    c->last_side = side;
    if (side == 2) {
        c->box_empty = 1; /* no speed fits at all */
        return 1.0 - m;
    }
    if (side < 0)
        return m - 1.0; /* too slow for the ratio bounds: the optimum is faster */
    if (side > 0)
        return 1.0 - m;
    if (opt_kkt_inner(c) != VDS_OK)
        return 1.0; /* the edge of the box, to rounding: treat as too fast */
    const double psi = c->p->norm == VDS_NORM_NONE ? -1.0 : opt_budget_gap(c, V);
    *fits = psi <= 0.0;
    if (c->p->norm != VDS_NORM_NONE)
        *slope = c->unique_mu ? opt_psi_slope(c, V, exp(c->mu), 0) : 0.0;
    if (*fits && V > c->V_fit) { /* the fastest fitting point so far: the answer's candidate */
        c->V_fit = V;
        c->mu_fit = c->mu;
        memcpy(c->s_fit, c->s, c->n * sizeof c->s[0]);
    }
    return psi <= 0.0 ? psi - 1e-300 : psi;
}

/* ln V of the outer search's variable x: x itself (edge 0), or next to the box's top edge
 * (t_h = ln V_high) ln V_high - x^2 (edge 1) or ln V_high - e^{-x} (edge 2); and d ln V / dx. */
static double outer_t(int edge, double t_h, double x)
{
    return edge == 2 ? t_h - exp(-x) : edge ? t_h - x * x : x;
}
static double outer_dt(int edge, double x) { return edge == 2 ? exp(-x) : edge ? -2.0 * x : 1.0; }

/* The largest V with probe <= 0, below V_top: a bracket from V_top down (the bounds usually cut
 * the V-free optimum by little), the box's switch speeds where the bracket jumps, then
 * safeguarded Newton with Illinois fallbacks in ln V, or next to the box's top edge in
 * x = -sqrt(ln V_high - ln V) (ratio-sum) or -ln(ln V_high - ln V) (mean-speed, power). */
static vds_status outer_search(opt_ctx *c, double V_top, double *V_out)
{
    static const double steps[] = {1.0, 1.0 - 1e-3, 1.0 - 3e-2, 0.8, 0.5, 0.2};
    const double V_ref = c->veh->omega0_rad_s * c->w[0].r / c->veh->u_fd;
    const double V_small = 1e-12 * V_ref;
    double V_hi = V_top, f_hi = 1.0, V_lo = V_top, f_lo = 1.0, d_lo = 0.0;
    int hi_side = 1;
    int fits = 0;
    c->V_fit = 0.0;
    c->box_empty = 0;
    double d_hi = 0.0;
    for (int k = 0;; ++k) {
        /* a Newton step from a point over the budget (aimed 20 % beyond the root, so that it
         * lands below it), or on the upper-type margin from a point too fast for the bounds
         * (aimed 10 % beyond its root, inside the box), else the next factor of the list. A
         * step on psi that would divide V by more than 1 / OUTER_FACTOR_MIN is not taken (psi's
         * tangent far from the root); one on the margin is cut to that factor: the margin's
         * tangent overshoots into the box, and the list's factors near 1 would creep toward it
         * (measured at n = 16, none: 4 probes of 16 power-cap solves each, then this factor) */
        double newton =
            k > 0 && hi_side == 0 && d_hi > 0.0 ? exp(-(1.0 + OUTER_PSI_AIM) * f_hi / d_hi) : 0.0;
        if (k > 0 && hi_side > 0 && c->side_slope < 0.0) /* f_hi = 1 - margin, margin < 0 */
            newton = fmax(exp(-(1.0 + OUTER_MARGIN_AIM) * (1.0 - f_hi) / c->side_slope),
                          OUTER_FACTOR_MIN);
        if (k >= c->roots.max_iter) { /* Newton's factors can lie near 1: the probes capped */
            c->capped = 1;
            return VDS_ERR_NO_CONVERGENCE;
        }
        V_lo = k == 0                        ? V_top
               : newton >= OUTER_FACTOR_MIN ? V_hi * newton
               : k < 6                      ? V_top * steps[k]
                                            : V_lo * 0.1;
        if (!(V_lo < V_hi) && k > 0)
            V_lo = V_hi * steps[k < 6 ? k : 5];
        if (V_lo < V_small)
            return VDS_INFEASIBLE;
        f_lo = probe(c, V_lo, &fits, &d_lo);
        if (c->box_empty)
            return VDS_INFEASIBLE;
        if (f_lo < 0.0)
            break;
        V_hi = V_lo;
        f_hi = f_lo;
        d_hi = d_lo;
        hi_side = c->last_side;
    }
    if (V_lo == V_top && fits) { /* the top itself fits */
        *V_out = V_top;
        return VDS_OK;
    }
    if (!fits) {
        /* the bracket jumped from above the budget (or too fast) to too slow: the slowest speed
         * the ratio bounds admit, V_low, decides. Its switch by regula falsi on the smooth
         * lower-type margin, not by bisection on the jump; then psi there. */
        V_lo = opt_switch_speed(c, 0, 0, V_lo, V_hi);
        f_lo = probe(c, V_lo, &fits, &d_lo);
        for (int k = 0; c->last_side < 0 && k < OPT_EDGE_STEPS && V_lo < V_hi; ++k)
            f_lo = probe(c, V_lo *= 1.0 + 1e-15 * (double)(1 << (k < 30 ? k : 30)), &fits, &d_lo);
        if (!fits)
            return VDS_INFEASIBLE; /* over the budget at the slowest admissible speed */
    }
    /* psi is a relative gap computed from n wheels' terms and from the inner solve, whose force
     * balance and marginal costs carry their own tolerances: near the root it is noise of up to
     * a few 1e-12 (measured: +-1.8e-12 for power at n = 2). So |psi| <= OPT_BUDGET_TOL (the
     * budget met to a relative 1e-12) or a bracket narrower than OPT_SPEED_TOL in ln V ends the
     * search, where a tolerance in V at rounding level would chase the noise (about 7 probes) */
    vds_root_opts o = c->roots;
    o.tol_x_abs = fmax(c->p->tol_rel, OPT_SPEED_TOL);
    o.tol_x_rel = 0.0;
    o.tol_f = OPT_BUDGET_TOL;
    if (hi_side != 0) {
        /* the upper end is too fast for the bounds: the top of the box, V_high, by regula falsi on
         * the smooth upper-type margin; it is the answer if it fits, else the budget's root lies
         * below it, where psi is continuous */
        double V_high = opt_switch_speed(c, 1, 0, V_lo, V_hi), d_high;
        double f_high = probe(c, V_high, &fits, &d_high);
        for (int k = 0; c->last_side > 0 && k < OPT_EDGE_STEPS && V_high > V_lo; ++k)
            /* the switch is exact to rounding: step inside it (the power caps' rounding) */
            f_high = probe(c, V_high *= 1.0 - 1e-15 * (double)(1 << (k < 30 ? k : 30)), &fits,
                           &d_high);
        if (fits) {
            *V_out = c->V_fit;
            memcpy(c->s, c->s_fit, c->n * sizeof c->s[0]);
            c->mu = c->mu_fit;
            return VDS_OK;
        }
        V_hi = V_high;
        f_hi = f_high;
    }
    /* safeguarded Newton with psi's slope where the probe has one; where its step is not safe
     * (or there is no slope: a multiplier that is not unique) an Illinois step, not a bisection
     * (roots.h, VDS_ROOT_NEWTON_ILLINOIS). The variable is ln V, or, when the bracket ends at
     * the top of the box (hi_side), x = -sqrt(ln V_high - ln V): next to that edge psi rises like
     * a square root (its slope in ln V grows without bound, so Newton steps from below fall
     * short and from above overshoot), and in x it is smooth. With
     * ln V = ln V_high - x^2 the slope in x is -2 x d psi / d ln V, and a bracket [x_a, x_b] is
     * x_a^2 - x_b^2 wide in ln V, the width the tolerance applies to. For mean-speed and power
     * the variable is x = -ln(ln V_high - ln V) instead: where a cap decides the speed their
     * multiplier grows like 1 / (distance to the edge) and psi rises like a sigmoid in the log
     * of that distance, on which Newton's steps in -sqrt fell short from below, one after the
     * other (measured over 100 000 problems per n: the most work at n = 2 483 to 390
     * (mean-speed) and 414 to 361 (power), at n = 12 1458 to 1235 (power); mean-speed at n = 8
     * 1034 to 1085, every mean within 0.1 %; for ratio-sum -ln took more, 1060 to 1403 at
     * n = 16). Its upper end is V_high less a thousandth of the tolerance (x finite). */
    /* the steps aim at psi = -OPT_BUDGET_TOL / 2 (the value f + aim, its tolerance half
     * OPT_BUDGET_TOL): converged there, psi is within [-OPT_BUDGET_TOL, 0] and the point fits.
     * Aimed at psi = 0, Newton converges from above as often as from below, and a point just
     * over the budget took one more probe below it (measured: on most of the worst problems) */
    const double aim = 0.5 * OPT_BUDGET_TOL;
    o.tol_f = aim;
    /* next to the top edge: in x = -sqrt(ln V_high - ln V) for ratio-sum, in
     * x = -ln(ln V_high - ln V) for mean-speed and power (below) */
    const int edge = hi_side == 0 ? 0 : c->cost == VDS_NORM_RATIO_SUM ? 1 : 2;
    const double t_h = log(V_hi), tol_t = o.tol_x_abs;
    if (edge) {
        o.tol_x_abs = 0.0; /* the width in ln V is tested below */
        o.tol_x_rel = 0.0;
    }
    /* (V_lo can reach V_hi in the steps inside the edges above: then x_lo = 0, an empty bracket) */
    const double d_edge = t_h - log(V_lo); /* >= 0 */
    const double x_lo = edge == 2   ? -log(fmax(d_edge, 1e-300))
                        : edge == 1 ? -sqrt(fmax(d_edge, 0.0))
                                    : log(V_lo);
    /* the upper end: V_high itself (edge 2: a thousandth of the tolerance below it) */
    const double x_hi = edge == 2 ? fmax(-log(1e-3 * tol_t), x_lo) : edge ? 0.0 : t_h;
    vds_root r;
    vds_root_set(&r, VDS_ROOT_NEWTON_ILLINOIS, x_lo, f_lo + aim, x_hi, f_hi + aim, &o);
    vds_root_take(&r, x_lo, f_lo + aim, outer_dt(edge, x_lo) * d_lo);
    while (vds_root_test(&r) == VDS_ROOT_CONTINUE && !c->box_empty) {
        if (edge && (fabs(outer_t(edge, t_h, r.b) - outer_t(edge, t_h, r.a)) <= tol_t ||
                     (r.dfx != 0.0 && fabs(outer_dt(edge, r.x) * r.fx / r.dfx) <= tol_t)))
            break; /* bracketed, or the next Newton step is, within tol_t in ln V */
        const double x = vds_root_next(&r), f_before = r.fx;
        const int newton = r.have_x && r.dfx != 0.0 && x == r.x - r.fx / r.dfx;
        double slope;
        const double f = probe(c, exp(outer_t(edge, t_h, x)), &fits, &slope) + aim;
        vds_root_take(&r, x, f, outer_dt(edge, x) * slope);
        /* psi at the inner solves' noise: a Newton step aimed at psi's root that left psi, small
         * and of the same sign, more than half as large (a smooth psi that close to its root
         * falls quadratically). Near the root psi carries the inner solve's tolerances (up to
         * about 1.4e-10, measured at n = 16, where the search then took 4-5 more probes): the
         * step down below ends it */
        if (newton && fabs(f) <= OPT_PSI_NOISE && (f > 0.0) == (f_before > 0.0) &&
            fabs(f) > 0.5 * fabs(f_before))
            break;
    }
    if (vds_root_test(&r) == VDS_ROOT_CAP)
        c->capped = 1;
    /* Newton may converge from above (every point just over the budget): step down from the
     * root by its own error (in ln V) until a point fits */
    const double t_root = outer_t(edge, t_h, r.x);
    const double dt_dx = outer_dt(edge, r.x), dfdt = dt_dx != 0.0 ? r.dfx / dt_dx : 0.0;
    double delta = fmax(dfdt > 0.0 && r.fx > 0.0 ? 2.0 * r.fx / dfdt : 0.0, OPT_SPEED_TOL);
    for (int k = 0; k < OPT_EDGE_STEPS && c->V_fit < exp(t_root) && exp(t_root - delta) > c->V_fit;
         ++k, delta *= 10.0) {
        double slope;
        probe(c, exp(t_root - delta), &fits, &slope);
        if (fits)
            break;
    }
    /* the fastest point that fitted (the bracket's negative end, or below it): its own slips,
     * not a new solve there, whose rounding could fall on the other side of psi = 0 */
    if (!(c->V_fit > 0.0))
        return VDS_INFEASIBLE; /* the slowest speed the bounds admit is over the budget */
    memcpy(c->s, c->s_fit, c->n * sizeof c->s[0]);
    c->mu = c->mu_fit;
    *V_out = c->V_fit;
    return VDS_OK;
}

vds_status opt_kkt_solve(opt_ctx *c, double *V_out, int *speed_bounded)
{
    double V_top = HUGE_VAL;
    *speed_bounded = 1;
    if (c->p->norm != VDS_NORM_NONE) {
        /* fast path: the bounds that do not depend on V, then V from the budget */
        for (size_t i = 0; i < c->n; ++i) {
            c->lo[i] = opt_max(c->w[i].lo0, 0.0);
            c->hi[i] = c->w[i].hi0;
        }
        c->forces_ready = 0;
        const vds_status st = opt_kkt_inner(c);
        if (st != VDS_OK)
            return st;
        const double V = opt_speed_from_budget(c);
        if (c->p->norm == VDS_NORM_POWER && c->p->power_W >= 0.0 && c->veh->F_sum_N <= 0.0) {
            /* no load (or downhill): without skid every F_i >= 0, so no wheel has a force and
             * none needs power at any speed; a budget P >= 0 never binds and the bounds decide
             * (V from the budget is P / 0 here). (With skid a wheel can be made to drive by
             * its u_max while another brakes: skid.c) */
        } else if (!(V > 0.0) || !isfinite(V)) {
            return VDS_INFEASIBLE;
        } else if (speed_bounds_hold(c, V)) {
            *speed_bounded = 0;
            *V_out = V;
            return VDS_OK;
        } else {
            V_top = V; /* the V-free optimum bounds the speed from above */
        }
    }
    /* without skid V = omega_i r_i (1 - s_i) <= omega_0 r_i / u_lo,i for every wheel */
    for (size_t i = 0; i < c->n; ++i)
        V_top = fmin(V_top, c->veh->omega0_rad_s * c->w[i].r / c->w[i].u_lo);
    if (!isfinite(V_top)) /* no lower ratio bound (none needs one; a budget bounds V_top) */
        return VDS_INFEASIBLE;
    return outer_search(c, V_top, V_out);
}
