/* SPDX-License-Identifier: MIT */
/*
 * suspctl config diff A B: what differs between two configurations, compared on their
 * effective values (conf_print_flat(): every key with its default or derived value filled in,
 * as "suspd -n --print" shows them), so a key stated in one and defaulted to the same value in
 * the other is no difference, and a changed key shows what it drags along (derived values).
 * A and B are each a file (with its drop-ins) or a folder. Thin: the loading and the effective
 * view are the shell's (conf_load.c, conf_print.c).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "shell/conf_print.h"
#include "tools/suspctl_internal.h"

struct flat_entry {
	char *key, *value, *comment;
};

struct flat {
	struct flat_entry *e;
	size_t n, cap;
	bool oom;
};

static void flat_emit(const char *key, const char *value, const char *comment, void *arg)
{
	struct flat *f = arg;
	struct flat_entry *e;

	if (f->oom)
		return;
	if (f->n == f->cap) {
		size_t cap = f->cap ? 2 * f->cap : 512;
		struct flat_entry *ne = realloc(f->e, cap * sizeof(*ne));

		if (!ne) {
			f->oom = true;
			return;
		}
		f->e = ne;
		f->cap = cap;
	}
	e = &f->e[f->n];
	e->key = strdup(key);
	e->value = strdup(value);
	e->comment = strdup(comment);
	if (!e->key || !e->value || !e->comment) {
		free(e->key);
		free(e->value);
		free(e->comment);
		f->oom = true;
		return;
	}
	f->n++;
}

static void flat_free(struct flat *f)
{
	for (size_t i = 0; i < f->n; i++) {
		free(f->e[i].key);
		free(f->e[i].value);
		free(f->e[i].comment);
	}
	free(f->e);
}

static const struct flat_entry *flat_find(const struct flat *f, const char *key)
{
	for (size_t i = 0; i < f->n; i++)
		if (strcmp(f->e[i].key, key) == 0)
			return &f->e[i];
	return NULL;
}

static int flat_load(struct suspctl_ctx *c, const char *file, struct flat *f)
{
	static struct conf_errors errs;

	memset(&errs, 0, sizeof(errs));
	if (conf_print_flat(file, flat_emit, f, &errs) < 0) {
		fprintf(c->err, "%s", errs.text);
		fprintf(c->err, "suspctl: config diff: %s has %u error%s\n", file, errs.count,
			errs.count == 1 ? "" : "s");
		return 1;
	}
	if (f->oom) {
		fprintf(c->err, "suspctl: config diff: out of memory\n");
		return 1;
	}
	return 0;
}

static void diff_line(struct suspctl_ctx *c, char tag, const struct flat_entry *a,
		      const struct flat_entry *b, bool *first)
{
	const struct flat_entry *k = a ? a : b;

	if (c->json) {
		fprintf(c->out, "%s{", *first ? "" : ",");
		suspctl_json_str(c->out, "key", k->key, false);
		suspctl_json_str(c->out, "a", a ? a->value : "", false);
		suspctl_json_str(c->out, "a_origin", a ? a->comment : "", false);
		suspctl_json_str(c->out, "b", b ? b->value : "", false);
		suspctl_json_str(c->out, "b_origin", b ? b->comment : "", true);
		fputc('}', c->out);
	} else if (tag == '~') {
		fprintf(c->out, "~ %s = %s -> %s\n    A: %s\n    B: %s\n", k->key, a->value,
			b->value, a->comment, b->comment);
	} else {
		fprintf(c->out, "%c %s = %s  # %s\n", tag, k->key, k->value, k->comment);
	}
	*first = false;
}

static int config_diff(struct suspctl_ctx *c, const char *fa, const char *fb)
{
	struct flat a = { 0 }, b = { 0 };
	bool first = true;
	size_t n = 0;
	int r;

	r = flat_load(c, fa, &a);
	if (r == 0)
		r = flat_load(c, fb, &b);
	if (r)
		goto out;
	if (c->json)
		fprintf(c->out, "{\"a\":\"%s\",\"b\":\"%s\",\"differences\":[", fa, fb);
	else
		fprintf(c->out, "--- A %s\n+++ B %s\n", fa, fb);
	for (size_t i = 0; i < a.n; i++) {
		const struct flat_entry *o = flat_find(&b, a.e[i].key);

		if (!o)
			diff_line(c, '-', &a.e[i], NULL, &first), n++;
		else if (strcmp(o->value, a.e[i].value) != 0)
			diff_line(c, '~', &a.e[i], o, &first), n++;
	}
	for (size_t i = 0; i < b.n; i++)
		if (!flat_find(&a, b.e[i].key))
			diff_line(c, '+', NULL, &b.e[i], &first), n++;
	if (c->json)
		fprintf(c->out, "],\"count\":%zu}\n", n);
	else
		fprintf(c->out, "%zu difference%s\n", n, n == 1 ? "" : "s");
	r = suspctl_finish(c);
out:
	flat_free(&a);
	flat_free(&b);
	return r;
}

/* Two positionals after "diff", so not suspctl_parse_opts()'s one; --help, --version and
 * --json as everywhere else (the help and the version through it). */
int suspctl_cmd_config(struct suspctl_ctx *c, int argc, char **argv)
{
	const char *pos[3];
	int np = 0;

	for (int i = 1; i < argc; i++) {
		const char *a = argv[i];

		if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0 ||
		    strcmp(a, "--version") == 0) {
			char *shown[] = { argv[0], argv[i] };

			return suspctl_parse_opts(c, 2, shown, NULL, 0);
		}
		if (strcmp(a, "--json") == 0) {
			c->json = true;
			continue;
		}
		if (a[0] == '-' && a[1])
			return suspctl_usage_error(c, "unknown option '%s'", a);
		if (np == 3)
			return suspctl_usage_error(c, "unexpected argument '%s'", a);
		pos[np++] = a;
	}
	if (np < 1 || strcmp(pos[0], "diff") != 0)
		return suspctl_usage_error(c, "the only subcommand is 'diff A B'");
	if (np != 3)
		return suspctl_usage_error(c, "diff needs two configurations: diff A B");
	return config_diff(c, pos[1], pos[2]);
}
