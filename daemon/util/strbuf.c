/* SPDX-License-Identifier: MIT */
/*
 * strbuf.c: text building without the printf family (see strbuf.h). Owns nothing; pure.
 */
#include "util/strbuf.h"

#include <math.h>
#include <string.h>

void strbuf_init(struct strbuf *b, char *buf, size_t cap)
{
	b->buf = buf;
	b->cap = buf ? cap : 0;
	b->want = 0;
	b->one_line = false;
	if (b->cap > 0)
		b->buf[0] = '\0';
}

void strbuf_chr(struct strbuf *b, char c)
{
	if (b->want + 1 < b->cap) {
		unsigned char u = (unsigned char)c;

		b->buf[b->want] = b->one_line && (u < 0x20 || u == 0x7f) ? ' ' : c;
		b->buf[b->want + 1] = '\0';
	}
	b->want++;
}

void strbuf_mem(struct strbuf *b, const char *s, size_t n)
{
	for (size_t i = 0; i < n; i++)
		strbuf_chr(b, s[i]);
}

void strbuf_str(struct strbuf *b, const char *s)
{
	if (!s)
		s = "(null)";
	strbuf_mem(b, s, strlen(s));
}

static void put_u64(struct strbuf *b, uint64_t v, int min_digits)
{
	char d[24];
	int n = 0;

	do {
		d[n++] = (char)('0' + (int)(v % 10u));
		v /= 10u;
	} while (v > 0 && n < (int)sizeof(d));
	while (n < min_digits && n < (int)sizeof(d))
		d[n++] = '0';
	while (n > 0)
		strbuf_chr(b, d[--n]);
}

void strbuf_uint(struct strbuf *b, uint64_t v)
{
	put_u64(b, v, 1);
}

void strbuf_hex(struct strbuf *b, uint64_t v)
{
	static const char digits[] = "0123456789abcdef";
	char d[16];
	int n = 0;

	do {
		d[n++] = digits[v & 15u];
		v >>= 4;
	} while (v);
	strbuf_str(b, "0x");
	while (n > 0)
		strbuf_chr(b, d[--n]);
}

void strbuf_int(struct strbuf *b, long long v)
{
	if (v < 0) {
		strbuf_chr(b, '-');
		/* Negate in unsigned arithmetic so LLONG_MIN does not overflow. */
		put_u64(b, 0u - (uint64_t)v, 1);
	} else {
		put_u64(b, (uint64_t)v, 1);
	}
}

static bool put_special(struct strbuf *b, double v)
{
	if (isnan(v)) {
		strbuf_str(b, "nan");
		return true;
	}
	if (isinf(v)) {
		strbuf_str(b, v < 0 ? "-inf" : "inf");
		return true;
	}
	return false;
}

static const double pow10_tab[] = { 1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9 };

/* Fixed point into d[]; returns false when it does not fit a uint64. */
static bool put_fixed(struct strbuf *b, double v, int decimals, bool strip)
{
	double scaled = fabs(v) * pow10_tab[decimals];
	uint64_t r, ip, fp, p;

	if (scaled >= 9.0e18)
		return false;
	r = (uint64_t)(scaled + 0.5);
	p = (uint64_t)pow10_tab[decimals];
	ip = r / p;
	fp = r % p;
	if (v < 0 && r > 0)
		strbuf_chr(b, '-');
	put_u64(b, ip, 1);
	if (strip) {
		while (decimals > 0 && fp % 10u == 0) {
			fp /= 10u;
			decimals--;
		}
	}
	if (decimals > 0) {
		strbuf_chr(b, '.');
		put_u64(b, fp, decimals);
	}
	return true;
}

void strbuf_num_g(struct strbuf *b, double v)
{
	int e;
	double m;

	if (put_special(b, v))
		return;
	if (v == 0.0) {
		strbuf_chr(b, '0');
		return;
	}
	e = (int)floor(log10(fabs(v)));
	if (e >= -4 && e < 6) {
		int dec = 5 - e;

		if (dec < 0)
			dec = 0;
		if (dec > 9)
			dec = 9;
		put_fixed(b, v, dec, true);
		return;
	}
	m = v / pow(10.0, e);
	/* Rounding the mantissa to 5 decimals may carry it to 10. */
	if (fabs(m) >= 9.999995) {
		m /= 10.0;
		e++;
	}
	put_fixed(b, m, 5, true);
	strbuf_chr(b, 'e');
	strbuf_chr(b, e < 0 ? '-' : '+');
	put_u64(b, (uint64_t)(e < 0 ? -e : e), 2);
}

void strbuf_num(struct strbuf *b, double v, int decimals)
{
	if (put_special(b, v))
		return;
	if (decimals < 0)
		decimals = 0;
	if (decimals > 9)
		decimals = 9;
	if (!put_fixed(b, v, decimals, false))
		strbuf_num_g(b, v);
}

size_t strbuf_len(const struct strbuf *b)
{
	return b->want;
}

bool strbuf_truncated(const struct strbuf *b)
{
	return b->cap == 0 || b->want >= b->cap;
}
