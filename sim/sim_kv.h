/* SPDX-License-Identifier: MIT */
/*
 * The simulator's small text format for vehicle and scenario files: one statement per line,
 * '#' starts a comment, tokens are separated by blanks, and "key = value" is a setting.
 * This module splits a text into lines and tokens and converts numbers with range checks;
 * it knows no keys (sim_vehicle and sim_scenario do) and does no I/O except
 * sim_kv_read_file, which loads a whole file (through file_read_all) into memory the caller
 * frees.
 */
#ifndef SUSPD_SIM_KV_H
#define SUSPD_SIM_KV_H

#include <stdbool.h>
#include <stddef.h>

#define SIM_KV_TOK_MAX	12
#define SIM_KV_LINE_MAX 512

/* Where a file went wrong: 1-based line (0 = the file as a whole) and a message. */
struct sim_err {
	int line;
	char msg[192];
};

/* One tokenised line. tok[] point into buf; n is how many. */
struct sim_kv_line {
	int lineno;
	size_t n;
	char *tok[SIM_KV_TOK_MAX];
	char buf[SIM_KV_LINE_MAX];
};

/* Cursor over a NUL-terminated text the caller keeps alive while iterating. */
struct sim_kv_iter {
	const char *pos;
	int lineno;
};

void sim_kv_iter_init(struct sim_kv_iter *it, const char *text);

/*
 * Next non-empty line, comments stripped, "a=b" split as three tokens "a" "=" "b".
 * Returns 1 with *ret filled, 0 at the end, -EINVAL (with err filled) for a line longer than
 * SIM_KV_LINE_MAX - 1 or with more than SIM_KV_TOK_MAX tokens.
 */
int sim_kv_next(struct sim_kv_iter *it, struct sim_kv_line *ret, struct sim_err *err);

/* True when the line is "key = value" (exactly three tokens, the middle one "="). */
bool sim_kv_is_setting(const struct sim_kv_line *l);

/*
 * Parse a finite double in [lo, hi] from s into *ret. Returns 0, or -EINVAL with err naming
 * what (the key or argument), the text found and the range; *ret is untouched on failure.
 */
int sim_kv_parse_double(const char *s, double lo, double hi, const char *what, int lineno,
			struct sim_err *err, double *ret);

/* Fill err with a formatted message for lineno. Returns -EINVAL for chaining. */
int sim_kv_fail(struct sim_err *err, int lineno, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));

/* Largest vehicle, scenario or DBC file the simulator reads. */
#define SIM_KV_FILE_MAX (1u << 20)

/*
 * Read the whole regular file at path into a NUL-terminated malloc'd buffer (*ret, freed by
 * the caller). Returns 0, -errno from open/read, -EISDIR for a directory, -EINVAL for another
 * non-regular file, -EFBIG above SIM_KV_FILE_MAX bytes, -ENOMEM.
 */
int sim_kv_read_file(const char *path, char **ret);

#endif /* SUSPD_SIM_KV_H */
