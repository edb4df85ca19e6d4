/* SPDX-License-Identifier: MIT */
/*
 * dbc_tool_load.h: the DBC loading of every suspd-dbc command: the file read (or mapped) and
 * parsed, its diagnostics printed as "file:line:column: error|warning: text".
 */
#ifndef SUSPD_DBC_TOOL_LOAD_H
#define SUSPD_DBC_TOOL_LOAD_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "dbc/dbc.h"

/* The allocator suspd-dbc gives the parser (dbc_parse_opts.alloc_large): *size rounded up to
 * whole 2 MB pages (updated), 2 MB aligned, with a transparent-huge-page hint; free() it.
 * NULL when out of memory (*size then unchanged). */
void *dbc_tool_alloc_huge(size_t *size);

/* Loads a DBC file, printing "file:line:column: error|warning: text" to err (warnings only
 * when print_warnings). Returns the database or NULL. */
struct dbc_db *dbc_tool_load(const char *path, bool strict, bool print_warnings, FILE *err,
			     size_t *ret_n_warnings);

#endif /* SUSPD_DBC_TOOL_LOAD_H */
