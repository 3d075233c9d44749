/* testbed: run an NSPP scenario headless on Box2D (see testbed/cli.c). */
#include "cli.h"

int main(int argc, char **argv) { return tb_cli_main(argc, argv); }
