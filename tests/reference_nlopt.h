/* An independent solution of the optimization problem of vds_optimize with NLopt's SLSQP, in
 * the ratios u directly, with analytic gradients (implicit differentiation of Eq. 26; one
 * vds_evaluate per point). Used by the tests and the benchmark as the reference peer. */
#ifndef VDS_REFERENCE_NLOPT_H
#define VDS_REFERENCE_NLOPT_H

#include "vds/optimize.h"

typedef struct {
    int ok;               /* a start converged to a point within the tolerances */
    double eta_vmp;       /* best eta over the starts */
    double u[VDS_MAX_WHEELS];
    double violation;     /* largest constraint violation of that point (relative) */
    int evaluations;      /* model evaluations, all starts */
    double optimize_ns;   /* time inside nlopt_optimize, all starts [ns] (CLOCK_MONOTONIC): the
                             peer's own work, without creating and configuring its object or
                             this file's check of the answer */
} ref_result;

/* Largest relative constraint violation of ratios u for problem p (0 if feasible). */
double ref_violation(const vds_vehicle *veh, const vds_opt_problem *p, const double *u);

/* Runs SLSQP from each of the `starts` points (n ratios each) and keeps the best feasible
 * (violation <= max_violation) result. */
ref_result ref_optimize(const vds_vehicle *veh, const vds_opt_problem *p, const double *starts,
                        int n_starts, double max_violation, double ftol_rel, int max_eval);

#endif
