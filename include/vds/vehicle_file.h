/**
 * @file vehicle_file.h
 * @brief Vehicle files (JSON, docs/vehicle-file.md) parsed into the core's vds_vehicle_spec.
 *
 * Not part of the real-time core: this module allocates while parsing (cJSON). The vehicle
 * type and the built-in presets are in the core (vehicle.h).
 */
#ifndef VDS_VEHICLE_FILE_H
#define VDS_VEHICLE_FILE_H

#include "vds/status.h"
#include "vds/vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * Parses a vehicle description.
 * @param[in]  text    JSON text (NUL-terminated)
 * @param[in]  source  name used in messages (a file path)
 * @param[out] spec    the vehicle
 * @param[out] err     message of VDS_ERRMSG_LEN bytes: "SOURCE: field 'F': value V: allowed ..."
 * @return VDS_OK, VDS_ERR_INPUT (syntax or a value outside what is allowed), VDS_ERR_NOMEM,
 *         VDS_ERR_INVALID (a NULL pointer)
 */
vds_status vds_vehicle_parse(const char *text, const char *source, vds_vehicle_spec *spec,
                             char *err);

/** Reads and parses a vehicle file: as vds_vehicle_parse, plus VDS_ERR_IO when it cannot be read. */
vds_status vds_vehicle_read_file(const char *path, vds_vehicle_spec *spec, char *err);

#ifdef __cplusplus
}
#endif
#endif
