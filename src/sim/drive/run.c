/* vds drive: one driveline's run with its metrics, the steady state, all drivelines (drive.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "drive_impl.h"
#include "sim_impl.h"
#include "vds/drive_plant.h"

#define N_GLOBAL_COLUMNS 14
#define N_WHEEL_COLUMNS 13

static const char *const global_columns[N_GLOBAL_COLUMNS] = {
    "t_s", "s_m", "X_m", "Y_m", "psi_rad", "V_x_m_s", "V_y_m_s", "r_rad_s", "path_offset_m",
    "kappa_cmd_1_m", "omega0_demand_rad_s", "power_demand_W", "motor_power_W",
    "central_motor_N_m"};
static const char *const wheel_columns[N_WHEEL_COLUMNS] = {
    "omega_rad_s", "s", "s_kin", "alpha", "F_x_N", "F_y_N", "R_z_N", "T_N_m", "T_cmd_N_m",
    "brake_N_m", "mu_px", "r_m", "delta_rad"};

size_t vds_drive_series_columns(size_t n_wheels)
{
    return N_GLOBAL_COLUMNS + N_WHEEL_COLUMNS * (n_wheels < VDS_MAX_WHEELS ? n_wheels : VDS_MAX_WHEELS);
}

void vds_drive_series_column_name(const vds_vehicle_spec *veh, size_t j, char *buf, size_t cap)
{
    if (!buf || cap == 0)
        return;
    if (j < N_GLOBAL_COLUMNS) {
        snprintf(buf, cap, "%s", global_columns[j]);
        return;
    }
    j -= N_GLOBAL_COLUMNS;
    const size_t i = j / N_WHEEL_COLUMNS;
    if (!veh || i >= veh->model.n || i >= VDS_MAX_WHEELS) {
        buf[0] = '\0';
        return;
    }
    snprintf(buf, cap, "%.31s_%s", veh->info[i].name, wheel_columns[j % N_WHEEL_COLUMNS]);
}

void vds_drive_series_free(vds_drive_series *s)
{
    if (!s)
        return;
    free(s->data);
    memset(s, 0, sizeof *s);
}

/* Values a series may hold (the configuration's cap), and rows. */
static size_t series_max_values(const vds_drive_config *cfg)
{
    return cfg->series_max_values ? cfg->series_max_values : VDS_DRIVE_SERIES_MAX_VALUES;
}

static size_t series_max_rows(const vds_drive_series *ser, const vds_drive_config *cfg)
{
    return series_max_values(cfg) / ser->n_cols;
}

static vds_status series_add(vds_drive_series *ser, const drive_sim *s)
{
    const size_t n = s->plant.n;
    if (ser->n_rows == ser->cap_rows) {
        const size_t max_rows = series_max_rows(ser, s->cfg);
        if (ser->cap_rows >= max_rows)
            return VDS_ERR_CONFIG; /* the cap: the caller says so */
        size_t cap = ser->cap_rows ? 2 * ser->cap_rows : 1024;
        if (cap > max_rows)
            cap = max_rows;
        double *d = realloc(ser->data, cap * ser->n_cols * sizeof(double));
        if (!d)
            return VDS_ERR_NOMEM;
        ser->data = d;
        ser->cap_rows = cap;
    }
    double *row = ser->data + ser->n_rows * ser->n_cols;
    const vds_plant_state *p = &s->st;
    const double g[N_GLOBAL_COLUMNS] = {
        p->t_s, s->s_ref, p->X_m, p->Y_m, p->psi_rad, p->V_x_m_s, p->V_y_m_s, p->r_rad_s,
        s->offset, s->kappa, s->driver.demand.omega0_rad_s, s->driver.demand.power_W,
        s->P_motor_W, s->layout.individual_motors ? 0.0 : s->T_motor[0]};
    memcpy(row, g, sizeof g);
    for (size_t i = 0; i < n; ++i) {
        const double Vt = p->omega_rad_s[i] * s->soil.r_m[i];
        const double w[N_WHEEL_COLUMNS] = {
            p->omega_rad_s[i], p->s[i], (Vt - p->v_l_m_s[i]) / fmax(fabs(Vt), 0.1), p->alpha[i],
            p->F_x_N[i], p->F_y_N[i], p->R_z_N[i], p->T_wheel_N_m[i],
            s->layout.individual_motors ? s->cmd.torque_cmd_N_m[i] : 0.0, s->cmd.brake_N_m[i],
            s->soil.mu_px[i], s->soil.r_m[i], p->delta_rad[i]};
        memcpy(row + N_GLOBAL_COLUMNS + i * N_WHEEL_COLUMNS, w, sizeof w);
    }
    ++ser->n_rows;
    return VDS_OK;
}

/* Running sums of a run (the energies are the watch's). */
typedef struct {
    double E_circ;
    double path_sq, path_max, stuck_s;
    size_t stuck_events;
} sums;

static void add_step(sums *a, const drive_sim *s)
{
    a->E_circ += s->flows.circulating;
    a->path_sq += s->offset * s->offset * s->dt;
    a->path_max = fmax(a->path_max, fabs(s->offset));
    if (hypot(s->st.V_x_m_s, s->st.V_y_m_s) < 0.1) { /* stuck: below 0.1 m/s for over 2 s */
        const double before = a->stuck_s;
        a->stuck_s += s->dt;
        if (before <= 2.0 && a->stuck_s > 2.0)
            ++a->stuck_events;
    } else {
        a->stuck_s = 0.0;
    }
}

static void finish_metrics(vds_drive_metrics *m, const sums *a, const drive_watch *w,
                           const drive_sim *s, double s0, double V_a_star)
{
    const double T = s->st.t_s;
    m->steps = s->step;
    m->time_s = T;
    m->distance_m = s->s_ref - s0;
    m->V_mean_m_s = T > 0.0 ? m->distance_m / T : NAN;
    m->eta_mean = m->V_mean_m_s / V_a_star;
    m->motor_energy_J = w->E_motor;
    m->energy_Wh_per_km = m->distance_m > 1.0 ? w->E_motor / 3600.0 / (m->distance_m / 1000.0) : NAN;
    m->motor_power_mean_W = w->E_motor / T;
    m->slip_power_loss_mean_W = w->E_slip / T;
    m->lateral_power_loss_mean_W = w->E_lat / T;
    m->circulating_power_mean_W = a->E_circ / T;
    m->brake_power_loss_mean_W = w->E_brake / T;
    m->differential_power_loss_mean_W = w->E_diff / T;
    m->resistance_power_mean_W = w->E_res / T;
    m->kinetic_energy_change_J = vds_plant_kinetic_energy(&s->plant, &s->st) - w->KE0_J;
    double E_ref;
    const double residual = drive_watch_residual(w, s, &E_ref);
    m->energy_balance_error = E_ref > 0.0 ? residual / E_ref : 0.0;
    m->stuck_events = a->stuck_events;
    m->path_rms_m = sqrt(a->path_sq / T);
    m->path_max_m = a->path_max;
    m->differential_unresolved = s->tree.unresolved;
    m->terrain_beyond_grid = s->track.beyond_grid;
    m->n_extras = s->dl->extras ? s->dl->extras(s->dl_state, m->extra, VDS_DRIVE_MAX_EXTRAS) : 0;
}

/* The operating point and the simulation of driveline k; on failure nothing is left to free. */
static vds_status start_run(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                            const vds_course *course, const vds_drive_config *cfg, size_t k,
                            unsigned long seed, drive_op *op, drive_sim **out, char *err)
{
    *out = NULL;
    vds_status st = drive_operating_point(veh, cfg, op, err);
    if (st != VDS_OK)
        return st;
    drive_sim *s = malloc(sizeof *s);
    if (!s) {
        snprintf(err, VDS_ERRMSG_LEN, "out of memory");
        return VDS_ERR_NOMEM;
    }
    st = drive_sim_init(s, veh, ter, course, cfg, k, seed, op, err);
    if (st != VDS_OK) {
        drive_sim_free(s);
        free(s);
        return st;
    }
    *out = s;
    return VDS_OK;
}

/* The series' interval and a first look at its size: the rows the run would take at its start
 * speed against VDS_DRIVE_SERIES_MAX_VALUES. */
static vds_status series_start(vds_drive_series *ser, const drive_sim *s, long every, double V0,
                               char *err)
{
    memset(ser, 0, sizeof *ser);
    ser->n_cols = vds_drive_series_columns(s->plant.n);
    ser->every_s = (double)every * s->dt;
    const double rows = s->cfg->distance_m / fmax(V0, 0.1) / ser->every_s + 1.0;
    if (rows <= (double)series_max_rows(ser, s->cfg))
        return VDS_OK;
    snprintf(err, VDS_ERRMSG_LEN, "time series: %.3g m at %.3g m/s every %.6g s is about %.3g rows "
             "of %zu values; allowed: at most %zu values (%.4g MiB) per driveline: a longer "
             "sampling interval (series_every_s, --csv-every) or a shorter distance",
             s->cfg->distance_m, V0, ser->every_s, rows, ser->n_cols, series_max_values(s->cfg),
             (double)series_max_values(s->cfg) * (double)sizeof(double) / 1048576.0);
    return VDS_ERR_CONFIG;
}

/* The stepping of a run until the distance, stuck_abort_s, the time limit, a fault or an error. */
static vds_status run_loop(drive_sim *s, drive_watch *w, sums *a, vds_drive_metrics *m,
                           vds_drive_series *series, long every, double t_max, char *err)
{
    const vds_drive_config *cfg = s->cfg;
    const double s0 = s->s_ref;
    vds_status st = VDS_OK;
    for (;;) {
        if (series && s->step % every == 0 && (st = series_add(series, s)) != VDS_OK) {
            if (st == VDS_ERR_CONFIG)
                snprintf(err, VDS_ERRMSG_LEN, "driveline %s: time series: %zu rows of %zu values "
                         "at t = %.6g s; allowed: at most %zu values (%.4g MiB) per driveline: a "
                         "longer sampling interval (series_every_s, --csv-every, now %.6g s) or a "
                         "shorter distance", s->dl->name, series->n_rows, series->n_cols,
                         s->st.t_s, series_max_values(cfg),
                         (double)series_max_values(cfg) * (double)sizeof(double) / 1048576.0,
                         series->every_s);
            break;
        }
        if ((st = drive_sim_step(s)) != VDS_OK)
            break;
        add_step(a, s);
        if (drive_watch_step(w, s) != DRIVE_OK) {
            st = VDS_ERR_NO_CONVERGENCE;
            break;
        }
        if (cfg->progress && s->step % 1000 == 0)
            cfg->progress(fmin(1.0, fmax(0.0, (s->s_ref - s0) / cfg->distance_m)), s->st.t_s,
                          cfg->progress_ctx);
        if (s->s_ref - s0 >= cfg->distance_m) {
            m->completed = 1;
            break;
        }
        if (a->stuck_s >= cfg->stuck_abort_s) {
            m->ended_stuck = 1;
            break;
        }
        if (s->st.t_s >= t_max)
            break;
    }
    if (st != VDS_OK && st != VDS_ERR_CONFIG && st != VDS_ERR_NO_CONVERGENCE)
        snprintf(err, VDS_ERRMSG_LEN, "driveline %s: %s", s->dl->name, vds_status_message(st));
    return st;
}

vds_status vds_drive_run_one(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                             const vds_course *course, const vds_drive_config *cfg, size_t k,
                             unsigned long seed, vds_drive_metrics *m, vds_drive_series *series,
                             char *err)
{
    char spare[VDS_ERRMSG_LEN];
    if (!err)
        err = spare;
    if (series)
        memset(series, 0, sizeof *series);
    if (!m) {
        snprintf(err, VDS_ERRMSG_LEN, "vds_drive_run_one: the metrics are NULL");
        return VDS_ERR_INVALID;
    }
    memset(m, 0, sizeof *m);
    m->V_steady_m_s = NAN;
    vds_status st = drive_check_inputs(veh, ter, course, cfg, err);
    drive_op op;
    drive_sim *s = NULL;
    if (st == VDS_OK)
        st = start_run(veh, ter, course, cfg, k, seed, &op, &s, err);
    const long every = st == VDS_OK ? drive_period_steps(cfg->series_every_s, cfg->dt_s) : 1;
    if (st == VDS_OK && series)
        st = series_start(series, s, every, op.V_x_m_s, err);
    if (st != VDS_OK) {
        if (s)
            drive_sim_free(s);
        free(s);
        return m->status = st;
    }
    const double t_max = cfg->time_limit_s > 0.0
                             ? cfg->time_limit_s
                             : fmax(120.0, 20.0 * cfg->distance_m / fmax(op.V_x_m_s, 0.1));
    const double s0 = s->s_ref;
    sums a;
    memset(&a, 0, sizeof a);
    drive_watch w;
    drive_watch_init(&w, s);
    st = run_loop(s, &w, &a, m, series, every, t_max, err);
    const double V_a_star = veh->model.omega0_rad_s * vds_rolling_radius_base(&veh->model);
    finish_metrics(m, &a, &w, s, s0, V_a_star);
    if (st == VDS_OK && drive_watch_finish(&w, s, m) != DRIVE_OK)
        st = VDS_ERR_NO_CONVERGENCE;
    if (st == VDS_ERR_NO_CONVERGENCE) {
        char who[64];
        snprintf(who, sizeof who, "driveline %s", s->dl->name);
        drive_watch_message(&w, s, who, err);
    }
    m->status = st;
    drive_sim_free(s);
    free(s);
    return st;
}

/* The steady state's values from the simulation's last step. */
static void steady_from(vds_drive_steady_state *out, const drive_sim *s)
{
    const vds_plant_state *p = &s->st;
    out->t_s = p->t_s;
    out->V_m_s = hypot(p->V_x_m_s, p->V_y_m_s);
    out->yaw_rate_rad_s = p->r_rad_s;
    out->motor_power_W = s->P_motor_W;
    out->circulating_power_W = s->flows.circulating / s->dt;
    for (size_t i = 0; i < s->plant.n; ++i) {
        out->s[i] = p->s[i];
        out->F_x_N[i] = p->F_x_N[i];
        out->F_y_N[i] = p->F_y_N[i];
        out->R_z_N[i] = p->R_z_N[i];
        out->T_N_m[i] = p->T_wheel_N_m[i];
        out->omega_rad_s[i] = p->omega_rad_s[i];
    }
}

vds_status vds_drive_steady(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                            const vds_course *course, const vds_drive_config *cfg, size_t k,
                            vds_drive_steady_state *out, char *err)
{
    char spare[VDS_ERRMSG_LEN];
    if (!err)
        err = spare;
    if (!out) {
        snprintf(err, VDS_ERRMSG_LEN, "vds_drive_steady: the output is NULL");
        return VDS_ERR_INVALID;
    }
    memset(out, 0, sizeof *out);
    out->V_m_s = NAN;
    vds_status st = drive_check_inputs(veh, ter, course, cfg, err);
    if (st != VDS_OK)
        return st;
    vds_terrain_spec uniform;
    vds_track_uniform_spec(ter, veh, &uniform);
    drive_op op;
    st = drive_operating_point(veh, cfg, &op, err);
    /* a straight or a circle long enough for steady_max_s; for a course file (no steady state
     * along a varying course) a straight */
    vds_course own;
    memset(&own, 0, sizeof own);
    if (st == VDS_OK) {
        char text[64];
        snprintf(text, sizeof text, course->kind == VDS_COURSE_CIRCLE ? "circle:%.17g" : "straight",
                 course->radius_m);
        const double len = fmin(VDS_COURSE_MAX_M, 2.0 * cfg->steady_max_s * op.V_x_m_s + 100.0);
        st = vds_course_make(text, len, 100.0, &own, err);
    }
    vds_drive_config c = *cfg;
    c.distance_m = own.length_m; /* the steady run's own course (its table reaches it) */
    drive_sim *s = NULL;
    if (st == VDS_OK)
        st = start_run(veh, &uniform, &own, &c, k, cfg->seed, &op, &s, err);
    if (st != VDS_OK) {
        vds_course_free(&own);
        return st;
    }
    drive_watch w;
    drive_watch_init(&w, s);
    const long per_second = drive_period_steps(1.0, cfg->dt_s);
    double V_before = NAN;
    const double end = own.length_m - 10.0;
    while (st == VDS_OK && s->st.t_s < cfg->steady_max_s && s->s_ref < end) {
        if ((st = drive_sim_step(s)) != VDS_OK)
            break;
        if (drive_watch_step(&w, s) != DRIVE_OK) {
            st = VDS_ERR_NO_CONVERGENCE;
            break;
        }
        if (s->step % per_second == 0) {
            const double Vn = hypot(s->st.V_x_m_s, s->st.V_y_m_s);
            if (s->st.t_s >= 5.0 && fabs(Vn - V_before) <= 1e-6 * Vn) {
                out->converged = 1;
                break;
            }
            V_before = Vn;
        }
    }
    steady_from(out, s);
    if (st == VDS_ERR_NO_CONVERGENCE) {
        char who[64];
        snprintf(who, sizeof who, "steady state of %s", s->dl->name);
        drive_watch_message(&w, s, who, err);
        out->converged = 0;
    } else if (st != VDS_OK) {
        snprintf(err, VDS_ERRMSG_LEN, "steady state of %s: %s", s->dl->name, vds_status_message(st));
    }
    drive_sim_free(s);
    free(s);
    vds_course_free(&own);
    return st;
}

vds_status vds_drive_steady_metrics(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                                    const vds_course *course, const vds_drive_config *cfg,
                                    size_t k, vds_drive_metrics *m, char *err)
{
    if (!m) {
        if (err)
            snprintf(err, VDS_ERRMSG_LEN, "vds_drive_steady_metrics: the metrics are NULL");
        return VDS_ERR_INVALID;
    }
    const vds_status st = vds_drive_steady(veh, ter, course, cfg, k, &m->steady, err);
    m->steady_converged = m->steady.converged;
    m->V_steady_m_s = m->steady.converged ? m->steady.V_m_s : NAN;
    if (st != VDS_OK)
        m->status = st;
    return st;
}

vds_status vds_drive_run(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                         const vds_course *course, const vds_drive_config *cfg,
                         vds_drive_result *res, char *err)
{
    char spare[VDS_ERRMSG_LEN];
    if (!err)
        err = spare;
    if (!res) {
        snprintf(err, VDS_ERRMSG_LEN, "vds_drive_run: the result is NULL");
        return VDS_ERR_INVALID;
    }
    memset(res, 0, sizeof *res);
    vds_status st = drive_check_inputs(veh, ter, course, cfg, err);
    if (st != VDS_OK)
        return st;
    res->config = *cfg;
    vds_drivelines(&res->n_drivelines);
    res->V_a_star_m_s = veh->model.omega0_rad_s * vds_rolling_radius_base(&veh->model);
    for (size_t k = 0; k < res->n_drivelines; ++k) {
        if (!((cfg->drivelines >> k) & 1u))
            continue;
        st = vds_drive_run_one(veh, ter, course, cfg, k, cfg->seed, &res->metrics[k],
                               cfg->keep_series ? &res->series[k] : NULL, err);
        if (st == VDS_OK && cfg->steady)
            st = vds_drive_steady_metrics(veh, ter, course, cfg, k, &res->metrics[k], err);
        if (st != VDS_OK)
            return st;
    }
    return VDS_OK;
}

void vds_drive_result_free(vds_drive_result *res)
{
    if (!res)
        return;
    for (size_t k = 0; k < VDS_DRIVE_MAX_DRIVELINES; ++k)
        vds_drive_series_free(&res->series[k]);
}
