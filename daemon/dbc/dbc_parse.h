/* SPDX-License-Identifier: MIT */
/*
 * dbc_parse.h: the parser state shared by dbc_parse.c (the grammar) and dbc_model.c (the
 * checks and indices built once every statement is read). Internal to daemon/dbc/.
 */
#ifndef SUSPD_DBC_PARSE_H
#define SUSPD_DBC_PARSE_H

#include "dbc/dbc_internal.h"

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
	void *(*alloc_large)(size_t *size); /* dbc_parse_opts.alloc_large */
	size_t max_warnings;
	bool failed;
	bool nomem;
	struct dbc_diag error;
	struct dbc_vec warnings; /* struct dbc_diag */
	size_t n_warnings_dropped;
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

bool dbc_parse_is_keyword(const struct dbc_tok *t);
/* Starts the fatal error (the first one wins) and returns a builder for its text. */
struct dbc_sbuf dbc_parse_error_begin(struct dbc_pstate *ps, uint32_t line, uint32_t col);
/* Adds a warning and returns a builder for its text (a no-op builder beyond the cap). */
struct dbc_sbuf dbc_parse_warn_begin(struct dbc_pstate *ps, uint32_t line, uint32_t col,
				     enum dbc_warn code);
int dbc_parse_nomem(struct dbc_pstate *ps);
int dbc_parse_statements(struct dbc_pstate *ps);
/* Resolves multiplexing, lays out signals, checks overlaps, applies attributes, builds the
 * indices and moves the arrays into ps->db. 0 or -1 (ps->error set). */
int dbc_model_finish(struct dbc_pstate *ps);

#endif /* SUSPD_DBC_PARSE_H */
