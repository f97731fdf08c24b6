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
