/**
 * @file terrain_file.h
 * @brief Terrain files (JSON, docs/terrain-file.md), read against a vehicle (patches name wheels).
 */
#ifndef VDS_TERRAIN_FILE_H
#define VDS_TERRAIN_FILE_H

#include <stddef.h>

#include "vds/status.h"
#include "vds/terrain.h"
#include "vds/vehicle.h"
#include "vds/vehicle_file.h" /* VDS_INPUT_FILE_MAX_BYTES */

#ifdef __cplusplus
extern "C" {
#endif

/**
 * Parses a terrain for vehicle veh (patches name its wheels): strict JSON as for vehicle files,
 * every key known, every number in its documented range (docs/terrain-file.md), the name in its
 * character set. On failure *spec is zeroed.
 * @param[in]  text    JSON text (NUL-terminated)
 * @param[in]  source  name used in messages (a file path)
 * @param[in]  veh     the vehicle (a checked one: a preset or a vehicle file)
 * @param[out] spec    the terrain
 * @param[out] err     message of VDS_ERRMSG_LEN bytes, starting with the source (escaped)
 * @return VDS_OK, VDS_ERR_INPUT, VDS_ERR_NOMEM, VDS_ERR_INVALID (a NULL pointer)
 */
vds_status vds_terrain_parse(const char *text, const char *source, const vds_vehicle_spec *veh,
                             vds_terrain_spec *spec, char *err);

/** As vds_terrain_parse for len bytes that need not end with a NUL; a NUL byte among them is an
 *  error (VDS_ERR_INPUT). */
vds_status vds_terrain_parse_buffer(const char *text, size_t len, const char *source,
                                    const vds_vehicle_spec *veh, vds_terrain_spec *spec,
                                    char *err);

/** Reads and parses a terrain file: as vds_terrain_parse_buffer of the whole file, opened as
 *  vds_vehicle_read_file opens it (VDS_ERR_IO, VDS_ERR_INPUT for an over-size file). */
vds_status vds_terrain_read_file(const char *path, const vds_vehicle_spec *veh,
                                 vds_terrain_spec *spec, char *err);

#ifdef __cplusplus
}
#endif
#endif
