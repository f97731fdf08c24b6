/*
 * vds-oracle: the VDS as a vehicle computer would run it (vds_controller at its control rate,
 * 100 Hz by default) but fed the truth: the soil under each wheel, each wheel's load and k, its
 * rolling radius and its path. Its wheel-speed commands go to per-wheel motor speed loops
 * (1 kHz) with the controller's expected torque as feed-forward. The upper reference for an
 * estimator-based VDS.
 */
#include <math.h>
#include <stdio.h>

#include "drive_impl.h"
#include "vds/controller.h"
#include "vds/drive_driveline.h"

typedef struct {
    size_t n;
    long period_vds, period_loop;
    double dt_loop, dt;
    vds_controller ctrl;
    vds_controller_output out;
    drive_pi loop[VDS_MAX_WHEELS];
    double T_cmd[VDS_MAX_WHEELS];
    double F_sum_N;
    int power_norm;
    unsigned long updates, held;
} oracle_state;

static vds_status oracle_init(void *state, const vds_drive_setup *su, vds_drive_layout *lay,
                              char *err)
{
    oracle_state *o = state;
    const vds_vehicle_spec *veh = su->veh;
    o->n = veh->model.n;
    o->F_sum_N = veh->model.F_sum_N;
    o->period_vds = drive_period_steps(1.0 / su->params->vds_rate_hz, su->dt_s);
    o->period_loop = drive_period_steps(1.0 / su->params->speed_loop_rate_hz, su->dt_s);
    o->dt_loop = (double)o->period_loop * su->dt_s;
    o->dt = su->dt_s;
    const vds_normalization norm =
        su->params->vds_norm_auto
            ? (su->mode == VDS_DRIVE_FIXED_OMEGA0 ? VDS_NORM_RATIO_SUM : VDS_NORM_POWER)
            : su->params->vds_norm;
    o->power_norm = norm == VDS_NORM_POWER;
    vds_opt_problem p;
    vds_opt_problem_default(&veh->model, norm, &p);
    p.no_skid = 1;
    for (size_t i = 0; i < o->n; ++i) {
        p.T_max_N_m[i] = veh->info[i].T_max_N_m;
        p.omega_max_rad_s[i] = veh->info[i].omega_max_rad_s;
        p.P_max_W[i] = veh->info[i].P_max_W;
    }
    if (o->power_norm)
        p.power_W = 0.0; /* a budget per step: the driver's demand (input power_W) */
    if (vds_controller_init(&o->ctrl, &veh->model, &p) != VDS_OK) {
        snprintf(err, VDS_ERRMSG_LEN, "vds-oracle: the controller refused the vehicle");
        return VDS_ERR_INVALID;
    }
    o->out = o->ctrl.last;
    for (size_t i = 0; i < o->n; ++i) {
        o->loop[i] = drive_speed_loop(su->plant->J_kg_m2, su->params->speed_loop_bandwidth_hz,
                                      veh->info[i].T_max_N_m);
        o->out.torque_N_m[i] = su->T_wheel0_N_m[i];
        o->T_cmd[i] = su->T_wheel0_N_m[i];
    }
    lay->individual_motors = 1;
    lay->torque_bias_ratio = 1.0;
    return VDS_OK;
}

/*
 * The controller's inputs from the truth: soil, loads (load transfer) and k under each wheel.
 * Each wheel's rolling radius is scaled by V_x / v_l,i: the optimizer's one vehicle speed then
 * stands for the centre of mass while each wheel keeps its own path (in a turn the outer wheels
 * travel faster), the reference's quasi-static treatment of turns.
 */
static void oracle_input(oracle_state *o, const vds_drive_view *v, vds_controller_input *in)
{
    const vds_plant_state *s = v->state;
    vds_controller_input_nominal(&o->ctrl.nominal, in);
    for (size_t i = 0; i < o->n; ++i) {
        in->mu_px[i] = v->soil->mu_px[i];
        double path = 1.0;
        if (s->V_x_m_s > 0.5 && s->v_l_m_s[i] > 0.5)
            path = fmax(0.5, fmin(2.0, s->V_x_m_s / s->v_l_m_s[i]));
        in->r0_m[i] = v->soil->r_m[i] * path;
        in->R_z_N[i] = s->R_z_N[i];
        in->k[i] = v->soil->k[i];
    }
    in->F_sum_N = o->F_sum_N;
    in->omega0_rad_s = v->demand.omega0_rad_s;
    in->power_W = o->power_norm ? fmax(v->demand.power_W, 1.0) : 0.0;
}

static void oracle_step(void *state, const vds_drive_view *v, vds_drive_command *cmd)
{
    oracle_state *o = state;
    if (v->step % o->period_vds == 0) {
        vds_controller_input in;
        oracle_input(o, v, &in);
        ++o->updates;
        if (vds_controller_update(&o->ctrl, &in, &o->out) != VDS_OK) {
            ++o->held;
            drive_vds_fallback(&o->ctrl.nominal, v->demand.omega0_rad_s, &o->out);
        }
    }
    if (v->step % o->period_loop == 0)
        for (size_t i = 0; i < o->n; ++i)
            o->T_cmd[i] = drive_pi_update(&o->loop[i], o->out.torque_N_m[i],
                                          o->out.omega_rad_s[i] - v->state->omega_rad_s[i],
                                          o->dt_loop);
    for (size_t i = 0; i < o->n; ++i) {
        cmd->torque_cmd_N_m[i] = o->T_cmd[i];
        cmd->brake_N_m[i] = 0.0;
    }
}

static size_t oracle_extras(const void *state, vds_drive_extra *out, size_t cap)
{
    const oracle_state *o = state;
    const drive_named_value x[] = {
        {"controller_updates", (double)o->updates},
        {"controller_held_updates", (double)o->held},
        /* the rates as run: whole steps of dt (docs/dynamics.md, "Rates") */
        {"control_rate_effective_hz", 1.0 / ((double)o->period_vds * o->dt)},
        {"speed_loop_rate_effective_hz", 1.0 / ((double)o->period_loop * o->dt)}
    };
    return drive_extras_put(x, sizeof x / sizeof x[0], out, cap);
}

const vds_driveline vds_driveline_vds_oracle = {
    "vds-oracle",
    "the VDS (vds_controller, 100 Hz) on the true soil, wheel-speed commands to speed loops",
    sizeof(oracle_state), oracle_init, oracle_step, oracle_extras, NULL};
