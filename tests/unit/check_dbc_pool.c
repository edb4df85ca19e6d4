/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of the DBC engine's parse pool and dbc_parse_opts.alloc_large: a file large enough
 * for a pool of 512 KB and more takes its pool from the caller's allocator, and the size that
 * allocator gives, only when the caller gives one (suspd-dbc gives one that rounds up to whole
 * 2 MB huge pages; the daemon, which keeps its database for its lifetime, does not, and neither
 * does NULL opts); a small file never does; the model is the same.
 */
#include "tests/unit/check_main.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dbc/dbc_internal.h"

#define HUGE_PAGE (2u * 1024u * 1024u)

/* The caller's allocator of these tests: whole 2 MB pages, as suspd-dbc's, counted, the
 * first block it gave kept. */
static unsigned int n_large_allocs;
static void *first_large;

static void *alloc_rounded(size_t *size)
{
	size_t n = (*size + HUGE_PAGE - 1) / HUGE_PAGE * HUGE_PAGE;
	void *p = malloc(n);

	n_large_allocs++;
	if (!first_large)
		first_large = p;
	if (p)
		*size = n;
	return p;
}

/* n messages of four signals each: about 250 bytes a message. */
static char *make_dbc(unsigned int n, size_t *ret_len)
{
	size_t cap = 128 + (size_t)n * 320, len = 0;
	char *t = malloc(cap);

	ck_assert_ptr_nonnull(t);
	len += (size_t)snprintf(t + len, cap - len, "VERSION \"\"\n\nBU_: ECU\n\n");
	for (unsigned int i = 0; i < n; i++) {
		len += (size_t)snprintf(t + len, cap - len, "BO_ %u MSG_%u: 8 ECU\n", i + 1, i);
		for (unsigned int k = 0; k < 4; k++)
			len += (size_t)snprintf(t + len, cap - len,
						" SG_ S%u_%u : %u|16@1+ (0.01,0) [0|655.35] \"mm\" "
						"ECU\n",
						i, k, 16 * k);
		t[len++] = '\n';
	}
	t[len] = '\0';
	*ret_len = len;
	return t;
}

static struct dbc_db *parse(const char *text, size_t len, const struct dbc_parse_opts *opts)
{
	struct dbc_db *db = NULL;

	ck_assert_int_eq(dbc_parse(text, len, opts, &db, NULL), 0);
	ck_assert_ptr_nonnull(db);
	return db;
}

START_TEST(test_large_pool_huge_only_when_asked)
{
	struct dbc_parse_opts plain = { .alloc_large = NULL },
			      huge = { .alloc_large = alloc_rounded };
	size_t len;
	char *text = make_dbc(4000, &len); /* about 1 MB of text */
	struct dbc_db *a = parse(text, len, NULL), *b = parse(text, len, &plain), *c;

	ck_assert_uint_eq(n_large_allocs, 0);
	c = parse(text, len, &huge);
	ck_assert_uint_ge(n_large_allocs, 1);
	ck_assert_ptr_eq(c->arena.pool, first_large); /* the pool is the first block */

	ck_assert_uint_gt(a->arena.pool_cap, 512u * 1024u);
	ck_assert_uint_ne(a->arena.pool_cap % HUGE_PAGE, 0);
	ck_assert_uint_eq(b->arena.pool_cap, a->arena.pool_cap);
	ck_assert_uint_eq(c->arena.pool_cap % HUGE_PAGE, 0);
	ck_assert_uint_gt(c->arena.pool_cap, a->arena.pool_cap);
	ck_assert_uint_eq(a->n_messages, 4000);
	ck_assert_uint_eq(c->n_messages, a->n_messages);
	ck_assert_uint_eq(c->n_signals, a->n_signals);
	dbc_free(a);
	dbc_free(b);
	dbc_free(c);
	free(text);
}
END_TEST

START_TEST(test_small_pool_never_huge)
{
	struct dbc_parse_opts huge = { .alloc_large = alloc_rounded };
	size_t len;
	char *text = make_dbc(20, &len);
	unsigned int before = n_large_allocs;
	struct dbc_db *db = parse(text, len, &huge);

	ck_assert_uint_lt(db->arena.pool_cap, 512u * 1024u);
	ck_assert_uint_eq(n_large_allocs, before);
	dbc_free(db);
	free(text);
}
END_TEST

static Suite *dbc_pool_suite(void)
{
	Suite *s = suite_create("dbc_pool");
	TCase *tc = tcase_create("pool");

	tcase_add_test(tc, test_large_pool_huge_only_when_asked);
	tcase_add_test(tc, test_small_pool_never_huge);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(dbc_pool_suite)
