/* The course's series as CSV: every step (course-1s.csv, simulate --csv) and the whole course
 * as per-bin envelopes computed from every step (course-envelope.csv). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_common.h"
#include "escape.h"
#include "outputs.h"

/* The series CSV: x_m; mu_<wheel>, r_m_<wheel> per wheel; then per simulated driveline d:
 * d_status, d_eta, d_V_x_m_s, d_s_da and d_<q>_<wheel> for q in u, s, F_N, T_N_m, omega_rad_s. */
enum { PER_DRIVELINE = 4, PER_WHEEL_QUANTITIES = 5 };
static const char *const wheel_quantity[PER_WHEEL_QUANTITIES] = {"u", "s", "F_N", "T_N_m",
                                                                  "omega_rad_s"};

int out_series_column(const vds_sim_result *r, out_col q, int d, size_t i)
{
    const size_t nw = r->n_wheels;
    if (q == OUT_COL_X)
        return 1;
    if (q == OUT_COL_MU || q == OUT_COL_R)
        return i < nw ? (int)(2 + 2 * i + (q == OUT_COL_R)) : 0;
    if (d < 0 || d >= VDS_N_DRIVELINES || !r->eta[d])
        return 0;
    size_t col = 2 + 2 * nw; /* the first driveline column */
    for (int e = 0; e < d; ++e)
        if (r->eta[e])
            col += PER_DRIVELINE + PER_WHEEL_QUANTITIES * nw;
    if (q <= OUT_COL_S_DA)
        return (int)(col + (size_t)(q - OUT_COL_STATUS));
    if (i >= nw)
        return 0;
    return (int)(col + PER_DRIVELINE + (size_t)(q - OUT_COL_U) * nw + i);
}

/* A header field ABNAME (a, b the program's own prefix and suffix), quoted as CSV needs. */
static void header_field(cli_out *o, const char *a, const char *name, const char *b)
{
    char field[192];
    snprintf(field, sizeof field, "%s%s%s", a, name, b);
    cli_out_putc(o, ',');
    out_csv_field(o, field);
}

static void csv_numbers(cli_out *o, const double *v, size_t n, int digits)
{
    for (size_t k = 0; k < n; ++k) {
        cli_out_putc(o, ',');
        out_csv_number(o, v[k], digits);
    }
}

static void series_header(cli_out *o, const vds_vehicle_spec *veh, const vds_sim_result *r)
{
    const size_t nw = r->n_wheels;
    cli_out_puts(o, "x_m");
    for (size_t i = 0; i < nw; ++i) {
        header_field(o, "mu_", veh->info[i].name, "");
        header_field(o, "r_m_", veh->info[i].name, "");
    }
    for (int d = 0; d < VDS_N_DRIVELINES; ++d) {
        if (!r->eta[d])
            continue;
        const char *dn = vds_driveline_name(d);
        cli_out_printf(o, ",%s_status,%s_eta,%s_V_x_m_s,%s_s_da", dn, dn, dn, dn);
        for (size_t k = 0; k < PER_WHEEL_QUANTITIES; ++k) {
            char prefix[48];
            snprintf(prefix, sizeof prefix, "%s_%s_", dn, wheel_quantity[k]);
            for (size_t i = 0; i < nw; ++i)
                header_field(o, prefix, veh->info[i].name, "");
        }
    }
    cli_out_putc(o, '\n');
}

static void series_row(cli_out *o, const vds_vehicle_spec *veh, const vds_sim_result *r, size_t j)
{
    const size_t n = r->n_points, nw = r->n_wheels;
    cli_out_printf(o, "%.6f", (double)j * r->config.dx_m);
    for (size_t i = 0; i < nw; ++i) {
        const double v[2] = {r->terrain.mu_px[i * n + j],
                             veh->model.wheel[i].r0_m * r->terrain.r_factor[i * n + j]};
        csv_numbers(o, v, 2, 8);
    }
    for (int d = 0; d < VDS_N_DRIVELINES; ++d) {
        if (!r->eta[d])
            continue;
        const int ok = r->status[d][j] == 0;
        const unsigned char st = r->status[d][j];
        cli_out_printf(o, ",%s", ok ? "ok" : st < 9 ? vds_status_word((vds_status)st) : "error");
        const double v[3] = {r->eta[d][j], r->V[d][j], r->s_da[d][j]};
        const double *cols[PER_WHEEL_QUANTITIES] = {r->u[d], r->s[d], r->F[d], r->T[d], r->omega[d]};
        if (ok)
            csv_numbers(o, v, 3, 8);
        else
            cli_out_puts(o, ",,,");
        for (size_t k = 0; k < PER_WHEEL_QUANTITIES; ++k)
            for (size_t i = 0; i < nw; ++i) {
                cli_out_putc(o, ',');
                if (ok)
                    out_csv_number(o, cols[k][i * n + j], 8);
            }
    }
    cli_out_putc(o, '\n');
}

int out_series_csv(const char *cmd, const char *path, const vds_vehicle_spec *veh,
                   const vds_sim_result *r, size_t j0, size_t j1, size_t stride)
{
    cli_out o;
    if (cli_out_open(&o, cmd, path) != 0)
        return VDS_EXIT_IO;
    series_header(&o, veh, r);
    if (j1 > r->n_points)
        j1 = r->n_points;
    if (stride < 1)
        stride = 1;
    for (size_t j = j0; j < j1; j += stride)
        series_row(&o, veh, r, j);
    return cli_out_close(&o);
}

/* ---- the envelope ---------------------------------------------------------------------------- */

/* Columns: x_m, x_end_m, x_mid_m; per wheel mu and r_m (min, max, mean each); per driveline
 * with a series: mobile_fraction, eta, V_x_m_s, s_da (3 each) and per wheel F_N, s (3 each). */
enum { ENV_X = 3, ENV_PER_WHEEL = 6, ENV_DL_SCALARS = 1 + 3 * 3, ENV_DL_PER_WHEEL = 6 };

int out_envelope_column(const vds_sim_result *r, out_col q, int d, size_t i, out_stat stat)
{
    const size_t nw = r->n_wheels, s = (size_t)stat;
    if (stat > OUT_MEAN)
        return 0;
    if (q == OUT_COL_X)
        return (int)(1 + s);
    if (q == OUT_COL_MU || q == OUT_COL_R)
        return i < nw ? (int)(ENV_X + 1 + ENV_PER_WHEEL * i + 3u * (size_t)(q == OUT_COL_R) + s) : 0;
    if (d < 0 || d >= VDS_N_DRIVELINES || !r->eta[d])
        return 0;
    size_t col = ENV_X + ENV_PER_WHEEL * nw + 1;
    for (int e = 0; e < d; ++e)
        if (r->eta[e])
            col += ENV_DL_SCALARS + ENV_DL_PER_WHEEL * nw;
    switch (q) {
    case OUT_COL_STATUS: return (int)col;
    case OUT_COL_ETA: return (int)(col + 1 + s);
    case OUT_COL_V_X: return (int)(col + 4 + s);
    case OUT_COL_S_DA: return (int)(col + 7 + s);
    case OUT_COL_F:
    case OUT_COL_S:
        return i < nw ? (int)(col + ENV_DL_SCALARS + ENV_DL_PER_WHEEL * i +
                              3u * (size_t)(q == OUT_COL_S) + s)
                      : 0;
    default: return 0;
    }
}

static void envelope_header(cli_out *o, const vds_vehicle_spec *veh, const vds_sim_result *r)
{
    static const char *const stat[3] = {"_min", "_max", "_mean"};
    cli_out_puts(o, "x_m,x_end_m,x_mid_m");
    for (size_t i = 0; i < r->n_wheels; ++i)
        for (int q = 0; q < 2; ++q)
            for (int k = 0; k < 3; ++k)
                header_field(o, q ? "r_m_" : "mu_", veh->info[i].name, stat[k]);
    for (int d = 0; d < VDS_N_DRIVELINES; ++d) {
        if (!r->eta[d])
            continue;
        const char *dn = vds_driveline_name(d);
        cli_out_printf(o, ",%s_mobile_fraction", dn);
        static const char *const scalar[3] = {"eta", "V_x_m_s", "s_da"};
        for (int q = 0; q < 3; ++q)
            for (int k = 0; k < 3; ++k)
                cli_out_printf(o, ",%s_%s%s", dn, scalar[q], stat[k]);
        for (size_t i = 0; i < r->n_wheels; ++i)
            for (int q = 0; q < 2; ++q) {
                char prefix[48];
                snprintf(prefix, sizeof prefix, "%s_%s_", dn, q ? "s" : "F_N");
                for (int k = 0; k < 3; ++k)
                    header_field(o, prefix, veh->info[i].name, stat[k]);
            }
    }
    cli_out_putc(o, '\n');
}

/* Min, max and mean of v[j0 .. j1) at the steps where ok(j) (all when mask is NULL). */
static void stats3(const double *v, size_t j0, size_t j1, const unsigned char *mask,
                   double scale, double out[3])
{
    double lo = HUGE_VAL, hi = -HUGE_VAL, sum = 0.0;
    size_t n = 0;
    for (size_t j = j0; j < j1; ++j) {
        if (mask && mask[j] != 0)
            continue;
        const double x = v[j] * scale;
        lo = fmin(lo, x);
        hi = fmax(hi, x);
        sum += x;
        ++n;
    }
    out[0] = n ? lo : NAN;
    out[1] = n ? hi : NAN;
    out[2] = n ? sum / (double)n : NAN;
}

static void envelope_row(cli_out *o, const vds_vehicle_spec *veh, const vds_sim_result *r,
                         size_t j0, size_t j1)
{
    const size_t n = r->n_points, nw = r->n_wheels;
    const double dx = r->config.dx_m;
    cli_out_printf(o, "%.6f,%.6f,%.6f", (double)j0 * dx, (double)(j1 - 1) * dx,
                   0.5 * (double)(j0 + j1 - 1) * dx);
    double v[3];
    for (size_t i = 0; i < nw; ++i) {
        stats3(r->terrain.mu_px + i * n, j0, j1, NULL, 1.0, v);
        csv_numbers(o, v, 3, 8);
        stats3(r->terrain.r_factor + i * n, j0, j1, NULL, veh->model.wheel[i].r0_m, v);
        csv_numbers(o, v, 3, 8);
    }
    for (int d = 0; d < VDS_N_DRIVELINES; ++d) {
        if (!r->eta[d])
            continue;
        const unsigned char *m = r->status[d];
        size_t mobile = 0;
        for (size_t j = j0; j < j1; ++j)
            mobile += m[j] == 0;
        const double frac = (double)mobile / (double)(j1 - j0);
        csv_numbers(o, &frac, 1, 8);
        const double *scalar[3] = {r->eta[d], r->V[d], r->s_da[d]};
        for (int q = 0; q < 3; ++q) {
            stats3(scalar[q], j0, j1, m, 1.0, v);
            csv_numbers(o, v, 3, 8);
        }
        for (size_t i = 0; i < nw; ++i) {
            stats3(r->F[d] + i * n, j0, j1, m, 1.0, v);
            csv_numbers(o, v, 3, 8);
            stats3(r->s[d] + i * n, j0, j1, m, 1.0, v);
            csv_numbers(o, v, 3, 8);
        }
    }
    cli_out_putc(o, '\n');
}

int out_envelope_csv(const char *cmd, const char *path, const vds_vehicle_spec *veh,
                     const vds_sim_result *r, size_t n_bins)
{
    cli_out o;
    if (cli_out_open(&o, cmd, path) != 0)
        return VDS_EXIT_IO;
    envelope_header(&o, veh, r);
    const size_t n = r->n_points;
    if (n_bins < 1)
        n_bins = 1;
    if (n_bins > n)
        n_bins = n;
    for (size_t b = 0; b < n_bins; ++b) {
        const size_t j0 = b * n / n_bins, j1 = (b + 1) * n / n_bins;
        if (j1 > j0)
            envelope_row(&o, veh, r, j0, j1);
    }
    return cli_out_close(&o);
}
