/* SPDX-License-Identifier: MIT */
/*
 * Text building for the advisory modules (spring, sag, diag, adv): append strings and numbers
 * to a caller-owned buffer without the printf family, which the pure core may not call.
 * Always NUL-terminates (when the buffer has room for one byte) and truncates safely; counts
 * the length the full text would need, like snprintf, so callers can detect truncation.
 *
 * Owns no memory and keeps no state outside the struct the caller holds. Pure.
 */
#ifndef SUSPD_ADV_TEXT_H
#define SUSPD_ADV_TEXT_H

#include <stdbool.h>
#include <stddef.h>

struct adv_text {
	char *buf;   /* caller's buffer, may be NULL when len is 0 */
	size_t len;  /* its size in bytes */
	size_t want; /* bytes the text needs, without the NUL; > len - 1 means truncated */
};

/* Start an empty text in buf[len]; writes the NUL at once. */
void adv_text_init(struct adv_text *t, char *buf, size_t len);

/* Append a NUL-terminated string (NULL appends "(null)"). */
void adv_text_str(struct adv_text *t, const char *s);

/* Append one character. */
void adv_text_chr(struct adv_text *t, char c);

/* Append a signed integer in decimal. */
void adv_text_int(struct adv_text *t, long long v);

/*
 * Append v with exactly `decimals` digits after the point (0..9), rounded half away from
 * zero, like "%.*f". NaN and infinities print as "nan", "inf", "-inf"; magnitudes that do not
 * fit fixed point fall back to adv_text_num_g.
 */
void adv_text_num(struct adv_text *t, double v, int decimals);

/* Append v with 6 significant digits and no trailing zeros, like "%g". */
void adv_text_num_g(struct adv_text *t, double v);

/*
 * The validation message of every check function in the advisory modules: writes
 * "FIELD: VALUE WHY" (VALUE as adv_text_num_g) into msg[len] and returns -EINVAL, so a check
 * can `return adv_text_fail(...)`.
 */
int adv_text_fail(char *msg, size_t len, const char *field, double value, const char *why);

/* "base[index]" into buf[len] (for a field name in a message); returns buf. */
const char *adv_text_indexed(char *buf, size_t len, const char *base, unsigned index);

/* Length the text needs without its NUL (as snprintf returns). */
size_t adv_text_len(const struct adv_text *t);

/* True if the text did not fit in the buffer. */
bool adv_text_truncated(const struct adv_text *t);

#endif /* SUSPD_ADV_TEXT_H */
