/* libFuzzer harness: the vehicle file reader. The input is the file's bytes (NUL bytes too). The
 * reader must never crash or leak; an accepted vehicle must pass vds_vehicle_spec_check and give
 * finite numbers from the model at u_fd and from the open differential (or a physical status);
 * a rejection must have a message that starts with the source and is safe to print. */
#include <stdint.h>
#include <stdlib.h>

#include "fuzz_check.h"
#include "vds/vehicle_file.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    vds_vehicle_spec spec;
    char err[VDS_ERRMSG_LEN];
    const vds_status st =
        vds_vehicle_parse_buffer((const char *)data, size, "fuzz.json", &spec, err);
    if (st == VDS_OK) {
        if (vds_vehicle_spec_check(&spec) != VDS_OK)
            abort(); /* the reader accepted what the core rejects */
        fuzz_check_vehicle(&spec.model);
    } else if (st == VDS_ERR_INPUT) {
        fuzz_check_message(err, "fuzz.json");
    } else {
        abort(); /* small inputs: no VDS_ERR_NOMEM; the arguments are not NULL */
    }
    return 0;
}
