/*
 * result = vds_optimize_mex(vehicle)
 * result = vds_optimize_mex(vehicle, options)
 * [result, status] = vds_optimize_mex(...)
 *
 * Optimal virtual gear ratios (`vds optimize`): the maximum of eta_vmp for the vehicle's
 * conditions. vehicle: a preset name or a vehicle struct. options (a struct, each field
 * optional): norm ('power' (default, as the vds program), 'ratio-sum', 'mean-speed', 'none'), target (U, K or P [W];
 * default n u_fd, n / u_fd, the open differentials' power), u_min, u_max (a scalar or one per
 * wheel; default 0.1 u_fd and 2 u_fd), no_skid (default true). The vehicle's motor limits apply.
 * result: vds_evaluate_mex's fields at the optimum plus norm, target, no_skid, speed_bounded,
 * budget_used, work and active (a cell row: the active constraints of each wheel).
 * A physical outcome (vds:immobilized, vds:infeasible, vds:budget_reached) fails unless the
 * status is asked for; then result holds what is defined (the point found for budget_reached).
 */
#include <math.h>

#include "vds_mex.h"
#include "vds/driveline.h"

static const char fn[] = "vds_optimize_mex";
static const char usage[] = "[result, status] = vds_optimize_mex(vehicle, options)";

static double target_of(const vds_opt_problem *p)
{
    switch (p->norm) {
    case VDS_NORM_RATIO_SUM: return p->ratio_sum;
    case VDS_NORM_MEAN_SPEED: return p->inv_ratio_sum;
    case VDS_NORM_POWER: return p->power_W;
    case VDS_NORM_NONE: break;
    }
    return NAN;
}

static mxArray *active_cells(const vds_opt_result *r)
{
    const size_t n = r->state.n;
    mxArray *c = mxCreateCellMatrix(1, (mwSize)n);
    for (size_t i = 0; i < n; ++i) {
        int count = 0;
        for (unsigned bit = 1; bit <= VDS_ACTIVE_P_MAX; bit <<= 1)
            count += (r->active[i] & bit) != 0;
        mxArray *names = mxCreateCellMatrix(1, (mwSize)count);
        int k = 0;
        for (unsigned bit = 1; bit <= VDS_ACTIVE_P_MAX; bit <<= 1)
            if (r->active[i] & bit)
                mxSetCell(names, (mwIndex)k++, mxCreateString(vds_active_name(bit)));
        mxSetCell(c, (mwIndex)i, names);
    }
    return c;
}

static mxArray *result_struct(const vds_opt_problem *p, const vds_opt_result *r)
{
    mxArray *s = vds_mex_state_struct(&r->state, 1);
    static const char *const extra[] = {"norm", "target", "no_skid", "speed_bounded",
                                        "budget_used", "work", "active"};
    for (int k = 0; k < 7; ++k)
        mxAddField(s, extra[k]);
    const double t = target_of(p);
    mxSetField(s, 0, "norm", mxCreateString(vds_normalization_name(p->norm)));
    mxSetField(s, 0, "target", isnan(t) ? mxCreateDoubleMatrix(0, 0, mxREAL) : mxCreateDoubleScalar(t));
    mxSetField(s, 0, "no_skid", mxCreateLogicalScalar(p->no_skid != 0));
    mxSetField(s, 0, "speed_bounded", mxCreateLogicalScalar(r->speed_bounded != 0));
    mxSetField(s, 0, "budget_used", p->norm == VDS_NORM_NONE ? mxCreateDoubleMatrix(0, 0, mxREAL)
                                                             : mxCreateDoubleScalar(r->budget_used));
    mxSetField(s, 0, "work", mxCreateDoubleScalar((double)r->iterations));
    mxSetField(s, 0, "active", active_cells(r));
    return s;
}

void mexFunction(int nlhs, mxArray *plhs[], int nrhs, const mxArray *prhs[])
{
    vds_mex_nargs(fn, usage, nrhs, 1, 2, nlhs, 2);
    vds_vehicle_spec spec;
    vds_mex_vehicle_arg(fn, prhs[0], &spec);
    vds_opt_problem p;
    vds_mex_problem(fn, &spec, nrhs > 1 ? prhs[1] : NULL, "power", 0, &p);
    if (p.norm == VDS_NORM_POWER && !(p.power_W > 0.0)) {
        /* 0 W: either no load (a budget) or open differentials that cannot move (none) */
        vds_state open;
        const vds_status so = vds_open_differential(&spec.model, &open);
        if (so != VDS_OK && nlhs < 2)
            vds_mex_fail(so, fn, "the power normalization's default budget is the open "
                         "differentials' wheel power, and they are %s here; give options.target",
                         vds_status_word(so));
        if (so != VDS_OK) { /* the status asked for: the open differentials' state, as the CLI */
            plhs[0] = mxCreateStructMatrix(1, 1, 0, NULL);
            mxAddField(plhs[0], "status");
            mxSetField(plhs[0], 0, "status", mxCreateString(vds_status_word(so)));
            plhs[1] = mxCreateString(vds_status_word(so));
            return;
        }
    }
    vds_opt_result res;
    const vds_status st = vds_optimize(&spec.model, &p, NULL, &res);
    if (st < 0 || (st > 0 && nlhs < 2))
        vds_mex_fail(st, fn, "%s", vds_status_message(st));
    if (st == VDS_OK || st == VDS_BUDGET_REACHED) {
        plhs[0] = result_struct(&p, &res);
    } else {
        plhs[0] = mxCreateStructMatrix(1, 1, 0, NULL);
        mxAddField(plhs[0], "status");
        mxSetField(plhs[0], 0, "status", mxCreateString(vds_status_word(st)));
    }
    if (nlhs > 1)
        plhs[1] = mxCreateString(vds_status_word(st));
}
