/* SPDX-License-Identifier: MIT */
/*
 * dbc_pstate.c: the token readers every statement parser uses (punctuation, names, strings,
 * numbers, lists, the ';' that real files forget) and the name and id look-ups during the
 * parse. Errors go to the state's diagnostics. Pure: no I/O, no logging; strings go to the
 * database's arena.
 */
#include "dbc/dbc_pstate.h"

#include <math.h>
#include <string.h>

int dbc_pstate_ident(struct dbc_pstate *ps, struct dbc_tok *ret, const char *what)
{
	*ret = dbc_pstate_next(ps);
	if (ret->kind != DBC_TOK_IDENT)
		return dbc_diag_expected(&ps->diag, ret, what);
	return 0;
}

int dbc_pstate_string(struct dbc_pstate *ps, struct dbc_tok *ret, const char *what)
{
	*ret = dbc_pstate_next(ps);
	if (ret->kind != DBC_TOK_STRING)
		return dbc_diag_expected(&ps->diag, ret, what);
	return 0;
}

const char *dbc_pstate_strdup_tok(struct dbc_pstate *ps, const struct dbc_tok *t)
{
	char *s = dbc_arena_chars(&ps->db->arena, (size_t)t->len + 1);
	size_t n = 0;

	if (!s) {
		dbc_pstate_nomem(ps);
		return NULL;
	}
	if (t->kind != DBC_TOK_STRING || !memchr(t->p, '\\', t->len)) {
		memcpy(s, t->p, t->len);
		s[t->len] = '\0';
		return s;
	}
	for (uint32_t i = 0; i < t->len; i++) {
		if (t->p[i] == '\\' && i + 1 < t->len &&
		    (t->p[i + 1] == '"' || t->p[i + 1] == '\\'))
			i++;
		s[n++] = t->p[i];
	}
	s[n] = '\0';
	return s;
}

void *dbc_pstate_vec_to_arena(struct dbc_pstate *ps, const struct dbc_vec *v, size_t elem)
{
	void *copy;

	if (!v->n)
		return NULL;
	copy = dbc_arena_alloc(&ps->db->arena, v->n * elem);
	if (!copy) {
		dbc_pstate_nomem(ps);
		return NULL;
	}
	memcpy(copy, v->data, v->n * elem);
	return copy;
}

int dbc_pstate_token_list(struct dbc_pstate *ps, enum dbc_tok_kind kind, const char *what,
			  const char ***ret, uint32_t *ret_n)
{
	struct dbc_vec v = { 0 };
	int rc = -1;

	for (;;) {
		if (dbc_pstate_peek(ps)->kind == DBC_TOK_EOF && dbc_pstate_missing_semicolon(ps))
			break;
		struct dbc_tok t = dbc_pstate_next(ps);

		if (dbc_tok_punct(&t, ';'))
			break;
		if (dbc_tok_punct(&t, ','))
			continue;
		if (t.kind != kind) {
			dbc_diag_expected(&ps->diag, &t, what);
			goto out_free;
		}
		const char **slot = dbc_vec_push(&v, sizeof(*slot));
		if (!slot) {
			dbc_pstate_nomem(ps);
			goto out_free;
		}
		if (!(*slot = dbc_pstate_strdup_tok(ps, &t)))
			goto out_free;
	}
	*ret = dbc_pstate_vec_to_arena(ps, &v, sizeof(const char *));
	*ret_n = (uint32_t)v.n;
	if (v.n && !*ret)
		goto out_free;
	rc = 0;
out_free:
	dbc_vec_free(&v);
	return rc;
}

int dbc_pstate_number(struct dbc_pstate *ps, double *ret, const char *what)
{
	struct dbc_tok t = dbc_pstate_next(ps);
	bool neg = false;

	if (dbc_tok_punct(&t, '-') || dbc_tok_punct(&t, '+')) {
		neg = t.p[0] == '-';
		t = dbc_pstate_next(ps);
	}
	if (t.kind != DBC_TOK_NUMBER || !dbc_parse_double(t.p, t.len, ret))
		return dbc_diag_expected(&ps->diag, &t, what);
	if (neg)
		*ret = -*ret;
	return 0;
}

int dbc_pstate_uint(struct dbc_pstate *ps, struct dbc_tok *ret_tok, uint64_t max, uint64_t *ret,
		    const char *what)
{
	struct dbc_tok t = dbc_pstate_next(ps);
	uint64_t v = 0;

	*ret_tok = t;
	if (t.kind != DBC_TOK_NUMBER)
		return dbc_diag_expected(&ps->diag, &t, what);
	for (uint32_t i = 0; i < t.len; i++) {
		unsigned d = (unsigned char)t.p[i] - '0';

		if (d > 9 || v > max / 10 || v * 10 + d > max) {
			struct strbuf b = dbc_diag_error_begin(&ps->diag, t.line, t.col);

			strbuf_str(&b, d > 9 ? "expected an integer for " : "too large: ");
			strbuf_str(&b, what);
			strbuf_str(&b, ", found ");
			dbc_diag_tok_desc(&b, &t);
			return -1;
		}
		v = v * 10 + d;
	}
	*ret = v;
	return 0;
}

int dbc_pstate_int64(struct dbc_pstate *ps, int64_t *ret, const char *what)
{
	struct dbc_tok t = dbc_pstate_next(ps);
	bool neg = false;
	uint64_t v = 0;

	if (dbc_tok_punct(&t, '-') || dbc_tok_punct(&t, '+')) {
		neg = t.p[0] == '-';
		t = dbc_pstate_next(ps);
	}
	if (t.kind != DBC_TOK_NUMBER)
		return dbc_diag_expected(&ps->diag, &t, what);
	for (uint32_t i = 0; i < t.len; i++) {
		unsigned d = (unsigned char)t.p[i] - '0';

		if (d > 9) {
			double x;

			if (!dbc_parse_double(t.p, t.len, &x) || x != floor(x) || fabs(x) > 9.2e18)
				return dbc_diag_expected(&ps->diag, &t, what);
			*ret = neg ? -(int64_t)x : (int64_t)x;
			return 0;
		}
		if (v > (UINT64_MAX - d) / 10)
			return dbc_diag_expected(&ps->diag, &t, what);
		v = v * 10 + d;
	}
	/* Values up to 2^64 - 1 keep their bits: a 64-bit unsigned VAL_ entry. */
	*ret = neg ? (int64_t)(0 - v) : (int64_t)v;
	return 0;
}

/*
 * Real files drop the ';' of a statement followed by a new one on the next line, and the ';'
 * of the last statement of the file (cantools loads both).
 */
bool dbc_pstate_missing_semicolon(struct dbc_pstate *ps)
{
	const struct dbc_tok *pt = dbc_pstate_peek(ps);

	if (pt->kind == DBC_TOK_EOF) {
		struct strbuf e =
			dbc_diag_warn_begin(&ps->diag, pt->line, pt->col, DBC_WARN_SYNTAX);

		strbuf_str(&e, "missing ';' at the end of the file");
		return true;
	}
	if (pt->col != 1 || !dbc_lex_is_keyword(pt))
		return false;
	struct strbuf b = dbc_diag_warn_begin(&ps->diag, pt->line, pt->col, DBC_WARN_SYNTAX);
	strbuf_str(&b, "missing ';' before '");
	strbuf_mem(&b, pt->p, pt->len);
	strbuf_str(&b, "'");
	return true;
}

int dbc_pstate_semicolon(struct dbc_pstate *ps)
{
	if (dbc_pstate_missing_semicolon(ps))
		return 0;
	return dbc_pstate_punct(ps, ';', "';'");
}

/* ---- look-ups during the parse ---------------------------------------------------------- */

struct p_name_key {
	const struct dbc_pstate *ps;
	const char *s;
	size_t n;
	uint32_t scope;
};

static bool p_eq_node(const void *ctx, uint32_t i)
{
	const struct p_name_key *k = ctx;
	const char *name = ((const char **)k->ps->nodes.data)[i];

	return strncmp(name, k->s, k->n) == 0 && name[k->n] == '\0';
}

static bool p_eq_signal(const void *ctx, uint32_t i)
{
	const struct p_name_key *k = ctx;
	const struct dbc_signal *s = &((const struct dbc_signal *)k->ps->sigs.data)[i];
	const struct dbc_sigx *x = &((const struct dbc_sigx *)k->ps->sigx.data)[i];

	return x->msg == k->scope && strncmp(s->name, k->s, k->n) == 0 && s->name[k->n] == '\0';
}

static bool p_eq_message_name(const void *ctx, uint32_t i)
{
	const struct p_name_key *k = ctx;
	const struct dbc_message *m = &((const struct dbc_message *)k->ps->msgs.data)[i];

	return strncmp(m->name, k->s, k->n) == 0 && m->name[k->n] == '\0';
}

static bool p_eq_attr(const void *ctx, uint32_t i)
{
	const struct p_name_key *k = ctx;
	const struct dbc_attr_def *d = &((const struct dbc_attr_def *)k->ps->defs.data)[i];

	return strncmp(d->name, k->s, k->n) == 0 && d->name[k->n] == '\0';
}

struct p_id_key {
	const struct dbc_pstate *ps;
	uint32_t raw_id;
};

static bool p_eq_msg_id(const void *ctx, uint32_t i)
{
	const struct p_id_key *k = ctx;

	return ((const struct dbc_msgx *)k->ps->msgx.data)[i].raw_id == k->raw_id;
}

long dbc_pstate_find_node(const struct dbc_pstate *ps, const char *s, size_t n)
{
	struct p_name_key k = { ps, s, n, 0 };

	return dbc_htab_find(&ps->node_idx, dbc_hash(s, n, 1), p_eq_node, &k);
}

long dbc_pstate_find_signal(const struct dbc_pstate *ps, uint32_t msg, const char *s, size_t n)
{
	struct p_name_key k = { ps, s, n, msg };

	return dbc_htab_find(&ps->sig_idx, dbc_hash(s, n, msg + 7), p_eq_signal, &k);
}

long dbc_pstate_find_attr(const struct dbc_pstate *ps, const char *s, size_t n)
{
	struct p_name_key k = { ps, s, n, 0 };

	return dbc_htab_find(&ps->def_idx, dbc_hash(s, n, 3), p_eq_attr, &k);
}

long dbc_pstate_find_msg_raw(const struct dbc_pstate *ps, uint32_t raw_id)
{
	struct p_id_key k = { ps, raw_id };

	return dbc_htab_find(&ps->id_idx, dbc_pstate_id_hash(raw_id), p_eq_msg_id, &k);
}

long dbc_pstate_find_message_name(const struct dbc_pstate *ps, const char *s, size_t n,
				  uint32_t hash)
{
	struct p_name_key k = { ps, s, n, 0 };

	return dbc_htab_find(&ps->msg_name_idx, hash, p_eq_message_name, &k);
}
