#include "vds/controller.h"

#include <math.h>
#include <string.h>

#include "vds/driveline.h"

#define CONTROLLER_MAGIC 0x56445343u /* "VDSC" */

void vds_controller_input_nominal(const vds_vehicle *nominal, vds_controller_input *in)
{
    if (!nominal || !in)
        return;
    memset(in, 0, sizeof *in);
    for (size_t i = 0; i < nominal->n && i < VDS_MAX_WHEELS; ++i) {
        in->mu_px[i] = nominal->wheel[i].traction.mu_px;
        in->r0_m[i] = nominal->wheel[i].r0_m;
    }
    in->F_sum_N = nominal->F_sum_N;
    in->omega0_rad_s = nominal->omega0_rad_s;
}

vds_status vds_controller_init(vds_controller *c, const vds_vehicle *nominal,
                               const vds_opt_problem *problem)
{
    if (!c)
        return VDS_ERR_INVALID;
    memset(c, 0, sizeof *c);
    if (!nominal || !problem || vds_vehicle_check(nominal) != VDS_OK)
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
    c->magic = CONTROLLER_MAGIC;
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

/* The step's vehicle from the nominal one and the inputs; 0 if an input is outside the model's
 * domain (vds_vehicle_check) or a sentinel is not 0. */
static int instant_vehicle(const vds_controller *c, const vds_controller_input *in,
                           vds_vehicle *v)
{
    *v = c->nominal;
    for (size_t i = 0; i < v->n; ++i) {
        vds_wheel *w = &v->wheel[i];
        if (in->R_z_N[i] < 0.0 || in->k[i] < 0.0 || isnan(in->R_z_N[i]) || isnan(in->k[i]))
            return 0;
        w->traction.mu_px = in->mu_px[i];
        w->r0_m = in->r0_m[i];
        if (in->R_z_N[i] != 0.0)
            w->traction.R_z_N = in->R_z_N[i];
        if (in->k[i] != 0.0)
            w->traction.k = in->k[i];
    }
    v->F_sum_N = in->F_sum_N;
    v->omega0_rad_s = in->omega0_rad_s;
    return vds_vehicle_check(v) == VDS_OK;
}

vds_status vds_controller_power_reference(const vds_vehicle *v, double *P_W)
{
    if (!v || !P_W)
        return VDS_ERR_INVALID;
    vds_state ref;
    if (vds_open_differential(v, &ref) != VDS_OK) {
        double u[VDS_MAX_WHEELS];
        for (size_t i = 0; i < v->n; ++i)
            u[i] = v->u_fd;
        const vds_status st = vds_evaluate(v, u, NULL, &ref);
        if (st != VDS_OK)
            return st;
    }
    *P_W = 0.0;
    for (size_t i = 0; i < v->n; ++i)
        *P_W += ref.power_W[i];
    return *P_W > 0.0 && isfinite(*P_W) ? VDS_OK : VDS_INFEASIBLE;
}

vds_status vds_controller_update(vds_controller *c, const vds_controller_input *in,
                                 vds_controller_output *out)
{
    if (!c || !out)
        return VDS_ERR_INVALID;
    if (c->magic != CONTROLLER_MAGIC || c->nominal.n < 2 || c->nominal.n > VDS_MAX_WHEELS) {
        memset(out, 0, sizeof *out);
        return out->status = VDS_ERR_INVALID; /* not initialized: nothing valid to hold */
    }
    vds_vehicle v;
    if (!in || !instant_vehicle(c, in, &v))
        return reject(c, VDS_ERR_INVALID, out);
    vds_opt_problem p = c->problem;
    if (!(in->power_W == 0.0 || (in->power_W > 0.0 && in->power_W <= VDS_CTL_POWER_MAX_W)))
        return reject(c, VDS_ERR_INVALID, out);
    if (c->power_from_open) {
        const vds_status st = in->power_W > 0.0 ? VDS_OK : vds_controller_power_reference(&v, &p.power_W);
        if (st != VDS_OK)
            return reject(c, st, out);
        if (in->power_W > 0.0)
            p.power_W = in->power_W;
    }
    vds_opt_result r;
    const vds_status st = vds_optimize(&v, &p, &c->warm, &r);
    if (st != VDS_OK)
        return reject(c, st, out);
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
    o->power_ref_W = p.norm == VDS_NORM_POWER ? p.power_W : 0.0;
    o->state = r.state;
    *out = *o;
    return VDS_OK;
}
