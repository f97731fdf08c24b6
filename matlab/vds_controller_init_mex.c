/*
 * state = vds_controller_init_mex(vehicle)
 * state = vds_controller_init_mex(vehicle, options)
 *
 * Sets the VDS controller up (controller.h) for a vehicle (a preset name or a vehicle struct)
 * with the options of vds_optimize_mex (norm, target, u_min, u_max, no_skid); the default norm
 * is 'power' with a budget per step (the step's power_W, else the open differentials' power in
 * that step's conditions). Returns the controller's state as a uint8 column: pass it to
 * vds_controller_step_mex and keep the state it returns. MEX functions keep nothing between
 * calls; the state is a value (it can be copied, saved with save/load, and used in parfor).
 */
#include <string.h>

#include "vds_mex.h"

static const char fn[] = "vds_controller_init_mex";
static const char usage[] = "state = vds_controller_init_mex(vehicle, options)";

void mexFunction(int nlhs, mxArray *plhs[], int nrhs, const mxArray *prhs[])
{
    vds_mex_nargs(fn, usage, nrhs, 1, 2, nlhs, 1);
    vds_vehicle_spec spec;
    vds_mex_vehicle_arg(fn, prhs[0], &spec);
    vds_opt_problem p;
    vds_mex_problem(fn, &spec, nrhs > 1 ? prhs[1] : NULL, "power", 1, &p);
    vds_controller c;
    memset(&c, 0, sizeof c);  /* padding too: the checksum covers every byte */
    const vds_status st = vds_controller_init(&c, &spec.model, &p);
    if (st != VDS_OK)
        vds_mex_fail(st, fn, "%s", vds_status_message(st));
    plhs[0] = vds_mex_controller_pack(&c);
}
