/* The paper's whole study as data (study.h): sweeps, course, normalizations, Monte Carlo and
 * the comparison with the paper's printed values. */
#include "vds/study.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

vds_status vds_study_sweep_run_with(const vds_vehicle_spec *spec, const vds_sweep *sw,
                                    int points, double tol_p, vds_study_sweep *out)
{
    if (!out)
        return VDS_ERR_INVALID;
    memset(out, 0, sizeof out[0]);
    if (!spec || !sw || points < 3 || points > 1000000 || !(tol_p > 0.0) ||
        vds_sweep_check_groups(spec, sw) != 0)
        return VDS_ERR_INVALID;
    out->sweep = *sw;
    out->points = points;
    out->n_axles = spec->geometry.n_axles;
    for (size_t i = 0; i < spec->model.n; ++i) /* a spec not through the reader may lack it */
        out->n_axles = spec->info[i].axle > out->n_axles ? spec->info[i].axle : out->n_axles;
    if (out->n_axles > VDS_MAX_AXLES)
        out->n_axles = VDS_MAX_AXLES;
    out->held = vds_sweep_held_axles(spec, sw);
    out->rows = calloc((size_t)points, sizeof out->rows[0]);
    if (!out->rows)
        return VDS_ERR_NOMEM;
    for (int k = 0; k < points; ++k) {
        vds_sweep_row *r = &out->rows[k];
        r->p = vds_sweep_grid_point(&out->sweep, k, points);
        vds_sweep_axle_ratios(&out->sweep, spec->model.u_fd, r->p, &r->u1, &r->u2);
        vds_state st;
        r->status = vds_sweep_evaluate(spec, &out->sweep, r->p, &st);
        const int ok = r->status == VDS_OK;
        for (int g = 0; g < 2; ++g) {
            r->group[g] = vds_group_summary(spec, &st, out->sweep.group[g]);
            if (!ok)
                r->group[g].s = r->group[g].F_x_N = NAN;
        }
        for (int a = 0; a < out->n_axles; ++a) {
            const unsigned bit = 1u << a;
            r->axle[a] = vds_axle_summary(spec, &st, a + 1);
            r->u_axle[a] = (out->sweep.group[0] & bit)   ? r->u1
                           : (out->sweep.group[1] & bit) ? r->u2
                                                         : spec->model.u_fd;
            if (!ok)
                r->axle[a].s = r->axle[a].F_x_N = NAN;
        }
        r->s_da = ok ? st.s_da : NAN;
        r->eta_vmp = ok ? st.eta_vmp : NAN;
        r->s_dv = ok ? st.s_dv : NAN;
    }
    out->optimum = vds_sweep_maximize(spec, &out->sweep, points, tol_p);
    out->n_zero = vds_sweep_zero_forces(spec, &out->sweep, points, tol_p, out->zero,
                                        VDS_STUDY_MAX_ZEROS);
    if (out->n_zero > VDS_STUDY_MAX_ZEROS)
        out->n_zero = VDS_STUDY_MAX_ZEROS;
    return VDS_OK;
}

vds_status vds_study_sweep_run(const vds_vehicle_spec *spec, vds_sweep_case which, int points,
                               double tol_p, vds_study_sweep *out)
{
    if (!spec) {
        if (out)
            memset(out, 0, sizeof out[0]);
        return VDS_ERR_INVALID;
    }
    const vds_sweep sw = vds_sweep_paper(spec, which);
    return vds_study_sweep_run_with(spec, &sw, points, tol_p, out);
}

void vds_study_sweep_free(vds_study_sweep *s)
{
    if (!s)
        return;
    free(s->rows);
    s->rows = NULL;
}

double vds_study_zero_at(const vds_study_sweep *s, int group, int nth)
{
    for (int i = 0; i < s->n_zero; ++i)
        if (s->zero[i].group == group && nth-- == 0)
            return s->zero[i].p;
    return NAN;
}

vds_study_config vds_study_config_default(void)
{
    vds_study_config c;
    memset(&c, 0, sizeof c);
    c.course = vds_sim_config_default();
    c.norm = VDS_NORM_POWER;
    c.runs = 20;
    c.threads = 0;
    c.points = 381;
    c.tol_p = 1e-10;
    c.compare_paper = -1;
    c.group[0] = 1u << 0;
    c.group[1] = 1u << 1;
    c.drive = vds_study_drive_config_default();
    return c;
}

/* ---- the comparison rows: each printed value beside the field of ours it compares with ---- */

static const char note_increase_II[] =
    "the paper's value does not follow from its own Case II boundaries as a relative increase "
    "(the rows above); it matches the increase relative to the base driveline's eta (every "
    "u_i = u_fd): see the readings table";
static const char note_gain[] =
    "ours holds the study's budget (see the fair comparison); the paper does not state what it "
    "held equal, and at equal mean wheel speed no VDS can exceed the cap explained below";
static const char note_alpha[] =
    "Eq. (31) as printed, from the largest left/right difference of one axle; the yaw moment of "
    "all axles, reacted over the wheelbase by two tyres at each end, needs twice that per axle "
    "(the Eq. (31) table)";
static const char note_dF[] =
    "independent processes under the left and right wheels: the optimizer loads the grippier "
    "side; the paper's terrain is not published";

static const struct {
    const char *title;
    vds_study_part part;
} table_list[] = {
    {"Table 2 (Case III optimum, Brent's method)", VDS_STUDY_PART_DRIVELINE},
    {"Zero-force boundaries (Cases I and II, Brent's root finder)", VDS_STUDY_PART_DRIVELINE},
    {"Table 3: mean velocity-based mobility performance index", VDS_STUDY_PART_COURSE},
    {"Table 4: mean actual velocity", VDS_STUDY_PART_COURSE},
    {"Eq. (31): lateral effect of the left/right force difference", VDS_STUDY_PART_COURSE},
};

static const struct {
    size_t table; /* index in table_list; the rows of a table are consecutive */
    vds_paper_id paper;
    size_t ours;  /* offset in vds_study_values */
    const char *note;
} row_list[] = {
    {0, VDS_PAPER_T2_ETA_MAX, offsetof(vds_study_values, eta_max), NULL},
    {0, VDS_PAPER_T2_S_DV_MIN, offsetof(vds_study_values, s_dv_min), NULL},
    {0, VDS_PAPER_T2_U1, offsetof(vds_study_values, u1_mo), NULL},
    {0, VDS_PAPER_T2_U2, offsetof(vds_study_values, u2_mo), NULL},
    {0, VDS_PAPER_T2_S1, offsetof(vds_study_values, s1_mo), NULL},
    {0, VDS_PAPER_T2_S2, offsetof(vds_study_values, s2_mo), NULL},
    {1, VDS_PAPER_ZERO_I_FRONT, offsetof(vds_study_values, zero_I_front), NULL},
    {1, VDS_PAPER_ZERO_I_REAR, offsetof(vds_study_values, zero_I_rear), NULL},
    {1, VDS_PAPER_ZERO_II_REAR, offsetof(vds_study_values, zero_II_rear), NULL},
    {1, VDS_PAPER_ZERO_II_FRONT, offsetof(vds_study_values, zero_II_front), NULL},
    {1, VDS_PAPER_INCREASE_I, offsetof(vds_study_values, increase_I_percent), NULL},
    {1, VDS_PAPER_INCREASE_II, offsetof(vds_study_values, increase_II_percent), note_increase_II},
    {2, VDS_PAPER_T3_ETA_VDS, offsetof(vds_study_values, eta_vds), NULL},
    {2, VDS_PAPER_T3_ETA_OPEN, offsetof(vds_study_values, eta_open), NULL},
    {2, VDS_PAPER_T3_GAIN, offsetof(vds_study_values, gain_percent), note_gain},
    {3, VDS_PAPER_T4_V_VDS, offsetof(vds_study_values, V_vds_m_s), NULL},
    {3, VDS_PAPER_T4_V_OPEN, offsetof(vds_study_values, V_open_m_s), NULL},
    {3, VDS_PAPER_T4_GAIN, offsetof(vds_study_values, gain_V_percent), NULL},
    {4, VDS_PAPER_EQ31_DF_LR, offsetof(vds_study_values, dF_LR_max_N), note_dF},
    {4, VDS_PAPER_EQ31_ALPHA, offsetof(vds_study_values, alpha_max_deg), note_alpha},
};

static void build_rows(vds_study *s)
{
    s->n_rows = s->n_tables = 0;
    for (size_t k = 0; k < sizeof row_list / sizeof row_list[0] && k < VDS_STUDY_MAX_ROWS; ++k) {
        const size_t t = row_list[k].table;
        if (t >= s->n_tables) { /* a new table starts */
            vds_study_table *tab = &s->tables[s->n_tables++];
            tab->title = table_list[t].title;
            tab->part = table_list[t].part;
            tab->first = s->n_rows;
            tab->count = 0;
        }
        vds_study_row *r = &s->rows[s->n_rows++];
        r->paper = vds_paper_entry(row_list[k].paper);
        memcpy(&r->ours, (const char *)&s->values + row_list[k].ours, sizeof r->ours);
        r->note = row_list[k].note;
        s->tables[s->n_tables - 1].count++;
    }
}

/* ---- the parts ------------------------------------------------------------------------------ */

static double eta_at(const vds_vehicle_spec *spec, const vds_sweep *sw, double p)
{
    vds_state st;
    return isfinite(p) && vds_sweep_evaluate(spec, sw, p, &st) == VDS_OK ? st.eta_vmp : NAN;
}

/* Table 1 cases: the sweeps, Table 2 and the zero-force boundaries with the eta between them. */
static vds_status sweeps_part(const vds_vehicle_spec *veh, vds_study *s)
{
    for (int k = 0; k < 3; ++k) {
        vds_sweep sw = vds_sweep_paper(veh, (vds_sweep_case)(k + 1));
        sw.group[0] = s->config.group[0];
        sw.group[1] = s->config.group[1];
        const vds_status st = vds_study_sweep_run_with(veh, &sw, s->config.points,
                                                       s->config.tol_p, &s->sweeps[k]);
        if (st != VDS_OK)
            return st;
    }
    vds_study_values *v = &s->values;
    const vds_sweep_optimum *o = &s->sweeps[2].optimum;
    const int ok = o->status == VDS_OK;
    v->eta_max = ok ? o->eta_vmp : NAN;
    v->s_dv_min = ok ? o->s_dv : NAN;
    v->u1_mo = ok ? o->u1 : NAN;
    v->u2_mo = ok ? o->u2 : NAN;
    v->s1_mo = ok ? o->s1 : NAN;
    v->s2_mo = ok ? o->s2 : NAN;
    const vds_study_sweep *I = &s->sweeps[0], *II = &s->sweeps[1];
    v->zero_I_front = vds_study_zero_at(I, 1, 0);
    v->zero_I_rear = vds_study_zero_at(I, 2, 0);
    v->zero_II_rear = vds_study_zero_at(II, 2, 0);
    v->zero_II_front = vds_study_zero_at(II, 1, 0);
    vds_study_explain *e = &s->explain;
    e->eta_I_from = eta_at(veh, &I->sweep, v->zero_I_front);
    e->eta_I_to = eta_at(veh, &I->sweep, v->zero_I_rear);
    e->eta_II_from = eta_at(veh, &II->sweep, v->zero_II_rear);
    e->eta_II_to = eta_at(veh, &II->sweep, v->zero_II_front);
    double u[VDS_MAX_WHEELS];
    vds_state base;
    for (size_t i = 0; i < veh->model.n; ++i)
        u[i] = veh->model.u_fd;
    e->eta_base = vds_evaluate(&veh->model, u, NULL, &base) == VDS_OK ? base.eta_vmp : NAN;
    e->case_I = vds_increase_readings_of(e->eta_I_from, e->eta_I_to, e->eta_base);
    e->case_II = vds_increase_readings_of(e->eta_II_from, e->eta_II_to, e->eta_base);
    v->increase_I_percent = e->case_I.relative_to_start;
    v->increase_II_percent = e->case_II.relative_to_start;
    return VDS_OK;
}

static vds_sim_config course_config(const vds_study_config *c, vds_normalization norm)
{
    vds_sim_config cfg = vds_sim_config_default();
    cfg.distance_m = c->course.distance_m;
    cfg.dx_m = c->course.dx_m;
    cfg.seed = c->course.seed;
    cfg.norm = norm;
    return cfg;
}

/* The course, every driveline, with the series (Figs. 8-13, Tables 3-4, Eq. 31). */
static vds_status course_part(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                              vds_study *s)
{
    vds_sim_config cfg = course_config(&s->config, s->config.norm);
    cfg.keep_series = 1;
    const vds_status st = vds_simulate(veh, ter, &cfg, &s->course);
    if (st != VDS_OK)
        return st;
    const vds_sim_stats *so = &s->course.stats[VDS_DRIVELINE_OPEN];
    const vds_sim_stats *sv = &s->course.stats[VDS_DRIVELINE_VDS];
    vds_study_values *v = &s->values;
    v->eta_vds = sv->eta_mean;
    v->eta_open = so->eta_mean;
    v->gain_percent = s->course.over_open.gain_percent;
    v->V_vds_m_s = sv->V_mean;
    v->V_open_m_s = so->V_mean;
    v->gain_V_percent = s->course.over_open.gain_V_percent;
    v->dF_LR_max_N = sv->dF_LR_max_all_N;
    v->alpha_max_deg = sv->alpha_max_deg;
    v->yaw_moment_max_N_m = sv->yaw_moment_max_N_m;
    v->alpha_yaw_deg = sv->alpha_yaw_deg;
    v->V_a_star_m_s = veh->model.omega0_rad_s * vds_rolling_radius_base(&veh->model);
    vds_check_simulation(veh, &s->course, &s->warnings);
    return VDS_OK;
}

/* Every driveline under each normalization, and (for the paper) the ratio sum at which the
 * VDS's mean eta is the paper's (eta scales as 1/U). */
static vds_status norms_part(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                             vds_study *s)
{
    static const struct {
        const char *name, *key;
        vds_normalization norm;
    } list[VDS_STUDY_N_NORMS] = {
        {"power", "power", VDS_NORM_POWER},
        {"mean-speed", "mean-speed", VDS_NORM_MEAN_SPEED},
        {"ratio-sum", "ratio-sum", VDS_NORM_RATIO_SUM},
        {"ratio-sum at the paper's scale", "ratio-sum-paper-scale", VDS_NORM_RATIO_SUM},
    };
    const double n = (double)veh->model.n, u_fd = veh->model.u_fd;
    const size_t count = s->paper ? VDS_STUDY_N_NORMS : VDS_STUDY_N_NORMS - 1;
    for (size_t k = 0; k < count; ++k) {
        vds_study_norm *r = &s->norms[k];
        vds_sim_config c = course_config(&s->config, list[k].norm);
        r->name = list[k].name;
        r->key = list[k].key;
        r->norm = list[k].norm;
        r->target = c.norm == VDS_NORM_RATIO_SUM ? n * u_fd
                    : c.norm == VDS_NORM_MEAN_SPEED ? n / u_fd : NAN;
        if (k == 3)
            r->target = c.norm_target = n * u_fd *
                s->norms[2].result.stats[VDS_DRIVELINE_VDS].eta_mean / vds_paper(VDS_PAPER_T3_ETA_VDS);
        if (k == 3 && !(r->target > 0.0))
            break; /* the ratio-sum VDS did not move: no scale */
        const vds_status st = vds_simulate(veh, ter, &c, &r->result);
        if (st != VDS_OK)
            return st;
        s->n_norms = k + 1;
        if (k < 3) /* the paper-scale row is our reconstruction, explained in the report */
            vds_check_simulation(veh, &r->result, &s->warnings);
    }
    return VDS_OK;
}

const vds_study_norm *vds_study_norm_of(const vds_study *s, vds_normalization norm)
{
    for (size_t k = 0; s && k < s->n_norms && k < VDS_STUDY_N_NORMS - 1; ++k)
        if (s->norms[k].norm == norm)
            return &s->norms[k];
    return NULL;
}

/* The paper's +16.61 %: the cap at equal mean speed on this course and the split of the
 * paper's factor by our gains at equal mean speed and at equal power. */
static void explain_part(const vds_vehicle_spec *veh, vds_study *s)
{
    vds_study_explain *e = &s->explain;
    e->K = (double)veh->model.n / veh->model.u_fd;
    e->eta_cap_mean = vds_fair_eta_cap_mean(veh, &s->course.terrain, e->K);
    e->eta_open_mean = s->course.stats[VDS_DRIVELINE_OPEN].eta_mean;
    e->cap_gain_over_open_percent = 100.0 * (e->eta_cap_mean / e->eta_open_mean - 1.0);
    const double paper_open = vds_paper(VDS_PAPER_T3_ETA_OPEN);
    e->cap_gain_over_paper_percent = 100.0 * (e->eta_cap_mean / paper_open - 1.0);
    e->paper_factor = vds_paper(VDS_PAPER_T3_ETA_VDS) / paper_open;
    const vds_study_norm *ms = vds_study_norm_of(s, VDS_NORM_MEAN_SPEED);
    const vds_study_norm *pw = vds_study_norm_of(s, VDS_NORM_POWER);
    e->mean_speed = vds_fair_split_factor(e->paper_factor,
                                          ms ? ms->result.over_open.gain_percent : NAN);
    e->power = vds_fair_split_factor(e->paper_factor, pw ? pw->result.over_open.gain_percent : NAN);
}

/* Monte Carlo of the gains over seeds seed .. seed + runs - 1. */
static vds_status monte_carlo_part(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                                   const vds_study_progress *p, vds_study *s)
{
    if (s->config.runs <= 1)
        return VDS_OK;
    s->mc_runs = calloc(s->config.runs, sizeof s->mc_runs[0]);
    if (!s->mc_runs)
        return VDS_ERR_NOMEM;
    const vds_sim_config cfg = course_config(&s->config, s->config.norm);
    return vds_monte_carlo(veh, ter, &cfg, s->config.runs, s->config.threads, s->mc_runs, &s->mc,
                           p ? p->runs : NULL, p ? p->runs_ctx : NULL);
}

static void stage(const vds_study_progress *p, const char *what)
{
    if (p && p->stage)
        p->stage(what, p->stage_ctx);
}

vds_status vds_study_run(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                         const vds_study_config *cfg, const vds_study_progress *progress,
                         vds_study *out)
{
    if (!out)
        return VDS_ERR_INVALID;
    memset(out, 0, sizeof out[0]);
    if (!veh || !ter || !cfg)
        return VDS_ERR_INVALID;
    vds_sweep groups = vds_sweep_paper(veh, VDS_CASE_I);
    groups.group[0] = cfg->group[0];
    groups.group[1] = cfg->group[1];
    if (vds_sweep_check_groups(veh, &groups) != 0)
        return VDS_ERR_INVALID;
    if (cfg->norm != VDS_NORM_POWER && cfg->norm != VDS_NORM_MEAN_SPEED &&
        cfg->norm != VDS_NORM_RATIO_SUM)
        return VDS_ERR_CONFIG;
    out->config = *cfg;
    out->paper = cfg->compare_paper > 0 || (cfg->compare_paper < 0 && vds_is_paper_vehicle(veh));
    vds_warnings_init(&out->warnings);
    vds_check_vehicle(veh, NAN, &out->warnings);
    stage(progress, "sweeps of Table 1 (Figs. 2-6, Table 2)");
    vds_status st = sweeps_part(veh, out);
    if (st == VDS_OK) {
        stage(progress, "the course, every driveline (Figs. 8-13, Tables 3-4, Eq. 31)");
        st = course_part(veh, ter, out);
    }
    if (st == VDS_OK) {
        stage(progress, "every driveline under each normalization (the fair comparison)");
        st = norms_part(veh, ter, out);
    }
    if (st == VDS_OK) {
        explain_part(veh, out);
        st = monte_carlo_part(veh, ter, progress, out);
    }
    if (st == VDS_OK) { /* disabled: it only records its configuration */
        if (cfg->drive.enabled)
            stage(progress, "the time-domain vehicle, every driveline in each mode (vds drive)");
        vds_study_drive_config dc = cfg->drive;
        dc.seed = cfg->course.seed;
        dc.threads = cfg->threads;
        char err[VDS_ERRMSG_LEN];
        st = vds_study_drive_run(veh, ter, &dc, &out->drive, err);
    }
    if (st != VDS_OK) {
        vds_study_free(out);
        return st;
    }
    build_rows(out);
    return VDS_OK;
}

void vds_study_free(vds_study *s)
{
    if (!s)
        return;
    for (int k = 0; k < 3; ++k)
        vds_study_sweep_free(&s->sweeps[k]);
    vds_sim_result_free(&s->course);
    for (size_t k = 0; k < s->n_norms; ++k)
        vds_sim_result_free(&s->norms[k].result);
    free(s->mc_runs);
    s->mc_runs = NULL;
    s->n_norms = 0;
    vds_study_drive_free(&s->drive);
}
