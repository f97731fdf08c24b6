/**
 * @file terrain_file.h
 * @brief Terrain files (JSON, docs/terrain-file.md), read against a vehicle (patches name wheels).
 */
#ifndef VDS_TERRAIN_FILE_H
#define VDS_TERRAIN_FILE_H

#include "vds/status.h"
#include "vds/terrain.h"
#include "vds/vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Parses a terrain for vehicle veh: VDS_OK, VDS_ERR_INPUT (message in err), VDS_ERR_INVALID. */
vds_status vds_terrain_parse(const char *text, const char *source, const vds_vehicle_spec *veh,
                             vds_terrain_spec *spec, char *err);
/** Reads and parses a terrain file: as vds_terrain_parse, plus VDS_ERR_IO. */
vds_status vds_terrain_read_file(const char *path, const vds_vehicle_spec *veh,
                                 vds_terrain_spec *spec, char *err);

#ifdef __cplusplus
}
#endif
#endif
