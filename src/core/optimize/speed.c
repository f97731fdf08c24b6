/*
 * Bounds that depend on the speed V, and the interval of speeds where they admit a solution.
 *
 * With x_i = V / (omega_0 r_i), a ratio u_i = (1 - s_i) / x_i, so the bounds of wheel i at V are
 *   lower  lo_i = max(lo0_i, 1 - u_max x_i)                  (lo0_i = 0 without skid)
 *   upper  hi_i = min(hi0_i, 1 - u_lo x_i, s_P(V))           (s_P: the driving-power cap)
 * both fall as V rises (1 - u x falls; the power cap F(s_P) = P_max (1 - s_P) / V too). The
 * bounds admit sum F = F_sum on an interval [V_low, V_high]: above V_low the "lower-type"
 * conditions hold (every hi_i >= 1 - u_max x_i, sum F(lo) <= F_sum), below V_high the
 * "upper-type" ones (every hi_i >= lo0_i, sum F(hi) >= F_sum). Each margin is the smallest of
 * monotone quantities (slip gaps, force gaps relative to sum mu R_z), so it changes sign once,
 * and its switch (opt_switch_speed) is found by safeguarded Newton in ln V aimed at the nearest
 * zero of its terms' tangents, with Illinois fallbacks (roots.h).
 */
#include <float.h>
#include <math.h>

#include "optimize_impl.h"

/* Largest s in [0, s_cap] with F(s) V / (1 - s) <= P_max: the driving-power limit.
 * g(s) = F(s) - Q (1 - s), Q = P_max / V, is increasing and concave on s >= 0 (F' > 0, F'' < 0),
 * so a Newton step from a point left of the root (g < 0) lands left of it again (the tangent lies
 * above g): the iteration rises monotonically to the root, every evaluated point left of it
 * satisfies the limit, and a step reaching s_cap proves g(s_cap) <= 0 (the cap does not bind)
 * without evaluating there. A start right of the root takes one step to its left (clamped at
 * s = 0, where g = -Q < 0). The start: the Newton step of this Q's g from the wheel's last cap,
 * whose force and slope are kept (or from s = 0, F = 0, F' = slope0): no evaluation, and left of
 * the root wherever that point lies (the tangent of a concave g lies above it), so that a start
 * at or beyond s_cap already proves the cap does not bind. (The last cap moved by its slope
 * ds_P/dV, the start before, could land right of the root: one evaluation more, and at a
 * factor of 5 in V the linear move was far off: 4-7 evaluations per cap at n = 2.)
 * "Left of the root" is to rounding: g is a difference of two terms of about F, whose last bits
 * are noise (about 1e-12 N), so a point where g is within 4 ulps of those terms above 0 is on
 * the root (the limit holds to rounding: P within about 2e-15 of P_max, relative, in the
 * solver's values). Asking for g < 0 there stepped back and forth across the root at the
 * tolerance's own scale (1e-15 in s against g's noise of about that much): 3 evaluations per cap
 * where 1 or 2 suffice, 26 % of the work of the benchmark's hardest mean-speed problem at
 * n = 16. */
static double slip_at_power(opt_ctx *c, size_t i, double V, double s_cap)
{
    const double Q = c->w[i].P_max / V; /* limit on F / (1 - s) [N] */
    double s = c->s_P[i] > 0.0 ? c->s_P[i] + (Q * (1.0 - c->s_P[i]) - c->F_P[i]) / (c->dF_P[i] + Q)
                               : 0.0;
    if (!(s > 0.0)) /* the tangent's root below s = 0: the Newton step from s = 0 */
        s = Q / (c->w[i].slope0 + Q);
    if (s >= s_cap)
        return s_cap; /* left of the root: the limit holds at s_cap */
    if (!(s > 0.0))
        s = 0.5 * s_cap;
    double last = HUGE_VAL; /* the last step from the left */
    for (int it = 0;; ++it) {
        if (it >= c->roots.max_iter) {
            c->capped = 1;
            return 0.0;
        }
        double dF;
        const double F = opt_force(c, i, s, &dF), g = F - Q * (1.0 - s), step = -g / (dF + Q);
        if (!(g < 0.0)) { /* right of the root (or on it): a step to its left, at least a few
                             ulps (at the root, rounding can leave g >= 0 with a tiny step;
                             a back step of 4 tol_rel s instead, more than that tolerance,
                             took two more evaluations to come back within it) */
            if (g <= 4.0 * DBL_EPSILON * (F + Q * (1.0 - s)))
                break; /* on the root to rounding (above) */
            s = fmax(fmin(s + step, s * (1.0 - 4.0 * DBL_EPSILON * (double)(it + 1))), 0.0);
            continue; /* s = 0 is left of the root: g(0) = -Q < 0 */
        }
        if (s + step >= s_cap)
            return s_cap; /* the root is at or beyond s_cap: the limit holds there */
        /* g(s) < 0, so the limit holds at s: done within the tolerance of the root, or when a
         * step already within 1e-8 s no longer halves (rounding: quadratic convergence is over;
         * far from the root the steps may grow, as g' falls) */
        if (fabs(step) <= c->p->tol_rel * s || (fabs(step) > 0.5 * last && fabs(step) <= 1e-8 * s))
            break;
        /* the step's own point without an evaluation when its error is within the tolerance:
         * from the left of the root, root - (s + h) = k F'(xi) (root - s)^2 / (2 (F'(s) + Q))
         * <= 0.8 k h^2 for k h <= 0.1 (F'' = -k F', F' falls with s); its force and slope by
         * Taylor's series from s (the next terms, (k h)^3 / 6 relative, are below rounding at
         * the default tol_rel; the truncated series overestimates F and F', so the check below
         * errs on the safe side), accepted where the limit still holds there in these values,
         * to rounding (above) */
        const double h = step, k = c->w[i].k;
        if (k * h <= 0.1 && k * h * h <= c->p->tol_rel * (s + h)) {
            const double F_h = F + dF * h * (1.0 - 0.5 * k * h + k * k * h * h / 6.0);
            if (F_h - Q * (1.0 - (s + h)) <= 4.0 * DBL_EPSILON * (F_h + Q * (1.0 - (s + h)))) {
                opt_force_set(c, i, s + h, F_h, dF * (1.0 - k * h + 0.5 * k * k * h * h));
                s += h;
                break;
            }
        }
        last = fabs(step);
        s += step;
    }
    double dF;
    c->F_P[i] = opt_force(c, i, s, &dF); /* the slope there: cached, the last point evaluated */
    c->dF_P[i] = dF;
    c->s_P[i] = s;
    c->V_P[i] = V;
    c->dsP_dV[i] = -Q * (1.0 - s) / (V * (dF + Q));
    return s;
}

void opt_bounds_at_speed(opt_ctx *c, double V, int skid)
{
    for (size_t i = 0; i < c->n; ++i) {
        const opt_wheel *w = &c->w[i];
        const double x = V / (c->veh->omega0_rad_s * w->r);
        const double L0 = skid ? w->lo0 : fmax(w->lo0, 0.0);
        /* each bound and its slope in ln V: the ratio bounds 1 - u x move by -u x, the power
         * cap by V ds_P/dV, the rest not at all */
        double hi = w->hi0, dhi = 0.0;
        if (1.0 - w->u_lo * x < hi) {
            hi = 1.0 - w->u_lo * x;
            dhi = -w->u_lo * x;
        }
        if (isfinite(w->P_max) && hi > 0.0) {
            const double s_P = slip_at_power(c, i, V, hi);
            if (s_P < hi) {
                hi = s_P;
                dhi = V * c->dsP_dV[i];
            }
        }
        const double lo_u = 1.0 - w->u_max * x;
        c->lo_u[i] = lo_u; /* margins_at's slip gap reads this very value */
        c->lo[i] = fmax(L0, lo_u);
        c->dlo[i] = lo_u > L0 ? -w->u_max * x : 0.0;
        c->hi[i] = hi;
        c->dhi[i] = dhi;
    }
    c->forces_ready = 0;
}

/* The box conditions at speed V (its bounds into c->lo, c->hi), each margin the smallest of its
 * terms, with that term's slope in ln V:
 *   lower-type (>= 0 where they hold, above a speed): the wheels' slip gaps hi_i - (1 - u_max x_i)
 *     and the force gap (F_sum - sum F(lo)) / sum mu R_z;
 *   upper-type (>= 0 where they hold, below a speed): the slip gaps hi_i - lo0_i and
 *     (sum F(hi) - F_sum) / sum mu R_z;
 * each term monotone in V. Only the margins asked for (low, high) are computed, with the forces
 * at their bounds, into c->F_lo, c->dF_lo (low) and c->F_hi, c->dF_hi (high); forces_ready is
 * set when both were. */
typedef struct {
    double m_low, d_low, m_high, d_high;
    double t_low, t_high; /* the nearest zero of a term's tangent, in ln V from V (see below) */
} box_margins;

/* One term m (slope dm in ln V) of a margin: the margin (*m_min, *d_min) is the smallest term
 * with its slope. The terms are all falling (upper-type) or all rising (lower-type) in ln V, so
 * the switch is the first zero of a term: the nearest zero of the terms' tangents (*t, the
 * smallest for falling terms, the largest for rising ones) estimates it, where the
 * active term's tangent can aim at a zero far beyond another term's (measured at n = 16: 14
 * margin evaluations for one switch, the Illinois fallbacks creeping by 9 % steps). */
static void margin_term(double m, double dm, int falling, double *m_min, double *d_min,
                        double *t)
{
    if (falling ? dm < 0.0 : dm > 0.0) {
        const double t_m = -m / dm;
        *t = falling ? fmin(*t, t_m) : fmax(*t, t_m);
    }
    if (m < *m_min) { /* the smallest term, with its slope */
        *m_min = m;
        *d_min = dm;
    }
}

static box_margins margins_at(opt_ctx *c, double V, int skid, int low, int high)
{
    opt_bounds_at_speed(c, V, skid);
    box_margins b = {HUGE_VAL, 0.0, HUGE_VAL, 0.0, -HUGE_VAL, HUGE_VAL};
    double F_lo = 0.0, F_hi = 0.0, dF_lo = 0.0, dF_hi = 0.0; /* sums, slopes in ln V */
    for (size_t i = 0; i < c->n; ++i) {
        if (low) {
            /* the slip gap from opt_bounds_at_speed's own 1 - u_max x_i (recomputed, it can
             * round otherwise: a contracted multiply-add, say), so that the margin is >= 0
             * exactly when hi_i >= lo_i there, the inner solve's own test of the box */
            const double ux = c->w[i].u_max * (V / (c->veh->omega0_rad_s * c->w[i].r));
            margin_term(c->hi[i] - c->lo_u[i], c->dhi[i] + ux, 0, &b.m_low, &b.d_low, &b.t_low);
        }
        if (high) {
            const double L0 = skid ? c->w[i].lo0 : fmax(c->w[i].lo0, 0.0);
            margin_term(c->hi[i] - L0, c->dhi[i], 1, &b.m_high, &b.d_high, &b.t_high);
        }
        if (low) {
            F_lo += c->F_lo[i] = opt_force(c, i, c->lo[i], &c->dF_lo[i]);
            dF_lo += c->dF_lo[i] * c->dlo[i];
        }
        if (high) {
            F_hi += c->F_hi[i] = opt_force(c, i, c->hi[i], &c->dF_hi[i]);
            dF_hi += c->dF_hi[i] * c->dhi[i];
        }
    }
    c->forces_ready = low && high; /* the inner solve at these bounds reuses them */
    if (low)
        margin_term((c->veh->F_sum_N - F_lo) / c->scale_N, -dF_lo / c->scale_N, 0, &b.m_low,
                    &b.d_low, &b.t_low);
    if (high)
        margin_term((F_hi - c->veh->F_sum_N) / c->scale_N, dF_hi / c->scale_N, 1, &b.m_high,
                    &b.d_high, &b.t_high);
    return b;
}

/* The slope that aims a Newton step on margin m (falling or rising terms) at the nearest zero
 * t of the terms' tangents (-m / t), or the active term's slope dm where t gives none. */
static double aiming_slope(double m, double dm, double t, int falling)
{
    return m != 0.0 && isfinite(t) && t != 0.0 && (m > 0.0) == (falling ? t > 0.0 : t < 0.0)
               ? -m / t
               : dm;
}

/* One of the margins (upper: the upper-type one) and its aiming slope into *dm. */
static double margin(opt_ctx *c, double V, int skid, int upper, double *dm)
{
    const box_margins b = margins_at(c, V, skid, !upper, upper);
    *dm = upper ? aiming_slope(b.m_high, b.d_high, b.t_high, 1)
                : aiming_slope(b.m_low, b.d_low, b.t_low, 0);
    return upper ? b.m_high : b.m_low;
}

/* A margin as a value for the root stepper: holding (m >= 0) is negative, never zero. */
static double side_value(double m) { return m >= 0.0 ? -(m + 1e-300) : -m; }

/* The switch of a margin between V_a and V_b (margins of opposite signs), by safeguarded Newton
 * in ln V on the margin with the slope of its smallest term (the margin is a minimum of smooth
 * terms, and two often cross zero at the same speed: a kink at the root, where regula falsi
 * alone converges only linearly, about 50 evaluations, while Newton with the slope of the
 * term active on each side converges from either), with Illinois steps where Newton's is not
 * safe (roots.h, VDS_ROOT_NEWTON_ILLINOIS); returns the end where it holds. */
double opt_switch_speed(opt_ctx *c, int upper, int skid, double V_a, double V_b)
{
    /* the switch to OPT_SPEED_TOL in ln V (the callers step inside the edge to rounding): the
     * bracket itself that narrow, since the answer is its holding end. Newton converges from
     * one side; once its step is within the tolerance, the next point is its root moved half a
     * tolerance to the other side, which closes the bracket (to at most 2 tolerances). */
    vds_root_opts o = c->roots;
    const double tol = OPT_SPEED_TOL * fmax(1.0, fabs(log(V_b)));
    o.tol_x_abs = tol;
    o.tol_x_rel = 0.0;
    o.tol_f = 0.0;
    vds_root r;
    double dm = 0.0;
    const double f_a = side_value(margin(c, V_a, skid, upper, &dm));
    vds_root_set(&r, VDS_ROOT_NEWTON_ILLINOIS, log(V_a), f_a, log(V_b),
                 side_value(margin(c, V_b, skid, upper, &dm)), &o);
    for (;;) {
        double t = vds_root_next(&r);
        if (r.have_x && r.dfx != 0.0 && isfinite(r.dfx) && fabs(r.fx / r.dfx) <= tol) {
            /* across the root, toward the end of the other sign */
            const double toward = (r.fx < 0.0) == (r.fa < 0.0) ? 1.0 : -1.0;
            t = fmin(fmax(r.x - r.fx / r.dfx + 0.5 * tol * toward, r.a), r.b);
            if (!(t > r.a && t < r.b))
                t = 0.5 * (r.a + r.b);
        }
        const double m = margin(c, exp(t), skid, upper, &dm);
        vds_root_take(&r, t, side_value(m), -dm); /* side_value is -m, plus a tiny offset */
        const double mid = 0.5 * (r.a + r.b);
        /* m = 0 exactly: on the switch to rounding, where the margin holds (it is the answer).
         * Without this stop a margin that rounding holds at 0 over a stretch (the review of the
         * ninth round: terms of 1e-12 at 1e-11 m/s, a wheel with no u_max and a torque limit)
         * took Newton's half-tolerance steps across it one after the other, 200 of them, and
         * the cap made every answer of such problems VDS_ERR_NO_CONVERGENCE */
        if (r.fx == 0.0 || m == 0.0 || r.b - r.a <= 2.0 * tol || !(mid > r.a && mid < r.b))
            break;
        if (r.iter >= o.max_iter) {
            c->capped = 1;
            break;
        }
    }
    return r.fa < 0.0 ? exp(r.a) : exp(r.b);
}

int opt_speed_side(opt_ctx *c, double V, int skid, double *margin)
{
    const box_margins b = margins_at(c, V, skid, 1, 1);
    const double m_low = b.m_low, m_high = b.m_high, d_low = b.d_low, d_high = b.d_high;
    if (m_high < 0.0 && m_low < 0.0) { /* both fail: V < V_low and V > V_high, none fits */
        *margin = fmin(m_low, m_high);
        c->side_slope = 0.0;
        return 2;
    }
    if (m_high < 0.0) {
        *margin = m_high;
        c->side_slope = d_high;
        return 1;
    }
    if (m_low < 0.0) {
        *margin = m_low;
        c->side_slope = d_low;
        return -1;
    }
    *margin = fmin(m_low, m_high);
    c->side_slope = m_low < m_high ? d_low : d_high;
    return 0;
}

vds_status opt_speed_interval(opt_ctx *c, double V_top, int skid, double *V_low, double *V_high)
{
    /* below V_small every wheel would need a slip above hi0 to stay within u_max (or, without a
     * u_max, a ratio above 1e6 u_fd): the interval starts above it */
    const double V_ref = c->veh->omega0_rad_s * c->w[0].r / c->veh->u_fd;
    double V_small = HUGE_VAL;
    for (size_t i = 0; i < c->n; ++i) {
        const double u_cap = isfinite(c->w[i].u_max) ? c->w[i].u_max : 1e6 * c->veh->u_fd;
        V_small = fmin(V_small,
                       0.5 * c->veh->omega0_rad_s * c->w[i].r * (1.0 - c->w[i].hi0) / u_cap);
    }
    const double V_big = fmin(V_top, 1e6 * V_ref);
    double dm;
    if (!(V_big > V_small) || margin(c, V_small, skid, 1, &dm) < 0.0)
        return VDS_INFEASIBLE;
    *V_high = margin(c, V_big, skid, 1, &dm) >= 0.0 ? V_big
                                                    : opt_switch_speed(c, 1, skid, V_small, V_big);
    if (margin(c, *V_high, skid, 0, &dm) < 0.0)
        return VDS_INFEASIBLE;
    *V_low = margin(c, V_small, skid, 0, &dm) >= 0.0
                 ? V_small
                 : opt_switch_speed(c, 0, skid, V_small, *V_high);
    return *V_low <= *V_high ? VDS_OK : VDS_INFEASIBLE;
}
