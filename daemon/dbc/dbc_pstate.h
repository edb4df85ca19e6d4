/* SPDX-License-Identifier: MIT */
/*
 * dbc_pstate.h: the parser state that the statement parsers (dbc_parse.c: messages and
 * signals; dbc_ref.c: the sections that refer to them; dbc_attr.c: attributes) and the model
 * (dbc_model.c) share, and the token readers and look-ups they use. Every reader returns 0,
 * or -1 with the fatal error set in ps->diag. Internal to daemon/dbc/.
 */
#ifndef SUSPD_DBC_PSTATE_H
#define SUSPD_DBC_PSTATE_H

#include "dbc/dbc_diag.h"

/* Returns -1 from the calling function when x is negative. */
#define DBC_TRY(x)                                                                                 \
	do {                                                                                       \
		if ((x) < 0)                                                                       \
			return -1;                                                                 \
	} while (0)

/* Per signal, only while parsing. */
struct dbc_sigx {
	uint32_t msg;
	uint32_t col;
	int64_t mux_value;	 /* N of mN / mNM */
	const char *switch_name; /* SG_MUL_VAL_ switch, NULL if none */
	struct dbc_mux_range *ranges;
	uint32_t n_ranges;
	uint32_t mul_line;
	uint32_t mul_col;
};

/* Per message, only while parsing. */
struct dbc_msgx {
	uint32_t raw_id; /* as written, bit 31 included */
	uint32_t first_signal;
	uint32_t n_signals;
};

struct dbc_pstate {
	struct dbc_lex lx;
	struct dbc_db *db;
	bool strict;
	struct dbc_diag_list diag;
	long cur_msg; /* message that SG_ lines go to; -1 none, -2 the pseudo-message */
	bool has_pseudo;
	uint32_t pseudo_raw_id;
	struct dbc_vec msgs;  /* struct dbc_message */
	struct dbc_vec msgx;  /* struct dbc_msgx */
	struct dbc_vec sigs;  /* struct dbc_signal */
	struct dbc_vec sigx;  /* struct dbc_sigx */
	struct dbc_vec nodes; /* const char * */
	struct dbc_vec defs;  /* struct dbc_attr_def */
	struct dbc_vec sets;  /* struct dbc_attr_set */
	struct dbc_htab id_idx;
	struct dbc_htab msg_name_idx;
	struct dbc_htab sig_idx;
	struct dbc_htab node_idx;
	struct dbc_htab def_idx;
	/* The last receiver list made: consecutive signals often share it. */
	const char *const *last_receivers;
	uint32_t n_last_receivers;
};

static inline int dbc_pstate_nomem(struct dbc_pstate *ps)
{
	return dbc_diag_nomem(&ps->diag);
}

/* ---- tokens --------------------------------------------------------------------------- */

static inline struct dbc_tok dbc_pstate_next(struct dbc_pstate *ps)
{
	return dbc_lex_next(&ps->lx);
}

static inline const struct dbc_tok *dbc_pstate_peek(struct dbc_pstate *ps)
{
	return dbc_lex_peek(&ps->lx);
}

static inline int dbc_pstate_punct(struct dbc_pstate *ps, char c, const char *what)
{
	struct dbc_tok t = dbc_pstate_next(ps);

	if (!dbc_tok_punct(&t, c))
		return dbc_diag_expected(&ps->diag, &t, what);
	return 0;
}

static inline bool dbc_pstate_accept(struct dbc_pstate *ps, char c)
{
	if (dbc_tok_punct(dbc_pstate_peek(ps), c)) {
		dbc_pstate_next(ps);
		return true;
	}
	return false;
}

/* The hash of a message id as written (bit 31 included) in ps->id_idx. */
static inline uint32_t dbc_pstate_id_hash(uint32_t raw_id)
{
	uint32_t h = raw_id * 0x9e3779b1u;

	return h ^ (h >> 16);
}

int dbc_pstate_ident(struct dbc_pstate *ps, struct dbc_tok *ret, const char *what);
int dbc_pstate_string(struct dbc_pstate *ps, struct dbc_tok *ret, const char *what);
/* Copies a token into the arena, undoing \" and \\ escapes of a string. NULL when out of
 * memory (error set). */
const char *dbc_pstate_strdup_tok(struct dbc_pstate *ps, const struct dbc_tok *t);
/* Moves a parse-time array into the arena; NULL for an empty one or (with the error set)
 * when out of memory: callers tell the two apart by v->n. */
void *dbc_pstate_vec_to_arena(struct dbc_pstate *ps, const struct dbc_vec *v, size_t elem);
/* "tok, tok, ... ;" of one token kind (names or strings) into an arena array. */
int dbc_pstate_token_list(struct dbc_pstate *ps, enum dbc_tok_kind kind, const char *what,
			  const char ***ret, uint32_t *ret_n);
/* A number with an optional sign token before it. */
int dbc_pstate_number(struct dbc_pstate *ps, double *ret, const char *what);
/* An unsigned integer of at most max; errors name what. */
int dbc_pstate_uint(struct dbc_pstate *ps, struct dbc_tok *ret_tok, uint64_t max, uint64_t *ret,
		    const char *what);
/* A signed 64-bit integer (VAL_ entries, mux ranges); "1.0" is accepted when integral. */
int dbc_pstate_int64(struct dbc_pstate *ps, int64_t *ret, const char *what);
/* True (after a warning) when the next token is a keyword that starts a line, or the end of
 * the text: real files drop the ';' of a statement followed by a new one on the next line, and
 * that of the file's last statement (cantools loads both). In strict mode the warning is the
 * error, with the line and column of the end. */
bool dbc_pstate_missing_semicolon(struct dbc_pstate *ps);
/* The ';' that ends a statement, or the warning for a missing one. */
int dbc_pstate_semicolon(struct dbc_pstate *ps);

/* ---- look-ups during the parse: an index, or -1 when unknown ------------------------------ */

long dbc_pstate_find_node(const struct dbc_pstate *ps, const char *s, size_t n);
long dbc_pstate_find_signal(const struct dbc_pstate *ps, uint32_t msg, const char *s, size_t n);
long dbc_pstate_find_attr(const struct dbc_pstate *ps, const char *s, size_t n);
long dbc_pstate_find_msg_raw(const struct dbc_pstate *ps, uint32_t raw_id);
/* hash: dbc_hash(s, n, 2), the key of ps->msg_name_idx. */
long dbc_pstate_find_message_name(const struct dbc_pstate *ps, const char *s, size_t n,
				  uint32_t hash);

#endif /* SUSPD_DBC_PSTATE_H */
