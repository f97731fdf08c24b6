/* The quasi-static course and its Monte Carlo (simulate.h). */
#include "vds/simulate.h"

#include <gsl/gsl_cdf.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "vds/driveline.h"

const char *vds_driveline_name(int d)
{
    switch (d) {
    case VDS_DRIVELINE_OPEN: return "open";
    case VDS_DRIVELINE_LOCKED: return "locked";
    case VDS_DRIVELINE_EQUAL_SLIP: return "equal-slip";
    case VDS_DRIVELINE_VDS: return "vds";
    case VDS_DRIVELINE_VDS_LOCKED_POWER: return "vds-locked-power";
    default: return "unknown";
    }
}

vds_status vds_driveline_parse(const char *name, size_t len, int *d)
{
    if (!name || !d)
        return VDS_ERR_INVALID;
    for (int k = 0; k < VDS_DRIVELINE_VDS_LOCKED_POWER; ++k)
        if (strlen(vds_driveline_name(k)) == len && strncmp(name, vds_driveline_name(k), len) == 0) {
            *d = k;
            return VDS_OK;
        }
    return VDS_ERR_UNKNOWN_NAME;
}

vds_sim_config vds_sim_config_default(void)
{
    vds_sim_config c;
    memset(&c, 0, sizeof c);
    c.distance_m = 1000.0;
    c.dx_m = 0.02;
    c.seed = 1;
    c.drivelines = (1u << VDS_DRIVELINE_OPEN) | (1u << VDS_DRIVELINE_LOCKED) |
                   (1u << VDS_DRIVELINE_EQUAL_SLIP) | (1u << VDS_DRIVELINE_VDS);
    c.norm = VDS_NORM_POWER;
    c.norm_target = NAN;
    c.no_skid = 1;
    c.keep_series = 0;
    return c;
}

/* Running sums of one driveline (Welford for mean and variance, in step order). */
typedef struct {
    size_t n, immobilized, motor_limited, infeasible, limit_active, braking, eff_n;
    double eta_mean, eta_m2, eta_min, eta_max;
    double V_mean, V_m2, V_min, V_max;
    double time_s, loss_sum, eff_sum, power_sum, yaw_max;
    double dF_max[VDS_SIM_MAX_AXLES];
} accum;

static void accum_init(accum *a)
{
    memset(a, 0, sizeof *a);
    a->eta_min = a->V_min = HUGE_VAL;
    a->eta_max = a->V_max = -HUGE_VAL;
}

static void welford(size_t n, double x, double *mean, double *m2)
{
    const double d = x - *mean;
    *mean += d / (double)n;
    *m2 += d * (x - *mean);
}

/* A paired comparison's running means. */
typedef struct {
    size_t n;
    double eta_base, eta, V_base, V;
} pair_acc;

static void pair_add(pair_acc *p, const vds_state *base, const vds_state *x, double V_a_star)
{
    ++p->n;
    const double k = 1.0 / (double)p->n;
    p->eta_base += (base->V_x_m_s / V_a_star - p->eta_base) * k;
    p->eta += (x->V_x_m_s / V_a_star - p->eta) * k;
    p->V_base += (base->V_x_m_s - p->V_base) * k;
    p->V += (x->V_x_m_s - p->V) * k;
}

static vds_sim_gain pair_finish(const pair_acc *p)
{
    vds_sim_gain g;
    g.steps = p->n;
    g.eta_base = p->n ? p->eta_base : NAN;
    g.eta = p->n ? p->eta : NAN;
    g.gain_percent = p->n ? 100.0 * (p->eta / p->eta_base - 1.0) : NAN;
    g.gain_V_percent = p->n ? 100.0 * (p->V / p->V_base - 1.0) : NAN;
    return g;
}

/* Wheel pairs (left, right) of each axle; returns the number of axles. */
static int axle_pairs(const vds_vehicle_spec *veh, int *left, int *right)
{
    int n_axles = 0;
    for (int a = 0; a < VDS_SIM_MAX_AXLES; ++a)
        left[a] = right[a] = -1;
    for (size_t i = 0; i < veh->model.n; ++i) {
        const int a = veh->info[i].axle - 1;
        if (a < 0 || a >= VDS_SIM_MAX_AXLES)
            continue;
        if (veh->info[i].side == VDS_SIDE_LEFT && left[a] < 0)
            left[a] = (int)i;
        if (veh->info[i].side == VDS_SIDE_RIGHT && right[a] < 0)
            right[a] = (int)i;
        if (a + 1 > n_axles)
            n_axles = a + 1;
    }
    return n_axles;
}

static int alloc_series(vds_sim_result *r, unsigned mask)
{
    const size_t n = r->n_points, nw = r->n_wheels;
    for (int d = 0; d < VDS_N_DRIVELINES; ++d) {
        if (!((mask >> d) & 1u))
            continue;
        r->status[d] = calloc(n, 1);
        r->eta[d] = calloc(n, sizeof(double));
        r->V[d] = calloc(n, sizeof(double));
        r->s_da[d] = calloc(n, sizeof(double));
        r->u[d] = calloc(n * nw, sizeof(double));
        r->s[d] = calloc(n * nw, sizeof(double));
        r->F[d] = calloc(n * nw, sizeof(double));
        r->T[d] = calloc(n * nw, sizeof(double));
        r->omega[d] = calloc(n * nw, sizeof(double));
        if (!r->status[d] || !r->eta[d] || !r->V[d] || !r->s_da[d] || !r->u[d] || !r->s[d] ||
            !r->F[d] || !r->T[d] || !r->omega[d])
            return -1;
    }
    return 0;
}

void vds_sim_result_free(vds_sim_result *r)
{
    if (!r)
        return;
    for (int d = 0; d < VDS_N_DRIVELINES; ++d) {
        free(r->status[d]);
        free(r->eta[d]);
        free(r->V[d]);
        free(r->s_da[d]);
        free(r->u[d]);
        free(r->s[d]);
        free(r->F[d]);
        free(r->T[d]);
        free(r->omega[d]);
        r->status[d] = NULL;
        r->eta[d] = r->V[d] = r->s_da[d] = r->u[d] = r->s[d] = r->F[d] = r->T[d] = r->omega[d] = NULL;
    }
    vds_terrain_free(&r->terrain);
}

/* Everything one course needs besides the result. */
typedef struct {
    const vds_vehicle_spec *veh;
    const vds_sim_config *cfg;
    unsigned mask;                  /* drivelines computed (incl. vds-locked-power) */
    vds_qs_driveline dl[VDS_N_DRIVELINES];
    accum acc[VDS_N_DRIVELINES];
    pair_acc over_open, over_locked, over_es;
    int left[VDS_SIM_MAX_AXLES], right[VDS_SIM_MAX_AXLES];
    double V_a_star;
    vds_status error;               /* the first error status of a step, VDS_OK if none */
} course;

/* The conditions of step j: the nominal vehicle on the terrain there. */
static void instant_at(const course *c, const vds_terrain *t, size_t j, vds_vehicle *v)
{
    const size_t n = t->n_points;
    *v = c->veh->model;
    for (size_t i = 0; i < v->n; ++i) {
        v->wheel[i].traction.mu_px = t->mu_px[i * n + j];
        v->wheel[i].r0_m = c->veh->model.wheel[i].r0_m * t->r_factor[i * n + j];
        v->wheel[i].traction.k = t->k[i * n + j];
    }
}

/* Adds a mobile step of driveline d to its sums. */
static void account(course *c, int d, const vds_vehicle *v, const vds_state *s, unsigned limits)
{
    accum *a = &c->acc[d];
    const double eta = s->V_x_m_s / c->V_a_star;
    ++a->n;
    welford(a->n, eta, &a->eta_mean, &a->eta_m2);
    welford(a->n, s->V_x_m_s, &a->V_mean, &a->V_m2);
    a->eta_min = fmin(a->eta_min, eta);
    a->eta_max = fmax(a->eta_max, eta);
    a->V_min = fmin(a->V_min, s->V_x_m_s);
    a->V_max = fmax(a->V_max, s->V_x_m_s);
    a->time_s += c->cfg->dx_m / s->V_x_m_s;
    a->limit_active += limits != 0;
    double loss = 0.0, P_in = 0.0, yaw = 0.0;
    int braking = 0;
    for (size_t i = 0; i < v->n; ++i) {
        loss += s->F_x_N[i] * (s->V_t_m_s[i] - s->V_x_m_s);
        P_in += s->power_W[i];
        /* braking beyond rounding: a no-skid optimum may leave F_i = -1e-17 mu R_z */
        braking |= s->F_x_N[i] < -1e-9 * v->wheel[i].traction.mu_px * v->wheel[i].traction.R_z_N;
    }
    a->braking += braking ? 1u : 0u;
    a->loss_sum += loss;
    a->power_sum += P_in;
    if (P_in > 0.0) {
        a->eff_sum += v->F_sum_N * s->V_x_m_s / P_in;
        ++a->eff_n;
    }
    const double B = c->veh->geometry.tread_m;
    for (int ax = 0; ax < VDS_SIM_MAX_AXLES; ++ax) {
        if (c->left[ax] < 0 || c->right[ax] < 0)
            continue;
        const double dF = s->F_x_N[c->right[ax]] - s->F_x_N[c->left[ax]];
        a->dF_max[ax] = fmax(a->dF_max[ax], fabs(dF));
        yaw += 0.5 * B * dF; /* the yaw moment of all axles (left turn positive) */
    }
    a->yaw_max = fmax(a->yaw_max, fabs(yaw));
}

/* Counts a step that did not move, by why. */
static void account_not_mobile(course *c, int d, vds_status st)
{
    accum *a = &c->acc[d];
    if (st == VDS_MOTOR_LIMITED)
        ++a->motor_limited;
    else if (st == VDS_INFEASIBLE)
        ++a->infeasible;
    else if (st > 0)
        ++a->immobilized;
    else if (c->error == VDS_OK)
        c->error = st; /* an error, not a physical outcome: the run reports it */
}

static void record(vds_sim_result *res, int d, size_t j, vds_status st, const vds_state *s)
{
    const size_t n = res->n_points;
    const int ok = st == VDS_OK || st == VDS_BUDGET_REACHED;
    res->status[d][j] = (unsigned char)(ok ? 0 : st > 0 ? st : 9);
    res->eta[d][j] = ok ? s->eta_vmp : 0.0;
    res->V[d][j] = ok ? s->V_x_m_s : 0.0;
    res->s_da[d][j] = ok ? s->s_da : 0.0;
    for (size_t i = 0; i < res->n_wheels; ++i) {
        res->u[d][i * n + j] = ok ? s->u[i] : 0.0;
        res->s[d][i * n + j] = ok ? s->s[i] : 0.0;
        res->F[d][i * n + j] = ok ? s->F_x_N[i] : 0.0;
        res->T[d][i * n + j] = ok ? s->torque_N_m[i] : 0.0;
        res->omega[d][i * n + j] = ok ? s->omega_rad_s[i] : 0.0;
    }
}

static double wheel_power(const vds_state *s)
{
    double P = 0.0;
    for (size_t i = 0; i < s->n; ++i)
        P += s->power_W[i];
    return P;
}

/* One step of every driveline at x_j. */
static void course_step(course *c, vds_sim_result *res, const vds_vehicle *v, size_t j)
{
    vds_state st[VDS_N_DRIVELINES];
    vds_status status[VDS_N_DRIVELINES];
    unsigned limits[VDS_N_DRIVELINES] = {0};
    /* the budgets: the reference's wheel power (traction only, before motor limits) */
    double P_ref = 0.0, P_locked = 0.0;
    if (c->cfg->norm == VDS_NORM_POWER && vds_controller_power_reference(v, &P_ref) != VDS_OK)
        P_ref = 0.0;
    for (int d = 0; d < VDS_N_DRIVELINES; ++d) {
        if (!((c->mask >> d) & 1u))
            continue;
        const double P = d == VDS_DRIVELINE_VDS_LOCKED_POWER ? P_locked : P_ref;
        if (c->dl[d].kind >= VDS_QS_EQUAL_SLIP && c->cfg->norm == VDS_NORM_POWER && !(P > 0.0))
            status[d] = VDS_IMMOBILIZED; /* no reference driveline moves: no budget */
        else
            status[d] = vds_qs_driveline_step(&c->dl[d], v, P, &st[d], &limits[d]);
        if (d == VDS_DRIVELINE_LOCKED && (status[d] == VDS_OK || status[d] == VDS_MOTOR_LIMITED))
            P_locked = wheel_power(&st[d]);
        const int ok = status[d] == VDS_OK || status[d] == VDS_BUDGET_REACHED;
        if (res->status[d])
            record(res, d, j, status[d], &st[d]);
        if (ok && st[d].V_x_m_s > 0.0)
            account(c, d, v, &st[d], limits[d]);
        else
            account_not_mobile(c, d, ok ? VDS_IMMOBILIZED : status[d]);
    }
    const int locked_vds = (c->mask >> VDS_DRIVELINE_VDS_LOCKED_POWER) & 1u
                               ? VDS_DRIVELINE_VDS_LOCKED_POWER
                               : VDS_DRIVELINE_VDS;
#define MOVES(d) (((c->mask >> (d)) & 1u) && status[d] == VDS_OK && st[d].V_x_m_s > 0.0)
    if (MOVES(VDS_DRIVELINE_OPEN) && MOVES(VDS_DRIVELINE_VDS))
        pair_add(&c->over_open, &st[VDS_DRIVELINE_OPEN], &st[VDS_DRIVELINE_VDS], c->V_a_star);
    if (MOVES(VDS_DRIVELINE_LOCKED) && MOVES(locked_vds))
        pair_add(&c->over_locked, &st[VDS_DRIVELINE_LOCKED], &st[locked_vds], c->V_a_star);
    if (MOVES(VDS_DRIVELINE_EQUAL_SLIP) && MOVES(VDS_DRIVELINE_VDS))
        pair_add(&c->over_es, &st[VDS_DRIVELINE_EQUAL_SLIP], &st[VDS_DRIVELINE_VDS], c->V_a_star);
#undef MOVES
}

static void finish_stats(const course *c, vds_sim_result *res, size_t n)
{
    const vds_geometry *geo = &c->veh->geometry;
    const int geometry = geo->tread_m > 0.0 && geo->wheelbase_m > 0.0 &&
                         geo->cornering_stiffness_N_rad > 0.0;
    const double deg = 180.0 / 3.14159265358979323846;
    for (int d = 0; d < VDS_N_DRIVELINES; ++d) {
        vds_sim_stats *o = &res->stats[d];
        const accum *a = &c->acc[d];
        const int on = (c->mask >> d) & 1u, any = a->n > 0;
        o->steps = on ? n : 0;
        o->mobile = a->n;
        o->immobilized_fraction = on ? (double)a->immobilized / (double)n : NAN;
        o->motor_limited_fraction = on ? (double)a->motor_limited / (double)n : NAN;
        o->infeasible_fraction = on ? (double)a->infeasible / (double)n : NAN;
        o->limit_active_fraction = on ? (double)a->limit_active / (double)n : NAN;
        o->braking_fraction = on ? (double)a->braking / (double)n : NAN;
        o->eta_mean = any ? a->eta_mean : NAN;
        o->eta_std = a->n > 1 ? sqrt(a->eta_m2 / (double)(a->n - 1)) : NAN;
        o->eta_min = any ? a->eta_min : NAN;
        o->eta_max = any ? a->eta_max : NAN;
        o->V_mean = any ? a->V_mean : NAN;
        o->V_std = a->n > 1 ? sqrt(a->V_m2 / (double)(a->n - 1)) : NAN;
        o->V_min = any ? a->V_min : NAN;
        o->V_max = any ? a->V_max : NAN;
        o->V_time_mean = any ? (double)a->n * c->cfg->dx_m / a->time_s : NAN;
        o->power_mean_W = any ? a->power_sum / (double)a->n : NAN;
        o->slip_power_loss_mean_W = any ? a->loss_sum / (double)a->n : NAN;
        o->tractive_efficiency_mean = a->eff_n ? a->eff_sum / (double)a->eff_n : NAN;
        o->dF_LR_max_all_N = 0.0;
        for (int ax = 0; ax < VDS_SIM_MAX_AXLES; ++ax) {
            o->dF_LR_max_N[ax] = a->dF_max[ax];
            o->dF_LR_max_all_N = fmax(o->dF_LR_max_all_N, a->dF_max[ax]);
        }
        o->yaw_moment_max_N_m = any ? a->yaw_max : NAN;
        /* Eq. (31) as printed: alpha_max = (0.5 B_t) dF_LR^max / (4 C_alpha l_2) */
        o->alpha_max_deg = geometry && any ? 0.5 * geo->tread_m * o->dF_LR_max_all_N /
                                                 (4.0 * geo->cornering_stiffness_N_rad *
                                                  geo->wheelbase_m) * deg
                                           : NAN;
        /* the yaw moment of all axles reacted over the wheelbase, two tyres at each end */
        o->alpha_yaw_deg = geometry && any ? a->yaw_max / (2.0 * geo->cornering_stiffness_N_rad *
                                                           geo->wheelbase_m) * deg
                                           : NAN;
    }
    res->over_open = pair_finish(&c->over_open);
    res->over_locked = pair_finish(&c->over_locked);
    res->over_equal_slip = pair_finish(&c->over_es);
    res->paired_steps = res->over_open.steps;
    res->gain_percent = res->over_open.gain_percent;
    res->gain_V_percent = res->over_open.gain_V_percent;
    res->eta_open_paired = res->over_open.eta_base;
    res->eta_vds_paired = res->over_open.eta;
}

static vds_status check_config(const vds_vehicle_spec *veh, const vds_sim_config *cfg)
{
    const unsigned all = (1u << VDS_DRIVELINE_VDS_LOCKED_POWER) - 1u;
    if (!(cfg->distance_m > 0.0) || !isfinite(cfg->distance_m) || !(cfg->dx_m > 0.0) ||
        !isfinite(cfg->dx_m) || !(cfg->distance_m / cfg->dx_m <= 1e8) ||
        !(cfg->drivelines & all) || (cfg->drivelines & ~all) || cfg->norm == VDS_NORM_NONE ||
        !vds_normalization_name(cfg->norm) ||
        (isfinite(cfg->norm_target) && !(cfg->norm_target > 0.0)))
        return VDS_ERR_CONFIG;
    if (vds_vehicle_check(&veh->model) != VDS_OK)
        return VDS_ERR_INVALID;
    return VDS_OK;
}

/* The drivelines of a course: the requested ones, plus the VDS with the locked driveline's
 * power when the power normalization compares the VDS with locked ratios. */
static vds_status course_init(course *c, const vds_vehicle_spec *veh, const vds_sim_config *cfg)
{
    memset(c, 0, sizeof *c);
    c->veh = veh;
    c->cfg = cfg;
    c->mask = cfg->drivelines;
    const unsigned both = (1u << VDS_DRIVELINE_VDS) | (1u << VDS_DRIVELINE_LOCKED);
    if (cfg->norm == VDS_NORM_POWER && (c->mask & both) == both)
        c->mask |= 1u << VDS_DRIVELINE_VDS_LOCKED_POWER;
    static const vds_qs_kind kinds[VDS_N_DRIVELINES] = {VDS_QS_OPEN, VDS_QS_LOCKED,
                                                        VDS_QS_EQUAL_SLIP, VDS_QS_VDS, VDS_QS_VDS};
    for (int d = 0; d < VDS_N_DRIVELINES; ++d) {
        accum_init(&c->acc[d]);
        if (((c->mask >> d) & 1u) &&
            vds_qs_driveline_init(&c->dl[d], kinds[d], veh, cfg->norm, cfg->norm_target,
                                  cfg->no_skid) != VDS_OK)
            return VDS_ERR_INVALID;
    }
    axle_pairs(veh, c->left, c->right);
    c->V_a_star = veh->model.omega0_rad_s * vds_rolling_radius_base(&veh->model);
    return VDS_OK;
}

vds_status vds_simulate(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                        const vds_sim_config *cfg, vds_sim_result *res)
{
    if (!res)
        return VDS_ERR_INVALID;
    memset(res, 0, sizeof *res);
    if (!veh || !ter || !cfg)
        return VDS_ERR_INVALID;
    res->config = *cfg;
    vds_status st = check_config(veh, cfg);
    if (st != VDS_OK)
        return st;
    course *c = malloc(sizeof *c);
    if (!c)
        return VDS_ERR_NOMEM;
    if ((st = course_init(c, veh, cfg)) != VDS_OK) {
        free(c);
        return st;
    }
    vds_terrain *t = &res->terrain;
    if (vds_terrain_generate(ter, veh, cfg->distance_m, cfg->dx_m, cfg->seed, t) != 0) {
        free(c);
        return VDS_ERR_NOMEM; /* the arguments were checked above */
    }
    const size_t n = t->n_points;
    res->n_points = n;
    res->n_wheels = veh->model.n;
    res->n_axles = axle_pairs(veh, c->left, c->right);
    if (cfg->keep_series && alloc_series(res, c->mask) != 0) {
        vds_sim_result_free(res);
        free(c);
        return VDS_ERR_NOMEM;
    }
    const size_t every = n > 100 ? n / 100 : 1;
    for (size_t j = 0; j < n; ++j) {
        vds_vehicle v;
        instant_at(c, t, j, &v);
        course_step(c, res, &v, j);
        if (cfg->progress && ((j + 1) % every == 0 || j + 1 == n))
            cfg->progress(j + 1, n, cfg->progress_ctx);
    }
    finish_stats(c, res, n);
    st = c->error;
    free(c);
    if (!cfg->keep_series)
        vds_terrain_free(t);
    return st;
}

/* Mean, standard deviation and 95 % t-interval of x[k] over the runs where it is finite. */
static vds_mc_interval interval(const double *x, size_t runs)
{
    vds_mc_interval o;
    double mean = 0.0, m2 = 0.0;
    size_t m = 0;
    for (size_t k = 0; k < runs; ++k) {
        if (!isfinite(x[k]))
            continue;
        welford(++m, x[k], &mean, &m2);
    }
    o.n = m;
    o.mean = m ? mean : NAN;
    o.std = m > 1 ? sqrt(m2 / (double)(m - 1)) : NAN;
    const double half = m > 1 ? gsl_cdf_tdist_Pinv(0.975, (double)(m - 1)) * o.std /
                                    sqrt((double)m)
                              : NAN;
    o.ci95_lo = mean - half;
    o.ci95_hi = mean + half;
    return o;
}

static void summarize(const vds_sim_result *res, size_t runs, vds_mc_summary *out)
{
    double *g = malloc(3 * runs * sizeof *g);
    for (size_t k = 0; k < runs; ++k) {
        for (int d = 0; d < VDS_N_DRIVELINES; ++d) {
            out->eta_mean[d] += res[k].stats[d].eta_mean / (double)runs;
            out->immobilized_fraction[d] += res[k].stats[d].immobilized_fraction / (double)runs;
            out->motor_limited_fraction[d] += res[k].stats[d].motor_limited_fraction / (double)runs;
        }
        if (g) {
            g[k] = res[k].over_open.gain_percent;
            g[runs + k] = res[k].over_locked.gain_percent;
            g[2 * runs + k] = res[k].over_equal_slip.gain_percent;
        }
    }
    if (g) {
        out->gain_over_open = interval(g, runs);
        out->gain_over_locked = interval(g + runs, runs);
        out->gain_over_equal_slip = interval(g + 2 * runs, runs);
    }
    free(g);
    out->gain_mean = out->gain_over_open.mean;
    out->gain_std = out->gain_over_open.std;
    out->gain_ci95_lo = out->gain_over_open.ci95_lo;
    out->gain_ci95_hi = out->gain_over_open.ci95_hi;
}

vds_status vds_monte_carlo(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                           const vds_sim_config *cfg, size_t runs, int threads,
                           vds_sim_result *per_run, vds_mc_summary *out, vds_progress_fn progress,
                           void *progress_ctx)
{
    if (!out)
        return VDS_ERR_INVALID;
    memset(out, 0, sizeof *out);
    out->runs = runs;
    if (!veh || !ter || !cfg)
        return VDS_ERR_INVALID;
    if (runs == 0)
        return VDS_ERR_CONFIG;
    vds_sim_result *res = per_run ? per_run : calloc(runs, sizeof *res);
    int *status = calloc(runs, sizeof *status);
    if (!res || !status) {
        if (!per_run)
            free(res);
        free(status);
        return VDS_ERR_NOMEM;
    }
    size_t done = 0;
    const long long nr = (long long)runs;
#ifdef _OPENMP
    const int nt = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
#else
    (void)threads;
#endif
    for (long long k = 0; k < nr; ++k) {
        vds_sim_config c = *cfg;
        c.seed = cfg->seed + (unsigned long)k;
        c.keep_series = 0;
        c.progress = NULL;
        status[k] = (int)vds_simulate(veh, ter, &c, &res[k]);
#ifdef _OPENMP
#pragma omp critical(vds_progress)
#endif
        {
            ++done;
            if (progress)
                progress(done, runs, progress_ctx);
        }
    }
    vds_status st = VDS_OK;
    for (size_t k = 0; k < runs && st == VDS_OK; ++k) /* in seed order: any thread count */
        st = (vds_status)status[k];
    if (st == VDS_OK)
        summarize(res, runs, out);
    free(status);
    if (!per_run)
        free(res);
    return st;
}
