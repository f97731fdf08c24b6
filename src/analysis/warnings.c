/* Plausibility warnings (warnings.h; the rules are argued in docs/warnings.md). */
#include "vds/warnings.h"

#include "vds/fair.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

void vds_warnings_init(vds_warnings *w)
{
    if (w)
        memset(w, 0, sizeof *w);
}

void vds_warn(vds_warnings *w, const char *code, const char *fmt, ...)
{
    if (!w || !code || !fmt)
        return;
    char msg[VDS_WARNING_LEN];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    for (size_t k = 0; k < w->n; ++k)
        if (strcmp(w->w[k].code, code) == 0 && strcmp(w->w[k].message, msg) == 0)
            return;
    if (w->n >= VDS_MAX_WARNINGS) {
        ++w->dropped;
        return;
    }
    w->w[w->n].code = code;
    memcpy(w->w[w->n].message, msg, sizeof msg);
    ++w->n;
}

int vds_warnings_has(const vds_warnings *w, const char *code)
{
    for (size_t k = 0; w && k < w->n; ++k)
        if (strcmp(w->w[k].code, code) == 0)
            return 1;
    return 0;
}

/* ---- the vehicle ----------------------------------------------------------------------------- */

static const double deg = 3.14159265358979323846 / 180.0;

/* sum R_z against the weight's normal part: the mismatch and what its ratio suggests. */
static void check_loads(const vds_vehicle_spec *spec, double grade_deg, vds_warnings *w)
{
    if (isnan(grade_deg))
        grade_deg = spec->resistance_from_parts ? spec->resistance.grade_deg : 0.0;
    const double W_n = spec->mass_kg * spec->g_m_s2 * cos(grade_deg * deg);
    const double sum = vds_vehicle_sum_R_z(&spec->model);
    if (!(W_n > 0.0) || !(sum > 0.0))
        return;
    const double q = sum / W_n;
    if (!(fabs(q - 1.0) > VDS_WARN_LOAD_SUM_REL))
        return;
    vds_warn(w, "load_sum",
             "the wheels' normal loads add up to %.6g N, but m g cos(grade) = %.6g N (mass %.6g kg, "
             "g %.6g m/s^2, grade %.6g deg): %+.3g %% apart, allowed 1 %% (expected when some "
             "axles are not driven: the file lists the driven wheels only)",
             sum, W_n, spec->mass_kg, spec->g_m_s2, grade_deg, 100.0 * (q - 1.0));
    if (q > 0.5e-3 && q < 2e-3)
        vds_warn(w, "units_load_kN",
                 "the loads are %.4g times the weight: R_z_N looks like kN (or mass_kg like grams); "
                 "loads are in N", q);
    else if (q > 500.0 && q < 2000.0)
        vds_warn(w, "units_mass_t",
                 "the loads are %.4g times the weight: mass_kg looks like tonnes (or R_z_N like "
                 "mN); the mass is in kg", q);
    else if (q > 0.9 / spec->g_m_s2 && q < 1.1 / spec->g_m_s2)
        vds_warn(w, "units_load_kg",
                 "the loads are 1/g = %.4g times the weight: R_z_N looks like a mass in kg (or "
                 "mass_kg like a weight in N); loads are forces in N", q);
}

/* Radii against real tyres, loads against the wheels' size, wheels of neighbouring axles. */
static void check_wheels(const vds_vehicle_spec *spec, vds_warnings *w)
{
    const vds_vehicle *m = &spec->model;
    double density = 0.0;
    for (size_t i = 0; i < m->n; ++i) {
        const double r = m->wheel[i].r0_m;
        if (r > VDS_WARN_RADIUS_MAX_M)
            vds_warn(w, "units_radius",
                     "wheel %s: r0_m %.6g m is larger than any tyre (the largest, on mining "
                     "trucks, are about 2 m): centimetres or millimetres? radii are in m",
                     spec->info[i].name, r);
        density += m->wheel[i].traction.R_z_N / (spec->g_m_s2 * r * r) / (double)m->n;
    }
    if (m->n > 0 && density < VDS_WARN_LOAD_DENSITY_MIN_KG_M2)
        vds_warn(w, "units_light_load",
                 "the wheels carry on average R_z / (g r0^2) = %.3g kg/m^2, less than 20 (real "
                 "wheels: 400 for a planetary rover to 1e4 for a truck): the loads look like kN "
                 "and the mass like tonnes",
                 density);
    const vds_geometry *g = &spec->geometry;
    if (!(g->wheelbase_m > 0.0))
        return;
    double r_axle[VDS_MAX_AXLES] = {0.0};
    for (size_t i = 0; i < m->n; ++i) {
        const int a = spec->info[i].axle;
        if (a >= 1 && a <= VDS_MAX_AXLES)
            r_axle[a - 1] = fmax(r_axle[a - 1], m->wheel[i].r0_m);
    }
    int prev = -1;
    for (int a = 0; a < g->n_axles && a < VDS_MAX_AXLES; ++a) {
        if (!(r_axle[a] > 0.0))
            continue;
        if (prev >= 0) {
            const double gap = g->axle_x_m[a] - g->axle_x_m[prev];
            if (gap < r_axle[a] + r_axle[prev])
                vds_warn(w, "wheel_overlap",
                         "axles %d and %d are %.4g m apart, but their wheels' radii add up to "
                         "%.4g m: the wheels would overlap (geometry.axle_x_m or r0_m in another "
                         "unit?)",
                         prev + 1, a + 1, gap, r_axle[a] + r_axle[prev]);
        }
        prev = a;
    }
}

void vds_check_vehicle(const vds_vehicle_spec *spec, double grade_deg, vds_warnings *w)
{
    if (!spec || !w)
        return;
    check_loads(spec, grade_deg, w);
    check_wheels(spec, w);
}

/* ---- motor limits --------------------------------------------------------------------------- */

int vds_motor_limit_flags(const vds_vehicle_spec *spec, const vds_state *st, unsigned *flags)
{
    if (!spec || !st || !flags)
        return 0;
    const double slack = 1.0 + 1e-9;
    int count = 0;
    for (size_t i = 0; i < st->n && i < VDS_MAX_WHEELS; ++i) {
        const vds_wheel_info *m = &spec->info[i];
        unsigned f = 0;
        if (st->omega_rad_s[i] > m->omega_max_rad_s * slack)
            f |= VDS_LIMIT_SPEED;
        if (st->status == VDS_OK) {
            if (fabs(st->torque_N_m[i]) > m->T_max_N_m * slack)
                f |= VDS_LIMIT_TORQUE;
            if (st->power_W[i] > m->P_max_W * slack)
                f |= VDS_LIMIT_POWER;
        }
        flags[i] = f;
        count += f != 0;
    }
    return count;
}

const char *vds_limit_name(unsigned bit)
{
    switch (bit) {
    case VDS_LIMIT_TORQUE: return "torque";
    case VDS_LIMIT_SPEED: return "speed";
    case VDS_LIMIT_POWER: return "power";
    default: return NULL;
    }
}

/* ---- results --------------------------------------------------------------------------------- */

void vds_check_state(const vds_vehicle_spec *spec, const vds_state *st, const char *who,
                     vds_warnings *w)
{
    if (!spec || !st || !w || st->status != VDS_OK)
        return;
    double loss = 0.0, P = 0.0;
    for (size_t i = 0; i < st->n; ++i) {
        loss += st->F_x_N[i] * (st->V_t_m_s[i] - st->V_x_m_s);
        P += st->power_W[i];
    }
    if (P > 0.0 && loss > VDS_WARN_SLIP_LOSS_SHARE * P)
        vds_warn(w, "slip_loss",
                 "%s: the slip power loss sum F_i (V_t,i - V_x) = %.6g W is %.1f %% of the wheel "
                 "power %.6g W (more than 30 %%: the wheels run far past the efficient part of "
                 "the traction law)",
                 who ? who : "the result", loss, 100.0 * loss / P, P);
}

/* The wheels braking in a state (F_i < 0 beyond rounding), as a list of names. */
static int braking_wheels(const vds_vehicle_spec *spec, const vds_state *st, char *names,
                          size_t cap)
{
    int count = 0;
    names[0] = '\0';
    for (size_t i = 0; i < st->n; ++i) {
        const vds_traction *t = &spec->model.wheel[i].traction;
        if (st->F_x_N[i] < -1e-9 * t->mu_px * t->R_z_N) {
            const size_t len = strlen(names);
            snprintf(names + len, cap - len, "%s%s", count ? ", " : "", spec->info[i].name);
            ++count;
        }
    }
    return count;
}

void vds_check_optimum(const vds_vehicle_spec *spec, const vds_opt_problem *p,
                       const vds_opt_result *r, vds_warnings *w)
{
    if (!spec || !p || !r || !w || r->status != VDS_OK)
        return;
    const vds_state *st = &r->state;
    double inv = 0.0;
    for (size_t i = 0; i < st->n; ++i)
        inv += 1.0 / st->u[i];
    const double inv_base = (double)st->n / spec->model.u_fd;
    if (p->norm == VDS_NORM_NONE)
        vds_warn(w, "norm_none",
                 "--norm none: only the ratio bounds and motor limits stop the wheels (%s); "
                 "eta %.6g measures those bounds, not a better distribution: the mean wheel "
                 "speed is %.4g times the base driveline's; compare with --norm power or "
                 "mean-speed",
                 r->speed_bounded ? "a bound is active" : "no bound is active", st->eta_vmp,
                 inv / inv_base);
    else if (st->eta_vmp > 1.0)
        vds_warn(w, "eta_above_one",
                 "eta %.6g > 1: V_x above V_a*, which %s turning faster than with "
                 "u_fd; the %s budget let the mean wheel speed rise to %.4g times the base "
                 "driveline's (sum 1/u_i = %.6g against n / u_fd = %.6g)",
                 st->eta_vmp, p->no_skid ? "without skid needs every wheel" : "needs the driving wheels",
                 vds_normalization_name(p->norm), inv / inv_base, inv, inv_base);
    char names[VDS_MAX_WHEELS * 34];
    if (p->norm == VDS_NORM_RATIO_SUM && braking_wheels(spec, st, names, sizeof names) > 0)
        vds_warn(w, "ratio_sum_braking",
                 "wheels %s brake (F_x < 0) under the ratio-sum normalization: a slow braking "
                 "wheel spends ratio so that the others may turn faster; use --norm power or "
                 "mean-speed to compare drivelines with skid allowed",
                 names);
    vds_check_state(spec, st, "the optimum", w);
}

void vds_check_simulation(const vds_vehicle_spec *spec, const vds_sim_result *r, vds_warnings *w)
{
    if (!spec || !r || !w)
        return;
    const vds_normalization norm = r->config.norm;
    for (int d = 0; d < VDS_N_DRIVELINES; ++d) {
        const vds_sim_stats *s = &r->stats[d];
        if (s->steps == 0)
            continue;
        const int budgeted = d >= VDS_DRIVELINE_EQUAL_SLIP;
        char name[128];
        if (budgeted && isfinite(r->config.norm_target))
            snprintf(name, sizeof name, "%s driveline (normalization %s, budget %.6g)",
                     vds_driveline_name(d), vds_normalization_name(norm), r->config.norm_target);
        else if (budgeted)
            snprintf(name, sizeof name, "%s driveline (normalization %s)", vds_driveline_name(d),
                     vds_normalization_name(norm));
        else
            snprintf(name, sizeof name, "%s driveline", vds_driveline_name(d));
        const char *motors = budgeted ? "one per wheel, the vehicle file's limits"
                                      : "one central motor, the wheels' limits summed";
        if (s->mobile == 0)
            vds_warn(w, "cannot_move",
                     "the %s moves at none of the %zu steps (immobilized %.2f %%, infeasible "
                     "%.2f %%, motor-limited %.2f %%%s%s%s)",
                     name, s->steps, 100.0 * s->immobilized_fraction,
                     100.0 * s->infeasible_fraction, 100.0 * s->motor_limited_fraction,
                     s->motor_limited_fraction > 0.0 ? ": its motors, " : "",
                     s->motor_limited_fraction > 0.0 ? motors : "",
                     s->motor_limited_fraction > 0.0 ? ", cannot deliver what traction allows" : "");
        else if (s->motor_limited_fraction > 0.0)
            vds_warn(w, "motor_limited",
                     "the %s is motor-limited at %.2f %% of the steps: its motors (%s) cannot "
                     "deliver the torque, speed or power that traction would allow, so it does "
                     "not move there",
                     name, 100.0 * s->motor_limited_fraction, motors);
        if (budgeted && s->mobile > 0 && s->eta_mean > 1.0)
            vds_warn(w, "eta_above_one",
                     "the %s has a mean eta %.4f > 1: V_x above V_a*, which needs the wheels "
                     "turning faster on average than with u_fd; the budget allowed it",
                     name, s->eta_mean);
        if (budgeted && norm == VDS_NORM_RATIO_SUM && s->braking_fraction > 0.0)
            vds_warn(w, "ratio_sum_braking",
                     "the %s brakes a wheel at %.2f %% of the steps: under ratio-sum a slow "
                     "braking wheel spends ratio so that the others may turn faster; use --norm "
                     "power or mean-speed",
                     name, 100.0 * s->braking_fraction);
        if (s->mobile > 0 && s->power_mean_W > 0.0 &&
            s->slip_power_loss_mean_W > VDS_WARN_SLIP_LOSS_SHARE * s->power_mean_W)
            vds_warn(w, "slip_loss",
                     "the %s loses %.6g W to slip on average, %.1f %% of its mean wheel power "
                     "%.6g W (more than 30 %%)",
                     name, s->slip_power_loss_mean_W,
                     100.0 * s->slip_power_loss_mean_W / s->power_mean_W, s->power_mean_W);
    }
}
