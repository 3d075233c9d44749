/* The testbed command line (testbed/main.c only calls tb_cli_main, so tests can run
 * the whole program in-process). */
#ifndef TB_CLI_H
#define TB_CLI_H

#define TB_VERSION "0.1.0"

/* `testbed [options] scenario.json`. Returns the exit code: 0 every robot arrived
 * (all trips) with no collision, 1 ran but did not, 2 bad input (scenario or options;
 * one line on stderr, nothing written), 3 system error (output files). */
int tb_cli_main(int argc, char **argv);

#endif
