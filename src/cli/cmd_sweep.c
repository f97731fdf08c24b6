/* vds sweep: the paper's Table 1 cases, the data of Figs. 2-6 and the Table 2 row. */
#include <gsl/gsl_errno.h>
#include <stdio.h>
#include <string.h>

#include "cli_common.h"
#include "commands.h"
#include "outputs.h"
#include "vds/sweep.h"

static const char *const sweep_help =
    "usage: vds sweep [--vehicle FILE | --preset NAME] --case I|II|III [--points N]\n"
    "                 [--csv FILE] [--json]\n"
    "\n"
    "Sweeps the ratios of the first two axles as in the paper's Table 1:\n"
    "  I    u1 from 0.1 u_fd to 2 u_fd, u2 = u_fd\n"
    "  II   u1 = u_fd, u2 from 0.1 u_fd to 2 u_fd\n"
    "  III  u1 from 0.1 u_fd to 2 u_fd, u2 = 2.1 u_fd - u1\n"
    "Writes the data of Figs. 2-6 (m_H, s, F per axle, eta_vmp, s_dv against the swept\n"
    "ratio) and prints the maximum of eta_vmp along the sweep (Table 2 for Case III;\n"
    "Brent's method, not read off the grid) and the ratios where an axle's force is\n"
    "zero (Brent's root finder).\n"
    "\n"
    "  --vehicle FILE   vehicle description (JSON, docs/vehicle-file.md)\n"
    "  --preset NAME    built-in vehicle; default paper-4x4\n"
    "  --case C         I, II or III (required)\n"
    "  --points N       grid points, 3 to 1000000; default 381 (step 0.005 u_fd)\n"
    "  --csv FILE       write the sweep data as CSV\n"
    "  --json           print one JSON object (docs/json-output.md)\n"
    "  --help           this text\n"
    "\n"
    "Exit codes: 0 ok, 1 usage, 2 invalid input, 3 immobilized everywhere, 4 I/O.\n";

int cmd_sweep(int argc, char **argv)
{
    cli_args a;
    cli_vehicle_opt vo = {NULL, NULL};
    const char *csv = NULL, *case_text = NULL;
    long points = 381;
    int json = 0, r;
    cli_args_init(&a, "sweep", argc, argv);
    while ((r = cli_next(&a)) > 0) {
        const int v = cli_common_option(&a, &vo, sweep_help);
        if (v < 0)
            return VDS_EXIT_USAGE;
        if (v == 2)
            return VDS_EXIT_OK;
        if (v > 0)
            continue;
        const char *val;
        if (cli_is(&a, "--case")) {
            if (!(case_text = cli_value(&a)))
                return VDS_EXIT_USAGE;
        } else if (cli_is(&a, "--points")) {
            if (!(val = cli_value(&a)) || !cli_parse_int("sweep", "--points", val, 3, 1000000, &points))
                return VDS_EXIT_USAGE;
        } else if (cli_is(&a, "--csv")) {
            if (!(csv = cli_value(&a)))
                return VDS_EXIT_USAGE;
        } else if (cli_is(&a, "--json")) {
            if (!cli_no_value(&a))
                return VDS_EXIT_USAGE;
            json = 1;
        } else {
            return cli_unknown(&a);
        }
    }
    if (r < 0)
        return VDS_EXIT_USAGE;
    vds_sweep_case which;
    if (!case_text) {
        fprintf(stderr, "vds sweep: option --case is required; allowed: I, II, III\n");
        return VDS_EXIT_USAGE;
    } else if (strcmp(case_text, "I") == 0 || strcmp(case_text, "1") == 0) {
        which = VDS_CASE_I;
    } else if (strcmp(case_text, "II") == 0 || strcmp(case_text, "2") == 0) {
        which = VDS_CASE_II;
    } else if (strcmp(case_text, "III") == 0 || strcmp(case_text, "3") == 0) {
        which = VDS_CASE_III;
    } else {
        fprintf(stderr, "vds sweep: option --case: value '%s' is not allowed; allowed: I, II, III\n",
                case_text);
        return VDS_EXIT_USAGE;
    }
    vds_vehicle_spec spec;
    int code = cli_load_vehicle("sweep", &vo, &spec);
    if (code != VDS_EXIT_OK)
        return code;
    if (vds_sweep_check_axles(&spec) != 0) {
        fprintf(stderr, "vds sweep: the vehicle needs wheels on axles 1 and 2 (field wheels[].axle)\n");
        return VDS_EXIT_INPUT;
    }
    gsl_set_error_handler_off();
    const vds_sweep sw = vds_sweep_paper(&spec, which);
    const int np = (int)points;
    if (csv && (code = out_sweep_csv(csv, &spec, &sw, np)) != VDS_EXIT_OK)
        return code;
    const double tol = 1e-10;
    const vds_sweep_optimum opt = vds_sweep_maximize(&spec, &sw, np, tol);
    vds_zero_force zf[64];
    const int nz = vds_sweep_zero_forces(&spec, &sw, np, tol, zf, 64);

    if (json) {
        cJSON *o = out_sweep_json(&spec, &sw, np, &opt, zf, nz);
        if (csv)
            cJSON_AddStringToObject(o, "csv", csv);
        code = cli_print_json(o);
    } else {
        printf("Case %s on vehicle %s: %s from %.4f to %.4f, %d points%s\n", out_case_name(which),
               spec.name, which == VDS_CASE_II ? "u2" : "u1", sw.p_min, sw.p_max, np,
               which == VDS_CASE_III ? " (u1 + u2 = 2.1 u_fd)" : "");
        if (opt.status == VDS_OK) {
            printf("maximum of eta_vmp%s:\n", opt.at_bound ? " (at an end of the range)" : "");
            printf("  eta_vmp %.6f  s_dv %.6f  u1 %.6f  u2 %.6f  s1 %.6f  s2 %.6f\n", opt.eta_vmp,
                   opt.s_dv, opt.u1, opt.u2, opt.s1, opt.s2);
        } else {
            printf("no mobile point on the sweep: %s\n", vds_status_message(opt.status));
        }
        printf("zero circumferential force:%s\n", nz ? "" : " none in the range");
        for (int i = 0; i < nz; ++i)
            printf("  axle %d at %s = %.6f (u1 %.6f, u2 %.6f)\n", zf[i].axle,
                   which == VDS_CASE_II ? "u2" : "u1", zf[i].p, zf[i].u1, zf[i].u2);
        if (csv)
            printf("data written to %s\n", csv);
    }
    if (code != VDS_EXIT_OK)
        return code;
    return opt.status == VDS_OK ? VDS_EXIT_OK : cli_exit_for_status(opt.status);
}
