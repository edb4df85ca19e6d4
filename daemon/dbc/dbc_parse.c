/* SPDX-License-Identifier: MIT */
/*
 * dbc_parse.c: the DBC grammar. Reads the statements of a DBC text in any order and builds
 * the database arrays, collecting warnings; a syntax error stops the parse and frees
 * everything, so a caller never sees a partial database. Here: the statement loop, the
 * network sections (VERSION, NS_, BS_, BU_, VAL_TABLE_), messages and signals, and the
 * life cycle of the database. Elsewhere: the token readers (dbc_pstate.c), diagnostics
 * (dbc_diag.c), the reference sections (dbc_ref.c), attributes (dbc_attr.c), the model-wide
 * checks and indices (dbc_model.c) and the look-ups (dbc_lookup.c). Pure: no I/O, no logging;
 * allocation is proportional to the input.
 */
#include "dbc/dbc.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "dbc/dbc_attr.h"
#include "dbc/dbc_model.h"
#include "dbc/dbc_pstate.h"
#include "dbc/dbc_ref.h"

/* ---- sections ------------------------------------------------------------------------- */

static int p_version(struct dbc_pstate *ps)
{
	struct dbc_tok t;

	DBC_TRY(dbc_pstate_string(ps, &t, "a version string"));
	ps->db->version = dbc_pstate_strdup_tok(ps, &t);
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

	DBC_TRY(dbc_pstate_punct(ps, ':', "':' after NS_"));
	ns_line = ps->lx.line; /* of the ':' (nothing is peeked yet) */
	for (;;) {
		const struct dbc_tok *t = dbc_pstate_peek(ps);

		if (!dbc_lex_is_keyword(t) || dbc_tok_is(t, "VERSION") || dbc_tok_is(t, "BS_") ||
		    dbc_tok_is(t, "BU_") || dbc_tok_is(t, "BO_") || dbc_tok_is(t, "NS_"))
			return 0;
		if (t->col == 1 && t->line != ns_line)
			return 0;
		/* Look one token further on a copy of the lexer. */
		struct dbc_lex ahead = ps->lx;
		ahead.has_peeked = false;
		struct dbc_tok u = dbc_lex_scan(&ahead);
		if (u.kind != DBC_TOK_EOF && u.line == t->line && !dbc_lex_is_keyword(&u))
			return 0;
		dbc_pstate_next(ps);
	}
}

static int p_bs(struct dbc_pstate *ps)
{
	double v;

	DBC_TRY(dbc_pstate_punct(ps, ':', "':' after BS_"));
	if (dbc_pstate_peek(ps)->kind != DBC_TOK_NUMBER)
		return 0;
	DBC_TRY(dbc_pstate_number(ps, &v, "a baud rate"));
	DBC_TRY(dbc_pstate_punct(ps, ':', "':' after the baud rate"));
	DBC_TRY(dbc_pstate_number(ps, &v, "BTR1"));
	DBC_TRY(dbc_pstate_punct(ps, ',', "','"));
	return dbc_pstate_number(ps, &v, "BTR2");
}

static int p_bu(struct dbc_pstate *ps)
{
	DBC_TRY(dbc_pstate_punct(ps, ':', "':' after BU_"));
	for (;;) {
		const struct dbc_tok *pt = dbc_pstate_peek(ps);

		if (pt->kind != DBC_TOK_IDENT || dbc_lex_is_keyword(pt))
			return 0;
		struct dbc_tok t = dbc_pstate_next(ps);
		uint32_t h = dbc_hash(t.p, t.len, 1);

		if (dbc_pstate_find_node(ps, t.p, t.len) >= 0) {
			struct strbuf b =
				dbc_diag_warn_begin(&ps->diag, t.line, t.col, DBC_WARN_DUPLICATE);

			strbuf_str(&b, "duplicate node '");
			strbuf_mem(&b, t.p, t.len);
			strbuf_str(&b, "'");
			continue;
		}
		const char **slot = dbc_vec_push(&ps->nodes, sizeof(*slot));
		if (!slot || !(*slot = dbc_pstate_strdup_tok(ps, &t)))
			return dbc_pstate_nomem(ps);
		if (dbc_htab_insert(&ps->node_idx, h, (uint32_t)ps->nodes.n - 1) < 0)
			return dbc_pstate_nomem(ps);
	}
}

static int p_val_table(struct dbc_pstate *ps)
{
	const struct dbc_value_desc *vals;
	struct dbc_tok name;
	uint32_t n;

	DBC_TRY(dbc_pstate_ident(ps, &name, "a value table name"));
	return dbc_ref_value_list(ps, &vals, &n);
}

static int p_message(struct dbc_pstate *ps, const struct dbc_tok *kw)
{
	struct dbc_tok tid, tname, tlen;
	uint64_t raw_id, len;
	uint32_t id;
	bool ext;

	(void)kw;
	DBC_TRY(dbc_pstate_uint(ps, &tid, UINT32_MAX, &raw_id, "a message id"));
	DBC_TRY(dbc_pstate_ident(ps, &tname, "a message name"));
	DBC_TRY(dbc_pstate_punct(ps, ':', "':' after the message name"));
	DBC_TRY(dbc_pstate_uint(ps, &tlen, UINT32_MAX, &len, "a message length"));
	if (len > DBC_MAX_FRAME_BYTES) {
		struct strbuf b = dbc_diag_error_begin(&ps->diag, tlen.line, tlen.col);

		strbuf_str(&b, "message length ");
		strbuf_uint(&b, len);
		strbuf_str(&b, " is more than 64 bytes");
		return -1;
	}
	/* The transmitter is optional; it is on the same line when present. */
	const struct dbc_tok *pt = dbc_pstate_peek(ps);
	struct dbc_tok ttx = { 0 };
	if (pt->kind == DBC_TOK_IDENT && pt->line == tlen.line && !dbc_lex_is_keyword(pt))
		ttx = dbc_pstate_next(ps);

	if (tname.len == 27 && memcmp(tname.p, "VECTOR__INDEPENDENT_SIG_MSG", 27) == 0) {
		ps->has_pseudo = true;
		ps->pseudo_raw_id = (uint32_t)raw_id;
		ps->cur_msg = -2;
		return 0;
	}
	ext = raw_id & 0x80000000u;
	id = (uint32_t)raw_id & 0x7fffffffu;
	if (id > 0x1fffffffu) {
		struct strbuf b = dbc_diag_error_begin(&ps->diag, tid.line, tid.col);

		strbuf_str(&b, "message id ");
		strbuf_hex(&b, id);
		strbuf_str(&b, " of '");
		strbuf_mem(&b, tname.p, tname.len);
		strbuf_str(&b, "' is more than 29 bits");
		return -1;
	}
	if (!ext && id > 0x7ff) {
		struct strbuf b =
			dbc_diag_warn_begin(&ps->diag, tid.line, tid.col, DBC_WARN_STANDARD_ID_29);

		strbuf_str(&b, "standard id ");
		strbuf_hex(&b, id);
		strbuf_str(&b, " of '");
		strbuf_mem(&b, tname.p, tname.len);
		strbuf_str(&b, "' is more than 11 bits: taken as a 29-bit id");
		ext = true;
	}
	uint32_t nh = dbc_hash(tname.p, tname.len, 2);
	if (dbc_pstate_find_message_name(ps, tname.p, tname.len, nh) >= 0) {
		struct strbuf b =
			dbc_diag_warn_begin(&ps->diag, tname.line, tname.col, DBC_WARN_DUPLICATE);

		strbuf_str(&b, "duplicate message name '");
		strbuf_mem(&b, tname.p, tname.len);
		strbuf_str(&b, "'");
	}

	struct dbc_message *m = dbc_vec_push(&ps->msgs, sizeof(*m));
	struct dbc_msgx *x = dbc_vec_push(&ps->msgx, sizeof(*x));
	if (!m || !x)
		return dbc_pstate_nomem(ps);
	uint32_t mi = (uint32_t)ps->msgs.n - 1;
	m->name = dbc_pstate_strdup_tok(ps, &tname);
	m->transmitter = ttx.kind ? dbc_pstate_strdup_tok(ps, &ttx) : "";
	if (!m->name || !m->transmitter)
		return -1;
	m->id = id;
	m->extended = ext;
	m->length = (uint8_t)len;
	m->line = tid.line;
	x->raw_id = (uint32_t)raw_id;
	x->first_signal = (uint32_t)ps->sigs.n;
	if (dbc_htab_insert(&ps->id_idx, dbc_pstate_id_hash((uint32_t)raw_id), mi) < 0 ||
	    dbc_htab_insert(&ps->msg_name_idx, nh, mi) < 0)
		return dbc_pstate_nomem(ps);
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
		struct strbuf b = dbc_diag_warn_begin(&ps->diag, t->line, t->col, DBC_WARN_MUX);

		strbuf_str(&b, "multiplexer indicator 'm' without a value: taken as a plain "
			       "signal");
		return 0;
	}
	return dbc_diag_expected(&ps->diag, t, "a multiplexer indicator (M, mN or mNM) or ':'");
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
		const struct dbc_tok *pt = dbc_pstate_peek(ps);

		if (dbc_tok_punct(pt, ',') && pt->line == line) {
			dbc_pstate_next(ps);
			after_comma = true;
			continue;
		}
		if (pt->kind != DBC_TOK_IDENT || dbc_lex_is_keyword(pt) ||
		    (pt->line != line && !after_comma))
			break;
		struct dbc_tok t = dbc_pstate_next(ps);
		const char **slot = dbc_vec_push(&v, sizeof(*slot));

		line = t.line;
		after_comma = false;
		if (!slot) {
			dbc_pstate_nomem(ps);
			goto out_free;
		}
		long node = dbc_pstate_find_node(ps, t.p, t.len);
		*slot = node >= 0 ? ((const char **)ps->nodes.data)[node]
				  : dbc_pstate_strdup_tok(ps, &t);
		if (!*slot)
			goto out_free;
	}
	s->n_receivers = (uint32_t)v.n;
	if (v.n && v.n == ps->n_last_receivers &&
	    memcmp(v.data, ps->last_receivers, v.n * sizeof(const char *)) == 0) {
		s->receivers = ps->last_receivers;
	} else {
		s->receivers = dbc_pstate_vec_to_arena(ps, &v, sizeof(const char *));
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
		struct strbuf b = dbc_diag_error_begin(&ps->diag, kw->line, kw->col);

		strbuf_str(&b, "SG_ outside a message (no BO_ before it)");
		return -1;
	}
	DBC_TRY(dbc_pstate_ident(ps, &tname, "a signal name"));
	t = dbc_pstate_next(ps);
	if (t.kind == DBC_TOK_IDENT) {
		DBC_TRY(p_mux_indicator(ps, &t, &tmp, &tmpx));
		t = dbc_pstate_next(ps);
	}
	if (!dbc_tok_punct(&t, ':'))
		return dbc_diag_expected(&ps->diag, &t, "':' after the signal name");
	DBC_TRY(dbc_pstate_uint(ps, &tstart, 65535, &start, "a start bit"));
	DBC_TRY(dbc_pstate_punct(ps, '|', "'|' after the start bit"));
	DBC_TRY(dbc_pstate_uint(ps, &tlen, 255, &len, "a signal length"));
	if (len < 1 || len > 64) {
		struct strbuf b = dbc_diag_error_begin(&ps->diag, tlen.line, tlen.col);

		strbuf_str(&b, "signal length ");
		strbuf_uint(&b, len);
		strbuf_str(&b, " is not in 1..64");
		return -1;
	}
	DBC_TRY(dbc_pstate_punct(ps, '@', "'@' after the signal length"));
	DBC_TRY(dbc_pstate_uint(ps, &t, 1, &order, "byte order 0 (Motorola) or 1 (Intel)"));
	t = dbc_pstate_next(ps);
	if (!dbc_tok_punct(&t, '+') && !dbc_tok_punct(&t, '-'))
		return dbc_diag_expected(&ps->diag, &t, "'+' or '-' after the byte order");
	sign = t.p[0];
	DBC_TRY(dbc_pstate_punct(ps, '(', "'(' before the factor"));
	DBC_TRY(dbc_pstate_number(ps, &tmp.factor, "a factor"));
	DBC_TRY(dbc_pstate_punct(ps, ',', "',' after the factor"));
	DBC_TRY(dbc_pstate_number(ps, &tmp.offset, "an offset"));
	DBC_TRY(dbc_pstate_punct(ps, ')', "')' after the offset"));
	DBC_TRY(dbc_pstate_punct(ps, '[', "'[' before the minimum"));
	DBC_TRY(dbc_pstate_number(ps, &tmp.min, "a minimum"));
	DBC_TRY(dbc_pstate_punct(ps, '|', "'|' after the minimum"));
	DBC_TRY(dbc_pstate_number(ps, &tmp.max, "a maximum"));
	DBC_TRY(dbc_pstate_punct(ps, ']', "']' after the maximum"));
	DBC_TRY(dbc_pstate_string(ps, &tunit, "a unit string"));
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
	tmp.unit = dbc_pstate_strdup_tok(ps, &tunit);
	tmp.name = dbc_pstate_strdup_tok(ps, &tname);
	if (!tmp.unit || !tmp.name)
		return -1;
	tmpx.msg = (uint32_t)ps->cur_msg;
	DBC_TRY(p_receivers(ps, &tmp, unit_end_line));

	if (dbc_pstate_find_signal(ps, tmpx.msg, tname.p, tname.len) >= 0) {
		struct strbuf b =
			dbc_diag_warn_begin(&ps->diag, tname.line, tname.col, DBC_WARN_DUPLICATE);

		strbuf_str(&b, "duplicate signal '");
		strbuf_str(&b, tmp.name);
		strbuf_str(&b, "' in message '");
		strbuf_str(&b, ((struct dbc_message *)ps->msgs.data)[tmpx.msg].name);
		strbuf_str(&b, "'");
	}
	s = dbc_vec_push(&ps->sigs, sizeof(*s));
	x = dbc_vec_push(&ps->sigx, sizeof(*x));
	if (!s || !x)
		return dbc_pstate_nomem(ps);
	*s = tmp;
	*x = tmpx;
	if (dbc_htab_insert(&ps->sig_idx, dbc_hash(tname.p, tname.len, tmpx.msg + 7),
			    (uint32_t)ps->sigs.n - 1) < 0)
		return dbc_pstate_nomem(ps);
	((struct dbc_msgx *)ps->msgx.data)[tmpx.msg].n_signals++;
	return 0;
}

static int p_dispatch(struct dbc_pstate *ps, const struct dbc_tok *t)
{
	if (dbc_tok_is(t, "BO_"))
		return p_message(ps, t);
	if (dbc_tok_is(t, "SG_"))
		return p_signal(ps, t);
	if (dbc_tok_is(t, "CM_"))
		return dbc_ref_parse_comment(ps);
	if (dbc_tok_is(t, "VAL_"))
		return dbc_ref_parse_val(ps);
	if (dbc_tok_is(t, "BA_"))
		return dbc_attr_parse_value(ps, false);
	if (dbc_tok_is(t, "BA_REL_"))
		return dbc_attr_parse_value(ps, true);
	if (dbc_tok_is(t, "BA_DEF_"))
		return dbc_attr_parse_def(ps, false);
	if (dbc_tok_is(t, "BA_DEF_REL_"))
		return dbc_attr_parse_def(ps, true);
	if (dbc_tok_is(t, "BA_DEF_DEF_") || dbc_tok_is(t, "BA_DEF_DEF_REL_"))
		return dbc_attr_parse_default(ps);
	if (dbc_tok_is(t, "SIG_VALTYPE_"))
		return dbc_ref_parse_sig_valtype(ps);
	if (dbc_tok_is(t, "SG_MUL_VAL_"))
		return dbc_ref_parse_mul_val(ps);
	if (dbc_tok_is(t, "BO_TX_BU_"))
		return dbc_ref_parse_tx_bu(ps);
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
	if (dbc_lex_is_keyword(t)) {
		/*
		 * EV_, ENVVAR_DATA_, SIG_GROUP_, SGTYPE_, SIG_TYPE_REF_, CAT_DEF_, ... carry nothing
		 * the codec uses: their tokens are checked up to the closing ';'.
		 */
		for (;;) {
			struct dbc_tok u = dbc_pstate_next(ps);

			if (dbc_tok_punct(&u, ';'))
				return 0;
			if (u.kind == DBC_TOK_EOF || u.kind == DBC_TOK_BAD)
				return dbc_diag_expected(&ps->diag, &u, "';' to end the section");
		}
	}
	return dbc_diag_expected(&ps->diag, t, "a DBC keyword");
}

static int p_statements(struct dbc_pstate *ps)
{
	ps->cur_msg = -1;
	for (;;) {
		struct dbc_tok t = dbc_pstate_next(ps);

		if (t.kind == DBC_TOK_EOF)
			return ps->diag.failed ? -1 : 0;
		if (t.kind != DBC_TOK_IDENT)
			return dbc_diag_expected(&ps->diag, &t, "a DBC keyword");
		if (!dbc_tok_is(&t, "SG_") && !dbc_tok_is(&t, "BO_"))
			ps->cur_msg = -1;
		DBC_TRY(p_dispatch(ps, &t));
		if (ps->diag.failed)
			return -1;
	}
}

static void p_state_free(struct dbc_pstate *ps)
{
	dbc_vec_free(&ps->msgx);
	dbc_vec_free(&ps->sigx);
	dbc_diag_free(&ps->diag);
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
	if (dbc_arena_init_pool(a, size, ps->diag.alloc_large) < 0)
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
	ps->diag.alloc_large = opts ? opts->alloc_large : NULL;
	ps->diag.cur_line = &ps->lx.line;
	ps->diag.max_warnings = opts && opts->max_warnings ? opts->max_warnings : 1000;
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
	rc = p_statements(ps);
	if (rc == 0)
		rc = dbc_model_finish(ps);
	if (rc == 0 && ps->strict && ps->diag.warnings.n) {
		ps->diag.failed = true;
		ps->diag.error = ((struct dbc_diag *)ps->diag.warnings.data)[0];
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
		report->error = ps->diag.error;
		report->warnings = ps->diag.warnings.data;
		report->n_warnings = ps->diag.warnings.n;
		report->n_warnings_dropped = ps->diag.n_warnings_dropped;
		ps->diag.warnings.data = NULL;
		ps->diag.warnings.n = ps->diag.warnings.cap = 0;
	}
	rc = rc == 0 ? 0 : ps->diag.nomem ? -ENOMEM : -EINVAL;
	p_state_free(ps);
	free(ps);
	return rc;
}
