/*
 * result = vds_evaluate_mex(vehicle, ratios)
 * [result, status] = vds_evaluate_mex(vehicle, ratios)
 *
 * One set of virtual gear ratios through the model of Eqs. (3)-(30) (`vds eval`). vehicle: a
 * preset name or a vehicle struct (vds_vehicle_mex); ratios: one u_i per driven wheel, each in
 * [1e-6, 1e6] u_fd. result: status, r_a0_m, r_a0_star_m, V_a_m_s, V_a_star_m_s, s_da,
 * V_x_m_s, eta_vmp, eta_vmp_eq30, s_dv, residual_N and the per-wheel rows u, m_H, s, F_x_N,
 * torque_N_m, omega_rad_s, V_t_m_s, power_W.
 * When the vehicle cannot move (immobilized, no equilibrium) the call fails with the error
 * vds:immobilized / vds:no_equilibrium, unless the status is asked for: then result holds the
 * kinematic part only (no s_da, V_x_m_s, eta_vmp, s, F_x_N, ...) and status says why.
 */
#include "vds_mex.h"

static const char fn[] = "vds_evaluate_mex";
static const char usage[] = "[result, status] = vds_evaluate_mex(vehicle, ratios)";

void mexFunction(int nlhs, mxArray *plhs[], int nrhs, const mxArray *prhs[])
{
    vds_mex_nargs(fn, usage, nrhs, 2, 2, nlhs, 2);
    vds_vehicle_spec spec;
    vds_mex_vehicle_arg(fn, prhs[0], &spec);
    const vds_vehicle *m = &spec.model;
    double u[VDS_MAX_WHEELS];
    vds_mex_vector(fn, "ratios", prhs[1], m->n, 0, u);
    for (size_t i = 0; i < m->n; ++i)
        if (!(u[i] >= VDS_U_REL_MIN * m->u_fd && u[i] <= VDS_U_REL_MAX * m->u_fd))
            vds_mex_fail(VDS_ERR_INVALID, fn, "ratios(%zu): value %.10g is out of range; allowed: "
                         "%.10g <= value <= %.10g (1e-6 to 1e6 u_fd)", i + 1, u[i],
                         VDS_U_REL_MIN * m->u_fd, VDS_U_REL_MAX * m->u_fd);
    vds_state st;
    const vds_status status = vds_evaluate(m, u, NULL, &st);
    if (status < 0 || (status > 0 && nlhs < 2))
        vds_mex_fail(status, fn, "%s", vds_status_message(status));
    plhs[0] = vds_mex_state_struct(&st, status == VDS_OK);
    if (nlhs > 1)
        plhs[1] = mxCreateString(vds_status_word(status));
}
