/* Writes the seed inputs of the harnesses (make fuzz-seeds): valid frames,
 * messages and core runs made by the real encoders, one file per seed, into
 * tests/fuzz/corpus/<harness>/seed_*. The INI seeds are the scenario files. */
#include <stdio.h>
#include <string.h>

#include "cablemgr/cablemgr.h"
#include "cablemgr/cm_can.h"
#include "cablemgr/cm_digest.h"
#include "cmhost/cm_lcm.h"

static unsigned char buf[65536];
static size_t len;

static void put(const void *p, size_t n)
{
    memcpy(buf + len, p, n);
    len += n;
}

static void put_u8(unsigned v)
{
    unsigned char b = (unsigned char)v;
    put(&b, 1);
}

static void put_u16(unsigned v)
{
    put_u8(v & 0xFF);
    put_u8((v >> 8) & 0xFF);
}

static void put_u32(uint32_t v)
{
    put_u16(v & 0xFFFF);
    put_u16(v >> 16);
}

static int save(const char *dir, const char *name)
{
    char path[256];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "wb");
    if (!f || fwrite(buf, 1, len, f) != len || fclose(f) != 0) {
        fprintf(stderr, "%s: cannot write\n", path);
        return -1;
    }
    len = 0;
    return 0;
}

static void put_frame(const cm_can_frame_t *f)
{
    put_u16(f->id);
    put_u8(f->dlc);
    put(f->data, 8);
}

static cm_sensor_t sensor(uint32_t seq, int32_t tension_cn)
{
    cm_sensor_t s = {.seq = seq,
                     .tension_cn = tension_cn,
                     .tension_valid = 1,
                     .tension_fresh = 1,
                     .scope_mm = 487680,
                     .ship_speed_mmps = 1829,
                     .vehicle_depth_cm = 5000};
    return s;
}

/* the default parameters' digest, as both programs compute it */
static uint32_t digest(void)
{
    cm_params_t p;
    cm_params_default(&p);
    return cm_params_digest(&p);
}

static const cm_can_ident_t ident = {.instance_id = 0x5EED0001u, .params_digest = 0};

static int can_seeds(const char *root)
{
    char dir[200];
    snprintf(dir, sizeof dir, "%s/can_ctrl_rx", root);
    cm_can_tx_t tx;
    cm_can_tx_init(&tx);
    cm_can_frame_t f[CM_CAN_SIM_FRAMES];
    cm_operator_t op = {.op_seq = 1,
                        .mode_request = CM_MODE_AUTO,
                        .override_scope = 1,
                        .scope_goal_mm = 500000,
                        .manual_payout_umps = -1000};
    for (uint32_t k = 0; k < 4; k++) {
        cm_sensor_t s = sensor(k, 31138 + 100 * (int32_t)k);
        if (cm_can_encode_sim(&tx, &s, &op, digest(), f) != 0)
            return -1;
        for (unsigned i = 0; i < CM_CAN_SIM_FRAMES; i++)
            put_frame(&f[i]);
    }
    if (save(dir, "seed_four_ticks") != 0)
        return -1;

    snprintf(dir, sizeof dir, "%s/can_sim_rx", root);
    cm_can_tx_init(&tx);
    cm_can_frame_t g[CM_CAN_CTRL_FRAMES];
    uint32_t rej[CM_CAN_REJ_KINDS] = {1, 2, 3, 0, 300, 0};
    for (uint32_t k = 0; k < 4; k++) {
        cm_command_t c = {.seq = k,
                          .payout_rate_cmd_umps = -762000 + 1000 * (int32_t)k,
                          .vehicle_speed_cmd_umps = 1829000,
                          .mode = CM_MODE_AUTO,
                          .status = 0x8100,
                          .scope_goal_mm = 487680,
                          .tension_goal_cn = 31138};
        if (cm_can_encode_ctrl(&tx, &c, k == 2, &ident, rej, g) != 0)
            return -1;
        for (unsigned i = 0; i < CM_CAN_CTRL_FRAMES; i++)
            put_frame(&g[i]);
    }
    return save(dir, "seed_four_answers_one_watchdog");
}

static int lcm_seeds(const char *root)
{
    char dir[200];
    snprintf(dir, sizeof dir, "%s/lcm_node", root);
    unsigned char msg[512];
    cm_operator_t op = {.op_seq = 1, .mode_request = CM_MODE_AUTO};
    for (uint32_t k = 0; k < 6; k++) {
        uint32_t seq = k == 3 ? 2 : k; /* a retransmission */
        cm_sensor_t s = sensor(seq, 31138 + 1000 * (int32_t)seq);
        if (k == 4)
            op = (cm_operator_t){.op_seq = 2, .mode_request = CM_MODE_MANUAL, .manual_payout_umps = -500000};
        cablemgr_sensor_t m;
        cm_lcm_sensor_to_msg(0x1234567890ABCDEFull, digest(), &s, &op, &m);
        int n = cablemgr_sensor_t_encode(msg, 0, (int)sizeof msg, &m);
        if (n < 0)
            return -1;
        put_u8(10); /* 100 ms of wall clock */
        put_u16((unsigned)n);
        put(msg, (size_t)n);
    }
    if (save(dir, "seed_six_samples") != 0)
        return -1;

    snprintf(dir, sizeof dir, "%s/lcm_sim", root);
    for (uint32_t k = 0; k < 3; k++) {
        cm_command_t c = {.seq = k,
                          .payout_rate_cmd_umps = 304800,
                          .vehicle_speed_cmd_umps = -1829000,
                          .mode = CM_MODE_AUTO,
                          .status = 0x0180,
                          .scope_goal_mm = 487680,
                          .tension_goal_cn = 31138};
        cablemgr_command_t m;
        cm_lcm_command_to_msg(0x1234567890ABCDEFull, k == 1, &ident, &c, &m);
        int n = cablemgr_command_t_encode(msg, 0, (int)sizeof msg, &m);
        if (n < 0)
            return -1;
        put_u16((unsigned)n);
        put(msg, (size_t)n);
    }
    return save(dir, "seed_three_commands");
}

/* fuzz_core.c's layout: 13 parameter choices (0 = default; 2 + int32 =
 * folded into range), the table choice, then per period a mask byte, the
 * fields it selects and a flags byte. */
static void core_step(int32_t dtension, int new_op, uint8_t mode, int32_t manual)
{
    put_u8(new_op ? 16 : 0);
    put_u16((uint16_t)(int16_t)(dtension / 16));
    put_u8(0);
    put_u8(0);
    put_u8(new_op ? (0x3 | 0x10) : 0x3); /* valid, fresh; manual as an int32 */
    if (new_op) {
        put_u8(mode);
        put_u8(0);
        put_u32(0);
        put_u32(0);
        put_u32((uint32_t)manual);
    }
}

static int core_seeds(const char *root)
{
    char dir[200];
    snprintf(dir, sizeof dir, "%s/core", root);
    for (int i = 0; i < 14; i++)
        put_u8(0);
    core_step(0, 1, CM_MODE_AUTO, 0);
    for (int k = 0; k < 40; k++)
        core_step(k == 10 ? 4000 : (k == 20 ? -8000 : 0), 0, 0, 0);
    core_step(0, 1, CM_MODE_MANUAL, 200000);
    for (int k = 0; k < 5; k++)
        core_step(0, 0, 0, 0);
    core_step(0, 1, CM_MODE_ESTOP, 0);
    core_step(0, 0, 0, 0);
    if (save(dir, "seed_auto_manual_estop") != 0)
        return -1;
    /* issue 11: integrator_limit 0 (folded), manual full reel-in, then AUTO
     * with the tension 3.08 kN above the goal */
    for (int i = 0; i < 3; i++)
        put_u8(0);
    put_u8(2);
    put_u32(0);
    for (int i = 0; i < 10; i++)
        put_u8(0);
    core_step(0, 1, CM_MODE_MANUAL, -762000);
    core_step(308000, 1, CM_MODE_AUTO, 0);
    for (int k = 0; k < 12; k++)
        core_step(0, 0, 0, 0);
    return save(dir, "seed_issue11_bump");
}

int main(int argc, char **argv)
{
    const char *root = argc > 1 ? argv[1] : "tests/fuzz/corpus";
    return can_seeds(root) || lcm_seeds(root) || core_seeds(root);
}
