/* SPDX-License-Identifier: MIT */
/*
 * dbc_parse.c: the DBC grammar. Reads the statements of a DBC text in any order and builds
 * the database arrays, collecting warnings; a syntax error stops the parse and frees
 * everything, so a caller never sees a partial database. The model-wide checks
 * (multiplexing, layout, overlaps, attributes, indices) are in dbc_model.c. Pure: no I/O, no
 * logging; allocation is proportional to the input.
 */
#include "dbc/dbc_parse.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define P_TRY(x)                                                                                   \
	do {                                                                                       \
		if ((x) < 0)                                                                       \
			return -1;                                                                 \
	} while (0)

#define DBC_KW(w)                                                                                  \
	{                                                                                          \
		w, sizeof(w) - 1                                                                   \
	}
static const struct {
	const char *word;
	uint32_t len;
} dbc_keywords[] = {
	DBC_KW("VERSION"),
	DBC_KW("NS_"),
	DBC_KW("NS_DESC_"),
	DBC_KW("BS_"),
	DBC_KW("BU_"),
	DBC_KW("VAL_TABLE_"),
	DBC_KW("BO_"),
	DBC_KW("SG_"),
	DBC_KW("BO_TX_BU_"),
	DBC_KW("CM_"),
	DBC_KW("BA_DEF_"),
	DBC_KW("BA_DEF_REL_"),
	DBC_KW("BA_DEF_DEF_"),
	DBC_KW("BA_DEF_DEF_REL_"),
	DBC_KW("BA_"),
	DBC_KW("BA_REL_"),
	DBC_KW("VAL_"),
	DBC_KW("SIG_VALTYPE_"),
	DBC_KW("SIG_GROUP_"),
	DBC_KW("EV_"),
	DBC_KW("ENVVAR_DATA_"),
	DBC_KW("SGTYPE_"),
	DBC_KW("SIG_TYPE_REF_"),
	DBC_KW("SG_MUL_VAL_"),
	DBC_KW("CAT_DEF_"),
	DBC_KW("CAT_"),
	DBC_KW("FILTER"),
	DBC_KW("SGTYPE_VAL_"),
	DBC_KW("BA_DEF_SGTYPE_"),
	DBC_KW("BA_SGTYPE_"),
	DBC_KW("SIGTYPE_VALTYPE_"),
	DBC_KW("BU_SG_REL_"),
	DBC_KW("BU_EV_REL_"),
	DBC_KW("BU_BO_REL_"),
	DBC_KW("EV_DATA_"),
};

bool dbc_parse_is_keyword(const struct dbc_tok *t)
{
	/* Every keyword is upper case and ends in '_', but VERSION and FILTER. */
	if (t->kind != DBC_TOK_IDENT || t->len < 3 || t->len > 16 || t->p[0] < 'A' ||
	    t->p[0] > 'Z' ||
	    (t->p[t->len - 1] != '_' && t->p[t->len - 1] != 'N' && t->p[t->len - 1] != 'R'))
		return false;
	for (size_t i = 0; i < sizeof(dbc_keywords) / sizeof(dbc_keywords[0]); i++)
		if (t->len == dbc_keywords[i].len &&
		    memcmp(t->p, dbc_keywords[i].word, t->len) == 0)
			return true;
	return false;
}

/* ---- diagnostics ---------------------------------------------------------------------- */

static void p_tok_desc(struct dbc_sbuf *b, const struct dbc_tok *t)
{
	size_t n = t->len > 40 ? 40 : t->len;

	switch (t->kind) {
	case DBC_TOK_EOF:
		dbc_sbuf_str(b, "end of file");
		return;
	case DBC_TOK_STRING:
		dbc_sbuf_str(b, "string \"");
		dbc_sbuf_mem(b, t->p, n);
		dbc_sbuf_str(b, t->len > n ? "...\"" : "\"");
		return;
	case DBC_TOK_BAD:
		if (t->p[0] == '"') {
			dbc_sbuf_str(b, "an unterminated string");
			return;
		}
		dbc_sbuf_str(b, "byte ");
		dbc_sbuf_hex(b, (unsigned char)t->p[0]);
		return;
	case DBC_TOK_IDENT:
	case DBC_TOK_NUMBER:
	case DBC_TOK_PUNCT:
		break;
	}
	dbc_sbuf_str(b, "'");
	dbc_sbuf_mem(b, t->p, n);
	dbc_sbuf_str(b, t->len > n ? "...'" : "'");
}

struct dbc_sbuf dbc_parse_error_begin(struct dbc_pstate *ps, uint32_t line, uint32_t col)
{
	struct dbc_sbuf b = { 0 };

	if (ps->failed)
		return b; /* the first error wins; cap 0 makes the builder a no-op */
	ps->failed = true;
	ps->error.line = line;
	ps->error.column = col;
	ps->error.code = DBC_WARN_NONE;
	b.p = ps->error.text;
	b.cap = sizeof(ps->error.text);
	b.p[0] = '\0';
	return b;
}

static int p_expected(struct dbc_pstate *ps, const struct dbc_tok *t, const char *what)
{
	struct dbc_sbuf b = dbc_parse_error_begin(ps, t->line, t->col);

	dbc_sbuf_str(&b, "expected ");
	dbc_sbuf_str(&b, what);
	dbc_sbuf_str(&b, ", found ");
	p_tok_desc(&b, t);
	return -1;
}

int dbc_parse_nomem(struct dbc_pstate *ps)
{
	struct dbc_sbuf b = dbc_parse_error_begin(ps, ps->lx.line, 1);

	ps->nomem = true;
	dbc_sbuf_str(&b, "out of memory");
	return -1;
}

/*
 * A file with many warnings fills hundreds of KB of diagnostics: past 64 of them, room for
 * all that will be kept is taken at once, from the caller's allocator when that is large and
 * it gave one (a fault per 4 KB costs more than writing them). Out of memory here is not an
 * error: the vector grows.
 */
static void p_warnings_grow(struct dbc_pstate *ps)
{
	struct dbc_vec *v = &ps->warnings;
	size_t size = ps->max_warnings * sizeof(struct dbc_diag);
	void *p;

	if (v->n != v->cap || v->cap != 64 || ps->max_warnings <= 128 ||
	    ps->max_warnings > SIZE_MAX / sizeof(struct dbc_diag) / 2)
		return;
	p = ps->alloc_large && size >= 128 * 1024 ? ps->alloc_large(&size) : malloc(size);
	if (!p)
		return;
	memcpy(p, v->data, v->n * sizeof(struct dbc_diag));
	free(v->data);
	v->data = p;
	v->cap = size / sizeof(struct dbc_diag);
}

struct dbc_sbuf dbc_parse_warn_begin(struct dbc_pstate *ps, uint32_t line, uint32_t col,
				     enum dbc_warn code)
{
	struct dbc_sbuf b = { 0 };
	struct dbc_diag *d;

	if (ps->warnings.n >= ps->max_warnings) {
		ps->n_warnings_dropped++;
		return b;
	}
	p_warnings_grow(ps);
	d = dbc_vec_push(&ps->warnings, sizeof(*d));
	if (!d) {
		dbc_parse_nomem(ps);
		return b;
	}
	d->line = line;
	d->column = col;
	d->code = code;
	b.p = d->text;
	b.cap = sizeof(d->text);
	b.p[0] = '\0';
	return b;
}

/* ---- tokens --------------------------------------------------------------------------- */

static struct dbc_tok p_next(struct dbc_pstate *ps)
{
	return dbc_lex_next(&ps->lx);
}

static const struct dbc_tok *p_peek(struct dbc_pstate *ps)
{
	return dbc_lex_peek(&ps->lx);
}

static int p_punct(struct dbc_pstate *ps, char c, const char *what)
{
	struct dbc_tok t = p_next(ps);

	if (!dbc_tok_punct(&t, c))
		return p_expected(ps, &t, what);
	return 0;
}

static bool p_accept(struct dbc_pstate *ps, char c)
{
	if (dbc_tok_punct(p_peek(ps), c)) {
		p_next(ps);
		return true;
	}
	return false;
}

static int p_ident(struct dbc_pstate *ps, struct dbc_tok *ret, const char *what)
{
	*ret = p_next(ps);
	if (ret->kind != DBC_TOK_IDENT)
		return p_expected(ps, ret, what);
	return 0;
}

static int p_string(struct dbc_pstate *ps, struct dbc_tok *ret, const char *what)
{
	*ret = p_next(ps);
	if (ret->kind != DBC_TOK_STRING)
		return p_expected(ps, ret, what);
	return 0;
}

/* Copies a string token into the arena, undoing \" and \\ escapes. */
static const char *p_strdup_tok(struct dbc_pstate *ps, const struct dbc_tok *t)
{
	char *s = dbc_arena_chars(&ps->db->arena, (size_t)t->len + 1);
	size_t n = 0;

	if (!s) {
		dbc_parse_nomem(ps);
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

/* Moves a parse-time array into the arena; NULL for an empty one or (with the error set)
 * when out of memory: callers tell the two apart by v->n. */
static void *p_vec_to_arena(struct dbc_pstate *ps, const struct dbc_vec *v, size_t elem)
{
	void *copy;

	if (!v->n)
		return NULL;
	copy = dbc_arena_alloc(&ps->db->arena, v->n * elem);
	if (!copy) {
		dbc_parse_nomem(ps);
		return NULL;
	}
	memcpy(copy, v->data, v->n * elem);
	return copy;
}

/* "tok, tok, ... ;" of one token kind (names or strings) into an arena array. */
static int p_token_list(struct dbc_pstate *ps, enum dbc_tok_kind kind, const char *what,
			const char ***ret, uint32_t *ret_n)
{
	struct dbc_vec v = { 0 };
	int rc = -1;

	for (;;) {
		struct dbc_tok t = p_next(ps);

		if (dbc_tok_punct(&t, ';'))
			break;
		if (dbc_tok_punct(&t, ','))
			continue;
		if (t.kind != kind) {
			p_expected(ps, &t, what);
			goto out_free;
		}
		const char **slot = dbc_vec_push(&v, sizeof(*slot));
		if (!slot) {
			dbc_parse_nomem(ps);
			goto out_free;
		}
		if (!(*slot = p_strdup_tok(ps, &t)))
			goto out_free;
	}
	*ret = p_vec_to_arena(ps, &v, sizeof(const char *));
	*ret_n = (uint32_t)v.n;
	if (v.n && !*ret)
		goto out_free;
	rc = 0;
out_free:
	dbc_vec_free(&v);
	return rc;
}

/* A number with an optional sign token before it. */
static int p_number(struct dbc_pstate *ps, double *ret, const char *what)
{
	struct dbc_tok t = p_next(ps);
	bool neg = false;

	if (dbc_tok_punct(&t, '-') || dbc_tok_punct(&t, '+')) {
		neg = t.p[0] == '-';
		t = p_next(ps);
	}
	if (t.kind != DBC_TOK_NUMBER || !dbc_parse_double(t.p, t.len, ret))
		return p_expected(ps, &t, what);
	if (neg)
		*ret = -*ret;
	return 0;
}

/* An unsigned integer of at most max; errors name what. */
static int p_uint(struct dbc_pstate *ps, struct dbc_tok *ret_tok, uint64_t max, uint64_t *ret,
		  const char *what)
{
	struct dbc_tok t = p_next(ps);
	uint64_t v = 0;

	*ret_tok = t;
	if (t.kind != DBC_TOK_NUMBER)
		return p_expected(ps, &t, what);
	for (uint32_t i = 0; i < t.len; i++) {
		unsigned d = (unsigned char)t.p[i] - '0';

		if (d > 9 || v > max / 10 || v * 10 + d > max) {
			struct dbc_sbuf b = dbc_parse_error_begin(ps, t.line, t.col);

			dbc_sbuf_str(&b, d > 9 ? "expected an integer for " : "too large: ");
			dbc_sbuf_str(&b, what);
			dbc_sbuf_str(&b, ", found ");
			p_tok_desc(&b, &t);
			return -1;
		}
		v = v * 10 + d;
	}
	*ret = v;
	return 0;
}

/* A signed 64-bit integer (VAL_ entries, mux ranges); "1.0" is accepted when integral. */
static int p_int64(struct dbc_pstate *ps, int64_t *ret, const char *what)
{
	struct dbc_tok t = p_next(ps);
	bool neg = false;
	uint64_t v = 0;

	if (dbc_tok_punct(&t, '-') || dbc_tok_punct(&t, '+')) {
		neg = t.p[0] == '-';
		t = p_next(ps);
	}
	if (t.kind != DBC_TOK_NUMBER)
		return p_expected(ps, &t, what);
	for (uint32_t i = 0; i < t.len; i++) {
		unsigned d = (unsigned char)t.p[i] - '0';

		if (d > 9) {
			double x;

			if (!dbc_parse_double(t.p, t.len, &x) || x != floor(x) || fabs(x) > 9.2e18)
				return p_expected(ps, &t, what);
			*ret = neg ? -(int64_t)x : (int64_t)x;
			return 0;
		}
		if (v > (UINT64_MAX - d) / 10)
			return p_expected(ps, &t, what);
		v = v * 10 + d;
	}
	/* Values up to 2^64 - 1 keep their bits: a 64-bit unsigned VAL_ entry. */
	*ret = neg ? (int64_t)(0 - v) : (int64_t)v;
	return 0;
}

/* Real files drop the ';' of a statement followed by a new one on the next line. */
static bool p_missing_semicolon(struct dbc_pstate *ps)
{
	const struct dbc_tok *pt = p_peek(ps);

	if (pt->col != 1 || !dbc_parse_is_keyword(pt))
		return false;
	struct dbc_sbuf b = dbc_parse_warn_begin(ps, pt->line, pt->col, DBC_WARN_SYNTAX);
	dbc_sbuf_str(&b, "missing ';' before '");
	dbc_sbuf_mem(&b, pt->p, pt->len);
	dbc_sbuf_str(&b, "'");
	return true;
}

static int p_semicolon(struct dbc_pstate *ps)
{
	if (p_missing_semicolon(ps))
		return 0;
	return p_punct(ps, ';', "';'");
}

/* ---- lookups during the parse ---------------------------------------------------------- */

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

static uint32_t p_id_hash(uint32_t raw_id)
{
	uint32_t h = raw_id * 0x9e3779b1u;

	return h ^ (h >> 16);
}

static long p_find_node(const struct dbc_pstate *ps, const char *s, size_t n)
{
	struct p_name_key k = { ps, s, n, 0 };

	return dbc_htab_find(&ps->node_idx, dbc_hash(s, n, 1), p_eq_node, &k);
}

static long p_find_signal(const struct dbc_pstate *ps, uint32_t msg, const char *s, size_t n)
{
	struct p_name_key k = { ps, s, n, msg };

	return dbc_htab_find(&ps->sig_idx, dbc_hash(s, n, msg + 7), p_eq_signal, &k);
}

static long p_find_attr(const struct dbc_pstate *ps, const char *s, size_t n)
{
	struct p_name_key k = { ps, s, n, 0 };

	return dbc_htab_find(&ps->def_idx, dbc_hash(s, n, 3), p_eq_attr, &k);
}

static long p_find_msg_raw(const struct dbc_pstate *ps, uint32_t raw_id)
{
	struct p_id_key k = { ps, raw_id };

	return dbc_htab_find(&ps->id_idx, p_id_hash(raw_id), p_eq_msg_id, &k);
}

/*
 * A message id in a reference (CM_, BA_, VAL_, ...): returns the message index, -2 for the
 * pseudo-message (silently ignored), -1 after a warning for an unknown id.
 */
static long p_ref_message(struct dbc_pstate *ps, const struct dbc_tok *t, uint64_t raw_id,
			  const char *stmt)
{
	long m = raw_id <= UINT32_MAX ? p_find_msg_raw(ps, (uint32_t)raw_id) : -1;

	if (m >= 0)
		return m;
	if (ps->has_pseudo && raw_id == ps->pseudo_raw_id)
		return -2;
	struct dbc_sbuf b = dbc_parse_warn_begin(ps, t->line, t->col, DBC_WARN_UNKNOWN_OBJECT);
	dbc_sbuf_str(&b, stmt);
	dbc_sbuf_str(&b, " names unknown message id ");
	dbc_sbuf_uint(&b, raw_id);
	return -1;
}

/* A signal name after a message reference: global signal index, or -1 after a warning. */
static long p_ref_signal(struct dbc_pstate *ps, long msg, const struct dbc_tok *t, const char *stmt)
{
	long s;

	if (msg < 0)
		return -1;
	s = p_find_signal(ps, (uint32_t)msg, t->p, t->len);
	if (s >= 0)
		return s;
	struct dbc_sbuf b = dbc_parse_warn_begin(ps, t->line, t->col, DBC_WARN_UNKNOWN_OBJECT);
	dbc_sbuf_str(&b, stmt);
	dbc_sbuf_str(&b, " names unknown signal '");
	dbc_sbuf_mem(&b, t->p, t->len);
	dbc_sbuf_str(&b, "' of message '");
	dbc_sbuf_str(&b, ((struct dbc_message *)ps->msgs.data)[msg].name);
	dbc_sbuf_str(&b, "'");
	return -1;
}

/* ---- sections ------------------------------------------------------------------------- */

static int p_version(struct dbc_pstate *ps)
{
	struct dbc_tok t;

	P_TRY(p_string(ps, &t, "a version string"));
	ps->db->version = p_strdup_tok(ps, &t);
	return ps->db->version ? 0 : -1;
}

/*
 * The NS_ list names the keywords that may follow; only those known are consumed. A keyword
 * at the start of a line, or followed on its line by something that is no keyword ("CM_ BO_
 * 1 ..." excepted: BO_ and BU_ end the list anyway), starts the next statement: files that
 * have no BS_ after NS_ go straight on with CM_, BA_DEF_, VAL_TABLE_...
 */
static int p_ns(struct dbc_pstate *ps)
{
	uint32_t ns_line;

	P_TRY(p_punct(ps, ':', "':' after NS_"));
	ns_line = ps->lx.line; /* of the ':' (nothing is peeked yet) */
	for (;;) {
		const struct dbc_tok *t = p_peek(ps);

		if (!dbc_parse_is_keyword(t) || dbc_tok_is(t, "VERSION") || dbc_tok_is(t, "BS_") ||
		    dbc_tok_is(t, "BU_") || dbc_tok_is(t, "BO_") || dbc_tok_is(t, "NS_"))
			return 0;
		if (t->col == 1 && t->line != ns_line)
			return 0;
		/* Look one token further on a copy of the lexer. */
		struct dbc_lex ahead = ps->lx;
		ahead.has_peeked = false;
		struct dbc_tok u = dbc_lex_scan(&ahead);
		if (u.kind != DBC_TOK_EOF && u.line == t->line && !dbc_parse_is_keyword(&u))
			return 0;
		p_next(ps);
	}
}

static int p_bs(struct dbc_pstate *ps)
{
	double v;

	P_TRY(p_punct(ps, ':', "':' after BS_"));
	if (p_peek(ps)->kind != DBC_TOK_NUMBER)
		return 0;
	P_TRY(p_number(ps, &v, "a baud rate"));
	P_TRY(p_punct(ps, ':', "':' after the baud rate"));
	P_TRY(p_number(ps, &v, "BTR1"));
	P_TRY(p_punct(ps, ',', "','"));
	return p_number(ps, &v, "BTR2");
}

static int p_bu(struct dbc_pstate *ps)
{
	P_TRY(p_punct(ps, ':', "':' after BU_"));
	for (;;) {
		const struct dbc_tok *pt = p_peek(ps);

		if (pt->kind != DBC_TOK_IDENT || dbc_parse_is_keyword(pt))
			return 0;
		struct dbc_tok t = p_next(ps);
		uint32_t h = dbc_hash(t.p, t.len, 1);

		if (p_find_node(ps, t.p, t.len) >= 0) {
			struct dbc_sbuf b =
				dbc_parse_warn_begin(ps, t.line, t.col, DBC_WARN_DUPLICATE);

			dbc_sbuf_str(&b, "duplicate node '");
			dbc_sbuf_mem(&b, t.p, t.len);
			dbc_sbuf_str(&b, "'");
			continue;
		}
		const char **slot = dbc_vec_push(&ps->nodes, sizeof(*slot));
		if (!slot || !(*slot = p_strdup_tok(ps, &t)))
			return dbc_parse_nomem(ps);
		if (dbc_htab_insert(&ps->node_idx, h, (uint32_t)ps->nodes.n - 1) < 0)
			return dbc_parse_nomem(ps);
	}
}

/* "(int "text")* ;" into an arena array sorted by raw value. */
static int p_value_list(struct dbc_pstate *ps, const struct dbc_value_desc **ret, uint32_t *ret_n)
{
	struct dbc_vec v = { 0 };
	int rc = -1;

	for (;;) {
		const struct dbc_tok *pt = p_peek(ps);
		struct dbc_value_desc *d;
		struct dbc_tok t;

		if (dbc_tok_punct(pt, ';')) {
			p_next(ps);
			break;
		}
		if (p_missing_semicolon(ps))
			break;
		d = dbc_vec_push(&v, sizeof(*d));
		if (!d) {
			dbc_parse_nomem(ps);
			goto out_free;
		}
		if (p_int64(ps, &d->raw, "a value or ';'") < 0 ||
		    p_string(ps, &t, "a value description") < 0)
			goto out_free;
		d->text = p_strdup_tok(ps, &t);
		if (!d->text)
			goto out_free;
	}
	/* Insertion sort: lists are short and usually already sorted. */
	struct dbc_value_desc *a = v.data;
	for (size_t i = 1; i < v.n; i++) {
		struct dbc_value_desc x = a[i];
		size_t j = i;

		for (; j > 0 && a[j - 1].raw > x.raw; j--)
			a[j] = a[j - 1];
		a[j] = x;
	}
	*ret_n = (uint32_t)v.n;
	*ret = p_vec_to_arena(ps, &v, sizeof(struct dbc_value_desc));
	if (v.n && !*ret)
		goto out_free;
	rc = 0;
out_free:
	dbc_vec_free(&v);
	return rc;
}

static int p_val_table(struct dbc_pstate *ps)
{
	const struct dbc_value_desc *vals;
	struct dbc_tok name;
	uint32_t n;

	P_TRY(p_ident(ps, &name, "a value table name"));
	return p_value_list(ps, &vals, &n);
}

static int p_message(struct dbc_pstate *ps, const struct dbc_tok *kw)
{
	struct dbc_tok tid, tname, tlen;
	uint64_t raw_id, len;
	uint32_t id;
	bool ext;

	(void)kw;
	P_TRY(p_uint(ps, &tid, UINT32_MAX, &raw_id, "a message id"));
	P_TRY(p_ident(ps, &tname, "a message name"));
	P_TRY(p_punct(ps, ':', "':' after the message name"));
	P_TRY(p_uint(ps, &tlen, UINT32_MAX, &len, "a message length"));
	if (len > DBC_MAX_FRAME_BYTES) {
		struct dbc_sbuf b = dbc_parse_error_begin(ps, tlen.line, tlen.col);

		dbc_sbuf_str(&b, "message length ");
		dbc_sbuf_uint(&b, len);
		dbc_sbuf_str(&b, " is more than 64 bytes");
		return -1;
	}
	/* The transmitter is optional; it is on the same line when present. */
	const struct dbc_tok *pt = p_peek(ps);
	struct dbc_tok ttx = { 0 };
	if (pt->kind == DBC_TOK_IDENT && pt->line == tlen.line && !dbc_parse_is_keyword(pt))
		ttx = p_next(ps);

	if (tname.len == 27 && memcmp(tname.p, "VECTOR__INDEPENDENT_SIG_MSG", 27) == 0) {
		ps->has_pseudo = true;
		ps->pseudo_raw_id = (uint32_t)raw_id;
		ps->cur_msg = -2;
		return 0;
	}
	ext = raw_id & 0x80000000u;
	id = (uint32_t)raw_id & 0x7fffffffu;
	if (id > 0x1fffffffu) {
		struct dbc_sbuf b = dbc_parse_error_begin(ps, tid.line, tid.col);

		dbc_sbuf_str(&b, "message id ");
		dbc_sbuf_hex(&b, id);
		dbc_sbuf_str(&b, " of '");
		dbc_sbuf_mem(&b, tname.p, tname.len);
		dbc_sbuf_str(&b, "' is more than 29 bits");
		return -1;
	}
	if (!ext && id > 0x7ff) {
		struct dbc_sbuf b =
			dbc_parse_warn_begin(ps, tid.line, tid.col, DBC_WARN_STANDARD_ID_29);

		dbc_sbuf_str(&b, "standard id ");
		dbc_sbuf_hex(&b, id);
		dbc_sbuf_str(&b, " of '");
		dbc_sbuf_mem(&b, tname.p, tname.len);
		dbc_sbuf_str(&b, "' is more than 11 bits: taken as a 29-bit id");
		ext = true;
	}
	struct p_name_key nk = { ps, tname.p, tname.len, 0 };
	uint32_t nh = dbc_hash(tname.p, tname.len, 2);
	if (dbc_htab_find(&ps->msg_name_idx, nh, p_eq_message_name, &nk) >= 0) {
		struct dbc_sbuf b =
			dbc_parse_warn_begin(ps, tname.line, tname.col, DBC_WARN_DUPLICATE);

		dbc_sbuf_str(&b, "duplicate message name '");
		dbc_sbuf_mem(&b, tname.p, tname.len);
		dbc_sbuf_str(&b, "'");
	}

	struct dbc_message *m = dbc_vec_push(&ps->msgs, sizeof(*m));
	struct dbc_msgx *x = dbc_vec_push(&ps->msgx, sizeof(*x));
	if (!m || !x)
		return dbc_parse_nomem(ps);
	uint32_t mi = (uint32_t)ps->msgs.n - 1;
	m->name = p_strdup_tok(ps, &tname);
	m->transmitter = ttx.kind ? p_strdup_tok(ps, &ttx) : "";
	if (!m->name || !m->transmitter)
		return -1;
	m->id = id;
	m->extended = ext;
	m->length = (uint8_t)len;
	m->line = tid.line;
	x->raw_id = (uint32_t)raw_id;
	x->first_signal = (uint32_t)ps->sigs.n;
	if (dbc_htab_insert(&ps->id_idx, p_id_hash((uint32_t)raw_id), mi) < 0 ||
	    dbc_htab_insert(&ps->msg_name_idx, nh, mi) < 0)
		return dbc_parse_nomem(ps);
	ps->cur_msg = (long)mi;
	return 0;
}

/* "M", "mN" or "mNM". */
static int p_mux_indicator(struct dbc_pstate *ps, const struct dbc_tok *t, struct dbc_signal *s,
			   struct dbc_sigx *x)
{
	if (t->len == 1 && t->p[0] == 'M') {
		s->mux_role = DBC_MUX_SWITCH;
		return 0;
	}
	if (t->len >= 2 && t->p[0] == 'm') {
		uint32_t i = 1;
		uint64_t v = 0;

		for (; i < t->len && t->p[i] >= '0' && t->p[i] <= '9'; i++) {
			if (v > (uint64_t)INT64_MAX / 10)
				break;
			v = v * 10 + (uint64_t)(t->p[i] - '0');
		}
		if (i > 1 && (i == t->len || (i + 1 == t->len && t->p[i] == 'M'))) {
			s->mux_role =
				i == t->len ? DBC_MUX_MULTIPLEXED : DBC_MUX_MULTIPLEXED_SWITCH;
			x->mux_value = (int64_t)v;
			return 0;
		}
	}
	if (t->len == 1 && t->p[0] == 'm') {
		struct dbc_sbuf b = dbc_parse_warn_begin(ps, t->line, t->col, DBC_WARN_MUX);

		dbc_sbuf_str(&b, "multiplexer indicator 'm' without a value: taken as a plain "
				 "signal");
		return 0;
	}
	return p_expected(ps, t, "a multiplexer indicator (M, mN or mNM) or ':'");
}

/*
 * The receivers of a signal. A receiver that is a node of BU_ shares the node's string and a
 * list equal to the previous signal's shares its array: fewer bytes to write and touch.
 */
static int p_receivers(struct dbc_pstate *ps, struct dbc_signal *s, uint32_t line)
{
	struct dbc_vec v = { 0 };
	bool after_comma = false;
	int rc = -1;

	for (;;) {
		const struct dbc_tok *pt = p_peek(ps);

		if (dbc_tok_punct(pt, ',') && pt->line == line) {
			p_next(ps);
			after_comma = true;
			continue;
		}
		if (pt->kind != DBC_TOK_IDENT || dbc_parse_is_keyword(pt) ||
		    (pt->line != line && !after_comma))
			break;
		struct dbc_tok t = p_next(ps);
		const char **slot = dbc_vec_push(&v, sizeof(*slot));

		line = t.line;
		after_comma = false;
		if (!slot) {
			dbc_parse_nomem(ps);
			goto out_free;
		}
		long node = p_find_node(ps, t.p, t.len);
		*slot = node >= 0 ? ((const char **)ps->nodes.data)[node] : p_strdup_tok(ps, &t);
		if (!*slot)
			goto out_free;
	}
	s->n_receivers = (uint32_t)v.n;
	if (v.n && v.n == ps->n_last_receivers &&
	    memcmp(v.data, ps->last_receivers, v.n * sizeof(const char *)) == 0) {
		s->receivers = ps->last_receivers;
	} else {
		s->receivers = p_vec_to_arena(ps, &v, sizeof(const char *));
		if (v.n && !s->receivers)
			goto out_free;
		if (v.n) {
			ps->last_receivers = s->receivers;
			ps->n_last_receivers = (uint32_t)v.n;
		}
	}
	rc = 0;
out_free:
	dbc_vec_free(&v);
	return rc;
}

static int p_signal(struct dbc_pstate *ps, const struct dbc_tok *kw)
{
	struct dbc_signal tmp = { 0 }, *s;
	struct dbc_sigx tmpx = { 0 }, *x;
	struct dbc_tok tname, t, tstart, tlen, tunit;
	uint64_t start, len, order;
	char sign;

	if (ps->cur_msg == -1) {
		struct dbc_sbuf b = dbc_parse_error_begin(ps, kw->line, kw->col);

		dbc_sbuf_str(&b, "SG_ outside a message (no BO_ before it)");
		return -1;
	}
	P_TRY(p_ident(ps, &tname, "a signal name"));
	t = p_next(ps);
	if (t.kind == DBC_TOK_IDENT) {
		P_TRY(p_mux_indicator(ps, &t, &tmp, &tmpx));
		t = p_next(ps);
	}
	if (!dbc_tok_punct(&t, ':'))
		return p_expected(ps, &t, "':' after the signal name");
	P_TRY(p_uint(ps, &tstart, 65535, &start, "a start bit"));
	P_TRY(p_punct(ps, '|', "'|' after the start bit"));
	P_TRY(p_uint(ps, &tlen, 255, &len, "a signal length"));
	if (len < 1 || len > 64) {
		struct dbc_sbuf b = dbc_parse_error_begin(ps, tlen.line, tlen.col);

		dbc_sbuf_str(&b, "signal length ");
		dbc_sbuf_uint(&b, len);
		dbc_sbuf_str(&b, " is not in 1..64");
		return -1;
	}
	P_TRY(p_punct(ps, '@', "'@' after the signal length"));
	P_TRY(p_uint(ps, &t, 1, &order, "byte order 0 (Motorola) or 1 (Intel)"));
	t = p_next(ps);
	if (!dbc_tok_punct(&t, '+') && !dbc_tok_punct(&t, '-'))
		return p_expected(ps, &t, "'+' or '-' after the byte order");
	sign = t.p[0];
	P_TRY(p_punct(ps, '(', "'(' before the factor"));
	P_TRY(p_number(ps, &tmp.factor, "a factor"));
	P_TRY(p_punct(ps, ',', "',' after the factor"));
	P_TRY(p_number(ps, &tmp.offset, "an offset"));
	P_TRY(p_punct(ps, ')', "')' after the offset"));
	P_TRY(p_punct(ps, '[', "'[' before the minimum"));
	P_TRY(p_number(ps, &tmp.min, "a minimum"));
	P_TRY(p_punct(ps, '|', "'|' after the minimum"));
	P_TRY(p_number(ps, &tmp.max, "a maximum"));
	P_TRY(p_punct(ps, ']', "']' after the maximum"));
	P_TRY(p_string(ps, &tunit, "a unit string"));
	/* Receivers follow on the line where the unit string ends (it may span lines). */
	uint32_t unit_end_line = ps->lx.line;

	tmp.start_bit = (uint16_t)start;
	tmp.length_bits = (uint8_t)len;
	tmp.byte_order = order ? DBC_ORDER_INTEL : DBC_ORDER_MOTOROLA;
	tmp.is_signed = sign == '-';
	tmp.value_type = DBC_VALUE_INT;
	tmp.line = tname.line;
	tmpx.col = tname.col;
	if (ps->cur_msg == -2) {
		/* Signals of the pseudo-message: checked, then dropped. */
		struct dbc_signal dummy = { 0 };

		return p_receivers(ps, &dummy, unit_end_line);
	}
	tmp.unit = p_strdup_tok(ps, &tunit);
	tmp.name = p_strdup_tok(ps, &tname);
	if (!tmp.unit || !tmp.name)
		return -1;
	tmpx.msg = (uint32_t)ps->cur_msg;
	P_TRY(p_receivers(ps, &tmp, unit_end_line));

	if (p_find_signal(ps, tmpx.msg, tname.p, tname.len) >= 0) {
		struct dbc_sbuf b =
			dbc_parse_warn_begin(ps, tname.line, tname.col, DBC_WARN_DUPLICATE);

		dbc_sbuf_str(&b, "duplicate signal '");
		dbc_sbuf_str(&b, tmp.name);
		dbc_sbuf_str(&b, "' in message '");
		dbc_sbuf_str(&b, ((struct dbc_message *)ps->msgs.data)[tmpx.msg].name);
		dbc_sbuf_str(&b, "'");
	}
	s = dbc_vec_push(&ps->sigs, sizeof(*s));
	x = dbc_vec_push(&ps->sigx, sizeof(*x));
	if (!s || !x)
		return dbc_parse_nomem(ps);
	*s = tmp;
	*x = tmpx;
	if (dbc_htab_insert(&ps->sig_idx, dbc_hash(tname.p, tname.len, tmpx.msg + 7),
			    (uint32_t)ps->sigs.n - 1) < 0)
		return dbc_parse_nomem(ps);
	((struct dbc_msgx *)ps->msgx.data)[tmpx.msg].n_signals++;
	return 0;
}

static int p_tx_bu(struct dbc_pstate *ps)
{
	struct dbc_tok tid;
	const char **names;
	uint64_t raw_id;
	uint32_t n;
	long m;

	P_TRY(p_uint(ps, &tid, UINT32_MAX, &raw_id, "a message id"));
	P_TRY(p_punct(ps, ':', "':' after the message id"));
	m = p_ref_message(ps, &tid, raw_id, "BO_TX_BU_");
	P_TRY(p_token_list(ps, DBC_TOK_IDENT, "a node name or ';'", &names, &n));
	if (m >= 0) {
		struct dbc_message *msg = &((struct dbc_message *)ps->msgs.data)[m];

		msg->senders = names;
		msg->n_senders = n;
	}
	return 0;
}

static int p_comment(struct dbc_pstate *ps)
{
	struct dbc_tok t = p_next(ps), text, tid, tsig;
	uint64_t raw_id;
	long m, s;

	if (t.kind == DBC_TOK_STRING)
		return p_semicolon(ps);
	if (dbc_tok_is(&t, "BU_") || dbc_tok_is(&t, "EV_")) {
		P_TRY(p_ident(ps, &tsig, "a name"));
		P_TRY(p_string(ps, &text, "a comment string"));
		return p_semicolon(ps);
	}
	if (dbc_tok_is(&t, "BO_")) {
		P_TRY(p_uint(ps, &tid, UINT32_MAX, &raw_id, "a message id"));
		P_TRY(p_string(ps, &text, "a comment string"));
		m = p_ref_message(ps, &tid, raw_id, "CM_ BO_");
		if (m >= 0) {
			struct dbc_message *msg = &((struct dbc_message *)ps->msgs.data)[m];

			if (!(msg->comment = p_strdup_tok(ps, &text)))
				return -1;
		}
		return p_semicolon(ps);
	}
	if (!dbc_tok_is(&t, "SG_"))
		return p_expected(ps, &t, "BU_, BO_, SG_, EV_ or a comment string after CM_");
	P_TRY(p_uint(ps, &tid, UINT32_MAX, &raw_id, "a message id"));
	tsig = p_next(ps);
	if (tsig.kind == DBC_TOK_STRING) {
		/* "CM_ SG_ 304 "text";": real files have it; the comment belongs to nothing. */
		struct dbc_sbuf b =
			dbc_parse_warn_begin(ps, tsig.line, tsig.col, DBC_WARN_UNKNOWN_OBJECT);

		dbc_sbuf_str(&b, "signal comment without a signal name, ignored");
		return p_semicolon(ps);
	}
	if (tsig.kind != DBC_TOK_IDENT)
		return p_expected(ps, &tsig, "a signal name");
	P_TRY(p_string(ps, &text, "a comment string"));
	m = p_ref_message(ps, &tid, raw_id, "CM_ SG_");
	s = p_ref_signal(ps, m, &tsig, "CM_ SG_");
	if (s >= 0) {
		struct dbc_signal *sig = &((struct dbc_signal *)ps->sigs.data)[s];

		if (!(sig->comment = p_strdup_tok(ps, &text)))
			return -1;
	}
	return p_semicolon(ps);
}

static int p_val(struct dbc_pstate *ps)
{
	const struct dbc_value_desc *vals;
	struct dbc_tok tid, tsig;
	uint64_t raw_id;
	uint32_t n;
	long m, s;

	if (p_peek(ps)->kind == DBC_TOK_IDENT) {
		/* VAL_ of an environment variable. */
		p_next(ps);
		return p_value_list(ps, &vals, &n);
	}
	P_TRY(p_uint(ps, &tid, UINT32_MAX, &raw_id, "a message id"));
	P_TRY(p_ident(ps, &tsig, "a signal name"));
	m = p_ref_message(ps, &tid, raw_id, "VAL_");
	s = p_ref_signal(ps, m, &tsig, "VAL_");
	P_TRY(p_value_list(ps, &vals, &n));
	if (s >= 0) {
		struct dbc_signal *sig = &((struct dbc_signal *)ps->sigs.data)[s];

		sig->values = vals;
		sig->n_values = n;
	}
	return 0;
}

static int p_sig_valtype(struct dbc_pstate *ps)
{
	struct dbc_tok tid, tsig, tv;
	uint64_t raw_id, vt;
	long m, s;

	P_TRY(p_uint(ps, &tid, UINT32_MAX, &raw_id, "a message id"));
	P_TRY(p_ident(ps, &tsig, "a signal name"));
	p_accept(ps, ':');
	P_TRY(p_uint(ps, &tv, 3, &vt, "a value type 0..3"));
	P_TRY(p_semicolon(ps));
	m = p_ref_message(ps, &tid, raw_id, "SIG_VALTYPE_");
	s = p_ref_signal(ps, m, &tsig, "SIG_VALTYPE_");
	if (s < 0)
		return 0;
	struct dbc_signal *sig = &((struct dbc_signal *)ps->sigs.data)[s];
	unsigned need = vt == 1 ? 32 : vt == 2 ? 64 : 0;
	if (need && sig->length_bits != need) {
		struct dbc_sbuf b = dbc_parse_warn_begin(ps, tv.line, tv.col, DBC_WARN_VALTYPE);

		dbc_sbuf_str(&b, "SIG_VALTYPE_ ");
		dbc_sbuf_uint(&b, vt);
		dbc_sbuf_str(&b, " needs a ");
		dbc_sbuf_uint(&b, need);
		dbc_sbuf_str(&b, "-bit signal, '");
		dbc_sbuf_str(&b, sig->name);
		dbc_sbuf_str(&b, "' has ");
		dbc_sbuf_uint(&b, sig->length_bits);
		dbc_sbuf_str(&b, ": ignored");
		return 0;
	}
	sig->value_type = vt == 1 ? DBC_VALUE_FLOAT : vt == 2 ? DBC_VALUE_DOUBLE : DBC_VALUE_INT;
	return 0;
}

static int p_mul_val(struct dbc_pstate *ps)
{
	struct dbc_vec v = { 0 };
	struct dbc_tok tid, tsig, tsw;
	uint64_t raw_id;
	long m, s;
	int rc = -1;

	P_TRY(p_uint(ps, &tid, UINT32_MAX, &raw_id, "a message id"));
	P_TRY(p_ident(ps, &tsig, "a signal name"));
	P_TRY(p_ident(ps, &tsw, "a multiplexer switch name"));
	for (;;) {
		struct dbc_mux_range *r = dbc_vec_push(&v, sizeof(*r));

		if (!r) {
			dbc_parse_nomem(ps);
			goto out_free;
		}
		if (p_int64(ps, &r->lo, "a range start") < 0 ||
		    p_punct(ps, '-', "'-' in the range") < 0 ||
		    p_int64(ps, &r->hi, "a range end") < 0)
			goto out_free;
		if (p_accept(ps, ','))
			continue;
		if (p_semicolon(ps) < 0)
			goto out_free;
		break;
	}
	m = p_ref_message(ps, &tid, raw_id, "SG_MUL_VAL_");
	s = p_ref_signal(ps, m, &tsig, "SG_MUL_VAL_");
	if (s >= 0) {
		struct dbc_sigx *x = &((struct dbc_sigx *)ps->sigx.data)[s];
		x->ranges = p_vec_to_arena(ps, &v, sizeof(struct dbc_mux_range));
		x->switch_name = p_strdup_tok(ps, &tsw);
		if (!x->ranges || !x->switch_name)
			goto out_free;
		x->n_ranges = (uint32_t)v.n;
		x->mul_line = tsw.line;
		x->mul_col = tsw.col;
	}
	rc = 0;
out_free:
	dbc_vec_free(&v);
	return rc;
}

/* ---- attributes ----------------------------------------------------------------------- */

static const struct {
	const char *word;
	enum dbc_object_kind kind;
} dbc_attr_kinds[] = {
	{ "BU_", DBC_OBJ_NODE },
	{ "BO_", DBC_OBJ_MESSAGE },
	{ "SG_", DBC_OBJ_SIGNAL },
	{ "EV_", DBC_OBJ_ENVVAR },
	{ "BU_SG_REL_", DBC_OBJ_REL_NODE_SIGNAL },
	{ "BU_BO_REL_", DBC_OBJ_REL_NODE_MESSAGE },
	{ "BU_EV_REL_", DBC_OBJ_REL_NODE_ENVVAR },
};

static int p_attr_type(struct dbc_pstate *ps, struct dbc_attr_def *d)
{
	struct dbc_tok t;

	P_TRY(p_ident(ps, &t, "an attribute type (INT, HEX, FLOAT, STRING or ENUM)"));
	if (dbc_tok_is(&t, "INT") || dbc_tok_is(&t, "HEX") || dbc_tok_is(&t, "FLOAT")) {
		d->type = dbc_tok_is(&t, "INT")	  ? DBC_ATTR_INT
			  : dbc_tok_is(&t, "HEX") ? DBC_ATTR_HEX
						  : DBC_ATTR_FLOAT;
		P_TRY(p_number(ps, &d->min, "the attribute minimum"));
		P_TRY(p_number(ps, &d->max, "the attribute maximum"));
		return p_semicolon(ps);
	}
	if (dbc_tok_is(&t, "STRING")) {
		d->type = DBC_ATTR_STRING;
		return p_semicolon(ps);
	}
	if (!dbc_tok_is(&t, "ENUM"))
		return p_expected(ps, &t, "an attribute type (INT, HEX, FLOAT, STRING or ENUM)");
	d->type = DBC_ATTR_ENUM;

	const char **names;
	P_TRY(p_token_list(ps, DBC_TOK_STRING, "an enum value string or ';'", &names, &d->n_enums));
	d->enums = names;
	return 0;
}

static int p_attr_def(struct dbc_pstate *ps, bool rel)
{
	struct dbc_attr_def d = { 0 };
	struct dbc_tok t = p_next(ps);

	d.kind = DBC_OBJ_NETWORK;
	if (t.kind == DBC_TOK_IDENT) {
		size_t i = rel ? 4 : 0, end = rel ? 7 : 4;

		for (; i < end && !dbc_tok_is(&t, dbc_attr_kinds[i].word); i++)
			;
		if (i == end)
			return p_expected(ps, &t,
					  rel ? "BU_SG_REL_, BU_BO_REL_ or BU_EV_REL_"
					      : "BU_, BO_, SG_, EV_ or an attribute name");
		d.kind = dbc_attr_kinds[i].kind;
		t = p_next(ps);
	} else if (rel) {
		return p_expected(ps, &t, "BU_SG_REL_, BU_BO_REL_ or BU_EV_REL_");
	}
	if (t.kind != DBC_TOK_STRING)
		return p_expected(ps, &t, "an attribute name string");
	d.line = t.line;
	if (!(d.name = p_strdup_tok(ps, &t)))
		return -1;
	P_TRY(p_attr_type(ps, &d));
	if (p_find_attr(ps, t.p, t.len) >= 0) {
		struct dbc_sbuf b = dbc_parse_warn_begin(ps, t.line, t.col, DBC_WARN_DUPLICATE);

		dbc_sbuf_str(&b, "duplicate attribute definition '");
		dbc_sbuf_str(&b, d.name);
		dbc_sbuf_str(&b, "', ignored");
		return 0;
	}
	struct dbc_attr_def *slot = dbc_vec_push(&ps->defs, sizeof(*slot));
	if (!slot)
		return dbc_parse_nomem(ps);
	*slot = d;
	if (dbc_htab_insert(&ps->def_idx, dbc_hash(t.p, t.len, 3), (uint32_t)ps->defs.n - 1) < 0)
		return dbc_parse_nomem(ps);
	return 0;
}

/* A value token: a signed number or a string. */
static int p_attr_value_tok(struct dbc_pstate *ps, struct dbc_tok *ret, double *num)
{
	const struct dbc_tok *pt = p_peek(ps);

	if (pt->kind == DBC_TOK_STRING) {
		*ret = p_next(ps);
		return 0;
	}
	*ret = *pt;
	return p_number(ps, num, "an attribute value (number or string)");
}

static void p_warn_attr(struct dbc_pstate *ps, const struct dbc_tok *t,
			const struct dbc_attr_def *d, const char *what)
{
	struct dbc_sbuf b = dbc_parse_warn_begin(ps, t->line, t->col, DBC_WARN_ATTR_VALUE);

	dbc_sbuf_str(&b, "value of attribute '");
	dbc_sbuf_str(&b, d->name);
	dbc_sbuf_str(&b, "' ");
	dbc_sbuf_str(&b, what);
}

/* Checks a value against its definition; false (after a warning) when it is unusable. */
static bool p_attr_convert(struct dbc_pstate *ps, const struct dbc_attr_def *d,
			   const struct dbc_tok *t, double num, struct dbc_attr_value *out)
{
	out->type = d->type;
	out->number = 0;
	out->text = NULL;
	if (d->type == DBC_ATTR_STRING) {
		if (t->kind != DBC_TOK_STRING)
			goto bad_type;
		out->text = p_strdup_tok(ps, t);
		return out->text != NULL;
	}
	if (d->type == DBC_ATTR_ENUM) {
		if (t->kind == DBC_TOK_STRING) {
			for (uint32_t i = 0; i < d->n_enums; i++) {
				if (strlen(d->enums[i]) == t->len &&
				    memcmp(d->enums[i], t->p, t->len) == 0) {
					out->number = i;
					out->text = d->enums[i];
					return true;
				}
			}
			goto bad_range;
		}
		if (num != floor(num) || num < 0 || num >= d->n_enums)
			goto bad_range;
		out->number = num;
		out->text = d->enums[(uint32_t)num];
		return true;
	}
	if (t->kind == DBC_TOK_STRING)
		goto bad_type;
	out->number = num;
	if (d->type != DBC_ATTR_FLOAT && num != floor(num))
		goto bad_type;
	if (d->min < d->max && (num < d->min || num > d->max))
		p_warn_attr(ps, t, d, "is out of its range (kept)");
	return true;
bad_type:
	p_warn_attr(ps, t, d, "does not match its type, ignored");
	return false;
bad_range:
	p_warn_attr(ps, t, d, "is not one of the enum's values, ignored");
	return false;
}

static long p_attr_lookup(struct dbc_pstate *ps, const struct dbc_tok *t)
{
	long d = p_find_attr(ps, t->p, t->len);

	if (d < 0) {
		struct dbc_sbuf b =
			dbc_parse_warn_begin(ps, t->line, t->col, DBC_WARN_UNKNOWN_ATTR);

		dbc_sbuf_str(&b, "attribute '");
		dbc_sbuf_mem(&b, t->p, t->len);
		dbc_sbuf_str(&b, "' has no BA_DEF_, ignored");
	}
	return d;
}

static int p_attr_default(struct dbc_pstate *ps)
{
	struct dbc_tok tname, tv;
	double num = 0;
	long d;

	P_TRY(p_string(ps, &tname, "an attribute name string"));
	P_TRY(p_attr_value_tok(ps, &tv, &num));
	P_TRY(p_semicolon(ps));
	d = p_attr_lookup(ps, &tname);
	if (d < 0)
		return 0;
	struct dbc_attr_def *def = &((struct dbc_attr_def *)ps->defs.data)[d];
	if (p_attr_convert(ps, def, &tv, num, &def->def))
		def->has_default = true;
	return ps->failed ? -1 : 0;
}

/* The object of a BA_: returns 1 with ret_kind/object filled, 0 to ignore, -1 on error. */
static int p_attr_object(struct dbc_pstate *ps, enum dbc_object_kind *ret_kind,
			 uint32_t *ret_object)
{
	const struct dbc_tok *pt = p_peek(ps);
	struct dbc_tok t, tid, tsig;
	uint64_t raw_id;
	long m, s, n;

	*ret_kind = DBC_OBJ_NETWORK;
	*ret_object = 0;
	if (pt->kind != DBC_TOK_IDENT)
		return 1;
	t = p_next(ps);
	if (dbc_tok_is(&t, "BU_") || dbc_tok_is(&t, "EV_")) {
		*ret_kind = dbc_tok_is(&t, "BU_") ? DBC_OBJ_NODE : DBC_OBJ_ENVVAR;
		P_TRY(p_ident(ps, &tsig, "a name"));
		if (*ret_kind == DBC_OBJ_ENVVAR)
			return 1;
		n = p_find_node(ps, tsig.p, tsig.len);
		if (n < 0) {
			struct dbc_sbuf b = dbc_parse_warn_begin(ps, tsig.line, tsig.col,
								 DBC_WARN_UNKNOWN_OBJECT);

			dbc_sbuf_str(&b, "BA_ names unknown node '");
			dbc_sbuf_mem(&b, tsig.p, tsig.len);
			dbc_sbuf_str(&b, "'");
			return 0;
		}
		*ret_object = (uint32_t)n;
		return 1;
	}
	if (!dbc_tok_is(&t, "BO_") && !dbc_tok_is(&t, "SG_"))
		return p_expected(ps, &t, "BU_, BO_, SG_, EV_ or a value");
	P_TRY(p_uint(ps, &tid, UINT32_MAX, &raw_id, "a message id"));
	if (dbc_tok_is(&t, "BO_")) {
		*ret_kind = DBC_OBJ_MESSAGE;
		m = p_ref_message(ps, &tid, raw_id, "BA_ BO_");
		*ret_object = (uint32_t)m;
		return m >= 0;
	}
	*ret_kind = DBC_OBJ_SIGNAL;
	P_TRY(p_ident(ps, &tsig, "a signal name"));
	m = p_ref_message(ps, &tid, raw_id, "BA_ SG_");
	s = p_ref_signal(ps, m, &tsig, "BA_ SG_");
	*ret_object = (uint32_t)s;
	return s >= 0;
}

/* The object of a BA_REL_: a node and a signal, message or environment variable. */
static int p_attr_rel_object(struct dbc_pstate *ps, enum dbc_object_kind *ret_kind,
			     uint32_t *ret_node, uint32_t *ret_object)
{
	struct dbc_tok t, tnode, tid, tsig;
	uint64_t raw_id;
	long m = -1, s, n;
	int known = 1;

	P_TRY(p_ident(ps, &t, "BU_SG_REL_, BU_BO_REL_ or BU_EV_REL_"));
	P_TRY(p_ident(ps, &tnode, "a node name"));
	n = p_find_node(ps, tnode.p, tnode.len);
	*ret_node = (uint32_t)n;
	*ret_object = 0;
	if (n < 0)
		known = 0;
	if (dbc_tok_is(&t, "BU_EV_REL_")) {
		*ret_kind = DBC_OBJ_REL_NODE_ENVVAR;
		P_TRY(p_ident(ps, &tsig, "an environment variable name"));
		return known;
	}
	if (dbc_tok_is(&t, "BU_BO_REL_")) {
		*ret_kind = DBC_OBJ_REL_NODE_MESSAGE;
		P_TRY(p_uint(ps, &tid, UINT32_MAX, &raw_id, "a message id"));
		m = p_ref_message(ps, &tid, raw_id, "BA_REL_");
		*ret_object = (uint32_t)m;
		return known && m >= 0;
	}
	if (!dbc_tok_is(&t, "BU_SG_REL_"))
		return p_expected(ps, &t, "BU_SG_REL_, BU_BO_REL_ or BU_EV_REL_");
	*ret_kind = DBC_OBJ_REL_NODE_SIGNAL;
	P_TRY(p_ident(ps, &t, "SG_"));
	if (!dbc_tok_is(&t, "SG_"))
		return p_expected(ps, &t, "SG_");
	P_TRY(p_uint(ps, &tid, UINT32_MAX, &raw_id, "a message id"));
	P_TRY(p_ident(ps, &tsig, "a signal name"));
	m = p_ref_message(ps, &tid, raw_id, "BA_REL_");
	s = p_ref_signal(ps, m, &tsig, "BA_REL_");
	*ret_object = (uint32_t)s;
	return known && s >= 0;
}

static int p_attr(struct dbc_pstate *ps, bool rel)
{
	struct dbc_attr_set set = { 0 };
	struct dbc_tok tname, tv;
	double num = 0;
	int known;
	long d;

	P_TRY(p_string(ps, &tname, "an attribute name string"));
	if (rel)
		known = p_attr_rel_object(ps, &set.kind, &set.object, &set.object2);
	else
		known = p_attr_object(ps, &set.kind, &set.object);
	P_TRY(known);
	P_TRY(p_attr_value_tok(ps, &tv, &num));
	P_TRY(p_semicolon(ps));
	if (!known)
		return 0;
	d = p_attr_lookup(ps, &tname);
	if (d < 0)
		return 0;
	const struct dbc_attr_def *def = &((struct dbc_attr_def *)ps->defs.data)[d];
	if (def->kind != set.kind) {
		struct dbc_sbuf b =
			dbc_parse_warn_begin(ps, tname.line, tname.col, DBC_WARN_ATTR_VALUE);

		dbc_sbuf_str(&b, "attribute '");
		dbc_sbuf_str(&b, def->name);
		dbc_sbuf_str(&b, "' is set on the wrong kind of object, ignored");
		return 0;
	}
	set.def = (uint32_t)d;
	if (!p_attr_convert(ps, def, &tv, num, &set.value))
		return ps->failed ? -1 : 0;
	struct dbc_attr_set *slot = dbc_vec_push(&ps->sets, sizeof(*slot));
	if (!slot)
		return dbc_parse_nomem(ps);
	*slot = set;
	return 0;
}

static int p_dispatch(struct dbc_pstate *ps, const struct dbc_tok *t)
{
	if (dbc_tok_is(t, "BO_"))
		return p_message(ps, t);
	if (dbc_tok_is(t, "SG_"))
		return p_signal(ps, t);
	if (dbc_tok_is(t, "CM_"))
		return p_comment(ps);
	if (dbc_tok_is(t, "VAL_"))
		return p_val(ps);
	if (dbc_tok_is(t, "BA_"))
		return p_attr(ps, false);
	if (dbc_tok_is(t, "BA_REL_"))
		return p_attr(ps, true);
	if (dbc_tok_is(t, "BA_DEF_"))
		return p_attr_def(ps, false);
	if (dbc_tok_is(t, "BA_DEF_REL_"))
		return p_attr_def(ps, true);
	if (dbc_tok_is(t, "BA_DEF_DEF_") || dbc_tok_is(t, "BA_DEF_DEF_REL_"))
		return p_attr_default(ps);
	if (dbc_tok_is(t, "SIG_VALTYPE_"))
		return p_sig_valtype(ps);
	if (dbc_tok_is(t, "SG_MUL_VAL_"))
		return p_mul_val(ps);
	if (dbc_tok_is(t, "BO_TX_BU_"))
		return p_tx_bu(ps);
	if (dbc_tok_is(t, "VAL_TABLE_"))
		return p_val_table(ps);
	if (dbc_tok_is(t, "BU_"))
		return p_bu(ps);
	if (dbc_tok_is(t, "BS_"))
		return p_bs(ps);
	if (dbc_tok_is(t, "NS_"))
		return p_ns(ps);
	if (dbc_tok_is(t, "VERSION"))
		return p_version(ps);
	if (dbc_parse_is_keyword(t)) {
		/*
		 * EV_, ENVVAR_DATA_, SIG_GROUP_, SGTYPE_, SIG_TYPE_REF_, CAT_DEF_, ... carry nothing
		 * the codec uses: their tokens are checked up to the closing ';'.
		 */
		for (;;) {
			struct dbc_tok u = p_next(ps);

			if (dbc_tok_punct(&u, ';'))
				return 0;
			if (u.kind == DBC_TOK_EOF || u.kind == DBC_TOK_BAD)
				return p_expected(ps, &u, "';' to end the section");
		}
	}
	return p_expected(ps, t, "a DBC keyword");
}

int dbc_parse_statements(struct dbc_pstate *ps)
{
	ps->cur_msg = -1;
	for (;;) {
		struct dbc_tok t = p_next(ps);

		if (t.kind == DBC_TOK_EOF)
			return ps->failed ? -1 : 0;
		if (t.kind != DBC_TOK_IDENT)
			return p_expected(ps, &t, "a DBC keyword");
		if (!dbc_tok_is(&t, "SG_") && !dbc_tok_is(&t, "BO_"))
			ps->cur_msg = -1;
		P_TRY(p_dispatch(ps, &t));
		if (ps->failed)
			return -1;
	}
}

static void p_state_free(struct dbc_pstate *ps)
{
	dbc_vec_free(&ps->msgx);
	dbc_vec_free(&ps->sigx);
	dbc_vec_free(&ps->warnings);
	dbc_htab_free(&ps->id_idx);
	dbc_htab_free(&ps->msg_name_idx);
	dbc_htab_free(&ps->sig_idx);
	dbc_htab_free(&ps->node_idx);
	dbc_htab_free(&ps->def_idx);
}

static void p_db_arrays_free(struct dbc_pstate *ps)
{
	dbc_vec_free(&ps->msgs);
	dbc_vec_free(&ps->sigs);
	dbc_vec_free(&ps->nodes);
	dbc_vec_free(&ps->defs);
	dbc_vec_free(&ps->sets);
}

static size_t p_htab_bytes(size_t n)
{
	size_t cap = 64;

	while (cap < 2 * n + 2)
		cap *= 2;
	return cap * 2 * sizeof(uint32_t);
}

typedef unsigned char p_v16 __attribute__((vector_size(16)));

/*
 * Counts the '|' bytes and the "BO_" strings of the text, 16 bytes at a time (vector
 * extensions of gcc and clang: SSE2 or NEON code, no intrinsics). Lanes count down from 0 in
 * signed bytes, so each block is summed before 128 steps.
 */
static void p_count(const char *text, size_t len, size_t *ret_pipes, size_t *ret_bo)
{
	size_t pipes = 0, bo = 0, i = 0;

	while (i + 18 <= len) {
		p_v16 ap = { 0 }, ab = { 0 };

		for (int k = 0; k < 127 && i + 18 <= len; k++, i += 16) {
			p_v16 a, b, c;

			memcpy(&a, text + i, 16);
			memcpy(&b, text + i + 1, 16);
			memcpy(&c, text + i + 2, 16);
			ap += (p_v16)(a == '|');
			ab += (p_v16)((a == 'B') & (b == 'O') & (c == '_'));
		}
		for (int l = 0; l < 16; l++) {
			pipes += (unsigned char)(0 - ap[l]);
			bo += (unsigned char)(0 - ab[l]);
		}
	}
	for (; i < len; i++) {
		pipes += text[i] == '|';
		bo += i + 2 < len && text[i] == 'B' && text[i + 1] == 'O' && text[i + 2] == '_';
	}
	*ret_pipes = pipes;
	*ret_bo = bo;
}

/*
 * Sizes the pool from the text and carves the big arrays and the name tables out of it, so
 * that they never move or grow. Every SG_ has two '|' and every BO_ statement a "BO_", which
 * bounds the counts (strings, comments and references only make the bounds looser).
 */
static int p_state_init(struct dbc_pstate *ps, const char *text, size_t len)
{
	struct dbc_arena *a = &ps->db->arena;
	size_t pipes, bo, n_sig, n_msg, size;

	p_count(text, len, &pipes, &bo);
	n_sig = pipes / 2 + 16;
	n_msg = (bo < len / 12 ? bo : len / 12) + 16;
	size = n_sig * (sizeof(struct dbc_signal) + sizeof(struct dbc_sigx)) +
	       n_msg * (sizeof(struct dbc_message) + sizeof(struct dbc_msgx)) +
	       p_htab_bytes(n_sig) + 2 * p_htab_bytes(n_msg) + 16 * 6 + len + 64 * 1024;
	if (dbc_arena_init_pool(a, size, ps->alloc_large) < 0)
		return -1;
	if (dbc_vec_reserve_arena(&ps->sigs, a, sizeof(struct dbc_signal), n_sig) < 0 ||
	    dbc_vec_reserve_arena(&ps->sigx, a, sizeof(struct dbc_sigx), n_sig) < 0 ||
	    dbc_vec_reserve_arena(&ps->msgs, a, sizeof(struct dbc_message), n_msg) < 0 ||
	    dbc_vec_reserve_arena(&ps->msgx, a, sizeof(struct dbc_msgx), n_msg) < 0 ||
	    dbc_htab_init_arena(&ps->sig_idx, a, n_sig) < 0 ||
	    dbc_htab_init_arena(&ps->id_idx, a, n_msg) < 0 ||
	    dbc_htab_init_arena(&ps->msg_name_idx, a, n_msg) < 0)
		return -1;
	return 0;
}

void dbc_free(struct dbc_db *db)
{
	if (!db)
		return;
	if (!db->messages_in_arena)
		free(db->messages);
	if (!db->signals_in_arena)
		free(db->signals);
	free(db->nodes);
	free(db->attr_defs);
	free(db->attr_sets);
	free(db->by_id);
	free(db->id_slots);
	free(db->by_name);
	dbc_arena_free(&db->arena);
	free(db);
}

void dbc_report_free(struct dbc_report *report)
{
	if (!report)
		return;
	free(report->warnings);
	report->warnings = NULL;
	report->n_warnings = 0;
}

int dbc_parse(const char *text, size_t len, const struct dbc_parse_opts *opts,
	      struct dbc_db **ret_db, struct dbc_report *report)
{
	struct dbc_pstate *ps = calloc(1, sizeof(*ps));
	int rc;

	*ret_db = NULL;
	if (report)
		memset(report, 0, sizeof(*report));
	if (!ps)
		return -ENOMEM;
	ps->strict = opts && opts->strict;
	ps->alloc_large = opts ? opts->alloc_large : NULL;
	ps->max_warnings = opts && opts->max_warnings ? opts->max_warnings : 1000;
	ps->db = calloc(1, sizeof(*ps->db));
	if (!ps->db) {
		free(ps);
		return -ENOMEM;
	}
	ps->db->version = "";
	dbc_lex_init(&ps->lx, text ? text : "", text ? len : 0);
	if (p_state_init(ps, text ? text : "", text ? len : 0) < 0) {
		p_state_free(ps);
		p_db_arrays_free(ps);
		dbc_free(ps->db);
		free(ps);
		return -ENOMEM;
	}
	rc = dbc_parse_statements(ps);
	if (rc == 0)
		rc = dbc_model_finish(ps);
	if (rc == 0 && ps->strict && ps->warnings.n) {
		ps->failed = true;
		ps->error = ((struct dbc_diag *)ps->warnings.data)[0];
		rc = -1;
	}
	if (rc == 0) {
		*ret_db = ps->db;
		ps->db = NULL;
	} else {
		p_db_arrays_free(ps);
		dbc_free(ps->db);
		ps->db = NULL;
	}
	if (report) {
		report->failed = rc != 0;
		report->error = ps->error;
		report->warnings = ps->warnings.data;
		report->n_warnings = ps->warnings.n;
		report->n_warnings_dropped = ps->n_warnings_dropped;
		ps->warnings.data = NULL;
		ps->warnings.n = ps->warnings.cap = 0;
	}
	rc = rc == 0 ? 0 : ps->nomem ? -ENOMEM : -EINVAL;
	p_state_free(ps);
	free(ps);
	return rc;
}
