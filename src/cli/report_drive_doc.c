/* The report's time-domain section (study_drive.h laid out, report_doc.h): what was run, a
 * table of every driveline per place and mode, the vds driveline's estimator, the figures, and
 * the summary's bullet. Every statement is decided from the numbers. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli_out.h"
#include "report_doc.h"
#include "report_drive_figures.h"
#include "vds/study_drive.h"

/* A named extra of a run (the vds driveline's estimator figures); NAN if it has none. */
static double extra(const vds_drive_metrics *m, const char *name)
{
    for (size_t k = 0; k < m->n_extras && k < VDS_DRIVE_MAX_EXTRAS; ++k)
        if (strcmp(m->extra[k].name, name) == 0)
            return m->extra[k].value;
    return NAN;
}

/* What the mode compares: 1 energy per km (speed held), 0 speed. */
static int compares_energy(vds_drive_mode mode) { return mode == VDS_DRIVE_SPEED; }

/* 100 (x / ref - 1) of the quantity the mode compares; NAN unless both runs are usable. */
static double vs_reference(const vds_drive_metrics *x, const vds_drive_metrics *ref,
                           vds_drive_mode mode)
{
    if (!ref || x->status != VDS_OK || ref->status != VDS_OK)
        return NAN;
    const double a = compares_energy(mode) ? x->energy_Wh_per_km : x->V_mean_m_s;
    const double b = compares_energy(mode) ? ref->energy_Wh_per_km : ref->V_mean_m_s;
    return isfinite(a) && b > 0.0 ? 100.0 * (a / b - 1.0) : NAN;
}

static const char *mode_phrase(const vds_drive_config *k, char *buf, size_t cap)
{
    switch (k->mode) {
    case VDS_DRIVE_SPEED: snprintf(buf, cap, "at %s m/s", cli_general(k->speed_m_s, 6).s); break;
    case VDS_DRIVE_POWER: snprintf(buf, cap, "at %s W", cli_general(k->power_W, 6).s); break;
    default: snprintf(buf, cap, "at fixed omega_0"); break;
    }
    return buf;
}

/* "h_cg_m 1.1, yaw_inertia_kg_m2 14000 (reference value), ..." */
static void dynamics_text(const vds_study_drive *x, char *buf, size_t cap)
{
    const vds_dynamics *y = &x->vehicle.dynamics;
    const double v[VDS_STUDY_DRIVE_N_DYNAMICS] = {
        y->h_cg_m, y->yaw_inertia_kg_m2, y->wheel_inertia_kg_m2, y->sigma_x_m, y->sigma_y_m,
        y->motor_time_constant_s, y->torque_bias_ratio};
    buf[0] = '\0';
    for (size_t k = 0; k < VDS_STUDY_DRIVE_N_DYNAMICS; ++k) {
        const size_t len = strlen(buf);
        snprintf(buf + len, cap - len, "%s%s %s%s", k ? ", " : "", vds_study_drive_dynamics_field(k),
                 cli_general(v[k], 6).s, (x->filled >> k) & 1u ? " (reference value)" : "");
    }
}

/* The motor limits in words. */
static void motors_text(const vds_study_drive *x, char *buf, size_t cap)
{
    const vds_vehicle_spec *v = &x->vehicle;
    if (!x->motor_limited) {
        snprintf(buf, cap, "none: every motor delivers the torque asked at any speed and power, as "
                           "in the paper's study (a vehicle file gives limits per wheel: "
                           "docs/vehicle-file.md)");
        return;
    }
    int same = 1;
    for (size_t i = 1; i < v->model.n; ++i)
        same &= v->info[i].T_max_N_m == v->info[0].T_max_N_m &&
                v->info[i].omega_max_rad_s == v->info[0].omega_max_rad_s &&
                v->info[i].P_max_W == v->info[0].P_max_W;
    const char *const central = "; open, locked, lsd and tcs have one central motor with the "
                                "wheels' torque and power limits summed";
    if (same) {
        const double lim[3] = {v->info[0].T_max_N_m, v->info[0].omega_max_rad_s, v->info[0].P_max_W};
        char w[3][48];
        for (int k = 0; k < 3; ++k)
            snprintf(w[k], sizeof w[k], "%s", isfinite(lim[k]) ? cli_general(lim[k], 6).s : "none");
        snprintf(buf, cap, "the vehicle's, on every wheel: torque %s N m, speed %s rad/s, power %s "
                           "W%s", w[0], w[1], w[2], central);
    }
    else
        snprintf(buf, cap, "the vehicle's, per wheel (vehicle file)%s", central);
}

static void intro(rep_doc *d, const vds_study_drive *x)
{
    const vds_study_drive_config *c = &x->config;
    char dyn[600], mot[400];
    dynamics_text(x, dyn, sizeof dyn);
    motors_text(x, mot, sizeof mot);
    rep_add(d, REP_PARA,
            "The vehicle %s driven in time (docs/dynamics.md: a planar body, wheel spin, relaxed "
            "tyre slips with Eq. 25 under combined slip, load transfer, motors with lag and limits, "
            "a driver steering along the course): every driveline of vds drive on the same terrain "
            "realization (seed %lu), %s m along each course, plant step %s s, series every %s s; "
            "no steady states on uniform soil (vds drive gives them). Places: the nsl terrain on a "
            "straight and on a circle of %s m (a left turn, where fixed ratios fight the "
            "geometry)%s.",
            x->vehicle.name, c->seed, cli_general(c->distance_m, 6).s, cli_general(c->dt_s, 6).s,
            cli_general(c->series_every_s, 6).s, cli_general(c->circle_radius_m, 6).s,
            c->own_terrain ? ", and the report's terrain on the same two courses" : "");
    rep_add(d, REP_PARA, "The vehicle as driven: its geometry, dynamics %s%s. Motor limits: %s.",
            dyn, x->filled ? " (a reference value of docs/dynamics.md where the vehicle gives "
                             "none, as vds drive --reference-dynamics)" : "", mot);
    size_t n;
    const vds_driveline *const *all = vds_drivelines(&n);
    const double latency_ms = 1e3 * x->place[0].mode[0].config.params.latency_s;
    for (size_t k = 0; k < n && k < x->n_drivelines; ++k) {
        if (strcmp(all[k]->name, "vds") == 0)
            rep_add(d, REP_BULLET, "%s: %s (%s ms): the VDS on estimated inputs", all[k]->name,
                    all[k]->summary, cli_general(latency_ms, 6).s);
        else
            rep_add(d, REP_BULLET, "%s: %s", all[k]->name, all[k]->summary);
    }
    rep_add(d, REP_PARA,
            "Modes, each table saying what it holds equal: fixed-omega0 (the paper's setting; "
            "compare speed), speed (a driver holds %s m/s; compare energy per km and slip loss), "
            "power (the motors' total power held at %s W; compare speed). Columns: V_mean is the "
            "distance over the time; eta mean V_mean / V_a* (V_a* = %s m/s); energy the net motor "
            "energy per km; slip loss the time mean of sum F_x (V_t - v_l); circulating the power "
            "flowing back into the driveline through braking wheels while the others drive; "
            "stuck the episodes below 0.1 m/s for more than 2 s; path the RMS offset of the rear "
            "reference point from the course; vs locked the change against locked ratios on the "
            "same place in the same mode, of V_mean at fixed omega_0 and at equal power and of "
            "the energy per km at equal speed; balance the energy balance's relative error "
            "(motor energy against kinetic energy, resistance, slip, lateral, brake and "
            "differential losses). Every number of these tables is in report.json (time_domain) "
            "and drive-drivelines.csv.",
            cli_general(c->speed_m_s, 6).s, cli_general(c->power_W, 6).s,
            cli_fixed(x->V_a_star_m_s, 4).s);
}

/* "completed" of a run. */
static void completed_cell(rep_table *t, size_t j, const vds_drive_metrics *m)
{
    if (m->status != VDS_OK)
        rep_cell(t, j, 1, "no: %s", vds_status_word(m->status));
    else if (m->completed)
        rep_cell(t, j, 1, "yes");
    else
        rep_cell(t, j, 1, "no (%s)", m->ended_stuck ? "stuck" : "time limit");
}

static void mode_table(rep_doc *d, const vds_study_drive *x, const vds_study_drive_place *pl,
                       const vds_study_drive_mode *md)
{
    static const char *const head[] = {"driveline", "completed", "V_mean [m/s]", "eta mean",
                                       "energy [Wh/km]", "slip loss [W]", "circulating [W]",
                                       "stuck events", "path RMS [m]", "vs locked [%]",
                                       "balance error"};
    char title[200];
    snprintf(title, sizeof title, "Terrain %s, %s: mode %s", pl->terrain, pl->course,
             vds_drive_mode_name(md->config.mode));
    rep_table *t = rep_new_table(d, title, 11, head);
    snprintf(t->intro, REP_TEXT, "What it holds equal: %s. vs locked: %s.", md->holds_equal,
             compares_energy(md->config.mode) ? "the change of the energy per km"
                                              : "the change of V_mean");
    size_t n;
    const vds_driveline *const *all = vds_drivelines(&n);
    const int locked = vds_driveline_index("locked");
    const vds_drive_metrics *ref = locked >= 0 ? &md->metrics[locked] : NULL;
    for (size_t k = 0; k < n && k < x->n_drivelines && t->n_rows < REP_MAX_ROWS; ++k) {
        const vds_drive_metrics *m = &md->metrics[k];
        const size_t j = t->n_rows++;
        const int ok = m->status == VDS_OK;
        rep_cell(t, j, 0, "%s", all[k]->name);
        completed_cell(t, j, m);
        rep_cell(t, j, 2, "%s", cli_fixed(ok ? m->V_mean_m_s : NAN, 4).s);
        rep_cell(t, j, 3, "%s", cli_fixed(ok ? m->eta_mean : NAN, 4).s);
        rep_cell(t, j, 4, "%s", cli_fixed(ok ? m->energy_Wh_per_km : NAN, 1).s);
        rep_cell(t, j, 5, "%s", cli_fixed(ok ? m->slip_power_loss_mean_W : NAN, 0).s);
        rep_cell(t, j, 6, "%s", cli_fixed(ok ? m->circulating_power_mean_W : NAN, 0).s);
        if (ok)
            rep_cell(t, j, 7, "%zu", m->stuck_events);
        else
            rep_cell(t, j, 7, "n/a");
        rep_cell(t, j, 8, "%s", cli_fixed(ok ? m->path_rms_m : NAN, 3).s);
        if ((int)k == locked)
            rep_cell(t, j, 9, "reference");
        else
            rep_cell(t, j, 9, "%s", cli_signed(vs_reference(m, ref, md->config.mode), 2).s);
        rep_cell(t, j, 10, "%s", cli_general(ok ? m->energy_balance_error : NAN, 2).s);
        if (md->message[k][0] && t->n_notes < REP_MAX_ROWS)
            snprintf(t->note[t->n_notes++], REP_TEXT, "%s: %s", all[k]->name, md->message[k]);
    }
}

/* The vds driveline's estimator figures, one row per mode. */
static void estimator_table(rep_doc *d, const vds_study_drive *x, const vds_study_drive_place *pl)
{
    const int k = vds_driveline_index("vds");
    if (k < 0 || (size_t)k >= x->n_drivelines)
        return;
    static const char *const head[] = {"mode", "mu RMS error", "mu RMS error vs smoothed",
                                       "r0 RMS error [%]", "speed RMS error [m/s]",
                                       "identifiable [%]", "controller updates",
                                       "held updates"};
    char title[200];
    snprintf(title, sizeof title, "Terrain %s, %s: the vds driveline's estimator", pl->terrain,
             pl->course);
    rep_table *t = rep_new_table(d, title, 8, head);
    snprintf(t->intro, REP_TEXT,
             "The VDS on estimated inputs (docs/estimation.md): the error of its peak friction "
             "estimate against the true mu under each wheel at every sample, and against the "
             "truth smoothed over the estimator's memory (nsl changes faster than an estimator "
             "with a memory of a second can follow); of the rolling radius (relative) and of the "
             "ground speed; the share of samples where the traction parameters were "
             "identifiable; the controller's updates and those whose input it refused or could "
             "not solve (the commands in force kept).");
    for (size_t m = 0; m < VDS_STUDY_DRIVE_N_MODES; ++m) {
        const vds_drive_metrics *e = &pl->mode[m].metrics[k];
        const int ok = e->status == VDS_OK;
        const size_t j = t->n_rows++;
        rep_cell(t, j, 0, "%s", vds_drive_mode_name(pl->mode[m].config.mode));
        rep_cell(t, j, 1, "%s", cli_fixed(ok ? extra(e, "estimator_mu_rms_error") : NAN, 4).s);
        rep_cell(t, j, 2, "%s",
                 cli_fixed(ok ? extra(e, "estimator_mu_rms_error_vs_smoothed") : NAN, 4).s);
        rep_cell(t, j, 3, "%s",
                 cli_fixed(ok ? 100.0 * extra(e, "estimator_r0_rms_error_rel") : NAN, 3).s);
        rep_cell(t, j, 4, "%s", cli_fixed(ok ? extra(e, "estimator_speed_rms_error_m_s") : NAN, 4).s);
        rep_cell(t, j, 5, "%s",
                 cli_fixed(ok ? 100.0 * extra(e, "estimator_identifiable_fraction") : NAN, 1).s);
        rep_cell(t, j, 6, "%s", cli_fixed(ok ? extra(e, "controller_updates") : NAN, 0).s);
        rep_cell(t, j, 7, "%s", cli_fixed(ok ? extra(e, "controller_held_updates") : NAN, 0).s);
    }
}

void rep_drive_section(rep_doc *d, const vds_study *s)
{
    const vds_study_drive *x = &s->drive;
    rep_add(d, REP_H2, "The time-domain vehicle: every driveline in time (vds drive)");
    if (!x->config.enabled) {
        rep_add(d, REP_PARA, "Not run (--no-drive).");
        return;
    }
    if (!x->available) {
        rep_add(d, REP_PARA, "Not run: %s. (Dynamics the vehicle lacks would get the reference "
                             "values of docs/dynamics.md; its geometry cannot.)", x->why);
        return;
    }
    intro(d, x);
    size_t figure = 0;
    for (size_t p = 0; p < x->n_places; ++p) {
        const vds_study_drive_place *pl = &x->place[p];
        rep_add(d, REP_H3, "Terrain %s, %s, %s m%s", pl->terrain, pl->course,
                cli_general(x->config.distance_m, 6).s, pl->own_terrain ? " (the report's terrain)" : "");
        for (size_t m = 0; m < VDS_STUDY_DRIVE_N_MODES; ++m)
            mode_table(d, x, pl, &pl->mode[m]);
        estimator_table(d, x, pl);
        for (size_t f = 0; f < report_drive_place_figure_count(pl); ++f, ++figure) {
            char name[128], title[200];
            if (report_drive_figure_info(x, figure, name, sizeof name, title, sizeof title) == 0)
                rep_add_figure(d, name, title);
        }
    }
}

void rep_drive_summary(rep_doc *d, const vds_study *s)
{
    const vds_study_drive *x = &s->drive;
    if (!x->config.enabled || !x->available) {
        rep_add(d, REP_BULLET, "Time domain: not run (%s).", x->config.enabled ? x->why : "--no-drive");
        return;
    }
    const int k = vds_driveline_index("vds"), locked = vds_driveline_index("locked");
    if (k < 0 || locked < 0)
        return;
    char text[REP_TEXT], stuck[600] = "";
    snprintf(text, sizeof text, "Time domain (vds drive, %s m of each course), the VDS on estimated "
                                "inputs (vds) against locked ratios:",
             cli_general(x->config.distance_m, 6).s);
    size_t n;
    const vds_driveline *const *all = vds_drivelines(&n);
    for (size_t p = 0; p < x->n_places; ++p) {
        const vds_study_drive_place *pl = &x->place[p];
        size_t len = strlen(text);
        snprintf(text + len, sizeof text - len, "%s on %s, %s:", p ? ";" : "", pl->terrain, pl->course);
        for (size_t m = 0; m < VDS_STUDY_DRIVE_N_MODES; ++m) {
            const vds_study_drive_mode *md = &pl->mode[m];
            const vds_drive_metrics *v = &md->metrics[k], *l = &md->metrics[locked];
            char at[64];
            len = strlen(text);
            snprintf(text + len, sizeof text - len, "%s %s %s %% %s", m ? "," : "",
                     compares_energy(md->config.mode) ? "energy per km" : "speed",
                     cli_signed(vs_reference(v, l, md->config.mode), 2).s,
                     mode_phrase(&md->config, at, sizeof at));
            for (size_t j = 0; j < n && j < x->n_drivelines; ++j) {
                const vds_drive_metrics *e = &md->metrics[j];
                if (e->status == VDS_OK && e->completed && e->stuck_events == 0)
                    continue;
                const size_t sl = strlen(stuck);
                snprintf(stuck + sl, sizeof stuck - sl, "%s%s (%s, %s, %s)", sl ? ", " : "",
                         all[j]->name, pl->key, vds_drive_mode_name(md->config.mode),
                         e->status != VDS_OK ? vds_status_word(e->status)
                         : !e->completed     ? "did not complete"
                                             : "stuck on the way");
            }
        }
    }
    const size_t len = strlen(text);
    if (stuck[0])
        snprintf(text + len, sizeof text - len, ". Stuck or short of the distance: %s.", stuck);
    else
        snprintf(text + len, sizeof text - len, ". Every driveline completed every course without "
                                                "getting stuck.");
    rep_add(d, REP_BULLET, "%s", text);
}
