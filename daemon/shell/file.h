/* SPDX-License-Identifier: MIT */
/*
 * file: the one reader of whole files (the DBC, scenario and vehicle files, recorded logs) for
 * every program. The pure rings take the bytes; only the shell and the tools touch paths.
 */
#ifndef SUSPD_FILE_H
#define SUSPD_FILE_H

#include <stddef.h>

/*
 * Reads the regular file at path into a new buffer of *ret_len bytes plus a terminating NUL
 * (the caller frees *ret_buf). Returns 0, -EISDIR for a directory, -EINVAL for another
 * non-regular file, -EFBIG when it holds more than max_bytes, -ENOMEM, or the -errno of
 * open/read. Nothing is returned on failure.
 */
int file_read_all(const char *path, size_t max_bytes, char **ret_buf, size_t *ret_len);

#endif
