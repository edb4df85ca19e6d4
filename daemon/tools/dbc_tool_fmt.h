/* SPDX-License-Identifier: MIT */
/*
 * dbc_tool_fmt.h: the numbers of suspd-dbc's JSON lines: shortest round-trip decimals and exact
 * integers.
 */
#ifndef SUSPD_DBC_TOOL_FMT_H
#define SUSPD_DBC_TOOL_FMT_H

#include <stddef.h>
#include <stdint.h>

#include "dbc/dbc.h"

/* Writes v as the shortest decimal that reads back as v (JSON number; "nan"/"inf"/"-inf"
 * quoted for the special values). out must have 32 bytes. Returns the length. */
size_t dbc_tool_fmt_double(char *out, double v);
/* Decimal integer. out must have 21 bytes. Returns the length. */
size_t dbc_tool_fmt_int(char *out, int64_t v);
size_t dbc_tool_fmt_uint(char *out, uint64_t v);
/* The JSON number for a decoded value (integers exactly when the scaling is integral). */
size_t dbc_tool_fmt_value(char *out, const struct dbc_value *v);

#endif /* SUSPD_DBC_TOOL_FMT_H */
