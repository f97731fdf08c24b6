/*
 * vds_optimize: the problem check, the dispatch to the no-skid KKT solve (kkt.c) or the global
 * skid solve (skid.c), and the result (optimize.h; the method in docs/optimizer.md).
 */
#include <math.h>
#include <string.h>

#include "../model_impl.h"
#include "optimize_impl.h"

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
        if (!(isfinite(p->power_W) && p->power_W >= 0.0)) return VDS_ERR_INVALID;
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
        return VDS_ERR_INVALID; /* the skid enumeration grows as 2^n: see docs/optimizer.md */
    for (size_t i = 0; i < veh->n && !p->no_skid; ++i) /* a skidding wheel needs a lowest slip */
        if (!isfinite(p->u_max[i]) &&
            !(p->T_max_N_m[i] / veh->wheel[i].r0_m <
              veh->wheel[i].traction.mu_px * veh->wheel[i].traction.R_z_N))
            return VDS_ERR_INVALID;
    return VDS_OK;
}

/* The result at speed V with the slippages in c->s (state_ready: res->state holds it already,
 * from the Eq. 26 solve at the fastest ratios); VDS_ERR_NO_CONVERGENCE if not finite. */
static vds_status finish(opt_ctx *c, double V, int state_ready, vds_opt_result *res)
{
    const vds_vehicle *veh = c->veh;
    const vds_opt_problem *p = c->p;
    if (!state_ready) {
        double u[VDS_MAX_WHEELS];
        for (size_t i = 0; i < c->n; ++i)
            u[i] = veh->omega0_rad_s * c->w[i].r * (1.0 - c->s[i]) / V;
        vds_state_at_speed(veh, u, V, &res->state); /* V and the slippages known: no Eq. 26 */
    }
    res->state.iterations = 0; /* for every normalization: the work is res->iterations */
    res->log_lambda = c->mu;
    res->iterations = c->iterations;
    /* (the Eq. 26 solve checked its own state) */
    if (!(V > 0.0) || (!state_ready && !vds_state_is_finite(&res->state)))
        return VDS_ERR_NO_CONVERGENCE;
    const double tol = 1e-9;
    for (size_t i = 0; i < c->n; ++i) {
        unsigned a = 0;
        const double ui = res->state.u[i];
        if (ui <= p->u_min[i] * (1.0 + tol)) a |= VDS_ACTIVE_U_MIN;
        if (ui >= p->u_max[i] * (1.0 - tol)) a |= VDS_ACTIVE_U_MAX;
        if (veh->omega0_rad_s / ui >= p->omega_max_rad_s[i] * (1.0 - tol))
            a |= VDS_ACTIVE_OMEGA_MAX;
        if (p->no_skid && fabs(res->state.s[i]) <= tol) a |= VDS_ACTIVE_NO_SKID;
        if (fabs(res->state.torque_N_m[i]) >= p->T_max_N_m[i] * (1.0 - tol)) a |= VDS_ACTIVE_T_MAX;
        if (res->state.power_W[i] >= p->P_max_W[i] * (1.0 - tol)) a |= VDS_ACTIVE_P_MAX;
        res->active[i] = a;
    }
    const double val = vds_normalization_value(p->norm, &res->state);
    switch (p->norm) {
    case VDS_NORM_RATIO_SUM: res->budget_used = p->ratio_sum / val; break;
    case VDS_NORM_MEAN_SPEED: res->budget_used = val / p->inv_ratio_sum; break;
    case VDS_NORM_POWER: res->budget_used = val / p->power_W; break;
    case VDS_NORM_NONE: res->budget_used = 0.0; break;
    }
    return VDS_OK;
}

/* none: V_x rises with every wheel's speed (dV_x/domega_i > 0), so with bounds only the
 * fastest ratios u_i = u_lo,i are optimal whenever they meet the other constraints. Their
 * Eq. (26) state goes into *fast (the result's state: the vehicle is checked already). */
static int fastest_ratios(opt_ctx *c, double *V, vds_state *fast)
{
    double u_fast[VDS_MAX_WHEELS];
    for (size_t i = 0; i < c->n; ++i)
        u_fast[i] = c->w[i].u_lo;
    if (vds_evaluate_checked(c->veh, u_fast, NULL, fast) != VDS_OK)
        return 0;
    int ok = 1;
    for (size_t i = 0; i < c->n; ++i) {
        ok &= !c->p->no_skid || fast->F_x_N[i] >= 0.0;
        ok &= fabs(fast->torque_N_m[i]) <= c->p->T_max_N_m[i];
        ok &= fast->power_W[i] <= c->p->P_max_W[i];
        c->s[i] = fast->s[i];
    }
    *V = fast->V_x_m_s;
    return ok;
}

/* vds_optimize's solve: the status; res->iterations and res->speed_bounded as the call left
 * them, the rest of *res meaningful only for VDS_OK and VDS_BUDGET_REACHED. */
static vds_status solve(const vds_vehicle *veh, const vds_opt_problem *p, vds_opt_warm *warm,
                        vds_opt_result *res)
{
    vds_status st = vds_vehicle_check(veh);
    if (st != VDS_OK)
        return st;
    if (!p || check_problem(veh, p) != VDS_OK)
        return VDS_ERR_INVALID;

    opt_ctx c;
    opt_ctx_init(&c, veh, p);
    if (!(veh->F_sum_N > -c.scale_N))
        return VDS_NO_EQUILIBRIUM; /* as vds_evaluate: beyond every braking limit */
    /* sum F(hi0) <= F_sum: no slips within the V-free bounds carry the load. Checked cheaply
     * first (F(hi0) < mu R_z), with the law only when that does not decide */
    if (!(veh->F_sum_N < c.scale_N))
        return VDS_IMMOBILIZED;
    /* capacity sum F(hi0) > F_sum, or the vehicle cannot move: decided without the law when
     * a lower bound of it suffices (1 - e^-x >= x / (1 + x), and F(hi0) = T_max / r at a torque
     * cap), else with it */
    double cap_lo = 0.0, capacity_N = 0.0;
    for (size_t i = 0; i < c.n; ++i) {
        const double x = c.w[i].k * p->s_max, F_T = p->T_max_N_m[i] / c.w[i].r;
        cap_lo += opt_min(c.w[i].F_max * x / (1.0 + x), F_T);
    }
    if (!(veh->F_sum_N < cap_lo)) {
        for (size_t i = 0; i < c.n; ++i)
            capacity_N += opt_force(&c, i, c.w[i].hi0, NULL);
        if (!(veh->F_sum_N < capacity_N))
            return VDS_IMMOBILIZED;
    }
    if (p->no_skid && veh->F_sum_N < 0.0)
        return VDS_INFEASIBLE; /* braking needs skidding wheels */
    /* warm start; not for power with a common k, whose cold start (a force split in proportion
     * to capacity: equal slips) is then the optimum itself (equal slips, equal marginal costs)
     * and converges in one evaluation of the joint iteration */
    int common_k = 1;
    for (size_t i = 1; i < c.n; ++i)
        common_k &= c.w[i].k == c.w[0].k;
    if (warm && warm->valid && isfinite(warm->log_lambda) &&
        !(p->norm == VDS_NORM_POWER && common_k)) {
        c.mu = warm->log_lambda;
        c.have_mu = 1;
        for (size_t i = 0; i < c.n; ++i)
            c.s[i] = warm->s[i];
    }
    if (warm && warm->valid && !p->no_skid) { /* the skid solve's incumbent structure */
        c.have_seed = 1;
        for (size_t i = 0; i < c.n; ++i)
            c.s_seed[i] = warm->s[i];
    }

    double V = 0.0;
    int bounded = 1, state_ready = 0;
    if (p->norm == VDS_NORM_NONE && fastest_ratios(&c, &V, &res->state)) {
        st = VDS_OK; /* the answer sits on the ratio / motor-speed bounds */
        state_ready = 1;
    } else {
        /* (whatever fastest_ratios left in res->state, finish overwrites) */
        opt_ctx_costs(&c);
        st = opt_kkt_solve(&c, &V, &bounded);
        if (!p->no_skid) {
            /* skid allowed: the exact global solve, started from the no-skid optimum's speed,
             * which is feasible here too (0 when there is none) */
            const double V_hint = st == VDS_OK && p->norm != VDS_NORM_NONE ? V : 0.0;
            bounded = 1;
            st = opt_skid_solve(&c, V_hint, &V);
        }
    }
    res->speed_bounded = bounded;
    res->iterations = c.iterations; /* the work, also when the call fails */
    if (st == VDS_OK && c.capped)
        st = VDS_ERR_NO_CONVERGENCE;
    if (st == VDS_OK && (st = finish(&c, V, state_ready, res)) == VDS_OK && c.budget_reached)
        st = VDS_BUDGET_REACHED;
    if (warm && st == VDS_OK) {
        warm->valid = 1;
        warm->log_lambda = c.mu;
        for (size_t i = 0; i < c.n; ++i)
            warm->s[i] = res->state.s[i];
    }
    return st;
}

vds_status vds_optimize(const vds_vehicle *veh, const vds_opt_problem *p, vds_opt_warm *warm,
                        vds_opt_result *res)
{
    if (!res)
        return VDS_ERR_INVALID;
    /* not a memset of the whole result first (1.2 kB: 5-7 % of a warm call at n = 2): a call
     * that succeeds writes every field and every array entry at i < n (those at i >= n are
     * left as they were); one that fails leaves a zeroed result, but for the status, the
     * normalization, the work and speed_bounded */
    res->iterations = 0;
    res->speed_bounded = 0;
    const vds_status st = solve(veh, p, warm, res);
    if (st != VDS_OK && st != VDS_BUDGET_REACHED) {
        const int work = res->iterations, bounded = res->speed_bounded;
        memset(res, 0, sizeof *res);
        res->iterations = work;
        res->speed_bounded = bounded;
    }
    res->norm = p ? p->norm : VDS_NORM_RATIO_SUM;
    return res->status = st;
}
