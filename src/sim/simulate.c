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
    case VDS_DRIVELINE_VDS: return "vds";
    default: return "unknown";
    }
}

vds_sim_config vds_sim_config_default(void)
{
    vds_sim_config c;
    memset(&c, 0, sizeof c);
    c.distance_m = 1000.0;
    c.dx_m = 0.02;
    c.seed = 1;
    c.drivelines = (1u << VDS_N_DRIVELINES) - 1u;
    c.norm = VDS_NORM_RATIO_SUM;
    c.norm_target = NAN;
    c.no_skid = 1;
    c.keep_series = 0;
    return c;
}

/* Running sums of one driveline (Welford for mean and variance, in step order). */
typedef struct {
    size_t n;
    double eta_mean, eta_m2, eta_min, eta_max;
    double V_mean, V_m2, V_min, V_max;
    double time_s, loss_sum, eff_sum;
    size_t eff_n;
} accum;

static void accum_init(accum *a)
{
    memset(a, 0, sizeof *a);
    a->eta_min = a->V_min = HUGE_VAL;
    a->eta_max = a->V_max = -HUGE_VAL;
}

static void accum_add(accum *a, double eta, double V)
{
    ++a->n;
    const double de = eta - a->eta_mean;
    a->eta_mean += de / (double)a->n;
    a->eta_m2 += de * (eta - a->eta_mean);
    const double dv = V - a->V_mean;
    a->V_mean += dv / (double)a->n;
    a->V_m2 += dv * (V - a->V_mean);
    a->eta_min = fmin(a->eta_min, eta);
    a->eta_max = fmax(a->eta_max, eta);
    a->V_min = fmin(a->V_min, V);
    a->V_max = fmax(a->V_max, V);
}

/* Wheel pairs (left, right) of each axle; returns the number of axles with a pair. */
static int axle_pairs(const vds_vehicle_spec *veh, int left[VDS_SIM_MAX_AXLES],
                      int right[VDS_SIM_MAX_AXLES])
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

static int alloc_series(vds_sim_result *r)
{
    const size_t n = r->n_points, nw = r->n_wheels;
    for (int d = 0; d < VDS_N_DRIVELINES; ++d) {
        if (!((r->config.drivelines >> d) & 1u))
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
        if (!r->status[d] || !r->eta[d] || !r->V[d] || !r->s_da[d] || !r->u[d] || !r->s[d] || !r->F[d] ||
            !r->T[d] || !r->omega[d])
            return -1;
    }
    return 0;
}

void vds_sim_result_free(vds_sim_result *r)
{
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

int vds_simulate(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                 const vds_sim_config *cfg, vds_sim_result *res)
{
    memset(res, 0, sizeof *res);
    res->config = *cfg;
    if (!(cfg->drivelines & ((1u << VDS_N_DRIVELINES) - 1u)))
        return -1;
    vds_terrain *t = &res->terrain;
    if (vds_terrain_generate(ter, veh, cfg->distance_m, cfg->dx_m, cfg->seed, t) != 0)
        return -1;
    const size_t n = t->n_points, nw = veh->model.n;
    res->n_points = n;
    res->n_wheels = nw;
    if (cfg->keep_series && alloc_series(res) != 0) {
        vds_sim_result_free(res);
        return -1;
    }
    int left[VDS_SIM_MAX_AXLES], right[VDS_SIM_MAX_AXLES];
    res->n_axles = axle_pairs(veh, left, right);

    const double V_a_star = veh->model.omega0_rad_s * vds_rolling_radius_base(&veh->model);
    const int want_open = (cfg->drivelines >> VDS_DRIVELINE_OPEN) & 1u;
    const int want_locked = (cfg->drivelines >> VDS_DRIVELINE_LOCKED) & 1u;
    const int want_vds = (cfg->drivelines >> VDS_DRIVELINE_VDS) & 1u;
    vds_opt_problem prob;
    vds_opt_problem_default(&veh->model, cfg->norm, &prob);
    prob.no_skid = cfg->no_skid;
    for (size_t i = 0; i < nw; ++i) {
        prob.T_max_N_m[i] = veh->info[i].T_max_N_m;
        prob.omega_max_rad_s[i] = veh->info[i].omega_max_rad_s;
        prob.P_max_W[i] = veh->info[i].P_max_W;
    }
    if (isfinite(cfg->norm_target)) {
        if (cfg->norm == VDS_NORM_RATIO_SUM)
            prob.ratio_sum = cfg->norm_target;
        else if (cfg->norm == VDS_NORM_MEAN_SPEED)
            prob.inv_ratio_sum = cfg->norm_target;
    }
    vds_opt_warm warm;
    memset(&warm, 0, sizeof warm);
    accum acc[VDS_N_DRIVELINES];
    for (int d = 0; d < VDS_N_DRIVELINES; ++d)
        accum_init(&acc[d]);
    double dF_max[VDS_N_DRIVELINES][VDS_SIM_MAX_AXLES] = {{0}};
    double paired_open = 0.0, paired_vds = 0.0, paired_V_open = 0.0, paired_V_vds = 0.0;
    size_t paired = 0;
    double u_locked[VDS_MAX_WHEELS];
    for (size_t i = 0; i < nw; ++i)
        u_locked[i] = veh->model.u_fd;

    for (size_t j = 0; j < n; ++j) {
        vds_vehicle v = veh->model;
        for (size_t i = 0; i < nw; ++i) {
            v.wheel[i].traction.mu_px = t->mu_px[i * n + j];
            v.wheel[i].r0_m = veh->model.wheel[i].r0_m * t->r_factor[i * n + j];
            v.wheel[i].traction.k = t->k[i * n + j];
        }
        vds_state st[VDS_N_DRIVELINES];
        vds_status status[VDS_N_DRIVELINES] = {VDS_ERR_INVALID, VDS_ERR_INVALID, VDS_ERR_INVALID};
        if (want_open || (want_vds && cfg->norm == VDS_NORM_POWER))
            status[VDS_DRIVELINE_OPEN] = vds_open_differential(&v, &st[VDS_DRIVELINE_OPEN]);
        if (want_locked || (want_vds && cfg->norm == VDS_NORM_POWER &&
                            status[VDS_DRIVELINE_OPEN] != VDS_OK))
            status[VDS_DRIVELINE_LOCKED] = vds_evaluate(&v, u_locked, NULL, &st[VDS_DRIVELINE_LOCKED]);
        if (want_vds) {
            if (cfg->norm == VDS_NORM_POWER) {
                const int ref = status[VDS_DRIVELINE_OPEN] == VDS_OK ? VDS_DRIVELINE_OPEN
                                                                      : VDS_DRIVELINE_LOCKED;
                prob.power_W = 0.0;
                for (size_t i = 0; i < nw; ++i)
                    prob.power_W += st[ref].power_W[i];
            }
            vds_opt_result r;
            status[VDS_DRIVELINE_VDS] = vds_optimize(&v, &prob, &warm, &r);
            st[VDS_DRIVELINE_VDS] = r.state;
        }
        for (int d = 0; d < VDS_N_DRIVELINES; ++d) {
            if (!((cfg->drivelines >> d) & 1u))
                continue;
            const vds_state *s = &st[d];
            const int ok = status[d] == VDS_OK && s->V_x_m_s > 0.0;
            const double eta = ok ? s->V_x_m_s / V_a_star : 0.0;
            if (cfg->keep_series) {
                res->status[d][j] = (unsigned char)(ok ? 0 : (status[d] > 0 ? status[d] : 9));
                res->eta[d][j] = eta;
                res->V[d][j] = ok ? s->V_x_m_s : 0.0;
                res->s_da[d][j] = ok ? s->s_da : 0.0;
                for (size_t i = 0; i < nw; ++i) {
                    res->u[d][i * n + j] = ok ? s->u[i] : 0.0;
                    res->s[d][i * n + j] = ok ? s->s[i] : 0.0;
                    res->F[d][i * n + j] = ok ? s->F_x_N[i] : 0.0;
                    res->T[d][i * n + j] = ok ? s->torque_N_m[i] : 0.0;
                    res->omega[d][i * n + j] = ok ? s->omega_rad_s[i] : 0.0;
                }
            }
            if (!ok)
                continue;
            accum_add(&acc[d], eta, s->V_x_m_s);
            acc[d].time_s += cfg->dx_m / s->V_x_m_s;
            double loss = 0.0, P_in = 0.0;
            for (size_t i = 0; i < nw; ++i) {
                loss += s->F_x_N[i] * (s->V_t_m_s[i] - s->V_x_m_s);
                P_in += s->power_W[i];
            }
            acc[d].loss_sum += loss;
            if (P_in > 0.0) {
                acc[d].eff_sum += v.F_sum_N * s->V_x_m_s / P_in;
                ++acc[d].eff_n;
            }
            for (int a = 0; a < res->n_axles; ++a)
                if (left[a] >= 0 && right[a] >= 0)
                    dF_max[d][a] = fmax(dF_max[d][a],
                                        fabs(s->F_x_N[left[a]] - s->F_x_N[right[a]]));
        }
        if (want_open && want_vds && status[VDS_DRIVELINE_OPEN] == VDS_OK &&
            status[VDS_DRIVELINE_VDS] == VDS_OK) {
            ++paired;
            paired_open += (st[VDS_DRIVELINE_OPEN].V_x_m_s / V_a_star - paired_open) / (double)paired;
            paired_vds += (st[VDS_DRIVELINE_VDS].V_x_m_s / V_a_star - paired_vds) / (double)paired;
            paired_V_open += (st[VDS_DRIVELINE_OPEN].V_x_m_s - paired_V_open) / (double)paired;
            paired_V_vds += (st[VDS_DRIVELINE_VDS].V_x_m_s - paired_V_vds) / (double)paired;
        }
    }

    for (int d = 0; d < VDS_N_DRIVELINES; ++d) {
        vds_sim_stats *o = &res->stats[d];
        const accum *a = &acc[d];
        o->steps = (cfg->drivelines >> d) & 1u ? n : 0;
        o->mobile = a->n;
        o->immobilized_fraction = o->steps ? (double)(n - a->n) / (double)n : NAN;
        const int any = a->n > 0;
        o->eta_mean = any ? a->eta_mean : NAN;
        o->eta_std = a->n > 1 ? sqrt(a->eta_m2 / (double)(a->n - 1)) : NAN;
        o->eta_min = any ? a->eta_min : NAN;
        o->eta_max = any ? a->eta_max : NAN;
        o->V_mean = any ? a->V_mean : NAN;
        o->V_std = a->n > 1 ? sqrt(a->V_m2 / (double)(a->n - 1)) : NAN;
        o->V_min = any ? a->V_min : NAN;
        o->V_max = any ? a->V_max : NAN;
        o->V_time_mean = any ? (double)a->n * cfg->dx_m / a->time_s : NAN;
        o->slip_power_loss_mean_W = any ? a->loss_sum / (double)a->n : NAN;
        o->tractive_efficiency_mean = a->eff_n ? a->eff_sum / (double)a->eff_n : NAN;
        o->dF_LR_max_all_N = 0.0;
        for (int ax = 0; ax < VDS_SIM_MAX_AXLES; ++ax) {
            o->dF_LR_max_N[ax] = dF_max[d][ax];
            o->dF_LR_max_all_N = fmax(o->dF_LR_max_all_N, dF_max[d][ax]);
        }
        /* Eq. (31): alpha_max = (0.5 B_t) dF_LR^max / (4 C_alpha l_2) */
        const vds_geometry *geo = &veh->geometry;
        o->alpha_max_deg = geo->tread_m > 0.0 && geo->wheelbase_m > 0.0 &&
                                   geo->cornering_stiffness_N_rad > 0.0 && any
                               ? (0.5 * geo->tread_m * o->dF_LR_max_all_N) /
                                     (4.0 * geo->cornering_stiffness_N_rad * geo->wheelbase_m) *
                                     (180.0 / 3.14159265358979323846)
                               : NAN;
    }
    res->paired_steps = paired;
    res->eta_open_paired = paired ? paired_open : NAN;
    res->eta_vds_paired = paired ? paired_vds : NAN;
    res->gain_percent = paired ? 100.0 * (paired_vds / paired_open - 1.0) : NAN;
    res->gain_V_percent = paired ? 100.0 * (paired_V_vds / paired_V_open - 1.0) : NAN;
    if (!cfg->keep_series)
        vds_terrain_free(t);
    return 0;
}

int vds_monte_carlo(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                    const vds_sim_config *cfg, size_t runs, int threads, vds_sim_result *per_run,
                    vds_mc_summary *out, vds_progress_fn progress, void *progress_ctx)
{
    memset(out, 0, sizeof *out);
    out->runs = runs;
    if (runs == 0)
        return -1;
    vds_sim_result *res = per_run ? per_run : calloc(runs, sizeof *res);
    if (!res)
        return -1;
    int failed = 0;
    size_t done = 0;
    const long long nr = (long long)runs;
#ifdef _OPENMP
    const int nt = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt) reduction(| : failed)
#else
    (void)threads;
#endif
    for (long long k = 0; k < nr; ++k) {
        vds_sim_config c = *cfg;
        c.seed = cfg->seed + (unsigned long)k;
        c.keep_series = 0;
        failed |= vds_simulate(veh, ter, &c, &res[k]) != 0;
#ifdef _OPENMP
#pragma omp critical(vds_progress)
#endif
        {
            ++done;
            if (progress)
                progress(done, runs, progress_ctx);
        }
    }
    if (!failed) {
        /* aggregation in seed order: the same numbers for any thread count */
        double mean = 0.0, m2 = 0.0;
        size_t m = 0;
        for (size_t k = 0; k < runs; ++k) {
            for (int d = 0; d < VDS_N_DRIVELINES; ++d) {
                out->eta_mean[d] += res[k].stats[d].eta_mean / (double)runs;
                out->immobilized_fraction[d] += res[k].stats[d].immobilized_fraction / (double)runs;
            }
            const double g = res[k].gain_percent;
            if (!isfinite(g))
                continue;
            ++m;
            const double dg = g - mean;
            mean += dg / (double)m;
            m2 += dg * (g - mean);
        }
        out->gain_mean = m ? mean : NAN;
        out->gain_std = m > 1 ? sqrt(m2 / (double)(m - 1)) : NAN;
        const double half = m > 1 ? gsl_cdf_tdist_Pinv(0.975, (double)(m - 1)) * out->gain_std /
                                        sqrt((double)m)
                                  : NAN;
        out->gain_ci95_lo = mean - half;
        out->gain_ci95_hi = mean + half;
    }
    if (!per_run)
        free(res);
    return failed ? -1 : 0;
}
