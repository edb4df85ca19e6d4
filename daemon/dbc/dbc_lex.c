/* SPDX-License-Identifier: MIT */
/*
 * dbc_lex.c: the DBC tokenizer. Splits the text into identifiers (letters, digits, '_' and
 * bytes >= 0x80, so names may start with a digit), unsigned numbers ("12", ".25", "1E-3"),
 * strings (with \" and \\ escapes, spanning lines) and single punctuation bytes, and tracks
 * line and column. Skips whitespace (CR included) and "//" comments. Never reads past the
 * end of the buffer; owns no memory.
 */
#include "dbc/dbc_internal.h"

#include <string.h>

void dbc_lex_init(struct dbc_lex *lx, const char *text, size_t len)
{
	memset(lx, 0, sizeof(*lx));
	lx->text = text;
	lx->cur = text;
	lx->end = text + len;
	lx->line_start = text;
	lx->line = 1;
	/* A UTF-8 byte order mark is not part of the grammar. */
	if (len >= 3 && memcmp(text, "\xef\xbb\xbf", 3) == 0)
		lx->cur += 3;
}

static bool dbc_lex_is_ident(unsigned char c)
{
	return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
	       c == '_' || c >= 0x80;
}

static bool dbc_lex_is_digit(unsigned char c)
{
	return c >= '0' && c <= '9';
}

static void dbc_lex_skip_space(struct dbc_lex *lx)
{
	while (lx->cur < lx->end) {
		char c = *lx->cur;

		if (c == '\n') {
			lx->cur++;
			lx->line++;
			lx->line_start = lx->cur;
		} else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
			lx->cur++;
		} else if (c == '/' && lx->cur + 1 < lx->end && lx->cur[1] == '/') {
			while (lx->cur < lx->end && *lx->cur != '\n')
				lx->cur++;
		} else {
			break;
		}
	}
}

/* Length of a number at p, or 0 if p does not start one. */
static size_t dbc_lex_number_len(const char *p, const char *end)
{
	const char *q = p;
	bool digits = false;

	while (q < end && dbc_lex_is_digit((unsigned char)*q)) {
		q++;
		digits = true;
	}
	if (q < end && *q == '.') {
		q++;
		while (q < end && dbc_lex_is_digit((unsigned char)*q)) {
			q++;
			digits = true;
		}
	}
	if (!digits)
		return 0;
	if (q < end && (*q == 'e' || *q == 'E')) {
		const char *e = q + 1;

		if (e < end && (*e == '+' || *e == '-'))
			e++;
		if (e < end && dbc_lex_is_digit((unsigned char)*e)) {
			while (e < end && dbc_lex_is_digit((unsigned char)*e))
				e++;
			q = e;
		}
	}
	return (size_t)(q - p);
}

struct dbc_tok dbc_lex_scan(struct dbc_lex *lx)
{
	struct dbc_tok t;

	dbc_lex_skip_space(lx);
	t.p = lx->cur;
	t.line = lx->line;
	t.col = (uint32_t)(lx->cur - lx->line_start) + 1;
	t.len = 0;
	if (lx->cur >= lx->end) {
		t.kind = DBC_TOK_EOF;
		return t;
	}
	unsigned char c = (unsigned char)*lx->cur;
	if (c == '"') {
		const char *q = lx->cur + 1;

		while (q < lx->end && *q != '"') {
			if (*q == '\\' && q + 1 < lx->end)
				q++;
			if (*q == '\n') {
				lx->line++;
				lx->line_start = q + 1;
			}
			q++;
		}
		if (q >= lx->end) {
			t.kind = DBC_TOK_BAD;
			t.len = 1;
			lx->cur = lx->end;
			return t;
		}
		t.kind = DBC_TOK_STRING;
		t.p = lx->cur + 1;
		t.len = (uint32_t)(q - t.p);
		lx->cur = q + 1;
		return t;
	}
	if (dbc_lex_is_digit(c) || c == '.') {
		size_t n = dbc_lex_number_len(lx->cur, lx->end);

		if (n && (lx->cur + n >= lx->end || !dbc_lex_is_ident((unsigned char)lx->cur[n]))) {
			t.kind = DBC_TOK_NUMBER;
			t.len = (uint32_t)n;
			lx->cur += n;
			return t;
		}
	}
	if (dbc_lex_is_ident(c)) {
		const char *q = lx->cur;

		while (q < lx->end && dbc_lex_is_ident((unsigned char)*q))
			q++;
		t.kind = DBC_TOK_IDENT;
		t.len = (uint32_t)(q - lx->cur);
		lx->cur = q;
		return t;
	}
	t.kind = (c >= 0x21 && c < 0x7f) ? DBC_TOK_PUNCT : DBC_TOK_BAD;
	t.len = 1;
	lx->cur++;
	return t;
}

void dbc_lex_skip_statement(struct dbc_lex *lx)
{
	for (;;) {
		struct dbc_tok t = dbc_lex_next(lx);

		if (t.kind == DBC_TOK_EOF || dbc_tok_punct(&t, ';'))
			return;
	}
}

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

bool dbc_lex_is_keyword(const struct dbc_tok *t)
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
