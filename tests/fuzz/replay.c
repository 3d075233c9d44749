/* The libFuzzer targets replayed by gcc under ASan+UBSan in `make test`, without clang.
 *
 * Linked with one tests/fuzz/fuzz_<target>.c, this program feeds that target's
 * LLVMFuzzerTestOneInput every seed of its corpus (REPLAY_DIRS: directories, read in
 * name order, or single files: the reproducers tests/data/fuzz_<target>_*) and a fixed
 * set of variants of each seed: prefixes (a truncated file) and copies with bytes
 * overwritten from a seeded xorshift stream. The target's own oracles abort on a broken
 * property and the sanitizers on undefined behaviour, so the test fails on what
 * `make fuzz` would find first in its seeds, and it keeps every fuzz target compiling
 * and linking against today's library and testbed (`make fuzz` needs clang and is not
 * part of `make test`). Deterministic: the same inputs on every run. */
#include <dirent.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <cmocka.h>

#ifndef REPLAY_DIRS
#error "REPLAY_DIRS: a comma-separated list of string literals (seed directories or files)"
#endif
#ifndef REPLAY_TARGET
#error "REPLAY_TARGET: the target's name"
#endif

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

enum { MAX_SEED = 1 << 20, N_PREFIX = 8, N_OVERWRITE = 24, MAX_NAMES = 256 };

static uint8_t seed_buf[MAX_SEED];
static uint8_t copy[MAX_SEED]; /* an overwritten seed; seed_buf keeps the original */

/* Every input in a heap block of exactly its size, as libFuzzer passes it, so that ASan
 * sees a read past its end. */
static void feed(const uint8_t *src, size_t n)
{
    uint8_t *in = malloc(n > 0 ? n : 1);
    assert_non_null(in);
    memcpy(in, src, n);
    (void)LLVMFuzzerTestOneInput(in, n);
    free(in);
}

static uint32_t xorshift(uint32_t *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 17;
    *s ^= *s << 5;
    return *s;
}

/* The seed, its prefixes and overwritten copies; returns the number of inputs fed. */
static unsigned replay_one(const char *path, uint32_t salt)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    const size_t n = fread(seed_buf, 1, sizeof seed_buf, f);
    const int more = fgetc(f) != EOF;
    fclose(f);
    if (more) {
        fprintf(stderr, "replay %s: %s is over %d bytes; skipped\n", REPLAY_TARGET, path, MAX_SEED);
        return 0;
    }
    unsigned fed = 0;
    feed(seed_buf, n);
    fed++;
    for (unsigned k = 0; k < N_PREFIX && n > 0; k++) {
        feed(seed_buf, n * k / N_PREFIX);
        fed++;
    }
    uint32_t s = 2463534242u ^ salt;
    for (unsigned k = 0; k < N_OVERWRITE && n > 0; k++) {
        memcpy(copy, seed_buf, n);
        const unsigned hits = 1 + xorshift(&s) % 4;
        for (unsigned h = 0; h < hits; h++)
            copy[xorshift(&s) % n] = (uint8_t)xorshift(&s);
        feed(copy, n);
        fed++;
    }
    return fed;
}

static int by_name(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

static void replay_corpus(void **state)
{
    (void)state;
    static const char *const dirs[] = {REPLAY_DIRS};
    unsigned seeds = 0, inputs = 0;
    for (size_t d = 0; d < sizeof dirs / sizeof dirs[0]; d++) {
        struct stat top;
        if (stat(dirs[d], &top) == 0 && S_ISREG(top.st_mode)) { /* a reproducer file */
            inputs += replay_one(dirs[d], (uint32_t)(seeds * 2654435761u));
            seeds++;
            continue;
        }
        DIR *dir = opendir(dirs[d]);
        if (!dir)
            fail_msg("replay %s: cannot open seed directory %s", REPLAY_TARGET, dirs[d]);
        char *names[MAX_NAMES];
        size_t n_names = 0;
        for (struct dirent *e; (e = readdir(dir)) != NULL;) {
            if (e->d_name[0] == '.')
                continue;
            assert_true(n_names < MAX_NAMES);
            names[n_names++] = strdup(e->d_name);
        }
        closedir(dir);
        qsort(names, n_names, sizeof names[0], by_name);
        for (size_t i = 0; i < n_names; i++) {
            char path[1024];
            snprintf(path, sizeof path, "%s/%s", dirs[d], names[i]);
            struct stat st;
            if (stat(path, &st) == 0 && S_ISREG(st.st_mode)) {
                inputs += replay_one(path, (uint32_t)(seeds * 2654435761u));
                seeds++;
            }
            free(names[i]);
        }
    }
    fprintf(stderr, "replay %s: %u seeds, %u inputs\n", REPLAY_TARGET, seeds, inputs);
    assert_true(seeds > 0); /* an empty corpus would pass without testing anything */
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(replay_corpus)};
    return cmocka_run_group_tests_name("fuzz_replay_" REPLAY_TARGET, tests, NULL, NULL);
}
