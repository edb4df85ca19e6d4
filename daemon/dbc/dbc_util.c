/* SPDX-License-Identifier: MIT */
/*
 * dbc_util.c: the small containers of the DBC engine (arena, growable array, index hash)
 * and exact decimal number conversion. Used only while parsing;
 * nothing here runs per frame. Pure: no I/O, no logging.
 */
#include "dbc/dbc_internal.h"

#include <stdlib.h>
#include <string.h>

struct dbc_arena_block {
	struct dbc_arena_block *next;
	max_align_t align[];
};

#define DBC_ARENA_BLOCK (64u * 1024u)
/* Pools from this size up come from dbc_parse_opts.alloc_large when the caller gives one. */
#define DBC_POOL_LARGE_MIN (512u * 1024u)

int dbc_arena_init_pool(struct dbc_arena *a, size_t size, void *(*alloc_large)(size_t *size))
{
	size = (size + 15) & ~(size_t)15;
	if (alloc_large && size >= DBC_POOL_LARGE_MIN)
		a->pool = alloc_large(&size);
	else
		a->pool = malloc(size ? size : 16);
	if (!a->pool)
		return -1;
	a->pool_cap = size;
	a->pool_used = 0;
	return 0;
}

/* align is a power of two up to 16. */
static void *dbc_arena_alloc_align(struct dbc_arena *a, size_t size, size_t align)
{
	size_t at = (a->pool_used + align - 1) & ~(align - 1);

	if (a->pool && at <= a->pool_cap && a->pool_cap - at >= size) {
		a->pool_used = at + size;
		return a->pool + at;
	}
	at = (a->used + align - 1) & ~(align - 1);

	if (!a->head || at > a->cap || a->cap - at < size) {
		size_t cap = size > DBC_ARENA_BLOCK ? size : DBC_ARENA_BLOCK;
		struct dbc_arena_block *b = malloc(sizeof(*b) + cap);

		if (!b)
			return NULL;
		b->next = a->head;
		a->head = b;
		a->cap = cap;
		at = 0;
	}
	a->used = at + size;
	return (char *)a->head->align + at;
}

void *dbc_arena_alloc(struct dbc_arena *a, size_t size)
{
	return dbc_arena_alloc_align(a, size, 16);
}

char *dbc_arena_chars(struct dbc_arena *a, size_t n)
{
	return dbc_arena_alloc_align(a, n, 1);
}

char *dbc_arena_strndup(struct dbc_arena *a, const char *s, size_t n)
{
	char *p = dbc_arena_alloc_align(a, n + 1, 1);

	if (!p)
		return NULL;
	if (n)
		memcpy(p, s, n);
	p[n] = '\0';
	return p;
}

void dbc_arena_free(struct dbc_arena *a)
{
	struct dbc_arena_block *b = a->head;

	while (b) {
		struct dbc_arena_block *next = b->next;

		free(b);
		b = next;
	}
	free(a->pool);
	a->pool = NULL;
	a->pool_used = a->pool_cap = 0;
	a->head = NULL;
	a->used = a->cap = 0;
}

void *dbc_vec_push(struct dbc_vec *v, size_t elem)
{
	if (v->n == v->cap) {
		size_t cap = v->cap ? v->cap * 2 : 16;
		void *p;

		if (cap > SIZE_MAX / elem)
			return NULL;
		if (v->in_arena) {
			p = malloc(cap * elem);
			if (p && v->n)
				memcpy(p, v->data, v->n * elem);
		} else {
			p = realloc(v->data, cap * elem);
		}
		if (!p)
			return NULL;
		v->data = p;
		v->cap = cap;
		v->in_arena = false;
	}
	char *item = (char *)v->data + v->n * elem;
	memset(item, 0, elem);
	v->n++;
	return item;
}

int dbc_vec_reserve_arena(struct dbc_vec *v, struct dbc_arena *a, size_t elem, size_t n)
{
	if (v->data || !n || n > SIZE_MAX / elem)
		return -1;
	v->data = dbc_arena_alloc(a, n * elem);
	if (!v->data)
		return -1;
	v->cap = n;
	v->in_arena = true;
	return 0;
}

int dbc_vec_reserve(struct dbc_vec *v, size_t elem, size_t n)
{
	void *p;

	if (n <= v->cap)
		return 0;
	if (v->in_arena)
		return -1;
	if (n > SIZE_MAX / elem)
		return -1;
	p = realloc(v->data, n * elem);
	if (!p)
		return -1;
	v->data = p;
	v->cap = n;
	return 0;
}

void dbc_vec_free(struct dbc_vec *v)
{
	if (!v->in_arena)
		free(v->data);
	v->data = NULL;
	v->n = v->cap = 0;
	v->in_arena = false;
}

uint32_t dbc_hash(const char *s, size_t n, uint32_t scope)
{
	uint32_t h = 2166136261u ^ (scope * 0x9e3779b9u);

	for (size_t i = 0; i < n; i++) {
		h ^= (unsigned char)s[i];
		h *= 16777619u;
	}
	return h ^ (h >> 15);
}

long dbc_htab_find(const struct dbc_htab *h, uint32_t hash,
		   bool (*eq)(const void *ctx, uint32_t index), const void *ctx)
{
	if (!h->cap)
		return -1;
	for (size_t i = hash & (h->cap - 1);; i = (i + 1) & (h->cap - 1)) {
		const struct dbc_htab_slot *sl = &h->slots[i];

		if (!sl->index1)
			return -1;
		if (sl->hash == hash && eq(ctx, sl->index1 - 1))
			return (long)(sl->index1 - 1);
	}
}

static void dbc_htab_put(struct dbc_htab_slot *slots, size_t cap, uint32_t hash, uint32_t index1)
{
	size_t i = hash & (cap - 1);

	while (slots[i].index1)
		i = (i + 1) & (cap - 1);
	slots[i].index1 = index1;
	slots[i].hash = hash;
}

int dbc_htab_init_arena(struct dbc_htab *h, struct dbc_arena *a, size_t n)
{
	size_t cap = 64;

	while (cap < 2 * n + 2) {
		if (cap > SIZE_MAX / 16)
			return -1;
		cap *= 2;
	}
	memset(h, 0, sizeof(*h));
	h->slots = dbc_arena_alloc(a, cap * sizeof(*h->slots));
	if (!h->slots)
		return -1;
	memset(h->slots, 0, cap * sizeof(*h->slots));
	h->cap = cap;
	h->in_arena = true;
	return 0;
}

int dbc_htab_insert(struct dbc_htab *h, uint32_t hash, uint32_t index)
{
	if ((h->n + 1) * 2 > h->cap) {
		size_t cap = h->cap ? h->cap * 2 : 64;
		struct dbc_htab_slot *slots = calloc(cap, sizeof(*slots));

		if (!slots)
			return -1;
		for (size_t i = 0; i < h->cap; i++)
			if (h->slots[i].index1)
				dbc_htab_put(slots, cap, h->slots[i].hash, h->slots[i].index1);
		if (!h->in_arena)
			free(h->slots);
		h->in_arena = false;
		h->slots = slots;
		h->cap = cap;
	}
	dbc_htab_put(h->slots, h->cap, hash, index + 1);
	h->n++;
	return 0;
}

void dbc_htab_free(struct dbc_htab *h)
{
	if (!h->in_arena)
		free(h->slots);
	memset(h, 0, sizeof(*h));
}

static const double dbc_pow10_exact[] = {
	1e0,  1e1,  1e2,  1e3,	1e4,  1e5,  1e6,  1e7,	1e8,  1e9,  1e10, 1e11,
	1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
};

/*
 * s[0..n) is [+-]digits[.digits][(e|E)[+-]digits] or .digits...: the lexer checked it.
 * Clinger's fast path gives the correctly rounded value when the digits fit 2^53 and the
 * power of ten is exact; strtod() does the rest (the C locale is assumed: a daemon never
 * calls setlocale()).
 */
bool dbc_parse_double(const char *s, size_t n, double *ret)
{
	const char *p = s, *end = s + n;
	bool neg = false;
	uint64_t mant = 0;
	int digits = 0, exp10 = 0;

	if (p < end && (*p == '+' || *p == '-'))
		neg = *p++ == '-';
	for (; p < end && *p >= '0' && *p <= '9'; p++) {
		if (mant == 0 && *p == '0')
			continue;
		if (digits < 19)
			mant = mant * 10 + (uint64_t)(*p - '0');
		else
			exp10++;
		digits++;
	}
	if (p < end && *p == '.') {
		for (p++; p < end && *p >= '0' && *p <= '9'; p++) {
			if (mant == 0 && *p == '0') {
				exp10--;
				continue;
			}
			if (digits < 19) {
				mant = mant * 10 + (uint64_t)(*p - '0');
				exp10--;
			}
			digits++;
		}
	}
	if (p < end && (*p == 'e' || *p == 'E')) {
		bool eneg = false;
		int e = 0;

		p++;
		if (p < end && (*p == '+' || *p == '-'))
			eneg = *p++ == '-';
		for (; p < end && *p >= '0' && *p <= '9'; p++)
			if (e < 100000)
				e = e * 10 + (*p - '0');
		exp10 += eneg ? -e : e;
	}
	if (p != end)
		return false;
	if (mant == 0) {
		*ret = neg ? -0.0 : 0.0;
		return true;
	}
	if (digits <= 19 && mant <= (1ull << 53) && exp10 >= -22 && exp10 <= 22) {
		double v = (double)mant;

		v = exp10 < 0 ? v / dbc_pow10_exact[-exp10] : v * dbc_pow10_exact[exp10];
		*ret = neg ? -v : v;
		return true;
	}
	char buf[128];
	if (n >= sizeof(buf))
		return false;
	memcpy(buf, s, n);
	buf[n] = '\0';
	*ret = strtod(buf, NULL);
	return true;
}
