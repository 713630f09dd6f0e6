/* The controller's INI loader (cm_config_load, firmware/hostio/cm_config.c)
 * on any file. Oracles: an error starts with FILE:LINE: naming a line of the
 * file; a file it accepts gives parameters cm_params_check accepts, that
 * cm_init takes, and nothing outside the loader's own sections changes them.
 */
#include "cablemgr/cm_digest.h"
#include "cmhost/cm_config.h"
#include "fuzz_ini.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_ini_write(data, size);
    cm_params_t p;
    cm_params_default(&p);
    char err[512] = "";
    int r = cm_config_load(path, &p, err, sizeof err);
    if (r != 0) {
        FUZZ_CHECK(r == -1, "result %d", r);
        fuzz_ini_check_error(err, path, data, size);
        cm_params_t d;
        cm_params_default(&d);
        /* compared in their canonical form: the defaults' assignment leaves
         * the struct's padding bytes unspecified */
        FUZZ_CHECK(cm_params_digest(&d) == cm_params_digest(&p), "a refused file changed the parameters");
        return 0;
    }
    fuzz_ini_check_accepted(data, size);
    FUZZ_CHECK(cm_params_check(&p) == CM_OK, "accepted parameters fail cm_params_check: %s",
               cm_strerror(cm_params_check(&p)));
    cm_ctrl_t c;
    FUZZ_CHECK(cm_init(&c, &p) == CM_OK, "cm_init refused accepted parameters");
    return 0;
}
