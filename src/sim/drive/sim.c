/* One driveline on one course: set-up and the step (sim_impl.h). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim_impl.h"
#include "vds/model.h"

vds_status drive_operating_point(const vds_vehicle_spec *veh, const vds_drive_config *cfg,
                                 drive_op *op, char *err)
{
    memset(op, 0, sizeof *op);
    const vds_vehicle *m = &veh->model;
    double u[VDS_MAX_WHEELS];
    for (size_t i = 0; i < m->n; ++i)
        u[i] = m->u_fd;
    vds_state q;
    const vds_status st = vds_evaluate(m, u, NULL, &q);
    if (st != VDS_OK) {
        snprintf(err, VDS_ERRMSG_LEN, "vehicle %.63s: the locked driveline has no equilibrium on the "
                                      "nominal soil (%s): nowhere to start from", veh->name,
                 vds_status_message(st));
        return st;
    }
    op->omega0_nominal_rad_s = m->omega0_rad_s;
    op->V_nominal_m_s = q.V_x_m_s;
    for (size_t i = 0; i < m->n; ++i) {
        op->s[i] = q.s[i];
        op->T_N_m[i] = q.torque_N_m[i];
        op->P_nominal_W += q.power_W[i];
    }
    /* the slips of Eq. (26) do not depend on omega_0: speeds and power scale with it */
    double f = 1.0;
    if (cfg->mode == VDS_DRIVE_SPEED)
        f = cfg->speed_m_s / op->V_nominal_m_s;
    else if (cfg->mode == VDS_DRIVE_POWER)
        f = cfg->power_W / op->P_nominal_W;
    if (!(f > 0.0) || !isfinite(f)) {
        snprintf(err, VDS_ERRMSG_LEN, "vehicle %.63s: the locked driveline needs %.6g W at %.6g m/s "
                 "on the nominal soil: the %s mode has nothing to scale (F_sum_N %.6g)", veh->name,
                 op->P_nominal_W, op->V_nominal_m_s, vds_drive_mode_name(cfg->mode), m->F_sum_N);
        return VDS_ERR_CONFIG;
    }
    op->V_x_m_s = q.V_x_m_s * f;
    op->omega_wheel_rad_s = m->omega0_rad_s / m->u_fd * f;
    /* a start the motors cannot hold: wheels at or above a motor's speed limit get no torque */
    for (size_t i = 0; i < m->n; ++i)
        if (op->omega_wheel_rad_s >= veh->info[i].omega_max_rad_s) {
            snprintf(err, VDS_ERRMSG_LEN, "vehicle %.63s: the %s mode's operating point turns the "
                     "wheels at %.6g rad/s (V = %.6g m/s), at or above the speed limit omega_max = "
                     "%.6g rad/s of wheel %.31s's motor: the motors give no torque there "
                     "(omega_0 / u_fd, omega_0 = V_a* / r_a*: check V_a_star_m_s and the r0_m, or "
                     "lower the mode's target)", veh->name,
                     vds_drive_mode_name(cfg->mode), op->omega_wheel_rad_s, op->V_x_m_s,
                     veh->info[i].omega_max_rad_s, veh->info[i].name);
            return VDS_MOTOR_LIMITED;
        }
    if (!(op->V_x_m_s <= DRIVE_V_MODEL_MAX_M_S)) {
        snprintf(err, VDS_ERRMSG_LEN, "vehicle %.63s: the %s mode starts at %.6g m/s (the locked "
                 "driveline's equilibrium at the target), beyond the model's domain of %g m/s; "
                 "lower the mode's target (or V_a_star_m_s) or give the motors limits", veh->name,
                 vds_drive_mode_name(cfg->mode), op->V_x_m_s, DRIVE_V_MODEL_MAX_M_S);
        return VDS_ERR_CONFIG;
    }
    return VDS_OK;
}

double drive_sim_root_speed(const drive_sim *s)
{
    if (!s->layout.individual_motors)
        return vds_diff_tree_root_speed(&s->tree, s->st.omega_rad_s);
    double w = 0.0;
    for (size_t i = 0; i < s->plant.n; ++i)
        w += s->st.omega_rad_s[i];
    return w / (double)s->plant.n;
}

/* Contact point of wheel i in the course frame. */
static void contact_point(const drive_sim *s, size_t i, double cp, double sp, double *x, double *y)
{
    const double xb = s->plant.x_m[i], yb = s->plant.y_m[i];
    *x = s->st.X_m + xb * cp - yb * sp;
    *y = s->st.Y_m + xb * sp + yb * cp;
}

static void project_wheels(drive_sim *s)
{
    const double cp = cos(s->st.psi_rad), sp = sin(s->st.psi_rad);
    for (size_t i = 0; i < s->plant.n; ++i) {
        double x, y, off;
        contact_point(s, i, cp, sp, &x, &y);
        s->p[i] = vds_course_project(s->course, x, y, &s->hint[i], &off);
    }
}

static void project_reference(drive_sim *s)
{
    double x, y;
    vds_steering_reference_point(&s->plant, &s->st, &x, &y);
    s->s_ref = vds_course_project(s->course, x, y, &s->hint_ref, &s->offset);
}

/* The initial state: at the start of the course, the operating point's speeds and slips. */
static void initial_state(drive_sim *s, const drive_op *op)
{
    vds_plant_state *st = &s->st;
    memset(st, 0, sizeof *st);
    double kappa0;
    vds_course_at(s->course, 0.0, NULL, NULL, NULL, &kappa0);
    st->X_m = -s->plant.x_ref_m; /* rear reference point at the origin, heading along x */
    st->V_x_m_s = op->V_x_m_s;
    st->r_rad_s = op->V_x_m_s * kappa0;
    st->V_y_m_s = -st->r_rad_s * s->plant.x_ref_m; /* the rear reference point rolls straight */
    st->a_y_m_s2 = st->V_x_m_s * st->r_rad_s;
    vds_plant_steer(&s->plant, kappa0, st->delta_rad);
    for (size_t i = 0; i < s->plant.n; ++i) {
        st->omega_rad_s[i] = op->omega_wheel_rad_s;
        st->s[i] = op->s[i];
        st->R_z_N[i] = s->plant.R_z_static_N[i];
        vds_plant_contact_velocity(&s->plant, st, i, &st->v_l_m_s[i], &st->v_c_m_s[i]);
    }
}

static vds_status start_driveline(drive_sim *s, size_t k, unsigned long seed, const drive_op *op,
                                  char *err)
{
    size_t n_dl;
    const vds_driveline *const *all = vds_drivelines(&n_dl);
    if (k >= n_dl) {
        snprintf(err, VDS_ERRMSG_LEN, "no driveline %zu", k);
        return VDS_ERR_INVALID;
    }
    s->dl = all[k];
    s->dl_state = calloc(1, s->dl->state_size);
    if (!s->dl_state) {
        snprintf(err, VDS_ERRMSG_LEN, "out of memory");
        return VDS_ERR_NOMEM;
    }
    vds_drive_setup su;
    memset(&su, 0, sizeof su);
    su.veh = s->veh;
    su.plant = &s->plant;
    su.mode = s->cfg->mode;
    su.params = &s->cfg->params;
    su.dt_s = s->dt;
    /* a stream of its own for each driveline (sensors), from the run's seed */
    su.seed = (unsigned long)((uint64_t)seed * 0x9E3779B97F4A7C15ULL + k);
    for (size_t i = 0; i < s->plant.n; ++i)
        su.T_wheel0_N_m[i] = op->T_N_m[i];
    su.V0_m_s = op->V_x_m_s;
    vds_status st = s->dl->init(s->dl_state, &su, &s->layout, err);
    if (st != VDS_OK)
        return st;
    if (s->layout.individual_motors) {
        for (size_t i = 0; i < s->plant.n; ++i) {
            s->motor[i] = vds_motor_of_wheel(s->veh, i);
            s->T_motor[i] = op->T_N_m[i];
        }
    } else {
        if ((st = vds_diff_tree_build(s->veh, s->layout.torque_bias_ratio, &s->tree)) != VDS_OK) {
            snprintf(err, VDS_ERRMSG_LEN, "driveline %s: no differential tree for this vehicle",
                     s->dl->name);
            return st;
        }
        s->motor[0] = vds_motor_central(s->veh);
        for (size_t i = 0; i < s->plant.n; ++i)
            s->T_motor[0] += op->T_N_m[i];
    }
    return VDS_OK;
}

vds_status drive_sim_init(drive_sim *s, const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                          const vds_course *course, const vds_drive_config *cfg, size_t k,
                          unsigned long seed, const drive_op *op, char *err)
{
    memset(s, 0, sizeof *s);
    s->veh = veh;
    s->course = course;
    s->cfg = cfg;
    s->dt = cfg->dt_s;
    if (vds_plant_init(&s->plant, veh) != VDS_OK) {
        snprintf(err, VDS_ERRMSG_LEN, "vehicle %.63s: not usable by vds drive (geometry)", veh->name);
        return VDS_ERR_CONFIG;
    }
    initial_state(s, op);
    /* tracks: ground coordinates from the lead-in to the longest track the course can give */
    double reach = 0.0;
    for (size_t i = 0; i < s->plant.n; ++i)
        reach = fmax(reach, hypot(s->plant.x_m[i] - s->plant.x_ref_m, s->plant.y_m[i]));
    const double factor = 1.0 + 1.2 * course->kappa_max_1_m * reach + 0.05;
    const double g_max = factor * (fmin(cfg->distance_m, course->length_m) + reach + 20.0) + 20.0;
    vds_status st = vds_track_init(&s->track, ter, veh, -VDS_COURSE_LEAD_M, g_max,
                                   cfg->terrain_dx_m, seed);
    if (st != VDS_OK) {
        snprintf(err, VDS_ERRMSG_LEN, "terrain %.63s: cannot sample %.6g m of ground every %g m "
                 "for %zu wheels (%s; at most 1e8 points per wheel)", ter->name,
                 g_max + VDS_COURSE_LEAD_M, cfg->terrain_dx_m, veh->model.n,
                 vds_status_message(st));
        return st;
    }
    s->need_course = vds_track_needs_course(&s->track);
    for (size_t i = 0; i < s->plant.n; ++i)
        s->has_followers |= s->track.leader[i] >= 0;
    for (size_t i = 0; i < s->plant.n; ++i)
        s->hint[i] = SIZE_MAX;
    s->hint_ref = SIZE_MAX;
    project_wheels(s);
    for (size_t i = 0; i < s->plant.n; ++i)
        s->g[i] = s->p[i]; /* each track starts where its wheel stands on the course */
    project_reference(s);
    vds_driver_init(&s->driver, cfg->mode,
                    cfg->mode == VDS_DRIVE_SPEED   ? cfg->speed_m_s
                    : cfg->mode == VDS_DRIVE_POWER ? cfg->power_W
                                                   : 0.0,
                    op->omega0_nominal_rad_s, op->V_nominal_m_s, op->P_nominal_W, s->dt);
    return start_driveline(s, k, seed, op, err);
}

void drive_sim_free(drive_sim *s)
{
    if (s->dl && s->dl->finish && s->dl_state)
        s->dl->finish(s->dl_state);
    free(s->dl_state);
    s->dl_state = NULL;
    vds_track_free(&s->track);
}

static vds_status sample_soil(drive_sim *s)
{
    if (s->need_course)
        project_wheels(s);
    for (size_t i = 0; i < s->plant.n; ++i) {
        double rf;
        vds_track_sample(&s->track, i, s->g[i], s->p[i], &s->soil.mu_px[i], &rf, &s->soil.k[i]);
        s->soil.r_m[i] = s->plant.r0_m[i] * rf;
        if (s->has_followers && s->track.leader[i] < 0) {
            const vds_status st = vds_track_record(&s->track, i, s->p[i], s->g[i]);
            if (st != VDS_OK)
                return st;
        }
    }
    return VDS_OK;
}

vds_status drive_sim_step(drive_sim *s)
{
    vds_status st = sample_soil(s);
    if (st != VDS_OK)
        return st;
    vds_plant_state *ps = &s->st;
    vds_driver_step(&s->driver, s->step, hypot(ps->V_x_m_s, ps->V_y_m_s), s->P_motor_W);
    s->kappa = vds_steering_update(&s->cfg->steering, s->course, &s->plant, ps, s->s_ref);
    vds_drive_view view;
    view.state = ps;
    view.soil = &s->soil;
    memcpy(view.motor_torque_N_m, s->T_motor, sizeof view.motor_torque_N_m);
    view.omega_root_rad_s = drive_sim_root_speed(s);
    view.demand = s->driver.demand;
    view.step = s->step;
    s->dl->step(s->dl_state, &view, &s->cmd);
    vds_plant_drive drive;
    drive.tree = s->layout.individual_motors ? NULL : &s->tree;
    const size_t n_motors = s->layout.individual_motors ? s->plant.n : 1;
    for (size_t j = 0; j < n_motors; ++j) {
        const double w = s->layout.individual_motors ? ps->omega_rad_s[j] : view.omega_root_rad_s;
        s->T_motor[j] = vds_motor_step(&s->motor[j], s->T_motor[j], s->cmd.torque_cmd_N_m[j], w, s->dt);
        drive.T_motor_N_m[j] = s->T_motor[j];
    }
    for (size_t i = 0; i < s->plant.n; ++i)
        drive.brake_N_m[i] = fmax(0.0, s->cmd.brake_N_m[i]);
    vds_plant_step(&s->plant, ps, &s->soil, &drive, s->dt, &s->flows);
    s->P_motor_W = s->flows.motor / s->dt;
    for (size_t i = 0; i < s->plant.n; ++i)
        s->g[i] += sqrt(ps->v_l_m_s[i] * ps->v_l_m_s[i] + ps->v_c_m_s[i] * ps->v_c_m_s[i]) * s->dt;
    project_reference(s);
    ++s->step;
    return VDS_OK;
}

/* ---- the divergence watch (docs/dynamics.md, "Diverged runs") ---------------------------- */

/* The largest mu_px a process can put under a wheel. */
static double process_top(const vds_process *q)
{
    double top = q->kind == VDS_PROCESS_CONSTANT ? q->mean : q->max;
    for (size_t k = 0; k < q->n_patches && k < VDS_MAX_PATCHES; ++k)
        top = fmax(top, q->patch[k].value);
    return top;
}

void drive_watch_init(drive_watch *w, const drive_sim *s)
{
    memset(w, 0, sizeof *w);
    const vds_plant *p = &s->plant;
    w->KE0_J = vds_plant_kinetic_energy(p, &s->st);
    w->V0_m_s = hypot(s->st.V_x_m_s, s->st.V_y_m_s);
    w->dt_s = s->dt;
    /* the tyres' deflections at the largest force, twice the static load at the terrain's
     * highest friction: F sigma_x / (2 k) along (spring mu R_z k / sigma_x), F^2 sigma_y /
     * (2 C_alpha) across */
    const vds_terrain_spec *t = &s->track.spec;
    double omega_top = 0.0, r_top = 0.0;
    for (size_t i = 0; i < p->n; ++i) {
        const vds_wheel *wh = &s->veh->model.wheel[i];
        const double mu = fmax(wh->traction.mu_px, process_top(&t->mu_px));
        const double k = t->has_k ? fmin(wh->traction.k, t->k.kind == VDS_PROCESS_CONSTANT
                                                             ? t->k.mean : t->k.min)
                                  : wh->traction.k;
        const double F = 2.0 * mu * p->R_z_static_N[i];
        w->E_tyre_J += F * p->sigma_x_m / (2.0 * k) + F * F * p->sigma_y_m / (2.0 * p->C_alpha_N_rad);
        omega_top = fmax(omega_top, s->veh->info[i].omega_max_rad_s);
        r_top = fmax(r_top, 2.0 * p->r0_m[i]); /* a terrain's radius factor is at most 2 */
    }
    /* wheels are not driven beyond omega_max: a body far faster than they roll diverged */
    w->V_cap_m_s = isfinite(omega_top) ? 2.0 * fmax(w->V0_m_s, omega_top * r_top) + 1.0 : HUGE_VAL;
    /* the model's domain: an off-road vehicle on soil laws without speed dependence (a vehicle
     * without motor limits given 10 MW otherwise ran at 664 m/s with status ok) */
    w->V_cap_by_motors = w->V_cap_m_s < DRIVE_V_MODEL_MAX_M_S;
    w->V_cap_m_s = fmin(w->V_cap_m_s, DRIVE_V_MODEL_MAX_M_S);
}

static drive_fault trip(drive_watch *w, const drive_sim *s, drive_fault f)
{
    w->fault = f;
    w->t_s = s->st.t_s;
    w->step = s->step;
    return f;
}

/* The first non-finite state variable or flow, or NULL. */
static const char *not_finite(const drive_sim *s, double *value)
{
    const vds_plant_state *p = &s->st;
    const struct {
        const char *name;
        double v;
    } g[] = {{"X_m", p->X_m}, {"Y_m", p->Y_m}, {"psi_rad", p->psi_rad}, {"V_x_m_s", p->V_x_m_s},
             {"V_y_m_s", p->V_y_m_s}, {"r_rad_s", p->r_rad_s}, {"a_x_m_s2", p->a_x_m_s2},
             {"a_y_m_s2", p->a_y_m_s2}, {"motor energy", s->flows.motor},
             {"slip loss", s->flows.slip}, {"lateral loss", s->flows.lateral},
             {"differential loss", s->flows.differential}};
    for (size_t k = 0; k < sizeof g / sizeof g[0]; ++k)
        if (!isfinite(g[k].v)) {
            *value = g[k].v;
            return g[k].name;
        }
    for (size_t i = 0; i < s->plant.n; ++i) {
        const double v[5] = {p->omega_rad_s[i], p->s[i], p->alpha[i], p->F_x_N[i], p->F_y_N[i]};
        static const char *const names[5] = {"omega_rad_s", "s", "alpha", "F_x_N", "F_y_N"};
        for (int k = 0; k < 5; ++k)
            if (!isfinite(v[k])) {
                *value = v[k];
                return names[k];
            }
    }
    return NULL;
}

double drive_watch_residual(const drive_watch *w, const drive_sim *s, double *E_ref)
{
    const double dKE = vds_plant_kinetic_energy(&s->plant, &s->st) - w->KE0_J;
    const double others = fabs(dKE) + fabs(w->E_res) + fabs(w->E_slip) + fabs(w->E_lat) +
                          fabs(w->E_brake) + fabs(w->E_diff);
    *E_ref = fmax(w->E_motor, others);
    return w->E_motor - dKE - w->E_res - w->E_slip - w->E_lat - w->E_brake - w->E_diff;
}

/* The balance within its bound: 1 % of the energy the run moved and of its start's kinetic
 * energy (the first steps of a coarse dt in a tight turn are a few 1e-3 of it). */
static int balance_closes(const drive_watch *w, double residual, double E_ref)
{
    return fabs(residual) <= VDS_DRIVE_BALANCE_MAX * (E_ref + w->KE0_J);
}

drive_fault drive_watch_step(drive_watch *w, const drive_sim *s)
{
    const vds_plant_flows *f = &s->flows;
    w->E_motor += f->motor;
    w->E_in += fmax(0.0, f->motor);
    w->E_res += f->resistance;
    w->E_slip += f->slip;
    w->E_lat += f->lateral;
    w->E_brake += f->brake;
    w->E_diff += f->differential;
    double v;
    const char *bad = not_finite(s, &v);
    if (bad) {
        snprintf(w->what, sizeof w->what, "the state is not finite (%s = %g)", bad, v);
        return trip(w, s, DRIVE_NOT_FINITE);
    }
    const vds_plant *p = &s->plant;
    const vds_plant_state *st = &s->st;
    for (size_t i = 0; i < p->n; ++i) { /* the load the next step would give the wheel */
        const double R = p->R_z_static_N[i] + p->dRz_dax[i] * st->a_x_m_s2 + p->dRz_day[i] * st->a_y_m_s2;
        if (R < 0.0) {
            w->wheel = i;
            w->a_x_m_s2 = st->a_x_m_s2;
            w->a_y_m_s2 = st->a_y_m_s2;
            snprintf(w->what, sizeof w->what, "wheel %.31s lifts off (its load would be %.4g N, "
                     "static %.4g N, at a_x = %.3g, a_y = %.3g m/s^2)", s->veh->info[i].name, R,
                     p->R_z_static_N[i], st->a_x_m_s2, st->a_y_m_s2);
            return trip(w, s, DRIVE_LIFT_OFF);
        }
    }
    const double V = hypot(st->V_x_m_s, st->V_y_m_s);
    if (V > w->V_cap_m_s) {
        if (w->V_cap_by_motors)
            snprintf(w->what, sizeof w->what, "the speed %.4g m/s is far beyond what the motors "
                     "can give (%.4g m/s)", V, w->V_cap_m_s);
        else
            snprintf(w->what, sizeof w->what, "the speed %.4g m/s is beyond the model's domain "
                     "(%.4g m/s: soil laws without speed dependence; give the motors limits or "
                     "ask less power)", V, w->V_cap_m_s);
        return trip(w, s, DRIVE_OVERSPEED);
    }
    const double KE = vds_plant_kinetic_energy(p, st);
    if (KE - w->KE0_J - w->E_in > w->E_tyre_J + VDS_DRIVE_BALANCE_MAX * (w->KE0_J + w->E_in)) {
        snprintf(w->what, sizeof w->what, "the kinetic energy %.4g J exceeds the start's %.4g J "
                 "plus all the motors gave, %.4g J", KE, w->KE0_J, w->E_in);
        return trip(w, s, DRIVE_ENERGY_GAIN);
    }
    double E_ref;
    const double res = drive_watch_residual(w, s, &E_ref);
    if (!balance_closes(w, res, E_ref)) {
        snprintf(w->what, sizeof w->what, "the energy balance does not close (residual %.4g J; "
                 "allowed: %g of the %.4g J moved and the start's %.4g J)", res,
                 VDS_DRIVE_BALANCE_MAX, E_ref, w->KE0_J);
        return trip(w, s, DRIVE_BALANCE);
    }
    return DRIVE_OK;
}

drive_fault drive_watch_finish(drive_watch *w, const drive_sim *s, const vds_drive_metrics *m)
{
    const struct {
        const char *name;
        double v;
    } f[] = {{"distance_m", m->distance_m}, {"time_s", m->time_s}, {"V_mean_m_s", m->V_mean_m_s},
             {"eta_mean", m->eta_mean}, {"motor_energy_J", m->motor_energy_J},
             {"motor_power_mean_W", m->motor_power_mean_W},
             {"slip_power_loss_mean_W", m->slip_power_loss_mean_W},
             {"lateral_power_loss_mean_W", m->lateral_power_loss_mean_W},
             {"circulating_power_mean_W", m->circulating_power_mean_W},
             {"brake_power_loss_mean_W", m->brake_power_loss_mean_W},
             {"differential_power_loss_mean_W", m->differential_power_loss_mean_W},
             {"resistance_power_mean_W", m->resistance_power_mean_W},
             {"kinetic_energy_change_J", m->kinetic_energy_change_J},
             {"energy_balance_error", m->energy_balance_error}, {"path_rms_m", m->path_rms_m},
             {"path_max_m", m->path_max_m}};
    for (size_t k = 0; k < sizeof f / sizeof f[0]; ++k)
        if (!isfinite(f[k].v)) {
            snprintf(w->what, sizeof w->what, "the metric %s is not finite (%g)", f[k].name, f[k].v);
            return trip(w, s, DRIVE_NOT_FINITE);
        }
    if (m->distance_m > 1.0 && !isfinite(m->energy_Wh_per_km)) {
        snprintf(w->what, sizeof w->what, "the metric energy_Wh_per_km is not finite");
        return trip(w, s, DRIVE_NOT_FINITE);
    }
    for (size_t k = 0; k < m->n_extras; ++k)
        if (!isfinite(m->extra[k].value)) {
            snprintf(w->what, sizeof w->what, "the driveline's %.47s is not finite", m->extra[k].name);
            return trip(w, s, DRIVE_NOT_FINITE);
        }
    double E_ref;
    const double res = drive_watch_residual(w, s, &E_ref);
    if (!balance_closes(w, res, E_ref)) {
        snprintf(w->what, sizeof w->what, "the energy balance does not close at the end "
                 "(energy_balance_error %.3g; allowed: %g of the %.4g J moved and the start's "
                 "%.4g J)", m->energy_balance_error, VDS_DRIVE_BALANCE_MAX, E_ref, w->KE0_J);
        return trip(w, s, DRIVE_BALANCE);
    }
    return DRIVE_OK;
}

/* What looks wrong in the vehicle, as far as it can be told (docs/dynamics.md, "Diverged
 * runs"); returns the number of causes named. */
static int likely_causes(const drive_watch *w, const drive_sim *s, char *buf, size_t cap)
{
    const vds_vehicle_spec *v = s->veh;
    const vds_plant *p = &s->plant;
    const double l = v->geometry.wheelbase_m, B = v->geometry.tread_m, h = v->dynamics.h_cg_m;
    const double m = v->mass_kg, W = vds_vehicle_sum_R_z(&v->model), mg = m * v->g_m_s2;
    double Cx2 = 0.0, r_front = 0.0, r_rear = 0.0;
    for (size_t i = 0; i < p->n; ++i) {
        Cx2 += p->C_alpha_N_rad * p->x_m[i] * p->x_m[i];
        if (v->info[i].axle == 1)
            r_front = fmax(r_front, p->r0_m[i]);
        else
            r_rear = fmax(r_rear, p->r0_m[i]);
    }
    const double I_ref = m * (l * l + B * B) / 12.0;
    const double tau_yaw = v->dynamics.yaw_inertia_kg_m2 * fmax(w->V0_m_s, 0.1) / Cx2;
    const double a_roll = v->g_m_s2 * B / (2.0 * h);
    int n = 0;
    size_t len = 0;
    buf[0] = '\0';
#define CAUSE(...)                                                                           \
    do {                                                                                     \
        if (len < cap) {                                                                     \
            const int k_ = snprintf(buf + len, cap - len, "%s", n ? "; " : "");               \
            len += k_ > 0 ? (size_t)k_ : 0;                                                  \
        }                                                                                    \
        if (len < cap) {                                                                     \
            const int k_ = snprintf(buf + len, cap - len, __VA_ARGS__);                       \
            len += k_ > 0 ? (size_t)k_ : 0;                                                  \
        }                                                                                    \
        ++n;                                                                                 \
    } while (0)
    const int mass_wrong = mg > 2.0 * W || mg < 0.5 * W;
    if (mass_wrong)
        CAUSE("mass_kg %.4g: m g = %.4g N but the static loads add up to %.4g N", m, mg, W);
    else if (v->dynamics.yaw_inertia_kg_m2 < 0.1 * I_ref)
        CAUSE("dynamics.yaw_inertia_kg_m2 %.4g is far below m (l^2 + B^2)/12 = %.4g (yaw time "
              "constant %.2g s, dt %g s)", v->dynamics.yaw_inertia_kg_m2, I_ref, tau_yaw, w->dt_s);
    else if (tau_yaw < 2.0 * w->dt_s)
        CAUSE("the yaw time constant I_z V / (C_alpha sum x_i^2) %.2g s is below 2 dt", tau_yaw);
    if (h > 2.0 * B)
        CAUSE("dynamics.h_cg_m %.4g tips it at a_y = g B / (2 h_cg) = %.3g m/s^2", h, a_roll);
    if (r_rear > 0.0 && l < r_front + r_rear)
        CAUSE("geometry.wheelbase_m %.4g is below the front and rear radii together (%.4g m)", l,
              r_front + r_rear);
#undef CAUSE
    return n;
}

void drive_watch_message(const drive_watch *w, const drive_sim *s, const char *who, char *err)
{
    char causes[300], text[1024]; /* composed whole, then cut to VDS_ERRMSG_LEN */
    const int n = likely_causes(w, s, causes, sizeof causes);
    if (w->fault == DRIVE_LIFT_OFF) { /* physics beyond the model, not a numerical failure */
        /* the accelerations that alone lift a wheel: R_z,static + dR_z/da a = 0 */
        const vds_plant *p = &s->plant;
        double ay = HUGE_VAL, ax_plus = HUGE_VAL, ax_minus = HUGE_VAL;
        for (size_t i = 0; i < p->n; ++i) {
            const double R = p->R_z_static_N[i];
            if (p->dRz_day[i] != 0.0)
                ay = fmin(ay, R / fabs(p->dRz_day[i]));
            if (p->dRz_dax[i] < 0.0)
                ax_plus = fmin(ax_plus, -R / p->dRz_dax[i]);
            if (p->dRz_dax[i] > 0.0)
                ax_minus = fmin(ax_minus, R / p->dRz_dax[i]);
        }
        snprintf(text, sizeof text, "%.40s: left the model at t = %.6g s (step %ld): %.200s: the "
                 "vehicle would tip (a wheel lifts at |a_y| = %.3g, a_x = %.3g or -%.3g m/s^2 "
                 "alone), and the model keeps every wheel on the ground%s%.300s", who, w->t_s,
                 w->step, w->what, ay, ax_plus, ax_minus,
                 n > 0 ? "; likely: " : "; a gentler course or target", n > 0 ? causes : "");
    } else if (n > 0) {
        snprintf(text, sizeof text, "%.40s: diverged at t = %.6g s (step %ld): %.200s; likely: "
                 "%.300s; change it", who, w->t_s, w->step, w->what, causes);
    } else {
        snprintf(text, sizeof text, "%.40s: diverged at t = %.6g s (step %ld): %.200s; try a "
                 "smaller dt (now %g s); if it persists, a dynamics or geometry value of the "
                 "vehicle is not physical", who, w->t_s, w->step, w->what, w->dt_s);
    }
    const size_t len = strlen(text);
    const size_t keep = len < VDS_ERRMSG_LEN ? len : VDS_ERRMSG_LEN - 1;
    memcpy(err, text, keep);
    err[keep] = '\0';
}
