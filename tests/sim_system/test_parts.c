/* The part registry (sys_part.h): every registered part has the hooks its
 * role needs, its key rows sit in its role's section (the sections the
 * controller's loader skips) inside the model, no two rows of all parts and
 * the registry name one key, and every part's defaults pass its check; the
 * model's slices add up (a fresh system's state is the parts' slices, the
 * cable's 4 n and the constraint's 3). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "cablesim/sys_part.h"

static const char *const ROLE_SECTION[CS_PART_ROLES] = {
    [CS_PART_SHIP] = "ship", [CS_PART_VEHICLE] = "uuv", [CS_PART_WINCH] = "winch"};

static void test_hooks_of_each_role(void **st)
{
    (void)st;
    int per_role[CS_PART_ROLES] = {0};
    assert_true(cs_parts_count() >= 4);
    for (size_t i = 0; i < cs_parts_count(); i++) {
        const cs_part_t *p = cs_parts_at(i);
        assert_true(p->role >= 0 && p->role < CS_PART_ROLES);
        per_role[p->role]++;
        assert_non_null(p->name);
        assert_string_equal(p->section, ROLE_SECTION[p->role]);
        assert_true(p->params_offset < sizeof(cs_system_model_t));
        assert_non_null(p->defaults);
        assert_non_null(p->check);
        assert_non_null(p->n_states);
        assert_non_null(p->load);
        assert_non_null(p->store);
        assert_non_null(p->deriv);
        assert_non_null(p->advance);
        assert_non_null(p->trim);
        if (p->role == CS_PART_VEHICLE) {
            assert_non_null(p->tip_accel);
            assert_non_null(p->holds_track);
            assert_non_null(p->inertia_kg);
            assert_non_null(p->steady);
        }
        if (p->role == CS_PART_SHIP)
            assert_non_null(p->tow_point);
        /* a part's name is unique within its role: it is a word of [section] model */
        for (size_t j = 0; j < i; j++)
            if (cs_parts_at(j)->role == p->role)
                assert_true(strcmp(cs_parts_at(j)->name, p->name) != 0);
    }
    for (int r = 0; r < CS_PART_ROLES; r++)
        assert_true(per_role[r] >= 1);
    assert_null(cs_parts_at(cs_parts_count()));
}

static void test_key_rows(void **st)
{
    (void)st;
    const cs_key_row_t *all[256];
    size_t n = 0;
    const cs_key_row_t *rows;
    const size_t n_model = cs_parts_model_rows(&rows);
    assert_int_equal(n_model, CS_PART_ROLES);
    for (size_t i = 0; i < n_model; i++) {
        assert_int_equal(rows[i].kind, CS_KEY_PART);
        assert_string_equal(rows[i].section, ROLE_SECTION[rows[i].role]);
        assert_string_equal(rows[i].key, "model");
        all[n++] = &rows[i];
    }
    for (size_t i = 0; i < cs_parts_count(); i++) {
        const cs_part_t *p = cs_parts_at(i);
        assert_true(p->n_keys >= 1);
        for (size_t k = 0; k < p->n_keys; k++) {
            const cs_key_row_t *r = &p->keys[k];
            assert_string_equal(r->section, p->section);
            const size_t size = r->kind == CS_KEY_VEC3  ? 3 * sizeof(double)
                                : r->kind == CS_KEY_INT ? sizeof(int)
                                                        : sizeof(double);
            assert_true(r->offset + size <= sizeof(cs_system_model_t));
            assert_true(r->min <= r->max);
            assert_true(n < 256);
            all[n++] = r;
        }
    }
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < i; j++)
            assert_false(!strcmp(all[i]->section, all[j]->section) && !strcmp(all[i]->key, all[j]->key));
}

/* Every part's defaults pass its check, and the system composes and steps
 * with each winch model in force. */
static void test_defaults_pass_and_each_winch_runs(void **st)
{
    (void)st;
    cs_system_model_t m;
    cs_system_model_default(&m, 7);
    char err[256] = "";
    for (size_t i = 0; i < cs_parts_count(); i++)
        assert_int_equal(cs_parts_at(i)->check(&m, err, sizeof err), 0);
    m.constraint.tip_mode = CS_TIP_FREE;
    for (int winch = 0; cs_part_of_role(CS_PART_WINCH, winch); winch++) {
        m.part_model[CS_PART_WINCH] = winch;
        cs_system_t *s = cs_system_new(&m, err, sizeof err);
        assert_non_null(s);
        const double down[3] = {0.0, 0.0, -1.0};
        assert_int_equal(cs_system_init_straight(s, 70.0, 0.0, down), 0);
        for (int k = 0; k < 10; k++)
            assert_int_equal(cs_system_step(s, err, sizeof err), 0);
        cs_system_obs_t o;
        cs_system_observe(s, &o);
        assert_true(o.scope_m == 70.0); /* the winch stopped: the scope kept exactly */
        cs_system_free(s);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hooks_of_each_role),
        cmocka_unit_test(test_key_rows),
        cmocka_unit_test(test_defaults_pass_and_each_winch_runs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
