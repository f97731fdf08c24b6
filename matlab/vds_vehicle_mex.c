/*
 * vehicle = vds_vehicle_mex(name)          a built-in vehicle ("paper-4x4", "paper-4x4-ev")
 * vehicle = vds_vehicle_mex('file', path)  a vehicle file (JSON, docs/vehicle-file.md)
 *
 * The struct holds the model's view of the vehicle (docs/octave.md): change its fields and
 * pass it to vds_evaluate_mex, vds_optimize_mex or vds_controller_init_mex, which check it as
 * the library's reader checks a file.
 */
#include "vds_mex.h"
#include <string.h>

#include "vds/vehicle_file.h"

static const char fn[] = "vds_vehicle_mex";
static const char usage[] = "vehicle = vds_vehicle_mex(preset_name) or vds_vehicle_mex('file', path)";

void mexFunction(int nlhs, mxArray *plhs[], int nrhs, const mxArray *prhs[])
{
    vds_mex_nargs(fn, usage, nrhs, 1, 2, nlhs, 1);
    vds_vehicle_spec spec;
    if (nrhs == 1) {
        vds_mex_vehicle_arg(fn, prhs[0], &spec);
    } else {
        const char *kind = vds_mex_string(fn, "the first argument", prhs[0]);
        if (strcmp(kind, "file") != 0)
            vds_mex_fail(VDS_ERR_INVALID, fn, "the first of two arguments must be 'file'; usage: %s",
                         usage);
        const char *path = vds_mex_string(fn, "path", prhs[1]);
        char err[VDS_ERRMSG_LEN] = "";
        const vds_status st = vds_vehicle_read_file(path, &spec, err);
        if (st != VDS_OK)
            vds_mex_fail(st, fn, "%s", err[0] ? err : vds_status_message(st));
    }
    plhs[0] = vds_mex_vehicle_struct(&spec);
}
