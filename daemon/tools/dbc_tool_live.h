/* SPDX-License-Identifier: MIT */
/*
 * dbc_tool_live.h: suspd-dbc decode -i IFACE: the decode of frames received on a CAN
 * interface, as dbc_tool_decode_stream() writes it.
 */
#ifndef SUSPD_DBC_TOOL_LIVE_H
#define SUSPD_DBC_TOOL_LIVE_H

#include <stdio.h>

#include "dbc/dbc.h"
#include "tools/dbc_tool_decode.h"

/* decode -i IFACE (live): lines as opts asks to out, messages to err, until SIGINT or SIGTERM
 * (0) or a read error (1). Exit status. */
int dbc_tool_decode_live(const struct dbc_db *db, const struct dbc_tool_decode_opts *opts,
			 const char *iface, FILE *out, FILE *err);

#endif /* SUSPD_DBC_TOOL_LIVE_H */
