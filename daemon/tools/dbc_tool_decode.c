/* SPDX-License-Identifier: MIT */
/*
 * dbc_tool_decode.c: suspd-dbc decode: reads candump -L or plain candump lines (classic and
 * FD, 11- and 29-bit ids), keeps the frames the id:mask filters and message names let
 * through, decodes each with the DBC engine and writes one JSON line per frame in the format
 * of dbc-expected/README.md (value names as strings with --choices) or one human line with
 * value names and units. Buffered in and out; no allocation per frame.
 */
#include "tools/dbc_tool_decode.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "tools/candump.h"
#include "tools/dbc_tool_fmt.h"

void dbc_tool_out_flush(struct dbc_tool_out *o)
{
	if (o->n)
		fwrite(o->buf, 1, o->n, o->f);
	o->n = 0;
}

static inline void dbc_tool_put(struct dbc_tool_out *o, const char *s, size_t n)
{
	if (o->n + n > sizeof(o->buf))
		dbc_tool_out_flush(o);
	if (n > sizeof(o->buf)) {
		fwrite(s, 1, n, o->f);
		return;
	}
	memcpy(o->buf + o->n, s, n);
	o->n += n;
}

#define DBC_TOOL_PUTS(o, lit) dbc_tool_put((o), (lit), sizeof(lit) - 1)

/* cp1252 bytes 0x80..0x9f as Unicode; others are Latin-1. */
static const uint16_t dbc_tool_cp1252[32] = {
	0x20ac, 0xfffd, 0x201a, 0x0192, 0x201e, 0x2026, 0x2020, 0x2021, 0x02c6, 0x2030, 0x0160,
	0x2039, 0x0152, 0xfffd, 0x017d, 0xfffd, 0xfffd, 0x2018, 0x2019, 0x201c, 0x201d, 0x2022,
	0x2013, 0x2014, 0x02dc, 0x2122, 0x0161, 0x203a, 0x0153, 0xfffd, 0x017e, 0x0178,
};

/* Length of a valid UTF-8 sequence at p, 0 if not valid. */
static size_t dbc_tool_utf8_len(const unsigned char *p, const unsigned char *end)
{
	size_t n = p[0] >= 0xf0 && p[0] < 0xf5 ? 4 : p[0] >= 0xe0 ? 3 : p[0] >= 0xc2 ? 2 : 0;

	if (!n || (size_t)(end - p) < n)
		return 0;
	for (size_t i = 1; i < n; i++)
		if ((p[i] & 0xc0) != 0x80)
			return 0;
	return n;
}

/* Writes s as a JSON string (escapes; cp1252 bytes turned into UTF-8) to dst, which has
 * room for 3 * strlen(s) + 2 bytes. Returns the length. */
size_t dbc_tool_json_str(char *dst, const char *s)
{
	const unsigned char *p = (const unsigned char *)s, *end = p + strlen(s);
	size_t n = 0;

	dst[n++] = '"';
	while (p < end) {
		if (*p >= 0x20 && *p < 0x80 && *p != '"' && *p != '\\') {
			dst[n++] = (char)*p++;
		} else if (*p == '"' || *p == '\\') {
			dst[n++] = '\\';
			dst[n++] = (char)*p++;
		} else if (*p < 0x20) {
			dst[n++] = ' '; /* DBC names and units carry no control characters */
			p++;
		} else {
			size_t k = dbc_tool_utf8_len(p, end);

			if (k) {
				memcpy(dst + n, p, k);
				n += k;
				p += k;
				continue;
			}
			unsigned cp = *p < 0xa0 ? dbc_tool_cp1252[*p - 0x80] : *p;
			if (cp < 0x800) {
				dst[n++] = (char)(0xc0 | cp >> 6);
			} else {
				dst[n++] = (char)(0xe0 | cp >> 12);
				dst[n++] = (char)(0x80 | ((cp >> 6) & 0x3f));
			}
			dst[n++] = (char)(0x80 | (cp & 0x3f));
			p++;
		}
	}
	dst[n++] = '"';
	return n;
}

int dbc_tool_names_init(struct dbc_tool_names *nm, const struct dbc_db *db)
{
	size_t nmsg = dbc_message_count(db), nsig = dbc_signal_count(db), size = 0, at = 0;

	memset(nm, 0, sizeof(*nm));
	nm->db = db;
	for (size_t i = 0; i < nmsg; i++) {
		const struct dbc_message *m = dbc_message_at(db, i);

		size += 3 * strlen(m->name) + 40;
		for (uint32_t j = 0; j < m->n_signals; j++)
			size += 3 * strlen(m->signals[j].name) + 8;
		if (m->n_signals > nm->cap)
			nm->cap = m->n_signals;
	}
	nm->text = malloc(size + 1);
	nm->msg_off = calloc(nmsg + 1, sizeof(*nm->msg_off));
	nm->first_sig = calloc(nmsg + 1, sizeof(*nm->first_sig));
	nm->sig_off = calloc(nsig + 1, sizeof(*nm->sig_off));
	nm->vals = calloc(nm->cap ? nm->cap : 1, sizeof(*nm->vals));
	if (!nm->text || !nm->msg_off || !nm->first_sig || !nm->sig_off || !nm->vals) {
		dbc_tool_names_free(nm);
		return -ENOMEM;
	}
	/* All message names, then all signal keys: each entry ends where the next begins. */
	for (size_t i = 0; i < nmsg; i++) {
		nm->msg_off[i] = at;
		at += dbc_tool_json_str(nm->text + at, dbc_message_at(db, i)->name);
	}
	nm->msg_off[nmsg] = at;
	size_t g = 0;
	for (size_t i = 0; i < nmsg; i++) {
		const struct dbc_message *m = dbc_message_at(db, i);

		nm->first_sig[i] = g;
		for (uint32_t j = 0; j < m->n_signals; j++, g++) {
			nm->sig_off[g] = at;
			at += dbc_tool_json_str(nm->text + at, m->signals[j].name);
			nm->text[at++] = ':';
			nm->text[at++] = ' ';
		}
	}
	nm->first_sig[nmsg] = g;
	nm->sig_off[g] = at;
	return 0;
}

void dbc_tool_names_free(struct dbc_tool_names *nm)
{
	free(nm->text);
	free(nm->msg_off);
	free(nm->first_sig);
	free(nm->sig_off);
	free(nm->vals);
	memset(nm, 0, sizeof(*nm));
}

static void dbc_tool_put_head(struct dbc_tool_out *o, const struct dbc_tool_names *nm,
			      const struct candump_frame *fr, size_t mi)
{
	char num[24];

	const char *ts = fr->ts;
	size_t n = fr->ts_len, digits = strspn(ts ? ts : "", "0123456789");

	DBC_TOOL_PUTS(o, "{\"t\": ");
	/* plain candump without -t has no time; -td/-tz times have leading zeros ("000.010"),
	 * which JSON numbers may not; anything else (-tA dates) is kept as a string */
	while (n > 1 && digits > 1 && ts[0] == '0') {
		ts++;
		n--;
		digits--;
	}
	if (!n) {
		DBC_TOOL_PUTS(o, "null");
	} else if (digits &&
		   (digits == n || (ts[digits] == '.' && digits + 1 < n &&
				    strspn(ts + digits + 1, "0123456789") == n - digits - 1))) {
		dbc_tool_put(o, ts, n);
	} else {
		char text[65], q[3 * 64 + 3];

		if (n > 64)
			n = 64;
		memcpy(text, ts, n);
		text[n] = '\0';
		dbc_tool_put(o, q, dbc_tool_json_str(q, text));
	}
	DBC_TOOL_PUTS(o, ", \"id\": ");
	dbc_tool_put(o, num, dbc_tool_fmt_uint(num, fr->id));
	if (fr->extended)
		DBC_TOOL_PUTS(o, ", \"ext\": true, \"msg\": ");
	else
		DBC_TOOL_PUTS(o, ", \"ext\": false, \"msg\": ");
	if (mi != SIZE_MAX)
		dbc_tool_put(o, nm->text + nm->msg_off[mi], nm->msg_off[mi + 1] - nm->msg_off[mi]);
	else
		DBC_TOOL_PUTS(o, "null");
}

/* s as a quoted JSON string. */
static void dbc_tool_put_json_str(struct dbc_tool_out *o, const char *s)
{
	size_t n = strlen(s);

	if (3 * n + 2 > sizeof(o->buf)) {
		DBC_TOOL_PUTS(o, "\"\"");
		return;
	}
	if (o->n + 3 * n + 2 > sizeof(o->buf))
		dbc_tool_out_flush(o);
	o->n += dbc_tool_json_str(o->buf + o->n, s);
}

static void dbc_tool_put_error(struct dbc_tool_out *o, const char *why)
{
	DBC_TOOL_PUTS(o, ", \"signals\": null, \"error\": \"");
	dbc_tool_put(o, why, strlen(why));
	DBC_TOOL_PUTS(o, "\"}\n");
}

/* The message of a frame that can carry one; *ret_mi its index, SIZE_MAX when none. */
static const struct dbc_message *dbc_tool_frame_msg(const struct dbc_tool_names *nm,
						    const struct candump_frame *fr, size_t *ret_mi)
{
	const struct dbc_message *m = NULL;

	if (!fr->remote && !fr->error_frame)
		m = dbc_message_find(nm->db, fr->id, fr->extended);
	*ret_mi = m ? (size_t)(m - dbc_message_at(nm->db, 0)) : SIZE_MAX;
	return m;
}

/* Why a frame does not decode (NULL: it decodes; *ret_n values in nm->vals). */
static const char *dbc_tool_decode_why(const struct dbc_tool_names *nm,
				       const struct candump_frame *fr, const struct dbc_message *m,
				       size_t *ret_n)
{
	*ret_n = 0;
	if (fr->error_frame)
		return "error frame";
	if (fr->remote)
		return "remote frame";
	if (!m)
		return "unknown id";
	switch (dbc_decode_frame(m, fr->data, fr->len, nm->vals, nm->cap, ret_n)) {
	case 0:
		return NULL;
	case -EMSGSIZE:
		return "frame shorter than the message length";
	case -ERANGE:
		return "signals lie outside the message length";
	case -ENOENT:
		return "multiplexer value selects no signal";
	default:
		return "decode failed";
	}
}

/* The VAL_ name of a decoded integer value, NULL when it has none. */
static const char *dbc_tool_choice(const struct dbc_value *v)
{
	const struct dbc_signal *s = v->signal;

	if (!s->n_values || s->value_type != DBC_VALUE_INT)
		return NULL;
	return dbc_value_text(s, v->raw.s);
}

static void dbc_tool_json_frame(struct dbc_tool_out *o, const struct dbc_tool_names *nm,
				const struct candump_frame *fr, bool choices)
{
	size_t n = 0, mi;
	const struct dbc_message *m = dbc_tool_frame_msg(nm, fr, &mi);
	const char *why;

	dbc_tool_put_head(o, nm, fr, mi);
	why = dbc_tool_decode_why(nm, fr, m, &n);
	if (why)
		return dbc_tool_put_error(o, why);
	DBC_TOOL_PUTS(o, ", \"signals\": {");
	for (size_t i = 0; i < n; i++) {
		size_t g = nm->first_sig[mi] + nm->vals[i].signal->index;
		const char *name = choices ? dbc_tool_choice(&nm->vals[i]) : NULL;
		char num[40];

		if (i)
			DBC_TOOL_PUTS(o, ", ");
		dbc_tool_put(o, nm->text + nm->sig_off[g], nm->sig_off[g + 1] - nm->sig_off[g]);
		if (name)
			dbc_tool_put_json_str(o, name);
		else
			dbc_tool_put(o, num, dbc_tool_fmt_value(num, &nm->vals[i]));
	}
	DBC_TOOL_PUTS(o, "}}\n");
}

void dbc_tool_decode_json(struct dbc_tool_out *o, const struct dbc_tool_names *nm,
			  const struct candump_frame *fr)
{
	dbc_tool_json_frame(o, nm, fr, false);
}

/* "(TIME) IFACE ID [LEN] MSG: Sig=1.5 km/h, State=safe" (no time when the line had none). */
static void dbc_tool_text_frame(struct dbc_tool_out *o, const struct dbc_tool_names *nm,
				const struct candump_frame *fr)
{
	size_t n = 0, mi;
	const struct dbc_message *m = dbc_tool_frame_msg(nm, fr, &mi);
	const char *why = dbc_tool_decode_why(nm, fr, m, &n);
	char buf[64];

	if (fr->ts_len) {
		DBC_TOOL_PUTS(o, "(");
		dbc_tool_put(o, fr->ts, fr->ts_len);
		DBC_TOOL_PUTS(o, ") ");
	}
	if (fr->ifname_len) {
		dbc_tool_put(o, fr->ifname, fr->ifname_len);
		DBC_TOOL_PUTS(o, " ");
	}
	dbc_tool_put(o, buf,
		     (size_t)snprintf(buf, sizeof(buf), "%0*X [%u] ", fr->extended ? 8 : 3, fr->id,
				      fr->len));
	if (m)
		dbc_tool_put(o, m->name, strlen(m->name));
	if (why) {
		if (m)
			DBC_TOOL_PUTS(o, ": ");
		dbc_tool_put(o, why, strlen(why));
		DBC_TOOL_PUTS(o, "\n");
		return;
	}
	DBC_TOOL_PUTS(o, ":");
	for (size_t i = 0; i < n; i++) {
		const struct dbc_value *v = &nm->vals[i];
		const char *name = dbc_tool_choice(v);

		if (i)
			DBC_TOOL_PUTS(o, ", ");
		else
			DBC_TOOL_PUTS(o, " ");
		dbc_tool_put(o, v->signal->name, strlen(v->signal->name));
		DBC_TOOL_PUTS(o, "=");
		if (name) {
			dbc_tool_put(o, name, strlen(name));
			continue;
		}
		size_t k = dbc_tool_fmt_value(buf, v);
		/* the special values are quoted for JSON; not here */
		if (buf[0] == '"')
			dbc_tool_put(o, buf + 1, k - 2);
		else
			dbc_tool_put(o, buf, k);
		if (v->signal->unit[0]) {
			DBC_TOOL_PUTS(o, " ");
			dbc_tool_put(o, v->signal->unit, strlen(v->signal->unit));
		}
	}
	DBC_TOOL_PUTS(o, "\n");
}

int dbc_tool_filter_parse(const char *text, struct dbc_tool_filter *ret)
{
	const char *sep = strpbrk(text, ":~");
	char *end;
	unsigned long id, mask;

	if (!sep || sep == text || !sep[1])
		return -EINVAL;
	errno = 0;
	id = strtoul(text, &end, 16);
	if (end != sep || errno || id > 0x1fffffffu)
		return -EINVAL;
	mask = strtoul(sep + 1, &end, 16);
	if (*end || errno || mask > 0xffffffffu || sep[1] == '-' || text[0] == '-')
		return -EINVAL;
	ret->id = (uint32_t)id | (sep - text == 8 ? 0x80000000u : 0);
	/* candump drops CAN_ERR_FLAG from the mask: error frames are not filtered by id */
	ret->mask = (uint32_t)mask & ~0x20000000u;
	ret->invert = *sep == '~';
	return 0;
}

bool dbc_tool_decode_wanted(const struct dbc_tool_decode_opts *opts, const struct candump_frame *fr,
			    const struct dbc_message *m)
{
	uint32_t key = fr->id | (fr->extended ? 0x80000000u : 0);
	bool pass = opts->n_filters == 0;

	for (size_t i = 0; i < opts->n_filters && !pass; i++) {
		const struct dbc_tool_filter *f = &opts->filter[i];
		bool match = ((key ^ f->id) & f->mask) == 0;

		pass = match != f->invert;
	}
	if (!pass || opts->n_msgs == 0)
		return pass;
	for (size_t i = 0; i < opts->n_msgs; i++)
		if (opts->msg[i] == m && m)
			return true;
	return false;
}

void dbc_tool_decode_one(struct dbc_tool_out *o, const struct dbc_tool_names *nm,
			 const struct dbc_tool_decode_opts *opts, const struct candump_frame *fr)
{
	size_t mi;
	const struct dbc_message *m = dbc_tool_frame_msg(nm, fr, &mi);

	if (!dbc_tool_decode_wanted(opts, fr, m))
		return;
	if (opts->format == DBC_TOOL_FORMAT_TEXT)
		dbc_tool_text_frame(o, nm, fr);
	else
		dbc_tool_json_frame(o, nm, fr, opts->choices);
}

int dbc_tool_decode_stream(const struct dbc_db *db, const struct dbc_tool_decode_opts *opts,
			   FILE *in, FILE *out, FILE *err)
{
	static struct dbc_tool_out o;
	static char inbuf[1 << 16];
	size_t have = 0, lineno = 0;
	struct dbc_tool_names nm;
	struct candump_frame fr;
	const char *why = "";
	int status = 0;

	if (dbc_tool_names_init(&nm, db) < 0) {
		fprintf(err, "suspd-dbc: out of memory\n");
		return 1;
	}
	o.f = out;
	o.n = 0;
	for (;;) {
		size_t got = fread(inbuf + have, 1, sizeof(inbuf) - have, in);
		size_t total = have + got, start = 0;
		bool eof = got == 0;

		for (;;) {
			char *nl = memchr(inbuf + start, '\n', total - start);
			size_t len;

			if (!nl && !(eof && start < total))
				break;
			len = nl ? (size_t)(nl - (inbuf + start)) : total - start;
			lineno++;
			if (len && candump_parse_any(inbuf + start, len, &fr, &why) == 0) {
				dbc_tool_decode_one(&o, &nm, opts, &fr);
			} else if (len) {
				dbc_tool_out_flush(&o);
				fprintf(err, "suspd-dbc: line %zu: not a candump frame: %s\n",
					lineno, why);
				status = 1;
			}
			start += len + (nl ? 1 : 0);
		}
		if (eof)
			break;
		memmove(inbuf, inbuf + start, total - start);
		have = total - start;
		if (have == sizeof(inbuf)) {
			fprintf(err, "suspd-dbc: line %zu: line too long\n", lineno + 1);
			have = 0;
			status = 1;
		}
	}
	dbc_tool_out_flush(&o);
	dbc_tool_names_free(&nm);
	if (ferror(in)) {
		fprintf(err, "suspd-dbc: read error: %s\n", strerror(errno));
		status = 1;
	}
	return status;
}
