/* SPDX-License-Identifier: MIT */
/*
 * dbc_tool_read.h: the tools' reader of a whole file or stream ('-' is stdin): DBC texts, logs
 * and states of any size, pipes included.
 */
#ifndef SUSPD_DBC_TOOL_READ_H
#define SUSPD_DBC_TOOL_READ_H

#include <stddef.h>

/* Reads a whole file (or stdin for "-") into a malloc'd buffer. 0 or -errno. */
int dbc_tool_read_file(const char *path, char **ret_buf, size_t *ret_len);

#endif /* SUSPD_DBC_TOOL_READ_H */
