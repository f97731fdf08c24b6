/**
 * @file terrain_file.h
 * @brief Terrain files (JSON, docs/terrain-file.md), read against a vehicle (patches name wheels).
 */
#ifndef VDS_TERRAIN_FILE_H
#define VDS_TERRAIN_FILE_H

#include "vds/terrain.h"
#include "vds/vehicle_file.h"

#ifdef __cplusplus
extern "C" {
#endif

vds_read_status vds_terrain_parse(const char *text, const char *source,
                                  const vds_vehicle_spec *veh, vds_terrain_spec *spec, char *err);
vds_read_status vds_terrain_read_file(const char *path, const vds_vehicle_spec *veh,
                                      vds_terrain_spec *spec, char *err);

#ifdef __cplusplus
}
#endif
#endif
