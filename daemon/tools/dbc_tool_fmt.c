/* SPDX-License-Identifier: MIT */
/*
 * dbc_tool_fmt.c: fast number formatting for the JSON output of suspd-dbc decode. Integers
 * are written directly; a double is written as the shortest decimal that reads back as the
 * same double: a fast path finds short decimals (up to 9 fraction digits) with exact
 * arithmetic, the rest go through "%.15g"/"%.16g"/"%.17g" and strtod() verification.
 */
#include "tools/dbc_tool.h"

#include <math.h>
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
