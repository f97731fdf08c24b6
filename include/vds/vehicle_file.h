/**
 * @file vehicle_file.h
 * @brief Vehicle descriptions: JSON files and built-in presets.
 *
 * Not part of the real-time core: this module allocates while parsing (cJSON).
 * The schema is documented in docs/vehicle-file.md.
 */
#ifndef VDS_VEHICLE_FILE_H
#define VDS_VEHICLE_FILE_H

#include <stddef.h>

#include "vds/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Names and limits of a wheel that the model itself does not need. */
typedef struct {
    char name[32];         /**< e.g. "FL" */
    int axle;              /**< axle number, 1 = front */
    char side[8];          /**< "left", "right" or "center" (axle-equivalent wheel) */
    double T_max_N_m;      /**< motor torque limit at the wheel [N m]; HUGE_VAL = none */
    double omega_max_rad_s;/**< motor speed limit at the wheel [rad/s]; HUGE_VAL = none */
    double P_max_W;        /**< motor power limit [W]; HUGE_VAL = none */
} vds_wheel_info;

/** A vehicle as described in a file. */
typedef struct {
    char name[64];
    double mass_kg;
    double g_m_s2;
    vds_vehicle model;          /**< u_fd, omega_0, F_sum and the wheels */
    int speed_from_V_a_star;    /**< 1: omega_0 was derived from V_a* */
    double V_a_star_m_s;        /**< as given, or derived from omega_0 */
    int resistance_from_parts;  /**< 1: F_sum from Eq. (2) parts */
    vds_resistance resistance;  /**< the parts, when given */
    double tread_m;             /**< B_t [m], Eq. (31); 0 = not given */
    double wheelbase_m;         /**< l_2 [m], Eq. (31); 0 = not given */
    double cornering_stiffness_N_rad; /**< C_alpha [N/rad], Eq. (31); 0 = not given */
    vds_wheel_info info[VDS_MAX_WHEELS];
} vds_vehicle_spec;

/** Length of an error message buffer that always suffices. */
#define VDS_ERRMSG_LEN 512

/** Result of reading a file. */
typedef enum {
    VDS_READ_OK = 0,
    VDS_READ_IO = 1,      /**< the file could not be opened or read */
    VDS_READ_INVALID = 2  /**< syntax error or a value outside what is allowed */
} vds_read_status;

/**
 * Parses a vehicle description.
 * @param[in]  text    JSON text (NUL-terminated)
 * @param[in]  source  name used in messages (a file path)
 * @param[out] spec    the vehicle
 * @param[out] err     message of VDS_ERRMSG_LEN bytes: "SOURCE: field 'F': value V: allowed ..."
 */
vds_read_status vds_vehicle_parse(const char *text, const char *source, vds_vehicle_spec *spec,
                                  char *err);

/** Reads and parses a vehicle file. */
vds_read_status vds_vehicle_read_file(const char *path, vds_vehicle_spec *spec, char *err);

/** Fills spec with a built-in preset; returns 0, or -1 if the name is unknown. */
int vds_vehicle_preset(const char *name, vds_vehicle_spec *spec);

/** Comma-separated names of the built-in presets. */
const char *vds_vehicle_preset_names(void);

/** Sum of the normal loads R_z [N] of the wheels. */
double vds_vehicle_sum_R_z(const vds_vehicle *veh);

#ifdef __cplusplus
}
#endif
#endif
