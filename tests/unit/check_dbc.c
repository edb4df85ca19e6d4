/* SPDX-License-Identifier: MIT */
/*
 * check_dbc.c: unit tests of the DBC engine (daemon/dbc/): hand-made bit vectors for Intel
 * and Motorola fields, signedness, IEEE float/double, 1- and 64-bit fields, FD lengths,
 * extended ids, every multiplexing form, encode rounding and clamping, randomised
 * encode/decode round trips against an independent bit-by-bit model, every fatal error and
 * warning (fixtures in tests/data/dbc/ name their expected diagnostics on their first lines),
 * and grammar coverage of every keyword.
 */
#include "dbc/dbc.h"

#include "tests/unit/check_main.h"
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tests/unit/check_io.h"

#define DATA_DIR "tests/data/dbc"

static struct dbc_db *load_text(const char *text, bool strict, struct dbc_report *rep)
{
	struct dbc_parse_opts opts = { .strict = strict };
	struct dbc_db *db = NULL;

	dbc_parse(text, strlen(text), &opts, &db, rep);
	return db;
}

static struct dbc_db *load_ok(const char *text)
{
	struct dbc_report rep;
	struct dbc_db *db = load_text(text, false, &rep);

	ck_assert_msg(db, "parse failed: %u:%u: %s", rep.error.line, rep.error.column,
		      rep.error.text);
	dbc_report_free(&rep);
	return db;
}

/* Independent model: walks the bits as the DBC defines them. */
static uint64_t ref_extract(const uint8_t *d, unsigned start, unsigned len, bool intel)
{
	uint64_t v = 0;
	unsigned b = start;

	if (intel) {
		for (unsigned i = 0; i < len; i++, b++)
			v |= (uint64_t)((d[b / 8] >> (b % 8)) & 1) << i;
		return v;
	}
	for (unsigned i = 0; i < len; i++) {
		v = v << 1 | ((d[b / 8] >> (b % 8)) & 1);
		b = b % 8 == 0 ? b + 15 : b - 1;
	}
	return v;
}

static const struct dbc_signal *sig_of(const struct dbc_db *db, const char *dotted)
{
	const struct dbc_signal *s = dbc_signal_lookup(db, dotted);

	ck_assert_msg(s, "no signal %s", dotted);
	return s;
}

/* ---- bit layout ----------------------------------------------------------------------- */

static const char layout_dbc[] = "BO_ 1 L: 8 X\n"
				 " SG_ i12 : 4|12@1+ (1,0) [0|0] \"\" X\n"
				 " SG_ m12 : 7|12@0+ (1,0) [0|0] \"\" X\n"
				 " SG_ m10 : 3|10@0+ (1,0) [0|0] \"\" X\n"
				 " SG_ i1 : 13|1@1+ (1,0) [0|0] \"\" X\n"
				 " SG_ m1 : 13|1@0+ (1,0) [0|0] \"\" X\n"
				 " SG_ i64 : 0|64@1+ (1,0) [0|0] \"\" X\n"
				 " SG_ m64 : 7|64@0+ (1,0) [0|0] \"\" X\n"
				 " SG_ s8 : 56|8@1- (1,0) [0|0] \"\" X\n"
				 " SG_ s12 : 36|12@1- (0.5,-3) [0|0] \"\" X\n"
				 " SG_ ms16 : 39|16@0- (1,0) [0|0] \"\" X\n"
				 "BO_ 2 W: 16 X\n"
				 " SG_ iw : 3|64@1+ (1,0) [0|0] \"\" X\n"
				 " SG_ mw : 4|64@0+ (1,0) [0|0] \"\" X\n"
				 " SG_ is64 : 64|64@1- (1,0) [0|0] \"\" X\n";

static const struct {
	const char *sig;
	uint64_t raw;
} layout_vectors[] = {
	/* data: AB CD EF 01 23 45 67 89 */
	{ "L.i12", 0xcda }, /* bits 4..15 of 0xCDAB */
	{ "L.m12", 0xabc }, /* byte0 << 4 | byte1 >> 4 */
	{ "L.m10", 0x2f3 }, /* (0xB << 6) | (0xCD >> 2) */
	{ "L.i1", 0 },	    /* byte1 bit 5 of 0xCD = 0 */
	{ "L.m1", 0 },
	{ "L.i64", 0x8967452301efcdabull },
	{ "L.m64", 0xabcdef0123456789ull },
	{ "L.s8", 0x89 },     /* raw bits; -119 signed */
	{ "L.s12", 0x452 },   /* bits 36..47: byte5 << 4 | byte4 >> 4 */
	{ "L.ms16", 0x2345 }, /* byte4 << 8 | byte5 */
};

START_TEST(test_layout_vectors)
{
	static const uint8_t data[8] = { 0xab, 0xcd, 0xef, 0x01, 0x23, 0x45, 0x67, 0x89 };
	struct dbc_db *db = load_ok(layout_dbc);
	struct dbc_value v;

	for (size_t i = 0; i < sizeof(layout_vectors) / sizeof(layout_vectors[0]); i++) {
		const struct dbc_signal *s = sig_of(db, layout_vectors[i].sig);
		uint64_t m = s->length_bits == 64 ? ~0ull : (1ull << s->length_bits) - 1;

		ck_assert_int_eq(dbc_signal_decode(s, data, 8, &v), 0);
		ck_assert_msg((v.raw.u & m) == layout_vectors[i].raw, "%s: %llx != %llx",
			      layout_vectors[i].sig, (unsigned long long)v.raw.u,
			      (unsigned long long)layout_vectors[i].raw);
	}
	ck_assert_int_eq(dbc_signal_decode(sig_of(db, "L.s8"), data, 8, &v), 0);
	ck_assert_int_eq(v.raw.s, -119);
	ck_assert_double_eq(v.phys, -119.0);
	ck_assert_int_eq(dbc_signal_decode(sig_of(db, "L.s12"), data, 8, &v), 0);
	ck_assert_int_eq(v.raw.s, 0x452);
	ck_assert_double_eq_tol(v.phys, 0x452 * 0.5 - 3, 1e-12);
	dbc_free(db);
}
END_TEST

START_TEST(test_layout_negative_and_wide)
{
	uint8_t data[16] = { 0xff, 0x0f, 0, 0, 0, 0x80, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0x80 };
	struct dbc_db *db = load_ok(layout_dbc);
	struct dbc_value v;

	/* s12 at bits 36..47: byte4 high nibble + byte5 = 0x800 -> -2048 -> phys -1027 */
	ck_assert_int_eq(dbc_signal_decode(sig_of(db, "L.s12"), data, 8, &v), 0);
	ck_assert_int_eq(v.raw.s, -2048);
	ck_assert_double_eq_tol(v.phys, -1027.0, 1e-12);
	/* 64-bit fields spanning nine bytes match the bit-by-bit model. */
	for (int k = 0; k < 16; k++)
		data[k] = (uint8_t)(0x5a ^ (k * 37));
	ck_assert_int_eq(dbc_signal_decode(sig_of(db, "W.iw"), data, 16, &v), 0);
	ck_assert_uint_eq(v.raw.u, ref_extract(data, 3, 64, true));
	ck_assert_int_eq(dbc_signal_decode(sig_of(db, "W.mw"), data, 16, &v), 0);
	ck_assert_uint_eq(v.raw.u, ref_extract(data, 4, 64, false));
	data[15] = 0x80;
	ck_assert_int_eq(dbc_signal_decode(sig_of(db, "W.is64"), data, 16, &v), 0);
	ck_assert_int_lt(v.raw.s, 0);
	ck_assert_uint_eq(v.raw.u, ref_extract(data, 64, 64, true));
	/* A signal beyond the payload is refused, not read. */
	ck_assert_int_eq(dbc_signal_decode(sig_of(db, "W.is64"), data, 15, &v), -ERANGE);
	ck_assert_int_eq(dbc_signal_decode(sig_of(db, "L.s8"), data, 7, &v), -ERANGE);
	dbc_free(db);
}
END_TEST

/* ---- float, double, FD, extended ids ------------------------------------------------- */

static const char float_dbc[] =
	"BO_ 2147483905 F: 16 X\n" /* 0x80000101: extended id 0x101 */
	" SG_ f : 0|32@1- (1,0) [0|0] \"\" X\n"
	" SG_ fm : 39|32@0- (2,1) [0|0] \"\" X\n"
	" SG_ d : 64|64@1- (1,0) [0|0] \"\" X\n"
	"BO_ 257 S: 8 X\n"
	" SG_ x : 0|8@1+ (1,0) [0|0] \"\" X\n"
	"BO_ 3 Fd: 64 X\n"
	" SG_ tail : 500|12@1+ (1,0) [0|0] \"\" X\n"
	"BA_DEF_ BO_ \"VFrameFormat\" ENUM \"StandardCAN\",\"ExtendedCAN\",\"StandardCAN_FD\";\n"
	"BA_DEF_DEF_ \"VFrameFormat\" \"StandardCAN\";\n"
	"BA_ \"VFrameFormat\" BO_ 257 2;\n"
	"SIG_VALTYPE_ 2147483905 f : 1;\n"
	"SIG_VALTYPE_ 2147483905 fm : 1;\n"
	"SIG_VALTYPE_ 2147483905 d : 2;\n";

START_TEST(test_float_double)
{
	uint8_t data[16] = { 0x00, 0x00, 0xc0, 0x3f,			 /* 1.5f LE */
			     0xc0, 0x20, 0x00, 0x00,			 /* -2.5f BE (0xC0200000) */
			     0,	   0,	 0,    0,    0, 0, 0x04, 0x40 }; /* 2.5 LE */
	struct dbc_db *db = load_ok(float_dbc);
	const struct dbc_message *m = dbc_message_find(db, 0x101, true);
	struct dbc_value vals[8];
	size_t n;

	ck_assert_ptr_nonnull(m);
	ck_assert_str_eq(m->name, "F");
	ck_assert(m->fd);
	ck_assert_int_eq(dbc_decode_frame(m, data, 16, vals, 8, &n), 0);
	ck_assert_uint_eq(n, 3);
	ck_assert_double_eq(vals[0].phys, 1.5);
	ck_assert_double_eq(vals[1].phys, -2.5 * 2 + 1);
	ck_assert_double_eq(vals[2].phys, 2.5);
	/* Encoding writes the IEEE pattern. */
	uint8_t out[16] = { 0 };
	ck_assert_int_eq(dbc_encode_signal(&m->signals[0], 1.5, out, 16), 0);
	ck_assert_mem_eq(out, data, 4);
	ck_assert_int_eq(dbc_encode_signal(&m->signals[1], -4.0, out, 16), 0);
	ck_assert_mem_eq(out + 4, data + 4, 4);
	ck_assert_int_eq(dbc_encode_signal(&m->signals[2], 2.5, out, 16), 0);
	ck_assert_mem_eq(out, data, 16);
	dbc_free(db);
}
END_TEST

START_TEST(test_ids_and_fd)
{
	struct dbc_db *db = load_ok(float_dbc);
	const struct dbc_message *s = dbc_message_find(db, 0x101, false);
	const struct dbc_message *fd = dbc_message_by_name(db, "Fd");
	uint8_t data[64] = { 0 };
	struct dbc_value v[2];
	size_t n;

	ck_assert_ptr_nonnull(s);
	ck_assert_str_eq(s->name, "S");
	ck_assert(!s->extended);
	ck_assert(s->fd); /* VFrameFormat StandardCAN_FD */
	ck_assert_ptr_null(dbc_message_find(db, 0x102, true));
	ck_assert_ptr_null(dbc_message_find(db, 0x3, true));
	ck_assert_ptr_nonnull(fd);
	ck_assert_uint_eq(fd->length, 64);
	ck_assert(fd->fd);
	data[62] = 0x50;
	data[63] = 0x03; /* bits 500..511: 0x350 >> 4 ... */
	ck_assert_int_eq(dbc_decode_frame(fd, data, 64, v, 2, &n), 0);
	ck_assert_uint_eq(n, 1);
	ck_assert_uint_eq(v[0].raw.u, ref_extract(data, 500, 12, true));
	ck_assert_uint_eq(v[0].raw.u, 0x035);
	ck_assert_int_eq(dbc_decode_frame(fd, data, 48, v, 2, &n), -EMSGSIZE);
	dbc_free(db);
}
END_TEST

START_TEST(test_lookup_many)
{
	/* 300 messages in reverse id order: lookups by id and by name find each. */
	char *text = malloc(300 * 64);
	size_t len = 0;

	ck_assert_ptr_nonnull(text);
	for (int i = 299; i >= 0; i--)
		len += (size_t)sprintf(text + len, "BO_ %d M%d: 8 X\n", i * 5, i);
	struct dbc_db *db = load_ok(text);
	ck_assert_uint_eq(dbc_message_count(db), 300);
	for (int i = 0; i < 300; i++) {
		char name[16];

		snprintf(name, sizeof(name), "M%d", i);
		ck_assert_ptr_eq(dbc_message_find(db, (uint32_t)i * 5, false),
				 dbc_message_by_name(db, name));
		ck_assert_uint_eq(dbc_message_find(db, (uint32_t)i * 5, false)->id,
				  (uint32_t)i * 5);
		ck_assert_ptr_null(dbc_message_find(db, (uint32_t)i * 5 + 1, false));
	}
	ck_assert_ptr_null(dbc_message_by_name(db, "M300"));
	dbc_free(db);
	free(text);
}
END_TEST

/* ---- multiplexing -------------------------------------------------------------------- */

static const char mux_dbc[] = "BO_ 10 Simple: 8 X\n"
			      " SG_ plain : 56|8@1+ (1,0) [0|0] \"\" X\n"
			      " SG_ S M : 0|8@1+ (1,0) [0|0] \"\" X\n"
			      " SG_ a m0 : 8|8@1+ (1,0) [0|0] \"\" X\n"
			      " SG_ b m1 : 8|16@1+ (1,0) [0|0] \"\" X\n"
			      "BO_ 11 Cascade: 8 X\n"
			      " SG_ c1 m1 : 24|8@1- (1,0) [0|0] \"\" X\n"
			      " SG_ c0 m0 : 16|8@1- (1,0) [0|0] \"\" X\n"
			      " SG_ B m2M : 8|8@1- (1,0) [0|0] \"\" X\n"
			      " SG_ a1 m1 : 8|8@1- (1,0) [0|0] \"\" X\n"
			      " SG_ A M : 0|8@1- (1,0) [0|0] \"\" X\n"
			      "BO_ 12 Ranges: 8 X\n"
			      " SG_ S M : 0|8@1+ (1,0) [0|0] \"\" X\n"
			      " SG_ r m0 : 8|8@1+ (1,0) [0|0] \"\" X\n"
			      "VAL_ 10 S 7 \"reserved\" ;\n"
			      "SG_MUL_VAL_ 11 c1 B 1-1;\n"
			      "SG_MUL_VAL_ 11 c0 B 0-0;\n"
			      "SG_MUL_VAL_ 11 B A 2-2;\n"
			      "SG_MUL_VAL_ 11 a1 A 1-1;\n"
			      "SG_MUL_VAL_ 12 r S 3-5, 10-10;\n";

static bool has(const struct dbc_value *v, size_t n, const char *name, double phys)
{
	for (size_t i = 0; i < n; i++)
		if (strcmp(v[i].signal->name, name) == 0)
			return v[i].phys == phys;
	return false;
}

START_TEST(test_mux_simple)
{
	struct dbc_db *db = load_ok(mux_dbc);
	const struct dbc_message *m = dbc_message_by_name(db, "Simple");
	uint8_t d[8] = { 0, 0x34, 0x12, 0, 0, 0, 0, 9 };
	struct dbc_value v[8];
	size_t n;

	ck_assert_int_eq(dbc_decode_frame(m, d, 8, v, 8, &n), 0);
	ck_assert_uint_eq(n, 3);
	ck_assert(has(v, n, "plain", 9) && has(v, n, "S", 0) && has(v, n, "a", 0x34));
	d[0] = 1;
	ck_assert_int_eq(dbc_decode_frame(m, d, 8, v, 8, &n), 0);
	ck_assert_uint_eq(n, 3);
	ck_assert(has(v, n, "b", 0x1234));
	/* 7 selects nothing but is a VAL_ entry: no error. */
	d[0] = 7;
	ck_assert_int_eq(dbc_decode_frame(m, d, 8, v, 8, &n), 0);
	ck_assert_uint_eq(n, 2);
	d[0] = 2;
	ck_assert_int_eq(dbc_decode_frame(m, d, 8, v, 8, &n), -ENOENT);
	ck_assert_int_eq(dbc_decode_frame(m, d, 8, v, 1, &n), -ENOBUFS);
	dbc_free(db);
}
END_TEST

START_TEST(test_mux_cascade)
{
	struct dbc_db *db = load_ok(mux_dbc);
	const struct dbc_message *m = dbc_message_by_name(db, "Cascade");
	uint8_t d[8] = { 2, 1, 0x11, 0xfe, 0, 0, 0, 0 };
	struct dbc_value v[8];
	size_t n;

	ck_assert_int_eq(m->signals[2].mux_role, DBC_MUX_MULTIPLEXED_SWITCH);
	ck_assert_int_eq(dbc_decode_frame(m, d, 8, v, 8, &n), 0);
	ck_assert_uint_eq(n, 3);
	ck_assert(has(v, n, "A", 2) && has(v, n, "B", 1) && has(v, n, "c1", -2));
	d[1] = 0;
	ck_assert_int_eq(dbc_decode_frame(m, d, 8, v, 8, &n), 0);
	ck_assert(has(v, n, "c0", 0x11));
	d[0] = 1;
	ck_assert_int_eq(dbc_decode_frame(m, d, 8, v, 8, &n), 0);
	ck_assert_uint_eq(n, 2);
	ck_assert(has(v, n, "a1", 0));
	/* A nested switch with a value that selects nothing makes the frame an error. */
	d[0] = 2;
	d[1] = 0x80;
	ck_assert_int_eq(dbc_decode_frame(m, d, 8, v, 8, &n), -ENOENT);
	d[0] = 0xd8; /* -40: nothing */
	ck_assert_int_eq(dbc_decode_frame(m, d, 8, v, 8, &n), -ENOENT);
	dbc_free(db);
}
END_TEST

START_TEST(test_mux_ranges)
{
	struct dbc_db *db = load_ok(mux_dbc);
	const struct dbc_message *m = dbc_message_by_name(db, "Ranges");
	static const struct {
		uint8_t sel;
		int rc;
		size_t n;
	} cases[] = { { 2, -ENOENT, 1 }, { 3, 0, 2 },  { 4, 0, 2 },	  { 5, 0, 2 },
		      { 6, -ENOENT, 1 }, { 10, 0, 2 }, { 11, -ENOENT, 1 } };
	struct dbc_value v[4];

	for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
		uint8_t d[8] = { cases[i].sel, 0x42 };
		size_t n;

		ck_assert_int_eq(dbc_decode_frame(m, d, 8, v, 4, &n), cases[i].rc);
		ck_assert_uint_eq(n, cases[i].n);
	}
	dbc_free(db);
}
END_TEST

/* ---- encode -------------------------------------------------------------------------- */

static const char enc_dbc[] = "BO_ 1 E: 8 X\n"
			      " SG_ t : 0|8@1+ (0.1,0) [0|20] \"\" X\n"
			      " SG_ u : 8|8@1+ (1,-10) [0|0] \"\" X\n"
			      " SG_ s : 23|8@0- (1,0) [0|0] \"\" X\n"
			      " SG_ w : 24|4@1+ (1,0) [0|0] \"\" X\n";

START_TEST(test_encode_round_clamp)
{
	struct dbc_db *db = load_ok(enc_dbc);
	const struct dbc_message *m = dbc_message_by_name(db, "E");
	uint8_t d[8] = { 0 };

	ck_assert_int_eq(dbc_encode_signal(&m->signals[0], 1.26, d, 8), 0);
	ck_assert_uint_eq(d[0], 13); /* 12.6 -> 13 */
	ck_assert_int_eq(dbc_encode_signal(&m->signals[0], 1.24, d, 8), 0);
	ck_assert_uint_eq(d[0], 12);
	ck_assert_int_eq(dbc_encode_signal(&m->signals[0], 0.25, d, 8), 0);
	ck_assert_uint_eq(d[0], 3); /* 2.5 rounds away from zero */
	ck_assert_int_eq(dbc_encode_signal(&m->signals[0], 30, d, 8), DBC_ENCODE_CLAMPED);
	ck_assert_uint_eq(d[0], 200); /* max 20 */
	ck_assert_int_eq(dbc_encode_signal(&m->signals[0], -1, d, 8), DBC_ENCODE_CLAMPED);
	ck_assert_uint_eq(d[0], 0);
	/* Raw range clamping when min == max. */
	ck_assert_int_eq(dbc_encode_signal(&m->signals[1], 300, d, 8), DBC_ENCODE_CLAMPED);
	ck_assert_uint_eq(d[1], 255);
	ck_assert_int_eq(dbc_encode_signal(&m->signals[1], -20, d, 8), DBC_ENCODE_CLAMPED);
	ck_assert_uint_eq(d[1], 0);
	ck_assert_int_eq(dbc_encode_signal(&m->signals[1], -7, d, 8), 0);
	ck_assert_uint_eq(d[1], 3);
	ck_assert_int_eq(dbc_encode_signal(&m->signals[2], -128, d, 8), 0);
	ck_assert_uint_eq(d[2], 0x80);
	ck_assert_int_eq(dbc_encode_signal(&m->signals[2], -129, d, 8), DBC_ENCODE_CLAMPED);
	ck_assert_uint_eq(d[2], 0x80);
	ck_assert_int_eq(dbc_encode_signal(&m->signals[2], 127.6, d, 8), DBC_ENCODE_CLAMPED);
	ck_assert_uint_eq(d[2], 0x7f);
	ck_assert_int_eq(dbc_encode_signal(&m->signals[2], -1.4, d, 8), 0);
	ck_assert_uint_eq(d[2], 0xff);
	/* Neighbouring bits are left alone. */
	d[3] = 0xf0;
	ck_assert_int_eq(dbc_encode_signal(&m->signals[3], 5, d, 8), 0);
	ck_assert_uint_eq(d[3], 0xf5);
	ck_assert_int_eq(dbc_encode_signal(&m->signals[3], NAN, d, 8), -EDOM);
	ck_assert_int_eq(dbc_encode_signal(&m->signals[3], 1, d, 3), -ERANGE);
	ck_assert_uint_eq(d[3], 0xf5);
	dbc_free(db);
}
END_TEST

/* Random layouts and values: encode_raw then decode gives back the bits, agrees with the
 * bit-by-bit model, and leaves every other bit unchanged. */
START_TEST(test_roundtrip_random)
{
	uint64_t seed = 0x9e3779b97f4a7c15ull;
	char text[256];

	for (int iter = 0; iter < 2000; iter++) {
		seed ^= seed << 13;
		seed ^= seed >> 7;
		seed ^= seed << 17;
		unsigned len = 1 + (unsigned)(seed % 64);
		bool intel = (seed >> 8) & 1, sgn = (seed >> 9) & 1;
		unsigned start;

		if (intel) {
			start = (unsigned)((seed >> 16) % (512 - len + 1));
		} else {
			/* Motorola: MSB start bit whose field ends inside 64 bytes. */
			unsigned msb_be = (unsigned)((seed >> 16) % (512 - len + 1));
			start = (msb_be / 8) * 8 + (7 - msb_be % 8);
		}
		snprintf(text, sizeof(text),
			 "BO_ 1 R: 64 X\n SG_ r : %u|%u@%d%c (1,0) [0|0] \"\" X\n", start, len,
			 intel, sgn ? '-' : '+');
		struct dbc_db *db = load_ok(text);
		const struct dbc_signal *s = dbc_message_at(db, 0)->signals;
		uint8_t d[64], before[64];
		uint64_t raw = seed * 0x2545f4914f6cdd1dull;
		uint64_t m = len == 64 ? ~0ull : (1ull << len) - 1;
		struct dbc_value v;

		for (int k = 0; k < 64; k++)
			d[k] = (uint8_t)(seed >> (k % 56)) ^ (uint8_t)k;
		memcpy(before, d, 64);
		ck_assert_int_eq(dbc_encode_raw(s, raw, d, 64), 0);
		ck_assert_int_eq(dbc_signal_decode(s, d, 64, &v), 0);
		ck_assert_uint_eq(ref_extract(d, start, len, intel), raw & m);
		if (sgn && len < 64 && ((raw >> (len - 1)) & 1))
			ck_assert_uint_eq(v.raw.u, (raw & m) | ~m);
		else
			ck_assert_uint_eq(v.raw.u & m, raw & m);
		/* Restore the field from before: the whole frame must then be unchanged. */
		ck_assert_int_eq(dbc_encode_raw(s, ref_extract(before, start, len, intel), d, 64),
				 0);
		ck_assert_mem_eq(d, before, 64);
		/* In place on a cleared struct dbc_frame: the bytes of dbc_encode_raw on a zeroed
		 * payload, and the margins stay zero. */
		{
			static const uint8_t zero[DBC_FRAME_MARGIN];
			struct dbc_frame fr;
			uint8_t ref[64] = { 0 };

			memset(&fr, 0xa5, sizeof(fr));
			dbc_frame_clear(&fr, 64);
			ck_assert_int_eq(dbc_frame_put_raw(&fr, 64, s, raw), 0);
			ck_assert_int_eq(dbc_encode_raw(s, raw, ref, 64), 0);
			ck_assert_mem_eq(fr.bytes + DBC_FRAME_MARGIN, ref, 64);
			ck_assert_mem_eq(fr.bytes, zero, DBC_FRAME_MARGIN);
			ck_assert_mem_eq(fr.bytes + DBC_FRAME_MARGIN + 64, zero, DBC_FRAME_MARGIN);
			ck_assert_int_eq(dbc_frame_put_raw(&fr, s->message->length - 1u, s, raw),
					 s->priv_end_byte > s->message->length - 1u ? -ERANGE : 0);
		}
		/* Physical round trip with scaling 1: encode(decode(x)) == x. */
		if (len <= 52) {
			uint8_t e[64] = { 0 };
			struct dbc_value w;
			struct dbc_frame fr;

			ck_assert_int_eq(dbc_encode_signal(s, v.phys, e, 64), 0);
			ck_assert_int_eq(dbc_signal_decode(s, e, 64, &w), 0);
			ck_assert_double_eq(w.phys, v.phys);
			dbc_frame_clear(&fr, 64);
			ck_assert_int_eq(dbc_frame_put(&fr, 64, s, v.phys), 0);
			ck_assert_mem_eq(fr.bytes + DBC_FRAME_MARGIN, e, 64);
		}
		dbc_free(db);
	}
}
END_TEST

/* ---- diagnostics --------------------------------------------------------------------- */

/* Every tests/data/dbc/bad_*.dbc: "// error: L:C: text" on line 1 is the parse error. */
START_TEST(test_fixture_errors)
{
	DIR *dir = opendir(DATA_DIR);
	struct dirent *e;
	int count = 0;

	ck_assert_ptr_nonnull(dir);
	while ((e = readdir(dir))) {
		char path[512], want[256], got[300];
		struct dbc_report rep;
		struct dbc_db *db = NULL;
		size_t len;

		if (strncmp(e->d_name, "bad_", 4) != 0)
			continue;
		snprintf(path, sizeof(path), "%s/%s", DATA_DIR, e->d_name);
		char *text = check_read_file(path, &len);
		ck_assert_msg(sscanf(text, "// error: %255[^\n]", want) == 1, "%s: no expectation",
			      path);
		ck_assert_int_eq(dbc_parse(text, len, NULL, &db, &rep), -EINVAL);
		ck_assert_ptr_null(db);
		ck_assert(rep.failed);
		snprintf(got, sizeof(got), "%u:%u: %s", rep.error.line, rep.error.column,
			 rep.error.text);
		ck_assert_msg(strcmp(got, want) == 0, "%s: got '%s', want '%s'", path, got, want);
		dbc_report_free(&rep);
		free(text);
		count++;
	}
	closedir(dir);
	ck_assert_int_ge(count, 15);
}
END_TEST

/* Every warn_*.dbc: its "// warning: L:C: text" lines are exactly the warnings; strict mode
 * turns the first one into the error. */
START_TEST(test_fixture_warnings)
{
	DIR *dir = opendir(DATA_DIR);
	struct dirent *e;
	int count = 0;

	ck_assert_ptr_nonnull(dir);
	while ((e = readdir(dir))) {
		char path[512];
		struct dbc_parse_opts strict = { .strict = true };
		struct dbc_report rep;
		struct dbc_db *db = NULL;
		size_t len, nwant = 0;

		if (strncmp(e->d_name, "warn_", 5) != 0)
			continue;
		snprintf(path, sizeof(path), "%s/%s", DATA_DIR, e->d_name);
		char *text = check_read_file(path, &len);
		ck_assert_int_eq(dbc_parse(text, len, NULL, &db, &rep), 0);
		ck_assert_ptr_nonnull(db);
		for (const char *p = text; strncmp(p, "// warning: ", 12) == 0;
		     p = strchr(p, '\n') + 1) {
			char want[256];
			bool found = false;

			ck_assert_int_eq(sscanf(p + 12, "%255[^\r\n]", want), 1);
			for (size_t i = 0; i < rep.n_warnings && !found; i++) {
				char got[300];

				snprintf(got, sizeof(got), "%u:%u: %s", rep.warnings[i].line,
					 rep.warnings[i].column, rep.warnings[i].text);
				found = strcmp(got, want) == 0;
			}
			ck_assert_msg(found, "%s: warning '%s' not given (first: %u:%u: %s)", path,
				      want, rep.n_warnings ? rep.warnings[0].line : 0,
				      rep.n_warnings ? rep.warnings[0].column : 0,
				      rep.n_warnings ? rep.warnings[0].text : "none");
			nwant++;
		}
		ck_assert_msg(rep.n_warnings == nwant, "%s: %zu warnings, %zu expected", path,
			      rep.n_warnings, nwant);
		dbc_report_free(&rep);
		dbc_free(db);
		db = NULL;
		ck_assert_int_eq(dbc_parse(text, len, &strict, &db, &rep), -EINVAL);
		ck_assert_ptr_null(db);
		ck_assert_uint_ne(rep.error.code, DBC_WARN_NONE);
		dbc_report_free(&rep);
		free(text);
		count++;
	}
	closedir(dir);
	ck_assert_int_ge(count, 10);
}
END_TEST

START_TEST(test_warning_cap_and_garbage)
{
	/* Many warnings are capped; binary garbage fails cleanly with a position. */
	size_t n = 5000 * 32;
	char *text = malloc(n + 1);
	size_t len = 0;
	struct dbc_parse_opts opts = { .max_warnings = 100 };
	struct dbc_report rep;
	struct dbc_db *db = NULL;

	ck_assert_ptr_nonnull(text);
	for (int i = 0; i < 5000; i++)
		len += (size_t)sprintf(text + len, "BO_ %d M%d: 8 X\n", 4096 + i, i);
	ck_assert_int_eq(dbc_parse(text, len, &opts, &db, &rep), 0);
	ck_assert_uint_eq(rep.n_warnings, 100);
	ck_assert_uint_eq(rep.n_warnings_dropped, 4900);
	dbc_report_free(&rep);
	dbc_free(db);
	for (size_t i = 0; i < 4096; i++)
		text[i] = (char)(i * 5919 % 251);
	ck_assert_int_eq(dbc_parse(text, 4096, NULL, &db, &rep), -EINVAL);
	ck_assert_ptr_null(db);
	ck_assert_uint_gt(rep.error.line, 0);
	dbc_report_free(&rep);
	ck_assert_int_eq(dbc_parse("", 0, NULL, &db, &rep), 0);
	ck_assert_uint_eq(dbc_message_count(db), 0);
	dbc_free(db);
	dbc_report_free(&rep);
	free(text);
}
END_TEST

/* ---- grammar ------------------------------------------------------------------------- */

START_TEST(test_grammar_fixture)
{
	size_t len;
	char *text = check_read_file(DATA_DIR "/grammar.dbc", &len);
	struct dbc_parse_opts strict = { .strict = true };
	struct dbc_report rep;
	struct dbc_db *db = NULL;
	struct dbc_attr_value av;

	ck_assert_msg(dbc_parse(text, len, &strict, &db, &rep) == 0, "%u:%u: %s", rep.error.line,
		      rep.error.column, rep.error.text);
	ck_assert_uint_eq(rep.n_warnings, 0);
	dbc_report_free(&rep);
	ck_assert_str_eq(dbc_version(db), "1.2 grammar");
	ck_assert_uint_eq(dbc_node_count(db), 3);
	ck_assert_str_eq(dbc_node_at(db, 1), "1Display");
	ck_assert_uint_eq(dbc_message_count(db), 3);
	ck_assert_uint_eq(dbc_signal_count(db), 11);

	const struct dbc_message *st = dbc_message_by_name(db, "Status");
	ck_assert_uint_eq(st->id, 291);
	ck_assert_uint_eq(st->cycle_time_ms, 100);
	ck_assert_str_eq(st->transmitter, "ECU");
	ck_assert_str_eq(st->comment, "Status of the \"thing\"");
	ck_assert_uint_eq(st->n_senders, 2);
	ck_assert_str_eq(st->senders[1], "Sensor");
	ck_assert(!st->fd);

	const struct dbc_signal *sp = sig_of(db, "Status.Speed");
	ck_assert_double_eq(sp->factor, 0.25);
	ck_assert_double_eq(sp->max, 16383.75);
	ck_assert_str_eq(sp->unit, "km/h");
	ck_assert_str_eq(sp->comment, "Vehicle speed");
	ck_assert_uint_eq(sp->n_receivers, 2);
	ck_assert_str_eq(sp->receivers[1], "1Display");
	ck_assert(sp->has_start_value);
	ck_assert_double_eq(sp->start_value_raw, 400);

	const struct dbc_signal *tp = sig_of(db, "Status.Temp");
	ck_assert_double_eq(tp->factor, 0.1);
	ck_assert_double_eq(tp->offset, -40);
	ck_assert_double_eq(tp->min, -244.8);
	ck_assert_str_eq(tp->unit, "\xb0"
				   "C"); /* cp1252 kept as written */
	ck_assert_int_eq(tp->byte_order, DBC_ORDER_MOTOROLA);
	ck_assert(tp->is_signed);
	ck_assert_double_eq(tp->start_value_raw, -3);

	const struct dbc_signal *cnt = sig_of(db, "Status.0_COUNTER");
	ck_assert_uint_eq(cnt->n_values, 2);
	ck_assert_str_eq(dbc_value_text(cnt, 15), "Invalid");
	ck_assert_str_eq(dbc_value_text(cnt, 0), "Start");
	ck_assert_ptr_null(dbc_value_text(cnt, 3));
	ck_assert_double_eq(cnt->start_value_raw, 0); /* the default */

	const struct dbc_message *ef = dbc_message_find(db, 0x18fef100, true);
	ck_assert_ptr_nonnull(ef);
	ck_assert(ef->fd);
	ck_assert_uint_eq(ef->length, 16);
	ck_assert_int_eq(sig_of(db, "Ext_Float.F32")->value_type, DBC_VALUE_FLOAT);
	ck_assert_int_eq(sig_of(db, "Ext_Float.F64")->value_type, DBC_VALUE_DOUBLE);
	ck_assert_double_eq(sig_of(db, "Ext_Float.F32")->min, -3.4e38);

	const struct dbc_message *mx = dbc_message_by_name(db, "Muxed");
	ck_assert_uint_eq(mx->cycle_time_ms, 20);
	const struct dbc_signal *a = sig_of(db, "Muxed.A");
	ck_assert_uint_eq(a->n_mux_ranges, 2);
	ck_assert_int_eq(a->mux_ranges[1].lo, 4);
	ck_assert_int_eq(a->mux_ranges[1].hi, 6);
	ck_assert_ptr_eq(sig_of(db, "Muxed.C")->mux_switch, sig_of(db, "Muxed.Sub"));

	ck_assert(dbc_attr_get(db, "BusType", DBC_OBJ_NETWORK, NULL, &av));
	ck_assert_str_eq(av.text, "CAN FD");
	ck_assert(dbc_attr_get(db, "NodeAddress", DBC_OBJ_NODE, "ECU", &av));
	ck_assert_double_eq(av.number, 17);
	ck_assert(dbc_attr_get(db, "NodeAddress", DBC_OBJ_NODE, "Sensor", &av));
	ck_assert_double_eq(av.number, 0);
	ck_assert(dbc_attr_get(db, "VFrameFormat", DBC_OBJ_MESSAGE, ef, &av));
	ck_assert_str_eq(av.text, "ExtendedCAN_FD");
	ck_assert(dbc_attr_get(db, "VFrameFormat", DBC_OBJ_MESSAGE, st, &av));
	ck_assert_str_eq(av.text, "StandardCAN");
	ck_assert(!dbc_attr_get(db, "Nope", DBC_OBJ_MESSAGE, st, &av));
	ck_assert(!dbc_attr_get(db, "GenMsgCycleTime", DBC_OBJ_SIGNAL, sp, &av)); /* wrong kind */
	ck_assert(dbc_attr_get(db, "GenMsgCycleTime", DBC_OBJ_MESSAGE, st, &av));
	ck_assert_double_eq(av.number, 100);
	ck_assert(dbc_attr_get(db, "SigTimeout", DBC_OBJ_REL_NODE_SIGNAL, NULL, &av));
	ck_assert_double_eq(av.number, 100); /* relations: the default */
	dbc_free(db);
	free(text);
}
END_TEST

/* Loads a fixture in strict mode (no warnings allowed). */
static struct dbc_db *load_fixture_strict(const char *name)
{
	char path[256];
	size_t len;
	struct dbc_parse_opts strict = { .strict = true };
	struct dbc_report rep;
	struct dbc_db *db = NULL;

	snprintf(path, sizeof(path), "%s/%s", DATA_DIR, name);
	char *text = check_read_file(path, &len);
	ck_assert_msg(dbc_parse(text, len, &strict, &db, &rep) == 0, "%s:%u:%u: %s", name,
		      rep.error.line, rep.error.column, rep.error.text);
	dbc_report_free(&rep);
	free(text);
	return db;
}

/* NS_ followed by statements without a BS_ in between: they are statements, not NS_ names. */
START_TEST(test_ns_without_bs)
{
	struct dbc_db *db = load_fixture_strict("ns_without_bs.dbc");
	struct dbc_attr_value av;

	ck_assert_uint_eq(dbc_node_count(db), 2);
	ck_assert_uint_eq(dbc_message_count(db), 1);
	const struct dbc_message *m = dbc_message_by_name(db, "Msg");
	ck_assert_uint_eq(m->cycle_time_ms, 50);
	ck_assert(dbc_attr_get(db, "GenMsgCycleTime", DBC_OBJ_MESSAGE, m, &av));
	ck_assert_str_eq(sig_of(db, "Msg.Sig")->comment, "the signal");
	dbc_free(db);

	/* The one-line form of the list still works; "CM_ BO_ ..." at the start of a line after
	 * it is a statement (here one naming a message not yet defined: a warning). */
	struct dbc_report rep;
	db = load_text("NS_ : CM_ BA_DEF_ VAL_\n"
		       "CM_ BO_ 1 \"msg\";\n"
		       "BO_ 1 M: 1 X\n",
		       false, &rep);
	ck_assert_msg(db, "%u:%u: %s", rep.error.line, rep.error.column, rep.error.text);
	ck_assert_uint_eq(rep.n_warnings, 1);
	ck_assert_str_eq(rep.warnings[0].text, "CM_ BO_ names unknown message id 1");
	ck_assert_uint_eq(rep.warnings[0].line, 2);
	dbc_report_free(&rep);
	dbc_free(db);
}
END_TEST

/* A unit string that spans lines: the receivers after it stay the signal's. */
START_TEST(test_unit_multiline)
{
	struct dbc_db *db = load_fixture_strict("unit_multiline.dbc");
	const struct dbc_signal *t = sig_of(db, "Msg.Temp");

	ck_assert_str_eq(t->unit, "deg\nC");
	ck_assert_uint_eq(t->n_receivers, 2);
	ck_assert_str_eq(t->receivers[0], "Display");
	ck_assert_str_eq(t->receivers[1], "Logger");
	const struct dbc_signal *n = sig_of(db, "Msg.Next");
	ck_assert_uint_eq(n->n_receivers, 1);
	ck_assert_str_eq(n->receivers[0], "Logger");
	dbc_free(db);
}
END_TEST

START_TEST(test_pseudo_message_and_lf)
{
	/* VECTOR__INDEPENDENT_SIG_MSG is not a frame; references to it are silent. */
	struct dbc_report rep;
	struct dbc_db *db = load_text("BO_ 3221225472 VECTOR__INDEPENDENT_SIG_MSG: 0 Vector__XXX\n"
				      " SG_ x : 0|8@1+ (1,0) [0|0] \"\" X\n"
				      "CM_ SG_ 3221225472 x \"c\";\n"
				      "BO_ 1 Real: 1 X\n",
				      true, &rep);

	ck_assert_ptr_nonnull(db);
	ck_assert_uint_eq(dbc_message_count(db), 1);
	ck_assert_uint_eq(dbc_signal_count(db), 0);
	ck_assert_uint_eq(rep.n_warnings, 0);
	dbc_report_free(&rep);
	dbc_free(db);
}
END_TEST

/* Cycles, absurd cascades and huge messages load (with warnings) in bounded time. */
START_TEST(test_mux_limits)
{
	size_t cap = 4 << 20, len = 0;
	char *text = malloc(cap);
	struct dbc_report rep;
	struct dbc_db *db = NULL;
	struct dbc_value v[128];
	uint8_t d[16] = { 1, 1 };
	size_t n, cycle_warns = 0;

	ck_assert_ptr_nonnull(text);
	len += (size_t)sprintf(text + len, "BO_ 1 Cyc: 8 X\n"
					   " SG_ A m1M : 0|8@1+ (1,0) [0|0] \"\" X\n"
					   " SG_ B m1M : 8|8@1+ (1,0) [0|0] \"\" X\n"
					   " SG_ P : 16|8@1+ (1,0) [0|0] \"\" X\n"
					   "SG_MUL_VAL_ 1 A B 1-1;\nSG_MUL_VAL_ 1 B A 1-1;\n");
	/* A cascade of 100 switches: s0 M, s(k) selected by s(k-1) = 0. */
	len += (size_t)sprintf(text + len,
			       "BO_ 2 Deep: 16 X\n SG_ s0 M : 0|1@1+ (1,0) [0|0] \"\" X\n");
	for (int k = 1; k < 100; k++)
		len += (size_t)sprintf(text + len, " SG_ s%d m0M : %d|1@1+ (1,0) [0|0] \"\" X\n", k,
				       k);
	for (int k = 1; k < 100; k++)
		len += (size_t)sprintf(text + len, "SG_MUL_VAL_ 2 s%d s%d 0-0;\n", k, k - 1);
	/* 3000 overlapping signals in one message. */
	len += (size_t)sprintf(text + len, "BO_ 3 Huge: 8 X\n");
	for (int k = 0; k < 3000; k++)
		len += (size_t)sprintf(text + len, " SG_ h%d : 0|8@1+ (1,0) [0|0] \"\" X\n", k);
	ck_assert_uint_lt(len, cap);
	ck_assert_int_eq(dbc_parse(text, len, NULL, &db, &rep), 0);
	for (size_t i = 0; i < rep.n_warnings; i++)
		cycle_warns += strstr(rep.warnings[i].text, "cycle or a cascade") != NULL;
	/* A (B then hangs below it) and s65 (s66.. hang below it): the rest never decode. */
	ck_assert_uint_eq(cycle_warns, 2);
	ck_assert(strstr(rep.warnings[rep.n_warnings - 1].text, "too many signals") != NULL);
	const struct dbc_message *cyc = dbc_message_by_name(db, "Cyc");
	ck_assert_int_eq(dbc_decode_frame(cyc, d, 8, v, 128, &n), 0);
	ck_assert_uint_eq(n, 1); /* only P */
	const struct dbc_message *deep = dbc_message_by_name(db, "Deep");
	memset(d, 0, sizeof(d));
	ck_assert_int_eq(dbc_decode_frame(deep, d, 16, v, 128, &n), 0);
	ck_assert_uint_eq(n, 65); /* s0..s64 */
	dbc_report_free(&rep);
	dbc_free(db);
	free(text);
}
END_TEST

static Suite *dbc_suite(void)
{
	Suite *s = suite_create("dbc");
	TCase *tc;

	tc = tcase_create("layout");
	tcase_add_test(tc, test_layout_vectors);
	tcase_add_test(tc, test_layout_negative_and_wide);
	suite_add_tcase(s, tc);
	tc = tcase_create("types");
	tcase_add_test(tc, test_float_double);
	tcase_add_test(tc, test_ids_and_fd);
	tcase_add_test(tc, test_lookup_many);
	suite_add_tcase(s, tc);
	tc = tcase_create("mux");
	tcase_add_test(tc, test_mux_simple);
	tcase_add_test(tc, test_mux_cascade);
	tcase_add_test(tc, test_mux_ranges);
	tcase_add_test(tc, test_mux_limits);
	suite_add_tcase(s, tc);
	tc = tcase_create("encode");
	tcase_add_test(tc, test_encode_round_clamp);
	tcase_add_test(tc, test_roundtrip_random);
	tcase_set_timeout(tc, 30);
	suite_add_tcase(s, tc);
	tc = tcase_create("diagnostics");
	tcase_add_test(tc, test_fixture_errors);
	tcase_add_test(tc, test_fixture_warnings);
	tcase_add_test(tc, test_warning_cap_and_garbage);
	suite_add_tcase(s, tc);
	tc = tcase_create("grammar");
	tcase_add_test(tc, test_grammar_fixture);
	tcase_add_test(tc, test_pseudo_message_and_lf);
	tcase_add_test(tc, test_ns_without_bs);
	tcase_add_test(tc, test_unit_multiline);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(dbc_suite)
