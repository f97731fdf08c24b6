/* Minimal library user: the base driveline of the paper's 4x4 vehicle. */
#include <stdio.h>
#include <vds/model.h>
#include <vds/vehicle.h>

int main(void)
{
    vds_vehicle_spec spec;
    if (vds_vehicle_preset("paper-4x4", &spec) != VDS_OK)
        return 1;
    const double u[4] = {4.3, 4.3, 4.3, 4.3};
    vds_state st;
    if (vds_evaluate(&spec.model, u, NULL, &st) != VDS_OK)
        return 1;
    printf("eta_vmp = %.5f\n", st.eta_vmp);
    return 0;
}
