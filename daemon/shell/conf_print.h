/* SPDX-License-Identifier: MIT */
/*
 * conf_print: the effective configuration ("suspd -n --print", "suspctl config diff"): the
 * merged tree of every file with each missing key filled with its default or derived value,
 * written in libconfig syntax that loads again, each key followed by a comment with its unit
 * and its origin (file:line, "derived from KEY", "default"). Shell: stdio only.
 */
#ifndef SUSPD_CONF_PRINT_H
#define SUSPD_CONF_PRINT_H

#include <stdio.h>

#include "map/conf.h"

/*
 * Loads `file` (a file with its drop-ins, or a folder) as conf_load_all() does, without binding
 * the DBC, and writes the effective configuration to f. ifname_override as for
 * conf_load_all(). Returns 0, or -EINVAL / -errno with every problem in errs (nothing
 * written then).
 */
int conf_print_file(FILE *f, const char *file, const char *ifname_override,
		    struct conf_errors *errs);

/*
 * The effective configuration as flat lines "key = value;  # unit, origin" in tree order
 * (list elements as key[i]), for comparing two configurations. Calls emit(key, value, comment,
 * arg) for each; returns as conf_print_file().
 */
int conf_print_flat(const char *file,
		    void (*emit)(const char *key, const char *value, const char *comment,
				 void *arg),
		    void *arg, struct conf_errors *errs);

/* The unit of a key as its name says it ("_mm" mm, "_n_per_mm" N/mm, damper settings clicks,
 * an input role's min/max its role's unit), "" for none. */
const char *conf_print_unit(const char *key);

#endif
