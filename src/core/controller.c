#include "vds/controller.h"

#include <math.h>
#include <string.h>

#include "vds/driveline.h"

static int positive_finite(double v) { return isfinite(v) && v > 0.0; }

vds_status vds_controller_init(vds_controller *c, const vds_vehicle *nominal,
                               const vds_opt_problem *problem)
{
    memset(c, 0, sizeof *c);
    if (vds_vehicle_check(nominal) != VDS_OK || !problem)
        return VDS_ERR_INVALID;
    c->nominal = *nominal;
    c->problem = *problem;
    c->power_from_open = problem->norm == VDS_NORM_POWER && !(problem->power_W > 0.0);
    vds_controller_output *o = &c->last;
    o->status = VDS_OK;
    o->held = 1;
    for (size_t i = 0; i < nominal->n; ++i) {
        o->u[i] = nominal->u_fd;
        o->omega_rad_s[i] = nominal->omega0_rad_s / nominal->u_fd;
    }
    return VDS_OK;
}

static vds_status reject(vds_controller *c, vds_status why, vds_controller_output *out)
{
    ++c->last.rejected;
    *out = c->last;
    out->status = why;
    out->held = 1;
    return why;
}

vds_status vds_controller_update(vds_controller *c, const vds_controller_input *in,
                                 vds_controller_output *out)
{
    vds_vehicle v = c->nominal;
    if (!in || !isfinite(in->F_sum_N) || !positive_finite(in->omega0_rad_s))
        return reject(c, VDS_ERR_INVALID, out);
    for (size_t i = 0; i < v.n; ++i) {
        if (!positive_finite(in->mu_px[i]) || !positive_finite(in->r0_m[i]))
            return reject(c, VDS_ERR_INVALID, out);
        v.wheel[i].traction.mu_px = in->mu_px[i];
        v.wheel[i].r0_m = in->r0_m[i];
    }
    v.F_sum_N = in->F_sum_N;
    v.omega0_rad_s = in->omega0_rad_s;
    if (vds_vehicle_check(&v) != VDS_OK)
        return reject(c, VDS_ERR_INVALID, out);
    vds_opt_problem p = c->problem;
    if (c->power_from_open) {
        vds_state open;
        if (vds_open_differential(&v, &open) != VDS_OK)
            return reject(c, VDS_IMMOBILIZED, out);
        p.power_W = 0.0;
        for (size_t i = 0; i < v.n; ++i)
            p.power_W += open.power_W[i];
        if (!(p.power_W > 0.0))
            return reject(c, VDS_INFEASIBLE, out);
    }
    vds_opt_result r;
    const vds_status st = vds_optimize(&v, &p, &c->warm, &r);
    if (st != VDS_OK)
        return reject(c, st, out);
    int finite = isfinite(r.state.eta_vmp) && isfinite(r.state.V_x_m_s);
    for (size_t i = 0; i < v.n; ++i)
        finite &= isfinite(r.state.u[i]) && isfinite(r.state.omega_rad_s[i]) &&
                  isfinite(r.state.torque_N_m[i]);
    if (!finite) /* cannot happen for valid inputs; the boundary still holds */
        return reject(c, VDS_ERR_NO_CONVERGENCE, out);
    vds_controller_output *o = &c->last;
    o->status = VDS_OK;
    o->held = 0;
    for (size_t i = 0; i < v.n; ++i) {
        o->u[i] = r.state.u[i];
        o->omega_rad_s[i] = r.state.omega_rad_s[i];
        o->torque_N_m[i] = r.state.torque_N_m[i];
    }
    o->eta_vmp = r.state.eta_vmp;
    o->V_x_m_s = r.state.V_x_m_s;
    *out = *o;
    return VDS_OK;
}
