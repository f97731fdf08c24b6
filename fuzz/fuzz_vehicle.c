/* libFuzzer harness: the vehicle file reader must never crash, leak or accept a vehicle the
 * model rejects. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "vds/vehicle_file.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    vds_vehicle_spec spec;
    char err[VDS_ERRMSG_LEN];
    if (vds_vehicle_parse(text, "fuzz.json", &spec, err) == VDS_OK) {
        if (vds_vehicle_check(&spec.model) != VDS_OK)
            abort(); /* the reader accepted what the model rejects */
        double u[VDS_MAX_WHEELS];
        for (size_t i = 0; i < spec.model.n; ++i)
            u[i] = spec.model.u_fd;
        vds_state st;
        vds_evaluate(&spec.model, u, NULL, &st);
    } else if (err[0] == '\0') {
        abort(); /* a rejection without a message */
    }
    free(text);
    return 0;
}
