/* SPDX-License-Identifier: MIT */
/*
 * dbc_tool_live.h: suspd-dbc decode FILE -i IFACE: the JSON lines of frames received on a CAN
 * interface.
 */
#ifndef SUSPD_DBC_TOOL_LIVE_H
#define SUSPD_DBC_TOOL_LIVE_H

#include <stdio.h>

#include "dbc/dbc.h"

/* decode FILE -i IFACE (live): JSON lines to out, messages to err, until SIGINT or SIGTERM
 * (0) or a read error (1). Exit status. */
int dbc_tool_decode_live(const struct dbc_db *db, const char *iface, FILE *out, FILE *err);

#endif /* SUSPD_DBC_TOOL_LIVE_H */
