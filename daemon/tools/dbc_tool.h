/* SPDX-License-Identifier: MIT */
/*
 * dbc_tool.h: the suspd-dbc command-line tool (check, list, decode, encode and the hidden
 * compare used by the corpus test): its entry point and the DBC loading of every command.
 * The parts have headers of their own (dbc_tool_read, _fmt, _decode, _live, _compare), each
 * below this one, so tests can link each part. Tool code: it reads files and writes to the
 * streams it is given; the DBC engine it drives stays pure.
 */
#ifndef SUSPD_DBC_TOOL_H
#define SUSPD_DBC_TOOL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "dbc/dbc.h"
#include "tools/dbc_tool_load.h"

/* Entry point of suspd-dbc: reads in (decode of '-' or no log), writes results to out and
 * messages to err (main() passes stdin, stdout, stderr; tests pass their own streams).
 * Returns the exit status (0 ok, 1 error, 2 usage). */
int dbc_tool_main(int argc, char **argv, FILE *in, FILE *out, FILE *err);

#endif /* SUSPD_DBC_TOOL_H */
