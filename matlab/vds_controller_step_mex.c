/*
 * [out, state] = vds_controller_step_mex(state, input)
 *
 * One control step of the VDS controller (controller.h). state: from vds_controller_init_mex
 * or the previous step. input (a struct, every field optional; absent = the nominal vehicle's
 * value): mu_px, r0_m, R_z_N (0 = nominal), k (0 = nominal) (one per wheel), F_sum_N [N],
 * omega0_rad_s [rad/s], power_W [W] (the step's budget; 0 = the open differentials').
 * The controller checks every input: one out of range (NaN included) or a step that cannot be
 * solved holds the last valid commands and says so in out (status, message, held, rejected);
 * that is not an error. out: status, message, held, rejected, u, omega_rad_s, torque_N_m
 * (rows), eta_vmp, V_x_m_s, power_ref_W, state (the model at the commands, as
 * vds_evaluate_mex; [] before the first valid step). Errors (vds:invalid): a state this
 * function did not return, an input that is not a number or has the wrong length.
 */
#include <stdio.h>
#include <string.h>

#include "vds_mex.h"

static const char fn[] = "vds_controller_step_mex";
static const char usage[] = "[out, state] = vds_controller_step_mex(state, input)";

static const char *const input_fields[] = {"mu_px", "r0_m", "R_z_N", "k", "F_sum_N",
                                           "omega0_rad_s", "power_W", NULL};

/* A field's values, any number (the controller checks them), or the nominal ones. */
static void input_values(const mxArray *in, const char *name, size_t n, double *out)
{
    const mxArray *f = in ? mxGetField(in, 0, name) : NULL;
    if (!f)
        return;
    char what[48];
    snprintf(what, sizeof what, "input.%s", name);
    if (n == 0)
        *out = vds_mex_scalar(fn, what, f);
    else
        vds_mex_vector(fn, what, f, n, 0, out);
}

static mxArray *output_struct(const vds_controller_output *o, size_t n)
{
    static const char *const names[] = {"status", "message", "held", "rejected", "u",
                                        "omega_rad_s", "torque_N_m", "eta_vmp", "V_x_m_s",
                                        "power_ref_W", "state"};
    mxArray *s = mxCreateStructMatrix(1, 1, 0, NULL);
    for (int k = 0; k < 11; ++k)
        mxAddField(s, names[k]);
    mxSetField(s, 0, "status", mxCreateString(vds_status_word(o->status)));
    mxSetField(s, 0, "message", mxCreateString(vds_status_message(o->status)));
    mxSetField(s, 0, "held", mxCreateLogicalScalar(o->held != 0));
    mxSetField(s, 0, "rejected", mxCreateDoubleScalar((double)o->rejected));
    mxSetField(s, 0, "u", vds_mex_row(o->u, n));
    mxSetField(s, 0, "omega_rad_s", vds_mex_row(o->omega_rad_s, n));
    mxSetField(s, 0, "torque_N_m", vds_mex_row(o->torque_N_m, n));
    mxSetField(s, 0, "eta_vmp", mxCreateDoubleScalar(o->eta_vmp));
    mxSetField(s, 0, "V_x_m_s", mxCreateDoubleScalar(o->V_x_m_s));
    mxSetField(s, 0, "power_ref_W", mxCreateDoubleScalar(o->power_ref_W));
    mxSetField(s, 0, "state", o->state.n ? vds_mex_state_struct(&o->state, 1)
                                         : mxCreateDoubleMatrix(0, 0, mxREAL));
    return s;
}

void mexFunction(int nlhs, mxArray *plhs[], int nrhs, const mxArray *prhs[])
{
    vds_mex_nargs(fn, usage, nrhs, 1, 2, nlhs, 2);
    vds_controller c;
    vds_mex_controller_unpack(fn, prhs[0], &c);
    const mxArray *in = nrhs > 1 && !mxIsEmpty(prhs[1]) ? prhs[1] : NULL;
    if (in && (!mxIsStruct(in) || mxGetNumberOfElements(in) != 1))
        vds_mex_fail(VDS_ERR_INVALID, fn, "input must be a 1x1 struct with the fields mu_px, "
                     "r0_m, R_z_N, k, F_sum_N, omega0_rad_s, power_W");
    if (in)
        vds_mex_known_fields(fn, "input", in, input_fields);
    const size_t n = c.nominal.n;
    vds_controller_input x;
    vds_controller_input_nominal(&c.nominal, &x);
    input_values(in, "mu_px", n, x.mu_px);
    input_values(in, "r0_m", n, x.r0_m);
    input_values(in, "R_z_N", n, x.R_z_N);
    input_values(in, "k", n, x.k);
    input_values(in, "F_sum_N", 0, &x.F_sum_N);
    input_values(in, "omega0_rad_s", 0, &x.omega0_rad_s);
    input_values(in, "power_W", 0, &x.power_W);
    vds_controller_output out;
    vds_controller_update(&c, &x, &out);
    plhs[0] = output_struct(&out, n);
    if (nlhs > 1)
        plhs[1] = vds_mex_controller_pack(&c);
}
