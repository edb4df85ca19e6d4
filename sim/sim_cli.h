/* SPDX-License-Identifier: MIT */
/*
 * The scooter-sim command line: "scooter-sim offline --scenario FILE [--fixed U | --ctl]
 * [--vehicle NAME|FILE] [--speed KPH] [--class A-H] [--seed N] [--trace FILE]". Parses the
 * arguments, runs and prints the metrics. Lives in the library so tests can call it; the
 * program's main() only forwards to sim_cli_main.
 */
#ifndef SUSPD_SIM_CLI_H
#define SUSPD_SIM_CLI_H

/* Returns the process exit status: 0 ok, 1 run or file error, 2 usage. */
int sim_cli_main(int argc, char **argv);

struct dbc_db;
/* Reads and parses the DBC file at `path` into *ret (free with dbc_free). Returns 0 or -errno;
 * on failure one line prefixed with `prog` on stderr says why (file:line:column for a parse
 * error). */
int sim_cli_load_dbc(const char *prog, const char *path, struct dbc_db **ret);

#endif /* SUSPD_SIM_CLI_H */
