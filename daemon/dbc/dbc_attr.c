/* SPDX-License-Identifier: MIT */
/*
 * dbc_attr.c: attributes: their definitions (BA_DEF_, BA_DEF_REL_), defaults (BA_DEF_DEF_,
 * BA_DEF_DEF_REL_) and values (BA_, BA_REL_), each checked against its definition; the ones
 * the engine itself uses (GenMsgCycleTime, GenSigStartValue, VFrameFormat and the
 * System*LongSymbol names), applied once the model is built; and dbc_attr_get() of the public
 * API. Pure: no I/O, no logging.
 */
#include "dbc/dbc_attr.h"

#include <math.h>
#include <string.h>

#include "dbc/dbc_ref.h"

/* ---- statements ----------------------------------------------------------------------- */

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

static int a_type(struct dbc_pstate *ps, struct dbc_attr_def *d)
{
	struct dbc_tok t;

	DBC_TRY(dbc_pstate_ident(ps, &t, "an attribute type (INT, HEX, FLOAT, STRING or ENUM)"));
	if (dbc_tok_is(&t, "INT") || dbc_tok_is(&t, "HEX") || dbc_tok_is(&t, "FLOAT")) {
		d->type = dbc_tok_is(&t, "INT")	  ? DBC_ATTR_INT
			  : dbc_tok_is(&t, "HEX") ? DBC_ATTR_HEX
						  : DBC_ATTR_FLOAT;
		DBC_TRY(dbc_pstate_number(ps, &d->min, "the attribute minimum"));
		DBC_TRY(dbc_pstate_number(ps, &d->max, "the attribute maximum"));
		return dbc_pstate_semicolon(ps);
	}
	if (dbc_tok_is(&t, "STRING")) {
		d->type = DBC_ATTR_STRING;
		return dbc_pstate_semicolon(ps);
	}
	if (!dbc_tok_is(&t, "ENUM"))
		return dbc_diag_expected(&ps->diag, &t,
					 "an attribute type (INT, HEX, FLOAT, STRING or ENUM)");
	d->type = DBC_ATTR_ENUM;

	const char **names;
	DBC_TRY(dbc_pstate_token_list(ps, DBC_TOK_STRING, "an enum value string or ';'", &names,
				      &d->n_enums));
	d->enums = names;
	return 0;
}

int dbc_attr_parse_def(struct dbc_pstate *ps, bool rel)
{
	struct dbc_attr_def d = { 0 };
	struct dbc_tok t = dbc_pstate_next(ps);

	d.kind = DBC_OBJ_NETWORK;
	if (t.kind == DBC_TOK_IDENT) {
		size_t i = rel ? 4 : 0, end = rel ? 7 : 4;

		for (; i < end && !dbc_tok_is(&t, dbc_attr_kinds[i].word); i++)
			;
		if (i == end)
			return dbc_diag_expected(&ps->diag, &t,
						 rel ? "BU_SG_REL_, BU_BO_REL_ or BU_EV_REL_"
						     : "BU_, BO_, SG_, EV_ or an attribute name");
		d.kind = dbc_attr_kinds[i].kind;
		t = dbc_pstate_next(ps);
	} else if (rel) {
		return dbc_diag_expected(&ps->diag, &t, "BU_SG_REL_, BU_BO_REL_ or BU_EV_REL_");
	}
	if (t.kind != DBC_TOK_STRING)
		return dbc_diag_expected(&ps->diag, &t, "an attribute name string");
	d.line = t.line;
	if (!(d.name = dbc_pstate_strdup_tok(ps, &t)))
		return -1;
	DBC_TRY(a_type(ps, &d));
	if (dbc_pstate_find_attr(ps, t.p, t.len) >= 0) {
		struct strbuf b = dbc_diag_warn_begin(&ps->diag, t.line, t.col, DBC_WARN_DUPLICATE);

		strbuf_str(&b, "duplicate attribute definition '");
		strbuf_str(&b, d.name);
		strbuf_str(&b, "', ignored");
		return 0;
	}
	struct dbc_attr_def *slot = dbc_vec_push(&ps->defs, sizeof(*slot));
	if (!slot)
		return dbc_pstate_nomem(ps);
	*slot = d;
	if (dbc_htab_insert(&ps->def_idx, dbc_hash(t.p, t.len, 3), (uint32_t)ps->defs.n - 1) < 0)
		return dbc_pstate_nomem(ps);
	return 0;
}

/* A value token: a signed number or a string. */
static int a_value_tok(struct dbc_pstate *ps, struct dbc_tok *ret, double *num)
{
	const struct dbc_tok *pt = dbc_pstate_peek(ps);

	if (pt->kind == DBC_TOK_STRING) {
		*ret = dbc_pstate_next(ps);
		return 0;
	}
	*ret = *pt;
	return dbc_pstate_number(ps, num, "an attribute value (number or string)");
}

static void a_warn(struct dbc_pstate *ps, const struct dbc_tok *t, const struct dbc_attr_def *d,
		   const char *what)
{
	struct strbuf b = dbc_diag_warn_begin(&ps->diag, t->line, t->col, DBC_WARN_ATTR_VALUE);

	strbuf_str(&b, "value of attribute '");
	strbuf_str(&b, d->name);
	strbuf_str(&b, "' ");
	strbuf_str(&b, what);
}

/* Checks a value against its definition; false (after a warning) when it is unusable. */
static bool a_convert(struct dbc_pstate *ps, const struct dbc_attr_def *d, const struct dbc_tok *t,
		      double num, struct dbc_attr_value *out)
{
	out->type = d->type;
	out->number = 0;
	out->text = NULL;
	if (d->type == DBC_ATTR_STRING) {
		if (t->kind != DBC_TOK_STRING)
			goto bad_type;
		out->text = dbc_pstate_strdup_tok(ps, t);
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
		a_warn(ps, t, d, "is out of its range (kept)");
	return true;
bad_type:
	a_warn(ps, t, d, "does not match its type, ignored");
	return false;
bad_range:
	a_warn(ps, t, d, "is not one of the enum's values, ignored");
	return false;
}

static long a_lookup(struct dbc_pstate *ps, const struct dbc_tok *t)
{
	long d = dbc_pstate_find_attr(ps, t->p, t->len);

	if (d < 0) {
		struct strbuf b =
			dbc_diag_warn_begin(&ps->diag, t->line, t->col, DBC_WARN_UNKNOWN_ATTR);

		strbuf_str(&b, "attribute '");
		strbuf_mem(&b, t->p, t->len);
		strbuf_str(&b, "' has no BA_DEF_, ignored");
	}
	return d;
}

int dbc_attr_parse_default(struct dbc_pstate *ps)
{
	struct dbc_tok tname, tv;
	double num = 0;
	long d;

	DBC_TRY(dbc_pstate_string(ps, &tname, "an attribute name string"));
	DBC_TRY(a_value_tok(ps, &tv, &num));
	DBC_TRY(dbc_pstate_semicolon(ps));
	d = a_lookup(ps, &tname);
	if (d < 0)
		return 0;
	struct dbc_attr_def *def = &((struct dbc_attr_def *)ps->defs.data)[d];
	if (a_convert(ps, def, &tv, num, &def->def))
		def->has_default = true;
	return ps->diag.failed ? -1 : 0;
}

/* The object of a BA_: returns 1 with ret_kind/object filled, 0 to ignore, -1 on error. */
static int a_object(struct dbc_pstate *ps, enum dbc_object_kind *ret_kind, uint32_t *ret_object)
{
	const struct dbc_tok *pt = dbc_pstate_peek(ps);
	struct dbc_tok t, tid, tsig;
	uint64_t raw_id;
	long m, s, n;

	*ret_kind = DBC_OBJ_NETWORK;
	*ret_object = 0;
	if (pt->kind != DBC_TOK_IDENT)
		return 1;
	t = dbc_pstate_next(ps);
	if (dbc_tok_is(&t, "BU_") || dbc_tok_is(&t, "EV_")) {
		*ret_kind = dbc_tok_is(&t, "BU_") ? DBC_OBJ_NODE : DBC_OBJ_ENVVAR;
		DBC_TRY(dbc_pstate_ident(ps, &tsig, "a name"));
		if (*ret_kind == DBC_OBJ_ENVVAR)
			return 1;
		n = dbc_pstate_find_node(ps, tsig.p, tsig.len);
		if (n < 0) {
			struct strbuf b = dbc_diag_warn_begin(&ps->diag, tsig.line, tsig.col,
							      DBC_WARN_UNKNOWN_OBJECT);

			strbuf_str(&b, "BA_ names unknown node '");
			strbuf_mem(&b, tsig.p, tsig.len);
			strbuf_str(&b, "'");
			return 0;
		}
		*ret_object = (uint32_t)n;
		return 1;
	}
	if (!dbc_tok_is(&t, "BO_") && !dbc_tok_is(&t, "SG_"))
		return dbc_diag_expected(&ps->diag, &t, "BU_, BO_, SG_, EV_ or a value");
	DBC_TRY(dbc_pstate_uint(ps, &tid, UINT32_MAX, &raw_id, "a message id"));
	if (dbc_tok_is(&t, "BO_")) {
		*ret_kind = DBC_OBJ_MESSAGE;
		m = dbc_ref_message(ps, &tid, raw_id, "BA_ BO_");
		*ret_object = (uint32_t)m;
		return m >= 0;
	}
	*ret_kind = DBC_OBJ_SIGNAL;
	DBC_TRY(dbc_pstate_ident(ps, &tsig, "a signal name"));
	m = dbc_ref_message(ps, &tid, raw_id, "BA_ SG_");
	s = dbc_ref_signal(ps, m, &tsig, "BA_ SG_");
	*ret_object = (uint32_t)s;
	return s >= 0;
}

/* The object of a BA_REL_: a node and a signal, message or environment variable. */
static int a_rel_object(struct dbc_pstate *ps, enum dbc_object_kind *ret_kind, uint32_t *ret_node,
			uint32_t *ret_object)
{
	struct dbc_tok t, tnode, tid, tsig;
	uint64_t raw_id;
	long m = -1, s, n;
	int known = 1;

	DBC_TRY(dbc_pstate_ident(ps, &t, "BU_SG_REL_, BU_BO_REL_ or BU_EV_REL_"));
	DBC_TRY(dbc_pstate_ident(ps, &tnode, "a node name"));
	n = dbc_pstate_find_node(ps, tnode.p, tnode.len);
	*ret_node = (uint32_t)n;
	*ret_object = 0;
	if (n < 0)
		known = 0;
	if (dbc_tok_is(&t, "BU_EV_REL_")) {
		*ret_kind = DBC_OBJ_REL_NODE_ENVVAR;
		DBC_TRY(dbc_pstate_ident(ps, &tsig, "an environment variable name"));
		return known;
	}
	if (dbc_tok_is(&t, "BU_BO_REL_")) {
		*ret_kind = DBC_OBJ_REL_NODE_MESSAGE;
		DBC_TRY(dbc_pstate_uint(ps, &tid, UINT32_MAX, &raw_id, "a message id"));
		m = dbc_ref_message(ps, &tid, raw_id, "BA_REL_");
		*ret_object = (uint32_t)m;
		return known && m >= 0;
	}
	if (!dbc_tok_is(&t, "BU_SG_REL_"))
		return dbc_diag_expected(&ps->diag, &t, "BU_SG_REL_, BU_BO_REL_ or BU_EV_REL_");
	*ret_kind = DBC_OBJ_REL_NODE_SIGNAL;
	DBC_TRY(dbc_pstate_ident(ps, &t, "SG_"));
	if (!dbc_tok_is(&t, "SG_"))
		return dbc_diag_expected(&ps->diag, &t, "SG_");
	DBC_TRY(dbc_pstate_uint(ps, &tid, UINT32_MAX, &raw_id, "a message id"));
	DBC_TRY(dbc_pstate_ident(ps, &tsig, "a signal name"));
	m = dbc_ref_message(ps, &tid, raw_id, "BA_REL_");
	s = dbc_ref_signal(ps, m, &tsig, "BA_REL_");
	*ret_object = (uint32_t)s;
	return known && s >= 0;
}

int dbc_attr_parse_value(struct dbc_pstate *ps, bool rel)
{
	struct dbc_attr_set set = { 0 };
	struct dbc_tok tname, tv;
	double num = 0;
	int known;
	long d;

	DBC_TRY(dbc_pstate_string(ps, &tname, "an attribute name string"));
	if (rel)
		known = a_rel_object(ps, &set.kind, &set.object, &set.object2);
	else
		known = a_object(ps, &set.kind, &set.object);
	DBC_TRY(known);
	DBC_TRY(a_value_tok(ps, &tv, &num));
	DBC_TRY(dbc_pstate_semicolon(ps));
	if (!known)
		return 0;
	d = a_lookup(ps, &tname);
	if (d < 0)
		return 0;
	const struct dbc_attr_def *def = &((struct dbc_attr_def *)ps->defs.data)[d];
	if (def->kind != set.kind) {
		struct strbuf b =
			dbc_diag_warn_begin(&ps->diag, tname.line, tname.col, DBC_WARN_ATTR_VALUE);

		strbuf_str(&b, "attribute '");
		strbuf_str(&b, def->name);
		strbuf_str(&b, "' is set on the wrong kind of object, ignored");
		return 0;
	}
	set.def = (uint32_t)d;
	if (!a_convert(ps, def, &tv, num, &set.value))
		return ps->diag.failed ? -1 : 0;
	struct dbc_attr_set *slot = dbc_vec_push(&ps->sets, sizeof(*slot));
	if (!slot)
		return dbc_pstate_nomem(ps);
	*slot = set;
	return 0;
}

/* ---- the attributes the engine uses ---------------------------------------------------- */

static long a_def_find(const struct dbc_db *db, const char *name)
{
	for (size_t i = 0; i < db->n_attr_defs; i++)
		if (strcmp(db->attr_defs[i].name, name) == 0)
			return (long)i;
	return -1;
}

static bool a_numeric(const struct dbc_attr_value *v)
{
	return v->type == DBC_ATTR_INT || v->type == DBC_ATTR_HEX || v->type == DBC_ATTR_FLOAT;
}

static bool a_says_fd(const struct dbc_attr_value *v)
{
	if (v->type == DBC_ATTR_ENUM || v->type == DBC_ATTR_STRING)
		return v->text && strstr(v->text, "FD");
	/* Vector's numbering: 14 StandardCAN_FD, 15 ExtendedCAN_FD. */
	return v->number == 14 || v->number == 15;
}

static void a_apply_engine(struct dbc_db *db)
{
	long cyc = a_def_find(db, "GenMsgCycleTime");
	long start = a_def_find(db, "GenSigStartValue");
	long vff = a_def_find(db, "VFrameFormat");

	for (size_t i = 0; i < db->n_messages; i++) {
		struct dbc_message *m = &db->messages[i];

		if (cyc >= 0 && db->attr_defs[cyc].has_default &&
		    a_numeric(&db->attr_defs[cyc].def) && db->attr_defs[cyc].def.number > 0)
			m->cycle_time_ms = (uint32_t)db->attr_defs[cyc].def.number;
		if (vff >= 0 && db->attr_defs[vff].has_default &&
		    a_says_fd(&db->attr_defs[vff].def))
			m->fd = true;
		if (m->length > 8)
			m->fd = true;
	}
	if (start >= 0 && db->attr_defs[start].has_default &&
	    a_numeric(&db->attr_defs[start].def)) {
		for (size_t i = 0; i < db->n_signals; i++) {
			db->signals[i].has_start_value = true;
			db->signals[i].start_value_raw = db->attr_defs[start].def.number;
		}
	}
	for (size_t i = 0; i < db->n_attr_sets; i++) {
		const struct dbc_attr_set *a = &db->attr_sets[i];

		if ((long)a->def == cyc && a->kind == DBC_OBJ_MESSAGE && a_numeric(&a->value))
			db->messages[a->object].cycle_time_ms =
				a->value.number > 0 && a->value.number < 4.3e9
					? (uint32_t)a->value.number
					: 0;
		if ((long)a->def == vff && a->kind == DBC_OBJ_MESSAGE)
			db->messages[a->object].fd =
				a_says_fd(&a->value) || db->messages[a->object].length > 8;
		if ((long)a->def == start && a->kind == DBC_OBJ_SIGNAL && a_numeric(&a->value)) {
			db->signals[a->object].has_start_value = true;
			db->signals[a->object].start_value_raw = a->value.number;
		}
	}
}

/* SystemMessageLongSymbol and friends: names longer than 32 characters. */
static void a_long_names(struct dbc_db *db)
{
	long msg = a_def_find(db, "SystemMessageLongSymbol");
	long sig = a_def_find(db, "SystemSignalLongSymbol");
	long node = a_def_find(db, "SystemNodeLongSymbol");

	for (size_t i = 0; i < db->n_attr_sets; i++) {
		const struct dbc_attr_set *a = &db->attr_sets[i];
		const char *t = a->value.text;

		if (a->value.type != DBC_ATTR_STRING || !t || !t[0])
			continue;
		if ((long)a->def == msg && a->kind == DBC_OBJ_MESSAGE)
			db->messages[a->object].name = t;
		else if ((long)a->def == sig && a->kind == DBC_OBJ_SIGNAL)
			db->signals[a->object].name = t;
		else if ((long)a->def == node && a->kind == DBC_OBJ_NODE)
			db->nodes[a->object] = t;
	}
}

void dbc_attr_apply(struct dbc_db *db)
{
	a_apply_engine(db);
	a_long_names(db);
}

bool dbc_attr_get(const struct dbc_db *db, const char *name, enum dbc_object_kind kind,
		  const void *object, struct dbc_attr_value *ret)
{
	long d = a_def_find(db, name);
	uint32_t idx = 0;

	if (d < 0 || db->attr_defs[d].kind != kind)
		return false;
	switch (kind) {
	case DBC_OBJ_MESSAGE:
		idx = (uint32_t)((const struct dbc_message *)object - db->messages);
		break;
	case DBC_OBJ_SIGNAL:
		idx = (uint32_t)((const struct dbc_signal *)object - db->signals);
		break;
	case DBC_OBJ_NODE:
		for (idx = 0; idx < db->n_nodes && strcmp(db->nodes[idx], object); idx++)
			;
		if (idx == db->n_nodes)
			return false;
		break;
	case DBC_OBJ_NETWORK:
		break;
	case DBC_OBJ_ENVVAR:
	case DBC_OBJ_REL_NODE_SIGNAL:
	case DBC_OBJ_REL_NODE_MESSAGE:
	case DBC_OBJ_REL_NODE_ENVVAR:
		idx = UINT32_MAX; /* values of these are not indexed: the default only */
		break;
	}
	for (size_t i = db->n_attr_sets; i-- > 0;) {
		const struct dbc_attr_set *a = &db->attr_sets[i];

		if ((long)a->def == d && a->kind == kind && a->object == idx) {
			*ret = a->value;
			return true;
		}
	}
	if (!db->attr_defs[d].has_default)
		return false;
	*ret = db->attr_defs[d].def;
	return true;
}
