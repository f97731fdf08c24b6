#include "vds/status.h"

const char *vds_status_name(vds_status status)
{
    switch (status) {
#define VDS_STATUS_NAME(name, value, word, msg) \
    case name:                                  \
        return #name;
        VDS_STATUS_LIST(VDS_STATUS_NAME)
#undef VDS_STATUS_NAME
    }
    return "VDS_UNKNOWN";
}

const char *vds_status_message(vds_status status)
{
    switch (status) {
#define VDS_STATUS_MSG(name, value, word, msg) \
    case name:                                 \
        return msg;
        VDS_STATUS_LIST(VDS_STATUS_MSG)
#undef VDS_STATUS_MSG
    }
    return "unknown status";
}

const char *vds_status_word(vds_status status)
{
    switch (status) {
#define VDS_STATUS_WORD(name, value, word, msg) \
    case name:                                  \
        return word;
        VDS_STATUS_LIST(VDS_STATUS_WORD)
#undef VDS_STATUS_WORD
    }
    return "unknown";
}
