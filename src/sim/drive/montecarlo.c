/* Monte Carlo of vds drive over seeds, every driveline on each seed's terrain (drive.h). */
#include <gsl/gsl_cdf.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "sim_impl.h"

/* Welford's running mean and variance, in the order the values come. */
typedef struct {
    size_t n;
    double mean, m2;
} welford;

static void add(welford *w, double x)
{
    if (!isfinite(x))
        return;
    ++w->n;
    const double d = x - w->mean;
    w->mean += d / (double)w->n;
    w->m2 += d * (x - w->mean);
}

static vds_drive_stat stat_of(const welford *w)
{
    vds_drive_stat s;
    s.n = w->n;
    s.mean = w->n ? w->mean : NAN;
    s.std = w->n > 1 ? sqrt(w->m2 / (double)(w->n - 1)) : NAN;
    const double half = w->n > 1 ? gsl_cdf_tdist_Pinv(0.975, (double)(w->n - 1)) * s.std /
                                       sqrt((double)w->n)
                                 : NAN;
    s.ci95_lo = s.mean - half;
    s.ci95_hi = s.mean + half;
    return s;
}

static void summarize(const vds_drive_metrics *all, size_t runs, size_t n_dl, unsigned mask,
                      int ref, vds_drive_mc_summary *out)
{
    for (size_t k = 0; k < n_dl; ++k) {
        if (!((mask >> k) & 1u))
            continue;
        welford V = {0}, eta = {0}, E = {0}, slip = {0}, circ = {0}, stuck = {0}, path = {0};
        welford gain = {0}, dE = {0};
        size_t done = 0;
        double bal = 0.0;
        for (size_t r = 0; r < runs; ++r) { /* seed order */
            const vds_drive_metrics *m = &all[r * n_dl + k];
            const vds_drive_metrics *mr = &all[r * n_dl + (size_t)ref];
            add(&V, m->V_mean_m_s);
            add(&eta, m->eta_mean);
            add(&E, m->energy_Wh_per_km);
            add(&slip, m->slip_power_loss_mean_W);
            add(&circ, m->circulating_power_mean_W);
            add(&stuck, (double)m->stuck_events);
            add(&path, m->path_rms_m);
            add(&gain, 100.0 * (m->V_mean_m_s / mr->V_mean_m_s - 1.0));
            add(&dE, 100.0 * (m->energy_Wh_per_km / mr->energy_Wh_per_km - 1.0));
            done += (size_t)m->completed;
            if (isfinite(m->energy_balance_error))
                bal = fmax(bal, fabs(m->energy_balance_error));
        }
        vds_drive_mc_stats *o = &out->dl[k];
        o->V_mean_m_s = stat_of(&V);
        o->eta_mean = stat_of(&eta);
        o->energy_Wh_per_km = stat_of(&E);
        o->slip_power_loss_mean_W = stat_of(&slip);
        o->circulating_power_mean_W = stat_of(&circ);
        o->stuck_events = stat_of(&stuck);
        o->path_rms_m = stat_of(&path);
        o->V_gain_percent = stat_of(&gain);
        o->energy_change_percent = stat_of(&dE);
        o->completed_fraction = (double)done / (double)runs;
        o->energy_balance_error_max = bal;
    }
}

vds_status vds_drive_monte_carlo(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                                 const vds_course *course, const vds_drive_config *cfg,
                                 size_t runs, int threads, vds_drive_metrics *per_run,
                                 vds_drive_mc_summary *out, vds_drive_progress_fn progress,
                                 void *progress_ctx, char *err)
{
    char spare[VDS_ERRMSG_LEN];
    if (!err)
        err = spare;
    if (!out) {
        snprintf(err, VDS_ERRMSG_LEN, "vds_drive_monte_carlo: the summary is NULL");
        return VDS_ERR_INVALID;
    }
    memset(out, 0, sizeof *out);
    out->runs = runs;
    size_t n_dl;
    vds_drivelines(&n_dl);
    vds_status st = drive_check_inputs(veh, ter, course, cfg, err);
    if (st != VDS_OK)
        return st;
    if (runs == 0 || runs > 100000) {
        snprintf(err, VDS_ERRMSG_LEN, "Monte Carlo: runs %zu; allowed 1 to 100000", runs);
        return VDS_ERR_CONFIG;
    }
    if (threads < 0 || threads > VDS_DRIVE_MAX_THREADS) {
        snprintf(err, VDS_ERRMSG_LEN, "Monte Carlo: threads %d; allowed 0 (the OpenMP default) to %d",
                 threads, VDS_DRIVE_MAX_THREADS);
        return VDS_ERR_CONFIG;
    }
    out->reference = -1;
    const int locked = vds_driveline_index("locked");
    if (locked >= 0 && ((cfg->drivelines >> locked) & 1u))
        out->reference = locked;
    for (size_t k = 0; k < n_dl && out->reference < 0; ++k)
        if ((cfg->drivelines >> k) & 1u)
            out->reference = (int)k;
    /* the tasks: (run, driveline) pairs of the selected drivelines */
    size_t sel[VDS_DRIVE_MAX_DRIVELINES], n_sel = 0;
    for (size_t k = 0; k < n_dl; ++k)
        if ((cfg->drivelines >> k) & 1u)
            sel[n_sel++] = k;
    vds_drive_metrics *all = per_run ? per_run : calloc(runs * n_dl, sizeof *all);
    if (!all) {
        snprintf(err, VDS_ERRMSG_LEN, "out of memory");
        return VDS_ERR_NOMEM;
    }
    memset(all, 0, runs * n_dl * sizeof *all);
    vds_drive_config c = *cfg;
    c.keep_series = 0;
    c.progress = NULL; /* per task instead (one thread at a time) */
    const long long n_tasks = (long long)(runs * n_sel);
    size_t done = 0;
    long long first = n_tasks; /* the first failing task in seed order */
    char first_err[VDS_ERRMSG_LEN] = "";
#ifdef _OPENMP
    int nt = threads > 0 ? threads : omp_get_max_threads();
    if (nt > VDS_DRIVE_MAX_THREADS) /* OMP_NUM_THREADS too */
        nt = VDS_DRIVE_MAX_THREADS;
    if ((long long)nt > n_tasks)
        nt = (int)n_tasks;
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
#else
    (void)threads;
#endif
    for (long long t = 0; t < n_tasks; ++t) {
        const size_t r = (size_t)t / n_sel, k = sel[(size_t)t % n_sel];
        char e[VDS_ERRMSG_LEN] = "";
        const vds_status s = vds_drive_run_one(veh, ter, course, &c, k, cfg->seed + r,
                                               &all[r * n_dl + k], NULL, e);
#ifdef _OPENMP
#pragma omp critical(vds_drive_progress)
#endif
        {
            if (s != VDS_OK && t < first) {
                first = t;
                snprintf(first_err, sizeof first_err, "seed %lu: %.490s", cfg->seed + r, e);
            }
            ++done;
            if (progress)
                progress(done, (size_t)n_tasks, progress_ctx);
        }
    }
    if (first < n_tasks) {
        snprintf(err, VDS_ERRMSG_LEN, "%s", first_err);
        const size_t r = (size_t)first / n_sel, k = sel[(size_t)first % n_sel];
        st = all[r * n_dl + k].status;
    } else {
        summarize(all, runs, n_dl, cfg->drivelines, out->reference, out);
    }
    if (!per_run)
        free(all);
    return st;
}
