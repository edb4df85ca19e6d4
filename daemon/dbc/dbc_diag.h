/* SPDX-License-Identifier: MIT */
/*
 * dbc_diag.h: the DBC engine's diagnostics while it parses: the fatal error (the first one
 * wins) and the warnings, each with its line, column and text built in place. Knows nothing
 * of the grammar: every part of the parser reports through it. Internal to daemon/dbc/.
 */
#ifndef SUSPD_DBC_DIAG_H
#define SUSPD_DBC_DIAG_H

#include "dbc/dbc_internal.h"

struct dbc_diag_list {
	bool failed;
	bool nomem;
	struct dbc_diag error;
	struct dbc_vec warnings; /* struct dbc_diag */
	size_t max_warnings;	 /* kept at most; beyond, n_warnings_dropped counts them */
	size_t n_warnings_dropped;
	void *(*alloc_large)(size_t *size); /* dbc_parse_opts.alloc_large, for many warnings */
	const uint32_t *cur_line; /* the lexer's line: where "out of memory" is reported */
};

/* Starts the fatal error (the first one wins) and returns a builder for its text. */
struct strbuf dbc_diag_error_begin(struct dbc_diag_list *d, uint32_t line, uint32_t col);
/* Adds a warning and returns a builder for its text (a no-op builder beyond the cap, or when
 * out of memory: then the fatal error is set). */
struct strbuf dbc_diag_warn_begin(struct dbc_diag_list *d, uint32_t line, uint32_t col,
				  enum dbc_warn code);
/* The fatal "out of memory" at the lexer's line. Returns -1. */
int dbc_diag_nomem(struct dbc_diag_list *d);
/* The fatal "expected WHAT, found TOKEN" at the token. Returns -1. */
int dbc_diag_expected(struct dbc_diag_list *d, const struct dbc_tok *t, const char *what);
/* How a token is named in a message: 'text' (cut at 40 bytes), string "...", end of file... */
void dbc_diag_tok_desc(struct strbuf *b, const struct dbc_tok *t);
/* Frees the warnings still held (those not handed to a report). */
void dbc_diag_free(struct dbc_diag_list *d);

#endif /* SUSPD_DBC_DIAG_H */
