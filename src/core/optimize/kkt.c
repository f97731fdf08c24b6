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
 * mean-speed and power: s_i(mu) has no closed form. A joint Newton step on (s, mu) with the
 * active set of the current mu (at most OPT_JOINT_NEWTON_STEPS steps, from the warm start or a
 * proportional split) usually converges in 2-4 steps; otherwise the safeguarded method runs:
 * a bisection over the sorted breakpoints for the segment where G changes sign (at most
 * log2(2n) + 1 evaluations of G), then safeguarded Newton in mu on that segment (roots.h), each
 * evaluation solving every free wheel by safeguarded Newton. Both give the same KKT point.
 *
 * The outer problem: the bounds tighten as V rises and the budget c(V) falls, so
 * psi(V) = min sum phi(V) - c(V) rises with V and the optimum is its root, or the top of the
 * speed interval where the budget is not used up (a bound depending on V decides then).
 */
#include <math.h>
#include <string.h>

#include "optimize_impl.h"

/* Forces, slopes and ln m at the bounds; dF_lo/dF_hi into the arrays given (may be NULL). */
static void bound_values(opt_ctx *c, double *dF_lo, double *dF_hi)
{
    for (size_t i = 0; i < c->n; ++i) {
        double a, b;
        c->F_lo[i] = opt_force(c, i, c->lo[i], &a);
        c->F_hi[i] = opt_force(c, i, c->hi[i], &b);
        c->L_lo[i] = opt_ln_m(c, i, c->lo[i], NULL);
        c->L_hi[i] = opt_ln_m(c, i, c->hi[i], NULL);
        if (dF_lo)
            dF_lo[i] = a;
        if (dF_hi)
            dF_hi[i] = b;
    }
}

/* ratio-sum with every wheel free: the closed form; 0 if a slip leaves its bounds. */
static int ratio_sum_all_free(opt_ctx *c)
{
    double A = 0.0, B = 0.0;
    for (size_t i = 0; i < c->n; ++i) {
        A += c->w[i].F_max;
        B += c->w[i].r / c->w[i].k;
    }
    const double e = (A - c->veh->F_sum_N) / B; /* e^{-mu} = 1 / lambda */
    if (!(e > 0.0))
        return 0;
    const double mu = -log(e);
    double s[VDS_MAX_WHEELS];
    for (size_t i = 0; i < c->n; ++i) {
        const opt_wheel *w = &c->w[i];
        s[i] = (mu - w->log_r + w->log_slope0) / w->k;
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
        return fmin(fmax((mu - w->log_r + w->log_slope0) / w->k, c->lo[i]), c->hi[i]);
    }
    vds_root r;
    vds_root_set(&r, VDS_ROOT_NEWTON, c->lo[i], c->L_lo[i] - mu, c->hi[i], c->L_hi[i] - mu,
                 &c->roots);
    double s = c->s[i], d = 1.0;
    if (!(s > c->lo[i] && s < c->hi[i])) /* the law's linearization at s = 0 */
        s = fmin(fmax((mu + w->log_r + w->log_slope0) / (w->k + 2.0), c->lo[i]), c->hi[i]);
    for (;;) {
        const double g = opt_ln_m(c, i, s, &d) - mu;
        ++c->iterations;
        vds_root_take(&r, s, g, d);
        const vds_root_outcome o = vds_root_test(&r);
        if (o == VDS_ROOT_CAP)
            c->capped = 1;
        if (o != VDS_ROOT_CONTINUE)
            break;
        s = vds_root_next(&r);
    }
    *ds = 1.0 / d;
    return vds_root_x(&r);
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

/*
 * Joint Newton on (s_free, mu) with the active set of mu: ln m_i(s_i) = mu for the free wheels
 * and sum F_i = F_sum, linearized together (one law evaluation per wheel per step). Accepted
 * only if it converges with every free wheel strictly inside its bounds and the KKT signs of
 * the wheels at bounds hold; otherwise 0 and the safeguarded method runs (same KKT point).
 */
static int joint_newton(opt_ctx *c, double mu)
{
    const double F_sum = c->veh->F_sum_N;
    double s[VDS_MAX_WHEELS];
    int fixed[VDS_MAX_WHEELS];
    double ds;
    for (size_t i = 0; i < c->n; ++i) {
        fixed[i] = mu <= c->L_lo[i] ? -1 : mu >= c->L_hi[i] ? 1 : 0;
        s[i] = fixed[i] < 0 ? c->lo[i] : fixed[i] > 0 ? c->hi[i] : c->s[i];
        if (!fixed[i] && !(s[i] > c->lo[i] && s[i] < c->hi[i]))
            s[i] = wheel_slip_at(c, i, mu, &ds);
    }
    for (int it = 0; it < OPT_JOINT_NEWTON_STEPS; ++it) {
        double G = -F_sum, A = 0.0, B = 0.0, g[VDS_MAX_WHEELS], d[VDS_MAX_WHEELS], worst = 0.0;
        for (size_t i = 0; i < c->n; ++i) {
            double dF;
            G += fixed[i] < 0 ? c->F_lo[i] : fixed[i] > 0 ? c->F_hi[i] : opt_force(c, i, s[i], &dF);
            if (fixed[i])
                continue;
            g[i] = opt_ln_m(c, i, s[i], &d[i]) - mu;
            A += dF / d[i]; /* d(sum F)/d(mu) along the linearized slips */
            B += dF * g[i] / d[i];
            worst = fmax(worst, fabs(g[i]));
            ++c->iterations;
        }
        if (fabs(G) <= c->ftol_N && worst <= 4.0 * c->p->tol_rel * (1.0 + fabs(mu))) {
            for (size_t i = 0; i < c->n; ++i) /* KKT signs of the wheels at bounds */
                if ((fixed[i] < 0 && mu > c->L_lo[i]) || (fixed[i] > 0 && mu < c->L_hi[i]))
                    return 0;
            memcpy(c->s, s, c->n * sizeof s[0]);
            c->mu = mu;
            c->have_mu = 1;
            return 1;
        }
        if (!(A > 0.0))
            return 0;
        /* delta s_i = (delta mu - g_i) / d_i,  sum F'_i delta s_i = -G */
        const double dmu = (B - G) / A;
        mu += dmu;
        for (size_t i = 0; i < c->n; ++i) {
            if (fixed[i])
                continue;
            s[i] += (dmu - g[i]) / d[i];
            if (!(s[i] > c->lo[i] && s[i] < c->hi[i]))
                return 0;
        }
    }
    return 0;
}

/* The safeguarded method: the breakpoint segment where G changes sign by bisection over the
 * sorted breakpoints, then safeguarded Newton in mu on it. */
static vds_status bracketed_solve(opt_ctx *c, double mu_a, double mu_b)
{
    breakpoint bp[2 * VDS_MAX_WHEELS];
    const size_t m = sorted_breakpoints(c, bp);
    double dG, G_a = -1.0, G_b = 1.0;
    size_t lo = 0, hi = m; /* G(bp[lo-1]) < 0 <= G(bp[hi]) in index terms, lo..hi-1 unknown */
    while (lo < hi) {
        const size_t mid = lo + (hi - lo) / 2;
        const double G = force_gap(c, bp[mid].L, &dG);
        if (G == 0.0) {
            c->mu = bp[mid].L;
            c->have_mu = 1;
            return VDS_OK;
        }
        if (G < 0.0) {
            mu_a = bp[mid].L;
            G_a = G;
            lo = mid + 1;
        } else {
            mu_b = bp[mid].L;
            G_b = G;
            hi = mid;
        }
    }
    vds_root_opts o = c->roots;
    o.tol_x_abs = c->p->tol_rel;
    o.tol_f = c->ftol_N;
    vds_root r;
    vds_root_set(&r, VDS_ROOT_NEWTON, mu_a, G_a, mu_b, G_b, &o);
    double mu = c->have_mu && c->mu > mu_a && c->mu < mu_b ? c->mu : 0.5 * (mu_a + mu_b);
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

/* A cold starting multiplier: the mean ln m of a force split in proportion to capacity. */
static double cold_mu(opt_ctx *c)
{
    double mu = 0.0;
    for (size_t i = 0; i < c->n; ++i) {
        const double share = c->veh->F_sum_N * c->w[i].F_max / c->scale_N;
        const double s0 = fmin(fmax(-log1p(-share / c->w[i].F_max) / c->w[i].k, c->lo[i]), c->hi[i]);
        c->s[i] = s0;
        mu += opt_ln_m(c, i, s0, NULL) / (double)c->n;
    }
    return mu;
}

vds_status opt_kkt_inner(opt_ctx *c)
{
    for (size_t i = 0; i < c->n; ++i)
        if (!(c->lo[i] <= c->hi[i]))
            return VDS_INFEASIBLE;
    if (c->cost == VDS_NORM_RATIO_SUM && ratio_sum_all_free(c))
        return VDS_OK;
    double dF_lo[VDS_MAX_WHEELS], dF_hi[VDS_MAX_WHEELS];
    bound_values(c, dF_lo, dF_hi);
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
    if (F_sum <= F_lo || F_sum >= F_hi) { /* every wheel at one of its bounds */
        const int low = F_sum <= F_lo;
        for (size_t i = 0; i < c->n; ++i)
            c->s[i] = low ? c->lo[i] : c->hi[i];
        c->mu = low ? mu_a : mu_b;
        c->have_mu = 1;
        return VDS_OK;
    }
    if (c->cost == VDS_NORM_RATIO_SUM) {
        ratio_sum_sweep(c, dF_lo, dF_hi);
        return VDS_OK;
    }
    const double mu0 = c->have_mu && c->mu > mu_a && c->mu < mu_b ? c->mu : cold_mu(c);
    if (joint_newton(c, mu0))
        return VDS_OK;
    return bracketed_solve(c, mu_a, mu_b);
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

/* Inner solve at speed V with that speed's bounds; psi(V) (+HUGE_VAL if infeasible). */
static vds_status solve_at_speed(opt_ctx *c, double V, double *psi)
{
    opt_bounds_at_speed(c, V, 0);
    const vds_status st = opt_kkt_inner(c);
    *psi = st == VDS_OK ? opt_budget_gap(c, V) : HUGE_VAL;
    return st;
}

/* The largest V in [V_low, V_high] with psi(V) <= 0, psi(V_low) <= 0 < psi(V_high): regula falsi
 * in ln V (roots.h); the feasible end of the final bracket. */
static double budget_root(opt_ctx *c, double V_low, double f_low, double V_high, double f_high)
{
    vds_root_opts o = c->roots;
    o.tol_x_abs = c->p->tol_rel;
    o.tol_x_rel = 0.0;
    vds_root r;
    /* feasible points (psi <= 0) are negative values, never zero */
    vds_root_set(&r, VDS_ROOT_ILLINOIS, log(V_low), f_low - 1e-300, log(V_high), f_high, &o);
    for (;;) {
        const double t = vds_root_next(&r);
        double f;
        if (solve_at_speed(c, exp(t), &f) != VDS_OK)
            f = HUGE_VAL;
        vds_root_take(&r, t, f <= 0.0 ? f - 1e-300 : f, 0.0);
        const vds_root_outcome out = vds_root_test(&r);
        if (out == VDS_ROOT_CAP)
            c->capped = 1;
        if (out != VDS_ROOT_CONTINUE)
            break;
    }
    return exp(r.fa < 0.0 ? r.a : r.b);
}

vds_status opt_kkt_solve(opt_ctx *c, double *V_out, int *speed_bounded)
{
    double V_top = HUGE_VAL, psi;
    *speed_bounded = 1;
    if (c->p->norm != VDS_NORM_NONE) {
        /* fast path: the bounds that do not depend on V, then V from the budget */
        for (size_t i = 0; i < c->n; ++i) {
            c->lo[i] = fmax(c->w[i].lo0, 0.0);
            c->hi[i] = c->w[i].hi0;
        }
        const vds_status st = opt_kkt_inner(c);
        if (st != VDS_OK)
            return st;
        const double V = opt_speed_from_budget(c);
        if (c->p->norm == VDS_NORM_POWER && c->p->power_W == 0.0 && c->veh->F_sum_N <= 0.0) {
            V_top = HUGE_VAL; /* no load, no power: the budget never binds, the bounds decide */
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
    double V_low, V_high;
    vds_status st = opt_speed_interval(c, V_top, 0, &V_low, &V_high);
    if (st != VDS_OK)
        return st;
    st = solve_at_speed(c, V_high, &psi);
    for (int it = 0; st != VDS_OK && it < OPT_EDGE_STEPS; ++it) /* step inside the rounding edge */
        st = solve_at_speed(c, V_high *= 1.0 - 1e-15 * (double)(1 << (it < 30 ? it : 30)), &psi);
    if (st != VDS_OK)
        return st;
    if (c->p->norm == VDS_NORM_NONE || psi <= 0.0) {
        *V_out = V_high; /* the top speed fits the budget: a bound depending on V decides */
        return VDS_OK;
    }
    double psi_low;
    if (solve_at_speed(c, V_low, &psi_low) != VDS_OK || !(psi_low <= 0.0))
        return VDS_INFEASIBLE;
    const double V = budget_root(c, V_low, psi_low, V_high, psi);
    if (solve_at_speed(c, V, &psi) != VDS_OK)
        return VDS_ERR_NO_CONVERGENCE;
    *V_out = V;
    return VDS_OK;
}
