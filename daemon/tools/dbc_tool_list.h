/* SPDX-License-Identifier: MIT */
/*
 * dbc_tool_list.h: suspd-dbc list: every message (id, name, length, FD, cycle time, sender
 * and the other senders of BO_TX_BU_, comment) and every signal (layout, type, scaling,
 * range, unit, multiplexing, receivers, value table, comment), as text or as one JSON object.
 */
#ifndef SUSPD_DBC_TOOL_LIST_H
#define SUSPD_DBC_TOOL_LIST_H

#include <stdbool.h>
#include <stdio.h>

/* Loads path (strict or lax) and lists it to out; errors to err. Exit status: 0, or 1 when
 * the file does not load or memory runs out. */
int dbc_tool_list(const char *path, bool strict, bool json, FILE *out, FILE *err);

#endif /* SUSPD_DBC_TOOL_LIST_H */
