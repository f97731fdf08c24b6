/* The report's prose: the top-line summary (any vehicle), what is reproduced (the paper's
 * vehicle), and the paper's +16.61 % explained with the readings of its Case I/II increases.
 * Every statement is decided from the study's numbers (report_doc.h), none is typed in. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli_out.h"
#include "outputs.h"
#include "report_doc.h"
#include "vds/fair.h"

static const char *norm_phrase(vds_normalization norm)
{
    switch (norm) {
    case VDS_NORM_POWER: return "at equal power";
    case VDS_NORM_MEAN_SPEED: return "at equal mean wheel speed";
    case VDS_NORM_RATIO_SUM: return "holding the ratio sum (the paper's Case III reading)";
    default: return "without a budget";
    }
}

/* "+1.80 % over open differentials, +0.11 % over locked ratios and +0.00 % over equal slip" */
static void gains_text(const vds_sim_result *r, char *buf, size_t cap)
{
    snprintf(buf, cap, "%s %% over open differentials, %s %% over locked ratios%s and %s %% over "
             "equal slip",
             cli_signed(r->over_open.gain_percent, 2).s, cli_signed(r->over_locked.gain_percent, 2).s,
             r->config.norm == VDS_NORM_POWER ? " (at the locked driveline's power)" : "",
             cli_signed(r->over_equal_slip.gain_percent, 2).s);
}

static void ran_bullet(rep_doc *d, const vds_study *s, const rep_context *c)
{
    const vds_vehicle_spec *veh = c->veh;
    const vds_sim_config *k = &s->course.config;
    char runs[96] = "no Monte Carlo";
    if (s->mc_runs)
        snprintf(runs, sizeof runs, "%zu Monte Carlo runs", s->mc.runs);
    rep_add(d, REP_BULLET,
            "What was run: vehicle %s (%zu driven wheels on %d axles) on terrain %s, %s m in steps "
            "of %s m (%zu steps), seed %lu: open differentials, locked ratios (every u_i = u_fd), "
            "equal slip (every wheel at one slip) and the VDS, all at omega_0 = %s rad/s "
            "(V_a* = %s m/s), under the power, mean-speed and ratio-sum budgets (the course, its "
            "figures and the Monte Carlo under %s); the Table 1 sweeps; %s.",
            veh->name, veh->model.n, s->course.n_axles, c->ter->name,
            cli_general(k->distance_m, 6).s, cli_general(k->dx_m, 6).s, s->course.n_points,
            k->seed, cli_fixed(veh->model.omega0_rad_s, 4).s, cli_fixed(s->values.V_a_star_m_s, 4).s,
            vds_normalization_name(s->config.norm), runs);
}

static void result_bullets(rep_doc *d, const vds_study *s)
{
    char g[400];
    gains_text(&s->course, g, sizeof g);
    rep_add(d, REP_BULLET, "Main result, %s: the VDS gains %s (mean eta %s against %s for open "
                           "differentials).",
            norm_phrase(s->config.norm), g, cli_fixed(s->course.stats[VDS_DRIVELINE_VDS].eta_mean, 4).s,
            cli_fixed(s->course.stats[VDS_DRIVELINE_OPEN].eta_mean, 4).s);
    char text[REP_TEXT] = "Other budgets:";
    for (size_t k = 0; k < s->n_norms && k < VDS_STUDY_N_NORMS - 1; ++k) {
        const vds_study_norm *n = &s->norms[k];
        if (n->norm == s->config.norm)
            continue;
        gains_text(&n->result, g, sizeof g);
        const size_t len = strlen(text);
        snprintf(text + len, sizeof text - len, "%s %s, %s", len > 14 ? ";" : "",
                 norm_phrase(n->norm), g);
    }
    rep_add(d, REP_BULLET, "%s.", text);
    if (s->mc_runs) {
        const vds_mc_summary *m = &s->mc;
        rep_add(d, REP_BULLET,
                "Monte Carlo over %zu seeds (%s): the gain over open differentials is %s %% "
                "(95 %% interval [%s, %s] %%), over locked ratios %s %% ([%s, %s] %%), over equal "
                "slip %s %% ([%s, %s] %%).",
                m->runs, vds_normalization_name(s->config.norm), cli_signed(m->gain_over_open.mean, 3).s,
                cli_signed(m->gain_over_open.ci95_lo, 3).s, cli_signed(m->gain_over_open.ci95_hi, 3).s,
                cli_signed(m->gain_over_locked.mean, 3).s, cli_signed(m->gain_over_locked.ci95_lo, 3).s,
                cli_signed(m->gain_over_locked.ci95_hi, 3).s,
                cli_signed(m->gain_over_equal_slip.mean, 3).s,
                cli_signed(m->gain_over_equal_slip.ci95_lo, 3).s,
                cli_signed(m->gain_over_equal_slip.ci95_hi, 3).s);
    }
}

static void not_moving_bullet(rep_doc *d, const vds_study *s)
{
    char text[REP_TEXT] = "";
    for (int dl = 0; dl < VDS_N_DRIVELINES; ++dl) {
        const vds_sim_stats *x = &s->course.stats[dl];
        if (x->steps == 0 || x->mobile == x->steps)
            continue;
        const size_t len = strlen(text);
        snprintf(text + len, sizeof text - len,
                 "%s%s cannot move at %s %% of the course (immobilized %s %%, infeasible %s %%, "
                 "motor-limited %s %%)",
                 len ? "; " : "", vds_driveline_label(dl),
                 cli_fixed(100.0 * (1.0 - (double)x->mobile / (double)x->steps), 2).s,
                 cli_fixed(100.0 * x->immobilized_fraction, 2).s,
                 cli_fixed(100.0 * x->infeasible_fraction, 2).s,
                 cli_fixed(100.0 * x->motor_limited_fraction, 2).s);
    }
    if (text[0])
        rep_add(d, REP_BULLET, "Where the drivelines cannot move: %s; every other driveline moves "
                               "at every step.", text);
    else
        rep_add(d, REP_BULLET, "Every driveline moves at every step of the course.");
}

void rep_summary(rep_doc *d, const vds_study *s, const rep_context *c)
{
    rep_add(d, REP_H2, "Summary");
    d->summary_first = d->n_blocks;
    ran_bullet(d, s, c);
    result_bullets(d, s);
    not_moving_bullet(d, s);
    if (s->paper) {
        const vds_study_explain *e = &s->explain;
        rep_add(d, REP_BULLET,
                "The paper's %s %%: at the base driveline's mean wheel speed no VDS can exceed "
                "eta_cap = %s on this course (%s %% over the paper's open differentials); its "
                "factor %s splits into %s (our VDS at equal mean wheel speed) x %s (wheels turning "
                "%s %% faster on average), or %s (equal power) x %s.",
                cli_signed(vds_paper(VDS_PAPER_T3_GAIN), 2).s, cli_fixed(e->eta_cap_mean, 4).s,
                cli_signed(e->cap_gain_over_paper_percent, 2).s, cli_fixed(e->paper_factor, 4).s,
                cli_fixed(e->mean_speed.redistribution, 4).s, cli_fixed(e->mean_speed.remaining, 4).s,
                cli_fixed(100.0 * (e->mean_speed.remaining - 1.0), 2).s,
                cli_fixed(e->power.redistribution, 4).s, cli_fixed(e->power.remaining, 4).s);
    }
    const vds_study_values *v = &s->values;
    int pairs = 0;
    for (int a = 1; a <= s->course.n_axles; ++a)
        pairs += out_axle_has_pair(c->veh, a);
    if (!pairs)
        rep_add(d, REP_BULLET, "Left/right forces: no axle has a left and a right wheel "
                               "(axle-equivalent wheels), so Eq. (31) does not apply.");
    else if (!out_has_eq31_geometry(c->veh))
        rep_add(d, REP_BULLET, "Left/right forces: the VDS's largest difference on one axle is %s "
                               "N and its largest yaw moment %s N m; Eq. (31) needs the tread, "
                               "wheelbase and cornering stiffness, which the vehicle file does not "
                               "give (geometry).",
                cli_fixed(v->dF_LR_max_N, 0).s, cli_fixed(v->yaw_moment_max_N_m, 0).s);
    else
        rep_add(d, REP_BULLET,
                "Left/right forces: the VDS's largest difference on one axle is %s N; Eq. (31) as "
                "printed gives a slip angle of %s deg, the yaw moment of all axles (largest %s N m) "
                "reacted over the wheelbase %s deg.",
                cli_fixed(v->dF_LR_max_N, 0).s, cli_fixed(v->alpha_max_deg, 3).s,
                cli_fixed(v->yaw_moment_max_N_m, 0).s, cli_fixed(v->alpha_yaw_deg, 3).s);
    rep_drive_summary(d, s);
    if (s->warnings.n) {
        char codes[REP_TEXT] = "";
        for (size_t k = 0; k < s->warnings.n; ++k)
            if (!strstr(codes, s->warnings.w[k].code)) {
                const size_t len = strlen(codes);
                snprintf(codes + len, sizeof codes - len, "%s%s", len ? ", " : "",
                         s->warnings.w[k].code);
            }
        rep_add(d, REP_BULLET, "%zu warnings (%s): see Warnings.", s->warnings.n, codes);
    } else {
        rep_add(d, REP_BULLET, "No warnings: loads, units and results look plausible.");
    }
    rep_add(d, REP_BULLET,
            "What to look at: the fair comparison (the gain over locked ratios is what a real "
            "alternative to the VDS faces), the shares of the course where a driveline cannot "
            "move, the warnings, and Figs. 12-13 (eta and V_x of every driveline over the whole "
            "course).");
    d->n_summary = d->n_blocks - d->summary_first;
}

/* ---- what is reproduced ------------------------------------------------------------------------ */

static void table_bullet(rep_doc *d, const vds_study *s, const vds_study_table *t)
{
    char yes[REP_TEXT] = "", no[REP_TEXT] = "";
    size_t n_yes = 0;
    for (size_t k = 0; k < t->count; ++k) {
        const vds_study_row *r = &s->rows[t->first + k];
        const int dec = r->paper->decimals;
        if (vds_paper_reproduced(r->paper, r->ours)) {
            ++n_yes;
            const size_t len = strlen(yes);
            snprintf(yes + len, sizeof yes - len, "%s%s", len ? ", " : "", r->paper->quantity);
        } else {
            const size_t len = strlen(no);
            snprintf(no + len, sizeof no - len, "%s%s (paper %s, ours %s)", len ? "; " : "",
                     r->paper->quantity, cli_fixed(r->paper->value, dec).s,
                     cli_fixed(r->ours, dec + 2).s);
        }
    }
    if (n_yes == t->count)
        rep_add(d, REP_BULLET, "%s: reproduced, all %zu values to their printed precision.",
                t->title, t->count);
    else if (n_yes == 0)
        rep_add(d, REP_BULLET, "%s: not reproduced: %s.", t->title, no);
    else
        rep_add(d, REP_BULLET, "%s: reproduced %zu of %zu (%s); not: %s.", t->title, n_yes,
                t->count, yes, no);
}

void rep_reproduced(rep_doc *d, const vds_study *s)
{
    rep_add(d, REP_H2, "What is reproduced, and what is not");
    rep_add(d, REP_PARA, "A value counts as reproduced when ours rounds to the printed one.");
    for (size_t k = 0; k < s->n_tables; ++k)
        table_bullet(d, s, &s->tables[k]);
    const vds_study_values *v = &s->values;
    const vds_study_explain *e = &s->explain;
    const double paper_open = vds_paper(VDS_PAPER_T3_ETA_OPEN);
    const double paper_vds = vds_paper(VDS_PAPER_T3_ETA_VDS);
    rep_add(d, REP_BULLET,
            "Why the open differentials differ by %s %% (%s against the paper's %s): the paper does "
            "not publish its soil's spread or correlation length; the preset nsl assumes them "
            "(docs/terrain-nsl.md).",
            cli_signed(100.0 * (v->eta_open / paper_open - 1.0), 2).s, cli_fixed(v->eta_open, 4).s,
            cli_fixed(paper_open, 4).s);
    rep_add(d, REP_BULLET,
            "Why the VDS row is not reproduced: the paper's %s %s the cap at equal mean wheel "
            "speed on this course (%s: no VDS without skid can exceed it, whatever its optimizer), "
            "so the paper's VDS must have had a larger budget than the base driveline's (see "
            "below); the paper does not say what it held equal.",
            cli_fixed(paper_vds, 4).s, paper_vds > e->eta_cap_mean ? "exceeds" : "does not exceed",
            cli_fixed(e->eta_cap_mean, 4).s);
    rep_add(d, REP_BULLET,
            "Why Eq. (31) is not reproduced: the VDS's largest left/right difference is %s N "
            "against the paper's %s N (independent soil under the left and right wheels lets it "
            "load the grippier side); and the printed formula gives half the angle a one-axle "
            "yaw couple needs and leaves out the other axles: it gives %s deg here, the yaw "
            "moment of all axles %s deg (the paper printed %s deg).",
            cli_fixed(v->dF_LR_max_N, 0).s, cli_fixed(vds_paper(VDS_PAPER_EQ31_DF_LR), 0).s,
            cli_fixed(v->alpha_max_deg, 3).s, cli_fixed(v->alpha_yaw_deg, 3).s,
            cli_fixed(vds_paper(VDS_PAPER_EQ31_ALPHA), 2).s);
}

/* ---- the +16.61 % explained -------------------------------------------------------------------- */

static void split_table(rep_doc *d, const vds_study *s)
{
    const vds_study_explain *e = &s->explain;
    static const char *const head[] = {"budget", "our gain over open [%]", "redistribution",
                                       "remaining", "the rest means"};
    char title[200];
    snprintf(title, sizeof title, "The paper's factor %s = redistribution x remaining budget",
             cli_fixed(e->paper_factor, 4).s);
    rep_table *t = rep_new_table(d, title, 5, head);
    snprintf(t->intro, REP_TEXT,
             "The paper's factor is its VDS's mean eta over its open differentials' (%s / %s). "
             "Divided by what our VDS gains at a budget equal to the base driveline's, what is left "
             "is what only a larger budget can give.",
             cli_fixed(vds_paper(VDS_PAPER_T3_ETA_VDS), 4).s,
             cli_fixed(vds_paper(VDS_PAPER_T3_ETA_OPEN), 4).s);
    const vds_fair_split *sp[2] = {&e->mean_speed, &e->power};
    static const char *const what[2] = {"equal mean wheel speed", "equal power"};
    for (int k = 0; k < 2; ++k) {
        const size_t j = t->n_rows++;
        rep_cell(t, j, 0, "%s", what[k]);
        rep_cell(t, j, 1, "%s", cli_signed(100.0 * (sp[k]->redistribution - 1.0), 2).s);
        rep_cell(t, j, 2, "%s", cli_fixed(sp[k]->redistribution, 4).s);
        rep_cell(t, j, 3, "%s", cli_fixed(sp[k]->remaining, 4).s);
        if (k == 0)
            rep_cell(t, j, 4, "wheels %s %% faster on average (K = %s n / u_fd)",
                     cli_fixed(100.0 * (sp[k]->remaining - 1.0), 2).s,
                     cli_fixed(sp[k]->remaining, 4).s);
        else
            rep_cell(t, j, 4, "%s %% more eta than equal power gives", cli_fixed(100.0 * (sp[k]->remaining - 1.0), 2).s);
    }
}

static void readings_table(rep_doc *d, const vds_study *s)
{
    const vds_study_explain *e = &s->explain;
    static const char *const head[] = {"reading of the increase", "Case I [%]", "Case II [%]"};
    rep_table *t = rep_new_table(d, "The Case I/II increases of eta between the zero-force "
                                    "boundaries, read four ways", 3, head);
    const vds_study_values *v = &s->values;
    snprintf(t->intro, REP_TEXT,
             "Case I: eta goes from %s at u_1 = %s (the u_1 group's force zero) to %s at u_1 = %s "
             "(the u_2 group's force zero). Case II: from %s at u_2 = %s to %s at u_2 = %s. The "
             "base driveline (every u_i = u_fd) has eta %s.",
             cli_fixed(e->eta_I_from, 4).s, cli_fixed(v->zero_I_front, 3).s,
             cli_fixed(e->eta_I_to, 4).s, cli_fixed(v->zero_I_rear, 3).s,
             cli_fixed(e->eta_II_from, 4).s, cli_fixed(v->zero_II_rear, 3).s,
             cli_fixed(e->eta_II_to, 4).s, cli_fixed(v->zero_II_front, 3).s,
             cli_fixed(e->eta_base, 4).s);
    const double I[4] = {e->case_I.relative_to_start, e->case_I.relative_to_base,
                         e->case_I.relative_to_end, e->case_I.points};
    const double II[4] = {e->case_II.relative_to_start, e->case_II.relative_to_base,
                          e->case_II.relative_to_end, e->case_II.points};
    static const char *const what[4] = {
        "relative to the start boundary: 100 (eta_to / eta_from - 1)",
        "relative to the base driveline: 100 (eta_to - eta_from) / eta_base",
        "relative to the end boundary: 100 (eta_to - eta_from) / eta_to",
        "percentage points: 100 (eta_to - eta_from)"};
    for (int k = 0; k < 4; ++k) {
        const size_t j = t->n_rows++;
        rep_cell(t, j, 0, "%s", what[k]);
        rep_cell(t, j, 1, "%s", cli_fixed(I[k], 2).s);
        rep_cell(t, j, 2, "%s", cli_fixed(II[k], 2).s);
    }
    if (!s->paper)
        return;
    const size_t j = t->n_rows++;
    rep_cell(t, j, 0, "the paper prints");
    rep_cell(t, j, 1, "%s", cli_fixed(vds_paper(VDS_PAPER_INCREASE_I), 0).s);
    rep_cell(t, j, 2, "%s", cli_fixed(vds_paper(VDS_PAPER_INCREASE_II), 0).s);
    const double paper[2] = {vds_paper(VDS_PAPER_INCREASE_I), vds_paper(VDS_PAPER_INCREASE_II)};
    const double *val[2] = {I, II};
    static const char *const short_what[4] = {"relative to the start boundary",
                                              "relative to the base driveline",
                                              "relative to the end boundary", "percentage points"};
    for (int c = 0; c < 2 && t->n_notes + 1 < REP_MAX_ROWS; ++c) {
        int best = 0;
        for (int k = 1; k < 4; ++k)
            if (fabs(val[c][k] - paper[c]) < fabs(val[c][best] - paper[c]))
                best = k;
        snprintf(t->note[t->n_notes++], REP_TEXT, "Case %s: the reading nearest to the paper's %s %% "
                 "is %s, %s %%.", c ? "II" : "I", cli_fixed(paper[c], 0).s, short_what[best],
                 cli_fixed(val[c][best], 2).s);
    }
}

void rep_explained(rep_doc *d, const vds_study *s, const rep_context *c)
{
    const vds_study_explain *e = &s->explain;
    const vds_vehicle_spec *veh = c->veh;
    if (s->paper)
        rep_add(d, REP_H2, "The paper's %s %% explained", cli_signed(vds_paper(VDS_PAPER_T3_GAIN), 2).s);
    else
        rep_add(d, REP_H2, "What a larger budget can give");
    rep_add(d, REP_PARA,
            "The cap at equal mean wheel speed. Without skid every wheel has s_i >= 0, that is "
            "V_x <= V_t,i = omega_0 r_i / u_i. Holding sum 1/u_i = K (K = n / u_fd = %s, the mean "
            "wheel speed of open differentials and locked ratios), the largest V_x below every "
            "V_t,i has every V_t,i equal: eta_cap = K omega_0 / (sum_i 1/r_i) / V_a*, at every "
            "step, whatever the terrain, the forces or the optimizer. On this course its mean is "
            "%s: at equal mean wheel speed no VDS gains more than %s %% over our open "
            "differentials (%s)%s.",
            cli_fixed(e->K, 6).s, cli_fixed(e->eta_cap_mean, 4).s,
            cli_signed(e->cap_gain_over_open_percent, 2).s, cli_fixed(e->eta_open_mean, 4).s,
            s->paper ? "" : "; a larger gain needs a larger budget");
    if (!s->paper) {
        readings_table(d, s);
        return;
    }
    rep_add(d, REP_PARA,
            "Over the paper's open differentials (%s) the cap allows at most %s %%; the paper "
            "prints %s %%.",
            cli_fixed(vds_paper(VDS_PAPER_T3_ETA_OPEN), 4).s,
            cli_signed(e->cap_gain_over_paper_percent, 2).s,
            cli_signed(vds_paper(VDS_PAPER_T3_GAIN), 2).s);
    split_table(d, s);
    if (s->n_norms == VDS_STUDY_N_NORMS) {
        const vds_study_norm *n = &s->norms[VDS_STUDY_N_NORMS - 1];
        rep_add(d, REP_PARA,
                "Holding the ratio sum instead, U = %s = %s u_fd (a mean virtual ratio of %s u_fd) "
                "gives the paper's mean eta (%s here, a gain of %s %% over open differentials): "
                "one parameter fitted to one number, not evidence for the paper's result.",
                cli_fixed(n->target, 3).s, cli_fixed(n->target / veh->model.u_fd, 3).s,
                cli_fixed(n->target / ((double)veh->model.n * veh->model.u_fd), 3).s,
                cli_fixed(n->result.stats[VDS_DRIVELINE_VDS].eta_mean, 4).s,
                cli_signed(n->result.over_open.gain_percent, 2).s);
    }
    readings_table(d, s);
}
