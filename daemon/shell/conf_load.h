/* SPDX-License-Identifier: MIT */
/*
 * conf_load: reads the daemon's libconfig file into a struct conf by walking schema tables.
 * Owns type checks (int and float both accepted for numbers), ranges with the value found,
 * defaults (the core's from ctl_params_default(), the shell's own), required keys and the
 * rejection of unknown keys. Every error is reported as "file:line: message". It reads names of
 * DBC signals but does not open the DBC: map_load() resolves and checks them.
 */
#ifndef SUSPD_CONF_LOAD_H
#define SUSPD_CONF_LOAD_H

#include "map/conf.h"

/* Reads `file` into *ret. Returns 0, or -EINVAL with every problem appended to `errs` (one
 * "file:line: message" line each), or -errno when the file cannot be read. *ret is written
 * only on success. $STATE_DIRECTORY (first entry when several) replaces state_dir. */
int conf_load(const char *file, struct conf *ret, struct conf_errors *errs);

#endif
