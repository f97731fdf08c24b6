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
        snprintf(err, VDS_ERRMSG_LEN, "vehicle %s: the locked driveline has no equilibrium on the "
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
    op->V_x_m_s = q.V_x_m_s * f;
    op->omega_wheel_rad_s = m->omega0_rad_s / m->u_fd * f;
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
        snprintf(err, VDS_ERRMSG_LEN, "vehicle %s: not usable by vds drive (geometry)", veh->name);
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
        snprintf(err, VDS_ERRMSG_LEN, "terrain: %s", vds_status_message(st));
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
