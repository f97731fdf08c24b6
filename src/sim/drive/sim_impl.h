/* One driveline on one course (run.c), shared by the run, the steady state and Monte Carlo. */
#ifndef VDS_DRIVE_SIM_IMPL_H
#define VDS_DRIVE_SIM_IMPL_H

#include "vds/drive.h"
#include "vds/drive_driver.h"
#include "vds/drive_track.h"

/* The mode's operating point: the locked driveline's quasi-static equilibrium on the nominal
 * soil, scaled to the target (the start state of every driveline, the driver's feed-forward). */
typedef struct {
    double V_x_m_s, omega_wheel_rad_s;
    double s[VDS_MAX_WHEELS], T_N_m[VDS_MAX_WHEELS];
    double omega0_nominal_rad_s, V_nominal_m_s, P_nominal_W;
} drive_op;

vds_status drive_operating_point(const vds_vehicle_spec *veh, const vds_drive_config *cfg,
                                 drive_op *op, char *err);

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

/* Sets a simulation up on the terrain `ter` (sampled with `seed`) from the operating point. */
vds_status drive_sim_init(drive_sim *s, const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                          const vds_course *course, const vds_drive_config *cfg, size_t k,
                          unsigned long seed, const drive_op *op, char *err);
/* One plant step with the driveline, the driver, the steering and the tracks. */
vds_status drive_sim_step(drive_sim *s);
void drive_sim_free(drive_sim *s);
/* Mean wheel speed (the differential tree's input for a mechanical layout). */
double drive_sim_root_speed(const drive_sim *s);

#endif
