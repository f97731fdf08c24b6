/* The report laid out from the study (report_doc.h). */
#include "report_doc.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli_out.h"
#include "report_figures.h"

const char rep_title[] = "vds report: the paper's study reproduced";

static void cell(rep_table *t, size_t row, size_t col, const char *text)
{
    snprintf(t->cell[row][col], REP_CELL, "%s", text);
}

static rep_table *new_table(rep_doc *d, const char *title, int part, size_t n_cols,
                            const char *const *head)
{
    rep_table *t = &d->tables[d->n_tables++];
    memset(t, 0, sizeof t[0]);
    t->title = title;
    t->part = part;
    t->n_cols = n_cols;
    for (size_t k = 0; k < n_cols; ++k)
        t->head[k] = head[k];
    return t;
}

/* A comparison table: the paper's value, ours, the deviation and the relative deviation. */
static void comparison(rep_doc *d, const vds_study *s, const vds_study_table *st)
{
    static const char *const head[] = {"quantity", "paper", "vds", "deviation", "relative"};
    rep_table *t = new_table(d, st->title, (int)st->part, 5, head);
    for (size_t k = 0; k < st->count && t->n_rows < REP_MAX_ROWS; ++k) {
        const vds_study_row *r = &s->rows[st->first + k];
        const int dec = r->paper->decimals;
        const double dev = r->ours - r->paper->value;
        const size_t j = t->n_rows++;
        cell(t, j, 0, r->paper->quantity);
        cell(t, j, 1, cli_fixed(r->paper->value, dec).s);
        cell(t, j, 2, cli_fixed(r->ours, dec + 2).s);
        cell(t, j, 3, cli_fixed(dev, dec + 2).s);
        if (isfinite(dev) && r->paper->value != 0.0)
            snprintf(t->cell[j][4], REP_CELL, "%s %%",
                     cli_signed(100.0 * dev / fabs(r->paper->value), 2).s);
        else
            cell(t, j, 4, "n/a");
        if (r->note)
            snprintf(t->note[t->n_notes++], REP_TEXT, "%s: %s", r->paper->quantity, r->note);
    }
}

/* Every driveline of the course on the same terrain. */
static void drivelines(rep_doc *d, const vds_study *s)
{
    static const char *const head[] = {"driveline", "eta mean", "eta std", "eta min", "eta max",
                                       "V_x mean [m/s]", "immobilized", "slip loss [W]",
                                       "tractive eff.", "max dF_LR [N]", "alpha_max [deg]"};
    rep_table *t = new_table(d, "All drivelines on the same terrain", 1, 11, head);
    snprintf(t->intro, REP_TEXT, "immobilized: the share of the course where traction cannot carry "
                                 "the resistance; the driveline does not move there.");
    for (int dl = 0; dl < VDS_N_DRIVELINES && t->n_rows < REP_MAX_ROWS; ++dl) {
        const vds_sim_stats *x = &s->course.stats[dl];
        if (x->steps == 0) /* not simulated */
            continue;
        const size_t j = t->n_rows++;
        const double v[] = {x->eta_mean, x->eta_std, x->eta_min, x->eta_max, x->V_mean};
        cell(t, j, 0, vds_driveline_name(dl));
        for (size_t k = 0; k < 5; ++k)
            cell(t, j, 1 + k, cli_fixed(v[k], 4).s);
        if (isfinite(x->immobilized_fraction))
            snprintf(t->cell[j][6], REP_CELL, "%s %%", cli_fixed(100.0 * x->immobilized_fraction, 2).s);
        else
            cell(t, j, 6, "n/a");
        cell(t, j, 7, cli_fixed(x->slip_power_loss_mean_W, 0).s);
        cell(t, j, 8, cli_fixed(x->tractive_efficiency_mean, 4).s);
        cell(t, j, 9, cli_fixed(x->dF_LR_max_all_N, 0).s);
        cell(t, j, 10, cli_fixed(x->alpha_max_deg, 3).s);
    }
}

/* The VDS under each normalization. */
static void normalizations(rep_doc *d, const vds_study *s)
{
    static const char *const head[] = {"normalization", "target", "VDS eta mean",
                                       "VDS V_x mean [m/s]", "gain over open [%]",
                                       "max dF_LR [N]", "alpha_max [deg]"};
    rep_table *t = new_table(d, "The VDS under each normalization", 1, 7, head);
    snprintf(t->intro, REP_TEXT, "eta is unbounded under u -> c u; the paper does not state what "
             "it held fixed (docs/optimizer.md). The last row uses the ratio sum at which the VDS "
             "mean equals the paper's %s.", cli_fixed(vds_paper(VDS_PAPER_T3_ETA_VDS), 4).s);
    for (size_t k = 0; k < s->n_norms && t->n_rows < REP_MAX_ROWS; ++k) {
        const vds_study_norm *n = &s->norms[k];
        const vds_sim_stats *x = &n->result.stats[VDS_DRIVELINE_VDS];
        const size_t j = t->n_rows++;
        cell(t, j, 0, n->name);
        cell(t, j, 1, isfinite(n->target) ? cli_fixed(n->target, 4).s : "open-diff. power");
        cell(t, j, 2, cli_fixed(x->eta_mean, 4).s);
        cell(t, j, 3, cli_fixed(x->V_mean, 4).s);
        cell(t, j, 4, cli_fixed(n->result.gain_percent, 2).s);
        cell(t, j, 5, cli_fixed(x->dF_LR_max_all_N, 0).s);
        cell(t, j, 6, cli_fixed(x->alpha_max_deg, 3).s);
    }
}

static void monte_carlo(rep_doc *d, const vds_study *s)
{
    d->monte_carlo[0] = '\0';
    if (!s->mc_runs)
        return;
    const vds_mc_summary *m = &s->mc;
    const unsigned long seed = s->config.course.seed;
    size_t len = (size_t)snprintf(d->monte_carlo, REP_TEXT,
        " over seeds %lu..%lu (%zu runs): mean gain %s %%, 95 %% interval [%s, %s] %%; mean eta",
        seed, seed + (unsigned long)m->runs - 1, m->runs, cli_signed(m->gain_mean, 3).s,
        cli_signed(m->gain_ci95_lo, 3).s, cli_signed(m->gain_ci95_hi, 3).s);
    int first = 1;
    for (int dl = 0; dl < VDS_N_DRIVELINES && len < REP_TEXT; ++dl)
        if ((s->mc_runs[0].config.drivelines >> dl) & 1u) {
            len += (size_t)snprintf(d->monte_carlo + len, REP_TEXT - len, "%s %s %s",
                                    first ? "" : ",", vds_driveline_name(dl),
                                    cli_fixed(m->eta_mean[dl], 4).s);
            first = 0;
        }
    if (len < REP_TEXT)
        snprintf(d->monte_carlo + len, REP_TEXT - len, ".");
}

void rep_doc_build(rep_doc *d, const vds_study *s, const vds_vehicle_spec *veh,
                   const vds_terrain_spec *ter, size_t stride, int figures_drawn)
{
    memset(d, 0, sizeof d[0]);
    d->vehicle = veh->name;
    d->terrain = ter->name;
    const vds_sim_config *c = &s->course.config;
    snprintf(d->course, REP_TEXT,
             "course %s m in steps of %s m (%zu points), seed %lu, omega_0 = %s rad/s (V_a* = %s "
             "m/s), VDS normalization ratio-sum (sum u_i = %s), no skid. Paper: A Virtual "
             "Driveline Concept to Maximize Mobility Performance of Autonomous Electric Vehicles.",
             cli_general(c->distance_m, 6).s, cli_general(c->dx_m, 6).s, s->course.n_points,
             c->seed, cli_fixed(veh->model.omega0_rad_s, 4).s,
             cli_fixed(s->values.V_a_star_m_s, 4).s,
             cli_general((double)veh->model.n * veh->model.u_fd, 4).s);
    snprintf(d->part_title[0], sizeof d->part_title[0], "Mechanical driveline (Table 1 cases, Table 2)");
    snprintf(d->part_title[1], sizeof d->part_title[1], "The %s m course (Tables 3-4, Eq. 31)",
             cli_general(c->distance_m, 6).s);
    for (size_t k = 0; k < s->n_tables && d->n_tables < REP_MAX_TABLES - 2; ++k)
        comparison(d, s, &s->tables[k]);
    drivelines(d, s);
    normalizations(d, s);
    monte_carlo(d, s);
    d->n_figures = report_figure_count();
    if (d->n_figures > REP_MAX_FIGURES)
        d->n_figures = REP_MAX_FIGURES;
    for (size_t k = 0; k < d->n_figures; ++k)
        report_figure_info(k, d->figure_name[k], sizeof d->figure_name[k], d->figure_title[k],
                           sizeof d->figure_title[k]);
    d->figures_drawn = figures_drawn;
    d->stride = stride;
}
