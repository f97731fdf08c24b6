#include "vds/status.h"

const char *vds_status_name(vds_status status)
{
    switch (status) {
#define VDS_STATUS_NAME(name, value, msg) \
    case name:                            \
        return #name;
        VDS_STATUS_LIST(VDS_STATUS_NAME)
#undef VDS_STATUS_NAME
    }
    return "VDS_UNKNOWN";
}

const char *vds_status_message(vds_status status)
{
    switch (status) {
#define VDS_STATUS_MSG(name, value, msg) \
    case name:                           \
        return msg;
        VDS_STATUS_LIST(VDS_STATUS_MSG)
#undef VDS_STATUS_MSG
    }
    return "unknown status";
}

const char *vds_status_word(vds_status status)
{
    switch (status) {
    case VDS_OK: return "ok";
    case VDS_IMMOBILIZED: return "immobilized";
    case VDS_NO_EQUILIBRIUM: return "no_equilibrium";
    case VDS_INFEASIBLE: return "infeasible";
    case VDS_ERR_INVALID: return "invalid";
    case VDS_ERR_WHEEL_COUNT: return "invalid_wheel_count";
    case VDS_ERR_NO_CONVERGENCE: return "no_convergence";
    }
    return "unknown";
}
