/* The differential tree of the mechanical drivelines (drive_differential.h). */
#include "vds/drive_differential.h"

#include <math.h>
#include <string.h>

static void set_bias(vds_diff_node *n, double nA, double nB, double tbr)
{
    n->p[0] = nA / (nA + nB);
    n->p[1] = 1.0 - n->p[0];
    n->torque_sign = 1;
    if (isinf(tbr)) {
        n->f[0] = n->f[1] = HUGE_VAL;
        n->state = VDS_DIFF_LOCKED;
        return;
    }
    /* per-wheel torque of the slower branch up to tbr times the faster one's */
    n->f[0] = tbr * nA / (nB + tbr * nA) - n->p[0];
    n->f[1] = tbr * nB / (nA + tbr * nB) - n->p[1];
    n->state = tbr > 1.0 ? VDS_DIFF_LOCKED : VDS_DIFF_A_FASTER;
}

/* Wheels w[0..m) joined in a chain, w[0] against the rest; pre-order numbering. */
static int join_wheels(vds_diff_tree *t, const int *w, size_t m, double tbr)
{
    if (m == 1)
        return -w[0] - 1;
    const int k = (int)t->n_nodes++;
    t->node[k].child[0] = -w[0] - 1;
    t->node[k].child[1] = join_wheels(t, w + 1, m - 1, tbr);
    set_bias(&t->node[k], 1.0, (double)(m - 1), tbr);
    return k;
}

/* Axles a[0..na) joined front to rear, axle a[0] against the rest. */
static int join_axles(vds_diff_tree *t, int w[][VDS_MAX_WHEELS], const size_t *m, size_t na,
                      double tbr)
{
    if (na == 1)
        return join_wheels(t, w[0], m[0], tbr);
    const int k = (int)t->n_nodes++;
    size_t rest = 0;
    for (size_t a = 1; a < na; ++a)
        rest += m[a];
    t->node[k].child[0] = join_wheels(t, w[0], m[0], tbr);
    t->node[k].child[1] = join_axles(t, w + 1, m + 1, na - 1, tbr);
    set_bias(&t->node[k], (double)m[0], (double)rest, tbr);
    return k;
}

vds_status vds_diff_tree_build(const vds_vehicle_spec *veh, double tbr, vds_diff_tree *tree)
{
    if (!tree)
        return VDS_ERR_INVALID;
    memset(tree, 0, sizeof *tree);
    if (!veh || veh->model.n < 2 || veh->model.n > VDS_MAX_WHEELS || !(tbr >= 1.0))
        return VDS_ERR_INVALID;
    tree->n_wheels = veh->model.n;
    int w[VDS_MAX_AXLES][VDS_MAX_WHEELS];
    size_t m[VDS_MAX_AXLES], na = 0, placed = 0;
    static const vds_side order[3] = {VDS_SIDE_LEFT, VDS_SIDE_CENTER, VDS_SIDE_RIGHT};
    for (int a = 1; a <= VDS_MAX_AXLES; ++a) {
        m[na] = 0;
        for (int o = 0; o < 3; ++o)
            for (size_t i = 0; i < veh->model.n; ++i)
                if (veh->info[i].axle == a && veh->info[i].side == order[o])
                    w[na][m[na]++] = (int)i;
        placed += m[na];
        if (m[na] > 0)
            ++na;
    }
    if (na == 0 || placed != veh->model.n) /* every wheel on an axle 1 .. VDS_MAX_AXLES, a side */
        return VDS_ERR_INVALID;
    join_axles(tree, w, m, na, tbr);
    return VDS_OK;
}

static void response(const vds_diff_tree *t, int code, const double *c, const double *d,
                     double *C, double *D)
{
    if (code < 0) {
        *C = c[-code - 1];
        *D = d[-code - 1];
    } else {
        *C = t->node[code].C;
        *D = t->node[code].D;
    }
}

/* Fraction of the input torque branch A gets while slipping in the node's direction. */
static double slip_fraction(const vds_diff_node *n)
{
    const double tau = (double)n->torque_sign;
    if (n->state == VDS_DIFF_A_FASTER) /* B is the slower branch: it gets more */
        return n->p[0] - n->f[1] * tau;
    return n->p[0] + n->f[0] * tau;
}

/* Leaves up: each node's input speed C + D T in its current state. */
static void sweep_up(vds_diff_tree *t, const double *c, const double *d)
{
    for (size_t k = t->n_nodes; k-- > 0;) {
        vds_diff_node *n = &t->node[k];
        double CA, DA, CB, DB;
        response(t, n->child[0], c, d, &CA, &DA);
        response(t, n->child[1], c, d, &CB, &DB);
        if (n->state == VDS_DIFF_LOCKED) {
            n->D = 1.0 / (1.0 / DA + 1.0 / DB);
            n->C = n->D * (CA / DA + CB / DB);
        } else {
            const double qA = slip_fraction(n);
            n->C = n->p[0] * CA + n->p[1] * CB;
            n->D = n->p[0] * DA * qA + n->p[1] * DB * (1.0 - qA);
        }
    }
}

/* Root down: every torque and speed from the root torque. */
static void sweep_down(vds_diff_tree *t, const double *c, const double *d, double T_root,
                       double *T, double *omega)
{
    t->node[0].T_N_m = T_root;
    for (size_t k = 0; k < t->n_nodes; ++k) {
        vds_diff_node *n = &t->node[k];
        double TA;
        if (n->state == VDS_DIFF_LOCKED) {
            double CA, DA;
            response(t, n->child[0], c, d, &CA, &DA);
            TA = (n->C + n->D * n->T_N_m - CA) / DA;
        } else {
            TA = slip_fraction(n) * n->T_N_m;
        }
        n->T_child_N_m[0] = TA;
        n->T_child_N_m[1] = n->T_N_m - TA;
        for (int j = 0; j < 2; ++j) {
            const int code = n->child[j];
            if (code >= 0) {
                t->node[code].T_N_m = n->T_child_N_m[j];
            } else {
                const size_t i = (size_t)(-code - 1);
                T[i] = n->T_child_N_m[j];
                omega[i] = c[i] + d[i] * T[i];
            }
        }
    }
}

static double child_speed(const vds_diff_tree *t, int code, const double *omega)
{
    if (code < 0)
        return omega[-code - 1];
    const vds_diff_node *n = &t->node[code];
    return n->p[0] * child_speed(t, n->child[0], omega) +
           n->p[1] * child_speed(t, n->child[1], omega);
}

/* Switches the states the last solve contradicts; returns how many. */
static int correct_states(vds_diff_tree *t, const double *omega)
{
    int changed = 0;
    for (size_t k = 0; k < t->n_nodes; ++k) {
        vds_diff_node *n = &t->node[k];
        if (isinf(n->f[0]) || (n->f[0] == 0.0 && n->f[1] == 0.0))
            continue; /* locked or open: nothing to decide */
        const double T = n->T_N_m, aT = fabs(T);
        const double tol = 1e-12 * aT + 1e-9;
        if (n->state == VDS_DIFF_LOCKED) {
            const double dT = n->T_child_N_m[0] - n->p[0] * T;
            if (dT > n->f[0] * aT + tol) { /* A needs more than the bias gives: A falls behind */
                n->state = VDS_DIFF_B_FASTER;
                ++changed;
            } else if (-dT > n->f[1] * aT + tol) {
                n->state = VDS_DIFF_A_FASTER;
                ++changed;
            }
        } else {
            const double rel = child_speed(t, n->child[0], omega) - child_speed(t, n->child[1], omega);
            if ((double)n->state * rel < 0.0) { /* the relative speed crossed zero: it locks */
                n->state = VDS_DIFF_LOCKED;
                ++changed;
            }
        }
        if (n->state != VDS_DIFF_LOCKED && T != 0.0 && (T > 0.0 ? 1 : -1) != n->torque_sign) {
            n->torque_sign = -n->torque_sign;
            ++changed;
        }
    }
    return changed;
}

double vds_diff_tree_solve(vds_diff_tree *t, const double *c, const double *d, double T_root,
                           double *T, double *omega)
{
    if (!t || !c || !d || !T || !omega || t->n_nodes < 1 || t->n_nodes > VDS_MAX_WHEELS ||
        t->n_wheels > VDS_MAX_WHEELS)
        return NAN;
    for (int pass = 0;; ++pass) {
        sweep_up(t, c, d);
        sweep_down(t, c, d, T_root, T, omega);
        if (correct_states(t, omega) == 0)
            break;
        if (pass + 1 == VDS_DIFF_MAX_PASSES) { /* keep the last consistent-as-possible solve */
            ++t->unresolved;
            sweep_up(t, c, d);
            sweep_down(t, c, d, T_root, T, omega);
            break;
        }
    }
    return vds_diff_tree_root_speed(t, omega);
}

double vds_diff_tree_root_speed(const vds_diff_tree *t, const double *omega)
{
    if (!t || !omega || t->n_nodes < 1 || t->n_nodes > VDS_MAX_WHEELS)
        return NAN;
    return child_speed(t, 0, omega);
}

double vds_diff_tree_loss(const vds_diff_tree *t, const double *omega)
{
    if (!t || !omega || t->n_nodes > VDS_MAX_WHEELS)
        return NAN;
    double P = 0.0;
    for (size_t k = 0; k < t->n_nodes; ++k) {
        const vds_diff_node *n = &t->node[k];
        const double dT = n->T_child_N_m[0] - n->p[0] * n->T_N_m;
        P -= dT * (child_speed(t, n->child[0], omega) - child_speed(t, n->child[1], omega));
    }
    return P;
}
