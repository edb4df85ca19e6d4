/* SPDX-License-Identifier: MIT */
/*
 * dbc_ref.c: the sections that refer to messages and signals by id and name: CM_ (comments),
 * VAL_ (value descriptions), SIG_VALTYPE_ (float and double signals), SG_MUL_VAL_ (extended
 * multiplexing) and BO_TX_BU_ (senders), and the resolution of such a reference, which warns
 * and ignores the section when it names nothing known. Pure: no I/O, no logging.
 */
#include "dbc/dbc_ref.h"

#include <string.h>

long dbc_ref_message(struct dbc_pstate *ps, const struct dbc_tok *t, uint64_t raw_id,
		     const char *stmt)
{
	long m = raw_id <= UINT32_MAX ? dbc_pstate_find_msg_raw(ps, (uint32_t)raw_id) : -1;

	if (m >= 0)
		return m;
	if (ps->has_pseudo && raw_id == ps->pseudo_raw_id)
		return -2;
	struct strbuf b = dbc_diag_warn_begin(&ps->diag, t->line, t->col, DBC_WARN_UNKNOWN_OBJECT);
	strbuf_str(&b, stmt);
	strbuf_str(&b, " names unknown message id ");
	strbuf_uint(&b, raw_id);
	return -1;
}

long dbc_ref_signal(struct dbc_pstate *ps, long msg, const struct dbc_tok *t, const char *stmt)
{
	long s;

	if (msg < 0)
		return -1;
	s = dbc_pstate_find_signal(ps, (uint32_t)msg, t->p, t->len);
	if (s >= 0)
		return s;
	struct strbuf b = dbc_diag_warn_begin(&ps->diag, t->line, t->col, DBC_WARN_UNKNOWN_OBJECT);
	strbuf_str(&b, stmt);
	strbuf_str(&b, " names unknown signal '");
	strbuf_mem(&b, t->p, t->len);
	strbuf_str(&b, "' of message '");
	strbuf_str(&b, ((struct dbc_message *)ps->msgs.data)[msg].name);
	strbuf_str(&b, "'");
	return -1;
}

int dbc_ref_value_list(struct dbc_pstate *ps, const struct dbc_value_desc **ret, uint32_t *ret_n)
{
	struct dbc_vec v = { 0 };
	int rc = -1;

	for (;;) {
		const struct dbc_tok *pt = dbc_pstate_peek(ps);
		struct dbc_value_desc *d;
		struct dbc_tok t;

		if (dbc_tok_punct(pt, ';')) {
			dbc_pstate_next(ps);
			break;
		}
		if (dbc_pstate_missing_semicolon(ps))
			break;
		d = dbc_vec_push(&v, sizeof(*d));
		if (!d) {
			dbc_pstate_nomem(ps);
			goto out_free;
		}
		if (dbc_pstate_int64(ps, &d->raw, "a value or ';'") < 0 ||
		    dbc_pstate_string(ps, &t, "a value description") < 0)
			goto out_free;
		d->text = dbc_pstate_strdup_tok(ps, &t);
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
	*ret = dbc_pstate_vec_to_arena(ps, &v, sizeof(struct dbc_value_desc));
	if (v.n && !*ret)
		goto out_free;
	rc = 0;
out_free:
	dbc_vec_free(&v);
	return rc;
}

int dbc_ref_parse_tx_bu(struct dbc_pstate *ps)
{
	struct dbc_tok tid;
	const char **names;
	uint64_t raw_id;
	uint32_t n;
	long m;

	DBC_TRY(dbc_pstate_uint(ps, &tid, UINT32_MAX, &raw_id, "a message id"));
	DBC_TRY(dbc_pstate_punct(ps, ':', "':' after the message id"));
	m = dbc_ref_message(ps, &tid, raw_id, "BO_TX_BU_");
	DBC_TRY(dbc_pstate_token_list(ps, DBC_TOK_IDENT, "a node name or ';'", &names, &n));
	if (m >= 0) {
		struct dbc_message *msg = &((struct dbc_message *)ps->msgs.data)[m];

		msg->senders = names;
		msg->n_senders = n;
	}
	return 0;
}

int dbc_ref_parse_comment(struct dbc_pstate *ps)
{
	struct dbc_tok t = dbc_pstate_next(ps), text, tid, tsig;
	uint64_t raw_id;
	long m, s;

	if (t.kind == DBC_TOK_STRING)
		return dbc_pstate_semicolon(ps);
	if (dbc_tok_is(&t, "BU_") || dbc_tok_is(&t, "EV_")) {
		DBC_TRY(dbc_pstate_ident(ps, &tsig, "a name"));
		DBC_TRY(dbc_pstate_string(ps, &text, "a comment string"));
		return dbc_pstate_semicolon(ps);
	}
	if (dbc_tok_is(&t, "BO_")) {
		DBC_TRY(dbc_pstate_uint(ps, &tid, UINT32_MAX, &raw_id, "a message id"));
		DBC_TRY(dbc_pstate_string(ps, &text, "a comment string"));
		m = dbc_ref_message(ps, &tid, raw_id, "CM_ BO_");
		if (m >= 0) {
			struct dbc_message *msg = &((struct dbc_message *)ps->msgs.data)[m];

			if (!(msg->comment = dbc_pstate_strdup_tok(ps, &text)))
				return -1;
		}
		return dbc_pstate_semicolon(ps);
	}
	if (!dbc_tok_is(&t, "SG_"))
		return dbc_diag_expected(&ps->diag, &t,
					 "BU_, BO_, SG_, EV_ or a comment string after CM_");
	DBC_TRY(dbc_pstate_uint(ps, &tid, UINT32_MAX, &raw_id, "a message id"));
	tsig = dbc_pstate_next(ps);
	if (tsig.kind == DBC_TOK_STRING) {
		/* "CM_ SG_ 304 "text";": real files have it; the comment belongs to nothing. */
		struct strbuf b = dbc_diag_warn_begin(&ps->diag, tsig.line, tsig.col,
						      DBC_WARN_UNKNOWN_OBJECT);

		strbuf_str(&b, "signal comment without a signal name, ignored");
		return dbc_pstate_semicolon(ps);
	}
	if (tsig.kind != DBC_TOK_IDENT)
		return dbc_diag_expected(&ps->diag, &tsig, "a signal name");
	DBC_TRY(dbc_pstate_string(ps, &text, "a comment string"));
	m = dbc_ref_message(ps, &tid, raw_id, "CM_ SG_");
	s = dbc_ref_signal(ps, m, &tsig, "CM_ SG_");
	if (s >= 0) {
		struct dbc_signal *sig = &((struct dbc_signal *)ps->sigs.data)[s];

		if (!(sig->comment = dbc_pstate_strdup_tok(ps, &text)))
			return -1;
	}
	return dbc_pstate_semicolon(ps);
}

int dbc_ref_parse_val(struct dbc_pstate *ps)
{
	const struct dbc_value_desc *vals;
	struct dbc_tok tid, tsig;
	uint64_t raw_id;
	uint32_t n;
	long m, s;

	if (dbc_pstate_peek(ps)->kind == DBC_TOK_IDENT) {
		/* VAL_ of an environment variable. */
		dbc_pstate_next(ps);
		return dbc_ref_value_list(ps, &vals, &n);
	}
	DBC_TRY(dbc_pstate_uint(ps, &tid, UINT32_MAX, &raw_id, "a message id"));
	DBC_TRY(dbc_pstate_ident(ps, &tsig, "a signal name"));
	m = dbc_ref_message(ps, &tid, raw_id, "VAL_");
	s = dbc_ref_signal(ps, m, &tsig, "VAL_");
	DBC_TRY(dbc_ref_value_list(ps, &vals, &n));
	if (s >= 0) {
		struct dbc_signal *sig = &((struct dbc_signal *)ps->sigs.data)[s];

		sig->values = vals;
		sig->n_values = n;
	}
	return 0;
}

int dbc_ref_parse_sig_valtype(struct dbc_pstate *ps)
{
	struct dbc_tok tid, tsig, tv;
	uint64_t raw_id, vt;
	long m, s;

	DBC_TRY(dbc_pstate_uint(ps, &tid, UINT32_MAX, &raw_id, "a message id"));
	DBC_TRY(dbc_pstate_ident(ps, &tsig, "a signal name"));
	dbc_pstate_accept(ps, ':');
	DBC_TRY(dbc_pstate_uint(ps, &tv, 3, &vt, "a value type 0..3"));
	DBC_TRY(dbc_pstate_semicolon(ps));
	m = dbc_ref_message(ps, &tid, raw_id, "SIG_VALTYPE_");
	s = dbc_ref_signal(ps, m, &tsig, "SIG_VALTYPE_");
	if (s < 0)
		return 0;
	struct dbc_signal *sig = &((struct dbc_signal *)ps->sigs.data)[s];
	unsigned need = vt == 1 ? 32 : vt == 2 ? 64 : 0;
	if (need && sig->length_bits != need) {
		struct strbuf b = dbc_diag_warn_begin(&ps->diag, tv.line, tv.col, DBC_WARN_VALTYPE);

		strbuf_str(&b, "SIG_VALTYPE_ ");
		strbuf_uint(&b, vt);
		strbuf_str(&b, " needs a ");
		strbuf_uint(&b, need);
		strbuf_str(&b, "-bit signal, '");
		strbuf_str(&b, sig->name);
		strbuf_str(&b, "' has ");
		strbuf_uint(&b, sig->length_bits);
		strbuf_str(&b, ": ignored");
		return 0;
	}
	sig->value_type = vt == 1 ? DBC_VALUE_FLOAT : vt == 2 ? DBC_VALUE_DOUBLE : DBC_VALUE_INT;
	return 0;
}

int dbc_ref_parse_mul_val(struct dbc_pstate *ps)
{
	struct dbc_vec v = { 0 };
	struct dbc_tok tid, tsig, tsw;
	uint64_t raw_id;
	long m, s;
	int rc = -1;

	DBC_TRY(dbc_pstate_uint(ps, &tid, UINT32_MAX, &raw_id, "a message id"));
	DBC_TRY(dbc_pstate_ident(ps, &tsig, "a signal name"));
	DBC_TRY(dbc_pstate_ident(ps, &tsw, "a multiplexer switch name"));
	for (;;) {
		struct dbc_mux_range *r = dbc_vec_push(&v, sizeof(*r));

		if (!r) {
			dbc_pstate_nomem(ps);
			goto out_free;
		}
		if (dbc_pstate_int64(ps, &r->lo, "a range start") < 0 ||
		    dbc_pstate_punct(ps, '-', "'-' in the range") < 0 ||
		    dbc_pstate_int64(ps, &r->hi, "a range end") < 0)
			goto out_free;
		if (dbc_pstate_accept(ps, ','))
			continue;
		if (dbc_pstate_semicolon(ps) < 0)
			goto out_free;
		break;
	}
	m = dbc_ref_message(ps, &tid, raw_id, "SG_MUL_VAL_");
	s = dbc_ref_signal(ps, m, &tsig, "SG_MUL_VAL_");
	if (s >= 0) {
		struct dbc_sigx *x = &((struct dbc_sigx *)ps->sigx.data)[s];
		x->ranges = dbc_pstate_vec_to_arena(ps, &v, sizeof(struct dbc_mux_range));
		x->switch_name = dbc_pstate_strdup_tok(ps, &tsw);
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
