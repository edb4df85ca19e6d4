/* SPDX-License-Identifier: MIT */
/*
 * check_dbc_noalloc.c: proves that the DBC codec never allocates per frame. This program
 * interposes malloc/calloc/realloc (forwarding to glibc's __libc_* functions) and counts
 * calls around dbc_decode_frame, dbc_signal_decode, dbc_encode_signal, dbc_encode_raw and
 * dbc_message_find on a corpus-like DBC. Under AddressSanitizer, which owns malloc, the
 * counting test cannot run: it is left out of the suite and reported as a skip (a 'SKIP:'
 * line that tests/run-unit counts), never as a pass.
 */
#include "dbc/dbc.h"

#include <stdio.h>

#include "tests/unit/check_main.h"
#include <stdlib.h>
#include <string.h>

#if defined(__SANITIZE_ADDRESS__)
#define NOALLOC_COUNTING 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define NOALLOC_COUNTING 0
#endif
#endif
#ifndef NOALLOC_COUNTING
#define NOALLOC_COUNTING 1
#endif

#if NOALLOC_COUNTING
static long noalloc_calls;

void *__libc_malloc(size_t n);
void *__libc_calloc(size_t a, size_t b);
void *__libc_realloc(void *p, size_t n);

void *malloc(size_t n)
{
	noalloc_calls++;
	return __libc_malloc(n);
}

void *calloc(size_t a, size_t b)
{
	noalloc_calls++;
	return __libc_calloc(a, b);
}

void *realloc(void *p, size_t n)
{
	noalloc_calls++;
	return __libc_realloc(p, n);
}

static const char noalloc_dbc[] = "BO_ 1 A: 8 X\n"
				  " SG_ a : 0|12@1- (0.1,-5) [0|0] \"\" X\n"
				  " SG_ b : 23|16@0+ (1,0) [0|100] \"\" X\n"
				  "BO_ 2147483650 M: 64 X\n"
				  " SG_ S M : 0|8@1+ (1,0) [0|0] \"\" X\n"
				  " SG_ T m1M : 8|8@1+ (1,0) [0|0] \"\" X\n"
				  " SG_ u m2 : 16|64@1+ (1,0) [0|0] \"\" X\n"
				  " SG_ f m0 : 64|32@1- (1,0) [0|0] \"\" X\n"
				  "SG_MUL_VAL_ 2147483650 T S 1-1;\n"
				  "SG_MUL_VAL_ 2147483650 u T 2-2;\n"
				  "SIG_VALTYPE_ 2147483650 f : 1;\n";

START_TEST(test_codec_allocates_nothing)
{
	struct dbc_db *db = NULL;
	struct dbc_value vals[8], v;
	uint8_t data[64];
	size_t n, misses = 0;

	ck_assert_int_eq(dbc_parse(noalloc_dbc, sizeof(noalloc_dbc) - 1, NULL, &db, NULL), 0);
	ck_assert_int_gt(noalloc_calls, 0); /* the counter works: parsing allocates */
	noalloc_calls = 0;
	for (int i = 0; i < 10000; i++) {
		for (int k = 0; k < 64; k++)
			data[k] = (uint8_t)(i * 31 + k * 7);
		data[0] = (uint8_t)(i % 3);
		data[1] = (uint8_t)(i % 4);
		for (size_t mi = 0; mi < dbc_message_count(db); mi++) {
			const struct dbc_message *m = dbc_message_at(db, mi);

			/* No ck_assert in here: Check itself allocates for each one. */
			misses += dbc_message_find(db, m->id, m->extended) != m;
			dbc_decode_frame(m, data, m->length, vals, 8, &n);
			for (uint32_t j = 0; j < m->n_signals; j++) {
				dbc_signal_decode(&m->signals[j], data, 64, &v);
				dbc_encode_signal(&m->signals[j], v.phys + 1, data, 64);
				dbc_encode_raw(&m->signals[j], v.raw.u, data, 64);
			}
		}
	}
	ck_assert_int_eq(noalloc_calls, 0);
	ck_assert_uint_eq(misses, 0);
	dbc_free(db);
}
END_TEST
#endif /* NOALLOC_COUNTING */

static Suite *dbc_noalloc_suite(void)
{
	Suite *s = suite_create("dbc_noalloc");
	TCase *tc = tcase_create("codec");

#if NOALLOC_COUNTING
	tcase_add_test(tc, test_codec_allocates_nothing);
#else
	printf("SKIP: check_dbc_noalloc: test_codec_allocates_nothing: AddressSanitizer "
	       "replaces malloc, so this build cannot count the codec's allocations\n");
#endif
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(dbc_noalloc_suite)
