/* The quasi-static drivelines behind one per-step interface (qs_driveline.h). */
#include "vds/qs_driveline.h"

#include <math.h>
#include <string.h>

#include "vds/driveline.h"
#include "vds/roots.h"

const char *vds_qs_kind_name(vds_qs_kind kind)
{
    switch (kind) {
    case VDS_QS_OPEN: return "open";
    case VDS_QS_LOCKED: return "locked";
    case VDS_QS_EQUAL_SLIP: return "equal-slip";
    case VDS_QS_VDS: return "vds";
    }
    return "unknown";
}

vds_status vds_qs_driveline_init(vds_qs_driveline *d, vds_qs_kind kind,
                                 const vds_vehicle_spec *spec, vds_normalization norm,
                                 double target, int no_skid)
{
    if (!d)
        return VDS_ERR_INVALID;
    memset(d, 0, sizeof *d);
    if (!spec || vds_vehicle_check(&spec->model) != VDS_OK || !vds_qs_kind_name(kind))
        return VDS_ERR_INVALID;
    d->kind = kind;
    d->spec = spec;
    d->norm = norm;
    const size_t n = spec->model.n;
    double w_mean = 0.0;
    for (size_t i = 0; i < n; ++i) { /* the central motor: the wheels' limits summed */
        d->T_sum_max_N_m += spec->info[i].T_max_N_m;
        d->P_sum_max_W += spec->info[i].P_max_W;
        w_mean += spec->info[i].omega_max_rad_s / (double)n;
    }
    d->omega0_max_rad_s = spec->model.u_fd * w_mean;
    if (kind == VDS_QS_EQUAL_SLIP || kind == VDS_QS_VDS) {
        vds_opt_problem_for_vehicle(spec, norm, &d->problem);
        d->problem.no_skid = no_skid;
        if (isfinite(target) && norm == VDS_NORM_RATIO_SUM)
            d->problem.ratio_sum = target;
        if (isfinite(target) && norm == VDS_NORM_MEAN_SPEED)
            d->problem.inv_ratio_sum = target;
        if (norm == VDS_NORM_POWER)
            d->problem.power_W = 0.0; /* a budget per step */
    }
    if (kind == VDS_QS_VDS)
        return vds_controller_init(&d->ctl, &spec->model, &d->problem);
    return VDS_OK;
}

/* The central motor of a mechanical driveline against the state's torques, power and speed. */
static vds_status central_motor(const vds_qs_driveline *d, const vds_vehicle *v,
                                const vds_state *st, unsigned *limits)
{
    double T = 0.0, P = 0.0;
    for (size_t i = 0; i < st->n; ++i) {
        T += fabs(st->torque_N_m[i]);
        P += st->power_W[i];
    }
    unsigned f = 0;
    if (T > d->T_sum_max_N_m)
        f |= VDS_LIMIT_TORQUE;
    if (P > d->P_sum_max_W)
        f |= VDS_LIMIT_POWER;
    if (v->omega0_rad_s > d->omega0_max_rad_s)
        f |= VDS_LIMIT_SPEED;
    *limits = f;
    return f ? VDS_MOTOR_LIMITED : VDS_OK;
}

/* The common slip s with sum F_i(s) = F_sum (s >= 0), by safeguarded Newton (roots.h). */
static vds_status common_slip(const vds_vehicle *v, double s_max, double *s_out)
{
    double F_hi = 0.0;
    for (size_t i = 0; i < v->n; ++i)
        F_hi += vds_traction_force(&v->wheel[i].traction, s_max, NULL);
    if (!(F_hi > v->F_sum_N))
        return VDS_IMMOBILIZED;
    if (v->F_sum_N < 0.0)
        return VDS_INFEASIBLE; /* braking: not a driving baseline */
    vds_root r;
    vds_root_set(&r, VDS_ROOT_NEWTON, 0.0, -v->F_sum_N, s_max, F_hi - v->F_sum_N, NULL);
    double s = 0.5 * s_max;
    for (;;) {
        double G = -v->F_sum_N, dG = 0.0;
        for (size_t i = 0; i < v->n; ++i) {
            double dF;
            G += vds_traction_force(&v->wheel[i].traction, s, &dF);
            dG += dF;
        }
        vds_root_take(&r, s, G, dG);
        const vds_root_outcome o = vds_root_test(&r);
        if (o == VDS_ROOT_CAP)
            return VDS_ERR_NO_CONVERGENCE;
        if (o != VDS_ROOT_CONTINUE)
            break;
        s = vds_root_next(&r);
    }
    *s_out = vds_root_x(&r);
    return VDS_OK;
}

/* Equal slip under the budget and the per-wheel motor limits. */
static vds_status equal_slip(const vds_qs_driveline *d, const vds_vehicle *v, double P_budget,
                             vds_state *out, unsigned *limits)
{
    const vds_opt_problem *p = &d->problem;
    double s;
    vds_status st = common_slip(v, p->s_max, &s);
    if (st != VDS_OK)
        return st;
    const double q = 1.0 - s, w0 = v->omega0_rad_s;
    double sum_r = 0.0, sum_inv_r = 0.0, V = 0.0;
    unsigned f = 0;
    for (size_t i = 0; i < v->n; ++i) {
        sum_r += v->wheel[i].r0_m;
        sum_inv_r += 1.0 / v->wheel[i].r0_m;
        if (vds_traction_force(&v->wheel[i].traction, s, NULL) * v->wheel[i].r0_m > p->T_max_N_m[i])
            f |= VDS_LIMIT_TORQUE; /* the force, hence the torque, does not depend on V */
    }
    if (f) {
        *limits = f;
        return VDS_MOTOR_LIMITED;
    }
    switch (d->norm) { /* the speed that uses the budget up */
    case VDS_NORM_RATIO_SUM: V = w0 * q * sum_r / p->ratio_sum; break;
    case VDS_NORM_MEAN_SPEED: V = p->inv_ratio_sum * w0 * q / sum_inv_r; break;
    case VDS_NORM_POWER: V = P_budget * q / v->F_sum_N; break;
    case VDS_NORM_NONE: V = HUGE_VAL; break;
    }
    for (size_t i = 0; i < v->n; ++i) { /* speed-dependent limits cap V */
        const double r = v->wheel[i].r0_m, F = vds_traction_force(&v->wheel[i].traction, s, NULL);
        const double caps[3] = {w0 * r * q / p->u_min[i], p->omega_max_rad_s[i] * r * q,
                                F > 0.0 ? p->P_max_W[i] * q / F : HUGE_VAL};
        for (int k = 0; k < 3; ++k)
            if (caps[k] < V) {
                V = caps[k];
                f = k == 2 ? VDS_LIMIT_POWER : VDS_LIMIT_SPEED;
            }
    }
    double u[VDS_MAX_WHEELS];
    for (size_t i = 0; i < v->n; ++i) {
        u[i] = w0 * v->wheel[i].r0_m * q / V;
        if (!(u[i] <= p->u_max[i] * (1.0 + 1e-12)))
            return VDS_INFEASIBLE; /* the budget needs slower wheels than u_max allows */
    }
    *limits = f;
    if (!(V > 0.0) || !isfinite(V))
        return VDS_INFEASIBLE;
    vds_state_at_speed(v, u, V, out);
    return vds_state_is_finite(out) ? VDS_OK : VDS_ERR_NO_CONVERGENCE;
}

/* The VDS through the controller; a failed step that succeeds without motor limits is
 * motor-limited. */
static vds_status vds_step(vds_qs_driveline *d, const vds_vehicle *v, double P_budget,
                           vds_state *out, unsigned *limits)
{
    vds_controller_input in;
    vds_controller_input_nominal(&d->spec->model, &in);
    for (size_t i = 0; i < v->n; ++i) {
        in.mu_px[i] = v->wheel[i].traction.mu_px;
        in.r0_m[i] = v->wheel[i].r0_m;
        in.k[i] = v->wheel[i].traction.k;
        in.R_z_N[i] = v->wheel[i].traction.R_z_N;
    }
    in.F_sum_N = v->F_sum_N;
    in.omega0_rad_s = v->omega0_rad_s;
    in.power_W = d->norm == VDS_NORM_POWER ? P_budget : 0.0;
    vds_controller_output o;
    const vds_status st = vds_controller_update(&d->ctl, &in, &o);
    if (st == VDS_OK || st == VDS_BUDGET_REACHED) {
        *out = o.state;
        for (size_t i = 0; i < v->n; ++i) {
            if (fabs(out->torque_N_m[i]) >= d->problem.T_max_N_m[i] * (1.0 - 1e-9))
                *limits |= VDS_LIMIT_TORQUE;
            if (out->power_W[i] >= d->problem.P_max_W[i] * (1.0 - 1e-9))
                *limits |= VDS_LIMIT_POWER;
            if (out->omega_rad_s[i] >= d->problem.omega_max_rad_s[i] * (1.0 - 1e-9))
                *limits |= VDS_LIMIT_SPEED;
        }
        return st;
    }
    if (st != VDS_IMMOBILIZED && st != VDS_INFEASIBLE)
        return st;
    vds_opt_problem free = d->problem; /* the same step without motor limits */
    for (size_t i = 0; i < v->n; ++i) {
        free.T_max_N_m[i] = HUGE_VAL;
        free.omega_max_rad_s[i] = HUGE_VAL;
        free.P_max_W[i] = HUGE_VAL;
    }
    if (d->norm == VDS_NORM_POWER)
        free.power_W = P_budget;
    vds_opt_result r;
    if (vds_optimize(v, &free, NULL, &r) == VDS_OK) {
        *limits = VDS_LIMIT_TORQUE | VDS_LIMIT_SPEED | VDS_LIMIT_POWER;
        return VDS_MOTOR_LIMITED;
    }
    return st;
}

vds_status vds_qs_driveline_step(vds_qs_driveline *d, const vds_vehicle *instant,
                                 double power_budget_W, vds_state *out, unsigned *limits)
{
    unsigned f = 0;
    if (!d || !instant || !out || !d->spec)
        return VDS_ERR_INVALID;
    vds_status st = VDS_ERR_INVALID;
    switch (d->kind) {
    case VDS_QS_OPEN:
        st = vds_open_differential(instant, out);
        if (st == VDS_OK)
            st = central_motor(d, instant, out, &f);
        break;
    case VDS_QS_LOCKED: {
        double u[VDS_MAX_WHEELS];
        for (size_t i = 0; i < instant->n; ++i)
            u[i] = instant->u_fd;
        st = vds_evaluate(instant, u, NULL, out);
        if (st == VDS_OK)
            st = central_motor(d, instant, out, &f);
        break;
    }
    case VDS_QS_EQUAL_SLIP:
        if (d->norm == VDS_NORM_POWER && !(power_budget_W > 0.0))
            return VDS_ERR_INVALID;
        st = equal_slip(d, instant, power_budget_W, out, &f);
        break;
    case VDS_QS_VDS:
        if (d->norm == VDS_NORM_POWER && !(power_budget_W > 0.0))
            return VDS_ERR_INVALID;
        st = vds_step(d, instant, power_budget_W, out, &f);
        break;
    }
    if (limits)
        *limits = f;
    return st;
}
