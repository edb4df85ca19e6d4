/* SPDX-License-Identifier: MIT */
/*
 * check_io.h: the unit tests' one way to read a whole fixture file or a captured stream,
 * with stdio only, so the tests of the pure rings need no library of the shell. Fails the
 * running test (Check) when the file cannot be read.
 */
#ifndef SUSPD_CHECK_IO_H
#define SUSPD_CHECK_IO_H

#include <check.h>
#include <stdio.h>
#include <stdlib.h>

/* The rest of f, from its current position, in a new NUL-terminated buffer of *ret_len bytes
 * (free it). f stays open. */
static inline char *check_read_stream(FILE *f, size_t *ret_len)
{
	size_t cap = 4096, n = 0, got;
	char *buf = malloc(cap);

	ck_assert_ptr_nonnull(buf);
	while ((got = fread(buf + n, 1, cap - n - 1, f)) > 0) {
		n += got;
		if (cap - n - 1 == 0) {
			buf = realloc(buf, cap * 2);
			ck_assert_ptr_nonnull(buf);
			cap *= 2;
		}
	}
	ck_assert_msg(!ferror(f), "read error");
	buf[n] = '\0';
	*ret_len = n;
	return buf;
}

/* The whole file at path (see check_read_stream). */
static inline char *check_read_file(const char *path, size_t *ret_len)
{
	FILE *f = fopen(path, "rb");
	char *buf;

	ck_assert_msg(f, "cannot open %s", path);
	buf = check_read_stream(f, ret_len);
	fclose(f);
	return buf;
}

#endif /* SUSPD_CHECK_IO_H */
