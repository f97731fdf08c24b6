/*
 * The model's Eq. (26) solve for a vehicle already checked (internal: this header is not
 * installed; the symbol carries the library's vds_ prefix): vds_evaluate is the
 * vehicle check and this. The optimizer calls it where it has checked the vehicle itself (the
 * "none" normalization's fastest ratios), so that one call checks the vehicle once.
 */
#ifndef VDS_MODEL_IMPL_H
#define VDS_MODEL_IMPL_H

#include "vds/model.h"

/* vds_evaluate for a vehicle that vds_vehicle_check accepted: on VDS_OK every field of out and
 * every entry at i < n written, the state checked finite (vds_state_is_finite); on any other
 * status a part of it (vds_evaluate zeroes out before, vds_optimize its result after a failed
 * call). */
vds_status vds_evaluate_checked(const vds_vehicle *veh, const double *u,
                                const vds_solve_opts *opts, vds_state *out);

#endif
