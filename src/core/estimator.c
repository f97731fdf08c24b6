/* The VDS's inputs estimated from sensors (estimator.h; equations in docs/estimation.md). */
#include "vds/estimator.h"

#include <math.h>
#include <string.h>

#define ESTIMATOR_MAGIC 0x56444553u /* "VDES" */
#define TWO_PI 6.283185307179586

static int finite_pos(double v) { return isfinite(v) && v > 0.0; }

vds_status vds_estimator_params_default(const vds_vehicle_spec *spec, double dt_s,
                                        vds_estimator_params *p)
{
    if (!spec || !p || !finite_pos(dt_s) || vds_vehicle_check(&spec->model) != VDS_OK)
        return VDS_ERR_INVALID;
    memset(p, 0, sizeof *p);
    const vds_wheel *w0 = &spec->model.wheel[0];
    p->dt_s = dt_s;
    p->counts_per_rev = 1024.0;
    p->wheel_inertia_kg_m2 = spec->dynamics.wheel_inertia_kg_m2;
    p->q_force_N = 3000.0;
    p->q_omega_rad_s = 0.5;
    p->sigma_torque_N_m = 0.03 * w0->traction.R_z_N * w0->traction.mu_px * w0->r0_m;
    p->sigma_ax_m_s2 = 0.05;
    p->q_bias_m_s3 = 0.002;
    p->sigma_ground_m_s = 0.05;
    p->ground_delay_samples = (int)lround(0.1 / dt_s);
    if (p->ground_delay_samples > VDS_EST_MAX_DELAY - 1)
        p->ground_delay_samples = VDS_EST_MAX_DELAY - 1;
    p->free_torque_N_m = 0.02 * w0->traction.mu_px * w0->traction.R_z_N * w0->r0_m;
    p->sigma_free_m_s = 0.05;
    p->forgetting = 0.99;
    p->linear_y_max = 0.5;
    p->r0_std_prior_rel = 0.005;
    p->f_sum_tau_s = 0.3;
    p->slope_std_prior_rel = 0.5;
    p->sigma_r_rel = 0.03;
    p->traction_every = (int)lround(0.01 / dt_s) > 0 ? (int)lround(0.01 / dt_s) : 1;
    p->sigma_y = 0.02;
    p->mu_prior = w0->traction.mu_px;
    p->k_prior = w0->traction.k;
    p->mu_std_prior = 0.3;
    p->mu_std_max = 0.05;
    p->mu_fallback = 0.8 * w0->traction.mu_px;
    return VDS_OK;
}

static vds_status check_params(const vds_estimator_params *p)
{
    if (!finite_pos(p->dt_s) || p->dt_s > 1.0 || !finite_pos(p->counts_per_rev) ||
        !finite_pos(p->wheel_inertia_kg_m2) || !finite_pos(p->q_force_N) ||
        !finite_pos(p->q_omega_rad_s) || !finite_pos(p->sigma_torque_N_m) ||
        !finite_pos(p->sigma_ax_m_s2) || !finite_pos(p->q_bias_m_s3) ||
        !finite_pos(p->sigma_ground_m_s) || p->ground_delay_samples < 0 ||
        p->ground_delay_samples >= VDS_EST_MAX_DELAY || !(p->free_torque_N_m >= 0.0) ||
        !finite_pos(p->sigma_free_m_s) || !(p->forgetting > 0.5 && p->forgetting <= 1.0) ||
        !(p->linear_y_max > 0.0 && p->linear_y_max < 1.0) || !finite_pos(p->sigma_r_rel) ||
        !finite_pos(p->r0_std_prior_rel) || !finite_pos(p->slope_std_prior_rel) ||
        !(p->f_sum_tau_s >= 0.0 && p->f_sum_tau_s <= 100.0) ||
        p->traction_every < 1 || !finite_pos(p->sigma_y) || !finite_pos(p->mu_prior) ||
        !finite_pos(p->k_prior) || !finite_pos(p->mu_std_prior) || !finite_pos(p->mu_std_max) ||
        !finite_pos(p->mu_fallback))
        return VDS_ERR_INVALID;
    return VDS_OK;
}

/* Rigid-beam longitudinal and axle-share lateral load transfer coefficients (estimator.h, 3). */
static void load_transfer_setup(vds_estimator *e, const vds_vehicle_spec *spec)
{
    const size_t n = spec->model.n;
    const int na = spec->geometry.n_axles;
    double x_mean = 0.0, R_axle[VDS_MAX_AXLES] = {0}, W = 0.0;
    int on_axle[VDS_MAX_AXLES] = {0};
    for (int a = 0; a < na; ++a)
        x_mean += spec->geometry.axle_x_m[a] / (double)na;
    e->sum_x2_m2 = 0.0;
    for (int a = 0; a < na; ++a) {
        const double d = spec->geometry.axle_x_m[a] - x_mean;
        e->sum_x2_m2 += d * d;
    }
    for (size_t i = 0; i < n; ++i) {
        const int a = spec->info[i].axle - 1;
        ++on_axle[a];
        R_axle[a] += spec->model.wheel[i].traction.R_z_N;
        W += spec->model.wheel[i].traction.R_z_N;
    }
    /* the wheels' positions from the centre of mass (x forward, y left) and the unsteered
     * axles' mean position x_ref (every axle but the first, as the plant steers) */
    double Wx = 0.0, x_unsteered = 0.0;
    int n_unsteered = 0;
    for (size_t i = 0; i < n; ++i)
        Wx += spec->model.wheel[i].traction.R_z_N * spec->geometry.axle_x_m[spec->info[i].axle - 1];
    const double x_cg = Wx / W;
    for (int a = 1; a < na; ++a)
        if (on_axle[a] > 0) {
            x_unsteered += x_cg - spec->geometry.axle_x_m[a];
            ++n_unsteered;
        }
    e->x_ref_m = n_unsteered > 0 ? x_unsteered / n_unsteered : 0.0;
    const double B = spec->geometry.tread_m > 0.0 ? spec->geometry.tread_m : 1.0;
    for (size_t i = 0; i < n; ++i) {
        const int a = spec->info[i].axle - 1;
        e->x_m[i] = x_cg - spec->geometry.axle_x_m[a];
        e->y_m[i] = spec->info[i].side == VDS_SIDE_LEFT ? 0.5 * B
                    : spec->info[i].side == VDS_SIDE_RIGHT ? -0.5 * B : 0.0;
        /* a wheel carries its axle's share divided among the axle's wheels */
        e->x_rel_m[i] = (spec->geometry.axle_x_m[a] - x_mean) / (double)on_axle[a];
        e->side[i] = spec->info[i].side == VDS_SIDE_LEFT    ? 1
                     : spec->info[i].side == VDS_SIDE_RIGHT ? -1
                                                            : 0;
        e->axle_share[i] = R_axle[a] / W;
    }
}

static void wheel_observer_reset(vds_estimator *e, size_t i, double omega)
{
    e->w_x[i][0] = 0.0;
    e->w_x[i][1] = omega;
    e->w_x[i][2] = 0.0;
    memset(e->w_P[i], 0, sizeof e->w_P[i]);
    e->w_P[i][0][0] = 1e-4;
    e->w_P[i][1][1] = 1.0;
    const double F_max = e->R_z0_N[i];
    e->w_P[i][2][2] = F_max * F_max;
}

vds_status vds_estimator_init(vds_estimator *e, const vds_vehicle_spec *spec,
                              const vds_estimator_params *p, double initial_speed_m_s)
{
    if (!e)
        return VDS_ERR_INVALID;
    memset(e, 0, sizeof *e);
    if (!spec || !p || vds_vehicle_spec_check(spec) != VDS_OK || check_params(p) != VDS_OK ||
        !isfinite(initial_speed_m_s) || initial_speed_m_s < 0.0 ||
        !(spec->dynamics.h_cg_m > 0.0) || !(spec->mass_kg > 0.0))
        return VDS_ERR_INVALID;
    e->p = *p;
    e->n = spec->model.n;
    e->mass_kg = spec->mass_kg;
    e->h_cg_m = spec->dynamics.h_cg_m;
    e->tread_m = spec->geometry.tread_m > 0.0 ? spec->geometry.tread_m : 1.0;
    load_transfer_setup(e, spec);
    for (size_t i = 0; i < e->n; ++i) {
        const vds_wheel *w = &spec->model.wheel[i];
        e->R_z0_N[i] = w->traction.R_z_N;
        e->r_nom_m[i] = w->r0_m;
        wheel_observer_reset(e, i, initial_speed_m_s / w->r0_m);
        const double C = p->mu_prior * p->k_prior * w->traction.R_z_N, b = w->r0_m / C;
        e->lin[i][0] = w->r0_m;
        e->lin[i][1] = b;
        const double sr = p->r0_std_prior_rel * w->r0_m, sb = p->slope_std_prior_rel * b;
        e->lin_info[i][0][0] = 1.0 / (sr * sr); /* the prior's information */
        e->lin_info[i][1][1] = 1.0 / (sb * sb);
        e->lin_info[i][0][1] = e->lin_info[i][1][0] = 0.0;
        e->lin_eta[i][0] = e->lin_info[i][0][0] * w->r0_m;
        e->lin_eta[i][1] = e->lin_info[i][1][1] * b;
        e->mu[i] = p->mu_prior;
        e->muP[i] = p->mu_std_prior * p->mu_std_prior;
    }
    /* the low-passed F_sum starts from the vehicle's nominal resistance: starting it from the
     * first sample (the force observers not yet converged, about a sixth of the resistance)
     * made the controller spin the wheels of a vehicle without motor limits for the first
     * 0.3 s (215 kW at 40 kW asked) */
    e->F_sum_f = spec->model.F_sum_N;
    e->F_sum_n = 1;
    e->V = initial_speed_m_s;
    e->F_sum_gain = p->f_sum_tau_s > 0.0 ? fmin(1.0, p->dt_s / p->f_sum_tau_s) : 1.0;
    e->b = 0.0;
    e->P[0][0] = 1.0;
    e->P[1][1] = 0.05 * 0.05;
    for (size_t k = 0; k < VDS_EST_MAX_DELAY; ++k)
        e->V_hist[k] = initial_speed_m_s;
    e->magic = ESTIMATOR_MAGIC;
    return VDS_OK;
}

/* 3x3: P <- A P A^T + Q, for the wheel observer's A (theta, omega, F). */
static void wheel_predict(vds_estimator *e, size_t i, double T)
{
    const double dt = e->p.dt_s, J = e->p.wheel_inertia_kg_m2, r = e->r_nom_m[i];
    double *x = e->w_x[i];
    const double acc = (T - r * x[2]) / J; /* J omega' = T - r F */
    x[0] += x[1] * dt + 0.5 * acc * dt * dt;
    x[1] += acc * dt;
    const double A[3][3] = {{1.0, dt, -0.5 * r * dt * dt / J}, {0.0, 1.0, -r * dt / J}, {0.0, 0.0, 1.0}};
    const double B[3] = {0.5 * dt * dt / J, dt / J, 0.0};
    double AP[3][3], P[3][3];
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
            AP[a][b] = 0.0;
            for (int k = 0; k < 3; ++k)
                AP[a][b] += A[a][k] * e->w_P[i][k][b];
        }
    const double sT2 = e->p.sigma_torque_N_m * e->p.sigma_torque_N_m;
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
            P[a][b] = B[a] * B[b] * sT2;
            for (int k = 0; k < 3; ++k)
                P[a][b] += AP[a][k] * A[b][k];
        }
    P[1][1] += e->p.q_omega_rad_s * e->p.q_omega_rad_s * dt;
    P[2][2] += e->p.q_force_N * e->p.q_force_N * dt;
    memcpy(e->w_P[i], P, sizeof P);
}

/* The encoder angle as the measurement (H = [1 0 0]). */
static void wheel_correct(vds_estimator *e, size_t i, double theta)
{
    const double q = TWO_PI / e->p.counts_per_rev, R = q * q / 12.0;
    double (*P)[3] = e->w_P[i];
    double *x = e->w_x[i];
    const double S = P[0][0] + R, nu = theta - x[0];
    double K[3];
    for (int a = 0; a < 3; ++a)
        K[a] = P[a][0] / S;
    for (int a = 0; a < 3; ++a)
        x[a] += K[a] * nu;
    double Pn[3][3];
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
            Pn[a][b] = P[a][b] - K[a] * P[0][b];
    for (int a = 0; a < 3; ++a) /* keep it symmetric */
        for (int b = 0; b < 3; ++b)
            P[a][b] = 0.5 * (Pn[a][b] + Pn[b][a]);
}

/* A scalar measurement z = V (H = [1 0]) of the speed filter with variance R. */
static void speed_correct(vds_estimator *e, double nu, double R)
{
    const double S = e->P[0][0] + R, K0 = e->P[0][0] / S, K1 = e->P[1][0] / S;
    e->V += K0 * nu;
    e->b += K1 * nu;
    const double P00 = e->P[0][0], P01 = e->P[0][1], P11 = e->P[1][1];
    e->P[0][0] = P00 - K0 * P00;
    e->P[0][1] = e->P[1][0] = P01 - K0 * P01;
    e->P[1][1] = P11 - K1 * P01;
    for (size_t k = 0; k < VDS_EST_MAX_DELAY; ++k) /* the history moves with the estimate */
        e->V_hist[k] += K0 * nu;
}

static void speed_predict(vds_estimator *e, double a_x)
{
    const double dt = e->p.dt_s;
    e->V += (a_x - e->b) * dt;
    /* P <- A P A^T + Q with A = [[1, -dt], [0, 1]] */
    const double P00 = e->P[0][0], P01 = e->P[0][1], P11 = e->P[1][1];
    const double q_a = e->p.sigma_ax_m_s2 * dt;
    e->P[0][0] = P00 - 2.0 * dt * P01 + dt * dt * P11 + q_a * q_a;
    e->P[0][1] = e->P[1][0] = P01 - dt * P11;
    e->P[1][1] = P11 + e->p.q_bias_m_s3 * e->p.q_bias_m_s3 * dt;
    e->hist_pos = (e->hist_pos + 1u) % VDS_EST_MAX_DELAY;
    e->V_hist[e->hist_pos] = e->V;
}

/* The speed of wheel i's centre along its own heading: with the wheel at (x_i, y_i) from the
 * centre of mass (x forward, y left), steered by delta_i, and the body's lateral speed taken
 * from the unsteered axles rolling without sideslip (V_y = -r x_ref, the kinematic turn):
 *   v_i = (V_x - r y_i) cos delta_i + r (x_i - x_ref) sin delta_i.
 * In a left turn (r > 0) the left wheels are the inner ones; a steered wheel on a tight turn
 * travels faster than its axle's centre (1 / cos delta). */
static double wheel_path_speed(const vds_estimator *e, size_t i, double V_x, double yaw_rate,
                               double delta)
{
    return (V_x - yaw_rate * e->y_m[i]) * cos(delta) +
           yaw_rate * (e->x_m[i] - e->x_ref_m) * sin(delta);
}

/* The slip stiffness C = mu k R_z of wheel i from its linear-regime estimate (r0, r0 / C). */
static double wheel_slope(const vds_estimator *e, size_t i)
{
    return e->lin[i][0] / fmax(e->lin[i][1], 1e-12);
}

/* Step a of estimator.h (5): (r0, r0 / C) from V / omega = r0 (1 - s) with the law's slip for
 * F, s = g / C, g = -mu R_z ln(1 - F / (mu R_z)) (F itself at small forces, the current mu
 * otherwise): linear in x = (r0, r0 / C). Least squares with forgetting lambda in information
 * form, the prior kept at its full weight:
 *   Lambda <- lambda Lambda + (1 - lambda) Lambda_0 + H^T H / R,
 *   eta    <- lambda eta    + (1 - lambda) Lambda_0 x_0 + H^T y / R,   x = Lambda^-1 eta,
 * so Lambda >= Lambda_0 always: when the recent samples span a narrow range of g (the wheel
 * works at one slip), they fix only r0 - (r0 / C) g there and the prior fixes the rest. */
static void radius_slope_update(vds_estimator *e, size_t i, double V, double omega, double F,
                                double R_z)
{
    const vds_estimator_params *p = &e->p;
    double *x = e->lin[i], (*L)[2] = e->lin_info[i], *eta = e->lin_eta[i];
    const double r = e->r_nom_m[i], b0 = r / (p->mu_prior * p->k_prior * e->R_z0_N[i]);
    const double sr = p->r0_std_prior_rel * r, sb = p->slope_std_prior_rel * b0;
    const double L0[2] = {1.0 / (sr * sr), 1.0 / (sb * sb)}, x0[2] = {r, b0};
    const double lam = p->forgetting;
    /* the regressor: the slip the law gives for F, times C (F itself at small forces), with
     * the estimated mu when it is identifiable, else the larger of it and the prior (an
     * unidentified mu drifts down to its lower bound, and a low mu would bend g up and bias
     * the slope high: a factor 1.7 at 0.5-3 % slip) */
    const double s0 = p->mu_std_prior, mu_std = 1.0 / sqrt(e->mu_info[i] + 1.0 / (s0 * s0));
    const double mu_g = mu_std <= p->mu_std_max ? e->mu[i] : fmax(e->mu[i], p->mu_prior);
    const double q = fmin(F / (mu_g * R_z), 0.9);
    const double g = -mu_g * R_z * log1p(-q);
    const double H[2] = {1.0, -g}, R = p->sigma_r_rel * r * p->sigma_r_rel * r, y = V / omega;
    for (int a = 0; a < 2; ++a) {
        for (int c = 0; c < 2; ++c)
            L[a][c] = lam * L[a][c] + (a == c ? (1.0 - lam) * L0[a] : 0.0) + H[a] * H[c] / R;
        eta[a] = lam * eta[a] + (1.0 - lam) * L0[a] * x0[a] + H[a] * y / R;
    }
    const double det = L[0][0] * L[1][1] - L[0][1] * L[1][0];
    if (!(det > 0.0))
        return; /* cannot happen with Lambda_0 > 0; keeps the previous estimate */
    x[0] = (L[1][1] * eta[0] - L[0][1] * eta[1]) / det;
    x[1] = (L[0][0] * eta[1] - L[1][0] * eta[0]) / det;
    x[0] = fmin(fmax(x[0], 0.8 * r), 1.2 * r);
    x[1] = fmin(fmax(x[1], 0.2 * b0), 5.0 * b0); /* the slope within a factor 5 of the prior */
}

/* Step b of estimator.h (5): mu from y = F / R_z = mu (1 - e^{-C s / (mu R_z)}). */
static void peak_update(vds_estimator *e, size_t i, double V, double omega, double y, double R_z)
{
    const vds_estimator_params *p = &e->p;
    const double C = wheel_slope(e, i), s = 1.0 - V / (omega * e->lin[i][0]);
    if (!(s > 0.0))
        return; /* a braking or rolling wheel: no information on the driving peak */
    double P = fmin(e->muP[i] / p->forgetting, p->mu_std_prior * p->mu_std_prior);
    const double mu = e->mu[i];
    const double x = C * s / (mu * R_z), ex = exp(-x);
    const double y_hat = mu * (1.0 - ex);
    const double H = (1.0 - ex) - x * ex; /* dy/dmu with the slope C held */
    const double S = H * P * H + p->sigma_y * p->sigma_y;
    /* the identifiability measure: the information the sample carries on mu at the larger of
     * the estimate and the prior (a lower mu bends the law sooner and would look identifiable
     * by its own choice), accumulated with the same forgetting */
    const double mu_ref = fmax(mu, p->mu_prior), x_ref = C * s / (mu_ref * R_z);
    const double H_ref = (1.0 - exp(-x_ref)) - x_ref * exp(-x_ref);
    e->mu_info[i] = p->forgetting * e->mu_info[i] + H_ref * H_ref / (p->sigma_y * p->sigma_y);
    /* bounds: the peak is at least the largest normalized force seen lately (less its noise,
     * decaying with the same forgetting), and k = C / (mu R_z) at most 5 k_prior (a soil that
     * saturates at a tenth of a percent of slip is no soil) */
    e->y_peak[i] = fmax(y, e->y_peak[i] * p->forgetting);
    const double mu_lo = fmax(fmax(0.02, e->y_peak[i] - 2.0 * p->sigma_y), C / (5.0 * p->k_prior * R_z));
    e->mu[i] = fmin(fmax(mu + P * H / S * (y - y_hat), mu_lo), 3.0);
    e->muP[i] = P - P * H * H * P / S;
}

static void traction_update(vds_estimator *e, size_t i, double V, double omega, double F,
                            double R_z)
{
    const double y = F / R_z;
    if (y >= 0.0 && y < e->p.linear_y_max * e->mu[i])
        radius_slope_update(e, i, V, omega, F, R_z);
    peak_update(e, i, V, omega, y, R_z);
}

static int sample_ok(const vds_estimator *e, const vds_sensor_sample *z)
{
    if (!isfinite(z->a_x_m_s2) || !isfinite(z->a_y_m_s2) || !isfinite(z->yaw_rate_rad_s) ||
        (z->ground_valid && !(isfinite(z->ground_speed_m_s) && z->ground_speed_m_s >= 0.0)))
        return 0;
    for (size_t i = 0; i < e->n; ++i)
        if (!isfinite(z->counts[i]) || z->counts[i] != floor(z->counts[i]) ||
            fabs(z->counts[i]) > 9e15 || !isfinite(z->torque_N_m[i]) ||
            !(fabs(z->steer_rad[i]) < 1.4))
            return 0;
    return 1;
}

/* Loads, forces, resistance and slips into the estimate. */
static void fill_estimate(vds_estimator *e, const vds_sensor_sample *z, vds_estimate *o)
{
    const double a_x = z->a_x_m_s2 - e->b, g = e->mass_kg * e->h_cg_m;
    double sum_F = 0.0;
    o->V_x_m_s = e->V;
    o->V_std_m_s = sqrt(fmax(e->P[0][0], 0.0));
    o->a_x_bias_m_s2 = e->b;
    for (size_t i = 0; i < e->n; ++i) {
        const double d_long = e->sum_x2_m2 > 0.0 ? g * a_x * e->x_rel_m[i] / e->sum_x2_m2 : 0.0;
        const double d_lat = -(double)e->side[i] * e->axle_share[i] * g * z->a_y_m_s2 / e->tread_m;
        o->R_z_N[i] = fmax(e->R_z0_N[i] + d_long + d_lat, 0.01 * e->R_z0_N[i]);
        o->omega_rad_s[i] = e->w_x[i][1];
        o->F_x_N[i] = e->w_x[i][2];
        sum_F += o->F_x_N[i];
        o->mu_px[i] = e->mu[i];
        o->slope_N[i] = wheel_slope(e, i);
        o->k[i] = o->slope_N[i] / (o->mu_px[i] * o->R_z_N[i]);
        o->r0_m[i] = e->lin[i][0];
        /* the standard deviation mu would have from the recent information (at the larger of
         * the estimate and the prior) and the prior: identifiable when it is small enough */
        const double s0 = e->p.mu_std_prior;
        o->mu_std[i] = 1.0 / sqrt(e->mu_info[i] + 1.0 / (s0 * s0));
        o->identifiable[i] = o->mu_std[i] <= e->p.mu_std_max;
        o->v_path_m_s[i] = wheel_path_speed(e, i, e->V, z->yaw_rate_rad_s, z->steer_rad[i]);
        const double Vt = o->omega_rad_s[i] * o->r0_m[i];
        o->s[i] = Vt > 1e-6 ? 1.0 - o->v_path_m_s[i] / Vt : 0.0;
    }
    /* Eq. (2) with F_a = m a moved to the other side; low-passed in vds_estimator_update */
    o->F_sum_N = sum_F - e->mass_kg * a_x;
}

vds_status vds_estimator_update(vds_estimator *e, const vds_sensor_sample *z, vds_estimate *out)
{
    if (!e || !out)
        return VDS_ERR_INVALID;
    if (e->magic != ESTIMATOR_MAGIC || e->n < 2 || e->n > VDS_MAX_WHEELS) {
        memset(out, 0, sizeof *out);
        return VDS_ERR_INVALID;
    }
    if (!z || !sample_ok(e, z)) {
        *out = e->last;
        return VDS_ERR_INVALID;
    }
    const double q = TWO_PI / e->p.counts_per_rev;
    if (!e->started) { /* angles are measured from the first counts */
        for (size_t i = 0; i < e->n; ++i)
            e->counts0[i] = z->counts[i];
        e->started = 1;
    }
    for (size_t i = 0; i < e->n; ++i) {
        wheel_predict(e, i, z->torque_N_m[i]);
        wheel_correct(e, i, q * (z->counts[i] - e->counts0[i]));
    }
    speed_predict(e, z->a_x_m_s2);
    if (z->ground_valid) {
        const unsigned d = (unsigned)e->p.ground_delay_samples;
        const unsigned at = (e->hist_pos + VDS_EST_MAX_DELAY - d) % VDS_EST_MAX_DELAY;
        speed_correct(e, z->ground_speed_m_s - e->V_hist[at],
                      e->p.sigma_ground_m_s * e->p.sigma_ground_m_s);
    }
    for (size_t i = 0; i < e->n; ++i) /* a free-rolling wheel (no torque, no force) measures V */
        if (fabs(z->torque_N_m[i]) < e->p.free_torque_N_m &&
            fabs(e->w_x[i][2]) * e->r_nom_m[i] < e->p.free_torque_N_m)
            speed_correct(e, (e->w_x[i][1] * e->lin[i][0] -
                              wheel_path_speed(e, i, e->V, z->yaw_rate_rad_s, z->steer_rad[i])) /
                                 cos(z->steer_rad[i]),
                          e->p.sigma_free_m_s * e->p.sigma_free_m_s);
    ++e->last.samples;
    vds_estimate *o = &e->last;
    fill_estimate(e, z, o);
    /* the traction step on the means over its period (a boxcar decimation: it divides the
     * force observer's noise in the regressor, which would otherwise bias the slope, by the
     * square root of traction_every; a mean of a linear relation keeps it) */
    e->acc_n += 1.0;
    for (size_t i = 0; i < e->n; ++i) {
        e->acc_v[i] += o->v_path_m_s[i];
        e->acc_omega[i] += e->w_x[i][1];
        e->acc_F[i] += o->F_x_N[i];
        e->acc_R[i] += o->R_z_N[i];
    }
    if (o->samples % (unsigned)e->p.traction_every == 0) {
        const double m = 1.0 / e->acc_n;
        for (size_t i = 0; i < e->n; ++i) {
            const double v_i = m * e->acc_v[i];
            if (v_i > 0.3 && m * e->acc_omega[i] * e->r_nom_m[i] > 0.3)
                traction_update(e, i, v_i, m * e->acc_omega[i], m * e->acc_F[i], m * e->acc_R[i]);
            e->acc_v[i] = e->acc_omega[i] = e->acc_F[i] = e->acc_R[i] = 0.0;
        }
        e->acc_n = 0.0;
    }
    fill_estimate(e, z, o);
    /* the resistance low-passed with f_sum_tau_s: the force observers' sum and the IMU's m a_x
     * are each noisy by kilonewtons per sample, and the optimizer would chase that noise */
    e->F_sum_f = e->F_sum_n++ > 0 ? e->F_sum_f + e->F_sum_gain * (o->F_sum_N - e->F_sum_f)
                                  : o->F_sum_N;
    o->F_sum_N = e->F_sum_f;
    *out = *o;
    return VDS_OK;
}

vds_status vds_estimate_to_input(const vds_estimator *e, const vds_estimate *est,
                                 double omega0_rad_s, vds_controller_input *in)
{
    if (!e || !est || !in || e->magic != ESTIMATOR_MAGIC)
        return VDS_ERR_INVALID;
    memset(in, 0, sizeof *in);
    for (size_t i = 0; i < e->n; ++i) {
        if (est->identifiable[i]) {
            in->mu_px[i] = est->mu_px[i];
            in->k[i] = est->k[i];
        } else { /* the fallback: a conservative mu, the identified slope */
            in->mu_px[i] = e->p.mu_fallback;
            in->k[i] = fmin(fmax(est->slope_N[i] / (e->p.mu_fallback * est->R_z_N[i]), VDS_K_MIN),
                            VDS_K_MAX);
        }
        /* the optimizer has one vehicle speed: each wheel's radius scaled by V_x / v_i keeps
         * its own path in a turn (what vds-oracle does with the true speeds) */
        const double path = est->V_x_m_s > 0.5 && est->v_path_m_s[i] > 0.5
                                ? fmin(fmax(est->V_x_m_s / est->v_path_m_s[i], 0.5), 2.0)
                                : 1.0;
        in->r0_m[i] = fmin(fmax(est->r0_m[i] * path, VDS_R0_MIN_M), VDS_R0_MAX_M);
        in->R_z_N[i] = fmin(fmax(est->R_z_N[i], VDS_R_Z_MIN_N), VDS_R_Z_MAX_N);
    }
    in->F_sum_N = fmin(fmax(est->F_sum_N, -VDS_F_SUM_MAX_N), VDS_F_SUM_MAX_N);
    in->omega0_rad_s = omega0_rad_s;
    return VDS_OK;
}
