/* libFuzzer harness: the terrain file reader (against paper-4x4), then a short course from what
 * it accepted: every sampled mu_px, radius factor and k must lie in the documented ranges, and
 * the vehicle evaluated at u_fd with the values of each point must give finite numbers (or a
 * physical status). A rejection must have a message that is safe to print. */
#include <stdint.h>
#include <stdlib.h>

#include "fuzz_check.h"
#include "vds/terrain.h"
#include "vds/terrain_file.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    vds_vehicle_spec veh;
    if (vds_vehicle_preset("paper-4x4", &veh) != VDS_OK)
        abort();
    vds_terrain_spec spec;
    char err[VDS_ERRMSG_LEN];
    const vds_status st =
        vds_terrain_parse_buffer((const char *)data, size, "fuzz.json", &veh, &spec, err);
    if (st == VDS_ERR_INPUT) {
        fuzz_check_message(err, "fuzz.json");
        return 0;
    }
    if (st != VDS_OK)
        abort();
    vds_terrain t;
    if (vds_terrain_generate(&spec, &veh, 5.0, 0.25, 1, &t) != 0)
        abort(); /* an accepted terrain always generates */
    const size_t np = t.n_points;
    for (size_t j = 0; j < np; ++j) {
        vds_vehicle m = veh.model;
        for (size_t i = 0; i < t.n_wheels; ++i) {
            const double mu = t.mu_px[i * np + j], f = t.r_factor[i * np + j], k = t.k[i * np + j];
            if (!(mu >= 0.001 && mu <= 5.0) || !(f >= 0.5 && f <= 2.0) ||
                !(k >= 0.01 && k <= 1000.0))
                abort(); /* outside docs/terrain-file.md's ranges (NaN included) */
            m.wheel[i].traction.mu_px = mu;
            m.wheel[i].r0_m *= f;
            m.wheel[i].traction.k = k;
        }
        fuzz_check_vehicle(&m);
    }
    vds_terrain_free(&t);
    return 0;
}
