/*
 * The optimizer's shared context: per-wheel constants, the law, the normalization's cost phi and
 * its marginal cost m, the budget gap (optimize_impl.h has the notation).
 */
#include <math.h>
#include <string.h>

#include "../traction_impl.h"
#include "optimize_impl.h"

void opt_ctx_init(opt_ctx *c, const vds_vehicle *veh, const vds_opt_problem *p)
{
    /* field by field, not a memset of the whole context (it is several kB: a real share of a
     * sub-microsecond call); the per-solve arrays are written before they are read */
    c->scale_N = 0.0;
    c->mu = 0.0;
    c->have_mu = c->unique_mu = c->iterations = c->capped = c->budget_reached = 0;
    c->forces_ready = c->box_empty = c->last_side = c->breaks_ready = 0;
    c->V_fit = c->mu_fit = 0.0;
    c->have_seed = 0;
    c->veh = veh;
    c->p = p;
    c->n = veh->n;
    c->cost = p->norm == VDS_NORM_NONE ? VDS_NORM_RATIO_SUM : p->norm;
    c->roots = vds_root_opts_default();
    c->roots.tol_x_rel = p->tol_rel;
    c->roots.max_iter = p->max_iter;
    for (size_t i = 0; i < c->n; ++i) {
        const vds_wheel *wh = &veh->wheel[i];
        opt_wheel *w = &c->w[i];
        c->s_F[i] = NAN; /* opt_force's cache: empty */
        c->ws_mu[i] = NAN;
        w->r = wh->r0_m;
        w->k = wh->traction.k;
        w->F_max = wh->traction.mu_px * wh->traction.R_z_N;
        w->slope0 = w->F_max * w->k;
        w->log_m0 = NAN; /* opt_ctx_costs */
        c->scale_N += w->F_max;
        /* the torque limit as a force bounds the slip: hi0 where F = T_max / r, or s_max */
        const double F_T = p->T_max_N_m[i] / wh->r0_m;
        w->hi0 = p->s_max;
        if (isfinite(F_T) && F_T < opt_force(c, i, p->s_max, NULL))
            w->hi0 = vds_traction_slip(&wh->traction, F_T);
        c->s[i] = 0.0;
        c->s_P[i] = c->V_P[i] = c->dsP_dV[i] = c->F_P[i] = c->dF_P[i] = 0.0;
        w->lo0 = p->no_skid ? 0.0 : -HUGE_VAL;
        if (!p->no_skid && F_T < w->F_max)
            w->lo0 = vds_traction_slip(&wh->traction, -F_T);
        w->u_lo = opt_max(p->u_min[i], veh->omega0_rad_s / p->omega_max_rad_s[i]);
        w->u_max = p->u_max[i];
        w->P_max = p->P_max_W[i];
    }
    c->ftol_N = 1e-13 * c->scale_N;
}

void opt_ctx_costs(opt_ctx *c)
{
    for (size_t i = 0; i < c->n; ++i) {
        opt_wheel *w = &c->w[i];
        w->log_m0 = c->cost == VDS_NORM_MEAN_SPEED ? -log(w->r * w->slope0)
                    : c->cost == VDS_NORM_POWER    ? 0.0
                                                   : log(w->r / w->slope0);
    }
}

double opt_force(opt_ctx *c, size_t i, double s, double *dF)
{
    /* Eq. (25), exponential law: traction_impl.h's traction_exponential, cached per wheel */
    const opt_wheel *w = &c->w[i];
    if (s == 0.0) { /* the no-skid bound: no transcendental call */
        ++c->iterations;
        if (dF)
            *dF = w->slope0;
        return 0.0;
    }
    if (s != c->s_F[i]) { /* not the last slip: evaluate */
        ++c->iterations;
        c->s_F[i] = s;
        c->F_s[i] = traction_exponential(w->F_max, w->k, s, &c->dF_s[i]);
    }
    if (dF)
        *dF = c->dF_s[i];
    return c->F_s[i];
}

void opt_force_set(opt_ctx *c, size_t i, double s, double F, double dF)
{
    c->s_F[i] = s;
    c->F_s[i] = F;
    c->dF_s[i] = dF;
}

double opt_ln_m(opt_ctx *c, size_t i, double s, double *dlnm)
{
    const opt_wheel *w = &c->w[i];
    ++c->iterations;
    const double q = 1.0 - s;
    if (s == 0.0 && c->cost != VDS_NORM_RATIO_SUM) { /* the no-skid bound, without a log */
        if (dlnm)
            *dlnm = c->cost == VDS_NORM_MEAN_SPEED ? 2.0 + w->k : 2.0;
        return w->log_m0;
    }
    switch (c->cost) {
    case VDS_NORM_MEAN_SPEED:
        /* m = 1 / (r q^2 F'),  F' = mu R_z k e^{-k s} */
        if (dlnm)
            *dlnm = 2.0 / q + w->k;
        return w->log_m0 - 2.0 * log(q) + w->k * s;
    case VDS_NORM_POWER: {
        /* m = d(F/q)/dF = 1/q + (F/F') / q^2 = (q + R) / q^2,  R = F/F' = (e^{ks} - 1) / k:
         * from the force and slope at s when they are opt_force's last (the joint iteration,
         * the values at the bounds and the power caps evaluate both at one slip), else one
         * expm1 */
        const double R = s == c->s_F[i] ? c->F_s[i] / c->dF_s[i] : expm1(w->k * s) / w->k;
        if (dlnm)
            *dlnm = w->k * R / (q + R) + 2.0 / q;
        return log((q + R) / (q * q));
    }
    case VDS_NORM_RATIO_SUM:
    case VDS_NORM_NONE:
        break;
    }
    /* ratio-sum: m = r / F' = (r / (mu R_z k)) e^{k s}: no transcendental call */
    if (dlnm)
        *dlnm = w->k;
    return w->log_m0 + w->k * s;
}

double opt_phi(opt_ctx *c, size_t i, double s)
{
    const opt_wheel *w = &c->w[i];
    switch (c->cost) {
    case VDS_NORM_MEAN_SPEED: return 1.0 / (w->r * (1.0 - s));
    case VDS_NORM_POWER: return opt_force(c, i, s, NULL) / (1.0 - s);
    case VDS_NORM_RATIO_SUM:
    case VDS_NORM_NONE: break;
    }
    return -w->r * (1.0 - s);
}

static double sum_phi(opt_ctx *c)
{
    double Phi = 0.0;
    for (size_t i = 0; i < c->n; ++i)
        Phi += opt_phi(c, i, c->s[i]);
    return Phi;
}

double opt_speed_from_budget(opt_ctx *c)
{
    const double Phi = sum_phi(c), w0 = c->veh->omega0_rad_s;
    switch (c->p->norm) {
    case VDS_NORM_RATIO_SUM: return -w0 * Phi / c->p->ratio_sum;
    case VDS_NORM_MEAN_SPEED: return c->p->inv_ratio_sum * w0 / Phi;
    case VDS_NORM_POWER: return c->p->power_W / Phi;
    case VDS_NORM_NONE: break;
    }
    return 0.0;
}

/* The power budget's scale: P, or for a budget below a billionth of the wheels' capacity at the
 * reference speed (sum mu R_z omega_0 r_1 / u_fd) that instead. With P = 0 (a braking load may
 * regenerate) the gap was divided by 1e-300: psi then had no scale, and the skid speed search's
 * absolute tests (its noise level, a bracket's psi) never ended it (VDS_ERR_NO_CONVERGENCE,
 * found by the ninth round's review). Any P the paper's problems use is far above the floor. */
static double power_scale(const opt_ctx *c)
{
    const double V_ref = c->veh->omega0_rad_s * c->w[0].r / c->veh->u_fd;
    return fmax(c->p->power_W, 1e-9 * c->scale_N * V_ref);
}

double opt_budget_gap(opt_ctx *c, double V)
{
    const double Phi = sum_phi(c), w0 = c->veh->omega0_rad_s;
    switch (c->p->norm) {
    /* each relative to its budget: 1 - sum u / U, sum (1/u) / K - 1, sum P_i / P - 1 (with
     * sum u = -omega_0 Phi / V and sum 1/u = V Phi / omega_0), so that OPT_BUDGET_TOL is the
     * budget's relative accuracy for every normalization (ratio-sum's gap was scaled by V /
     * omega_0, about 0.1, and mean-speed's was absolute in sum 1/u) */
    case VDS_NORM_RATIO_SUM: return 1.0 + w0 * Phi / (V * c->p->ratio_sum);
    case VDS_NORM_MEAN_SPEED: return Phi * V / (w0 * c->p->inv_ratio_sum) - 1.0;
    case VDS_NORM_POWER: /* sum P_i - P, relative to power_scale (P but for a tiny P) */
        return (Phi * V - c->p->power_W) / power_scale(c);
    case VDS_NORM_NONE: break;
    }
    return 0.0;
}

/* d psi / d ln V by the envelope theorem (optimize_impl.h). */
double opt_psi_slope(opt_ctx *c, double V, double lambda, int skid)
{
    const double w0 = c->veh->omega0_rad_s;
    double dPhi = 0.0, Phi = 0.0;
    for (size_t i = 0; i < c->n; ++i) {
        const opt_wheel *w = &c->w[i];
        const double si = c->s[i], x = V / (w0 * w->r), q = 1.0 - si;
        Phi += opt_phi(c, i, si);
        double db = 0.0;
        if (si == c->lo[i] && c->lo[i] > (skid ? w->lo0 : fmax(w->lo0, 0.0)))
            db = -w->u_max * x;
        else if (si == c->hi[i] && c->hi[i] < w->hi0) {
            if (c->hi[i] == 1.0 - w->u_lo * x)
                db = -w->u_lo * x;
            else { /* the power cap */
                double dF;
                const double F = opt_force(c, i, si, &dF);
                db = -F * V / (dF * V + w->P_max);
            }
        }
        if (db == 0.0)
            continue;
        double dF;
        const double F = opt_force(c, i, si, &dF);
        double dphi; /* phi_i'(s) */
        switch (c->cost) {
        case VDS_NORM_MEAN_SPEED: dphi = 1.0 / (w->r * q * q); break;
        case VDS_NORM_POWER: dphi = (dF * q + F) / (q * q); break;
        default: dphi = w->r; break;
        }
        dPhi += (dphi - lambda * dF) * db;
    }
    switch (c->p->norm) { /* the derivatives of opt_budget_gap's scaled forms */
    case VDS_NORM_RATIO_SUM: return w0 * (dPhi - Phi) / (V * c->p->ratio_sum);
    case VDS_NORM_MEAN_SPEED: return V * (dPhi + Phi) / (w0 * c->p->inv_ratio_sum);
    case VDS_NORM_POWER: return (V * dPhi + Phi * V) / power_scale(c);
    case VDS_NORM_NONE: break;
    }
    return 0.0;
}
