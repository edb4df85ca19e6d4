/* SPDX-License-Identifier: MIT */
/*
 * dbc_tool_list.c: suspd-dbc list (see dbc_tool_list.h). The text form keeps one line a
 * message and one a signal as before, and adds indented lines for comments, receivers and
 * value tables; the JSON form has every field under a key that names its unit. Strings are
 * written through dbc_tool_json_str (cp1252 bytes of old files become UTF-8).
 */
#include "tools/dbc_tool_list.h"

#include <stdlib.h>
#include <string.h>

#include "dbc/dbc.h"
#include "tools/dbc_tool_load.h"
#include "tools/dbc_tool_decode.h"
#include "tools/dbc_tool_fmt.h"

/* s as a JSON string to f. */
static int list_json_str(FILE *f, const char *s)
{
	char *q = malloc(3 * strlen(s) + 3);

	if (!q)
		return -1;
	q[dbc_tool_json_str(q, s)] = '\0';
	fputs(q, f);
	free(q);
	return 0;
}

static void list_num(FILE *f, double v)
{
	char num[40];

	num[dbc_tool_fmt_double(num, v)] = '\0';
	fputs(num, f);
}

static const char *list_type(const struct dbc_signal *s)
{
	switch (s->value_type) {
	case DBC_VALUE_FLOAT:
		return "float";
	case DBC_VALUE_DOUBLE:
		return "double";
	default:
		return "int";
	}
}

static const char *list_mux_text(const struct dbc_signal *s, char *buf, size_t n)
{
	switch (s->mux_role) {
	case DBC_MUX_NONE:
		return "";
	case DBC_MUX_SWITCH:
		return " switch";
	case DBC_MUX_MULTIPLEXED:
	case DBC_MUX_MULTIPLEXED_SWITCH:
		if (!s->mux_switch)
			return " multiplexed (no switch)";
		snprintf(buf, n, " when %s in %lld..%lld%s%s", s->mux_switch->name,
			 s->n_mux_ranges ? (long long)s->mux_ranges[0].lo : 0LL,
			 s->n_mux_ranges ? (long long)s->mux_ranges[0].hi : 0LL,
			 s->n_mux_ranges > 1 ? ",..." : "",
			 s->mux_role == DBC_MUX_MULTIPLEXED_SWITCH ? ", switch" : "");
		return buf;
	}
	return "";
}

/* "    comment: TEXT" with the text on one line (new lines as spaces). */
static void list_comment(FILE *f, const char *indent, const char *c)
{
	if (!c)
		return;
	fprintf(f, "%scomment: ", indent);
	for (; *c; c++)
		fputc(*c == '\n' || *c == '\r' ? ' ' : *c, f);
	fputc('\n', f);
}

static int list_text_signal(FILE *out, const struct dbc_signal *s)
{
	char mux[160], num[4][40], *unit = malloc(3 * strlen(s->unit) + 3);
	const double v[4] = { s->factor, s->offset, s->min, s->max };

	if (!unit)
		return -1;
	for (int k = 0; k < 4; k++)
		num[k][dbc_tool_fmt_double(num[k], v[k])] = '\0';
	unit[dbc_tool_json_str(unit, s->unit)] = '\0';
	fprintf(out, "  %-32s %u|%u@%d%c %s (%s, %s) [%s|%s] %s%s\n", s->name, s->start_bit,
		s->length_bits, s->byte_order == DBC_ORDER_INTEL, s->is_signed ? '-' : '+',
		list_type(s), num[0], num[1], num[2], num[3], unit,
		list_mux_text(s, mux, sizeof(mux)));
	free(unit);
	if (s->n_receivers) {
		fputs("      receivers:", out);
		for (uint32_t k = 0; k < s->n_receivers; k++)
			fprintf(out, " %s", s->receivers[k]);
		fputc('\n', out);
	}
	if (s->n_values) {
		fputs("      values:", out);
		for (uint32_t k = 0; k < s->n_values; k++)
			fprintf(out, "%s %lld \"%s\"", k ? "," : "", (long long)s->values[k].raw,
				s->values[k].text);
		fputc('\n', out);
	}
	list_comment(out, "      ", s->comment);
	return 0;
}

static int list_text(const struct dbc_db *db, FILE *out)
{
	for (size_t i = 0; i < dbc_message_count(db); i++) {
		const struct dbc_message *m = dbc_message_at(db, i);

		fprintf(out, "%s 0x%0*x %s: %u bytes%s, cycle %u ms, from %s\n",
			m->extended ? "ext" : "std", m->extended ? 8 : 3, m->id, m->name, m->length,
			m->fd ? " FD" : "", m->cycle_time_ms,
			m->transmitter[0] ? m->transmitter : "-");
		if (m->n_senders) {
			fputs("    senders:", out);
			for (uint32_t k = 0; k < m->n_senders; k++)
				fprintf(out, " %s", m->senders[k]);
			fputc('\n', out);
		}
		list_comment(out, "    ", m->comment);
		for (uint32_t j = 0; j < m->n_signals; j++)
			if (list_text_signal(out, &m->signals[j]) < 0)
				return -1;
	}
	return 0;
}

static int list_json_strs(FILE *f, const char *key, const char *const *v, uint32_t n)
{
	fprintf(f, ", \"%s\": [", key);
	for (uint32_t k = 0; k < n; k++) {
		if (k)
			fputs(", ", f);
		if (list_json_str(f, v[k]) < 0)
			return -1;
	}
	fputc(']', f);
	return 0;
}

static int list_json_comment(FILE *f, const char *c)
{
	fputs(", \"comment\": ", f);
	if (!c) {
		fputs("null", f);
		return 0;
	}
	return list_json_str(f, c);
}

static int list_json_signal(FILE *f, const struct dbc_signal *s)
{
	int rc = 0;

	fputs("{\"name\": ", f);
	rc |= list_json_str(f, s->name);
	fprintf(f,
		", \"start_bit\": %u, \"length_bits\": %u, \"byte_order\": \"%s\", "
		"\"signed\": %s, \"type\": \"%s\", \"factor\": ",
		s->start_bit, s->length_bits,
		s->byte_order == DBC_ORDER_INTEL ? "intel" : "motorola",
		s->is_signed ? "true" : "false", list_type(s));
	list_num(f, s->factor);
	fputs(", \"offset\": ", f);
	list_num(f, s->offset);
	if (s->min < s->max) {
		fputs(", \"min\": ", f);
		list_num(f, s->min);
		fputs(", \"max\": ", f);
		list_num(f, s->max);
	} else {
		fputs(", \"min\": null, \"max\": null", f);
	}
	fputs(", \"unit\": ", f);
	rc |= list_json_str(f, s->unit);
	fprintf(f, ", \"mux\": \"%s\"",
		s->mux_role == DBC_MUX_SWITCH		    ? "switch"
		: s->mux_role == DBC_MUX_MULTIPLEXED	    ? "multiplexed"
		: s->mux_role == DBC_MUX_MULTIPLEXED_SWITCH ? "multiplexed switch"
							    : "none");
	if (s->mux_switch) {
		fputs(", \"mux_switch\": ", f);
		rc |= list_json_str(f, s->mux_switch->name);
		fputs(", \"mux_values\": [", f);
		for (uint32_t k = 0; k < s->n_mux_ranges; k++)
			fprintf(f, "%s[%lld, %lld]", k ? ", " : "", (long long)s->mux_ranges[k].lo,
				(long long)s->mux_ranges[k].hi);
		fputc(']', f);
	}
	rc |= list_json_strs(f, "receivers", s->receivers, s->n_receivers);
	fputs(", \"values\": {", f);
	for (uint32_t k = 0; k < s->n_values; k++) {
		fprintf(f, "%s\"%lld\": ", k ? ", " : "", (long long)s->values[k].raw);
		rc |= list_json_str(f, s->values[k].text);
	}
	fputc('}', f);
	rc |= list_json_comment(f, s->comment);
	fputc('}', f);
	return rc;
}

static int list_json(const struct dbc_db *db, FILE *f)
{
	int rc = 0;

	fputs("{\"version\": ", f);
	rc |= list_json_str(f, dbc_version(db));
	fputs(", \"nodes\": [", f);
	for (size_t i = 0; i < dbc_node_count(db); i++) {
		if (i)
			fputs(", ", f);
		rc |= list_json_str(f, dbc_node_at(db, i));
	}
	fputs("], \"messages\": [", f);
	for (size_t i = 0; i < dbc_message_count(db) && !rc; i++) {
		const struct dbc_message *m = dbc_message_at(db, i);

		fprintf(f, "%s\n{\"id\": %u, \"ext\": %s, \"name\": ", i ? "," : "", m->id,
			m->extended ? "true" : "false");
		rc |= list_json_str(f, m->name);
		fprintf(f,
			", \"length_bytes\": %u, \"fd\": %s, \"cycle_time_ms\": %u, \"sender\": ",
			m->length, m->fd ? "true" : "false", m->cycle_time_ms);
		rc |= list_json_str(f, m->transmitter);
		rc |= list_json_strs(f, "senders", m->senders, m->n_senders);
		rc |= list_json_comment(f, m->comment);
		fputs(", \"signals\": [", f);
		for (uint32_t j = 0; j < m->n_signals; j++) {
			if (j)
				fputs(", ", f);
			rc |= list_json_signal(f, &m->signals[j]);
		}
		fputs("]}", f);
	}
	fputs("]}\n", f);
	return rc;
}

int dbc_tool_list(const char *path, bool strict, bool json, FILE *out, FILE *err)
{
	struct dbc_db *db = dbc_tool_load(path, strict, false, err, NULL);
	int rc;

	if (!db)
		return 1;
	rc = json ? list_json(db, out) : list_text(db, out);
	dbc_free(db);
	if (rc < 0) {
		fprintf(err, "suspd-dbc: out of memory\n");
		return 1;
	}
	return 0;
}
