/* SPDX-License-Identifier: MIT */
/*
 * conf_load: reads the daemon's libconfig file into a struct conf by walking schema tables.
 * Owns type checks (int and float both accepted for numbers), ranges with the value found,
 * defaults (the core's from ctl_params_default(), the shell's own), required keys and the
 * rejection of unknown keys. Every error is reported as "file:line: message". conf_load_all()
 * is the whole load: the file, the DBC it names, the binding and the finishing step, giving one
 * complete, checked configuration that nothing downstream edits.
 */
#ifndef SUSPD_CONF_LOAD_H
#define SUSPD_CONF_LOAD_H

#include <libconfig.h>

#include "map/conf.h"
#include "map/map.h"

/*
 * The files read: `file` itself and then every *.conf of the folder "FILE.d/" in lexical order
 * (the drop-ins); or, when `file` is a folder, every *.conf in it in lexical order. A later
 * file's setting replaces an earlier one's key by key: groups merge, any other setting (a value,
 * an array, a list of groups such as 'modes') is replaced whole. Every message names the file
 * and line of the setting concerned; every value's origin is in ret->origin (conf_where()).
 *
 * Reads `file` into *ret. Returns 0, or -EINVAL with every problem appended to `errs` (one
 * "file:line: message" line each), or -errno when the file cannot be read. *ret is written
 * only on success. $STATE_DIRECTORY (first entry when several) replaces state_dir. */
int conf_load(const char *file, struct conf *ret, struct conf_errors *errs);

/* conf_load() into *ret (written also on failure) that also hands out the merged libconfig tree
 * of every file: on 0 the caller owns *ret_tree and releases it with config_destroy(); on
 * failure nothing is kept. For the effective view (conf_print.h). */
int conf_load_effective(const char *file, struct conf *ret, config_t *ret_tree,
			struct conf_errors *errs);

/* Adds to the merged tree of conf_load_effective() every key it lacks with its effective value
 * (a default or a derived value of c), so the tree is the complete configuration. */
void conf_fill_effective(config_t *tree, const struct conf *c);

/*
 * The one load sequence of the daemon, "suspd -n", suspctl and the benchmarks: conf_load(),
 * then ifname_override (NULL: none) replaces the interface, then the DBC file of 'dbc =' is
 * read (file_read_all(); a problem is reported as "file:line: cannot read the DBC file PATH:
 * reason" with the line of the 'dbc' setting), bound with map_load() and the configuration
 * completed with conf_finish() (DBC cycle times, the core's cross-field check; the advisory
 * group was checked by conf_load()). Returns 0 with *ret_conf and *ret_map filled (release the
 * map with map_free()), or -EINVAL / -errno with every problem in errs; nothing stays
 * allocated on failure and *ret_conf is then meaningless. After success *ret_conf is final.
 */
int conf_load_all(const char *file, const char *ifname_override, struct conf *ret_conf,
		  struct map *ret_map, struct conf_errors *errs);

#endif
