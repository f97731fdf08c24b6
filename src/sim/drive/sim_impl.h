/* One driveline on one course (run.c), shared by the run, the steady state and Monte Carlo. */
#ifndef VDS_DRIVE_SIM_IMPL_H
#define VDS_DRIVE_SIM_IMPL_H

#include "vds/drive.h"
#include "vds/drive_driver.h"
#include "vds/drive_track.h"

/* The time-domain vehicle's speed domain [m/s]: beyond it a run is stopped as diverged
 * (docs/dynamics.md, "Diverged runs"). */
#define DRIVE_V_MODEL_MAX_M_S 100.0

/* The mode's operating point: the locked driveline's quasi-static equilibrium on the nominal
 * soil, scaled to the target (the start state of every driveline, the driver's feed-forward). */
typedef struct {
    double V_x_m_s, omega_wheel_rad_s;
    double s[VDS_MAX_WHEELS], T_N_m[VDS_MAX_WHEELS];
    double omega0_nominal_rad_s, V_nominal_m_s, P_nominal_W;
} drive_op;

vds_status drive_operating_point(const vds_vehicle_spec *veh, const vds_drive_config *cfg,
                                 drive_op *op, char *err);

/* Input checks at the boundary (setup.c), each with a message naming the field in err:
 * the vehicle as vds drive runs it (the model's domain, vds_vehicle_spec_check, geometry, two
 * axles, dynamics > 0), a course table reaching distance_m, and all four inputs with the
 * configuration (NULL pointers: VDS_ERR_INVALID). */
vds_status drive_check_vehicle(const vds_vehicle_spec *veh, char *err);
vds_status drive_check_course(const vds_course *c, double distance_m, char *err);
vds_status drive_check_inputs(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                              const vds_course *course, const vds_drive_config *cfg, char *err);

typedef struct {
    const vds_vehicle_spec *veh;
    const vds_course *course;
    const vds_drive_config *cfg;
    double dt;
    long step;
    vds_plant plant;
    vds_plant_state st;
    vds_plant_soil soil;
    vds_track track;
    int need_course, has_followers;
    const vds_driveline *dl;
    void *dl_state;
    vds_drive_layout layout;
    vds_diff_tree tree;
    vds_motor motor[VDS_MAX_WHEELS];
    double T_motor[VDS_MAX_WHEELS];
    vds_drive_command cmd;
    vds_driver driver;
    double kappa;
    double g[VDS_MAX_WHEELS], p[VDS_MAX_WHEELS];
    size_t hint[VDS_MAX_WHEELS], hint_ref;
    double s_ref, offset;
    double P_motor_W;
    vds_plant_flows flows;
} drive_sim;

/* The divergence watch of a run (sim.c; docs/dynamics.md, "Diverged runs"): the energy sums,
 * the bounds of the run and, once tripped, what diverged, when and where. */
typedef enum {
    DRIVE_OK = 0,
    DRIVE_NOT_FINITE,   /* a state variable or flow is NaN or infinite */
    DRIVE_LIFT_OFF,     /* a wheel's load would be negative: the vehicle tips */
    DRIVE_OVERSPEED,    /* faster than the motors can make it */
    DRIVE_ENERGY_GAIN,  /* more kinetic energy than the start's plus all the motors gave */
    DRIVE_BALANCE       /* the energy balance does not close */
} drive_fault;

typedef struct {
    double KE0_J;        /* kinetic energy at the start */
    double E_tyre_J;     /* the most the tyres' deflections can hold and give back */
    double V_cap_m_s;    /* the motors' reach, at most DRIVE_V_MODEL_MAX_M_S */
    int V_cap_by_motors; /* 1: the motors set V_cap_m_s; 0: the model's domain */
    double V0_m_s, dt_s;
    double E_motor, E_in, E_res, E_slip, E_lat, E_brake, E_diff; /* [J] so far */
    drive_fault fault;
    double t_s;
    long step;
    size_t wheel;        /* DRIVE_LIFT_OFF */
    double a_x_m_s2, a_y_m_s2;
    char what[200];
} drive_watch;

/* Sets a simulation up on the terrain `ter` (sampled with `seed`) from the operating point. */
vds_status drive_sim_init(drive_sim *s, const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                          const vds_course *course, const vds_drive_config *cfg, size_t k,
                          unsigned long seed, const drive_op *op, char *err);
/* One plant step with the driveline, the driver, the steering and the tracks. */
vds_status drive_sim_step(drive_sim *s);
void drive_sim_free(drive_sim *s);
/* Mean wheel speed (the differential tree's input for a mechanical layout). */
double drive_sim_root_speed(const drive_sim *s);

void drive_watch_init(drive_watch *w, const drive_sim *s);
/* Adds the step's flows and checks the state; returns the fault (DRIVE_OK: none). */
drive_fault drive_watch_step(drive_watch *w, const drive_sim *s);
/* E_motor - dKE - the dissipated energies [J]; *E_ref: max(E_motor, the others' magnitudes). */
double drive_watch_residual(const drive_watch *w, const drive_sim *s, double *E_ref);
/* Checks the end of a run: finite metrics and |residual| <= VDS_DRIVE_BALANCE_MAX (E_ref + KE0). */
drive_fault drive_watch_finish(drive_watch *w, const drive_sim *s, const vds_drive_metrics *m);
/* "<who>: diverged at t = ...: <what>; likely: <cause>; <what to change>" into err. */
void drive_watch_message(const drive_watch *w, const drive_sim *s, const char *who, char *err);

#endif
