/* SPDX-License-Identifier: MIT */
/*
 * dbc_tool.h: the suspd-dbc command-line tool (check, list, decode, encode and the hidden
 * compare used by the corpus test), split so tests can link each part. Tool code: it reads
 * files and writes to stdout/stderr; the DBC engine it drives stays pure.
 */
#ifndef SUSPD_DBC_TOOL_H
#define SUSPD_DBC_TOOL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "dbc/dbc.h"

/* Entry point of suspd-dbc: reads in (decode of '-' or no log), writes results to out and
 * messages to err (main() passes stdin, stdout, stderr; tests pass their own streams).
 * Returns the exit status (0 ok, 1 error, 2 usage). */
int dbc_tool_main(int argc, char **argv, FILE *in, FILE *out, FILE *err);

/* Reads a whole file (or stdin for "-") into a malloc'd buffer. 0 or -errno. */
int dbc_tool_read_file(const char *path, char **ret_buf, size_t *ret_len);

/* The allocator suspd-dbc gives the parser (dbc_parse_opts.alloc_large): *size rounded up to
 * whole 2 MB pages (updated), 2 MB aligned, with a transparent-huge-page hint; free() it.
 * NULL when out of memory (*size then unchanged). */
void *dbc_tool_alloc_huge(size_t *size);

/* Loads a DBC file, printing "file:line:column: error|warning: text" to err (warnings only
 * when print_warnings). Returns the database or NULL. */
struct dbc_db *dbc_tool_load(const char *path, bool strict, bool print_warnings, FILE *err,
			     size_t *ret_n_warnings);

/* Writes v as the shortest decimal that reads back as v (JSON number; "nan"/"inf"/"-inf"
 * quoted for the special values). out must have 32 bytes. Returns the length. */
size_t dbc_tool_fmt_double(char *out, double v);
/* Decimal integer. out must have 21 bytes. Returns the length. */
size_t dbc_tool_fmt_int(char *out, int64_t v);
size_t dbc_tool_fmt_uint(char *out, uint64_t v);
/* The JSON number for a decoded value (integers exactly when the scaling is integral). */
size_t dbc_tool_fmt_value(char *out, const struct dbc_value *v);

/* Writes s as a quoted JSON string to dst (room for 3 * strlen(s) + 2): escapes, and cp1252
 * bytes (not valid UTF-8) turned into UTF-8. Returns the length. */
size_t dbc_tool_json_str(char *dst, const char *s);

/* One candump -L line. */
struct dbc_tool_frame {
	const char *ts; /* points into the line: the text between '(' and ')' */
	size_t ts_len;
	uint32_t id;
	bool extended;
	bool fd;
	bool remote;
	bool error_frame;
	uint8_t len;
	uint8_t data[64];
};

/* Parses one candump -L line (no newline). 0, or -EINVAL when malformed. */
int dbc_tool_parse_candump(const char *line, size_t n, struct dbc_tool_frame *ret);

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
			  const struct dbc_tool_frame *fr);

/* decode FILE [LOG] (text lines) and decode FILE -i IFACE (live): JSON lines to out, messages
 * to err. Exit status. */
int dbc_tool_decode_stream(const struct dbc_db *db, FILE *in, FILE *out, FILE *err);
int dbc_tool_decode_live(const struct dbc_db *db, const char *iface, FILE *out, FILE *err);

/* compare EXPECTED ACTUAL: prints mismatches, returns their count (or -1 on read error). */
long dbc_tool_compare_files(const char *expected, const char *actual, FILE *report);

#endif /* SUSPD_DBC_TOOL_H */
