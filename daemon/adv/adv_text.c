/* SPDX-License-Identifier: MIT */
/*
 * adv_text.c: the advisory's message forms (see adv_text.h) on util/strbuf. Owns nothing;
 * pure.
 */
#include "adv/adv_text.h"

#include <errno.h>

#include "util/strbuf.h"

int adv_text_fail(char *msg, size_t len, const char *field, double value, const char *why)
{
	struct strbuf t;

	strbuf_init(&t, msg, len);
	strbuf_str(&t, field);
	strbuf_str(&t, ": ");
	strbuf_num_g(&t, value);
	strbuf_chr(&t, ' ');
	strbuf_str(&t, why);
	return -EINVAL;
}

const char *adv_text_indexed(char *buf, size_t len, const char *base, unsigned index)
{
	struct strbuf t;

	strbuf_init(&t, buf, len);
	strbuf_str(&t, base);
	strbuf_chr(&t, '[');
	strbuf_int(&t, (long long)index);
	strbuf_chr(&t, ']');
	return buf;
}
