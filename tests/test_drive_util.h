/* Helpers shared by the time-domain vehicle's tests. */
#ifndef VDS_TEST_DRIVE_UTIL_H
#define VDS_TEST_DRIVE_UTIL_H

#include <math.h>
#include <string.h>

#include "test_util.h"
#include "vds/drive.h"

/* The value of a driveline's extra `name`; fails the test when the driveline has none. */
static inline double extra(const vds_drive_metrics *m, const char *name)
{
    for (size_t k = 0; k < m->n_extras; ++k)
        if (strcmp(m->extra[k].name, name) == 0)
            return m->extra[k].value;
    fail_msg("no extra %s", name);
    return NAN;
}

#endif
