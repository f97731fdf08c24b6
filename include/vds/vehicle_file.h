/**
 * @file vehicle_file.h
 * @brief Vehicle files (JSON, docs/vehicle-file.md) parsed into the core's vds_vehicle_spec.
 *
 * Not part of the real-time core: this module allocates while parsing (cJSON). The vehicle
 * type and the built-in presets are in the core (vehicle.h).
 */
#ifndef VDS_VEHICLE_FILE_H
#define VDS_VEHICLE_FILE_H

#include <stddef.h>

#include "vds/status.h"
#include "vds/vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * Largest vehicle or terrain file read [bytes]: 1 MiB. The largest file the formats allow
 * (16 wheels, or three processes of 64 patches) is below 40 kB.
 */
#define VDS_INPUT_FILE_MAX_BYTES ((size_t)1 << 20)

/**
 * Parses a vehicle description: strict JSON (RFC 8259: no repeated keys, nothing after the
 * object, no leading zeros, ...), every key known, every number in its documented range
 * (docs/vehicle-file.md), names in their character sets. On any failure *spec is left as
 * vds_vehicle_spec_init makes it.
 * @param[in]  text    JSON text (NUL-terminated)
 * @param[in]  source  name used in messages (a file path)
 * @param[out] spec    the vehicle
 * @param[out] err     message of VDS_ERRMSG_LEN bytes, starting with the source (escaped):
 *                     "SOURCE: field 'wheels[0].mu_px': value -0.6 is out of range; allowed: ..."
 *                     or "SOURCE: not valid JSON at line L, column C ...: ...; allowed: ..."
 * @return VDS_OK, VDS_ERR_INPUT (syntax or a value outside what is allowed), VDS_ERR_NOMEM,
 *         VDS_ERR_INVALID (a NULL pointer; err, when not NULL, says so)
 */
vds_status vds_vehicle_parse(const char *text, const char *source, vds_vehicle_spec *spec,
                             char *err);

/** As vds_vehicle_parse for len bytes of text that need not end with a NUL; a NUL byte among
 *  them is an error (VDS_ERR_INPUT). */
vds_status vds_vehicle_parse_buffer(const char *text, size_t len, const char *source,
                                    vds_vehicle_spec *spec, char *err);

/**
 * Reads and parses a vehicle file: as vds_vehicle_parse_buffer of the whole file. The file is
 * opened without blocking and must be a regular file of at most VDS_INPUT_FILE_MAX_BYTES.
 * @return as vds_vehicle_parse; VDS_ERR_IO when it cannot be opened or read or is not a regular
 *         file (FIFO, device, directory, socket), with the operating system's reason;
 *         VDS_ERR_INPUT when it is larger than VDS_INPUT_FILE_MAX_BYTES (checked before reading)
 */
vds_status vds_vehicle_read_file(const char *path, vds_vehicle_spec *spec, char *err);

#ifdef __cplusplus
}
#endif
#endif
