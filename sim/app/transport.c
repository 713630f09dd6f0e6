#include "transport.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cablesim/link_can.h"
#include "cablesim/link_inproc.h"
#include "cablesim/link_lcm.h"
#include "cablesim/link_pil.h"

static cs_link_t *open_inproc(const cs_transport_args_t *a, char *err, size_t err_len)
{
    return cs_link_inproc_open(a->params, err, err_len);
}

/* A whole number in [lo, hi] from a flag's value; -1 (message in err) if not. */
static int int_opt(const cs_transport_args_t *a, const char *flag, int dflt, int lo, int hi, int *out,
                   char *err, size_t err_len)
{
    const char *v = cs_transport_opt(a, flag);
    *out = dflt;
    if (!v)
        return 0;
    char *end;
    errno = 0;
    long x = strtol(v, &end, 10);
    if (errno || end == v || *end || x < lo || x > hi) {
        snprintf(err, err_len, "%s '%s': need an integer %d..%d", flag, v, lo, hi);
        return -1;
    }
    *out = (int)x;
    return 0;
}

/* Sends after the first that cover silence_ms at timeout_ms apart. */
static int retries_for(int silence_ms, int timeout_ms)
{
    int sends = (silence_ms + timeout_ms - 1) / timeout_ms;
    return sends > 1 ? sends - 1 : 0;
}

static cs_link_t *open_lcm(const cs_transport_args_t *a, char *err, size_t err_len)
{
    cs_link_lcm_opts_t o = {cs_transport_opt(a, "--lcm-url"),
                            CS_LINK_LCM_TIMEOUT_MS,
                            CS_LINK_LCM_RETRIES,
                            0,
                            cs_transport_opt(a, "--lcm-rtt-out"),
                            a->stop,
                            a->params,
                            a->params_source};
    int silence_ms;
    if (int_opt(a, "--lcm-timeout-ms", CS_LINK_LCM_TIMEOUT_MS, 1, 60000, &o.timeout_ms, err, err_len) < 0 ||
        int_opt(a, "--lcm-silence-ms", CS_LINK_LCM_SILENCE_MS, 1, 600000, &silence_ms, err, err_len) < 0)
        return NULL;
    o.max_retries = retries_for(silence_ms, o.timeout_ms);
    if (o.url && !*o.url) {
        snprintf(err, err_len, "--lcm-url needs a URL");
        return NULL;
    }
    return cs_link_lcm_open(&o, err, err_len);
}

static cs_link_t *open_can(const cs_transport_args_t *a, char *err, size_t err_len)
{
    cs_link_can_opts_t o = {CS_LINK_CAN_TIMEOUT_MS_DEFAULT,
                            CS_LINK_CAN_RETRIES_DEFAULT,
                            0,
                            CS_LINK_CAN_ANSWER_MS_DEFAULT,
                            NULL,
                            a->stop,
                            a->params,
                            a->params_source};
    int silence_ms;
    const char *ifname = cs_transport_opt(a, "--can-if");
    if (!ifname) {
        snprintf(err, err_len, "--transport can needs --can-if IF (e.g. vcan0)");
        return NULL;
    }
    if (int_opt(a, "--can-timeout-ms", CS_LINK_CAN_TIMEOUT_MS_DEFAULT, 1, 600000, &o.timeout_ms, err,
                err_len) ||
        int_opt(a, "--can-silence-ms", (CS_LINK_CAN_RETRIES_DEFAULT + 1) * CS_LINK_CAN_TIMEOUT_MS_DEFAULT, 1,
                600000, &silence_ms, err, err_len))
        return NULL;
    o.retries = retries_for(silence_ms, o.timeout_ms);
    o.rtt_out = cs_transport_opt(a, "--can-rtt-out");
    o.realtime = cs_transport_opt(a, "--realtime") != NULL;
    return cs_link_can_open(ifname, &o, err, err_len);
}

static cs_link_t *open_pil(const cs_transport_args_t *a, char *err, size_t err_len)
{
    cs_link_pil_opts_t o = {cs_transport_opt(a, "--image"),
                            cs_transport_opt(a, "--machine"),
                            CS_LINK_PIL_TIMEOUT_MS_DEFAULT,
                            CS_LINK_PIL_RETRIES_DEFAULT,
                            cs_transport_opt(a, "--pil-rtt-out"),
                            a->out_dir,
                            a->params,
                            a->params_source,
                            cs_transport_opt(a, "--realtime") != NULL,
                            CS_LINK_PIL_ANSWER_MS_DEFAULT,
                            a->stop};
    if (int_opt(a, "--pil-timeout-ms", CS_LINK_PIL_TIMEOUT_MS_DEFAULT, 1, 600000, &o.timeout_ms, err,
                err_len))
        return NULL;
    return cs_link_pil_open(&o, err, err_len);
}

/* Add a transport here: its name, help, value flags and open function. */
const cs_transport_t CS_TRANSPORTS[] = {
    {"inproc", "the firmware core linked into this process (default)", {NULL}, {NULL}, open_inproc},
    {"lcm",
     "cablemgr-node in another process, in lockstep over LCM",
     {"--lcm-url", "--lcm-timeout-ms", "--lcm-silence-ms", "--lcm-rtt-out", NULL},
     {"URL  LCM URL (default $LCM_DEFAULT_URL, else udpm://239.255.76.67:7667?ttl=0)",
      "MS  retransmit a sensor sample after MS ms without its command (default 250; keep it below "
      "cablemgr-node --stale-ms, default 1000, by at least one interval)",
      "MS  give up after MS ms of controller silence (default 6000)",
      "FILE  write each tick's round trip in us to FILE", NULL},
     open_lcm},
    {"can",
     "SocketCAN to cablemgr-node --transport can (frames of firmware/can/cablemgr.dbc)",
     {"--can-if", "--can-timeout-ms", "--can-silence-ms", "--can-rtt-out", NULL},
     {"IF  the CAN interface, e.g. vcan0",
      "MS  send a tick again after MS ms without its command (default 500; keep it below "
      "cablemgr-node --stale-ms, default 1000, by at least one interval)",
      "MS  give up after MS ms of controller silence (default 6000)",
      "FILE  write each tick's round trip in us to FILE", NULL},
     open_can},
    {"pil",
     "the PIL image on qemu-system-arm, SLCAN frames over its UART (processor in the loop)",
     {"--image", "--machine", "--pil-timeout-ms", "--pil-rtt-out", NULL},
     {"ELF  the image (default build/arm/pil-microbit or pil-an386/cablemgr.elf, make arm-pil)",
      "NAME  QEMU machine: microbit (default, the M0+ image) or mps2-an386 (the M4F image)",
      "MS  send a tick again after MS ms without its answer (default 500; gives up after 10 sends)",
      "FILE  write each tick's round trip in us to FILE", NULL},
     open_pil},
};
const int CS_N_TRANSPORTS = sizeof CS_TRANSPORTS / sizeof CS_TRANSPORTS[0];

const cs_transport_t *cs_transport_find(const char *name)
{
    for (int i = 0; i < CS_N_TRANSPORTS; i++)
        if (!strcmp(CS_TRANSPORTS[i].name, name))
            return &CS_TRANSPORTS[i];
    return NULL;
}

void cs_transport_names(char *buf, size_t len)
{
    size_t n = 0;
    buf[0] = '\0';
    for (int i = 0; i < CS_N_TRANSPORTS; i++) {
        int w = snprintf(buf + n, len - n, "%s%s", i ? ", " : "", CS_TRANSPORTS[i].name);
        if (w < 0 || (size_t)w >= len - n)
            return;
        n += (size_t)w;
    }
}

const char *cs_transport_opt(const cs_transport_args_t *a, const char *flag)
{
    for (int i = 0; i < a->n_opts; i++)
        if (!strcmp(a->opt_name[i], flag))
            return a->opt_value[i];
    return NULL;
}
