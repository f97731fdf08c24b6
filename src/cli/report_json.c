/* report.json from the study: the objects of vds sweep --json and vds simulate --json, the
 * normalizations and the comparison rows. */
#include <stdlib.h>

#include "cli_common.h"
#include "cli_out.h"
#include "outputs.h"
#include "report_writers.h"

static cJSON *comparison_json(const vds_study *s)
{
    cJSON *a = cJSON_CreateArray();
    for (size_t k = 0; k < s->n_rows; ++k) {
        const vds_study_row *r = &s->rows[k];
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "quantity", r->paper->quantity);
        cli_json_number(o, "paper", r->paper->value);
        cli_json_number(o, "vds", r->ours);
        cli_json_number(o, "deviation", r->ours - r->paper->value);
        cJSON_AddItemToArray(a, o);
    }
    return a;
}

static cJSON *study_json(const vds_study *s, const vds_vehicle_spec *veh,
                         const vds_terrain_spec *ter)
{
    cJSON *json = cJSON_CreateObject();
    cJSON *sweeps = cJSON_AddObjectToObject(json, "sweeps");
    for (int k = 0; k < 3; ++k)
        cJSON_AddItemToObject(sweeps, out_case_name(s->sweeps[k].sweep.which),
                              out_sweep_json(veh, &s->sweeps[k]));
    cJSON_AddItemToObject(json, "simulation", out_sim_json(veh, ter, &s->course, NULL));
    cJSON *norms = cJSON_AddObjectToObject(json, "normalizations");
    for (size_t k = 0; k < s->n_norms; ++k) {
        cJSON *o = out_sim_json(veh, ter, &s->norms[k].result, NULL);
        cli_json_number(o, "normalization_target", s->norms[k].target);
        cJSON_AddItemToObject(norms, s->norms[k].key, o);
    }
    if (s->mc_runs) {
        cJSON *m = out_sim_json(veh, ter, &s->mc_runs[0], &s->mc);
        cJSON_AddItemToObject(json, "monte_carlo", cJSON_DetachItemFromObject(m, "monte_carlo"));
        cJSON_Delete(m);
    }
    cJSON_AddItemToObject(json, "paper_comparison", comparison_json(s));
    return json;
}

int report_write_json(const char *cmd, const char *path, const vds_study *s,
                      const vds_vehicle_spec *veh, const vds_terrain_spec *ter)
{
    cJSON *json = study_json(s, veh, ter);
    char *text = json ? cJSON_Print(json) : NULL;
    cJSON_Delete(json);
    if (!text) {
        fprintf(stderr, "vds %s: %s: out of memory while writing JSON\n", cmd, path);
        return VDS_EXIT_IO;
    }
    cli_out o;
    if (cli_out_open(&o, cmd, path) != 0) {
        free(text);
        return VDS_EXIT_IO;
    }
    cli_out_puts(&o, text);
    cli_out_putc(&o, '\n');
    free(text);
    return cli_out_close(&o);
}
