/* SPDX-License-Identifier: MIT */
/*
 * Line and token splitting for the simulator's text files. Knows no keys; the only I/O is
 * sim_kv_read_file, through the shell's one whole-file reader (file_read_all). Never logs:
 * errors go back in struct sim_err.
 */
#include "sim/sim_kv.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "shell/file.h"

void sim_kv_iter_init(struct sim_kv_iter *it, const char *text)
{
	it->pos = text;
	it->lineno = 0;
}

int sim_kv_fail(struct sim_err *err, int lineno, const char *fmt, ...)
{
	va_list ap;

	if (err) {
		err->line = lineno;
		va_start(ap, fmt);
		vsnprintf(err->msg, sizeof(err->msg), fmt, ap);
		va_end(ap);
	}
	return -EINVAL;
}

static bool is_blank(char c)
{
	return c == ' ' || c == '\t' || c == '\r';
}

/* Split l->buf in place; '=' is always a token of its own. */
static int tokenise(struct sim_kv_line *l, struct sim_err *err)
{
	static char eq[] = "=";
	char *p = l->buf;

	l->n = 0;
	while (*p) {
		while (is_blank(*p))
			p++;
		if (!*p)
			break;
		if (l->n == SIM_KV_TOK_MAX)
			return sim_kv_fail(err, l->lineno, "more than %d tokens", SIM_KV_TOK_MAX);
		if (*p == '=') {
			l->tok[l->n++] = eq;
			*p++ = '\0';
			continue;
		}
		l->tok[l->n++] = p;
		while (*p && !is_blank(*p) && *p != '=')
			p++;
		if (*p == '=') {
			/* Shift nothing: terminate here and emit '=' on the next round. */
			if (l->n == SIM_KV_TOK_MAX)
				return sim_kv_fail(err, l->lineno, "more than %d tokens",
						   SIM_KV_TOK_MAX);
			*p++ = '\0';
			l->tok[l->n++] = eq;
		} else if (*p) {
			*p++ = '\0';
		}
	}
	return 0;
}

int sim_kv_next(struct sim_kv_iter *it, struct sim_kv_line *ret, struct sim_err *err)
{
	while (it->pos && *it->pos) {
		const char *end = strchr(it->pos, '\n');
		size_t len = end ? (size_t)(end - it->pos) : strlen(it->pos);
		char *hash;
		int rc;

		it->lineno++;
		ret->lineno = it->lineno;
		if (len >= SIM_KV_LINE_MAX)
			return sim_kv_fail(err, it->lineno, "line longer than %d characters",
					   SIM_KV_LINE_MAX - 1);
		memcpy(ret->buf, it->pos, len);
		ret->buf[len] = '\0';
		it->pos = end ? end + 1 : it->pos + len;
		hash = strchr(ret->buf, '#');
		if (hash)
			*hash = '\0';
		rc = tokenise(ret, err);
		if (rc < 0)
			return rc;
		if (ret->n > 0)
			return 1;
	}
	return 0;
}

bool sim_kv_is_setting(const struct sim_kv_line *l)
{
	return l->n == 3 && strcmp(l->tok[1], "=") == 0;
}

int sim_kv_parse_double(const char *s, double lo, double hi, const char *what, int lineno,
			struct sim_err *err, double *ret)
{
	char *end;
	double v;

	errno = 0;
	v = strtod(s, &end);
	if (end == s || *end != '\0' || errno == ERANGE || !isfinite(v))
		return sim_kv_fail(err, lineno, "'%s': '%s' is not a number", what, s);
	if (v < lo || v > hi)
		return sim_kv_fail(err, lineno, "'%s': %g out of range [%g, %g]", what, v, lo, hi);
	*ret = v;
	return 0;
}

int sim_kv_read_file(const char *path, char **ret)
{
	size_t len;

	return file_read_all(path, SIM_KV_FILE_MAX, ret, &len);
}
