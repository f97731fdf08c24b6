#include "reference_nlopt.h"

#include <math.h>
#include <nlopt.h>
#include <string.h>

typedef struct {
    const vds_vehicle *veh;
    const vds_opt_problem *p;
    int evaluations;
} ref_ctx;

static vds_state eval(ref_ctx *c, const double *u)
{
    vds_state st;
    vds_evaluate(c->veh, u, NULL, &st);
    ++c->evaluations;
    return st;
}

/* Constraint values g_k(u) <= 0, scaled to be relative; returns how many. */
static unsigned constraints(ref_ctx *c, const double *u, double *g)
{
    const vds_state st = eval(c, u);
    const size_t n = c->veh->n;
    unsigned m = 0;
    for (size_t i = 0; i < n; ++i) {
        const double cap = c->veh->wheel[i].traction.mu_px * c->veh->wheel[i].traction.R_z_N;
        g[m++] = c->p->no_skid ? -st.F_x_N[i] / cap : -1.0;
        g[m++] = isfinite(c->p->T_max_N_m[i])
                     ? (fabs(st.torque_N_m[i]) - c->p->T_max_N_m[i]) / c->p->T_max_N_m[i]
                     : -1.0;
        g[m++] = isfinite(c->p->P_max_W[i])
                     ? (st.power_W[i] - c->p->P_max_W[i]) / c->p->P_max_W[i]
                     : -1.0;
    }
    return m;
}

static double normalization(ref_ctx *c, const double *u)
{
    const vds_state st = eval(c, u);
    switch (c->p->norm) {
    case VDS_NORM_RATIO_SUM: return vds_normalization_value(c->p->norm, &st) / c->p->ratio_sum - 1.0;
    case VDS_NORM_MEAN_SPEED: return vds_normalization_value(c->p->norm, &st) / c->p->inv_ratio_sum - 1.0;
    case VDS_NORM_POWER: return vds_normalization_value(c->p->norm, &st) / c->p->power_W - 1.0;
    case VDS_NORM_NONE: break;
    }
    return 0.0;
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
    ref_ctx c = {veh, p, 0};
    double g[3 * VDS_MAX_WHEELS], lb[VDS_MAX_WHEELS], ub[VDS_MAX_WHEELS], v = 0.0;
    const unsigned m = constraints(&c, u, g);
    for (unsigned k = 0; k < m; ++k)
        v = fmax(v, g[k]);
    v = fmax(v, fabs(normalization(&c, u)));
    lower_bounds(veh, p, lb, ub);
    for (size_t i = 0; i < veh->n; ++i) {
        v = fmax(v, (lb[i] - u[i]) / lb[i]);
        if (isfinite(p->u_max[i]))
            v = fmax(v, (u[i] - ub[i]) / ub[i]);
    }
    return v;
}

static double step(double u) { return 1e-7 * u; }

static double objective(unsigned n, const double *x, double *grad, void *data)
{
    ref_ctx *c = data;
    const double f = eval(c, x).eta_vmp;
    if (grad) {
        double y[VDS_MAX_WHEELS];
        memcpy(y, x, n * sizeof *x);
        for (unsigned j = 0; j < n; ++j) {
            const double h = step(x[j]);
            y[j] = x[j] + h;
            const double fp = eval(c, y).eta_vmp;
            y[j] = x[j] - h;
            const double fm = eval(c, y).eta_vmp;
            y[j] = x[j];
            grad[j] = (fp - fm) / (2.0 * h);
        }
    }
    return f;
}

static void mconstraint(unsigned m, double *result, unsigned n, const double *x, double *grad,
                        void *data)
{
    ref_ctx *c = data;
    constraints(c, x, result);
    if (grad) {
        double y[VDS_MAX_WHEELS], gp[3 * VDS_MAX_WHEELS], gm[3 * VDS_MAX_WHEELS];
        memcpy(y, x, n * sizeof *x);
        for (unsigned j = 0; j < n; ++j) {
            const double h = step(x[j]);
            y[j] = x[j] + h;
            constraints(c, y, gp);
            y[j] = x[j] - h;
            constraints(c, y, gm);
            y[j] = x[j];
            for (unsigned k = 0; k < m; ++k)
                grad[k * n + j] = (gp[k] - gm[k]) / (2.0 * h);
        }
    }
}

static double equality(unsigned n, const double *x, double *grad, void *data)
{
    ref_ctx *c = data;
    const double h0 = normalization(c, x);
    if (grad) {
        double y[VDS_MAX_WHEELS];
        memcpy(y, x, n * sizeof *x);
        for (unsigned j = 0; j < n; ++j) {
            const double h = step(x[j]);
            y[j] = x[j] + h;
            const double fp = normalization(c, y);
            y[j] = x[j] - h;
            const double fm = normalization(c, y);
            y[j] = x[j];
            grad[j] = (fp - fm) / (2.0 * h);
        }
    }
    return h0;
}

ref_result ref_optimize(const vds_vehicle *veh, const vds_opt_problem *p, const double *starts,
                        int n_starts, double max_violation, double ftol_rel, int max_eval)
{
    ref_result best;
    memset(&best, 0, sizeof best);
    best.eta_vmp = -HUGE_VAL;
    ref_ctx c = {veh, p, 0};
    const unsigned n = (unsigned)veh->n;
    double lb[VDS_MAX_WHEELS], ub[VDS_MAX_WHEELS], tol[3 * VDS_MAX_WHEELS];
    lower_bounds(veh, p, lb, ub);
    for (unsigned k = 0; k < 3 * n; ++k)
        tol[k] = 1e-12;
    for (int sidx = 0; sidx < n_starts; ++sidx) {
        nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, n);
        nlopt_set_lower_bounds(opt, lb);
        nlopt_set_upper_bounds(opt, ub);
        nlopt_set_max_objective(opt, objective, &c);
        nlopt_add_inequality_mconstraint(opt, 3 * n, mconstraint, &c, tol);
        if (p->norm != VDS_NORM_NONE)
            nlopt_add_equality_constraint(opt, equality, &c, 1e-12);
        nlopt_set_ftol_rel(opt, ftol_rel);
        nlopt_set_xtol_rel(opt, 1e-14);
        nlopt_set_maxeval(opt, max_eval);
        double x[VDS_MAX_WHEELS], f = 0.0;
        for (unsigned i = 0; i < n; ++i)
            x[i] = fmin(fmax(starts[(size_t)sidx * n + i], lb[i]), ub[i]);
        const nlopt_result r = nlopt_optimize(opt, x, &f);
        nlopt_destroy(opt);
        if (r < 0)
            continue;
        const double v = ref_violation(veh, p, x);
        const double eta = eval(&c, x).eta_vmp;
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
