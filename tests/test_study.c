/* The report's study as data (vds/study.h) and the paper's printed numbers (paper_reference.h):
 * every comparison row pairs the paper's value with the library's own computation of it. */
#include "test_util.h"

#include <gsl/gsl_errno.h>
#include <stdlib.h>

#include "vds/paper_reference.h"
#include "vds/study.h"
#include "vds/vehicle_file.h"

static vds_vehicle_spec veh;
static vds_terrain_spec ter;
static vds_study study;

static int setup(void **state)
{
    (void)state;
    gsl_set_error_handler_off();
    if (vds_vehicle_preset("paper-4x4", &veh) != VDS_OK || vds_terrain_preset("nsl", &ter) != 0)
        return -1;
    vds_study_config cfg = vds_study_config_default();
    cfg.course.distance_m = 20.0;
    cfg.runs = 3;
    cfg.threads = 2;
    cfg.points = 101;
    cfg.drive.distance_m = 8.0;
    cfg.drive.seed = 77; /* the study drives on its course's seed */
    return vds_study_run(&veh, &ter, &cfg, NULL, &study) == VDS_OK ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    vds_study_free(&study);
    return 0;
}

static void the_paper_table_is_complete_and_consistent(void **state)
{
    (void)state;
    for (int k = 0; k < VDS_PAPER_N; ++k) {
        const vds_paper_value *p = vds_paper_entry((vds_paper_id)k);
        assert_non_null(p);
        assert_int_equal(p->id, k); /* indexed by its id */
        assert_true(p->quantity && p->quantity[0] && p->source && p->source[0]);
        /* a printed value has no more digits than printed */
        const double scale = pow(10.0, p->decimals);
        assert_close(round(p->value * scale) / scale, p->value, 1e-12 * fabs(p->value));
        assert_true(p->value > 0.0);
    }
    assert_null(vds_paper_entry(VDS_PAPER_N));
    assert_true(isnan(vds_paper(VDS_PAPER_N)));
    /* Tables 3 and 4 agree with V_a*: V_x = eta V_a* for both drivelines, within what rounding
     * to the printed 4 decimals allows (half a unit of each of V_x, eta and V_a*) */
    const double V = vds_paper(VDS_PAPER_V_A_STAR), h = 0.5e-4;
    const double etas[2] = {vds_paper(VDS_PAPER_T3_ETA_OPEN), vds_paper(VDS_PAPER_T3_ETA_VDS)};
    const double Vs[2] = {vds_paper(VDS_PAPER_T4_V_OPEN), vds_paper(VDS_PAPER_T4_V_VDS)};
    for (int k = 0; k < 2; ++k)
        assert_close(Vs[k] / etas[k], V, h + V * (h / Vs[k] + h / etas[k]));
    /* and both tables print the same gain, which is their ratio */
    assert_true(vds_paper(VDS_PAPER_T3_GAIN) == vds_paper(VDS_PAPER_T4_GAIN));
    assert_close(100.0 * (vds_paper(VDS_PAPER_T3_ETA_VDS) / vds_paper(VDS_PAPER_T3_ETA_OPEN) - 1.0),
                 vds_paper(VDS_PAPER_T3_GAIN), 0.005);
    /* Table 2: s_dv = 1 - eta_vmp (Eq. 22) */
    assert_close(vds_paper(VDS_PAPER_T2_S_DV_MIN), 1.0 - vds_paper(VDS_PAPER_T2_ETA_MAX), 1e-12);
}

/* ours of each row is the library's own result, reached another way here */
static void comparison_rows_pair_the_paper_with_the_library(void **state)
{
    (void)state;
    assert_int_equal(study.n_rows, 20);
    assert_int_equal(study.n_tables, 5);
    size_t next = 0;
    for (size_t t = 0; t < study.n_tables; ++t) { /* the tables partition the rows in order */
        assert_int_equal(study.tables[t].first, next);
        assert_true(study.tables[t].count > 0);
        next += study.tables[t].count;
    }
    assert_int_equal(next, study.n_rows);
    const vds_sweep sw = vds_sweep_paper(&veh, VDS_CASE_III);
    const vds_sweep_optimum o = vds_sweep_maximize(&veh, &sw, 101, 1e-10);
    const vds_sim_stats *open = &study.course.stats[VDS_DRIVELINE_OPEN];
    const vds_sim_stats *vds = &study.course.stats[VDS_DRIVELINE_VDS];
    const struct {
        vds_paper_id id;
        double ours;
    } want[] = {
        {VDS_PAPER_T2_ETA_MAX, o.eta_vmp}, {VDS_PAPER_T2_S_DV_MIN, o.s_dv},
        {VDS_PAPER_T2_U1, o.u1},           {VDS_PAPER_T2_U2, o.u2},
        {VDS_PAPER_T2_S1, o.s1},           {VDS_PAPER_T2_S2, o.s2},
        {VDS_PAPER_T3_ETA_VDS, vds->eta_mean}, {VDS_PAPER_T3_ETA_OPEN, open->eta_mean},
        {VDS_PAPER_T3_GAIN, study.course.gain_percent},
        {VDS_PAPER_T4_V_VDS, vds->V_mean}, {VDS_PAPER_T4_V_OPEN, open->V_mean},
        {VDS_PAPER_T4_GAIN, study.course.gain_V_percent},
        {VDS_PAPER_EQ31_DF_LR, vds->dF_LR_max_all_N}, {VDS_PAPER_EQ31_ALPHA, vds->alpha_max_deg},
    };
    for (size_t k = 0; k < sizeof want / sizeof want[0]; ++k) {
        int found = 0;
        for (size_t r = 0; r < study.n_rows; ++r)
            if (study.rows[r].paper->id == want[k].id) {
                assert_true(study.rows[r].ours == want[k].ours);
                found = 1;
            }
        assert_true(found);
    }
    /* the Table 2 row on its grid of 101 points is the paper's printed optimum */
    assert_close(round(study.values.eta_max * 1000.0) / 1000.0, vds_paper(VDS_PAPER_T2_ETA_MAX), 1e-12);
    assert_close(round(study.values.u1_mo * 1000.0) / 1000.0, vds_paper(VDS_PAPER_T2_U1), 1e-12);
    /* V_x = eta V_a* on the course, the vehicle's V_a* being the paper's */
    assert_close(study.values.V_a_star_m_s, vds_paper(VDS_PAPER_V_A_STAR), 1e-9);
    assert_close(vds->V_mean, vds->eta_mean * study.values.V_a_star_m_s, 1e-9);
}

static void zero_force_boundaries_and_eta_between_them(void **state)
{
    (void)state;
    const vds_study_values *v = &study.values;
    const double u_fd = veh.model.u_fd;
    const double front_I[4] = {v->zero_I_front, v->zero_I_front, u_fd, u_fd};
    vds_state st;
    assert_int_equal(vds_evaluate(&veh.model, front_I, NULL, &st), VDS_OK);
    assert_close(st.F_x_N[0] + st.F_x_N[1], 0.0, 1e-5); /* the front axle's force is zero */
    const double eta_front = st.eta_vmp;
    const double rear_I[4] = {v->zero_I_rear, v->zero_I_rear, u_fd, u_fd};
    assert_int_equal(vds_evaluate(&veh.model, rear_I, NULL, &st), VDS_OK);
    assert_close(st.F_x_N[2] + st.F_x_N[3], 0.0, 1e-5);
    assert_close(v->increase_I_percent, 100.0 * (st.eta_vmp / eta_front - 1.0), 1e-9);
    const double rear_II[4] = {u_fd, u_fd, v->zero_II_rear, v->zero_II_rear};
    assert_int_equal(vds_evaluate(&veh.model, rear_II, NULL, &st), VDS_OK);
    assert_close(st.F_x_N[2] + st.F_x_N[3], 0.0, 1e-5);
    /* to the paper's printed digits */
    assert_close(round(v->zero_I_front * 100.0) / 100.0, vds_paper(VDS_PAPER_ZERO_I_FRONT), 1e-12);
    assert_close(round(v->zero_II_front * 100.0) / 100.0, vds_paper(VDS_PAPER_ZERO_II_FRONT), 1e-12);
}

static void sweep_grid_rows_are_the_model(void **state)
{
    (void)state;
    const vds_study_sweep *s = &study.sweeps[2];
    assert_int_equal(s->points, 101);
    assert_close(s->rows[0].p, s->sweep.p_min, 1e-15);
    assert_close(s->rows[100].p, s->sweep.p_max, 1e-12);
    for (int k = 0; k < s->points; k += 10) {
        const vds_sweep_row *r = &s->rows[k];
        assert_close(r->u1 + r->u2, s->sweep.ratio_sum, 1e-12);
        vds_state st;
        assert_int_equal(vds_sweep_evaluate(&veh, &s->sweep, r->p, &st), r->status);
        if (r->status == VDS_OK) {
            assert_true(r->eta_vmp == st.eta_vmp);
            assert_close(r->s_dv, 1.0 - r->eta_vmp, 1e-12);
        } else {
            assert_true(isnan(r->eta_vmp) && isnan(r->axle[0].F_x_N));
        }
    }
    /* bad arguments */
    vds_study_sweep bad;
    assert_int_equal(vds_study_sweep_run(&veh, VDS_CASE_I, 2, 1e-10, &bad), VDS_ERR_INVALID);
    assert_int_equal(vds_study_sweep_run(NULL, VDS_CASE_I, 11, 1e-10, &bad), VDS_ERR_INVALID);
}

static void normalizations_and_the_paper_scale(void **state)
{
    (void)state;
    assert_true(study.paper); /* the preset is the paper's vehicle */
    assert_int_equal(study.n_norms, VDS_STUDY_N_NORMS);
    const double n = (double)veh.model.n, u_fd = veh.model.u_fd;
    assert_int_equal(study.norms[0].norm, VDS_NORM_POWER);
    assert_true(isnan(study.norms[0].target));
    assert_close(study.norms[1].target, n / u_fd, 1e-12);
    assert_close(study.norms[2].target, n * u_fd, 1e-12);
    assert_true(vds_study_norm_of(&study, VDS_NORM_MEAN_SPEED) == &study.norms[1]);
    /* the power row is the course's VDS (the study's default budget), run again without the
     * series: the same numbers, and every driveline is there for the three gains */
    assert_int_equal(study.config.norm, VDS_NORM_POWER);
    for (int d = 0; d < VDS_N_DRIVELINES; ++d)
        assert_true(study.norms[0].result.stats[d].eta_mean == study.course.stats[d].eta_mean ||
                    (isnan(study.norms[0].result.stats[d].eta_mean) &&
                     isnan(study.course.stats[d].eta_mean)));
    assert_true(study.norms[0].result.over_locked.gain_percent ==
                study.course.over_locked.gain_percent);
    for (size_t k = 0; k < study.n_norms; ++k) {
        const vds_sim_result *r = &study.norms[k].result;
        assert_true(r->over_open.steps > 0 && r->over_locked.steps > 0 &&
                    r->over_equal_slip.steps > 0);
        assert_close(r->over_locked.gain_percent,
                     100.0 * (r->over_locked.eta / r->over_locked.eta_base - 1.0), 1e-9);
    }
    /* eta scales as 1/U: at the paper's scale the VDS mean is the paper's (to the budget
     * solve's precision; no bound is active on this course) */
    assert_close(study.norms[3].result.stats[VDS_DRIVELINE_VDS].eta_mean,
                 vds_paper(VDS_PAPER_T3_ETA_VDS), 2e-3);
    assert_string_equal(study.norms[3].key, "ratio-sum-paper-scale");
}

static void monte_carlo_runs_are_the_seeds(void **state)
{
    (void)state;
    assert_non_null(study.mc_runs);
    assert_int_equal(study.mc.runs, 3);
    double mean = 0.0;
    for (size_t k = 0; k < 3; ++k) {
        assert_int_equal(study.mc_runs[k].config.seed, 1 + k);
        mean += study.mc_runs[k].over_locked.gain_percent / 3.0;
    }
    assert_close(study.mc.gain_over_locked.mean, mean, 1e-12);
    assert_int_equal(study.mc_runs[0].config.norm, VDS_NORM_POWER);
    /* the first run is the course itself */
    assert_true(study.mc_runs[0].stats[VDS_DRIVELINE_OPEN].eta_mean ==
                study.course.stats[VDS_DRIVELINE_OPEN].eta_mean);
}

/* The paper's +16.61 % explained: the cap from the course's own radii, the split by our gains,
 * the readings of the Case I/II increases at the etas of the boundaries. */
static void the_explanation_follows_from_its_formulas(void **state)
{
    (void)state;
    const vds_study_explain *e = &study.explain;
    const vds_terrain *t = &study.course.terrain;
    const double V_a_star = veh.model.omega0_rad_s * vds_rolling_radius_base(&veh.model);
    double sum = 0.0;
    for (size_t j = 0; j < t->n_points; ++j) {
        double inv = 0.0;
        for (size_t i = 0; i < veh.model.n; ++i)
            inv += 1.0 / (veh.model.wheel[i].r0_m * t->r_factor[i * t->n_points + j]);
        sum += e->K * veh.model.omega0_rad_s / inv / V_a_star;
    }
    assert_close(e->K, 4.0 / veh.model.u_fd, 1e-15);
    assert_close(e->eta_cap_mean, sum / (double)t->n_points, 1e-14);
    /* the VDS at equal mean wheel speed stays below the cap on this course */
    const vds_study_norm *ms = vds_study_norm_of(&study, VDS_NORM_MEAN_SPEED);
    assert_non_null(ms);
    assert_true(ms->result.stats[VDS_DRIVELINE_VDS].eta_max <= e->eta_cap_mean * 1.02);
    assert_true(ms->result.stats[VDS_DRIVELINE_VDS].eta_mean < e->eta_cap_mean);
    assert_close(e->cap_gain_over_open_percent,
                 100.0 * (e->eta_cap_mean / study.course.stats[VDS_DRIVELINE_OPEN].eta_mean - 1.0),
                 1e-12);
    assert_close(e->cap_gain_over_paper_percent,
                 100.0 * (e->eta_cap_mean / vds_paper(VDS_PAPER_T3_ETA_OPEN) - 1.0), 1e-12);
    /* the paper's factor = (1 + our gain at the budget) x what remains */
    const double factor = vds_paper(VDS_PAPER_T3_ETA_VDS) / vds_paper(VDS_PAPER_T3_ETA_OPEN);
    assert_close(e->paper_factor, factor, 1e-15);
    assert_close(e->mean_speed.redistribution, 1.0 + ms->result.over_open.gain_percent / 100.0,
                 1e-15);
    assert_close(e->mean_speed.redistribution * e->mean_speed.remaining, factor, 1e-14);
    const vds_study_norm *pw = vds_study_norm_of(&study, VDS_NORM_POWER);
    assert_close(e->power.redistribution, 1.0 + pw->result.over_open.gain_percent / 100.0, 1e-15);
    /* the readings: etas at the zero-force ratios, evaluated here */
    const double u_fd = veh.model.u_fd;
    const double I_from[4] = {study.values.zero_I_front, study.values.zero_I_front, u_fd, u_fd};
    const double II_to[4] = {u_fd, u_fd, study.values.zero_II_front, study.values.zero_II_front};
    const double base[4] = {u_fd, u_fd, u_fd, u_fd};
    vds_state st;
    assert_int_equal(vds_evaluate(&veh.model, I_from, NULL, &st), VDS_OK);
    assert_close(e->eta_I_from, st.eta_vmp, 1e-15);
    assert_int_equal(vds_evaluate(&veh.model, II_to, NULL, &st), VDS_OK);
    assert_close(e->eta_II_to, st.eta_vmp, 1e-15);
    assert_int_equal(vds_evaluate(&veh.model, base, NULL, &st), VDS_OK);
    assert_close(e->eta_base, st.eta_vmp, 1e-15);
    assert_close(e->case_II.relative_to_base,
                 100.0 * (e->eta_II_to - e->eta_II_from) / e->eta_base, 1e-12);
    assert_close(e->case_I.relative_to_start, study.values.increase_I_percent, 0.0);
    /* the paper's Case II figure reads as the increase relative to the base driveline */
    assert_true(fabs(e->case_II.relative_to_base - vds_paper(VDS_PAPER_INCREASE_II)) <
                fabs(e->case_II.relative_to_start - vds_paper(VDS_PAPER_INCREASE_II)));
    /* the study's own budgets exploit nothing: no warnings for the paper's vehicle */
    assert_int_equal(study.warnings.n, 0);
}

/* Another vehicle: no paper rows or scale, the sweeps' groups as asked, its warnings. */
static void a_vehicle_of_ones_own(void **state)
{
    (void)state;
    char path[512], err[VDS_ERRMSG_LEN];
    snprintf(path, sizeof path, "%s/data/example-8x8.json", VDS_SOURCE_DIR);
    vds_vehicle_spec v;
    assert_int_equal(vds_vehicle_read_file(path, &v, err), VDS_OK);
    vds_study_config cfg = vds_study_config_default();
    cfg.course.distance_m = 5.0;
    cfg.runs = 1;
    cfg.points = 41;
    cfg.group[0] = 3u; /* axles 1, 2 as u_1 */
    cfg.group[1] = 12u; /* axles 3, 4 as u_2 */
    cfg.drive.enabled = 0;
    vds_study s;
    assert_int_equal(vds_study_run(&v, &ter, &cfg, NULL, &s), VDS_OK);
    assert_false(s.paper);
    assert_int_equal(s.n_norms, VDS_STUDY_N_NORMS - 1);
    assert_null(s.mc_runs);
    for (int k = 0; k < 3; ++k) {
        assert_int_equal(s.sweeps[k].sweep.group[0], 3u);
        assert_int_equal(s.sweeps[k].held, 0u);
        assert_int_equal(s.sweeps[k].n_axles, 4);
    }
    /* a grid row is the model with u_1 on axles 1-2 and u_2 on axles 3-4 */
    const vds_sweep_row *row = &s.sweeps[2].rows[10];
    double u[8];
    for (int i = 0; i < 8; ++i)
        u[i] = i < 4 ? row->u1 : row->u2;
    vds_state st;
    assert_int_equal(vds_evaluate(&v.model, u, NULL, &st), row->status);
    assert_close(row->eta_vmp, st.eta_vmp, 0.0);
    assert_close(row->group[1].F_x_N, st.F_x_N[4] + st.F_x_N[5] + st.F_x_N[6] + st.F_x_N[7], 1e-9);
    assert_close(row->axle[2].F_x_N, st.F_x_N[4] + st.F_x_N[5], 1e-9);
    assert_close(row->u_axle[3], row->u2, 0.0);
    vds_study_free(&s);
    cfg.compare_paper = 1; /* asked for: the paper's rows and scale all the same */
    cfg.group[0] = 1u;
    cfg.group[1] = 2u;
    assert_int_equal(vds_study_run(&v, &ter, &cfg, NULL, &s), VDS_OK);
    assert_true(s.paper);
    assert_int_equal(s.n_norms, VDS_STUDY_N_NORMS);
    assert_int_equal(s.sweeps[0].held, 12u); /* axles 3, 4 keep u_fd */
    vds_study_free(&s);
    v.mass_kg = 32.0; /* tonnes: a warning in the study */
    assert_int_equal(vds_study_run(&v, &ter, &cfg, NULL, &s), VDS_OK);
    assert_true(vds_warnings_has(&s.warnings, "units_mass_t"));
    vds_study_free(&s);
    cfg.norm = VDS_NORM_NONE;
    assert_int_equal(vds_study_run(&v, &ter, &cfg, NULL, &s), VDS_ERR_CONFIG);
}

/* The study's time-domain part is vds_study_drive_run on the course's seed and the study's
 * threads (test_study_drive.c checks that part against vds drive's runs). */
static void the_study_drives_in_time(void **state)
{
    (void)state;
    const vds_study_drive *d = &study.drive;
    assert_true(d->available);
    assert_int_equal(d->config.seed, study.config.course.seed);
    assert_int_equal(d->config.seed, 1ul);
    assert_int_equal(d->config.threads, 2);
    assert_int_equal(d->n_places, 2); /* no terrain of its own asked for */
    vds_study_drive_config c = vds_study_drive_config_default();
    c.distance_m = 8.0;
    c.seed = 1;
    vds_study_drive again;
    char err[VDS_ERRMSG_LEN];
    assert_int_equal(vds_study_drive_run(&veh, NULL, &c, &again, err), VDS_OK);
    const int k = vds_driveline_index("vds");
    assert_true(k >= 0);
    for (size_t p = 0; p < 2; ++p)
        for (size_t m = 0; m < VDS_STUDY_DRIVE_N_MODES; ++m) {
            const vds_drive_metrics *a = &d->place[p].mode[m].metrics[k];
            const vds_drive_metrics *b = &again.place[p].mode[m].metrics[k];
            assert_close(a->V_mean_m_s, b->V_mean_m_s, 0.0);
            assert_close(a->energy_Wh_per_km, b->energy_Wh_per_km, 0.0);
        }
    vds_study_drive_free(&again);
    vds_study s; /* disabled: recorded, not run */
    vds_study_config cfg = vds_study_config_default();
    cfg.course.distance_m = 3.0;
    cfg.runs = 1;
    cfg.points = 21;
    cfg.drive.enabled = 0;
    assert_int_equal(vds_study_run(&veh, &ter, &cfg, NULL, &s), VDS_OK);
    assert_false(s.drive.config.enabled);
    assert_false(s.drive.available);
    vds_study_free(&s);
}

static void invalid_studies_are_refused(void **state)
{
    (void)state;
    vds_study s;
    const vds_study_config cfg = vds_study_config_default();
    assert_int_equal(vds_study_run(NULL, &ter, &cfg, NULL, &s), VDS_ERR_INVALID);
    assert_int_equal(vds_study_run(&veh, &ter, &cfg, NULL, NULL), VDS_ERR_INVALID);
    vds_vehicle_spec one_axle = veh;
    for (size_t i = 0; i < one_axle.model.n; ++i)
        one_axle.info[i].axle = 1;
    assert_int_equal(vds_study_run(&one_axle, &ter, &cfg, NULL, &s), VDS_ERR_INVALID);
    vds_study_free(&s); /* safe after a failure */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(the_paper_table_is_complete_and_consistent),
        cmocka_unit_test(comparison_rows_pair_the_paper_with_the_library),
        cmocka_unit_test(zero_force_boundaries_and_eta_between_them),
        cmocka_unit_test(sweep_grid_rows_are_the_model),
        cmocka_unit_test(normalizations_and_the_paper_scale),
        cmocka_unit_test(monte_carlo_runs_are_the_seeds),
        cmocka_unit_test(the_explanation_follows_from_its_formulas),
        cmocka_unit_test(a_vehicle_of_ones_own),
        cmocka_unit_test(the_study_drives_in_time),
        cmocka_unit_test(invalid_studies_are_refused),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
