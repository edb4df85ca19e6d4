/* SPDX-License-Identifier: MIT */
/*
 * dbc_tool_decode.h: suspd-dbc decode: candump lines in (-L or plain), one JSON line a frame
 * out (the format of dbc-expected/README.md, value names with --choices) or one human line.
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

enum dbc_tool_format {
	DBC_TOOL_FORMAT_JSON = 0, /* one JSON line a frame (dbc-expected/README.md) */
	DBC_TOOL_FORMAT_TEXT,	  /* one human line a frame: value names and units */
};

/* One candump filter "ID:MASK" (pass when received & mask == id & mask) or "ID~MASK" (pass
 * when it does not). As in candump, an id of 8 hex digits carries CAN_EFF_FLAG (bit 31), and a
 * frame's key is its id with that flag for a 29-bit frame. */
struct dbc_tool_filter {
	uint32_t id;
	uint32_t mask;
	bool invert;
};

#define DBC_TOOL_FILTERS_MAX 32

/* How decode writes and what it keeps. No filter and no message: every frame. */
struct dbc_tool_decode_opts {
	enum dbc_tool_format format;
	bool choices; /* JSON: a value with a VAL_ entry as its name, a string (cantools'
			 decode_choices); text always writes names */
	struct dbc_tool_filter filter[DBC_TOOL_FILTERS_MAX]; /* a frame passes any one */
	size_t n_filters;
	const struct dbc_message *msg[DBC_TOOL_FILTERS_MAX]; /* a frame is one of them */
	size_t n_msgs;
};

/* Parses "ID:MASK" or "ID~MASK" (hex, as candump takes them). 0, or -EINVAL. */
int dbc_tool_filter_parse(const char *text, struct dbc_tool_filter *ret);

/* True when fr (of message m, NULL if unknown) passes the filters of opts. */
bool dbc_tool_decode_wanted(const struct dbc_tool_decode_opts *opts, const struct candump_frame *fr,
			    const struct dbc_message *m);

/* Decodes one frame as opts asks (nothing when the filters drop it). */
void dbc_tool_decode_one(struct dbc_tool_out *o, const struct dbc_tool_names *nm,
			 const struct dbc_tool_decode_opts *opts, const struct candump_frame *fr);

/* decode FILE [LOG]: candump -L or plain candump lines (either, told apart per line), decoded
 * to out as opts asks, messages to err. Exit status: 0, or 1 when a line was not a frame or
 * reading failed (the other lines are still decoded). */
int dbc_tool_decode_stream(const struct dbc_db *db, const struct dbc_tool_decode_opts *opts,
			   FILE *in, FILE *out, FILE *err);

#endif /* SUSPD_DBC_TOOL_DECODE_H */
