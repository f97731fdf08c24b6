/*
 * The independent solution of vds_optimize's problem with NLopt's SLSQP, in the ratios u
 * directly, with analytic gradients by implicit differentiation of Eq. (26):
 *
 *   G(V, u) = sum_i F_i(s_i) - F_sum = 0,   s_i = 1 - V u_i / (omega_0 r_i)   (Eqs. 16, 26)
 *   dV/du_j = -(dG/du_j) / (dG/dV) = -(F'_j V / r_j) / sum_i (F'_i u_i / r_i)
 *   ds_i/du_j = -(u_i / (omega_0 r_i)) dV/du_j - [i = j] V / (omega_0 r_i)
 *
 * so one model evaluation (vds_evaluate) gives the objective, every constraint and every
 * gradient. The normalization is a budget (an inequality), as in vds_optimize.
 */
#define _POSIX_C_SOURCE 200809L
#include "reference_nlopt.h"

#include <math.h>
#include <nlopt.h>
#include <string.h>
#include <time.h>

static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

typedef struct {
    const vds_vehicle *veh;
    const vds_opt_problem *p;
    int evaluations;
    /* the last evaluation and its derivatives */
    int have;
    double u[VDS_MAX_WHEELS];
    vds_state st;
    double dV[VDS_MAX_WHEELS];                  /* dV_x / du_j */
    double dF[VDS_MAX_WHEELS][VDS_MAX_WHEELS];  /* dF_i / du_j */
} ref_ctx;

static const vds_state *eval(ref_ctx *c, const double *u)
{
    const size_t n = c->veh->n;
    if (c->have && memcmp(u, c->u, n * sizeof *u) == 0)
        return &c->st;
    memcpy(c->u, u, n * sizeof *u);
    vds_evaluate(c->veh, u, NULL, &c->st);
    ++c->evaluations;
    c->have = 1;
    const double w0 = c->veh->omega0_rad_s, V = c->st.V_x_m_s;
    double slope[VDS_MAX_WHEELS], den = 0.0;
    for (size_t i = 0; i < n; ++i) {
        vds_traction_force(&c->veh->wheel[i].traction, c->st.s[i], &slope[i]);
        den += slope[i] * u[i] / c->veh->wheel[i].r0_m;
    }
    for (size_t j = 0; j < n; ++j)
        c->dV[j] = c->st.status == VDS_OK ? -(slope[j] * V / c->veh->wheel[j].r0_m) / den : 0.0;
    for (size_t i = 0; i < n; ++i) {
        const double r = c->veh->wheel[i].r0_m;
        for (size_t j = 0; j < n; ++j) {
            const double ds = -(u[i] / (w0 * r)) * c->dV[j] - (i == j ? V / (w0 * r) : 0.0);
            c->dF[i][j] = slope[i] * ds;
        }
    }
    return &c->st;
}

/* The budget as g(u) <= 0 (relative) and its gradient (if g_grad is not NULL). */
static double budget(ref_ctx *c, const double *u, double *g_grad)
{
    const vds_state *st = eval(c, u);
    const size_t n = c->veh->n;
    const vds_opt_problem *p = c->p;
    const double val = vds_normalization_value(p->norm, st);
    for (size_t j = 0; g_grad && j < n; ++j) {
        switch (p->norm) {
        case VDS_NORM_RATIO_SUM: g_grad[j] = -1.0 / p->ratio_sum; break;
        case VDS_NORM_MEAN_SPEED: g_grad[j] = -1.0 / (u[j] * u[j] * p->inv_ratio_sum); break;
        case VDS_NORM_POWER: {
            double d = 0.0;
            for (size_t i = 0; i < n; ++i) { /* P_i = F_i r_i omega_0 / u_i */
                const double k = c->veh->wheel[i].r0_m * c->veh->omega0_rad_s;
                d += k * (c->dF[i][j] / u[i] - (i == j ? st->F_x_N[i] / (u[i] * u[i]) : 0.0));
            }
            g_grad[j] = d / p->power_W;
            break;
        }
        case VDS_NORM_NONE: g_grad[j] = 0.0; break;
        }
    }
    switch (p->norm) {
    case VDS_NORM_RATIO_SUM: return 1.0 - val / p->ratio_sum; /* sum u >= U */
    case VDS_NORM_MEAN_SPEED: return val / p->inv_ratio_sum - 1.0;
    case VDS_NORM_POWER: return val / p->power_W - 1.0;
    case VDS_NORM_NONE: break;
    }
    return -1.0;
}

/* Constraint values g_k(u) <= 0 (relative) and their gradients; returns how many. */
static unsigned constraints(ref_ctx *c, const double *u, double *g, double *grad)
{
    const vds_state *st = eval(c, u);
    const size_t n = c->veh->n;
    const vds_opt_problem *p = c->p;
    unsigned m = 0;
    for (size_t i = 0; i < n; ++i) {
        const double cap = c->veh->wheel[i].traction.mu_px * c->veh->wheel[i].traction.R_z_N;
        const double r = c->veh->wheel[i].r0_m, w0 = c->veh->omega0_rad_s;
        const int skid = p->no_skid, T = isfinite(p->T_max_N_m[i]), P = isfinite(p->P_max_W[i]);
        g[m] = skid ? -st->F_x_N[i] / cap : -1.0;
        for (size_t j = 0; grad && j < n; ++j)
            grad[m * n + j] = skid ? -c->dF[i][j] / cap : 0.0;
        ++m;
        const double sgn = st->torque_N_m[i] < 0.0 ? -1.0 : 1.0;
        g[m] = T ? (fabs(st->torque_N_m[i]) - p->T_max_N_m[i]) / p->T_max_N_m[i] : -1.0;
        for (size_t j = 0; grad && j < n; ++j)
            grad[m * n + j] = T ? sgn * r * c->dF[i][j] / p->T_max_N_m[i] : 0.0;
        ++m;
        g[m] = P ? (st->power_W[i] - p->P_max_W[i]) / p->P_max_W[i] : -1.0;
        for (size_t j = 0; grad && j < n; ++j)
            grad[m * n + j] = P ? r * w0 * (c->dF[i][j] / u[i] -
                                            (i == j ? st->F_x_N[i] / (u[i] * u[i]) : 0.0)) /
                                      p->P_max_W[i]
                                : 0.0;
        ++m;
    }
    g[m] = budget(c, u, grad ? grad + m * n : NULL);
    return m + 1;
}

static void lower_bounds(const vds_vehicle *veh, const vds_opt_problem *p, double *lb, double *ub)
{
    for (size_t i = 0; i < veh->n; ++i) {
        lb[i] = fmax(p->u_min[i], veh->omega0_rad_s / p->omega_max_rad_s[i]);
        lb[i] = fmax(lb[i], 1e-6 * veh->u_fd);
        ub[i] = fmin(p->u_max[i], 1e3 * veh->u_fd);
    }
}

double ref_violation(const vds_vehicle *veh, const vds_opt_problem *p, const double *u)
{
    ref_ctx c;
    memset(&c, 0, sizeof c);
    c.veh = veh;
    c.p = p;
    double g[3 * VDS_MAX_WHEELS + 1], lb[VDS_MAX_WHEELS], ub[VDS_MAX_WHEELS], v = 0.0;
    const unsigned m = constraints(&c, u, g, NULL);
    for (unsigned k = 0; k < m; ++k)
        v = fmax(v, g[k]);
    lower_bounds(veh, p, lb, ub);
    for (size_t i = 0; i < veh->n; ++i) {
        v = fmax(v, (lb[i] - u[i]) / lb[i]);
        if (isfinite(p->u_max[i]))
            v = fmax(v, (u[i] - ub[i]) / ub[i]);
    }
    return v;
}

static double objective(unsigned n, const double *x, double *grad, void *data)
{
    ref_ctx *c = data;
    const vds_state *st = eval(c, x);
    if (grad)
        for (unsigned j = 0; j < n; ++j)
            grad[j] = c->dV[j] / st->V_a_star_m_s;
    return st->status == VDS_OK ? st->eta_vmp : 0.0;
}

static void mconstraint(unsigned m, double *result, unsigned n, const double *x, double *grad,
                        void *data)
{
    (void)m;
    (void)n;
    constraints(data, x, result, grad);
}

ref_result ref_optimize(const vds_vehicle *veh, const vds_opt_problem *p, const double *starts,
                        int n_starts, double max_violation, double ftol_rel, int max_eval)
{
    ref_result best;
    memset(&best, 0, sizeof best);
    best.eta_vmp = -HUGE_VAL;
    ref_ctx c;
    memset(&c, 0, sizeof c);
    c.veh = veh;
    c.p = p;
    const unsigned n = (unsigned)veh->n, mc = 3 * n + 1;
    double lb[VDS_MAX_WHEELS], ub[VDS_MAX_WHEELS], tol[3 * VDS_MAX_WHEELS + 1];
    lower_bounds(veh, p, lb, ub);
    for (unsigned k = 0; k < mc; ++k)
        tol[k] = 1e-12;
    for (int sidx = 0; sidx < n_starts; ++sidx) {
        nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, n);
        nlopt_set_lower_bounds(opt, lb);
        nlopt_set_upper_bounds(opt, ub);
        nlopt_set_max_objective(opt, objective, &c);
        nlopt_add_inequality_mconstraint(opt, mc, mconstraint, &c, tol);
        nlopt_set_ftol_rel(opt, ftol_rel);
        nlopt_set_xtol_rel(opt, 1e-14);
        nlopt_set_maxeval(opt, max_eval);
        double x[VDS_MAX_WHEELS], f = 0.0;
        for (unsigned i = 0; i < n; ++i)
            x[i] = fmin(fmax(starts[(size_t)sidx * n + i], lb[i]), ub[i]);
        const double t0 = now_ns();
        const nlopt_result r = nlopt_optimize(opt, x, &f);
        best.optimize_ns += now_ns() - t0;
        nlopt_destroy(opt);
        if (r < 0)
            continue;
        const double v = ref_violation(veh, p, x);
        const double eta = eval(&c, x)->eta_vmp;
        if (v <= max_violation && eta > best.eta_vmp) {
            best.ok = 1;
            best.eta_vmp = eta;
            best.violation = v;
            memcpy(best.u, x, n * sizeof *x);
        }
    }
    best.evaluations = c.evaluations;
    return best;
}
