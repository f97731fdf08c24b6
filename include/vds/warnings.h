/**
 * @file warnings.h
 * @brief Plausibility warnings: inputs that look like wrong units, loads that do not carry the
 *        vehicle's weight, and results that exploit a normalization rather than distribute
 *        the wheels' speeds better.
 *
 * A warning is never an error: the command still runs and prints its results; the vds program
 * writes each warning to stderr ("vds CMD: warning: ...") and into its JSON (`warnings`, a list
 * of {code, message}). The rules and their thresholds are documented in docs/warnings.md; the
 * thresholds are the named constants below.
 *
 * Messages are the program's own text with numbers and wheel names (the vehicle file's
 * character set, docs/vehicle-file.md); writers escape them for their format all the same.
 *
 * Not part of the real-time core (it is the command line's view of a vehicle and a result).
 */
#ifndef VDS_WARNINGS_H
#define VDS_WARNINGS_H

#include <stddef.h>

#include "vds/optimize.h"
#include "vds/qs_driveline.h"
#include "vds/simulate.h"
#include "vds/vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

#define VDS_MAX_WARNINGS 32
#define VDS_WARNING_LEN 400

/** The sum of the normal loads may differ from m g cos(grade) by this share [-]. */
#define VDS_WARN_LOAD_SUM_REL 0.01
/** A rolling radius above this looks like centimetres or millimetres [m] (the largest tyres,
 *  on 400 t mining trucks, have about 2 m). */
#define VDS_WARN_RADIUS_MAX_M 2.5
/** The wheels' mean R_z / (g r0^2) below this looks like loads in kN (with the mass in
 *  tonnes) [kg/m^2]: real wheels carry 400 (a planetary rover) to 1e4 (a truck) kg/m^2. */
#define VDS_WARN_LOAD_DENSITY_MIN_KG_M2 20.0
/** Slip power loss above this share of the wheels' power: the wheels run past the efficient
 *  part of the traction law (docs/warnings.md) [-]. */
#define VDS_WARN_SLIP_LOSS_SHARE 0.30

/** One warning: a stable code (a JSON word) and a message. */
typedef struct {
    const char *code;
    char message[VDS_WARNING_LEN];
} vds_warning;

/** The warnings of one command; the first VDS_MAX_WARNINGS are kept, the rest counted. */
typedef struct {
    size_t n;
    size_t dropped;
    vds_warning w[VDS_MAX_WARNINGS];
} vds_warnings;

#if defined(__GNUC__)
#define VDS_WARN_PRINTF(fmt, args) __attribute__((format(printf, fmt, args)))
#else
#define VDS_WARN_PRINTF(fmt, args)
#endif

void vds_warnings_init(vds_warnings *w);

/** Adds a warning; fmt is the program's own format string (never text from a file). A warning
 *  whose code and message equal one already there is not added twice. */
void vds_warn(vds_warnings *w, const char *code, const char *fmt, ...) VDS_WARN_PRINTF(3, 4);

/** 1 if a warning with this code is in the list. */
int vds_warnings_has(const vds_warnings *w, const char *code);

/**
 * The vehicle's plausibility (docs/warnings.md):
 *   load_sum          sum R_z differs from m g cos(grade) by more than 1 %;
 *   units_load_kN     ... and sum R_z / (m g cos) is about 1e-3: loads in kN (or mass in g);
 *   units_mass_t      ... about 1e3: the mass in tonnes (or the loads in mN);
 *   units_load_kg     ... about 1 / g: the loads as masses in kg (or the mass as a weight in N);
 *   units_radius      an r0 above 2.5 m: centimetres or millimetres;
 *   units_light_load  the wheels' mean R_z / (g r0^2) below 20 kg/m^2: loads in kN and the mass
 *                     in tonnes together (their ratio then looks right);
 *   wheel_overlap     two neighbouring axles closer than the sum of their largest radii.
 * grade_deg is the grade the vehicle stands on [deg]; NAN: the file's (resistance.grade_deg
 * when F_sum is given by its parts, else 0).
 */
void vds_check_vehicle(const vds_vehicle_spec *spec, double grade_deg, vds_warnings *w);

/**
 * The motor limits a state's commands exceed, per wheel: flags[i] gets VDS_LIMIT_TORQUE
 * (|T_i| > T_max_N_m), VDS_LIMIT_SPEED (omega_i > omega_max_rad_s), VDS_LIMIT_POWER
 * (T_i omega_i > P_max_W) bits (qs_driveline.h), each with a relative margin of 1e-9 for
 * rounding. Returns the number of wheels beyond a limit. For a state that did not move
 * (st->status not VDS_OK) only the speed is checked.
 */
int vds_motor_limit_flags(const vds_vehicle_spec *spec, const vds_state *st, unsigned *flags);

/** "torque", "speed", "power" for one VDS_LIMIT_* bit; NULL for others. */
const char *vds_limit_name(unsigned bit);

/**
 * A single state of the driveline `who` ("the optimum", "these ratios"):
 *   slip_loss    sum F_i (V_t,i - V_x) above 30 % of sum T_i omega_i.
 */
void vds_check_state(const vds_vehicle_spec *spec, const vds_state *st, const char *who,
                     vds_warnings *w);

/**
 * An optimum (vds optimize, eval --driveline vds) and its problem:
 *   norm_none          --norm none: only the ratio bounds (and motor limits) stop the wheels;
 *                      eta then measures the bounds, not the distribution;
 *   eta_above_one      eta > 1: V_x above V_a*, which without skid needs every wheel faster
 *                      than with u_fd; the budget allowed a higher mean wheel speed;
 *   ratio_sum_braking  a wheel brakes (F_i < 0) under ratio-sum: a slow braking wheel "pays"
 *                      for faster driving ones;
 * and vds_check_state's slip_loss.
 */
void vds_check_optimum(const vds_vehicle_spec *spec, const vds_opt_problem *p,
                       const vds_opt_result *r, vds_warnings *w);

/**
 * A course (vds simulate, vds report) per simulated driveline:
 *   eta_above_one      a budgeted driveline's mean eta above 1;
 *   ratio_sum_braking  the VDS brakes a wheel at some steps under ratio-sum;
 *   slip_loss          a driveline's mean slip power loss above 30 % of its mean wheel power;
 *   motor_limited      a driveline that moves is motor-limited at some steps: its motors (the
 *                      vehicle file's limits) prevent motion there;
 *   cannot_move        a driveline moves at none of the steps (with why, motors included).
 */
void vds_check_simulation(const vds_vehicle_spec *spec, const vds_sim_result *r, vds_warnings *w);

#ifdef __cplusplus
}
#endif
#endif
