#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <string.h>

#include <nspp/types.h>

static void test_types_status_names_are_distinct(void **state)
{
    (void)state;
    const nspp_status all[] = {NSPP_OK, NSPP_ERR_INVALID, NSPP_ERR_CAPACITY, NSPP_ERR_NO_PATH, NSPP_ERR_RANGE};
    const int n = (int)(sizeof all / sizeof all[0]);
    for (int i = 0; i < n; i++) {
        assert_non_null(nspp_status_str(all[i]));
        assert_string_not_equal(nspp_status_str(all[i]), "NSPP_ERR_UNKNOWN");
        for (int j = i + 1; j < n; j++)
            assert_string_not_equal(nspp_status_str(all[i]), nspp_status_str(all[j]));
    }
    assert_string_equal(nspp_status_str(NSPP_OK), "NSPP_OK");
    assert_string_equal(nspp_status_str(NSPP_ERR_CAPACITY), "NSPP_ERR_CAPACITY");
    assert_string_equal(nspp_status_str((nspp_status)-99), "NSPP_ERR_UNKNOWN");
}

static void test_types_errors_are_negative(void **state)
{
    (void)state;
    assert_true(NSPP_ERR_INVALID < 0 && NSPP_ERR_CAPACITY < 0 && NSPP_ERR_NO_PATH < 0 && NSPP_ERR_RANGE < 0);
    assert_int_equal(NSPP_OK, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_types_status_names_are_distinct),
        cmocka_unit_test(test_types_errors_are_negative),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
