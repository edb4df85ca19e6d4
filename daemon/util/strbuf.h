/* SPDX-License-Identifier: MIT */
/*
 * strbuf.h: the one text builder of the pure rings (the DBC engine's diagnostics, the core's
 * parameter messages, the advisory's texts): appends strings and numbers to a caller-owned
 * buffer without the printf family, which the pure rings may not call. Always NUL-terminates
 * (when the buffer has room for one byte) and truncates safely; counts the length the full
 * text would need, like snprintf, so callers can detect truncation. A builder on a NULL or
 * empty buffer writes nothing (a no-op builder).
 *
 * Owns no memory and keeps no state outside the struct the caller holds. Pure: the lowest
 * ring, it includes nothing of the project.
 */
#ifndef SUSPD_STRBUF_H
#define SUSPD_STRBUF_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

struct strbuf {
	char *buf;     /* caller's buffer, may be NULL when cap is 0 */
	size_t cap;    /* its size in bytes */
	size_t want;   /* bytes the text needs, without the NUL; > cap - 1 means truncated */
	bool one_line; /* control bytes (< 0x20, 0x7f) are written as spaces: set after init */
};

/* Start an empty text in buf[cap]; writes the NUL at once. one_line is false. */
void strbuf_init(struct strbuf *b, char *buf, size_t cap);

/* Append a NUL-terminated string (NULL appends "(null)"). */
void strbuf_str(struct strbuf *b, const char *s);

/* Append n bytes of s (NULs included). */
void strbuf_mem(struct strbuf *b, const char *s, size_t n);

/* Append one character. */
void strbuf_chr(struct strbuf *b, char c);

/* Append an integer in decimal. */
void strbuf_int(struct strbuf *b, long long v);
void strbuf_uint(struct strbuf *b, uint64_t v);

/* Append v in lower-case hexadecimal with a "0x" prefix ("0x0", "0x1f"). */
void strbuf_hex(struct strbuf *b, uint64_t v);

/*
 * Append v with exactly `decimals` digits after the point (0..9), rounded half away from
 * zero, like "%.*f". NaN and infinities print as "nan", "inf", "-inf"; magnitudes that do not
 * fit fixed point fall back to strbuf_num_g.
 */
void strbuf_num(struct strbuf *b, double v, int decimals);

/* Append v with 6 significant digits and no trailing zeros, like "%g". */
void strbuf_num_g(struct strbuf *b, double v);

/* Length the text needs without its NUL (as snprintf returns). */
size_t strbuf_len(const struct strbuf *b);

/* True if the text did not fit in the buffer. */
bool strbuf_truncated(const struct strbuf *b);

#endif /* SUSPD_STRBUF_H */
