/* SPDX-License-Identifier: MIT */
/*
 * dbc_tool_compare.c: suspd-dbc compare EXPECTED ACTUAL: compares two JSON-lines decodes by
 * the rules of dbc-expected/README.md (t within 1e-6, id/ext equal, msg and the signal map
 * equal with numbers within 1e-9 relative or absolute, "nan"/"inf"/"-inf" as IEEE values, an
 * expected error matched by any error, "unknown id" also by msg null). Reads only the flat
 * objects that decode writes; nothing else of JSON.
 */
#include "tools/dbc_tool_compare.h"

#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "tools/dbc_tool_read.h"

#define CMP_MAX_SIGNALS 512

struct cmp_sig {
	char name[128];
	double v;
};

struct cmp_line {
	double t, id;
	bool ext, has_t, has_id, has_ext;
	bool msg_null;
	char msg[128];
	bool signals_null;
	bool has_error;
	char error[160];
	size_t n;
	struct cmp_sig sig[CMP_MAX_SIGNALS];
};

struct cmp_parser {
	const char *p, *end;
};

static void cmp_ws(struct cmp_parser *ps)
{
	while (ps->p < ps->end && (*ps->p == ' ' || *ps->p == '\t' || *ps->p == '\r'))
		ps->p++;
}

static bool cmp_lit(struct cmp_parser *ps, const char *lit)
{
	size_t n = strlen(lit);

	cmp_ws(ps);
	if ((size_t)(ps->end - ps->p) >= n && memcmp(ps->p, lit, n) == 0) {
		ps->p += n;
		return true;
	}
	return false;
}

/* A string into out (truncated); escapes are kept as the escaped byte. */
static bool cmp_string(struct cmp_parser *ps, char *out, size_t cap)
{
	size_t n = 0;

	cmp_ws(ps);
	if (ps->p >= ps->end || *ps->p != '"')
		return false;
	for (ps->p++; ps->p < ps->end && *ps->p != '"'; ps->p++) {
		if (*ps->p == '\\' && ps->p + 1 < ps->end)
			ps->p++;
		if (n + 1 < cap)
			out[n++] = *ps->p;
	}
	if (ps->p >= ps->end)
		return false;
	ps->p++;
	out[n] = '\0';
	return true;
}

/* A number, NaN/Infinity literals, or the strings "nan", "inf", "-inf". */
static bool cmp_number(struct cmp_parser *ps, double *ret)
{
	char buf[64], *end;

	cmp_ws(ps);
	if (ps->p < ps->end && *ps->p == '"') {
		if (!cmp_string(ps, buf, sizeof(buf)))
			return false;
		if (strcmp(buf, "nan") == 0)
			*ret = NAN;
		else if (strcmp(buf, "inf") == 0)
			*ret = INFINITY;
		else if (strcmp(buf, "-inf") == 0)
			*ret = -INFINITY;
		else
			return false;
		return true;
	}
	if (cmp_lit(ps, "NaN")) {
		*ret = NAN;
		return true;
	}
	if (cmp_lit(ps, "Infinity")) {
		*ret = INFINITY;
		return true;
	}
	if (cmp_lit(ps, "-Infinity")) {
		*ret = -INFINITY;
		return true;
	}
	size_t n = 0;
	while (ps->p + n < ps->end && n + 1 < sizeof(buf) && strchr("+-.0123456789eE", ps->p[n]))
		n++;
	if (!n)
		return false;
	memcpy(buf, ps->p, n);
	buf[n] = '\0';
	*ret = strtod(buf, &end);
	if (end != buf + n)
		return false;
	ps->p += n;
	return true;
}

static bool cmp_signals(struct cmp_parser *ps, struct cmp_line *l)
{
	if (cmp_lit(ps, "null")) {
		l->signals_null = true;
		return true;
	}
	if (!cmp_lit(ps, "{"))
		return false;
	if (cmp_lit(ps, "}"))
		return true;
	do {
		if (l->n == CMP_MAX_SIGNALS)
			return false;
		struct cmp_sig *s = &l->sig[l->n++];
		if (!cmp_string(ps, s->name, sizeof(s->name)) || !cmp_lit(ps, ":") ||
		    !cmp_number(ps, &s->v))
			return false;
	} while (cmp_lit(ps, ","));
	return cmp_lit(ps, "}");
}

static bool cmp_parse(const char *line, size_t n, struct cmp_line *l)
{
	struct cmp_parser ps = { line, line + n };
	char key[32], skip[160];

	memset(l, 0, offsetof(struct cmp_line, sig));
	if (!cmp_lit(&ps, "{"))
		return false;
	do {
		if (!cmp_string(&ps, key, sizeof(key)) || !cmp_lit(&ps, ":"))
			return false;
		bool ok = true;
		if (strcmp(key, "t") == 0) {
			ok = cmp_number(&ps, &l->t);
			l->has_t = true;
		} else if (strcmp(key, "id") == 0) {
			ok = cmp_number(&ps, &l->id);
			l->has_id = true;
		} else if (strcmp(key, "ext") == 0) {
			l->has_ext = true;
			l->ext = cmp_lit(&ps, "true");
			ok = l->ext || cmp_lit(&ps, "false");
		} else if (strcmp(key, "msg") == 0) {
			l->msg_null = cmp_lit(&ps, "null");
			ok = l->msg_null || cmp_string(&ps, l->msg, sizeof(l->msg));
		} else if (strcmp(key, "signals") == 0) {
			ok = cmp_signals(&ps, l);
		} else if (strcmp(key, "error") == 0) {
			l->has_error = true;
			ok = cmp_string(&ps, l->error, sizeof(l->error));
		} else {
			double d;

			ok = cmp_string(&ps, skip, sizeof(skip)) || cmp_number(&ps, &d) ||
			     cmp_lit(&ps, "null") || cmp_lit(&ps, "true") || cmp_lit(&ps, "false");
		}
		if (!ok)
			return false;
	} while (cmp_lit(&ps, ","));
	return cmp_lit(&ps, "}");
}

static bool cmp_num_eq(double a, double b)
{
	if (isnan(a) || isnan(b))
		return isnan(a) && isnan(b);
	if (isinf(a) || isinf(b))
		return a == b;
	double m = fmax(fabs(a), fabs(b));
	return fabs(a - b) <= fmax(1e-9 * m, 1e-9);
}

/* NULL when the lines match, else what differs (in why). */
static const char *cmp_lines(const struct cmp_line *e, const struct cmp_line *a, char *why,
			     size_t cap)
{
	if (!e->has_t || !a->has_t || fabs(e->t - a->t) > 1e-6)
		return "t differs";
	if (e->id != a->id || e->ext != a->ext)
		return "id or ext differs";
	if (e->has_error) {
		if (a->has_error)
			return NULL;
		if (strcmp(e->error, "unknown id") == 0 && a->msg_null)
			return NULL;
		return "expected an error";
	}
	if (a->has_error) {
		snprintf(why, cap, "unexpected error \"%s\"", a->error);
		return why;
	}
	if (e->msg_null != a->msg_null || strcmp(e->msg, a->msg) != 0)
		return "msg differs";
	if (e->n != a->n || e->signals_null != a->signals_null) {
		snprintf(why, cap, "%zu signals expected, %zu found", e->n, a->n);
		return why;
	}
	for (size_t i = 0; i < e->n; i++) {
		const struct cmp_sig *f = NULL;

		for (size_t j = 0; j < a->n && !f; j++)
			if (strcmp(e->sig[i].name, a->sig[j].name) == 0)
				f = &a->sig[j];
		if (!f) {
			snprintf(why, cap, "signal '%s' missing", e->sig[i].name);
			return why;
		}
		if (!cmp_num_eq(e->sig[i].v, f->v)) {
			snprintf(why, cap, "signal '%s': expected %.17g, found %.17g",
				 e->sig[i].name, e->sig[i].v, f->v);
			return why;
		}
	}
	return NULL;
}

static char *cmp_next_line(char **cur, char *end, size_t *ret_n)
{
	char *p = *cur, *nl;

	if (p >= end)
		return NULL;
	nl = memchr(p, '\n', (size_t)(end - p));
	*ret_n = nl ? (size_t)(nl - p) : (size_t)(end - p);
	*cur = nl ? nl + 1 : end;
	return p;
}

long dbc_tool_compare_files(const char *expected, const char *actual, FILE *report)
{
	char *eb = NULL, *ab = NULL, *ep, *ap;
	size_t elen, alen, lineno = 0;
	struct cmp_line *e = malloc(sizeof(*e)), *a = malloc(sizeof(*a));
	long bad = -1;

	if (!e || !a || dbc_tool_read_file(expected, &eb, &elen) < 0 ||
	    dbc_tool_read_file(actual, &ab, &alen) < 0) {
		fprintf(report, "compare: cannot read '%s' or '%s'\n", expected, actual);
		goto out_free;
	}
	bad = 0;
	ep = eb;
	ap = ab;
	for (;;) {
		size_t en = 0, an = 0;
		char *el = cmp_next_line(&ep, eb + elen, &en);
		char *al = cmp_next_line(&ap, ab + alen, &an);
		char why[256];
		const char *diff;

		if (!el && !al)
			break;
		lineno++;
		if (!el || !al) {
			fprintf(report, "%s:%zu: %s has more lines\n", actual, lineno,
				el ? expected : actual);
			bad++;
			break;
		}
		if (!cmp_parse(el, en, e)) {
			fprintf(report, "%s:%zu: cannot parse expected line\n", expected, lineno);
			bad++;
			continue;
		}
		if (!cmp_parse(al, an, a)) {
			fprintf(report, "%s:%zu: cannot parse actual line\n", actual, lineno);
			bad++;
			continue;
		}
		diff = cmp_lines(e, a, why, sizeof(why));
		if (diff) {
			fprintf(report, "%s:%zu: %s\n", actual, lineno, diff);
			bad++;
		}
	}
out_free:
	free(eb);
	free(ab);
	free(e);
	free(a);
	return bad;
}
