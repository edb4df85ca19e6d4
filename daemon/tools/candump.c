/* SPDX-License-Identifier: MIT */
/*
 * candump.c: the candump -L and plain candump line parsers (see candump.h). One pass over the line, a table for
 * the hex digits; it must stay cheap (suspd-dbc decodes logs of millions of lines with it).
 */
#include "tools/candump.h"

#include <errno.h>
#include <string.h>

/* Hex digit value + 1; 0 for anything else. */
static const uint8_t candump_hexval[256] = {
	['0'] = 1,  ['1'] = 2,	['2'] = 3,  ['3'] = 4,	['4'] = 5,  ['5'] = 6,
	['6'] = 7,  ['7'] = 8,	['8'] = 9,  ['9'] = 10, ['a'] = 11, ['b'] = 12,
	['c'] = 13, ['d'] = 14, ['e'] = 15, ['f'] = 16, ['A'] = 11, ['B'] = 12,
	['C'] = 13, ['D'] = 14, ['E'] = 15, ['F'] = 16,
};

static inline int candump_hex(char c)
{
	return (int)candump_hexval[(unsigned char)c] - 1;
}

static int candump_reject(const char **ret_reason, const char *reason)
{
	if (ret_reason)
		*ret_reason = reason;
	return -EINVAL;
}

/* The data bytes from p to end into ret. */
static int candump_data(const char *p, const char *end, struct candump_frame *ret,
			const char **ret_reason)
{
	size_t nbytes = 0;

	for (; p + 1 < end && nbytes < sizeof(ret->data); p += 2) {
		int hi = candump_hex(p[0]), lo = candump_hex(p[1]);

		if (hi < 0 || lo < 0)
			return candump_reject(ret_reason, "not a hex digit in the data");
		ret->data[nbytes++] = (uint8_t)(hi << 4 | lo);
	}
	if (p != end && nbytes == sizeof(ret->data))
		return candump_reject(ret_reason, "64 data bytes at most");
	if (p != end)
		return candump_reject(ret_reason, candump_hex(*p) < 0
							  ? "not a hex digit in the data"
							  : "odd number of data digits");
	if (!ret->fd && nbytes > 8)
		return candump_reject(ret_reason, "8 data bytes at most in a classic frame");
	ret->len = (uint8_t)nbytes;
	return 0;
}

int candump_parse(const char *line, size_t n, struct candump_frame *ret, const char **ret_reason)
{
	const char *p = line, *end = line + n, *q;
	uint32_t id = 0;
	size_t digits;

	memset(ret, 0, offsetof(struct candump_frame, data));
	while (end > p && (end[-1] == '\r' || end[-1] == ' ' || end[-1] == '\t'))
		end--;
	if (p >= end)
		return candump_reject(ret_reason, "empty line");
	if (*p != '(')
		return candump_reject(ret_reason, "no '(' time at the start");
	q = memchr(p, ')', (size_t)(end - p));
	if (!q)
		return candump_reject(ret_reason, "no ')' after the time");
	ret->ts = p + 1;
	ret->ts_len = (size_t)(q - p - 1);
	p = q + 1;
	while (p < end && *p == ' ')
		p++;
	ret->ifname = p;
	while (p < end && *p != ' ')
		p++;
	ret->ifname_len = (size_t)(p - ret->ifname);
	while (p < end && *p == ' ')
		p++;
	q = p;
	while (p < end && *p != '#') {
		int h = candump_hex(*p);

		if (h < 0)
			return candump_reject(ret_reason, "not a hex digit in the id");
		if (p - q >= 8)
			return candump_reject(ret_reason, "id of more than 8 digits");
		id = id << 4 | (uint32_t)h;
		p++;
	}
	digits = (size_t)(p - q);
	if (p >= end)
		return candump_reject(ret_reason, "no '#' after the id");
	if (digits != 3 && digits != 8)
		return candump_reject(ret_reason, "id of neither 3 (11-bit) nor 8 (29-bit) digits");
	ret->extended = digits == 8;
	if (ret->extended && id > 0x1fffffffu) {
		/* CAN_ERR_FLAG (0x20000000) marks an error frame. */
		ret->error_frame = true;
		id &= 0x1fffffffu;
	}
	ret->id = id;
	p++;
	if (p < end && *p == '#') {
		ret->fd = true;
		p++;
		if (p >= end || candump_hex(*p) < 0)
			return candump_reject(ret_reason, "no flags digit after '##'");
		p++;
	} else if (p < end && (*p == 'R' || *p == 'r')) {
		ret->remote = true;
		return 0;
	}
	return candump_data(p, end, ret, ret_reason);
}

int candump_time_us(const char *ts, size_t n, uint64_t *ret_us)
{
	uint64_t sec = 0, frac = 0;
	size_t i = 0, nf = 0;

	for (; i < n && ts[i] >= '0' && ts[i] <= '9'; i++) {
		if (i >= 12)
			return -EINVAL;
		sec = sec * 10u + (uint64_t)(ts[i] - '0');
	}
	if (i == 0 || i >= n || ts[i] != '.')
		return -EINVAL;
	for (i++; i < n && ts[i] >= '0' && ts[i] <= '9'; i++, nf++)
		if (nf < 6)
			frac = frac * 10u + (uint64_t)(ts[i] - '0');
	if (i != n || nf == 0)
		return -EINVAL;
	for (; nf < 6; nf++)
		frac *= 10u;
	*ret_us = sec * 1000000u + frac;
	return 0;
}

/* Skips blanks (spaces and tabs) from p. */
static const char *candump_blanks(const char *p, const char *end)
{
	while (p < end && (*p == ' ' || *p == '\t'))
		p++;
	return p;
}

/* The hex id of a plain line (3 digits or fewer: 11-bit, 8: 29-bit) from p; after it in *pp. */
static int candump_plain_id(const char **pp, const char *end, struct candump_frame *ret,
			    const char **ret_reason)
{
	const char *p = *pp, *q = p;
	uint32_t id = 0;

	for (; p < end && candump_hex(*p) >= 0; p++) {
		if (p - q >= 8)
			return candump_reject(ret_reason, "id of more than 8 digits");
		id = id << 4 | (uint32_t)candump_hex(*p);
	}
	if (p == q || (p < end && *p != ' ' && *p != '\t'))
		return candump_reject(ret_reason, "not a hex digit in the id");
	if (p - q != 8 && p - q > 3)
		return candump_reject(ret_reason, "id of neither 3 (11-bit) nor 8 (29-bit) digits");
	ret->extended = p - q == 8;
	if (ret->extended && id > 0x1fffffffu) {
		ret->error_frame = true;
		id &= 0x1fffffffu;
	}
	ret->id = id;
	*pp = p;
	return 0;
}

/* "[N]" (classic) or "[NN]" (CAN FD: candump writes FD lengths with two digits), then N bytes
 * "11 22 ..." or "remote request", then nothing but candump's ASCII column or ERRORFRAME text. */
static int candump_plain_data(const char *p, const char *end, struct candump_frame *ret,
			      const char **ret_reason)
{
	const char *q;
	unsigned int n = 0;

	if (p >= end || *p != '[')
		return candump_reject(ret_reason, "no '[length]' after the id");
	for (q = ++p; p < end && *p >= '0' && *p <= '9' && p - q < 2; p++)
		n = n * 10u + (unsigned int)(*p - '0');
	if (p == q || p >= end || *p != ']')
		return candump_reject(ret_reason, "no '[length]' after the id");
	ret->fd = p - q == 2;
	if (n > (ret->fd ? 64u : 8u))
		return candump_reject(ret_reason,
				      ret->fd ? "64 data bytes at most"
					      : "8 data bytes at most in a classic frame");
	p = candump_blanks(p + 1, end);
	if ((size_t)(end - p) >= 14 && memcmp(p, "remote request", 14) == 0) {
		ret->remote = true;
		return 0;
	}
	for (unsigned int i = 0; i < n; i++) {
		int hi, lo;

		p = candump_blanks(p, end);
		if (end - p < 2 || (hi = candump_hex(p[0])) < 0 || (lo = candump_hex(p[1])) < 0 ||
		    (end - p > 2 && p[2] != ' ' && p[2] != '\t'))
			return candump_reject(ret_reason, "fewer data bytes than the length");
		ret->data[i] = (uint8_t)(hi << 4 | lo);
		p += 2;
	}
	ret->len = (uint8_t)n;
	p = candump_blanks(p, end);
	if (p < end && *p != '\'' && !((size_t)(end - p) >= 10 && memcmp(p, "ERRORFRAME", 10) == 0))
		return candump_reject(ret_reason, "more data bytes than the length");
	return 0;
}

int candump_parse_plain(const char *line, size_t n, struct candump_frame *ret,
			const char **ret_reason)
{
	const char *p = line, *end = line + n, *q;
	int rc;

	memset(ret, 0, offsetof(struct candump_frame, data));
	while (end > p && (end[-1] == '\r' || end[-1] == ' ' || end[-1] == '\t'))
		end--;
	p = candump_blanks(p, end);
	if (p >= end)
		return candump_reject(ret_reason, "empty line");
	if (*p == '(') {
		q = memchr(p, ')', (size_t)(end - p));
		if (!q)
			return candump_reject(ret_reason, "no ')' after the time");
		ret->ts = p + 1;
		ret->ts_len = (size_t)(q - p - 1);
		p = candump_blanks(q + 1, end);
	}
	ret->ifname = p;
	while (p < end && *p != ' ' && *p != '\t')
		p++;
	ret->ifname_len = (size_t)(p - ret->ifname);
	if (!ret->ifname_len)
		return candump_reject(ret_reason, "no interface name");
	p = candump_blanks(p, end);
	rc = candump_plain_id(&p, end, ret, ret_reason);
	if (rc < 0)
		return rc;
	return candump_plain_data(candump_blanks(p, end), end, ret, ret_reason);
}

int candump_parse_any(const char *line, size_t n, struct candump_frame *ret,
		      const char **ret_reason)
{
	const char *p = line, *end = line + n, *q;

	/* -L: "(TIME) IFACE ID#..."; the id of a plain line is followed by blanks and "[N]"
	 * (its ASCII column may hold a '#': look at the character after the id only). */
	p = candump_blanks(p, end);
	if (p < end && *p == '(') {
		q = memchr(p, ')', (size_t)(end - p));
		p = q ? q + 1 : end;
	}
	p = candump_blanks(p, end);
	while (p < end && *p != ' ' && *p != '\t' && *p != '#')
		p++;
	p = candump_blanks(p, end);
	while (p < end && candump_hex(*p) >= 0)
		p++;
	if (p < end && *p == '#')
		return candump_parse(line, n, ret, ret_reason);
	return candump_parse_plain(line, n, ret, ret_reason);
}
