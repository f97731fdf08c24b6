/**
 * @file status.h
 * @brief Status codes of every libvds call.
 *
 * Zero is success, positive codes are physical outcomes that are not errors of
 * the caller (the vehicle cannot move), negative codes are errors. The list
 * below is the single source of the codes, their names and their messages.
 */
#ifndef VDS_STATUS_H
#define VDS_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

/* X(name, value, message) */
#define VDS_STATUS_LIST(X)                                                              \
    X(VDS_OK, 0, "ok")                                                                  \
    X(VDS_IMMOBILIZED, 1,                                                               \
      "immobilized: the resistance to motion F_sum is at or above what the wheels "     \
      "can develop with V_x > 0")                                                       \
    X(VDS_NO_EQUILIBRIUM, 2,                                                            \
      "no equilibrium: the negative resistance exceeds the wheels' braking capacity")   \
    X(VDS_INFEASIBLE, 3, "infeasible: no ratios satisfy the normalization and constraints") \
    X(VDS_ERR_INVALID, -1, "invalid argument: non-finite or out-of-range input")        \
    X(VDS_ERR_WHEEL_COUNT, -2, "invalid wheel count")                                   \
    X(VDS_ERR_NO_CONVERGENCE, -3, "the solver reached its iteration cap")

typedef enum {
#define VDS_STATUS_ENUM(name, value, msg) name = value,
    VDS_STATUS_LIST(VDS_STATUS_ENUM)
#undef VDS_STATUS_ENUM
} vds_status;

/** Name of a status code ("VDS_OK", ...); "VDS_UNKNOWN" for other values. */
const char *vds_status_name(vds_status status);

/** Human-readable message of a status code. */
const char *vds_status_message(vds_status status);

/** Short machine-readable word for JSON output: "ok", "immobilized", ... */
const char *vds_status_word(vds_status status);

#ifdef __cplusplus
}
#endif
#endif
