/* SPDX-License-Identifier: MIT */
/*
 * dbc_tool_fmt.c: fast number formatting for the JSON output of suspd-dbc decode. Integers
 * are written directly; a double is written as the shortest decimal that reads back as the
 * same double: a fast path finds short decimals (up to 9 fraction digits) with exact
 * arithmetic, the rest go through "%.15g"/"%.16g"/"%.17g" and strtod() verification.
 */
#include "tools/dbc_tool_fmt.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

size_t dbc_tool_fmt_uint(char *out, uint64_t v)
{
	char tmp[20];
	size_t i = sizeof(tmp), n;

	do {
		tmp[--i] = (char)('0' + v % 10);
		v /= 10;
	} while (v);
	n = sizeof(tmp) - i;
	memcpy(out, tmp + i, n);
	return n;
}

size_t dbc_tool_fmt_int(char *out, int64_t v)
{
	if (v < 0) {
		out[0] = '-';
		return 1 + dbc_tool_fmt_uint(out + 1, 0 - (uint64_t)v);
	}
	return dbc_tool_fmt_uint(out, (uint64_t)v);
}

static const double dbc_tool_p10[] = { 1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9 };

/* "r" with k fraction digits, e.g. r = 12345, k = 2 -> "123.45". */
static size_t dbc_tool_fmt_fixed(char *out, int64_t r, int k)
{
	char digits[24];
	size_t n = 0, nd;
	uint64_t u;

	if (r < 0) {
		out[n++] = '-';
		u = 0 - (uint64_t)r;
	} else {
		u = (uint64_t)r;
	}
	nd = dbc_tool_fmt_uint(digits, u);
	if ((int)nd <= k) {
		out[n++] = '0';
		out[n++] = '.';
		for (int i = 0; i < k - (int)nd; i++)
			out[n++] = '0';
		memcpy(out + n, digits, nd);
		return n + nd;
	}
	memcpy(out + n, digits, nd - (size_t)k);
	n += nd - (size_t)k;
	out[n++] = '.';
	memcpy(out + n, digits + nd - (size_t)k, (size_t)k);
	return n + (size_t)k;
}

#ifdef __SIZEOF_INT128__
static const double dbc_tool_p10d[] = { 1e0,  1e1,  1e2,  1e3,	1e4,  1e5,  1e6,  1e7,
					1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
					1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22 };

/* round(|v| * 10^k), exact (half to even), for 0 <= k <= 22 and |v| < 2^64. */
static uint64_t dbc_tool_scaled(double v, int k)
{
	int e;
	double f = frexp(fabs(v), &e); /* |v| = f * 2^e, 0.5 <= f < 1 */
	uint64_t m = (uint64_t)ldexp(f, 53);
	unsigned __int128 p10 = k > 19 ? (unsigned __int128)10000000000000000000ull *
						 (uint64_t)dbc_tool_p10d[k - 19]
				       : (uint64_t)dbc_tool_p10d[k];
	unsigned __int128 x = (unsigned __int128)m * p10;
	int sh = 53 - e; /* |v| * 10^k = x / 2^sh */

	if (sh <= 0)
		return (uint64_t)(x << -sh);
	if (sh >= 127)
		return 0;
	unsigned __int128 q = x >> sh, r = x - (q << sh), half = (unsigned __int128)1 << (sh - 1);
	if (r > half || (r == half && (q & 1)))
		q++;
	return (uint64_t)q;
}

/* |v| in [1e-5, 1e16): the shortest of 15, 16 or 17 significant digits that reads back as v,
 * in fixed notation. 0 if the fast arithmetic cannot decide (caller falls back). */
static size_t dbc_tool_fmt_digits(char *out, double v)
{
	double a = fabs(v);
	int d = 15; /* 10^d <= a < 10^(d+1) */

	while (d > -6 && a < (d >= 0 ? dbc_tool_p10d[d] : 1.0 / dbc_tool_p10d[-d]))
		d--;
	for (int sig = 15; sig <= 17; sig++) {
		int k = sig - 1 - d; /* fraction digits */
		uint64_t r;

		if (k < 0 || k > 22)
			return 0;
		r = dbc_tool_scaled(v, k);
		if (sig < 17) {
			/* Exact check: r < 2^53 and 10^k exact, so one division is correctly rounded. */
			if (r >= (1ull << 53) || (double)r / dbc_tool_p10d[k] != a)
				continue;
		}
		while (k > 0 && r % 10 == 0) {
			r /= 10;
			k--;
		}
		if (v < 0) {
			out[0] = '-';
			return 1 + dbc_tool_fmt_fixed(out + 1, (int64_t)r, k);
		}
		return dbc_tool_fmt_fixed(out, (int64_t)r, k);
	}
	return 0;
}
#endif

size_t dbc_tool_fmt_double(char *out, double v)
{
	if (isnan(v)) {
		memcpy(out, "\"nan\"", 5);
		return 5;
	}
	if (isinf(v)) {
		memcpy(out, v < 0 ? "\"-inf\"" : "\"inf\"", v < 0 ? 6 : 5);
		return v < 0 ? 6 : 5;
	}
	if (v == 0) {
		memcpy(out, "0.0", 3);
		return 3;
	}
	double a = fabs(v);
	if (a < 9e15 && a >= 1e-5) {
		for (int k = 0; k <= 9; k++) {
			double s = v * dbc_tool_p10[k];

			if (fabs(s) >= 9007199254740992.0)
				break;
			double r = nearbyint(s);
			if (r / dbc_tool_p10[k] == v) {
				if (k == 0) {
					size_t n = dbc_tool_fmt_int(out, (int64_t)r);

					memcpy(out + n, ".0", 2);
					return n + 2;
				}
				return dbc_tool_fmt_fixed(out, (int64_t)r, k);
			}
		}
	}
#ifdef __SIZEOF_INT128__
	if (a < 1e16 && a >= 1e-5) {
		size_t n = dbc_tool_fmt_digits(out, v);

		if (n)
			return n;
	}
#endif
	for (int prec = 15; prec <= 17; prec++) {
		int n = snprintf(out, 32, "%.*g", prec, v);

		if (prec == 17 || strtod(out, NULL) == v)
			return (size_t)n;
	}
	return 0;
}

size_t dbc_tool_fmt_value(char *out, const struct dbc_value *v)
{
	const struct dbc_signal *s = v->signal;

	if (s->value_type == DBC_VALUE_INT && s->factor == 1 && s->offset == 0)
		return s->is_signed ? dbc_tool_fmt_int(out, v->raw.s)
				    : dbc_tool_fmt_uint(out, v->raw.u);
	if (s->value_type == DBC_VALUE_INT && v->phys == floor(v->phys) &&
	    fabs(v->phys) < 9007199254740992.0)
		return dbc_tool_fmt_int(out, (int64_t)v->phys);
	return dbc_tool_fmt_double(out, v->phys);
}
