/* SPDX-License-Identifier: MIT */
/*
 * dbc_tool_decode.h: suspd-dbc decode: candump -L lines in, one JSON line a frame out (the format
 * of dbc-expected/README.md).
 */
#ifndef SUSPD_DBC_TOOL_DECODE_H
#define SUSPD_DBC_TOOL_DECODE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "dbc/dbc.h"
#include "tools/candump.h"

/* Writes s as a quoted JSON string to dst (room for 3 * strlen(s) + 2): escapes, and cp1252
 * bytes (not valid UTF-8) turned into UTF-8. Returns the length. */
size_t dbc_tool_json_str(char *dst, const char *s);

/* Output buffer flushed to a FILE. */
struct dbc_tool_out {
	FILE *f;
	char buf[1 << 16];
	size_t n;
};
void dbc_tool_out_flush(struct dbc_tool_out *o);

/* What decode precomputes once per DBC: every message and signal name as JSON text, and
 * the value array for the largest message. */
struct dbc_tool_names {
	const struct dbc_db *db;
	char *text;
	size_t *msg_off;   /* per message: quoted name at text + msg_off[i], up to msg_off[i+1] */
	size_t *first_sig; /* per message: index of its first signal in sig_off */
	size_t *sig_off;   /* per signal: '"NAME": ' at text + sig_off[g], up to sig_off[g+1] */
	struct dbc_value *vals;
	size_t cap;
};
int dbc_tool_names_init(struct dbc_tool_names *nm, const struct dbc_db *db);
void dbc_tool_names_free(struct dbc_tool_names *nm);

/* Decodes one frame into one JSON line (README format of dbc-expected). */
void dbc_tool_decode_json(struct dbc_tool_out *o, const struct dbc_tool_names *nm,
			  const struct candump_frame *fr);

/* decode FILE [LOG] (text lines): JSON lines to out, messages to err. Exit status. */
int dbc_tool_decode_stream(const struct dbc_db *db, FILE *in, FILE *out, FILE *err);

#endif /* SUSPD_DBC_TOOL_DECODE_H */
