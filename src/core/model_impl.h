/*
 * The model's Eq. (26) solve for a vehicle already checked (not installed): vds_evaluate is the
 * vehicle check and this. The optimizer calls it where it has checked the vehicle itself (the
 * "none" normalization's fastest ratios), so that one call checks the vehicle once.
 */
#ifndef VDS_MODEL_IMPL_H
#define VDS_MODEL_IMPL_H

#include "vds/model.h"

/* vds_evaluate for a vehicle that vds_vehicle_check accepted: every field of out, its status. */
vds_status model_evaluate_checked(const vds_vehicle *veh, const double *u,
                                  const vds_solve_opts *opts, vds_state *out);

#endif
