/*
 * vds: the VDS without a terrain oracle (docs/estimation.md). What a vehicle computer has:
 *   sensors (the vehicle's `sensors` section): wheel encoders, motor torque from current (noise
 *     and a bias per motor), IMU a_x, a_y and yaw rate (noise, bias), ground speed at its rate
 *     with its latency; simulated here from the true plant, seeded from the run's seed;
 *   the estimators of the real-time core (estimator.h) at the encoder rate;
 *   vds_controller at its control rate (100 Hz) on the estimates, with the fallback rule for
 *     soils that are not identifiable;
 *   a sense-to-actuate latency (--latency-ms, default 10 ms): the controller's output for the
 *     sample taken at t reaches the motors' speed loops at t + latency;
 *   per-wheel speed loops (1 kHz) on the encoder-based wheel speeds, with the controller's
 *     expected torque as feed-forward.
 * Extras: the estimator's errors against the truth (mu, r0, V_x), the share of identifiable
 * samples, and the time to converge after a patch edge (a step of the true mu > 0.1). The
 * soil of nsl changes at the metre scale, faster than any estimator with a memory of a second
 * can follow, so mu's error is also given against the truth smoothed over that memory
 * (an exponential mean with the estimator's time constant traction_every / (1 - forgetting)
 * samples).
 */
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "drive_impl.h"
#include "vds/controller.h"
#include "vds/drive.h"
#include "vds/drive_driveline.h"
#include "vds/estimator.h"

#define LATENCY_QUEUE 64 /* controller outputs in flight (latency / control period + 1) */

typedef struct {
    size_t n;
    long period_est, period_vds, period_loop, period_ground;
    long latency_steps;
    double dt_loop, dt;
    gsl_rng *rng;
    vds_sensors sens;
    double theta[VDS_MAX_WHEELS], torque_bias[VDS_MAX_WHEELS];
    double ax_bias, ay_bias;
    drive_delay ground;            /* true speed, delayed by the ground sensor's latency */
    vds_estimator est;
    vds_estimate e;
    vds_controller ctrl;
    vds_controller_output queue[LATENCY_QUEUE];
    long due[LATENCY_QUEUE];       /* plant step at which queue[k] reaches the motors */
    size_t q_head, q_len;
    vds_controller_output out;     /* the commands in force */
    drive_pi loop[VDS_MAX_WHEELS];
    double T_cmd[VDS_MAX_WHEELS];
    int power_norm;
    unsigned long updates, held;
    /* the estimator against the truth */
    double mu_err2, r_err2, V_err2, ident;
    double mu_err2_wheel[VDS_MAX_WHEELS];
    double mu_smooth[VDS_MAX_WHEELS], mu_err2_smooth, smooth_gain; /* truth over the memory */
    unsigned long samples;
    double mu_prev[VDS_MAX_WHEELS];
    double edge_t[VDS_MAX_WHEELS]; /* time of the last patch edge not yet converged, or -1 */
    double converge_sum, converge_max, t_s;
    unsigned long edges, converged;
} est_state;

static vds_status vds_init(void *state, const vds_drive_setup *su, vds_drive_layout *lay,
                           char *err)
{
    est_state *o = state;
    const vds_vehicle_spec *veh = su->veh;
    o->n = veh->model.n;
    o->sens = veh->sensors;
    o->period_est = drive_period_steps(1.0 / o->sens.encoder_rate_hz, su->dt_s);
    o->period_vds = drive_period_steps(1.0 / su->params->vds_rate_hz, su->dt_s);
    o->period_loop = drive_period_steps(1.0 / su->params->speed_loop_rate_hz, su->dt_s);
    o->period_ground = drive_period_steps(1.0 / o->sens.ground_rate_hz, su->dt_s);
    o->latency_steps = lround(su->params->latency_s / su->dt_s);
    o->dt_loop = (double)o->period_loop * su->dt_s;
    o->dt = su->dt_s;
    if (o->latency_steps / o->period_vds + 1 >= LATENCY_QUEUE) {
        snprintf(err, VDS_ERRMSG_LEN, "vds: latency %.3g s is more than %d control periods",
                 su->params->latency_s, LATENCY_QUEUE - 2);
        return VDS_ERR_CONFIG;
    }
    const double dt_est = (double)o->period_est * su->dt_s;
    vds_estimator_params ep;
    if (vds_estimator_params_default(veh, dt_est, &ep) != VDS_OK)
        return VDS_ERR_INVALID;
    ep.counts_per_rev = o->sens.encoder_counts_per_rev;
    ep.traction_every = (int)fmax(1.0, (double)lround(0.01 / dt_est)); /* traction at 100 Hz */
    ep.wheel_inertia_kg_m2 = su->plant->J_kg_m2;
    ep.sigma_ax_m_s2 = fmax(o->sens.imu_accel_noise_m_s2, 1e-6);
    ep.sigma_ground_m_s = fmax(o->sens.ground_noise_m_s, 1e-4);
    ep.ground_delay_samples = (int)lround(o->sens.ground_latency_s / dt_est);
    if (ep.ground_delay_samples >= VDS_EST_MAX_DELAY) {
        snprintf(err, VDS_ERRMSG_LEN, "vds: the ground speed latency %.3g s is more than %d "
                 "estimator samples", o->sens.ground_latency_s, VDS_EST_MAX_DELAY - 1);
        return VDS_ERR_CONFIG;
    }
    /* the estimator's memory in samples: traction_every / (1 - forgetting) */
    o->smooth_gain = (1.0 - ep.forgetting) / (double)ep.traction_every;
    /* the estimator starts from the run's initial speed, as a vehicle computer takes its first
     * ground-speed fix (a start from the nominal omega_0's speed instead sent the estimated VDS
     * from 10 m/s into wheel spin: the controller found no state at 4.4 m/s and held) */
    const double V0 = su->V0_m_s;
    if (vds_estimator_init(&o->est, veh, &ep, V0) != VDS_OK) {
        snprintf(err, VDS_ERRMSG_LEN, "vds: the estimator refused the vehicle (its dynamics "
                 "section needs h_cg_m and wheel_inertia_kg_m2)");
        return VDS_ERR_INVALID;
    }
    const vds_normalization norm =
        su->params->vds_norm_auto
            ? (su->mode == VDS_DRIVE_FIXED_OMEGA0 ? VDS_NORM_RATIO_SUM : VDS_NORM_POWER)
            : su->params->vds_norm;
    o->power_norm = norm == VDS_NORM_POWER ;
    vds_opt_problem p;
    vds_opt_problem_for_vehicle(veh, o->power_norm ? norm : VDS_NORM_RATIO_SUM, &p);
    if (o->power_norm)
        p.power_W = 0.0; /* a budget per step: the driver's demand */
    if (vds_controller_init(&o->ctrl, &veh->model, &p) != VDS_OK) {
        snprintf(err, VDS_ERRMSG_LEN, "vds: the controller refused the vehicle");
        return VDS_ERR_INVALID;
    }
    o->rng = gsl_rng_alloc(gsl_rng_mt19937);
    const size_t ground_steps = (size_t)lround(o->sens.ground_latency_s / su->dt_s) + 1;
    if (!o->rng || drive_delay_init(&o->ground, ground_steps, V0) != 0) {
        snprintf(err, VDS_ERRMSG_LEN, "out of memory");
        return VDS_ERR_NOMEM;
    }
    gsl_rng_set(o->rng, drive_rng_seed(su->seed, 0x5E45u)); /* the sensors' own stream */
    o->ax_bias = gsl_ran_flat(o->rng, -1.0, 1.0) * o->sens.imu_accel_bias_m_s2;
    o->ay_bias = gsl_ran_flat(o->rng, -1.0, 1.0) * o->sens.imu_accel_bias_m_s2;
    o->out = o->ctrl.last;
    for (size_t i = 0; i < o->n; ++i) {
        o->torque_bias[i] = gsl_ran_flat(o->rng, -1.0, 1.0) * o->sens.torque_bias_rel;
        o->loop[i] = drive_speed_loop(su->plant->J_kg_m2, su->params->speed_loop_bandwidth_hz,
                                      veh->info[i].T_max_N_m);
        o->out.torque_N_m[i] = su->T_wheel0_N_m[i];
        o->T_cmd[i] = su->T_wheel0_N_m[i];
        o->edge_t[i] = -1.0;
        o->mu_prev[i] = -1.0;
    }
    lay->individual_motors = 1;
    lay->torque_bias_ratio = 1.0;
    return VDS_OK;
}

/* The sensors from the true plant (the torque the motors actually give, measured). */
static void sense(est_state *o, const vds_drive_view *v, vds_sensor_sample *z)
{
    const vds_plant_state *s = v->state;
    memset(z, 0, sizeof *z);
    for (size_t i = 0; i < o->n; ++i) {
        z->counts[i] = floor(o->theta[i] * o->sens.encoder_counts_per_rev / 6.283185307179586);
        const double T = v->motor_torque_N_m[i];
        z->torque_N_m[i] = T * (1.0 + o->torque_bias[i]) +
                           gsl_ran_gaussian(o->rng, o->sens.torque_noise_rel * fmax(fabs(T), 50.0));
    }
    z->a_x_m_s2 = s->a_x_m_s2 + o->ax_bias + gsl_ran_gaussian(o->rng, o->sens.imu_accel_noise_m_s2);
    z->a_y_m_s2 = s->a_y_m_s2 + o->ay_bias + gsl_ran_gaussian(o->rng, o->sens.imu_accel_noise_m_s2);
    z->yaw_rate_rad_s = s->r_rad_s + gsl_ran_gaussian(o->rng, o->sens.imu_yaw_noise_rad_s);
    for (size_t i = 0; i < o->n; ++i) /* the steering angles, as the steering system knows them */
        z->steer_rad[i] = s->delta_rad[i];
}

/* The estimator against the truth, and the convergence after patch edges. */
static void score(est_state *o, const vds_drive_view *v)
{
    const vds_plant_soil *soil = v->soil;
    ++o->samples;
    o->V_err2 += (o->e.V_x_m_s - v->state->V_x_m_s) * (o->e.V_x_m_s - v->state->V_x_m_s);
    for (size_t i = 0; i < o->n; ++i) {
        const double mu = soil->mu_px[i], d = o->e.mu_px[i] - mu;
        o->mu_err2 += d * d / (double)o->n;
        o->mu_err2_wheel[i] += d * d;
        o->mu_smooth[i] = o->samples == 1 ? mu
                                           : o->mu_smooth[i] + o->smooth_gain * (mu - o->mu_smooth[i]);
        o->mu_err2_smooth += (o->e.mu_px[i] - o->mu_smooth[i]) * (o->e.mu_px[i] - o->mu_smooth[i]) /
                             (double)o->n;
        o->r_err2 += (o->e.r0_m[i] / soil->r_m[i] - 1.0) * (o->e.r0_m[i] / soil->r_m[i] - 1.0) /
                     (double)o->n;
        o->ident += o->e.identifiable[i] ? 1.0 / (double)o->n : 0.0;
        if (o->mu_prev[i] >= 0.0 && fabs(mu - o->mu_prev[i]) > 0.1) {
            o->edge_t[i] = o->t_s; /* a patch edge under this wheel */
            ++o->edges;
        }
        o->mu_prev[i] = mu;
        if (o->edge_t[i] >= 0.0 && fabs(d) <= 0.05) {
            const double dt = o->t_s - o->edge_t[i];
            o->converge_sum += dt;
            o->converge_max = fmax(o->converge_max, dt);
            ++o->converged;
            o->edge_t[i] = -1.0;
        }
    }
}

/* A controller step on the estimate; its output joins the queue, due after the latency. */
static void control(est_state *o, const vds_drive_view *v)
{
    vds_controller_input in;
    if (vds_estimate_to_input(&o->est, &o->e, v->demand.omega0_rad_s, &in) != VDS_OK)
        return;
    in.power_W = o->power_norm ? fmax(v->demand.power_W, 1.0) : 0.0;
    vds_controller_output out;
    ++o->updates;
    if (vds_controller_update(&o->ctrl, &in, &out) != VDS_OK) {
        ++o->held;
        drive_vds_fallback(&o->ctrl.nominal, v->demand.omega0_rad_s, &out);
    }
    const size_t tail = (o->q_head + o->q_len) % LATENCY_QUEUE;
    o->queue[tail] = out;
    o->due[tail] = v->step + o->latency_steps;
    if (o->q_len < LATENCY_QUEUE)
        ++o->q_len;
    else
        o->q_head = (o->q_head + 1) % LATENCY_QUEUE;
}

static void vds_step(void *state, const vds_drive_view *v, vds_drive_command *cmd)
{
    est_state *o = state;
    const double dt = v->state->t_s - o->t_s;
    o->t_s = v->state->t_s;
    for (size_t i = 0; i < o->n; ++i) /* the wheels' true angles, for the encoders */
        o->theta[i] += v->state->omega_rad_s[i] * (dt > 0.0 ? dt : 0.0);
    const double V_delayed = drive_delay_put(&o->ground, v->state->V_x_m_s);
    if (v->step % o->period_est == 0) {
        vds_sensor_sample z;
        sense(o, v, &z);
        if (v->step % o->period_ground == 0) {
            z.ground_valid = 1;
            const double noise = gsl_ran_gaussian(o->rng, o->sens.ground_noise_m_s);
            z.ground_speed_m_s = fmax(V_delayed + noise, 0.0);
        }
        if (vds_estimator_update(&o->est, &z, &o->e) == VDS_OK)
            score(o, v);
    }
    if (v->step % o->period_vds == 0)
        control(o, v);
    while (o->q_len > 0 && o->due[o->q_head] <= v->step) { /* what has reached the motors */
        o->out = o->queue[o->q_head];
        o->q_head = (o->q_head + 1) % LATENCY_QUEUE;
        --o->q_len;
    }
    if (v->step % o->period_loop == 0)
        for (size_t i = 0; i < o->n; ++i) /* the speed loops on the measured wheel speeds */
            o->T_cmd[i] = drive_pi_update(&o->loop[i], o->out.torque_N_m[i],
                                          o->out.omega_rad_s[i] - o->e.omega_rad_s[i], o->dt_loop);
    for (size_t i = 0; i < o->n; ++i) {
        cmd->torque_cmd_N_m[i] = o->T_cmd[i];
        cmd->brake_N_m[i] = 0.0;
    }
}

static size_t vds_extras(const void *state, vds_drive_extra *out, size_t cap)
{
    const est_state *o = state;
    const double m = o->samples ? (double)o->samples : 1.0;
    const drive_named_value x[] = {
        {"controller_updates", (double)o->updates},
        {"controller_held_updates", (double)o->held},
        {"estimator_mu_rms_error", sqrt(o->mu_err2 / m)},
        {"estimator_mu_rms_error_vs_smoothed", sqrt(o->mu_err2_smooth / m)},
        {"estimator_r0_rms_error_rel", sqrt(o->r_err2 / m)},
        {"estimator_speed_rms_error_m_s", sqrt(o->V_err2 / m)},
        {"estimator_identifiable_fraction", o->ident / m},
        {"estimator_patch_edges", (double)o->edges},
        {"estimator_patch_converge_mean_s",
         o->converged ? o->converge_sum / (double)o->converged : 0.0},
        {"estimator_patch_converge_max_s", o->converge_max},
        {"estimator_patch_not_converged", (double)(o->edges - o->converged)},
        /* the rates as run: whole steps of dt (docs/dynamics.md, "Rates") */
        {"encoder_rate_effective_hz", 1.0 / ((double)o->period_est * o->dt)},
        {"ground_rate_effective_hz", 1.0 / ((double)o->period_ground * o->dt)},
        {"control_rate_effective_hz", 1.0 / ((double)o->period_vds * o->dt)},
        {"speed_loop_rate_effective_hz", 1.0 / ((double)o->period_loop * o->dt)},
        {"latency_effective_s", (double)o->latency_steps * o->dt}
    };
    size_t k = drive_extras_put(x, sizeof x / sizeof x[0], out, cap);
    for (size_t i = 0; i < o->n && k < cap; ++i, ++k) { /* per wheel, by index */
        snprintf(out[k].name, sizeof out[k].name, "estimator_wheel%d_mu_rms_error", (int)i);
        out[k].value = sqrt(o->mu_err2_wheel[i] / m);
    }
    return k;
}

static void vds_finish(void *state)
{
    est_state *o = state;
    gsl_rng_free(o->rng);
    o->rng = NULL;
    drive_delay_free(&o->ground);
}

vds_status vds_drive_check_sensors(const vds_vehicle_spec *veh, const vds_drive_config *cfg,
                                   char *err)
{
    char spare[VDS_ERRMSG_LEN];
    if (!err)
        err = spare;
    if (!veh || !cfg) {
        snprintf(err, VDS_ERRMSG_LEN, "vds_drive_check_sensors: the %s is NULL",
                 veh ? "configuration" : "vehicle");
        return VDS_ERR_INVALID;
    }
    const int k = vds_driveline_index("vds");
    if (k < 0 || !((cfg->drivelines >> k) & 1u))
        return VDS_OK;
    const vds_sensors *z = &veh->sensors;
    if (!(z->encoder_rate_hz > 0.0 && isfinite(z->encoder_rate_hz)) ||
        !(z->ground_latency_s >= 0.0 && isfinite(z->ground_latency_s))) {
        snprintf(err, VDS_ERRMSG_LEN, "field 'sensors.%s': value %.6g; allowed: finite, %s",
                 z->encoder_rate_hz > 0.0 && isfinite(z->encoder_rate_hz) ? "ground_latency_s"
                                                                          : "encoder_rate_hz",
                 z->encoder_rate_hz > 0.0 && isfinite(z->encoder_rate_hz) ? z->ground_latency_s
                                                                          : z->encoder_rate_hz,
                 z->encoder_rate_hz > 0.0 && isfinite(z->encoder_rate_hz) ? ">= 0" : "> 0");
        return VDS_ERR_INPUT;
    }
    if (!(cfg->dt_s >= VDS_DRIVE_DT_MIN_S && cfg->dt_s <= VDS_DRIVE_DT_MAX_S)) {
        snprintf(err, VDS_ERRMSG_LEN, "invalid drive configuration: dt_s: value %.6g; allowed: %g "
                 "<= dt_s <= %g s", cfg->dt_s, VDS_DRIVE_DT_MIN_S, VDS_DRIVE_DT_MAX_S);
        return VDS_ERR_CONFIG;
    }
    const double dt_est =
        (double)drive_period_steps(1.0 / veh->sensors.encoder_rate_hz, cfg->dt_s) * cfg->dt_s;
    const long samples = lround(veh->sensors.ground_latency_s / dt_est);
    if (samples < VDS_EST_MAX_DELAY)
        return VDS_OK;
    snprintf(err, VDS_ERRMSG_LEN, "field 'sensors.ground_latency_s': value %.6g s is %ld samples "
             "of the estimator (%.6g s each); allowed: at most %d samples (%.6g s) for the vds "
             "driveline", veh->sensors.ground_latency_s, samples, dt_est, VDS_EST_MAX_DELAY - 1,
             (VDS_EST_MAX_DELAY - 1) * dt_est);
    return VDS_ERR_INPUT;
}

const vds_driveline vds_driveline_vds = {
    "vds",
    "the VDS on estimates from simulated sensors (estimator.h), with a sense-to-actuate latency",
    sizeof(est_state), vds_init, vds_step, vds_extras, vds_finish};
