/* SPDX-License-Identifier: MIT */
/*
 * dbc_internal.h: what the files of the DBC engine share and nobody else sees: the arena, the
 * growable arrays, the string hash, the lexer and the database struct (diagnostic texts are
 * built with util/strbuf.h). Pure: no I/O, no logging. Not installed, not included outside daemon/dbc/.
 */
#ifndef SUSPD_DBC_INTERNAL_H
#define SUSPD_DBC_INTERNAL_H

#include "dbc/dbc.h"
#include "util/strbuf.h"

/*
 * Arena: blocks that never move, freed all at once. The first block is a pool sized from the
 * text (dbc_arena_init_pool): one allocation holds the model's arrays, strings and parse-time
 * tables, so a load touches few pages. A large pool comes from the caller's allocator when
 * it gives one (dbc_parse_opts.alloc_large: a tool may back it with huge pages, as a first
 * touch of a 4 KB page costs far more than parsing it). Further blocks are malloc'd when the
 * pool runs out.
 */
struct dbc_arena_block;
struct dbc_arena {
	struct dbc_arena_block *head;
	size_t used;
	size_t cap;
	char *pool;
	size_t pool_used;
	size_t pool_cap;
};

/* The arena's first block of about `size` bytes (not zeroed): from alloc_large when it is not
 * NULL and the pool is large, else malloc. 0 or -1 when out of memory. */
int dbc_arena_init_pool(struct dbc_arena *a, size_t size, void *(*alloc_large)(size_t *size));
/* 16-byte aligned. */
void *dbc_arena_alloc(struct dbc_arena *a, size_t size);
/* Strings are packed without alignment. */
char *dbc_arena_strndup(struct dbc_arena *a, const char *s, size_t n);
char *dbc_arena_chars(struct dbc_arena *a, size_t n);
void dbc_arena_free(struct dbc_arena *a);

/* Growable array of elem-sized items; returns a pointer to the new zeroed item or NULL. */
struct dbc_vec {
	void *data;
	size_t n;
	size_t cap;
	bool in_arena; /* data is arena memory: not freed, copied out when it grows */
};
void *dbc_vec_push(struct dbc_vec *v, size_t elem);
/* Room for n items without moving (large reservations cost address space, not memory). */
int dbc_vec_reserve(struct dbc_vec *v, size_t elem, size_t n);
/* Room for n items in arena memory (an empty vector only). 0 or -1. */
int dbc_vec_reserve_arena(struct dbc_vec *v, struct dbc_arena *a, size_t elem, size_t n);
void dbc_vec_free(struct dbc_vec *v);

/* Open-addressing set of indices keyed by (text, scope); the caller keeps the keys. */
struct dbc_htab_slot {
	uint32_t index1; /* index + 1, 0 = empty */
	uint32_t hash;
};
struct dbc_htab {
	struct dbc_htab_slot *slots; /* a probe reads one cache line, not two */
	size_t cap;
	size_t n;
	bool in_arena; /* slots are arena memory (not freed) */
};
/* An empty table with room for n keys in arena memory. 0 or -1. */
int dbc_htab_init_arena(struct dbc_htab *h, struct dbc_arena *a, size_t n);
uint32_t dbc_hash(const char *s, size_t n, uint32_t scope);
/* Finds the index whose key eq() accepts, or -1. */
long dbc_htab_find(const struct dbc_htab *h, uint32_t hash,
		   bool (*eq)(const void *ctx, uint32_t index), const void *ctx);
int dbc_htab_insert(struct dbc_htab *h, uint32_t hash, uint32_t index);
void dbc_htab_free(struct dbc_htab *h);

/* Numbers: exact decimal to double (Clinger fast path, strtod otherwise). */
bool dbc_parse_double(const char *s, size_t n, double *ret);

/* Lexer. */
enum dbc_tok_kind {
	DBC_TOK_EOF = 0,
	DBC_TOK_IDENT,
	DBC_TOK_NUMBER,
	DBC_TOK_STRING,
	DBC_TOK_PUNCT,
	DBC_TOK_BAD, /* unterminated string or stray byte */
};

struct dbc_tok {
	enum dbc_tok_kind kind;
	const char *p;
	uint32_t len;
	uint32_t line;
	uint32_t col;
};

struct dbc_lex {
	const char *text;
	const char *end;
	const char *cur;
	const char *line_start;
	uint32_t line;
	struct dbc_tok peeked;
	bool has_peeked;
};

void dbc_lex_init(struct dbc_lex *lx, const char *text, size_t len);
/* The next token, ignoring the peeked one: use dbc_lex_next(). */
struct dbc_tok dbc_lex_scan(struct dbc_lex *lx);

static inline struct dbc_tok dbc_lex_next(struct dbc_lex *lx)
{
	if (lx->has_peeked) {
		lx->has_peeked = false;
		return lx->peeked;
	}
	return dbc_lex_scan(lx);
}

static inline const struct dbc_tok *dbc_lex_peek(struct dbc_lex *lx)
{
	if (!lx->has_peeked) {
		lx->peeked = dbc_lex_scan(lx);
		lx->has_peeked = true;
	}
	return &lx->peeked;
}

/* Inline so that strlen() of a literal word is folded. */
static inline bool dbc_tok_is(const struct dbc_tok *t, const char *word)
{
	size_t n = __builtin_strlen(word);

	return t->kind == DBC_TOK_IDENT && t->len == n && __builtin_memcmp(t->p, word, n) == 0;
}

static inline bool dbc_tok_punct(const struct dbc_tok *t, char c)
{
	return t->kind == DBC_TOK_PUNCT && t->p[0] == c;
}

/* True for a DBC keyword (VERSION, NS_, BO_, SG_, CM_, BA_DEF_, ... every section name). */
bool dbc_lex_is_keyword(const struct dbc_tok *t);

/* Skips to just after the next ';' (or EOF). */
void dbc_lex_skip_statement(struct dbc_lex *lx);

/* Attribute definitions and assignments. */
struct dbc_attr_def {
	const char *name;
	enum dbc_object_kind kind;
	enum dbc_attr_type type;
	double min;
	double max;
	const char **enums;
	uint32_t n_enums;
	bool has_default;
	struct dbc_attr_value def;
	uint32_t line;
};

struct dbc_attr_set {
	uint32_t def;
	enum dbc_object_kind kind;
	uint32_t object;  /* message, global signal or node index; node for relations */
	uint32_t object2; /* relations: message or global signal index */
	struct dbc_attr_value value;
};

struct dbc_db {
	struct dbc_arena arena;
	const char *version;
	struct dbc_message *messages;
	size_t n_messages;
	struct dbc_signal *signals;
	size_t n_signals;
	const char **nodes;
	size_t n_nodes;
	struct dbc_attr_def *attr_defs;
	size_t n_attr_defs;
	struct dbc_attr_set *attr_sets;
	size_t n_attr_sets;
	uint64_t *by_id;    /* (extended << 63 | id << 32 | index), sorted */
	uint32_t *id_slots; /* open addressing: index + 1 of the first message with an id */
	uint32_t id_mask;   /* slots - 1: a power of two, at least twice the messages */
	const struct dbc_message **by_name; /* sorted by name */
	bool messages_in_arena;		    /* else malloc'd */
	bool signals_in_arena;
};

/* The first id slot to probe for key (extended << 31 | id); db->id_mask + 1 slots. */
static inline uint32_t dbc_id_slot(const struct dbc_db *db, uint32_t key)
{
	return ((key * 0x9e3779b1u) >> 7) & db->id_mask;
}

#endif /* SUSPD_DBC_INTERNAL_H */
