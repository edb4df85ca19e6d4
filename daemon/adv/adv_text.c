/* SPDX-License-Identifier: MIT */
/*
 * Text building without the printf family (see adv_text.h). Owns nothing; pure.
 */
#include "adv/adv_text.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>

void adv_text_init(struct adv_text *t, char *buf, size_t len)
{
	t->buf = buf;
	t->len = buf ? len : 0;
	t->want = 0;
	if (t->len > 0)
		t->buf[0] = '\0';
}

void adv_text_chr(struct adv_text *t, char c)
{
	if (t->len > 0 && t->want + 1 < t->len) {
		t->buf[t->want] = c;
		t->buf[t->want + 1] = '\0';
	}
	t->want++;
}

void adv_text_str(struct adv_text *t, const char *s)
{
	if (!s)
		s = "(null)";
	while (*s)
		adv_text_chr(t, *s++);
}

static void put_u64(struct adv_text *t, uint64_t v, int min_digits)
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
		adv_text_chr(t, d[--n]);
}

void adv_text_int(struct adv_text *t, long long v)
{
	if (v < 0) {
		adv_text_chr(t, '-');
		/* Negate in unsigned arithmetic so LLONG_MIN does not overflow. */
		put_u64(t, 0u - (uint64_t)v, 1);
	} else {
		put_u64(t, (uint64_t)v, 1);
	}
}

static bool put_special(struct adv_text *t, double v)
{
	if (isnan(v)) {
		adv_text_str(t, "nan");
		return true;
	}
	if (isinf(v)) {
		adv_text_str(t, v < 0 ? "-inf" : "inf");
		return true;
	}
	return false;
}

static const double pow10_tab[] = { 1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9 };

/* Fixed point into d[]; returns false when it does not fit a uint64. */
static bool put_fixed(struct adv_text *t, double v, int decimals, bool strip)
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
		adv_text_chr(t, '-');
	put_u64(t, ip, 1);
	if (strip) {
		while (decimals > 0 && fp % 10u == 0) {
			fp /= 10u;
			decimals--;
		}
	}
	if (decimals > 0) {
		adv_text_chr(t, '.');
		put_u64(t, fp, decimals);
	}
	return true;
}

void adv_text_num_g(struct adv_text *t, double v)
{
	int e;
	double m;

	if (put_special(t, v))
		return;
	if (v == 0.0) {
		adv_text_chr(t, '0');
		return;
	}
	e = (int)floor(log10(fabs(v)));
	if (e >= -4 && e < 6) {
		int dec = 5 - e;

		if (dec < 0)
			dec = 0;
		if (dec > 9)
			dec = 9;
		put_fixed(t, v, dec, true);
		return;
	}
	m = v / pow(10.0, e);
	/* Rounding the mantissa to 5 decimals may carry it to 10. */
	if (fabs(m) >= 9.999995) {
		m /= 10.0;
		e++;
	}
	put_fixed(t, m, 5, true);
	adv_text_chr(t, 'e');
	adv_text_chr(t, e < 0 ? '-' : '+');
	put_u64(t, (uint64_t)(e < 0 ? -e : e), 2);
}

void adv_text_num(struct adv_text *t, double v, int decimals)
{
	if (put_special(t, v))
		return;
	if (decimals < 0)
		decimals = 0;
	if (decimals > 9)
		decimals = 9;
	if (!put_fixed(t, v, decimals, false))
		adv_text_num_g(t, v);
}

size_t adv_text_len(const struct adv_text *t)
{
	return t->want;
}

bool adv_text_truncated(const struct adv_text *t)
{
	return t->len == 0 || t->want >= t->len;
}

int adv_text_fail(char *msg, size_t len, const char *field, double value, const char *why)
{
	struct adv_text t;

	adv_text_init(&t, msg, len);
	adv_text_str(&t, field);
	adv_text_str(&t, ": ");
	adv_text_num_g(&t, value);
	adv_text_chr(&t, ' ');
	adv_text_str(&t, why);
	return -EINVAL;
}

const char *adv_text_indexed(char *buf, size_t len, const char *base, unsigned index)
{
	struct adv_text t;

	adv_text_init(&t, buf, len);
	adv_text_str(&t, base);
	adv_text_chr(&t, '[');
	adv_text_int(&t, (long long)index);
	adv_text_chr(&t, ']');
	return buf;
}
