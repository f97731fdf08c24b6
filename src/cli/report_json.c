/* report.json from the study: the objects of vds sweep --json and vds simulate --json, the fair
 * comparison under every normalization, the explanation of the paper's gain, the summary, the
 * warnings and (for the paper's vehicle) the comparison rows. */
#include <stdlib.h>

#include "cli_common.h"
#include "cli_out.h"
#include "outputs.h"
#include "outputs_drive.h"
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
        cJSON_AddBoolToObject(o, "reproduced", vds_paper_reproduced(r->paper, r->ours));
        cJSON_AddItemToArray(a, o);
    }
    return a;
}

static cJSON *readings_json(const vds_increase_readings *r, double from, double to)
{
    cJSON *o = cJSON_CreateObject();
    cli_json_number(o, "eta_from", from);
    cli_json_number(o, "eta_to", to);
    cli_json_number(o, "relative_to_start_percent", r->relative_to_start);
    cli_json_number(o, "relative_to_base_percent", r->relative_to_base);
    cli_json_number(o, "relative_to_end_percent", r->relative_to_end);
    cli_json_number(o, "percentage_points", r->points);
    return o;
}

static cJSON *split_json(const vds_fair_split *x)
{
    cJSON *o = cJSON_CreateObject();
    cli_json_number(o, "redistribution", x->redistribution);
    cli_json_number(o, "remaining", x->remaining);
    return o;
}

static cJSON *explain_json(const vds_study *s)
{
    const vds_study_explain *e = &s->explain;
    cJSON *o = cJSON_CreateObject();
    cli_json_number(o, "K", e->K);
    cli_json_number(o, "eta_cap_mean", e->eta_cap_mean);
    cli_json_number(o, "eta_open_mean", e->eta_open_mean);
    cli_json_number(o, "cap_gain_over_open_percent", e->cap_gain_over_open_percent);
    if (s->paper) {
        cli_json_number(o, "cap_gain_over_paper_open_percent", e->cap_gain_over_paper_percent);
        cli_json_number(o, "paper_factor", e->paper_factor);
        cJSON_AddItemToObject(o, "split_mean_speed", split_json(&e->mean_speed));
        cJSON_AddItemToObject(o, "split_power", split_json(&e->power));
    }
    cli_json_number(o, "eta_base", e->eta_base);
    cJSON_AddItemToObject(o, "case_I", readings_json(&e->case_I, e->eta_I_from, e->eta_I_to));
    cJSON_AddItemToObject(o, "case_II", readings_json(&e->case_II, e->eta_II_from, e->eta_II_to));
    return o;
}

static cJSON *study_json(const vds_study *s, const rep_doc *d, const vds_vehicle_spec *veh,
                         const vds_terrain_spec *ter)
{
    cJSON *json = out_json_object();
    cJSON_AddStringToObject(json, "title", d->title);
    cJSON_AddBoolToObject(json, "paper_vehicle", s->paper);
    cJSON_AddStringToObject(json, "normalization", vds_normalization_name(s->config.norm));
    cJSON *sum = cJSON_AddArrayToObject(json, "summary");
    for (size_t k = 0; k < d->n_summary; ++k)
        cJSON_AddItemToArray(sum, cJSON_CreateString(d->block[d->summary_first + k].text));
    cJSON *sweeps = cJSON_AddObjectToObject(json, "sweeps");
    for (int k = 0; k < 3; ++k)
        cJSON_AddItemToObject(sweeps, out_case_name(s->sweeps[k].sweep.which),
                              out_sweep_json(veh, &s->sweeps[k]));
    cJSON_AddItemToObject(json, "simulation", out_sim_json(veh, ter, &s->course, NULL, NULL));
    cJSON *norms = cJSON_AddObjectToObject(json, "normalizations");
    for (size_t k = 0; k < s->n_norms; ++k) {
        cJSON *o = out_sim_json(veh, ter, &s->norms[k].result, NULL, NULL);
        cJSON_AddItemToObject(norms, s->norms[k].key, o);
    }
    cJSON_AddItemToObject(json, "explanation", explain_json(s));
    if (s->mc_runs) {
        cJSON *m = out_sim_json(veh, ter, &s->mc_runs[0], &s->mc, NULL);
        cJSON_AddItemToObject(json, "monte_carlo", cJSON_DetachItemFromObject(m, "monte_carlo"));
        cJSON_Delete(m);
    }
    cJSON_AddItemToObject(json, "time_domain", out_study_drive_json(&s->drive));
    if (s->paper)
        cJSON_AddItemToObject(json, "paper_comparison", comparison_json(s));
    out_warnings_json(json, &s->warnings);
    return json;
}

int report_write_json(const char *cmd, const char *path, const vds_study *s, const rep_doc *d,
                      const vds_vehicle_spec *veh, const vds_terrain_spec *ter)
{
    cJSON *json = study_json(s, d, veh, ter);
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
