/*
 * The VDS as a vehicle computer runs it: the real-time core only (libm, no allocation, no
 * globals), one loop at the encoder rate.
 *
 *   every 1 ms   read a sensor sample (encoder counts, motor torques from current, IMU, and
 *                the ground speed when a new one has arrived) -> vds_estimator_update
 *   every 10 ms  vds_estimate_to_input (with the fallback rule for soils that are not
 *                identifiable) -> vds_controller_update -> the motors' speed references and
 *                torque feed-forward (vds_controller_output)
 *
 * The sensor samples here come from a stand-in for the vehicle's buses (read_sensors below: a
 * vehicle at 4 m/s on a soil of mu 0.45, k 5, whose wheels follow the commanded speeds
 * exactly); on a vehicle, read_sensors and send_commands are the only parts to replace.
 * Build (installed library): cc vehicle_computer.c $(pkg-config --cflags --libs vds-core)
 * Run: ./vehicle_computer [SECONDS]   (default 5; prints the commands every 0.5 s)
 * Exit: 0, or 1 when a call of the core refuses its input (the message says which).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <vds/controller.h>
#include <vds/estimator.h>
#include <vds/optimize.h>
#include <vds/vehicle.h>

#define DT_S 0.001          /* the encoder rate: 1 kHz */
#define CONTROL_EVERY 10    /* the control rate: 100 Hz */
#define TWO_PI 6.283185307179586

/* ---- the stand-in for the vehicle's buses ------------------------------------------------ */

typedef struct {
    double V_m_s, mu, k;                 /* the true vehicle speed and soil */
    double r_m[VDS_MAX_WHEELS];          /* the true rolling radii */
    double theta[VDS_MAX_WHEELS];        /* wheel angles [rad] */
    double omega_rad_s[VDS_MAX_WHEELS];  /* wheel speeds: the last commands */
    double V_hist[VDS_EST_MAX_DELAY];    /* for the ground speed's latency */
    long step;
} bus;

/* One sample: wheels at their commanded speeds, forces from the soil's law at their slips. */
static void read_sensors(bus *b, const vds_vehicle_spec *spec, int ground_delay,
                         vds_sensor_sample *z)
{
    memset(z, 0, sizeof *z);
    /* the speed varies by 5 % over 2 s: the slips move along the law (one operating point
     * alone fixes only one point of it) */
    const double t = (double)b->step * DT_S, V_prev = b->V_m_s;
    b->V_m_s = 4.0 * (1.0 + 0.05 * sin(TWO_PI * t / 2.0));
    z->a_x_m_s2 = (b->V_m_s - V_prev) / DT_S;
    for (size_t i = 0; i < spec->model.n; ++i) {
        const double s = 1.0 - b->V_m_s / (b->omega_rad_s[i] * b->r_m[i]);
        const double R_z = spec->model.wheel[i].traction.R_z_N;
        const double F = b->mu * R_z * (s >= 0.0 ? 1.0 - exp(-b->k * s) : -(1.0 - exp(b->k * s)));
        b->theta[i] += b->omega_rad_s[i] * DT_S;
        z->counts[i] = floor(b->theta[i] * spec->sensors.encoder_counts_per_rev / TWO_PI);
        z->torque_N_m[i] = b->r_m[i] * F;
    }
    b->V_hist[b->step % VDS_EST_MAX_DELAY] = b->V_m_s;
    if (b->step >= ground_delay && b->step % 100 == 0) { /* a 10 Hz ground speed sensor */
        z->ground_valid = 1;
        z->ground_speed_m_s = b->V_hist[(b->step - ground_delay) % VDS_EST_MAX_DELAY];
    }
    ++b->step;
}

static void send_commands(bus *b, size_t n, const vds_controller_output *out)
{
    for (size_t i = 0; i < n; ++i)
        b->omega_rad_s[i] = out->omega_rad_s[i];
}

/* ---- the vehicle computer ------------------------------------------------------------------ */

static int fail(const char *call, vds_status st)
{
    fprintf(stderr, "vehicle_computer: %s: %s\n", call, vds_status_word(st));
    return 1;
}

int main(int argc, char **argv)
{
    double seconds = 5.0;
    if (argc > 1) {
        char *end;
        seconds = strtod(argv[1], &end);
        if (end == argv[1] || *end != '\0' || !(seconds > 0.0 && seconds <= 3600.0)) {
            fprintf(stderr, "usage: vehicle_computer [SECONDS]  (0 < SECONDS <= 3600)\n");
            return 1;
        }
    }
    /* set-up: the vehicle, its estimator and its controller (all caller-owned) */
    static vds_vehicle_spec spec;
    static vds_estimator est;
    static vds_controller ctrl;
    vds_status st = vds_vehicle_preset("paper-4x4-ev", &spec);
    if (st != VDS_OK)
        return fail("vds_vehicle_preset", st);
    vds_estimator_params ep;
    if ((st = vds_estimator_params_default(&spec, DT_S, &ep)) != VDS_OK)
        return fail("vds_estimator_params_default", st);
    ep.ground_delay_samples = 100; /* the ground speed arrives 0.1 s late */
    const double V0 = 4.0;
    if ((st = vds_estimator_init(&est, &spec, &ep, V0)) != VDS_OK)
        return fail("vds_estimator_init", st);
    vds_opt_problem prob;
    if ((st = vds_opt_problem_for_vehicle(&spec, VDS_NORM_RATIO_SUM, &prob)) != VDS_OK)
        return fail("vds_opt_problem_for_vehicle", st);
    if ((st = vds_controller_init(&ctrl, &spec.model, &prob)) != VDS_OK)
        return fail("vds_controller_init", st);

    bus b = {.V_m_s = V0, .mu = 0.45, .k = 5.0};
    const size_t n = spec.model.n;
    for (size_t i = 0; i < n; ++i) { /* the nominal radii; start at 10 % slip */
        b.r_m[i] = spec.model.wheel[i].r0_m;
        b.omega_rad_s[i] = V0 / (b.r_m[i] * 0.9);
    }
    const double omega0 = spec.model.omega0_rad_s; /* the transfer-case speed asked for */
    const long steps = lround(seconds / DT_S);
    unsigned long updates = 0, held = 0;
    vds_estimate e;
    vds_controller_output out;
    memset(&out, 0, sizeof out);
    for (long j = 1; j <= steps; ++j) {
        vds_sensor_sample z;
        read_sensors(&b, &spec, ep.ground_delay_samples, &z);
        if ((st = vds_estimator_update(&est, &z, &e)) != VDS_OK)
            return fail("vds_estimator_update", st);
        if (j % CONTROL_EVERY != 0)
            continue;
        vds_controller_input in;
        if ((st = vds_estimate_to_input(&est, &e, omega0, &in)) != VDS_OK)
            return fail("vds_estimate_to_input", st);
        ++updates;
        if (vds_controller_update(&ctrl, &in, &out) != VDS_OK)
            ++held; /* a refused step keeps the last commands (out holds them) */
        send_commands(&b, n, &out);
        if (j % 500 == 0) {
            printf("t %5.2f s  V %.3f m/s  mu", (double)j * DT_S, e.V_x_m_s);
            for (size_t i = 0; i < n; ++i)
                printf(" %.3f%s", e.mu_px[i], e.identifiable[i] ? "" : "?");
            printf("  omega");
            for (size_t i = 0; i < n; ++i)
                printf(" %.3f", out.omega_rad_s[i]);
            printf(" rad/s  eta_vmp %.4f\n", out.eta_vmp);
        }
    }
    printf("control steps: %lu, held: %lu (\"?\": not identifiable, the fallback mu is used)\n",
           updates, held);
    return 0;
}
