/* SPDX-License-Identifier: MIT */
/*
 * dbc_diag.c: the diagnostics of a parse: the fatal error, the warnings (capped, the array
 * taken at once when there are many) and the words that name a token in a message. Pure: no
 * I/O, no logging; allocates only the warnings array.
 */
#include "dbc/dbc_diag.h"

#include <stdlib.h>
#include <string.h>

void dbc_diag_tok_desc(struct strbuf *b, const struct dbc_tok *t)
{
	size_t n = t->len > 40 ? 40 : t->len;

	switch (t->kind) {
	case DBC_TOK_EOF:
		strbuf_str(b, "end of file");
		return;
	case DBC_TOK_STRING:
		strbuf_str(b, "string \"");
		strbuf_mem(b, t->p, n);
		strbuf_str(b, t->len > n ? "...\"" : "\"");
		return;
	case DBC_TOK_BAD:
		if (t->p[0] == '"') {
			strbuf_str(b, "an unterminated string");
			return;
		}
		strbuf_str(b, "byte ");
		strbuf_hex(b, (unsigned char)t->p[0]);
		return;
	case DBC_TOK_IDENT:
	case DBC_TOK_NUMBER:
	case DBC_TOK_PUNCT:
		break;
	}
	strbuf_str(b, "'");
	strbuf_mem(b, t->p, n);
	strbuf_str(b, t->len > n ? "...'" : "'");
}

struct strbuf dbc_diag_error_begin(struct dbc_diag_list *d, uint32_t line, uint32_t col)
{
	struct strbuf b = { 0 };

	if (d->failed)
		return b; /* the first error wins; cap 0 makes the builder a no-op */
	d->failed = true;
	d->error.line = line;
	d->error.column = col;
	d->error.code = DBC_WARN_NONE;
	strbuf_init(&b, d->error.text, sizeof(d->error.text));
	b.one_line = true; /* keep diagnostics on one printable line */
	return b;
}

int dbc_diag_expected(struct dbc_diag_list *d, const struct dbc_tok *t, const char *what)
{
	struct strbuf b = dbc_diag_error_begin(d, t->line, t->col);

	strbuf_str(&b, "expected ");
	strbuf_str(&b, what);
	strbuf_str(&b, ", found ");
	dbc_diag_tok_desc(&b, t);
	return -1;
}

int dbc_diag_nomem(struct dbc_diag_list *d)
{
	struct strbuf b = dbc_diag_error_begin(d, *d->cur_line, 1);

	d->nomem = true;
	strbuf_str(&b, "out of memory");
	return -1;
}

/*
 * A file with many warnings fills hundreds of KB of diagnostics: past 64 of them, room for
 * all that will be kept is taken at once, from the caller's allocator when that is large and
 * it gave one (a fault per 4 KB costs more than writing them). Out of memory here is not an
 * error: the vector grows.
 */
static void dbc_diag_warnings_grow(struct dbc_diag_list *d)
{
	struct dbc_vec *v = &d->warnings;
	size_t size = d->max_warnings * sizeof(struct dbc_diag);
	void *p;

	if (v->n != v->cap || v->cap != 64 || d->max_warnings <= 128 ||
	    d->max_warnings > SIZE_MAX / sizeof(struct dbc_diag) / 2)
		return;
	p = d->alloc_large && size >= 128 * 1024 ? d->alloc_large(&size) : malloc(size);
	if (!p)
		return;
	memcpy(p, v->data, v->n * sizeof(struct dbc_diag));
	free(v->data);
	v->data = p;
	v->cap = size / sizeof(struct dbc_diag);
}

struct strbuf dbc_diag_warn_begin(struct dbc_diag_list *d, uint32_t line, uint32_t col,
				  enum dbc_warn code)
{
	struct strbuf b = { 0 };
	struct dbc_diag *w;

	if (d->warnings.n >= d->max_warnings) {
		d->n_warnings_dropped++;
		return b;
	}
	dbc_diag_warnings_grow(d);
	w = dbc_vec_push(&d->warnings, sizeof(*w));
	if (!w) {
		dbc_diag_nomem(d);
		return b;
	}
	w->line = line;
	w->column = col;
	w->code = code;
	strbuf_init(&b, w->text, sizeof(w->text));
	b.one_line = true;
	return b;
}

void dbc_diag_free(struct dbc_diag_list *d)
{
	dbc_vec_free(&d->warnings);
}
