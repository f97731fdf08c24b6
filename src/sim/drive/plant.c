/* The time-domain vehicle: body, wheels, loads and the implicit step (drive_plant.h). */
#include "vds/drive_plant.h"

#include <math.h>
#include <string.h>

#include "vds/drive_tyre.h"

vds_status vds_plant_init(vds_plant *p, const vds_vehicle_spec *veh)
{
    if (!p)
        return VDS_ERR_INVALID;
    memset(p, 0, sizeof *p);
    if (!veh || vds_vehicle_spec_check(veh) != VDS_OK)
        return VDS_ERR_INVALID;
    const size_t n = veh->model.n;
    const vds_geometry *g = &veh->geometry;
    const vds_dynamics *d = &veh->dynamics;
    if (g->n_axles < 2 || !(g->wheelbase_m > 0.0) || !(g->tread_m > 0.0) ||
        !(g->cornering_stiffness_N_rad > 0.0) || !(veh->model.F_sum_N >= 0.0) ||
        !(d->yaw_inertia_kg_m2 > 0.0) || !(d->wheel_inertia_kg_m2 > 0.0) || !(d->sigma_x_m > 0.0) ||
        !(d->sigma_y_m > 0.0) || !(d->h_cg_m > 0.0))
        return VDS_ERR_INVALID;
    p->n = n;
    p->mass_kg = veh->mass_kg;
    p->yaw_inertia_kg_m2 = d->yaw_inertia_kg_m2;
    p->J_kg_m2 = d->wheel_inertia_kg_m2;
    p->sigma_x_m = d->sigma_x_m;
    p->sigma_y_m = d->sigma_y_m;
    p->C_alpha_N_rad = g->cornering_stiffness_N_rad;
    p->h_cg_m = d->h_cg_m;
    p->F_res_N = veh->model.F_sum_N;
    /* centre of mass behind axle 1 from the static loads */
    double W = 0.0, Wx = 0.0, axle_load[VDS_MAX_AXLES] = {0};
    int axle_wheels[VDS_MAX_AXLES] = {0};
    for (size_t i = 0; i < n; ++i) {
        const int a = veh->info[i].axle - 1;
        const double R = veh->model.wheel[i].traction.R_z_N;
        W += R;
        Wx += R * g->axle_x_m[a];
        axle_load[a] += R;
        ++axle_wheels[a];
    }
    const double x_cg = Wx / W;
    /* longitudinal transfer over equally stiff axles: dR_a = -m a h (x_a - xbar) / sum (x - xbar)^2 */
    double xbar = 0.0, S2 = 0.0, x_unsteered = 0.0;
    int na = 0, n_unsteered = 0;
    for (int a = 0; a < g->n_axles; ++a) {
        if (axle_wheels[a] == 0)
            continue;
        xbar += x_cg - g->axle_x_m[a];
        ++na;
        if (a > 0) {
            x_unsteered += x_cg - g->axle_x_m[a];
            ++n_unsteered;
        }
    }
    xbar /= na;
    for (int a = 0; a < g->n_axles; ++a)
        if (axle_wheels[a] > 0)
            S2 += (x_cg - g->axle_x_m[a] - xbar) * (x_cg - g->axle_x_m[a] - xbar);
    if (!(S2 > 0.0) || n_unsteered == 0 || axle_wheels[0] == 0)
        return VDS_ERR_INVALID;
    p->x_ref_m = x_unsteered / n_unsteered;
    p->L_m = x_cg - p->x_ref_m; /* axle 1 is at x = x_cg */
    const double B = g->tread_m;
    for (size_t i = 0; i < n; ++i) {
        const int a = veh->info[i].axle - 1;
        const vds_wheel *w = &veh->model.wheel[i];
        p->x_m[i] = x_cg - g->axle_x_m[a];
        p->y_m[i] = veh->info[i].side == VDS_SIDE_LEFT    ? 0.5 * B
                    : veh->info[i].side == VDS_SIDE_RIGHT ? -0.5 * B
                                                          : 0.0;
        p->steered[i] = a == 0;
        p->R_z_static_N[i] = w->traction.R_z_N;
        p->law[i] = w->traction.law;
        p->r0_m[i] = w->r0_m;
        p->dRz_dax[i] = -veh->mass_kg * p->h_cg_m * (p->x_m[i] - xbar) / S2 / axle_wheels[a];
        /* a_y > 0 (to the left) loads the right wheels */
        if (veh->info[i].side != VDS_SIDE_CENTER && B > 0.0) {
            int pair = 0;
            for (size_t j = 0; j < n; ++j)
                pair += veh->info[j].axle == veh->info[i].axle &&
                        veh->info[j].side == veh->info[i].side;
            const double share = veh->mass_kg * p->h_cg_m / B * axle_load[a] / W / pair;
            p->dRz_day[i] = veh->info[i].side == VDS_SIDE_RIGHT ? share : -share;
        }
    }
    return VDS_OK;
}

void vds_plant_steer(const vds_plant *p, double kappa, double *delta)
{
    if (!p || !delta || p->n > VDS_MAX_WHEELS)
        return;
    for (size_t i = 0; i < p->n; ++i)
        delta[i] = p->steered[i] ? atan2(p->L_m * kappa, 1.0 - p->y_m[i] * kappa) : 0.0;
}

static void contact(const vds_plant *p, double Vx, double Vy, double r, size_t i, double c,
                    double sn, double *v_l, double *v_c)
{
    const double vx = Vx - r * p->y_m[i], vy = Vy + r * p->x_m[i];
    *v_l = vx * c + vy * sn;
    *v_c = -vx * sn + vy * c;
}

void vds_plant_contact_velocity(const vds_plant *p, const vds_plant_state *s, size_t i,
                                double *v_l, double *v_c)
{
    if (!v_l || !v_c)
        return;
    if (!p || !s || i >= p->n || i >= VDS_MAX_WHEELS) {
        *v_l = *v_c = NAN;
        return;
    }
    contact(p, s->V_x_m_s, s->V_y_m_s, s->r_rad_s, i, cos(s->delta_rad[i]), sin(s->delta_rad[i]),
            v_l, v_c);
}

double vds_plant_kinetic_energy(const vds_plant *p, const vds_plant_state *s)
{
    if (!p || !s || p->n > VDS_MAX_WHEELS)
        return NAN;
    double E = 0.5 * p->mass_kg * (s->V_x_m_s * s->V_x_m_s + s->V_y_m_s * s->V_y_m_s) +
               0.5 * p->yaw_inertia_kg_m2 * s->r_rad_s * s->r_rad_s;
    for (size_t i = 0; i < p->n; ++i)
        E += 0.5 * p->J_kg_m2 * s->omega_rad_s[i] * s->omega_rad_s[i];
    return E;
}

/* Per-wheel quantities of one step. */
typedef struct {
    double cd, sd;           /* cos, sin of the steer angle */
    double v_l0, v_c0;       /* contact speeds at the start */
    double F0, dF, Fy, s0;   /* tyre force at the start state and its slope */
    double p, q;             /* s1 = p + q omega1 */
    double brake;            /* signed brake torque (opposes the spin) */
    double s_lim, a_lim;
} wheel_step;

/* Everything up to the wheel responses omega_i = c_i + d_i T_i. */
static void linearize(const vds_plant *p, vds_plant_state *s, const vds_plant_soil *soil,
                      const vds_plant_drive *drive, double dt, wheel_step *w, double *c, double *d)
{
    const double J = p->J_kg_m2;
    for (size_t i = 0; i < p->n; ++i) {
        wheel_step *q = &w[i];
        double R = p->R_z_static_N[i] + p->dRz_dax[i] * s->a_x_m_s2 + p->dRz_day[i] * s->a_y_m_s2;
        R = fmax(R, 0.05 * p->R_z_static_N[i]);
        s->R_z_N[i] = R;
        const vds_traction t = {p->law[i], soil->mu_px[i], R, soil->k[i]};
        q->s_lim = vds_tyre_slip_limit(&t);
        q->a_lim = q->s_lim * soil->mu_px[i] * R * soil->k[i] / p->C_alpha_N_rad;
        q->cd = p->steered[i] ? cos(s->delta_rad[i]) : 1.0;
        q->sd = p->steered[i] ? sin(s->delta_rad[i]) : 0.0;
        contact(p, s->V_x_m_s, s->V_y_m_s, s->r_rad_s, i, q->cd, q->sd, &q->v_l0, &q->v_c0);
        vds_tyre_force tf;
        vds_tyre_forces(&t, p->C_alpha_N_rad, s->s[i], s->alpha[i], &tf);
        q->F0 = tf.F_x_N;
        q->dF = tf.dFx_ds_N;
        q->Fy = tf.F_y_N;
        q->s0 = s->s[i];
        const double r = soil->r_m[i], w0 = s->omega_rad_s[i];
        vds_tyre_relax_coefficients(s->s[i], w0, r, q->v_l0, p->sigma_x_m, dt, &q->p, &q->q);
        /* r F_lin(omega1) = a + b omega1 with F_lin = F0 + F' (p + q omega1 - s0) */
        const double a = r * (q->F0 + q->dF * (q->p - q->s0)), b = r * q->dF * q->q;
        q->brake = fabs(w0) > 0.5 ? copysign(drive->brake_N_m[i], w0) : 0.0;
        d[i] = 1.0 / (J / dt + b);
        c[i] = (J * w0 / dt - q->brake - a) * d[i];
    }
}

/* Body update with the implicit Coulomb resistance; returns the resistance impulse/dt (body axes). */
static void move_body(const vds_plant *p, vds_plant_state *s, const double *Fbx, const double *Fby,
                      double dt, double *Fr_x, double *Fr_y)
{
    double Fx = 0.0, Fy = 0.0, M = 0.0;
    for (size_t i = 0; i < p->n; ++i) {
        Fx += Fbx[i];
        Fy += Fby[i];
        M += p->x_m[i] * Fby[i] - p->y_m[i] * Fbx[i];
    }
    const double m = p->mass_kg;
    double vx = s->V_x_m_s + dt * (Fx / m + s->r_rad_s * s->V_y_m_s);
    double vy = s->V_y_m_s + dt * (Fy / m - s->r_rad_s * s->V_x_m_s);
    const double v = hypot(vx, vy), j = p->F_res_N * dt / m;
    *Fr_x = *Fr_y = 0.0;
    if (v <= j) { /* the resistance holds the vehicle */
        *Fr_x = m * vx / dt;
        *Fr_y = m * vy / dt;
        vx = vy = 0.0;
    } else if (v > 0.0) {
        *Fr_x = p->F_res_N * vx / v;
        *Fr_y = p->F_res_N * vy / v;
        vx -= j * vx / v;
        vy -= j * vy / v;
    }
    s->a_x_m_s2 = (Fx - *Fr_x) / m;
    s->a_y_m_s2 = (Fy - *Fr_y) / m;
    s->V_x_m_s = vx;
    s->V_y_m_s = vy;
    s->r_rad_s += dt * M / p->yaw_inertia_kg_m2;
    s->F_res_N = hypot(*Fr_x, *Fr_y);
}

void vds_plant_step(const vds_plant *p, vds_plant_state *s, const vds_plant_soil *soil,
                    vds_plant_drive *drive, double dt, vds_plant_flows *flows)
{
    if (!p || !s || !soil || !drive || p->n < 2 || p->n > VDS_MAX_WHEELS || !(dt > 0.0) ||
        (drive->tree && drive->tree->n_wheels != p->n))
        return;
    const size_t n = p->n;
    wheel_step w[VDS_MAX_WHEELS];
    double c[VDS_MAX_WHEELS] = {0}, d[VDS_MAX_WHEELS] = {0}, T[VDS_MAX_WHEELS], om1[VDS_MAX_WHEELS];
    double om_mid[VDS_MAX_WHEELS], Fbx[VDS_MAX_WHEELS], Fby[VDS_MAX_WHEELS];
    linearize(p, s, soil, drive, dt, w, c, d);
    if (drive->tree) {
        vds_diff_tree_solve(drive->tree, c, d, drive->T_motor_N_m[0], T, om1);
    } else {
        for (size_t i = 0; i < n; ++i) {
            T[i] = drive->T_motor_N_m[i];
            om1[i] = c[i] + d[i] * T[i];
        }
    }
    for (size_t i = 0; i < n; ++i) {
        const wheel_step *q = &w[i];
        const double s1 = q->p + q->q * om1[i];
        s->F_x_N[i] = q->F0 + q->dF * (s1 - q->s0); /* the force the spin equation used */
        s->F_y_N[i] = q->Fy;
        s->s[i] = fmax(-q->s_lim, fmin(q->s_lim, s1)); /* beyond: the contact slides */
        om_mid[i] = 0.5 * (s->omega_rad_s[i] + om1[i]);
        s->omega_rad_s[i] = om1[i];
        s->T_wheel_N_m[i] = T[i];
        Fbx[i] = s->F_x_N[i] * q->cd - s->F_y_N[i] * q->sd;
        Fby[i] = s->F_x_N[i] * q->sd + s->F_y_N[i] * q->cd;
    }
    const double Vx0 = s->V_x_m_s, Vy0 = s->V_y_m_s;
    double Fr_x, Fr_y;
    move_body(p, s, Fbx, Fby, dt, &Fr_x, &Fr_y);
    s->psi_rad += dt * s->r_rad_s;
    const double cp = cos(s->psi_rad), sp = sin(s->psi_rad);
    s->X_m += dt * (s->V_x_m_s * cp - s->V_y_m_s * sp);
    s->Y_m += dt * (s->V_x_m_s * sp + s->V_y_m_s * cp);
    s->t_s += dt;
    double E_motor = 0.0, E_slip = 0.0, E_lat = 0.0, E_brake = 0.0, P_wheels = 0.0, P_back = 0.0;
    for (size_t i = 0; i < n; ++i) {
        const wheel_step *q = &w[i];
        double v_l1, v_c1;
        contact(p, s->V_x_m_s, s->V_y_m_s, s->r_rad_s, i, q->cd, q->sd, &v_l1, &v_c1);
        const double a1 = vds_tyre_relax_lateral(s->alpha[i], v_c1, v_l1, p->sigma_y_m, dt);
        s->alpha[i] = fmax(-q->a_lim, fmin(q->a_lim, a1));
        s->v_l_m_s[i] = v_l1;
        s->v_c_m_s[i] = v_c1;
        const double v_l_mid = 0.5 * (q->v_l0 + v_l1), v_c_mid = 0.5 * (q->v_c0 + v_c1);
        E_slip += s->F_x_N[i] * (soil->r_m[i] * om_mid[i] - v_l_mid) * dt;
        E_lat -= s->F_y_N[i] * v_c_mid * dt;
        E_brake += q->brake * om_mid[i] * dt;
        const double P = T[i] * om_mid[i];
        P_wheels += P;
        if (P < 0.0)
            P_back -= P;
        if (!drive->tree)
            E_motor += P * dt;
    }
    if (!flows)
        return;
    flows->differential = 0.0;
    if (drive->tree) {
        E_motor = drive->T_motor_N_m[0] * vds_diff_tree_root_speed(drive->tree, om_mid) * dt;
        flows->differential = vds_diff_tree_loss(drive->tree, om_mid) * dt;
    }
    flows->motor = E_motor;
    flows->slip = E_slip;
    flows->lateral = E_lat;
    flows->brake = E_brake;
    flows->resistance =
        (Fr_x * 0.5 * (Vx0 + s->V_x_m_s) + Fr_y * 0.5 * (Vy0 + s->V_y_m_s)) * dt;
    flows->circulating = P_wheels > 0.0 ? P_back * dt : 0.0;
}
