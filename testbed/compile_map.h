/* `testbed --compile-map scenario.json -o map.bin [--c-array NAME] [--radius PX]`: the
 * static roadmap of a floor compiled on the host into the blob nspp_roadmap_load reads
 * in place (docs/scale.md#the-compiled-roadmap), or a C header holding it as a const
 * array for a firmware image's flash. */
#ifndef TB_COMPILE_MAP_H
#define TB_COMPILE_MAP_H

/* argv: the command line after the program name. Returns the exit code: 0 written, 2 bad input (one line on
 * stderr, nothing written), 3 system error (output file). */
int tb_compile_map_main(int argc, char **argv);

#endif
