/**
 * @file status.h
 * @brief The one status list of libvds-core and libvds (core, readers, presets, simulation).
 *
 * Zero is success. Positive codes are physical outcomes that are not errors of the caller (the
 * vehicle cannot move, no ratios satisfy the constraints). Negative codes are errors. The list
 * below is the single source of the codes, their names, their JSON words and their messages;
 * docs/architecture.md prints it and the vds program maps it to its exit codes in one place
 * (src/cli/cli_common.c, cli_exit_for_status).
 *
 * Real-time core: libm only.
 */
#ifndef VDS_STATUS_H
#define VDS_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

/* X(name, value, word, message) */
#define VDS_STATUS_LIST(X)                                                                   \
    X(VDS_OK, 0, "ok", "ok")                                                                 \
    X(VDS_IMMOBILIZED, 1, "immobilized",                                                     \
      "immobilized: the resistance to motion F_sum is at or above what the wheels can "      \
      "develop with V_x > 0")                                                                \
    X(VDS_NO_EQUILIBRIUM, 2, "no_equilibrium",                                               \
      "no equilibrium: the negative resistance exceeds the wheels' braking capacity")        \
    X(VDS_INFEASIBLE, 3, "infeasible",                                                       \
      "infeasible: no ratios satisfy the normalization and constraints")                     \
    X(VDS_MOTOR_LIMITED, 5, "motor_limited",                                                 \
      "motor-limited: traction could carry the load, but the motors cannot deliver the "     \
      "torque, speed or power it needs")                                                     \
    X(VDS_BUDGET_REACHED, 4, "budget_reached",                                               \
      "the global search reached its work budget: the result is the best point found, "      \
      "feasible but not certified optimal")                                                  \
    X(VDS_ERR_INVALID, -1, "invalid",                                                        \
      "invalid argument: a NULL pointer, a non-finite or out-of-range input")                \
    X(VDS_ERR_WHEEL_COUNT, -2, "invalid_wheel_count", "invalid wheel count")                 \
    X(VDS_ERR_NO_CONVERGENCE, -3, "no_convergence",                                          \
      "a solver reached its iteration cap (a bug: please report it)")                        \
    X(VDS_ERR_IO, -4, "io_error", "a file cannot be read or written")                        \
    X(VDS_ERR_INPUT, -5, "invalid_input",                                                    \
      "invalid input file: syntax, unknown or repeated key, missing field, wrong type or a " \
      "value out of range")                                                                  \
    X(VDS_ERR_UNKNOWN_NAME, -6, "unknown_name", "unknown preset or name")                    \
    X(VDS_ERR_CONFIG, -7, "invalid_configuration",                                           \
      "invalid configuration: an option or setting is out of range or inconsistent")         \
    X(VDS_ERR_NOMEM, -8, "out_of_memory", "out of memory")

typedef enum {
#define VDS_STATUS_ENUM(name, value, word, msg) name = value,
    VDS_STATUS_LIST(VDS_STATUS_ENUM)
#undef VDS_STATUS_ENUM
} vds_status;

/** Length of an error message buffer that always suffices (readers and the simulation). */
#define VDS_ERRMSG_LEN 512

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
