/* The paper's printed numbers (paper_reference.h). Every other place takes them from here. */
#include "vds/paper_reference.h"

#include <math.h>
#include <stddef.h>

static const vds_paper_value paper[VDS_PAPER_N] = {
    {VDS_PAPER_T2_ETA_MAX, "Table 2", "eta_vmp^max", 0.880, 3},
    {VDS_PAPER_T2_S_DV_MIN, "Table 2", "s_dv^min", 0.120, 3},
    {VDS_PAPER_T2_U1, "Table 2", "u_1^mo", 4.774, 3},
    {VDS_PAPER_T2_U2, "Table 2", "u_2^mo", 4.256, 3},
    {VDS_PAPER_T2_S1, "Table 2", "s_d1^mo", 0.027, 3},
    {VDS_PAPER_T2_S2, "Table 2", "s_d2^mo", 0.126, 3},
    {VDS_PAPER_ZERO_I_FRONT, "Case I", "Case I: front force zero at u_1", 5.14, 2},
    {VDS_PAPER_ZERO_I_REAR, "Case I", "Case I: rear force zero at u_1", 2.65, 2},
    {VDS_PAPER_ZERO_II_REAR, "Case II", "Case II: rear force zero at u_2", 6.98, 2},
    {VDS_PAPER_ZERO_II_FRONT, "Case II", "Case II: front force zero at u_2", 3.60, 2},
    {VDS_PAPER_INCREASE_I, "Case I", "Case I: eta increase between the boundaries [%]", 19.0, 0},
    {VDS_PAPER_INCREASE_II, "Case II", "Case II: eta increase between the boundaries [%]", 42.0, 0},
    {VDS_PAPER_T3_ETA_VDS, "Table 3", "mean eta_vmp, optimized (VDS)", 1.0462, 4},
    {VDS_PAPER_T3_ETA_OPEN, "Table 3", "mean eta_vmp, conventional (open differentials)", 0.8972, 4},
    {VDS_PAPER_T3_GAIN, "Table 3", "percentage increase [%]", 16.61, 2},
    {VDS_PAPER_T4_V_VDS, "Table 4", "mean V_x, optimized (VDS) [m/s]", 4.6771, 4},
    {VDS_PAPER_T4_V_OPEN, "Table 4", "mean V_x, conventional [m/s]", 4.0109, 4},
    {VDS_PAPER_T4_GAIN, "Table 4", "percentage increase [%]", 16.61, 2},
    {VDS_PAPER_EQ31_DF_LR, "Eq. (31)", "max left/right force difference, VDS [N]", 3900.0, 0},
    {VDS_PAPER_EQ31_ALPHA, "Eq. (31)", "alpha_max by Eq. (31) [deg]", 0.08, 2},
    /* not printed as such: Tables 3 and 4 imply it, 4.0109 / 0.8972 = 4.6771 / 1.0462 */
    {VDS_PAPER_V_A_STAR, "Tables 3-4", "theoretical velocity V_a* [m/s]", 4.4705, 4},
};

const vds_paper_value *vds_paper_entry(vds_paper_id id)
{
    if ((int)id < 0 || id >= VDS_PAPER_N)
        return NULL;
    return &paper[id];
}

double vds_paper(vds_paper_id id)
{
    const vds_paper_value *p = vds_paper_entry(id);
    return p ? p->value : NAN;
}

int vds_paper_reproduced(const vds_paper_value *p, double ours)
{
    if (!p || !isfinite(ours))
        return 0;
    const double half = 0.5 * pow(10.0, -p->decimals);
    return fabs(ours - p->value) <= half * (1.0 + 1e-9);
}

static int same(double a, double b)
{
    if (a == b) /* also two infinities (no motor limit) */
        return 1;
    return isfinite(a) && isfinite(b) && fabs(a - b) <= 1e-9 * fmax(fabs(a), fabs(b));
}

int vds_is_paper_vehicle(const vds_vehicle_spec *spec)
{
    vds_vehicle_spec p;
    if (!spec || vds_vehicle_preset("paper-4x4", &p) != VDS_OK || spec->model.n != p.model.n)
        return 0;
    const vds_vehicle *a = &spec->model, *b = &p.model;
    int eq = same(a->u_fd, b->u_fd) && same(a->omega0_rad_s, b->omega0_rad_s) &&
             same(a->F_sum_N, b->F_sum_N) && same(spec->mass_kg, p.mass_kg) &&
             same(spec->g_m_s2, p.g_m_s2) && same(spec->geometry.tread_m, p.geometry.tread_m) &&
             same(spec->geometry.wheelbase_m, p.geometry.wheelbase_m) &&
             same(spec->geometry.cornering_stiffness_N_rad, p.geometry.cornering_stiffness_N_rad) &&
             spec->geometry.n_axles == p.geometry.n_axles;
    for (int k = 0; eq && k < p.geometry.n_axles && k < VDS_MAX_AXLES; ++k)
        eq = same(spec->geometry.axle_x_m[k], p.geometry.axle_x_m[k]);
    for (size_t i = 0; eq && i < b->n; ++i) {
        const vds_wheel *x = &a->wheel[i], *y = &b->wheel[i];
        const vds_wheel_info *s = &spec->info[i], *t = &p.info[i];
        eq = same(x->r0_m, y->r0_m) && same(x->K_x_N, y->K_x_N) &&
             x->traction.law == y->traction.law && same(x->traction.mu_px, y->traction.mu_px) &&
             same(x->traction.R_z_N, y->traction.R_z_N) && same(x->traction.k, y->traction.k) &&
             s->axle == t->axle && s->side == t->side && same(s->T_max_N_m, t->T_max_N_m) &&
             same(s->omega_max_rad_s, t->omega_max_rad_s) && same(s->P_max_W, t->P_max_W);
    }
    return eq;
}
