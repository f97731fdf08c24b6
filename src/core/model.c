#include "vds/model.h"

#include "vds/roots.h"

#include "model_impl.h"
#include "traction_impl.h"

#include <math.h>
#include <string.h>

vds_solve_opts vds_solve_opts_default(void)
{
    vds_solve_opts o;
    o.tol_x = 1e-15;
    o.max_iter = 200;
    return o;
}

/* v in [lo, hi] for finite lo, hi: the comparisons are false for NaN and for an infinite v, so
 * they are the whole test (no isfinite) */
static int within(double v, double lo, double hi) { return v >= lo && v <= hi; }

vds_status vds_vehicle_check(const vds_vehicle *veh)
{
    if (!veh)
        return VDS_ERR_INVALID;
    if (veh->n < 2 || veh->n > VDS_MAX_WHEELS)
        return VDS_ERR_WHEEL_COUNT;
    if (!within(veh->u_fd, VDS_U_FD_MIN, VDS_U_FD_MAX) ||
        !within(veh->omega0_rad_s, VDS_OMEGA0_MIN, VDS_OMEGA0_MAX) ||
        !within(veh->F_sum_N, -VDS_F_SUM_MAX_N, VDS_F_SUM_MAX_N))
        return VDS_ERR_INVALID;
    for (size_t i = 0; i < veh->n; ++i) {
        const vds_wheel *w = &veh->wheel[i];
        if (!within(w->r0_m, VDS_R0_MIN_M, VDS_R0_MAX_M) ||
            !within(w->K_x_N, VDS_K_X_MIN_N, VDS_K_X_MAX_N) ||
            !within(w->traction.mu_px, VDS_MU_MIN, VDS_MU_MAX) ||
            !within(w->traction.R_z_N, VDS_R_Z_MIN_N, VDS_R_Z_MAX_N) ||
            !within(w->traction.k, VDS_K_MIN, VDS_K_MAX) || !traction_law_known(w->traction.law))
            return VDS_ERR_INVALID;
    }
    return VDS_OK;
}

double vds_rolling_radius(const vds_vehicle *veh, const double *u)
{
    /* Eqs. (9), (24): r_a^0 = sum(K_i r_i^0 / u_i) / sum(K_i) */
    double num = 0.0, den = 0.0;
    for (size_t i = 0; i < veh->n; ++i) {
        num += veh->wheel[i].K_x_N * veh->wheel[i].r0_m / u[i];
        den += veh->wheel[i].K_x_N;
    }
    return num / den;
}

double vds_rolling_radius_base(const vds_vehicle *veh)
{
    /* Eq. (27): r_a*^0 = sum(K_i r_i^0) / (u_fd sum(K_i)) */
    double num = 0.0, den = 0.0;
    for (size_t i = 0; i < veh->n; ++i) {
        num += veh->wheel[i].K_x_N * veh->wheel[i].r0_m;
        den += veh->wheel[i].K_x_N;
    }
    return num / (veh->u_fd * den);
}

void vds_kinematic_discrepancy(const vds_vehicle *veh, const double *u, double *m_H)
{
    /* Eqs. (6), (10), (11): m_Hi = 1 - r_a^0 u_i / r_i^0 */
    const double r_a0 = vds_rolling_radius(veh, u);
    for (size_t i = 0; i < veh->n; ++i)
        m_H[i] = 1.0 - r_a0 * u[i] / veh->wheel[i].r0_m;
}

void vds_state_at_speed(const vds_vehicle *veh, const double *u, double V_x_m_s, vds_state *out)
{
    const size_t n = veh->n;
    const double omega0 = veh->omega0_rad_s;
    out->n = n;
    out->r_a0_m = vds_rolling_radius(veh, u);
    out->r_a0_star_m = vds_rolling_radius_base(veh);
    out->V_a_m_s = omega0 * out->r_a0_m;           /* Eq. (5) */
    out->V_a_star_m_s = omega0 * out->r_a0_star_m; /* Eq. (21) */
    const double x = V_x_m_s / out->V_a_m_s;        /* 1 - s_da */
    out->s_da = 1.0 - x;                            /* Eq. (12) */
    out->V_x_m_s = V_x_m_s;                         /* Eq. (13) */
    double sum_Kr_u = 0.0, sum_Kr = 0.0, sum_F = 0.0;
    for (size_t i = 0; i < n; ++i) {
        const vds_wheel *w = &veh->wheel[i];
        out->u[i] = u[i];
        out->m_H[i] = 1.0 - out->r_a0_m * u[i] / w->r0_m;       /* Eq. (11) */
        out->omega_rad_s[i] = omega0 / u[i];                    /* Eq. (23) */
        out->V_t_m_s[i] = out->omega_rad_s[i] * w->r0_m;        /* Eq. (3) */
        out->s[i] = 1.0 - (1.0 - out->m_H[i]) * x;              /* Eq. (16) */
        out->F_x_N[i] = vds_traction_force(&w->traction, out->s[i], NULL); /* Eq. (25) */
        out->torque_N_m[i] = out->F_x_N[i] * w->r0_m;
        out->power_W[i] = out->torque_N_m[i] * out->omega_rad_s[i];
        sum_Kr_u += w->K_x_N * w->r0_m / u[i];
        sum_Kr += w->K_x_N * w->r0_m;
        sum_F += out->F_x_N[i];
    }
    out->residual_N = sum_F - veh->F_sum_N;
    out->eta_vmp = x * out->r_a0_m / out->r_a0_star_m;      /* Eq. (29) */
    out->eta_vmp_eq30 = x * veh->u_fd * sum_Kr_u / sum_Kr;  /* Eq. (30) */
    out->s_dv = 1.0 - out->eta_vmp;                         /* Eq. (22) */
    out->status = VDS_OK;
}

double vds_omega0_for_V_a_star(const vds_vehicle *veh, double V_a_star_m_s)
{
    return V_a_star_m_s / vds_rolling_radius_base(veh); /* Eq. (21) */
}

double vds_resistance_total(const vds_resistance *res, double mass_kg, double g_m_s2,
                            double sum_R_z_N)
{
    /* Eq. (2): F_sum = sum R_x + F_d + F_a + D_a + W sin(theta_g) */
    const double deg = 3.14159265358979323846 / 180.0;
    return res->rolling_resistance_coefficient * sum_R_z_N + res->drawbar_pull_N +
           mass_kg * res->acceleration_m_s2 + res->air_drag_N +
           mass_kg * g_m_s2 * sin(res->grade_deg * deg);
}

/*
 * Force balance of Eq. (26) in the unknown x = V_x / V_a = 1 - s_da.
 * With a_i = 1 - m_Hi = V_a / V_ti, Eq. (16) reads s_i = 1 - a_i x, so
 * G(x) = sum F_i(1 - a_i x) - F_sum is strictly decreasing in x. One transcendental call per
 * wheel per evaluation (vds_traction_force). With d2G_dx2 (not NULL) also G'' = sum a_i^2 F_i'',
 * from F'' = -k sign(s) F' (Eq. 25), without another call.
 */
static double force_balance(const vds_vehicle *veh, const double *a, double x, double *dG_dx,
                            double *d2G_dx2, double *F_N, double *dF_ds)
{
    double G = -veh->F_sum_N, dG = 0.0, d2G = 0.0;
    for (size_t i = 0; i < veh->n; ++i) {
        double dF;
        const double s = 1.0 - a[i] * x;
        const double F = traction_force(&veh->wheel[i].traction, s, &dF);
        G += F;
        dG -= a[i] * dF;
        d2G -= a[i] * a[i] * (s < 0.0 ? -1.0 : 1.0) * veh->wheel[i].traction.k * dF;
        if (F_N)
            F_N[i] = F;
        if (dF_ds)
            dF_ds[i] = dF;
    }
    *dG_dx = dG;
    if (d2G_dx2)
        *d2G_dx2 = d2G;
    return G;
}

/* Every number of a state that the caller reads is finite (the "never NaN with VDS_OK" rule). */
int vds_state_is_finite(const vds_state *st)
{
    /* v * 0 is +-0 for a finite v and NaN for an infinite or NaN one, so a sum of the products
     * is 0 exactly when every value is finite: one branch instead of 10 + 8 n. Four sums, not
     * one: a single chain of 10 + 8 n dependent additions is the latency of the test */
    double z0 = st->r_a0_m * 0.0 + st->r_a0_star_m * 0.0 + st->s_da * 0.0 + st->V_a_m_s * 0.0;
    double z1 = st->V_a_star_m_s * 0.0 + st->V_x_m_s * 0.0 + st->eta_vmp * 0.0;
    double z2 = st->eta_vmp_eq30 * 0.0 + st->s_dv * 0.0 + st->residual_N * 0.0, z3 = 0.0;
    for (size_t i = 0; i < st->n && i < VDS_MAX_WHEELS; ++i) {
        z0 += st->u[i] * 0.0 + st->m_H[i] * 0.0;
        z1 += st->s[i] * 0.0 + st->F_x_N[i] * 0.0;
        z2 += st->torque_N_m[i] * 0.0 + st->omega_rad_s[i] * 0.0;
        z3 += st->V_t_m_s[i] * 0.0 + st->power_W[i] * 0.0;
    }
    return (z0 + z1) + (z2 + z3) == 0.0;
}

/* The bracket [x_lo, x_hi] of the Eq. (26) root: G(x_lo) > 0 >= G(x_hi). x_hi = 1 / a_min puts
 * every s_i <= 0, so G(x_hi) <= -F_sum < 0 whenever F_sum > 0; only a negative F_sum (downhill)
 * needs the bracket widened, at most max_iter doublings. */
static vds_status bracket(const vds_vehicle *veh, const double *a, double a_min, int max_iter,
                          double *x_lo, double *x_hi, double *G_hi)
{
    double dG;
    *x_lo = 0.0;
    *x_hi = 1.0 / a_min;
    *G_hi = veh->F_sum_N > 0.0 ? -1.0 : force_balance(veh, a, *x_hi, &dG, NULL, NULL, NULL);
    for (int it = 0; *G_hi > 0.0; ++it) {
        if (it >= max_iter)
            return VDS_ERR_NO_CONVERGENCE;
        *x_lo = *x_hi;
        *x_hi *= 2.0;
        *G_hi = force_balance(veh, a, *x_hi, &dG, NULL, NULL, NULL);
    }
    return VDS_OK;
}

/*
 * Halley's last step taken without evaluating the law again. At x the force balance G, G', G''
 * and every wheel's F_i, F_i' are known; Halley's step is h = h_N / (1 + c h_N) with the Newton
 * step h_N = -G / G' and c = G'' / (2 G'). By Taylor's theorem to third order the first two
 * orders of G(x + h) cancel by the step's construction and
 *   G(x + h) = -G' c^2 h_N h^2 + G'''(xi) h^3 / 6,
 * where the law's F''' = k^2 F' (Eq. 25 on one side of s = 0) bounds |G'''| by
 * (a k)_max^2 e^{(a k)_max |h|} |G'| over the step. So x + h is within
 *   c^2 |h_N| h^2 + (a k)_max^2 e^{(a k)_max |h|} |h|^3 / 6
 * of the root, times |G'(x)| / |G'| between x + h and the root, at most e^{0.1} (|G''| <=
 * (a k)_max |G'|). Where the bound is within half the solve's tolerance (x + h within 0.553 of
 * it, measured at most 0.51), x + h is the answer and each
 * wheel's force its second-order Taylor polynomial in the slip step -a_i h,
 *   F_i(s_i - a_i h) = F_i - F_i' a_i h + F_i'' (a_i h)^2 / 2,   F'' = -k sign(s) F',
 * whose remainder k^2 F' e^{...} (a_i |h|)^3 / 6 is within F_i' a_i times that half tolerance:
 * no more than the tolerance on x itself moves F_i. Not across a wheel's s = 0 (F'' jumps there),
 * not out of the bracket, not where (a k)_max |h| > 0.1. Returns 1 with x and F updated, else 0:
 * the iteration goes on and evaluates the law at its next point.
 */
static int halley_last_step(const vds_vehicle *veh, const double *a, double ak_max,
                            const vds_root *r, double G, double dG, double d2G, double halley,
                            double *x, double *F, const double *dF)
{
    const double h = -G / (dG * halley), x_new = *x + h, m = ak_max * fabs(h);
    if (!(x_new > r->a && x_new < r->b) || !(m <= 0.1))
        return 0;
    const double h_N = -G / dG, c = d2G / (2.0 * dG);
    const double bound = c * c * fabs(h_N) * h * h + m * m * 1.106 * fabs(h) / 6.0; /* e^0.1 */
    if (!(bound <= 0.5 * (r->opts.tol_x_abs + r->opts.tol_x_rel * fabs(x_new))))
        return 0;
    for (size_t i = 0; i < veh->n; ++i) {
        const double s = 1.0 - a[i] * *x, ds = -a[i] * h;
        if (!(s * (s + ds) > 0.0))
            return 0;
    }
    for (size_t i = 0; i < veh->n; ++i) {
        const double s = 1.0 - a[i] * *x, ds = -a[i] * h;
        const double d2F = -(s < 0.0 ? -1.0 : 1.0) * veh->wheel[i].traction.k * dF[i];
        F[i] += dF[i] * ds + 0.5 * d2F * ds * ds;
    }
    *x = x_new;
    return 1;
}

vds_status vds_evaluate(const vds_vehicle *veh, const double *u, const vds_solve_opts *opts,
                        vds_state *out)
{
    if (!out)
        return VDS_ERR_INVALID;
    vds_status st = vds_vehicle_check(veh);
    if (st != VDS_OK) {
        memset(out, 0, sizeof *out);
        return out->status = st;
    }
    /* not a memset of out first (1.1 kB: a real share of a sub-microsecond call): a solve that
     * succeeds writes every field and every entry at i < n. One that fails leaves what it
     * computed before it failed (the ratios' part of the state, for an immobilized vehicle)
     * and zeros elsewhere: so it is solved again on a zeroed out, the same deterministic
     * function of its inputs (failures are rare; their cost does not matter) */
    if ((st = vds_evaluate_checked(veh, u, opts, out)) != VDS_OK) {
        memset(out, 0, sizeof *out);
        st = vds_evaluate_checked(veh, u, opts, out);
    }
    return st;
}

vds_status vds_evaluate_checked(const vds_vehicle *veh, const double *u,
                                const vds_solve_opts *opts, vds_state *out)
{
    vds_status st;
    if (!u)
        return out->status = VDS_ERR_INVALID;
    const size_t n = veh->n;
    out->n = n;
    for (size_t i = 0; i < n; ++i) {
        if (!within(u[i] / veh->u_fd, VDS_U_REL_MIN, VDS_U_REL_MAX))
            return out->status = VDS_ERR_INVALID;
        out->u[i] = u[i];
    }
    const vds_solve_opts o = opts ? *opts : vds_solve_opts_default();
    if (!(o.tol_x > 0.0) || o.max_iter < 1)
        return out->status = VDS_ERR_INVALID;

    const double omega0 = veh->omega0_rad_s;
    out->r_a0_m = vds_rolling_radius(veh, u);
    out->r_a0_star_m = vds_rolling_radius_base(veh);
    out->V_a_m_s = omega0 * out->r_a0_m;           /* Eq. (5) */
    out->V_a_star_m_s = omega0 * out->r_a0_star_m; /* Eq. (21) */

    double a[VDS_MAX_WHEELS];
    double a_min = HUGE_VAL, ak_max = 0.0, capacity_N = 0.0, traction_at_rest_N = 0.0,
           slope0 = 0.0;
    for (size_t i = 0; i < n; ++i) {
        const vds_wheel *w = &veh->wheel[i];
        out->m_H[i] = 1.0 - out->r_a0_m * u[i] / w->r0_m; /* Eq. (11) */
        out->omega_rad_s[i] = omega0 / u[i];              /* Eq. (23) */
        out->V_t_m_s[i] = out->omega_rad_s[i] * w->r0_m;  /* Eq. (3) */
        a[i] = out->r_a0_m * u[i] / w->r0_m;              /* 1 - m_Hi */
        a_min = fmin(a_min, a[i]);
        ak_max = fmax(ak_max, a[i] * w->traction.k);
        const double F_max = w->traction.mu_px * w->traction.R_z_N, k = w->traction.k;
        capacity_N += F_max;
        traction_at_rest_N += F_max * k / (1.0 + k); /* <= F(1) = F_max (1 - e^-k) */
        slope0 += F_max * k;                         /* dF/ds at s = 0 */
    }
    /* V_x > 0 needs G(0) > 0: the wheels at s = 1 (V_x = 0) must exceed F_sum (Eq. 26); the
     * bound above decides without the law unless F_sum is close to it */
    if (!(traction_at_rest_N > veh->F_sum_N)) {
        traction_at_rest_N = 0.0;
        for (size_t i = 0; i < n; ++i) /* every s_i = 1 */
            traction_at_rest_N += vds_traction_force(&veh->wheel[i].traction, 1.0, NULL);
        if (!(traction_at_rest_N > veh->F_sum_N))
            return out->status = VDS_IMMOBILIZED;
    }
    if (veh->F_sum_N <= -capacity_N)
        return out->status = VDS_NO_EQUILIBRIUM;
    double x_lo, x_hi, G_hi;
    if ((st = bracket(veh, a, a_min, o.max_iter, &x_lo, &x_hi, &G_hi)) != VDS_OK)
        return out->status = st;

    /* Safeguarded Halley (roots.h's Newton stepper given Halley's effective slope
     * G' - G G'' / (2 G'), so that its step -G / slope is Halley's: cubic convergence, one
     * evaluation fewer than Newton from the same start; the bracket and the step test are
     * Newton's) on [x_lo, x_hi]. First guess: equal slips s on the law with the capacity-weighted
     * k, sum mu R_z (1 - e^{-k s}) = F_sum, exact when every ratio is u_fd on equal wheels (two
     * or three steps otherwise). The last step is taken without another evaluation where its
     * remainder is within the tolerance (halley_last_step): two evaluations where three were. */
    vds_root_opts ro = vds_root_opts_default();
    ro.tol_x_abs = o.tol_x;
    ro.tol_x_rel = o.tol_x;
    ro.max_iter = o.max_iter;
    vds_root r;
    vds_root_set(&r, VDS_ROOT_NEWTON, x_lo, traction_at_rest_N - veh->F_sum_N, x_hi,
                 G_hi == 0.0 ? 0.0 : -1.0, &ro);
    const double k_mean = slope0 / capacity_N, share = veh->F_sum_N / capacity_N;
    double x = share < 1.0 ? 1.0 + log1p(-share) / k_mean : 0.5 * (x_lo + x_hi);
    if (!(x > x_lo && x < x_hi))
        x = 0.5 * (x_lo + x_hi);
    vds_root_outcome outcome;
    double F[VDS_MAX_WHEELS], dF[VDS_MAX_WHEELS], sum_F = 0.0;
    for (;;) {
        double dG, d2G;
        const double G = force_balance(veh, a, x, &dG, &d2G, F, dF);
        const double halley = 1.0 - G * d2G / (2.0 * dG * dG);
        /* the correction only where it is a modest one (near the root); Newton elsewhere */
        const int use_halley = halley > 0.5 && halley < 2.0;
        vds_root_take(&r, x, G, use_halley ? dG * halley : dG);
        if ((outcome = vds_root_test(&r)) != VDS_ROOT_CONTINUE)
            break;
        if (use_halley && halley_last_step(veh, a, ak_max, &r, G, dG, d2G, halley, &x, F, dF))
            break; /* outcome VDS_ROOT_CONTINUE: converged by the last step's bound */
        x = vds_root_next(&r);
    }
    if (outcome == VDS_ROOT_CAP)
        return out->status = VDS_ERR_NO_CONVERGENCE;
    /* the state at the last point (taken, or reached by the last step), whose forces F are at
     * hand: Eqs. (12), (13), (16), (25), (29), (30) without evaluating the law again */
    out->s_da = 1.0 - x;
    out->V_x_m_s = out->V_a_m_s * x;
    double sum_Kr_u = 0.0, sum_Kr = 0.0;
    for (size_t i = 0; i < n; ++i) {
        const vds_wheel *w = &veh->wheel[i];
        out->s[i] = 1.0 - a[i] * x;
        out->F_x_N[i] = F[i];
        out->torque_N_m[i] = F[i] * w->r0_m;
        out->power_W[i] = out->torque_N_m[i] * out->omega_rad_s[i];
        sum_F += F[i];
        sum_Kr_u += w->K_x_N * w->r0_m / u[i];
        sum_Kr += w->K_x_N * w->r0_m;
    }
    out->residual_N = sum_F - veh->F_sum_N;
    out->eta_vmp = x * out->r_a0_m / out->r_a0_star_m;     /* Eq. (29) */
    out->eta_vmp_eq30 = x * veh->u_fd * sum_Kr_u / sum_Kr; /* Eq. (30) */
    out->s_dv = 1.0 - out->eta_vmp;                        /* Eq. (22) */
    out->iterations = r.iter;
    if (!vds_state_is_finite(out)) /* cannot happen within the documented input ranges */
        return out->status = VDS_ERR_NO_CONVERGENCE;
    return out->status = VDS_OK;
}
