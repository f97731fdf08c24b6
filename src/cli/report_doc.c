/* The report laid out from the study (report_doc.h): the order of its parts and its tables. */
#include "report_doc.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "cli_out.h"
#include "outputs.h"
#include "report_figures.h"
#include "vds/fair.h"

void rep_add(rep_doc *d, rep_kind kind, const char *fmt, ...)
{
    if (d->n_blocks >= REP_MAX_BLOCKS)
        return;
    rep_block *b = &d->block[d->n_blocks++];
    b->kind = kind;
    b->index = 0;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(b->text, sizeof b->text, fmt, ap);
    va_end(ap);
}

rep_table *rep_new_table(rep_doc *d, const char *title, size_t n_cols, const char *const *head)
{
    static rep_table spare; /* written when the document is full; never shown */
    if (d->n_tables >= REP_MAX_TABLES || d->n_blocks >= REP_MAX_BLOCKS)
        return memset(&spare, 0, sizeof spare);
    rep_table *t = &d->tables[d->n_tables];
    memset(t, 0, sizeof t[0]);
    snprintf(t->title, sizeof t->title, "%s", title);
    t->n_cols = n_cols < REP_MAX_COLS ? n_cols : REP_MAX_COLS;
    for (size_t k = 0; k < t->n_cols; ++k)
        snprintf(t->head[k], REP_CELL, "%s", head[k]);
    rep_block *b = &d->block[d->n_blocks++];
    b->kind = REP_TABLE;
    b->index = d->n_tables++;
    b->text[0] = '\0';
    return t;
}

void rep_cell(rep_table *t, size_t row, size_t col, const char *fmt, ...)
{
    if (row >= REP_MAX_ROWS || col >= REP_MAX_COLS)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(t->cell[row][col], REP_CELL, fmt, ap);
    va_end(ap);
}

/* ---- the fair comparison ----------------------------------------------------------------------- */

static const char *budget_word(const vds_study_norm *n, const vds_vehicle_spec *veh)
{
    static char buf[128];
    if (n->norm == VDS_NORM_POWER)
        return "wheel power";
    if (n->norm == VDS_NORM_MEAN_SPEED)
        return "mean wheel speed";
    snprintf(buf, sizeof buf, "ratio sum U = %s (%s n u_fd)", cli_fixed(n->target, 3).s,
             cli_fixed(n->target / ((double)veh->model.n * veh->model.u_fd), 3).s);
    return buf;
}

static void fair_table(rep_doc *d, const vds_study *s, const vds_vehicle_spec *veh)
{
    static const char *const head[] = {"normalization", "held equal besides omega_0",
                                       "VDS eta mean", "gain over open [%]",
                                       "gain over locked [%]", "gain over equal slip [%]",
                                       "VDS slip loss [W]", "VDS loss share [%]",
                                       "VDS wheel power [W]"};
    rep_table *t = rep_new_table(d, "The fair comparison: the VDS against each baseline, for every "
                                    "normalization", 9, head);
    snprintf(t->intro, REP_TEXT,
             "Every gain is the VDS's mean eta over the base driveline's, over the steps where both "
             "move. The budget is what the VDS may spend: power holds the base driveline's wheel "
             "power at each instant (the open differentials' for the gain over open and over "
             "equal slip; a second VDS run at the locked driveline's power for the gain over "
             "locked); mean-speed holds sum 1/u_i = n / u_fd, the mean wheel speed of open "
             "differentials and locked ratios; ratio-sum holds sum u_i = n u_fd, which lets the "
             "mean wheel speed rise (the paper's Case III reading)%s%s%s.",
             s->paper ? "; the last row uses the ratio sum at which the VDS's mean eta is the "
                        "paper's " : "",
             s->paper ? cli_fixed(vds_paper(VDS_PAPER_T3_ETA_VDS), 4).s : "",
             s->paper ? ", a one-parameter fit" : "");
    for (size_t k = 0; k < s->n_norms && t->n_rows < REP_MAX_ROWS; ++k) {
        const vds_study_norm *n = &s->norms[k];
        const vds_sim_result *r = &n->result;
        const vds_sim_stats *x = &r->stats[VDS_DRIVELINE_VDS];
        const size_t j = t->n_rows++;
        rep_cell(t, j, 0, "%s", n->name);
        rep_cell(t, j, 1, "%s", budget_word(n, veh));
        rep_cell(t, j, 2, "%s", cli_fixed(x->eta_mean, 4).s);
        rep_cell(t, j, 3, "%s", cli_signed(r->over_open.gain_percent, 2).s);
        rep_cell(t, j, 4, "%s", cli_signed(r->over_locked.gain_percent, 2).s);
        rep_cell(t, j, 5, "%s", cli_signed(r->over_equal_slip.gain_percent, 2).s);
        rep_cell(t, j, 6, "%s", cli_fixed(x->slip_power_loss_mean_W, 0).s);
        rep_cell(t, j, 7, "%s", cli_fixed(100.0 * x->slip_power_loss_mean_W / x->power_mean_W, 2).s);
        rep_cell(t, j, 8, "%s", cli_fixed(x->power_mean_W, 0).s);
    }
}

/* Every driveline of the course on the same terrain. */
static void drivelines_table(rep_doc *d, const vds_study *s)
{
    static const char *const head[] = {"driveline", "eta mean", "eta std", "eta min", "eta max",
                                       "V_x mean [m/s]", "cannot move [%]", "of which motor-limited [%]",
                                       "slip loss [W]", "tractive eff.", "wheel power [W]"};
    char title[160];
    snprintf(title, sizeof title, "Every driveline on the same terrain (normalization %s)",
             vds_normalization_name(s->config.norm));
    rep_table *t = rep_new_table(d, title, 11, head);
    snprintf(t->intro, REP_TEXT,
             "cannot move: the share of the course where the driveline does not move "
             "(immobilized: traction cannot carry the resistance; infeasible: no ratios meet the "
             "budget; motor-limited: its motors cannot deliver, with the limits of the vehicle "
             "file for every driveline: per wheel for equal slip and the VDS, one central motor "
             "with the wheels' limits summed for open and locked). vds-locked-power is the VDS "
             "at the locked driveline's power (the gain over locked under the power budget).");
    for (int dl = 0; dl < VDS_N_DRIVELINES && t->n_rows < REP_MAX_ROWS; ++dl) {
        const vds_sim_stats *x = &s->course.stats[dl];
        if (x->steps == 0) /* not simulated */
            continue;
        const size_t j = t->n_rows++;
        const double v[] = {x->eta_mean, x->eta_std, x->eta_min, x->eta_max, x->V_mean};
        rep_cell(t, j, 0, "%s", vds_driveline_name(dl));
        for (size_t k = 0; k < 5; ++k)
            rep_cell(t, j, 1 + k, "%s", cli_fixed(v[k], 4).s);
        rep_cell(t, j, 6, "%s",
                 cli_fixed(100.0 * (1.0 - (double)x->mobile / (double)x->steps), 2).s);
        rep_cell(t, j, 7, "%s", cli_fixed(100.0 * x->motor_limited_fraction, 2).s);
        rep_cell(t, j, 8, "%s", cli_fixed(x->slip_power_loss_mean_W, 0).s);
        rep_cell(t, j, 9, "%s", cli_fixed(x->tractive_efficiency_mean, 4).s);
        rep_cell(t, j, 10, "%s", cli_fixed(x->power_mean_W, 0).s);
    }
}

/* ---- the paper's tables, or ours alone ------------------------------------------------------- */

static void comparison(rep_doc *d, const vds_study *s, const vds_study_table *st)
{
    static const char *const head[] = {"quantity", "paper", "vds", "deviation", "relative",
                                       "reproduced"};
    rep_table *t = rep_new_table(d, st->title, 6, head);
    for (size_t k = 0; k < st->count && t->n_rows < REP_MAX_ROWS; ++k) {
        const vds_study_row *r = &s->rows[st->first + k];
        const int dec = r->paper->decimals;
        const double dev = r->ours - r->paper->value;
        const size_t j = t->n_rows++;
        rep_cell(t, j, 0, "%s", r->paper->quantity);
        rep_cell(t, j, 1, "%s", cli_fixed(r->paper->value, dec).s);
        rep_cell(t, j, 2, "%s", cli_fixed(r->ours, dec + 2).s);
        rep_cell(t, j, 3, "%s", cli_signed(dev, dec + 2).s);
        if (isfinite(dev) && r->paper->value != 0.0)
            rep_cell(t, j, 4, "%s %%", cli_signed(100.0 * dev / fabs(r->paper->value), 2).s);
        else
            rep_cell(t, j, 4, "n/a");
        rep_cell(t, j, 5, "%s", vds_paper_reproduced(r->paper, r->ours) ? "yes" : "no");
        if (r->note && t->n_notes < REP_MAX_ROWS)
            snprintf(t->note[t->n_notes++], REP_TEXT, "%s: %s", r->paper->quantity, r->note);
    }
}

/* Ours alone (any vehicle): the Table 2 optimum and the zero-force ratios of the sweeps. */
static void ours_table(rep_doc *d, const vds_study *s)
{
    static const char *const head[] = {"quantity", "value"};
    rep_table *t = rep_new_table(d, "The Case III optimum and the zero-force ratios", 2, head);
    const vds_study_values *v = &s->values;
    const struct {
        const char *what;
        double value;
        int dec;
    } rows[] = {
        {"eta_vmp^max (Case III)", v->eta_max, 4},      {"s_dv^min (Case III)", v->s_dv_min, 4},
        {"u_1 at the maximum", v->u1_mo, 3},            {"u_2 at the maximum", v->u2_mo, 3},
        {"s_1 at the maximum (group mean)", v->s1_mo, 4}, {"s_2 at the maximum", v->s2_mo, 4},
        {"Case I: u_1 where the u_1 group's force is zero", v->zero_I_front, 3},
        {"Case I: u_1 where the u_2 group's force is zero", v->zero_I_rear, 3},
        {"Case II: u_2 where the u_2 group's force is zero", v->zero_II_rear, 3},
        {"Case II: u_2 where the u_1 group's force is zero", v->zero_II_front, 3},
        {"Case I: eta increase between them [%]", v->increase_I_percent, 1},
        {"Case II: eta increase between them [%]", v->increase_II_percent, 1},
    };
    for (size_t k = 0; k < sizeof rows / sizeof rows[0] && t->n_rows < REP_MAX_ROWS; ++k) {
        const size_t j = t->n_rows++;
        rep_cell(t, j, 0, "%s", rows[k].what);
        rep_cell(t, j, 1, "%s", cli_fixed(rows[k].value, rows[k].dec).s);
    }
}

/* Eq. (31) both ways, every driveline. */
static void eq31_table(rep_doc *d, const vds_study *s, const vds_vehicle_spec *veh)
{
    static const char *const head[] = {"driveline", "max dF_LR per axle (axle: N)",
                                       "max yaw moment [N m]", "alpha, Eq. (31) as printed [deg]",
                                       "alpha from the yaw moment [deg]"};
    rep_table *t = rep_new_table(d, "Eq. (31) both ways: the lateral effect of the left/right "
                                    "force differences", 5, head);
    const vds_geometry *g = &veh->geometry;
    snprintf(t->intro, REP_TEXT,
             "As printed, alpha = (0.5 B_t) dF_LR^max / (4 C_alpha l_2) with the largest "
             "difference of one axle. From the yaw moment: the couple M = sum over axles of "
             "0.5 B_t (F_right - F_left) is reacted over the wheelbase l_2 by lateral forces at "
             "the first and the last axle, two tyres at each end, so each tyre carries "
             "M / (2 l_2) and alpha = M / (2 C_alpha l_2): for one axle twice the printed value "
             "(docs/model.md). %s%s%s%s%s%s",
             out_has_eq31_geometry(veh) ? "B_t = " : "The vehicle file gives no tread, wheelbase "
                                                     "and cornering stiffness (geometry): no angle.",
             out_has_eq31_geometry(veh) ? cli_general(g->tread_m, 6).s : "",
             out_has_eq31_geometry(veh) ? " m, l_2 = " : "",
             out_has_eq31_geometry(veh) ? cli_general(g->wheelbase_m, 6).s : "",
             out_has_eq31_geometry(veh) ? " m, C_alpha = " : "",
             out_has_eq31_geometry(veh) ? cli_general(g->cornering_stiffness_N_rad, 6).s : "");
    if (out_has_eq31_geometry(veh)) {
        const size_t len = strlen(t->intro);
        snprintf(t->intro + len, REP_TEXT - len, " N/rad.");
    }
    if (s->paper) {
        const size_t len = strlen(t->intro);
        snprintf(t->intro + len, REP_TEXT - len, " The paper: %s N and %s deg for the VDS.",
                 cli_fixed(vds_paper(VDS_PAPER_EQ31_DF_LR), 0).s,
                 cli_fixed(vds_paper(VDS_PAPER_EQ31_ALPHA), 2).s);
    }
    for (int dl = 0; dl < VDS_N_DRIVELINES && t->n_rows < REP_MAX_ROWS; ++dl) {
        const vds_sim_stats *x = &s->course.stats[dl];
        if (x->steps == 0)
            continue;
        const size_t j = t->n_rows++;
        rep_cell(t, j, 0, "%s", vds_driveline_name(dl));
        char list[REP_CELL] = "";
        for (int a = 0; a < s->course.n_axles && a < VDS_MAX_AXLES; ++a) {
            const size_t len = strlen(list); /* n/a: an axle-equivalent wheel has no sides */
            snprintf(list + len, sizeof list - len, "%s%d: %s", a ? " / " : "", a + 1,
                     out_axle_has_pair(veh, a + 1) ? cli_fixed(x->dF_LR_max_N[a], 0).s : "n/a");
        }
        rep_cell(t, j, 1, "%s", list);
        rep_cell(t, j, 2, "%s", cli_fixed(x->yaw_moment_max_N_m, 0).s);
        rep_cell(t, j, 3, "%s", cli_fixed(x->alpha_max_deg, 3).s);
        rep_cell(t, j, 4, "%s", cli_fixed(x->alpha_yaw_deg, 3).s);
    }
}

static void monte_carlo(rep_doc *d, const vds_study *s)
{
    if (!s->mc_runs)
        return;
    const vds_mc_summary *m = &s->mc;
    const unsigned long seed = s->config.course.seed;
    rep_add(d, REP_H2, "Monte Carlo");
    static const char *const head[] = {"gain of the VDS", "mean [%]", "std [%]",
                                       "95 % interval [%]", "runs"};
    char title[200];
    snprintf(title, sizeof title, "Over seeds %lu..%lu, normalization %s", seed,
             seed + (unsigned long)m->runs - 1, vds_normalization_name(s->config.norm));
    rep_table *t = rep_new_table(d, title, 5, head);
    const vds_mc_interval *iv[3] = {&m->gain_over_open, &m->gain_over_locked,
                                    &m->gain_over_equal_slip};
    static const char *const what[3] = {"over open differentials", "over locked ratios",
                                        "over equal slip"};
    for (int k = 0; k < 3; ++k) {
        const size_t j = t->n_rows++;
        rep_cell(t, j, 0, "%s", what[k]);
        rep_cell(t, j, 1, "%s", cli_signed(iv[k]->mean, 3).s);
        rep_cell(t, j, 2, "%s", cli_fixed(iv[k]->std, 3).s);
        rep_cell(t, j, 3, "[%s, %s]", cli_signed(iv[k]->ci95_lo, 3).s, cli_signed(iv[k]->ci95_hi, 3).s);
        rep_cell(t, j, 4, "%zu", iv[k]->n);
    }
    char etas[512] = "";
    for (int dl = 0; dl < VDS_N_DRIVELINES; ++dl)
        if (s->mc_runs[0].stats[dl].steps > 0) {
            const size_t len = strlen(etas);
            snprintf(etas + len, sizeof etas - len, "%s%s %s", len ? ", " : "",
                     vds_driveline_name(dl), cli_fixed(m->eta_mean[dl], 4).s);
        }
    snprintf(t->intro, REP_TEXT, "Mean eta over the runs: %s.", etas);
}

static void warnings(rep_doc *d, const vds_study *s)
{
    rep_add(d, REP_H2, "Warnings");
    if (s->warnings.n == 0) {
        rep_add(d, REP_PARA, "None: the vehicle's loads carry its weight, no input looks like a "
                             "wrong unit and no result exploits its normalization (docs/warnings.md).");
        return;
    }
    rep_add(d, REP_PARA, "What the checks of docs/warnings.md found (also on stderr and in "
                         "report.json):");
    for (size_t k = 0; k < s->warnings.n; ++k)
        rep_add(d, REP_BULLET, "%s: %s", s->warnings.w[k].code, s->warnings.w[k].message);
}

void rep_add_figure(rep_doc *d, const char *name, const char *title)
{
    if (d->n_figures >= REP_MAX_FIGURES || d->n_blocks >= REP_MAX_BLOCKS)
        return;
    const size_t k = d->n_figures++;
    snprintf(d->figure_name[k], sizeof d->figure_name[k], "%s", name);
    snprintf(d->figure_title[k], sizeof d->figure_title[k], "%s", title);
    rep_add(d, REP_FIGURE, "%s", d->figure_title[k]);
    d->block[d->n_blocks - 1].index = k;
}

static void figures(rep_doc *d, const rep_context *c)
{
    rep_add(d, REP_H2, "Figures");
    rep_add(d, REP_PARA, "The whole-course figures draw, per bin of the course (%zu bins), the "
                         "band from the smallest to the largest value over every step of the bin "
                         "and the bin's mean as a line; the first-second figures draw every step.",
            c->envelope_bins);
    for (size_t k = 0; k < report_figure_count(); ++k) {
        char name[128], title[160];
        report_figure_info(k, name, sizeof name, title, sizeof title);
        rep_add_figure(d, name, title);
    }
}

static void files(rep_doc *d, const vds_study *s)
{
    rep_add(d, REP_H2, "Files");
    rep_add(d, REP_PARA,
            "CSV: sweep-case-I.csv, sweep-case-II.csv, sweep-case-III.csv (Figs. 2-6: every axle's "
            "u, m_H, s and F per grid point), course-1s.csv (the first second, every step), "
            "course-envelope.csv (the whole course: min, max and mean per bin of every step)%s%s. "
            "report.json holds every number above (schema_version %d, docs/json-output.md), in "
            "the objects vds sweep --json and vds simulate --json print. Each NAME.gp draws "
            "NAME.png and NAME.svg (gnuplot NAME.gp in this folder).",
            s->mc_runs ? ", monte-carlo-runs.csv (one row per run)" : "",
            s->drive.available ? ", drive-drivelines.csv (the time-domain tables: one row per place, "
                                 "mode and driveline), drive-PLACE-DRIVELINE.csv (the series the "
                                 "time-domain figures draw, as vds drive --csv writes them)" : "",
            OUT_SCHEMA_VERSION);
}

static void title(rep_doc *d, const vds_study *s, const vds_vehicle_spec *veh)
{
    if (s->paper)
        snprintf(d->title, sizeof d->title, "vds report: the paper's study with its vehicle, %s: "
                 "what is reproduced and what is not", veh->name);
    else
        snprintf(d->title, sizeof d->title, "vds report: the driveline study for vehicle %s",
                 veh->name);
}

void rep_doc_build(rep_doc *d, const vds_study *s, const rep_context *c)
{
    memset(d, 0, sizeof d[0]);
    d->figures_drawn = c->figures_drawn;
    title(d, s, c->veh);
    rep_summary(d, s, c);
    if (s->paper)
        rep_reproduced(d, s);
    rep_add(d, REP_H2, "The fair comparison");
    fair_table(d, s, c->veh);
    drivelines_table(d, s);
    rep_explained(d, s, c);
    char g1[96], g2[96], held[96];
    const vds_study_sweep *sw = &s->sweeps[0];
    rep_add(d, REP_H2, "Mechanical driveline (Table 1 cases, Table 2)");
    rep_add(d, REP_PARA, "The sweeps give u_1 to the wheels of %s and u_2 to those of %s; %s "
                         "keep%s u_fd. Case I sweeps u_1 with u_2 = u_fd, Case II u_2 with "
                         "u_1 = u_fd, Case III u_1 with u_1 + u_2 = 2.1 u_fd.",
            out_axles_text(sw->sweep.group[0], g1, sizeof g1),
            out_axles_text(sw->sweep.group[1], g2, sizeof g2),
            sw->held ? out_axles_text(sw->held, held, sizeof held) : "no other axles",
            sw->held && !(sw->held & (sw->held - 1)) ? "s" : "");
    for (size_t k = 0; s->paper && k < s->n_tables; ++k)
        if (s->tables[k].part == VDS_STUDY_PART_DRIVELINE)
            comparison(d, s, &s->tables[k]);
    if (!s->paper)
        ours_table(d, s);
    rep_add(d, REP_H2, "The %s m course (Tables 3-4, Eq. 31)",
            cli_general(s->course.config.distance_m, 6).s);
    for (size_t k = 0; s->paper && k < s->n_tables; ++k)
        if (s->tables[k].part == VDS_STUDY_PART_COURSE)
            comparison(d, s, &s->tables[k]);
    eq31_table(d, s, c->veh);
    monte_carlo(d, s);
    rep_drive_section(d, s);
    warnings(d, s);
    figures(d, c);
    files(d, s);
}
