/* test_cli_opts.c - the option parser (cli_opts.h) on the edges of each integer kind: the
 * largest value it takes is stored exactly, one past it and an overflowing text are refused
 * with exit code 2 and leave the target as it was, as are a sign, blanks and trailing text. */
#include "testutil.h"

#include <string.h>

#include "cli_opts.h"

/* Parses "--v TEXT" against one row of KIND into target; returns opts_parse's code. */
static int parse_one_text(opt_kind kind, void *target, const char *text)
{
    const opt tab[] = {{"--v", kind, target, "the value", NULL, NULL}};
    char a0[] = "test", a1[] = "--v", a2[64];
    snprintf(a2, sizeof a2, "%s", text);
    char *argv[] = {a0, a1, a2};
    return opts_parse("test", tab, 1, 3, argv);
}

static void test_u64(void **state)
{
    (void)state;
    uint64_t u = 7;
    assert_int_equal(parse_one_text(OPT_U64, &u, "18446744073709551615"), 0);
    assert_true(u == UINT64_MAX);
    static const char *const refused[] = {
        "18446744073709551616", "99999999999999999999", "-1", " -1", "+1", " 1", "1x", "", "1e3"};
    for (size_t k = 0; k < sizeof refused / sizeof *refused; k++) {
        u = 7;
        assert_int_equal(parse_one_text(OPT_U64, &u, refused[k]), 2);
        assert_true(u == 7);
    }
    assert_int_equal(parse_one_text(OPT_U64, &u, "0"), 0);
    assert_true(u == 0);
}

static void test_count(void **state)
{
    (void)state;
    int c = 7;
    assert_int_equal(parse_one_text(OPT_COUNT, &c, "100000"), 0);
    assert_int_equal(c, 100000);
    static const char *const refused[] = {
        "100001", "0", "-1", "+2", " 2", "9223372036854775808", "99999999999999999999", "2.0", ""};
    for (size_t k = 0; k < sizeof refused / sizeof *refused; k++) {
        c = 7;
        assert_int_equal(parse_one_text(OPT_COUNT, &c, refused[k]), 2);
        assert_int_equal(c, 7);
    }
}

static void test_int(void **state)
{
    (void)state;
    int i = 7;
    assert_int_equal(parse_one_text(OPT_INT, &i, "-1e9"), 0);
    assert_int_equal(i, -1000000000);
    assert_int_equal(parse_one_text(OPT_INT, &i, "1000000000"), 0);
    assert_int_equal(i, 1000000000);
    static const char *const refused[] = {
        "1000000001", "2147483648", "99999999999999999999", "1e400", "inf", "nan", "1.5", "3x", ""};
    for (size_t k = 0; k < sizeof refused / sizeof *refused; k++) {
        i = 7;
        assert_int_equal(parse_one_text(OPT_INT, &i, refused[k]), 2);
        assert_int_equal(i, 7);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_u64),
        cmocka_unit_test(test_count),
        cmocka_unit_test(test_int),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
