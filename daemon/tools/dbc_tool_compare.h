/* SPDX-License-Identifier: MIT */
/*
 * dbc_tool_compare.h: the hidden 'suspd-dbc compare EXPECTED ACTUAL' of the corpus test: two files
 * of JSON lines compared by the rules of dbc-expected/README.md.
 */
#ifndef SUSPD_DBC_TOOL_COMPARE_H
#define SUSPD_DBC_TOOL_COMPARE_H

#include <stdio.h>

/* compare EXPECTED ACTUAL: prints mismatches, returns their count (or -1 on read error). */
long dbc_tool_compare_files(const char *expected, const char *actual, FILE *report);

#endif /* SUSPD_DBC_TOOL_COMPARE_H */
