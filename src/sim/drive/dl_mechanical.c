/*
 * The mechanical drivelines: one central motor with a speed loop on the transfer case, feeding
 * the wheels through differentials (drive_differential.h): open, locked, lsd (torque-biasing)
 * and tcs (open differentials with a reactive brake traction control).
 */
#include <math.h>
#include <stdio.h>

#include "drive_impl.h"
#include "vds/drive_driveline.h"

typedef struct {
    size_t n;
    double u_fd, dt_loop, threshold;
    long period;
    drive_pi speed;
    double T_cmd;
    /* tcs */
    int tcs;
    drive_delay delay[VDS_MAX_WHEELS];
    drive_pi brake_pi[VDS_MAX_WHEELS];
    double brake[VDS_MAX_WHEELS];
    double brake_on_s; /* time with any brake on */
    double brake_max;
    double dt;
    long response_steps; /* tcs: the response delay in loop periods */
} mech_state;

/* The speed loop of a motor driving total inertia J_total [kg m^2] at bandwidth f [Hz]. */
drive_pi drive_speed_loop(double J_total, double bandwidth_hz, double T_max)
{
    const double w = 2.0 * 3.14159265358979323846 * bandwidth_hz;
    drive_pi pi = {J_total * w, J_total * w * w / 5.0, -T_max, T_max, 0.0};
    return pi;
}

/* Kinematic slip (V_t - v_l) / max(|V_t|, 0.1 m/s): what a traction control measures. */
double drive_kinematic_slip(const vds_drive_view *v, size_t i)
{
    const double Vt = v->state->omega_rad_s[i] * v->soil->r_m[i];
    return (Vt - v->state->v_l_m_s[i]) / fmax(fabs(Vt), 0.1);
}

static vds_status mech_init(mech_state *m, const vds_drive_setup *su, vds_drive_layout *lay,
                            double tbr, int tcs, char *err)
{
    const vds_vehicle_spec *veh = su->veh;
    m->n = veh->model.n;
    m->u_fd = veh->model.u_fd;
    m->dt = su->dt_s;
    m->period = drive_period_steps(1.0 / su->params->speed_loop_rate_hz, su->dt_s);
    m->dt_loop = (double)m->period * su->dt_s;
    const vds_motor central = vds_motor_central(veh);
    m->speed = drive_speed_loop((double)m->n * su->plant->J_kg_m2,
                                su->params->speed_loop_bandwidth_hz, central.T_max_N_m);
    for (size_t i = 0; i < m->n; ++i)
        m->speed.integral += su->T_wheel0_N_m[i];
    m->T_cmd = m->speed.integral;
    lay->individual_motors = 0;
    lay->torque_bias_ratio = tbr;
    m->tcs = tcs;
    m->threshold = su->params->slip_threshold;
    m->brake_max = su->params->brake_max_N_m;
    if (tcs) {
        const size_t len = (size_t)drive_period_steps(su->params->tcs_response_s, m->dt_loop);
        m->response_steps = (long)len;
        for (size_t i = 0; i < m->n; ++i) {
            if (drive_delay_init(&m->delay[i], len, 0.0) != 0) {
                snprintf(err, VDS_ERRMSG_LEN, "out of memory");
                return VDS_ERR_NOMEM;
            }
            /* brake PI on the delayed slip above the threshold [N m per unit slip] */
            drive_pi b = {1000.0, 5000.0, 0.0, su->params->brake_max_N_m, 0.0};
            m->brake_pi[i] = b;
        }
    }
    return VDS_OK;
}

/*
 * Brake traction control: a wheel is braked when, in the slips it saw tcs_response_s ago, it
 * spins above the threshold and above the least-slipping wheel by TCS_MARGIN (a brake cannot
 * help when every wheel spins: it would only fight the motor). A PI on the excess sets the brake,
 * never above the drive torque the wheel receives (the brake moves drive torque to the other
 * wheels through the differentials; more would only lock the wheel). The gains keep the loop
 * stable with the response delay.
 */
#define TCS_MARGIN 0.05
static void tcs_update(mech_state *m, const vds_drive_view *v)
{
    double seen[VDS_MAX_WHEELS];
    for (size_t i = 0; i < m->n; ++i)
        seen[i] = drive_delay_put(&m->delay[i], drive_kinematic_slip(v, i));
    for (size_t i = 0; i < m->n; ++i) {
        double least = HUGE_VAL;
        for (size_t j = 0; j < m->n; ++j)
            if (j != i)
                least = fmin(least, seen[j]);
        const double target = fmax(m->threshold, least + TCS_MARGIN);
        m->brake_pi[i].hi = fmin(m->brake_max, fmax(0.0, v->state->T_wheel_N_m[i]));
        m->brake[i] = drive_pi_update(&m->brake_pi[i], 0.0, seen[i] - target, m->dt_loop);
    }
}

static void mech_step(void *state, const vds_drive_view *v, vds_drive_command *cmd)
{
    mech_state *m = state;
    if (v->step % m->period == 0) {
        const double e = v->demand.omega0_rad_s / m->u_fd - v->omega_root_rad_s;
        m->T_cmd = drive_pi_update(&m->speed, 0.0, e, m->dt_loop);
        if (m->tcs)
            tcs_update(m, v);
    }
    cmd->torque_cmd_N_m[0] = m->T_cmd;
    int on = 0;
    for (size_t i = 0; i < m->n; ++i) {
        cmd->brake_N_m[i] = m->tcs ? m->brake[i] : 0.0;
        on |= cmd->brake_N_m[i] > 0.0;
    }
    if (on)
        m->brake_on_s += m->dt;
}

/* The rates as run (whole steps of dt, docs/dynamics.md "Rates") and tcs's brake time. */
static size_t mech_extras(const void *state, vds_drive_extra *out, size_t cap)
{
    const mech_state *m = state;
    const drive_named_value x[] = {
        {"speed_loop_rate_effective_hz", 1.0 / m->dt_loop},
        {"brake_active_time_s", m->brake_on_s},
        {"tcs_response_effective_s", (double)m->response_steps * m->dt_loop}
    };
    const size_t n = m->tcs ? 3 : 1;
    return drive_extras_put(x, n, out, cap);
}

static void mech_finish(void *state)
{
    mech_state *m = state;
    if (m->tcs)
        for (size_t i = 0; i < m->n; ++i)
            drive_delay_free(&m->delay[i]);
}

static vds_status open_init(void *s, const vds_drive_setup *su, vds_drive_layout *l, char *e)
{
    return mech_init(s, su, l, 1.0, 0, e);
}
static vds_status locked_init(void *s, const vds_drive_setup *su, vds_drive_layout *l, char *e)
{
    return mech_init(s, su, l, HUGE_VAL, 0, e);
}
static vds_status lsd_init(void *s, const vds_drive_setup *su, vds_drive_layout *l, char *e)
{
    const double tbr = su->veh->dynamics.torque_bias_ratio;
    return mech_init(s, su, l, tbr > 0.0 ? tbr : 2.5, 0, e);
}
static vds_status tcs_init(void *s, const vds_drive_setup *su, vds_drive_layout *l, char *e)
{
    return mech_init(s, su, l, 1.0, 1, e);
}

const vds_driveline vds_driveline_open = {
    "open", "three open differentials (equal torque), central motor", sizeof(mech_state),
    open_init, mech_step, mech_extras, mech_finish};
const vds_driveline vds_driveline_locked = {
    "locked", "all wheels kinematically tied, central motor", sizeof(mech_state), locked_init,
    mech_step, mech_extras, mech_finish};
const vds_driveline vds_driveline_lsd = {
    "lsd", "torque-biasing (Torsen) differentials, bias ratio from the vehicle (default 2.5)",
    sizeof(mech_state), lsd_init, mech_step, mech_extras, mech_finish};
const vds_driveline vds_driveline_tcs = {
    "tcs", "open differentials with reactive brake traction control (default 110 ms response)",
    sizeof(mech_state), tcs_init, mech_step, mech_extras, mech_finish};
