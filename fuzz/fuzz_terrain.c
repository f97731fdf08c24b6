/* libFuzzer harness: the terrain file reader (against paper-4x4), then a short course from
 * what it accepted. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "vds/terrain.h"
#include "vds/terrain_file.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    vds_vehicle_spec veh;
    vds_vehicle_preset("paper-4x4", &veh);
    vds_terrain_spec spec;
    char err[VDS_ERRMSG_LEN];
    if (vds_terrain_parse(text, "fuzz.json", &veh, &spec, err) == VDS_OK) {
        vds_terrain t;
        if (vds_terrain_generate(&spec, &veh, 5.0, 0.05, 1, &t) == 0) {
            for (size_t k = 0; k < t.n_wheels * t.n_points; ++k)
                if (!(t.mu_px[k] > 0.0) || !(t.r_factor[k] > 0.0) || !(t.k[k] > 0.0))
                    abort(); /* an accepted terrain produced an invalid value */
            vds_terrain_free(&t);
        }
    } else if (err[0] == '\0') {
        abort();
    }
    free(text);
    return 0;
}
