/* Test runner for the Cortex-M4F unit tests: see fw_test.h. */
#include "fw_test.h"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>

static jmp_buf fw_jmp;
static const char *fw_current;

static void fail_head(const char *file, int line, const char *expr)
{
    fw_puts("  FAIL ");
    fw_puts(fw_current);
    fw_puts(" ");
    fw_puts(file);
    fw_puts(":");
    fw_put_i(line);
    fw_puts(": ");
    fw_puts(expr);
}

void fw_fail(const char *file, int line, const char *expr)
{
    fail_head(file, line, expr);
    fw_puts("\n");
    longjmp(fw_jmp, 1);
}

static void put_i64(int64_t v)
{
    if (v < 0) {
        fw_putc('-');
        fw_put_u64((uint64_t)0 - (uint64_t)v);
    } else {
        fw_put_u64((uint64_t)v);
    }
}

void fw_fail_i(const char *file, int line, const char *expr, int64_t a, int64_t b)
{
    fail_head(file, line, expr);
    fw_puts(" (");
    put_i64(a);
    fw_puts(" vs ");
    put_i64(b);
    fw_puts(")\n");
    longjmp(fw_jmp, 1);
}

void fw_fail_f(const char *file, int line, const char *expr, float a, float b, float eps)
{
    fail_head(file, line, expr);
    fw_puts(" (");
    fw_put_f(a, 4);
    fw_puts(" vs ");
    fw_put_f(b, 4);
    fw_puts(", eps ");
    fw_put_f(eps, 4);
    fw_puts(")\n");
    longjmp(fw_jmp, 1);
}

void fw_fail_msg(const char *file, int line, const char *fmt, ...)
{
    fail_head(file, line, "");
    va_list ap;
    va_start(ap, fmt);
    vprintf(fmt, ap);
    va_end(ap);
    fw_puts("\n");
    longjmp(fw_jmp, 1);
}

void fw_skip(const char *file, int line)
{
    fw_puts("  SKIP ");
    fw_puts(fw_current);
    fw_puts(" ");
    fw_puts(file);
    fw_puts(":");
    fw_put_i(line);
    fw_puts("\n");
    longjmp(fw_jmp, 2);
}

int fw_run(const char *suite, const fw_test *tests, int n)
{
    volatile int passed = 0, failed = 0, skipped = 0;
    setvbuf(stdout, NULL, _IONBF, 0); /* printf and fw_puts interleave in order */
    fw_puts("[fw] ");
    fw_puts(suite);
    fw_puts(": ");
    fw_put_i(n);
    fw_puts(" tests on Cortex-M4F\n");
    for (volatile int i = 0; i < n; i++) {
        fw_current = tests[i].name;
        const int how = setjmp(fw_jmp);
        if (how == 0) {
            tests[i].fn(NULL);
            passed++;
        } else if (how == 2) {
            skipped++;
        } else {
            failed++;
        }
    }
    fw_puts("[fw] ");
    fw_puts(suite);
    fw_puts(": ");
    fw_put_i(passed);
    fw_puts(" passed, ");
    fw_put_i(failed);
    fw_puts(" failed");
    if (skipped) {
        fw_puts(", ");
        fw_put_i(skipped);
        fw_puts(" skipped");
    }
    fw_puts("\n");
    return failed;
}

uint32_t fw_rand(fw_rng *r)
{
    uint32_t x = r->s;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    r->s = x;
    return x;
}

int32_t fw_rand_range(fw_rng *r, int32_t lo, int32_t hi)
{
    uint32_t span = (uint32_t)(hi - lo) + 1u;
    return lo + (int32_t)(fw_rand(r) % span);
}

/* newlib's write hook: the tests' own printf/fprintf (diagnostics, tallies) reach the
 * semihosted output like fw_puts. */
int _write(int fd, const char *buf, int len);
int _write(int fd, const char *buf, int len)
{
    (void)fd;
    for (int i = 0; i < len; i++)
        fw_putc(buf[i]);
    return len;
}
