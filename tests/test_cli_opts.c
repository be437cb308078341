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

/* Each of the n texts refused: exit code 2, the target (size bytes) as it was. */
static void assert_refused(opt_kind kind, void *target, size_t size, const char *const *refused,
                           size_t n)
{
    unsigned char before[sizeof(uint64_t)];
    memcpy(before, target, size);
    for (size_t k = 0; k < n; k++) {
        assert_int_equal(parse_one_text(kind, target, refused[k]), 2);
        assert_memory_equal(target, before, size);
    }
}

#define N_OF(a) (sizeof(a) / sizeof *(a))

static void test_u64(void **state)
{
    (void)state;
    uint64_t u = 7;
    assert_int_equal(parse_one_text(OPT_U64, &u, "18446744073709551615"), 0);
    assert_true(u == UINT64_MAX);
    static const char *const refused[] = {
        "18446744073709551616", "99999999999999999999", "-1", " -1", "+1", " 1", "1x", "", "1e3"};
    u = 7;
    assert_refused(OPT_U64, &u, sizeof u, refused, N_OF(refused));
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
    c = 7;
    assert_refused(OPT_COUNT, &c, sizeof c, refused, N_OF(refused));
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
    i = 7;
    assert_refused(OPT_INT, &i, sizeof i, refused, N_OF(refused));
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
