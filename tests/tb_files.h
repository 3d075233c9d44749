/* Files and the command line for the testbed's tests (test_tb_*.c): read back what the
 * testbed wrote, run its CLI in-process, and a scratch directory per test program.
 * Header-only (each test program includes it once); the test programs run on the host. */
#ifndef NSPP_TESTS_TB_FILES_H
#define NSPP_TESTS_TB_FILES_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"

/* The whole file, NUL-terminated, in a buffer aligned to 8 bytes (a compiled roadmap
 * blob is loaded in place and needs 4); its length in *len when len is not NULL. NULL
 * when the file cannot be read. The caller frees. */
__attribute__((unused)) static uint8_t *slurp_bytes(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    const long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    uint8_t *b = n < 0 ? NULL : aligned_alloc(8, ((size_t)n + 8) & ~(size_t)7);
    if (b && fread(b, 1, (size_t)n, f) != (size_t)n) {
        free(b);
        b = NULL;
    }
    fclose(f);
    if (!b)
        return NULL;
    b[n] = '\0';
    if (len)
        *len = (size_t)n;
    return b;
}

/* The whole file as one string (caller frees), NULL when it cannot be read. */
__attribute__((unused)) static char *slurp(const char *path)
{
    return (char *)slurp_bytes(path, NULL);
}

/* `testbed a1 ... a8` in-process (the arguments after the first NULL are ignored): the
 * exit code tb_cli_main returns. run_cli: the same with up to six. */
__attribute__((unused)) static int run_cli8(const char *a1, const char *a2, const char *a3, const char *a4,
                                            const char *a5, const char *a6, const char *a7, const char *a8)
{
    char *argv[10] = {"testbed",   (char *)a1, (char *)a2, (char *)a3, (char *)a4,
                      (char *)a5, (char *)a6, (char *)a7, (char *)a8, NULL};
    int argc = 1;
    while (argc < 9 && argv[argc])
        argc++;
    fflush(stdout);
    return tb_cli_main(argc, argv);
}

__attribute__((unused)) static int run_cli(const char *a1, const char *a2, const char *a3, const char *a4,
                                           const char *a5, const char *a6)
{
    return run_cli8(a1, a2, a3, a4, a5, a6, NULL, NULL);
}

/* One scratch directory per test program: made by the group setup, removed with what is
 * in it by the group teardown. */
static char tmpdir[256];

__attribute__((unused)) static int tmpdir_make(const char *tag)
{
    snprintf(tmpdir, sizeof tmpdir, "/tmp/nspp_%s_XXXXXX", tag);
    return mkdtemp(tmpdir) ? 0 : -1;
}

__attribute__((unused)) static int tmpdir_remove(void)
{
    char cmd[400];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    return system(cmd) == 0 ? 0 : -1;
}

#endif
