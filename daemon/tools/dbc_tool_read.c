/* SPDX-License-Identifier: MIT */
/*
 * dbc_tool_read.c: reads a whole file or stream into memory with stdio, so pipes, character
 * devices and stdin ('-') work as well as regular files. Tool code.
 */
#include "tools/dbc_tool_read.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int dbc_tool_read_file(const char *path, char **ret_buf, size_t *ret_len)
{
	FILE *f = strcmp(path, "-") == 0 ? stdin : fopen(path, "rb");
	size_t cap = 1 << 16, n = 0;
	char *buf;
	int rc = 0;

	if (!f)
		return -errno;
	buf = malloc(cap);
	if (!buf) {
		rc = -ENOMEM;
		goto out_close;
	}
	for (;;) {
		size_t got = fread(buf + n, 1, cap - n, f);

		n += got;
		if (n < cap) {
			if (ferror(f))
				rc = -EIO;
			break;
		}
		char *p = realloc(buf, cap * 2);
		if (!p) {
			rc = -ENOMEM;
			break;
		}
		buf = p;
		cap *= 2;
	}
	if (rc) {
		free(buf);
		goto out_close;
	}
	*ret_buf = buf;
	*ret_len = n;
out_close:
	if (f != stdin)
		fclose(f);
	return rc;
}
