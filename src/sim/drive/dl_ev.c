/*
 * The electric drivelines without the VDS: four motors at equal torque (ev-torque), and the same
 * with a per-wheel reactive slip limiter that cuts a wheel's torque (ev-slip). A speed loop on
 * the mean wheel speed (a virtual transfer case) sets the common torque.
 */
#include <math.h>
#include <stdio.h>

#include "drive_impl.h"
#include "vds/drive_driveline.h"

typedef struct {
    size_t n;
    double u_fd, dt_loop, threshold, dt;
    long period;
    drive_pi speed;
    double T_common;
    int slip_limit;
    drive_delay delay[VDS_MAX_WHEELS];
    drive_pi cut_pi[VDS_MAX_WHEELS];
    double cut[VDS_MAX_WHEELS];
    double cut_on_s;
    long response_steps; /* ev-slip: the response delay in loop periods */
} ev_state;

static vds_status ev_init(ev_state *m, const vds_drive_setup *su, vds_drive_layout *lay,
                          int slip_limit, char *err)
{
    const vds_vehicle_spec *veh = su->veh;
    m->n = veh->model.n;
    m->u_fd = veh->model.u_fd;
    m->dt = su->dt_s;
    m->period = drive_period_steps(1.0 / su->params->speed_loop_rate_hz, su->dt_s);
    m->dt_loop = (double)m->period * su->dt_s;
    double T_max = HUGE_VAL, T0 = 0.0;
    for (size_t i = 0; i < m->n; ++i) {
        T_max = fmin(T_max, veh->info[i].T_max_N_m);
        T0 += su->T_wheel0_N_m[i] / (double)m->n;
    }
    /* each motor's torque moves its own wheel: the loop of one wheel's inertia */
    m->speed = drive_speed_loop(su->plant->J_kg_m2, su->params->speed_loop_bandwidth_hz, T_max);
    m->speed.integral = T0;
    m->T_common = T0;
    lay->individual_motors = 1;
    lay->torque_bias_ratio = 1.0;
    m->slip_limit = slip_limit;
    m->threshold = su->params->slip_threshold;
    if (slip_limit) {
        const size_t len = (size_t)drive_period_steps(su->params->ev_slip_response_s, m->dt_loop);
        m->response_steps = (long)len;
        for (size_t i = 0; i < m->n; ++i) {
            if (drive_delay_init(&m->delay[i], len, 0.0) != 0) {
                snprintf(err, VDS_ERRMSG_LEN, "out of memory");
                return VDS_ERR_NOMEM;
            }
            drive_pi c = {20000.0, 200000.0, 0.0, 0.0, 0.0}; /* [N m per unit slip] */
            m->cut_pi[i] = c;
        }
    }
    return VDS_OK;
}

static void ev_step(void *state, const vds_drive_view *v, vds_drive_command *cmd)
{
    ev_state *m = state;
    if (v->step % m->period == 0) {
        const double e = v->demand.omega0_rad_s / m->u_fd - v->omega_root_rad_s;
        m->T_common = drive_pi_update(&m->speed, 0.0, e, m->dt_loop);
        if (m->slip_limit)
            for (size_t i = 0; i < m->n; ++i) {
                const double seen = drive_delay_put(&m->delay[i], drive_kinematic_slip(v, i));
                m->cut_pi[i].hi = fmax(0.0, m->T_common); /* cut at most the whole torque */
                m->cut[i] = drive_pi_update(&m->cut_pi[i], 0.0, seen - m->threshold, m->dt_loop);
            }
    }
    int on = 0;
    for (size_t i = 0; i < m->n; ++i) {
        const double cut = m->slip_limit ? m->cut[i] : 0.0;
        cmd->torque_cmd_N_m[i] = m->T_common - cut;
        cmd->brake_N_m[i] = 0.0;
        on |= cut > 0.0;
    }
    if (on)
        m->cut_on_s += m->dt;
}

/* The rates as run (whole steps of dt, docs/dynamics.md "Rates") and ev-slip's cut time. */
static size_t ev_extras(const void *state, vds_drive_extra *out, size_t cap)
{
    const ev_state *m = state;
    const drive_named_value x[] = {
        {"speed_loop_rate_effective_hz", 1.0 / m->dt_loop},
        {"torque_cut_active_time_s", m->cut_on_s},
        {"ev_slip_response_effective_s", (double)m->response_steps * m->dt_loop}
    };
    const size_t n = m->slip_limit ? 3 : 1;
    return drive_extras_put(x, n, out, cap);
}

static void ev_finish(void *state)
{
    ev_state *m = state;
    if (m->slip_limit)
        for (size_t i = 0; i < m->n; ++i)
            drive_delay_free(&m->delay[i]);
}

static vds_status ev_torque_init(void *s, const vds_drive_setup *su, vds_drive_layout *l, char *e)
{
    return ev_init(s, su, l, 0, e);
}
static vds_status ev_slip_init(void *s, const vds_drive_setup *su, vds_drive_layout *l, char *e)
{
    return ev_init(s, su, l, 1, e);
}

const vds_driveline vds_driveline_ev_torque = {
    "ev-torque", "four motors at equal torque (speed loop on the mean wheel speed)",
    sizeof(ev_state), ev_torque_init, ev_step, ev_extras, ev_finish};
const vds_driveline vds_driveline_ev_slip = {
    "ev-slip", "four motors at equal torque with per-wheel reactive slip limiting",
    sizeof(ev_state), ev_slip_init, ev_step, ev_extras, ev_finish};
