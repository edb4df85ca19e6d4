/* SPDX-License-Identifier: MIT */
/*
 * dbc_tool_encode.h: suspd-dbc encode: one frame of a message (by name or frame id) from
 * SIGNAL=VALUE assignments (numbers or value-table names; the others keep their
 * GenSigStartValue), range-checked (--clamp to clamp instead), with the E2E counter and CRC of
 * suspd's configuration (--config), as candump -L lines for canplayer or bare ID#DATA for
 * cansend.
 */
#ifndef SUSPD_DBC_TOOL_ENCODE_H
#define SUSPD_DBC_TOOL_ENCODE_H

#include <stdio.h>

#include "tools/dbc_tool_args.h"

/* Runs encode as a asks: lines to out, messages to err. Exit status: 0, or 1 for a file that
 * does not load, an unknown message or signal, a value that is not a number or a value name,
 * a value outside its range without --clamp, or --counter on a message without E2E. */
int dbc_tool_encode(const struct dbc_tool_args *a, FILE *out, FILE *err);

#endif /* SUSPD_DBC_TOOL_ENCODE_H */
