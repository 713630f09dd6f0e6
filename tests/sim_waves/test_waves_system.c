/* The sea in the system: the cable's root is the tow point the waves move
 * (waves.h's motion at the ship's state, from t = 0 with the ramp), the
 * initial state is the calm one, and calm water leaves a run bit-identical. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "cablesim/system.h"
#include "cablesim/waves.h"

static cs_waves_t W;

static cs_system_model_t model(double hs_m)
{
    cs_system_model_t m;
    cs_system_model_default(&m, 10);
    m.waves.hs_m = hs_m;
    m.waves.tp_s = 8.8;
    m.waves.seed = 7;
    m.waves.ramp_s = 5.0;
    m.dt_s = 0.02;
    return m;
}

static cs_system_t *start(const cs_system_model_t *m)
{
    char err[256] = "";
    cs_system_t *s = cs_system_new(m, err, sizeof err);
    if (!s)
        print_error("%s\n", err);
    assert_non_null(s);
    const double dir[3] = {1.0, 0.0, -0.3};
    assert_int_equal(cs_system_init_straight(s, 100.0, 1.8288, dir), 0);
    return s;
}

static void test_cable_root_rides_the_waves(void **st)
{
    (void)st;
    const cs_system_model_t m = model(1.9);
    cs_system_t *s = start(&m);
    char err[256] = "";
    assert_int_equal(cs_waves_realise(&m.waves, &W, err, sizeof err), 0);
    double max_heave = 0.0;
    for (int k = 0; k <= 1000; k++) {
        cs_system_obs_t o;
        cs_system_observe(s, &o);
        const double pos[2] = {o.ship_pos_m[0], o.ship_pos_m[1]}, vel[2] = {o.ship_speed_mps, 0.0};
        cs_wave_motion_t w;
        cs_waves_tow_motion(&W, o.t_s, pos, vel, 0.0, m.ship.tow_point_m, &w);
        const double want[3] = {pos[0] + m.ship.tow_point_m[0] + w.disp_m[0], m.ship.tow_point_m[1],
                                m.ship.tow_point_m[2] + w.disp_m[2]};
        for (int i = 0; i < 3; i++) {
            assert_true(fabs(o.tow_pos_m[i] - want[i]) < 1e-9);
            assert_true(fabs(o.node_pos_m[i] - want[i]) < 1e-9); /* the cable's root */
        }
        assert_true(fabs(o.tow_vel_mps[2] - w.vel_mps[2]) < 1e-12);
        assert_true(fabs(o.wave_elevation_m - w.elevation_m) < 1e-12);
        if (k == 0)
            assert_true(o.tow_pos_m[2] == m.ship.tow_point_m[2]); /* the ramp starts at rest */
        if (fabs(w.disp_m[2]) > max_heave)
            max_heave = fabs(w.disp_m[2]);
        assert_int_equal(cs_system_step(s, err, sizeof err), 0);
    }
    assert_true(max_heave > 0.1); /* 20 s of sea state 4 */
    cs_system_free(s);
}

static void test_calm_is_identity(void **st)
{
    (void)st;
    cs_system_model_t a = model(0.0), b = model(0.0);
    b.waves.seed = 99; /* a calm sea's other parameters change nothing */
    b.waves.tp_s = 12.0;
    cs_system_t *sa = start(&a), *sb = start(&b);
    char err[256] = "";
    for (int k = 0; k < 200; k++) {
        assert_int_equal(cs_system_step(sa, err, sizeof err), 0);
        assert_int_equal(cs_system_step(sb, err, sizeof err), 0);
    }
    cs_system_obs_t oa, ob;
    cs_system_observe(sa, &oa);
    cs_system_observe(sb, &ob);
    assert_memory_equal(oa.node_pos_m, ob.node_pos_m, 3 * (size_t)oa.n_nodes * sizeof(double));
    assert_true(oa.tension_n == ob.tension_n && oa.wave_elevation_m == 0.0);
    cs_system_free(sa);
    cs_system_free(sb);
}

static void test_bad_sea_refused(void **st)
{
    (void)st;
    cs_system_model_t m = model(1.9);
    m.waves.gamma = 0.0;
    char err[256] = "";
    assert_null(cs_system_new(&m, err, sizeof err));
    assert_non_null(strstr(err, "waves.gamma"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cable_root_rides_the_waves),
        cmocka_unit_test(test_calm_is_identity),
        cmocka_unit_test(test_bad_sea_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
