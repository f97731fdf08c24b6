/*
 * Optimal virtual gear ratios (Eqs. 23-30). The method is described in optimize.h and
 * docs/optimizer.md; the notation here follows it:
 *   s_i       tire slippage of wheel i, the inner unknowns
 *   V         the vehicle speed V_x [m/s]; u_i = omega_0 r_i (1 - s_i) / V
 *   phi_i     the wheel's share of the normalization, a function of s_i:
 *               ratio-sum   phi_i = -r_i (1 - s_i)          sum phi = -U V / omega_0
 *               mean-speed  phi_i = 1 / (r_i (1 - s_i))     sum phi = K omega_0 / V
 *               power       phi_i = F_i / (1 - s_i)         sum phi = P / V
 *             so that, at fixed F_sum, the largest V is the smallest sum phi.
 *   m_i       marginal cost dphi_i / dF_i, increasing in s_i >= 0 (phi_i convex in F_i);
 *             at the optimum every wheel not at a bound has m_i = lambda.
 */
#include "vds/optimize.h"

#include <math.h>
#include <string.h>

#include "vds/driveline.h"
#include "optimize_internal.h"

const char *vds_normalization_name(vds_normalization norm)
{
    switch (norm) {
    case VDS_NORM_RATIO_SUM: return "ratio-sum";
    case VDS_NORM_MEAN_SPEED: return "mean-speed";
    case VDS_NORM_POWER: return "power";
    case VDS_NORM_NONE: return "none";
    }
    return "unknown";
}

int vds_normalization_parse(const char *name, vds_normalization *norm)
{
    static const vds_normalization all[] = {VDS_NORM_RATIO_SUM, VDS_NORM_MEAN_SPEED,
                                            VDS_NORM_POWER, VDS_NORM_NONE};
    for (size_t i = 0; i < sizeof all / sizeof all[0]; ++i) {
        const char *a = vds_normalization_name(all[i]);
        size_t k = 0;
        while (a[k] && a[k] == name[k])
            ++k;
        if (a[k] == '\0' && name[k] == '\0') {
            *norm = all[i];
            return 0;
        }
    }
    return -1;
}

const char *vds_active_name(unsigned bit)
{
    switch (bit) {
    case VDS_ACTIVE_U_MIN: return "u_min";
    case VDS_ACTIVE_U_MAX: return "u_max";
    case VDS_ACTIVE_NO_SKID: return "no_skid";
    case VDS_ACTIVE_T_MAX: return "T_max";
    case VDS_ACTIVE_OMEGA_MAX: return "omega_max";
    case VDS_ACTIVE_P_MAX: return "P_max";
    default: return "unknown";
    }
}

void vds_opt_problem_default(const vds_vehicle *veh, vds_normalization norm, vds_opt_problem *p)
{
    memset(p, 0, sizeof *p);
    const double n = (double)veh->n;
    p->norm = norm;
    p->ratio_sum = n * veh->u_fd;
    p->inv_ratio_sum = n / veh->u_fd;
    vds_state open;
    p->power_W = 0.0;
    if (vds_open_differential(veh, &open) == VDS_OK) {
        for (size_t i = 0; i < veh->n; ++i)
            p->power_W += open.power_W[i];
    }
    p->no_skid = 1;
    for (size_t i = 0; i < VDS_MAX_WHEELS; ++i) {
        p->u_min[i] = 0.1 * veh->u_fd;
        p->u_max[i] = 2.0 * veh->u_fd;
        p->T_max_N_m[i] = HUGE_VAL;
        p->omega_max_rad_s[i] = HUGE_VAL;
        p->P_max_W[i] = HUGE_VAL;
    }
    p->s_max = 1.0 - 1e-9;
    p->tol_rel = 1e-15;
    p->max_iter = 200;
}

double vds_normalization_value(vds_normalization norm, const vds_state *st)
{
    double v = 0.0;
    for (size_t i = 0; i < st->n; ++i) {
        switch (norm) {
        case VDS_NORM_RATIO_SUM: v += st->u[i]; break;
        case VDS_NORM_MEAN_SPEED: v += 1.0 / st->u[i]; break;
        case VDS_NORM_POWER: v += st->power_W[i]; break;
        case VDS_NORM_NONE: break;
        }
    }
    return v;
}

/* ---- one solve ------------------------------------------------------------------------- */


double vds_opt_wheel_law(const solve_ctx *c, size_t i, double s, double *R, double *d2)
{
    const vds_traction *t = &c->veh->wheel[i].traction;
    switch (t->law) {
    case VDS_TRACTION_EXPONENTIAL: {
        const double ks = t->k * fabs(s);
        if (R)
            *R = (s < 0.0 ? -1.0 : 1.0) * expm1(ks) / t->k;
        *d2 = s < 0.0 ? t->k : -t->k;
        return c->log_dF0[i] - ks;
    }
    }
    double log_dF, R_;
    vds_traction_ratios(t, s, &log_dF, &R_, d2);
    if (R)
        *R = R_;
    return log_dF;
}

/* ln m_i(s) and d ln m_i / ds for the normalization `cost` (s >= 0). */
static double wheel_lnm(const solve_ctx *c, size_t i, double s, double *dlnm)
{
    double R, d2;
    const double q = 1.0 - s;
    switch (c->cost) {
    case VDS_NORM_MEAN_SPEED: {
        /* m = 1 / (r q^2 F') */
        const double log_dF = vds_opt_wheel_law(c, i, s, NULL, &d2);
        *dlnm = 2.0 / q - d2;
        return -c->log_r[i] - 2.0 * log(q) - log_dF;
    }
    case VDS_NORM_POWER: {
        /* m = d(F/q)/dF = 1/q + (F/F') / q^2 */
        const double log_dF = vds_opt_wheel_law(c, i, s, &R, &d2);
        if (!isfinite(R)) {
            *dlnm = 2.0 / q - d2;
            return log(c->veh->wheel[i].traction.mu_px * c->veh->wheel[i].traction.R_z_N) -
                   log_dF - 2.0 * log(q);
        }
        *dlnm = (2.0 - R * d2 + 2.0 * R / q) / (q + R);
        return log(q + R) - 2.0 * log(q);
    }
    case VDS_NORM_RATIO_SUM:
    case VDS_NORM_NONE:
        break;
    }
    /* m = r / F' */
    const double log_dF = vds_opt_wheel_law(c, i, s, NULL, &d2);
    *dlnm = -d2;
    return c->log_r[i] - log_dF;
}

double vds_opt_phi(const solve_ctx *c, size_t i, double s)
{
    const vds_wheel *w = &c->veh->wheel[i];
    switch (c->cost) {
    case VDS_NORM_MEAN_SPEED: return 1.0 / (w->r0_m * (1.0 - s));
    case VDS_NORM_POWER: return vds_traction_force(&w->traction, s, NULL) / (1.0 - s);
    case VDS_NORM_RATIO_SUM:
    case VDS_NORM_NONE: break;
    }
    return -w->r0_m * (1.0 - s);
}

/* Slippage of wheel i at multiplier ln(lambda) = mu: m_i(s) = lambda, clipped to [lo, hi].
 * Returns the slope ds/dmu (0 at a bound). */
static double wheel_slip_at(solve_ctx *c, size_t i, double mu, double *ds_dmu)
{
    *ds_dmu = 0.0;
    if (mu <= c->lnm_lo[i])
        return c->s[i] = c->lo[i];
    if (mu >= c->lnm_hi[i])
        return c->s[i] = c->hi[i];
    const vds_traction *t = &c->veh->wheel[i].traction;
    if (c->cost != VDS_NORM_MEAN_SPEED && c->cost != VDS_NORM_POWER &&
        t->law == VDS_TRACTION_EXPONENTIAL && c->lo[i] >= 0.0) {
        /* ratio-sum, exponential law: ln m = ln r - ln(mu R_z k) + k s, so s in closed form */
        *ds_dmu = 1.0 / t->k;
        const double s_cf = (mu - c->log_r[i] + c->log_dF0[i]) / t->k;
        return c->s[i] = fmin(fmax(s_cf, c->lo[i]), c->hi[i]);
    }
    double a = c->lo[i], b = c->hi[i];
    double s = c->s[i];
    if (!(s > a && s < b))
        s = 0.5 * (a + b);
    const double tol = 4.0 * c->p->tol_rel * (1.0 + fabs(mu));
    double d = 1.0, step = b - a, step_old = step;
    for (int it = 0; it < c->p->max_iter; ++it) {
        const double g = wheel_lnm(c, i, s, &d) - mu;
        ++c->iterations;
        if (fabs(g) <= tol)
            break;
        if (g > 0.0)
            b = s;
        else
            a = s;
        double sn = s - g / d;
        if (fabs(sn - s) <= c->p->tol_rel * (1.0 + fabs(s)))
            break; /* converged below the tolerance (or one ulp) */
        if (!(sn > a && sn < b) || 2.0 * fabs(sn - s) > fabs(step_old))
            sn = 0.5 * (a + b); /* outside the bracket, or not converging fast: bisect */
        step_old = step;
        step = fabs(sn - s);
        s = sn;
    }
    *ds_dmu = 1.0 / d;
    return c->s[i] = s;
}

/*
 * Joint Newton on (s_1..s_n, mu) from the current point, for a warm start with every wheel
 * strictly inside its bounds: ln m_i(s_i) = mu and sum F_i(s_i) = F_sum, linearized together
 * (one evaluation per wheel per step instead of a solve per wheel). Accepted only if it
 * converges with every wheel strictly inside its bounds; otherwise returns 0 and the
 * safeguarded method runs. It reaches the same KKT point, so the result does not change.
 */
static int joint_newton(solve_ctx *c)
{
    const double F_sum = c->veh->F_sum_N, ftol = 1e-13 * c->scale_N;
    double s[VDS_MAX_WHEELS], mu = c->mu;
    for (size_t i = 0; i < c->n; ++i) {
        s[i] = c->s[i];
        if (!(s[i] > c->lo[i] && s[i] < c->hi[i]))
            return 0;
    }
    for (int it = 0; it < 8; ++it) {
        double G = -F_sum, A = 0.0, B = 0.0, g[VDS_MAX_WHEELS], d[VDS_MAX_WHEELS], dF[VDS_MAX_WHEELS];
        double worst = 0.0;
        for (size_t i = 0; i < c->n; ++i) {
            g[i] = wheel_lnm(c, i, s[i], &d[i]) - mu;
            G += vds_traction_force(&c->veh->wheel[i].traction, s[i], &dF[i]);
            A += dF[i] / d[i];          /* d(sum F)/d(mu) along the linearized slips */
            B += dF[i] * g[i] / d[i];
            worst = fmax(worst, fabs(g[i]));
        }
        ++c->iterations;
        if (fabs(G) <= ftol && worst <= 4.0 * c->p->tol_rel * (1.0 + fabs(mu))) {
            memcpy(c->s, s, c->n * sizeof s[0]);
            c->mu = mu;
            return 1;
        }
        /* delta s_i = (delta mu - g_i) / d_i,  sum F'_i delta s_i = -G */
        const double dmu = (B - G) / A;
        mu += dmu;
        for (size_t i = 0; i < c->n; ++i) {
            s[i] += (dmu - g[i]) / d[i];
            if (!(s[i] > c->lo[i] && s[i] < c->hi[i]))
                return 0;
        }
    }
    return 0;
}

/* Minimizes sum phi_i(s_i) subject to sum F_i(s_i) = F_sum and lo <= s <= hi, s >= 0 where
 * phi is convex; leaves the slippages in c->s and ln(lambda) in c->mu. */
static vds_status inner_solve(solve_ctx *c)
{
    const double F_sum = c->veh->F_sum_N;
    double F_lo = 0.0, F_hi = 0.0, mu_a = HUGE_VAL, mu_b = -HUGE_VAL, d;
    for (size_t i = 0; i < c->n; ++i) {
        if (c->lo[i] > c->hi[i])
            return VDS_INFEASIBLE;
        const vds_traction *t = &c->veh->wheel[i].traction;
        F_lo += vds_traction_force(t, c->lo[i], NULL);
        F_hi += vds_traction_force(t, c->hi[i], NULL);
        c->lnm_lo[i] = wheel_lnm(c, i, c->lo[i], &d);
        c->lnm_hi[i] = wheel_lnm(c, i, c->hi[i], &d);
        if (c->lnm_lo[i] < mu_a)
            mu_a = c->lnm_lo[i];
        if (c->lnm_hi[i] > mu_b)
            mu_b = c->lnm_hi[i];
    }
    const double ftol = 1e-13 * c->scale_N;
    if (F_sum < F_lo - ftol || F_sum > F_hi + ftol)
        return VDS_INFEASIBLE;
    if (F_sum <= F_lo || F_sum >= F_hi) {
        const int low = F_sum <= F_lo;
        for (size_t i = 0; i < c->n; ++i)
            c->s[i] = low ? c->lo[i] : c->hi[i];
        c->mu = low ? mu_a : mu_b;
        return VDS_OK;
    }
    if (c->have_mu && c->mu > mu_a && c->mu < mu_b && joint_newton(c))
        return VDS_OK;
    double a = mu_a, b = mu_b;
    double mu = c->mu, step = b - a, step_old = step;
    if (!(c->have_mu && mu > a && mu < b)) {
        /* cold start: the mean marginal cost of a force split in proportion to capacity */
        mu = 0.0;
        for (size_t i = 0; i < c->n; ++i) {
            const vds_traction *t = &c->veh->wheel[i].traction;
            const double share = F_sum * t->mu_px * t->R_z_N / c->scale_N;
            const double s0 = fmin(fmax(vds_traction_slip(t, share), c->lo[i]), c->hi[i]);
            mu += wheel_lnm(c, i, s0, &d) / (double)c->n;
            c->s[i] = s0;
        }
        if (!(mu > a && mu < b))
            mu = 0.5 * (a + b);
    }
    for (int it = 0;; ++it) {
        if (it >= c->p->max_iter)
            return VDS_ERR_NO_CONVERGENCE;
        double G = -F_sum, dG = 0.0;
        for (size_t i = 0; i < c->n; ++i) {
            double ds_dmu, F, dF;
            const double s = wheel_slip_at(c, i, mu, &ds_dmu);
            F = vds_traction_force(&c->veh->wheel[i].traction, s, &dF);
            G += F;
            dG += dF * ds_dmu;
        }
        ++c->iterations;
        if (fabs(G) <= ftol)
            break;
        if (G < 0.0)
            a = mu;
        else
            b = mu;
        double mn = dG > 0.0 ? mu - G / dG : 0.5 * (a + b);
        if (dG > 0.0 && fabs(mn - mu) <= c->p->tol_rel * (1.0 + fabs(mu)))
            break; /* converged below the tolerance (or one ulp) */
        if (!(mn > a && mn < b) || 2.0 * fabs(mn - mu) > fabs(step_old))
            mn = 0.5 * (a + b); /* outside the bracket, or not converging fast: bisect */
        if (b - a <= c->p->tol_rel * (1.0 + fabs(mu)))
            break;
        step_old = step;
        step = fabs(mn - mu);
        mu = mn;
    }
    c->mu = mu;
    c->have_mu = 1;
    return VDS_OK;
}

/* The speed V that the normalization gives for the slippages in c->s; 0 for none. */
static double speed_from_normalization(const solve_ctx *c)
{
    double Phi = 0.0;
    for (size_t i = 0; i < c->n; ++i)
        Phi += vds_opt_phi(c, i, c->s[i]);
    const double w0 = c->veh->omega0_rad_s;
    switch (c->p->norm) {
    case VDS_NORM_RATIO_SUM: return -w0 * Phi / c->p->ratio_sum;
    case VDS_NORM_MEAN_SPEED: return c->p->inv_ratio_sum * w0 / Phi;
    case VDS_NORM_POWER: return c->p->power_W / Phi;
    case VDS_NORM_NONE: break;
    }
    return 0.0;
}

/* psi(V) = min sum phi - c(V); <= 0 where V can satisfy the normalization (see header). */
double vds_opt_normalization_gap(const solve_ctx *c, double V)
{
    double Phi = 0.0;
    for (size_t i = 0; i < c->n; ++i)
        Phi += vds_opt_phi(c, i, c->s[i]);
    const double w0 = c->veh->omega0_rad_s;
    switch (c->p->norm) {
    case VDS_NORM_RATIO_SUM: return (Phi + c->p->ratio_sum * V / w0) / c->p->ratio_sum;
    case VDS_NORM_MEAN_SPEED: return (Phi - c->p->inv_ratio_sum * w0 / V) * V / w0;
    case VDS_NORM_POWER: return (Phi - c->p->power_W / V) * V / c->p->power_W;
    case VDS_NORM_NONE: break;
    }
    return 0.0;
}

/* Largest s in [0, s_cap] with F(s) V / (1 - s) <= P_max: the driving-power limit. */
static double slip_at_power(const solve_ctx *c, size_t i, double V, double s_cap)
{
    const double Q = c->p->P_max_W[i] / V; /* limit on F / (1 - s) [N] */
    const vds_traction *t = &c->veh->wheel[i].traction;
    double dF;
    if (vds_traction_force(t, s_cap, NULL) <= Q * (1.0 - s_cap))
        return s_cap;
    double a = 0.0, b = s_cap, s = 0.5 * s_cap;
    for (int it = 0; it < c->p->max_iter; ++it) { /* g(s) = F(s) - Q (1 - s), increasing */
        const double g = vds_traction_force(t, s, &dF) - Q * (1.0 - s);
        if (g > 0.0)
            b = s;
        else
            a = s;
        if (g == 0.0)
            return s;
        double sn = s - g / (dF + Q);
        if (!(sn > a && sn < b))
            sn = 0.5 * (a + b);
        if (fabs(sn - s) <= c->p->tol_rel * s || b - a <= c->p->tol_rel * b) {
            /* converged: the root, nudged to the side where the limit holds */
            while (sn > a && vds_traction_force(t, sn, NULL) > Q * (1.0 - sn))
                sn = fmax(a, sn - 4.0 * c->p->tol_rel * sn);
            return fmax(a, sn);
        }
        s = sn;
    }
    return a;
}

/*
 * Slip bounds at speed V, with x = V / (omega_0 r_i):
 *   lower  lo_i = max(L0_i, Lv_i), L0_i the V-free bound (0 without skid), Lv_i = 1 - u_max x;
 *   upper  hi_i = min(hi0_i, 1 - u_lo x, s_P(V)), u_lo from u_min and omega_max, s_P the power cap.
 * The wheels of the mask skid_set may skid: L0_i = lo0_i; for the others L0_i >= 0.
 */
void vds_opt_bounds_at_speed(solve_ctx *c, double V, unsigned skid_set, double *L0, double *Lv)
{
    for (size_t i = 0; i < c->n; ++i) {
        const double x = V / (c->veh->omega0_rad_s * c->veh->wheel[i].r0_m);
        const int skid = (skid_set >> i) & 1u;
        L0[i] = skid ? c->lo0[i] : fmax(c->lo0[i], 0.0);
        Lv[i] = 1.0 - c->p->u_max[i] * x;
        double hi = fmin(c->hi0[i], 1.0 - c->u_lo[i] * x);
        if (isfinite(c->p->P_max_W[i]) && hi > 0.0)
            hi = fmin(hi, slip_at_power(c, i, V, hi));
        c->lo[i] = fmax(L0[i], Lv[i]);
        c->hi[i] = hi;
    }
}

static double margin_low(solve_ctx *c, double V, unsigned skid_set)
{
    double L0[VDS_MAX_WHEELS], Lv[VDS_MAX_WHEELS], F_lo = 0.0, m = HUGE_VAL;
    vds_opt_bounds_at_speed(c, V, skid_set, L0, Lv);
    for (size_t i = 0; i < c->n; ++i) {
        m = fmin(m, c->hi[i] - Lv[i]);
        F_lo += vds_traction_force(&c->veh->wheel[i].traction, c->lo[i], NULL);
    }
    return fmin(m, (c->veh->F_sum_N - F_lo) / c->scale_N);
}

static double margin_high(solve_ctx *c, double V, unsigned skid_set)
{
    double L0[VDS_MAX_WHEELS], Lv[VDS_MAX_WHEELS], F_hi = 0.0, m = HUGE_VAL;
    vds_opt_bounds_at_speed(c, V, skid_set, L0, Lv);
    for (size_t i = 0; i < c->n; ++i) {
        m = fmin(m, c->hi[i] - L0[i]);
        F_hi += vds_traction_force(&c->veh->wheel[i].traction, c->hi[i], NULL);
    }
    return fmin(m, (F_hi - c->veh->F_sum_N) / c->scale_N);
}


double vds_opt_illinois_next(const vds_opt_illinois *r)
{
    double t = 0.5 * (r->a + r->b);
    if (isfinite(r->fa) && isfinite(r->fb) && r->it % 4 != 3) {
        const double ts = (r->a * r->fb - r->b * r->fa) / (r->fb - r->fa);
        if (ts > r->a && ts < r->b)
            t = ts;
    }
    return t;
}

void vds_opt_illinois_take(vds_opt_illinois *r, double t, double f, int replaces_a)
{
    if (replaces_a) {
        r->a = t;
        r->fa = f;
        if (r->side == -1 && isfinite(r->fb))
            r->fb *= 0.5; /* the same end twice: halve the other's weight */
        r->side = -1;
    } else {
        r->b = t;
        r->fb = f;
        if (r->side == 1 && isfinite(r->fa))
            r->fa *= 0.5;
        r->side = 1;
    }
    ++r->it;
}

double vds_opt_box_margin(solve_ctx *c, double V, unsigned skid_set, int upper)
{
    return upper ? margin_high(c, V, skid_set) : margin_low(c, V, skid_set);
}

double vds_opt_bisect_speed(solve_ctx *c, int upper, unsigned skid_set, double V_a, double V_b)
{
    vds_opt_illinois r = {log(V_a), log(V_b), vds_opt_box_margin(c, V_a, skid_set, upper),
                          vds_opt_box_margin(c, V_b, skid_set, upper), 0, 0};
    const int a_holds = r.fa >= 0.0;
    while (r.it < c->p->max_iter && r.b - r.a > 1e-15 * fmax(1.0, fabs(r.b))) {
        const double t = vds_opt_illinois_next(&r);
        const double f = vds_opt_box_margin(c, exp(t), skid_set, upper);
        vds_opt_illinois_take(&r, t, f, (f >= 0.0) == a_holds);
    }
    return a_holds ? exp(r.a) : exp(r.b);
}

/* Inner solve (no skid) at speed V with the bounds of that speed; psi(V) in *gap. */
static vds_status solve_at_speed(solve_ctx *c, double V, double *gap)
{
    double L0[VDS_MAX_WHEELS], Lv[VDS_MAX_WHEELS];
    vds_opt_bounds_at_speed(c, V, 0u, L0, Lv);
    const vds_status st = inner_solve(c);
    *gap = st == VDS_OK ? vds_opt_normalization_gap(c, V) : HUGE_VAL;
    return st;
}

/*
 * At a speed where min sum phi < c(V) (the normalization could be over-satisfied), finds a point
 * with sum phi = c(V) exactly, or proves there is none. max sum phi over {sum F = F_sum, box}
 * (a convex function over a polytope) is at a vertex: every wheel but one at a bound. The point
 * is then on the segment between the minimizer (c->s on entry) and that vertex, in force space.
 */
static vds_status reach_normalization(solve_ctx *c, double V)
{
    const size_t n = c->n;
    double F_lo[VDS_MAX_WHEELS], F_hi[VDS_MAX_WHEELS];
    double best = -HUGE_VAL, s_min[VDS_MAX_WHEELS], s_best[VDS_MAX_WHEELS];
    memcpy(s_min, c->s, sizeof s_min);
    for (size_t i = 0; i < n; ++i) {
        const vds_traction *t = &c->veh->wheel[i].traction;
        F_lo[i] = vds_traction_force(t, c->lo[i], NULL);
        F_hi[i] = vds_traction_force(t, c->hi[i], NULL);
    }
    const unsigned long combos = 1ul << (n - 1);
    double s_try[VDS_MAX_WHEELS], F_try[VDS_MAX_WHEELS];
    for (size_t j = 0; j < n; ++j) {
        for (unsigned long bits = 0; bits < combos; ++bits) {
            double rest = c->veh->F_sum_N;
            size_t b = 0;
            for (size_t i = 0; i < n; ++i) {
                if (i == j)
                    continue;
                const int up = (int)((bits >> b++) & 1ul);
                F_try[i] = up ? F_hi[i] : F_lo[i];
                s_try[i] = up ? c->hi[i] : c->lo[i];
                rest -= F_try[i];
            }
            if (rest < F_lo[j] || rest > F_hi[j])
                continue;
            F_try[j] = rest;
            s_try[j] = fmin(fmax(vds_traction_slip(&c->veh->wheel[j].traction, rest), c->lo[j]),
                            c->hi[j]);
            double Phi = 0.0;
            for (size_t i = 0; i < n; ++i)
                Phi += vds_opt_phi(c, i, s_try[i]);
            if (Phi > best) {
                best = Phi;
                memcpy(s_best, s_try, sizeof s_best);
            }
        }
    }
    if (!(best > -HUGE_VAL))
        return VDS_INFEASIBLE;
    memcpy(c->s, s_best, sizeof s_best);
    if (vds_opt_normalization_gap(c, V) < 0.0)
        return VDS_INFEASIBLE;
    vds_opt_reach_on_segment(c, V, s_min, s_best);
    return VDS_OK;
}

/* Slippages at t on the force-space segment between the points of slippages S_a (t = 0) and
 * S_b (t = 1); the ends exactly, so that a wheel on the flat tail of its law keeps its slip. */
static void slips_on_segment(solve_ctx *c, double t, const double *S_a, const double *S_b)
{
    for (size_t i = 0; i < c->n; ++i) {
        const vds_traction *tr = &c->veh->wheel[i].traction;
        if (t == 0.0 || t == 1.0) {
            c->s[i] = t == 0.0 ? S_a[i] : S_b[i];
            continue;
        }
        const double F = (1.0 - t) * vds_traction_force(tr, S_a[i], NULL) +
                         t * vds_traction_force(tr, S_b[i], NULL);
        c->s[i] = fmin(fmax(vds_traction_slip(tr, F), c->lo[i]), c->hi[i]);
    }
}

void vds_opt_reach_on_segment(solve_ctx *c, double V, const double *S_a, const double *S_b)
{
    /* bisection on t in [0, 1] along F(t) = (1 - t) F(S_a) + t F(S_b) */
    const size_t n = c->n;
    double a = 0.0, b = 1.0;
    for (int it = 0; it < c->p->max_iter && b - a > 1e-16; ++it) {
        const double t = 0.5 * (a + b);
        slips_on_segment(c, t, S_a, S_b);
        if (vds_opt_normalization_gap(c, V) < 0.0)
            a = t;
        else
            b = t;
    }
    /* A wheel on the flat tail of its law (|F| next to mu R_z) has a slip the force does not
     * resolve: the two ends may still differ in slip. Their forces agree to rounding, so the
     * straight line between their slips keeps the force balance; bisect on it. */
    double s_a[VDS_MAX_WHEELS], s_b[VDS_MAX_WHEELS];
    slips_on_segment(c, a, S_a, S_b);
    memcpy(s_a, c->s, n * sizeof s_a[0]);
    slips_on_segment(c, b, S_a, S_b);
    memcpy(s_b, c->s, n * sizeof s_b[0]);
    a = 0.0;
    b = 1.0;
    for (int it = 0; it < c->p->max_iter && b - a > 1e-16; ++it) {
        const double t = 0.5 * (a + b);
        for (size_t i = 0; i < n; ++i)
            c->s[i] = (1.0 - t) * s_a[i] + t * s_b[i];
        if (vds_opt_normalization_gap(c, V) < 0.0)
            a = t;
        else
            b = t;
    }
    for (size_t i = 0; i < n; ++i)
        c->s[i] = (1.0 - b) * s_a[i] + b * s_b[i];
}

/*
 * The largest V at which the inner problem (no skid) is feasible and the normalization can
 * hold. V_top bounds it from above.
 * Returns VDS_OK with the solution in c->s, or VDS_INFEASIBLE.
 */
static vds_status outer_solve(solve_ctx *c, double V_top, double *V_out)
{
    const double V_ref = c->veh->omega0_rad_s * c->veh->wheel[0].r0_m / c->veh->u_fd;
    double V_small = 1e-9 * V_ref, V_big = fmin(V_top, 1e6 * V_ref);
    /* box feasibility: [V_low, V_high] */
    if (margin_high(c, V_small, 0u) < 0.0)
        return VDS_INFEASIBLE;
    double V_high = margin_high(c, V_big, 0u) >= 0.0
                        ? V_big
                        : vds_opt_bisect_speed(c, 1, 0u, V_small, V_big);
    if (margin_low(c, V_high, 0u) < 0.0)
        return VDS_INFEASIBLE;
    double V_low = margin_low(c, V_small, 0u) >= 0.0
                       ? V_small
                       : vds_opt_bisect_speed(c, 0, 0u, V_small, V_high);
    if (V_low > V_high)
        return VDS_INFEASIBLE;
    double gap;
    if (c->p->norm == VDS_NORM_NONE) { /* bounds only: the fastest feasible speed */
        vds_status st = solve_at_speed(c, V_high, &gap);
        for (int it = 0; st != VDS_OK && it < 60; ++it) /* step inside the rounding edge */
            st = solve_at_speed(c, V_high *= 1.0 - 1e-15 * (double)(1 << (it < 30 ? it : 30)),
                                &gap);
        *V_out = V_high;
        return st;
    }
    /* psi at the top: feasible there means the top is the optimum */
    vds_status st = solve_at_speed(c, V_high, &gap);
    if (st == VDS_OK && gap <= 0.0) {
        /* the normalization's lower side holds up to the top speed; its other side is a
         * lower-type condition (docs/optimizer.md), so the top is the optimum if it holds there */
        *V_out = V_high;
        return gap >= -1e-14 ? VDS_OK : reach_normalization(c, V_high);
    }
    /* find a speed with psi < 0: golden-section descent of psi over [V_low, V_high] */
    const double g = 0.5 * (sqrt(5.0) - 1.0);
    double a = V_low, b = V_high, V_neg = -1.0;
    double x1 = b - g * (b - a), x2 = a + g * (b - a), f1, f2;
    solve_at_speed(c, x1, &f1);
    solve_at_speed(c, x2, &f2);
    for (int it = 0; it < c->p->max_iter; ++it) {
        if (f1 <= 0.0) { V_neg = x1; break; }
        if (f2 <= 0.0) { V_neg = x2; break; }
        if (b - a <= 1e-14 * b)
            break;
        if (f1 < f2) {
            b = x2; x2 = x1; f2 = f1;
            x1 = b - g * (b - a);
            solve_at_speed(c, x1, &f1);
        } else {
            a = x1; x1 = x2; f1 = f2;
            x2 = a + g * (b - a);
            solve_at_speed(c, x2, &f2);
        }
    }
    if (V_neg < 0.0) {
        double f_low;
        if (solve_at_speed(c, V_low, &f_low) == VDS_OK && f_low <= 0.0)
            V_neg = V_low;
        else
            return VDS_INFEASIBLE;
    }
    /* psi(V_neg) <= 0 < psi(V_pos): Illinois regula falsi in V, bisection as a fallback */
    double lo = V_neg, hi = V_high, f_lo, f_hi = gap;
    solve_at_speed(c, lo, &f_lo);
    if (!isfinite(f_hi)) { /* the top itself is infeasible for the inner problem */
        for (int it = 0; it < c->p->max_iter && hi - lo > 1e-15 * hi; ++it) {
            const double V = 0.5 * (lo + hi);
            double f;
            if (solve_at_speed(c, V, &f) == VDS_OK && isfinite(f)) {
                hi = V;
                f_hi = f;
                break;
            }
            lo = V; /* cannot happen for a convex problem; keeps the bracket honest */
        }
        if (!isfinite(f_hi))
            return VDS_INFEASIBLE;
        if (f_hi <= 0.0) {
            lo = hi;
            f_lo = f_hi;
            hi = V_high;
            f_hi = HUGE_VAL;
        }
    }
    vds_opt_illinois r = {lo, hi, f_lo, f_hi, 0, 0};
    while (r.it < c->p->max_iter && r.b - r.a > c->p->tol_rel * r.b) {
        const double V = vds_opt_illinois_next(&r);
        double f;
        if (solve_at_speed(c, V, &f) != VDS_OK)
            f = HUGE_VAL;
        vds_opt_illinois_take(&r, V, f, f <= 0.0);
        if (f == 0.0)
            break;
    }
    lo = r.a;
    st = solve_at_speed(c, lo, &gap);
    *V_out = lo;
    return st;
}

/* ---- the call ---------------------------------------------------------------------------- */

static vds_status check_problem(const vds_vehicle *veh, const vds_opt_problem *p)
{
    if (!(p->s_max > 0.0 && p->s_max < 1.0) || !(p->tol_rel > 0.0 && p->tol_rel < 1e-3) ||
        p->max_iter < 10)
        return VDS_ERR_INVALID;
    switch (p->norm) {
    case VDS_NORM_RATIO_SUM:
        if (!(isfinite(p->ratio_sum) && p->ratio_sum > 0.0)) return VDS_ERR_INVALID;
        break;
    case VDS_NORM_MEAN_SPEED:
        if (!(isfinite(p->inv_ratio_sum) && p->inv_ratio_sum > 0.0)) return VDS_ERR_INVALID;
        break;
    case VDS_NORM_POWER:
        if (!(isfinite(p->power_W) && p->power_W > 0.0)) return VDS_ERR_INVALID;
        break;
    case VDS_NORM_NONE:
        break;
    default:
        return VDS_ERR_INVALID;
    }
    int speed_bounded = 0;
    for (size_t i = 0; i < veh->n; ++i) {
        if (!(p->u_min[i] >= 0.0 && isfinite(p->u_min[i])) || !(p->u_max[i] > p->u_min[i]) ||
            isnan(p->u_max[i]) || !(p->T_max_N_m[i] > 0.0) || !(p->omega_max_rad_s[i] > 0.0) ||
            !(p->P_max_W[i] > 0.0))
            return VDS_ERR_INVALID;
        speed_bounded |= p->u_min[i] > 0.0 || isfinite(p->omega_max_rad_s[i]);
    }
    if (p->norm == VDS_NORM_NONE && !speed_bounded)
        return VDS_ERR_INVALID; /* eta unbounded: no normalization and no lower ratio bound */
    if (!p->no_skid && veh->n > 8)
        return VDS_ERR_INVALID; /* the skid enumeration is 2^n: see docs/optimizer.md */
    for (size_t i = 0; i < veh->n && !p->no_skid; ++i) /* a skidding wheel needs a lowest slip */
        if (!isfinite(p->u_max[i]) &&
            !(p->T_max_N_m[i] / veh->wheel[i].r0_m <
              veh->wheel[i].traction.mu_px * veh->wheel[i].traction.R_z_N))
            return VDS_ERR_INVALID;
    return VDS_OK;
}

static void finish(solve_ctx *c, double V, vds_opt_result *res)
{
    const vds_vehicle *veh = c->veh;
    const vds_opt_problem *p = c->p;
    double u[VDS_MAX_WHEELS];
    for (size_t i = 0; i < c->n; ++i)
        u[i] = veh->omega0_rad_s * veh->wheel[i].r0_m * (1.0 - c->s[i]) / V;
    vds_state_at_speed(veh, u, V, &res->state); /* V and the slippages are known: no Eq. (26) solve */
    res->status = res->state.status;
    res->log_lambda = c->mu;
    res->iterations = c->iterations;
    if (res->status != VDS_OK)
        return;
    const double tol = 1e-9;
    for (size_t i = 0; i < c->n; ++i) {
        unsigned a = 0;
        const double ui = res->state.u[i];
        if (ui <= p->u_min[i] * (1.0 + tol)) a |= VDS_ACTIVE_U_MIN;
        if (ui >= p->u_max[i] * (1.0 - tol)) a |= VDS_ACTIVE_U_MAX;
        if (veh->omega0_rad_s / ui >= p->omega_max_rad_s[i] * (1.0 - tol)) a |= VDS_ACTIVE_OMEGA_MAX;
        if (p->no_skid && fabs(res->state.s[i]) <= tol) a |= VDS_ACTIVE_NO_SKID;
        if (fabs(res->state.torque_N_m[i]) >= p->T_max_N_m[i] * (1.0 - tol)) a |= VDS_ACTIVE_T_MAX;
        if (res->state.power_W[i] >= p->P_max_W[i] * (1.0 - tol)) a |= VDS_ACTIVE_P_MAX;
        res->active[i] = a;
    }
}

/* Do the V-dependent bounds hold at the speed-free solution (c->s, V)? */
static int speed_bounds_hold(solve_ctx *c, double V)
{
    const double tol = 1e-12;
    for (size_t i = 0; i < c->n; ++i) {
        const vds_wheel *w = &c->veh->wheel[i];
        const double u = c->veh->omega0_rad_s * w->r0_m * (1.0 - c->s[i]) / V;
        if (u < c->u_lo[i] * (1.0 - tol) || u > c->p->u_max[i] * (1.0 + tol))
            return 0;
        if (isfinite(c->p->P_max_W[i])) {
            const double P = vds_traction_force(&w->traction, c->s[i], NULL) * V / (1.0 - c->s[i]);
            if (P > c->p->P_max_W[i] * (1.0 + tol))
                return 0;
        }
    }
    return 1;
}

vds_status vds_optimize(const vds_vehicle *veh, const vds_opt_problem *p, vds_opt_warm *warm,
                        vds_opt_result *res)
{
    memset(res, 0, sizeof *res);
    res->norm = p ? p->norm : VDS_NORM_RATIO_SUM;
    vds_status st = vds_vehicle_check(veh);
    if (st != VDS_OK)
        return res->status = st;
    if (!p || (st = check_problem(veh, p)) != VDS_OK)
        return res->status = VDS_ERR_INVALID;

    solve_ctx c;
    memset(&c, 0, sizeof c);
    c.veh = veh;
    c.p = p;
    c.n = veh->n;
    c.cost = p->norm == VDS_NORM_NONE ? VDS_NORM_RATIO_SUM : p->norm;
    double capacity_N = 0.0;
    for (size_t i = 0; i < c.n; ++i) {
        const vds_wheel *w = &veh->wheel[i];
        const double F_T = p->T_max_N_m[i] / w->r0_m; /* torque limit as a force [N] */
        c.scale_N += w->traction.mu_px * w->traction.R_z_N;
        c.hi0[i] = p->s_max;
        if (F_T < vds_traction_force(&w->traction, p->s_max, NULL))
            c.hi0[i] = vds_traction_slip(&w->traction, F_T);
        c.lo0[i] = p->no_skid ? 0.0 : -HUGE_VAL;
        if (!p->no_skid && F_T < w->traction.mu_px * w->traction.R_z_N)
            c.lo0[i] = vds_traction_slip(&w->traction, -F_T);
        c.u_lo[i] = fmax(p->u_min[i], veh->omega0_rad_s / p->omega_max_rad_s[i]);
        c.log_r[i] = log(w->r0_m);
        c.log_dF0[i] = log(w->traction.mu_px * w->traction.R_z_N * w->traction.k);
        capacity_N += vds_traction_force(&w->traction, c.hi0[i], NULL);
        c.s[i] = 0.0;
    }
    if (!(veh->F_sum_N < capacity_N))
        return res->status = VDS_IMMOBILIZED;
    if (p->no_skid && veh->F_sum_N < 0.0)
        return res->status = VDS_INFEASIBLE; /* braking needs skidding wheels */
    if (warm && warm->valid && isfinite(warm->log_lambda)) {
        c.mu = warm->log_lambda;
        c.have_mu = 1;
        for (size_t i = 0; i < c.n; ++i)
            c.s[i] = warm->s[i];
    }

    double V = 0.0;
    if (p->norm == VDS_NORM_NONE) {
        /* V_x rises with every wheel's speed (dV_x/domega_i > 0), so with bounds only the
         * fastest ratios u_i = u_lo,i are optimal whenever they meet the other constraints */
        double u_fast[VDS_MAX_WHEELS];
        for (size_t i = 0; i < c.n; ++i)
            u_fast[i] = c.u_lo[i];
        vds_state fast;
        if (vds_evaluate(veh, u_fast, NULL, &fast) == VDS_OK) {
            int ok = 1;
            for (size_t i = 0; i < c.n; ++i) {
                ok &= !p->no_skid || fast.F_x_N[i] >= 0.0;
                ok &= fabs(fast.torque_N_m[i]) <= p->T_max_N_m[i];
                ok &= fast.power_W[i] <= p->P_max_W[i];
                c.s[i] = fast.s[i];
            }
            if (ok) {
                res->speed_bounded = 1; /* the answer sits on the ratio / motor-speed bounds */
                finish(&c, fast.V_x_m_s, res);
                return res->status;
            }
        }
    }
    if (p->no_skid && p->norm != VDS_NORM_NONE) {
        /* fast path: bounds that do not depend on V, then V from the normalization */
        for (size_t i = 0; i < c.n; ++i) {
            c.lo[i] = c.lo0[i];
            c.hi[i] = c.hi0[i];
        }
        st = inner_solve(&c);
        if (st != VDS_OK)
            return res->status = st;
        V = speed_from_normalization(&c);
        if (!(V > 0.0) || !isfinite(V))
            return res->status = VDS_INFEASIBLE;
        if (!speed_bounds_hold(&c, V)) {
            res->speed_bounded = 1;
            const double V_top = V;
            st = outer_solve(&c, V_top, &V);
            if (st != VDS_OK)
                return res->status = st;
        }
    } else if (p->no_skid) {
        res->speed_bounded = 1;
        st = outer_solve(&c, HUGE_VAL, &V);
        if (st != VDS_OK)
            return res->status = st;
    } else {
        /* skid allowed: the exact global solve (optimize_skid.c), started from the no-skid
         * optimum's speed, which is feasible here too */
        vds_opt_problem q = *p;
        q.no_skid = 1;
        vds_opt_result r_ns;
        const double V_hint = q.norm != VDS_NORM_NONE && veh->F_sum_N >= 0.0 &&
                                      vds_optimize(veh, &q, NULL, &r_ns) == VDS_OK
                                  ? r_ns.state.V_x_m_s
                                  : 0.0;
        res->speed_bounded = 1;
        st = vds_opt_skid_outer(&c, V_hint, &V);
        if (st != VDS_OK)
            return res->status = st;
    }
    finish(&c, V, res);
    if (warm && res->status == VDS_OK) {
        warm->valid = 1;
        warm->log_lambda = c.mu;
        warm->V_x_m_s = res->state.V_x_m_s;
        for (size_t i = 0; i < c.n; ++i)
            warm->s[i] = res->state.s[i];
    }
    return res->status;
}
