/* SPDX-License-Identifier: MIT */
/*
 * conf_schema: the schema-table walker (conf_schema.c), shared by the loader of the daemon's
 * tables (conf_load.c) and of the advisory group (conf_adv.c). A schema is an array of struct
 * conf_key, each naming a setting by its path relative to the group walked, its type, its range
 * in the file's unit and where it goes in the target struct. conf_walk() rejects settings no
 * key names, checks each setting's type and range and stores it; every problem is one
 * "file:line: message" line in the context's errors.
 * Keys of type CONF_T_LIST are only declared known: the caller reads them (lists of groups,
 * arrays, groups with their own schema). Shell-internal: only conf*.c include this.
 */
#ifndef SUSPD_CONF_SCHEMA_H
#define SUSPD_CONF_SCHEMA_H

#include <libconfig.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "map/conf.h"

enum conf_type {
	CONF_T_STR,
	CONF_T_U8,
	CONF_T_U32,
	CONF_T_INT,
	CONF_T_MS, /* a number of ms in the file, uint32_t or uint64_t (by size) µs in the struct */
	CONF_T_DBL, /* int or float; stored times scale when scale is not 0 */
	CONF_T_BOOL,
	CONF_T_ENUM,	 /* a string from names[], stored as uint8_t index */
	CONF_T_OVERLAYS, /* array of overlay names -> uint32_t CTL_REASON_* bits */
	CONF_T_BIND,	 /* a string into struct conf_binding (with its line) */
	CONF_T_LIST,	 /* known here, read by the caller */
};

struct conf_key {
	const char *path; /* relative to the group walked */
	enum conf_type type;
	bool required;
	double min, max; /* in the file's unit */
	const char *const *names;
	size_t off, size;
	double scale; /* CONF_T_DBL: file unit to struct unit (mm -> m: 1e-3); 0 = 1 */
};

#define K_(T, p, t, lo, hi, req, nm, f)                                                            \
	{                                                                                          \
		.path = p, .type = t, .min = lo, .max = hi, .required = req, .names = nm,          \
		.off = offsetof(T, f), .size = sizeof(((T *)0)->f)                                 \
	}
#define KSTR(T, p, f)		  K_(T, p, CONF_T_STR, 0, 0, false, NULL, f)
#define KSTR_REQ(T, p, f)	  K_(T, p, CONF_T_STR, 0, 0, true, NULL, f)
#define KU8(T, p, lo, hi, f)	  K_(T, p, CONF_T_U8, lo, hi, false, NULL, f)
#define KU32(T, p, lo, hi, f)	  K_(T, p, CONF_T_U32, lo, hi, false, NULL, f)
#define KU32_REQ(T, p, lo, hi, f) K_(T, p, CONF_T_U32, lo, hi, true, NULL, f)
#define KINT(T, p, lo, hi, f)	  K_(T, p, CONF_T_INT, lo, hi, false, NULL, f)
#define KMS(T, p, lo, hi, f)	  K_(T, p, CONF_T_MS, lo, hi, false, NULL, f)
#define KDBL(T, p, lo, hi, f)	  K_(T, p, CONF_T_DBL, lo, hi, false, NULL, f)
#define KDBL_REQ(T, p, lo, hi, f) K_(T, p, CONF_T_DBL, lo, hi, true, NULL, f)
#define KBOOL(T, p, f)		  K_(T, p, CONF_T_BOOL, 0, 1, false, NULL, f)
#define KENUM(T, p, nm, f)	  K_(T, p, CONF_T_ENUM, 0, 0, false, nm, f)
#define KOVL(T, p, f)		  K_(T, p, CONF_T_OVERLAYS, 0, 0, false, NULL, f)
#define KBIND(T, p, f)		  K_(T, p, CONF_T_BIND, 0, 0, false, NULL, f)
#define KBIND_REQ(T, p, f)	  K_(T, p, CONF_T_BIND, 0, 0, true, NULL, f)
#define KLIST(p)                                                                                   \
	{                                                                                          \
		.path = p, .type = CONF_T_LIST                                                     \
	}
/* A number in the file's unit stored times sc (KDBLS(..., "preload_mm", 0, 100, 1e-3, ...)). */
#define KDBLS_(T, p, lo, hi, sc, req, f)                                                           \
	{                                                                                          \
		.path = p, .type = CONF_T_DBL, .min = lo, .max = hi, .required = req,              \
		.off = offsetof(T, f), .size = sizeof(((T *)0)->f), .scale = sc                    \
	}
#define KDBLS(T, p, lo, hi, sc, f)     KDBLS_(T, p, lo, hi, sc, false, f)
#define KDBLS_REQ(T, p, lo, hi, sc, f) KDBLS_(T, p, lo, hi, sc, true, f)

#define N_OF(a) (sizeof(a) / sizeof((a)[0]))

/* One schema table as the reference documentation lists it (conf_doc.c): its keys' prefix in
 * the file ("" for the top level, "modes[N]."), the table, the defaults its keys read from (a
 * struct of the table's base type; NULL when every key is required or has no default), and a
 * sentence on what the group is. */
struct conf_schema_part {
	const char *prefix;
	const struct conf_key *keys;
	size_t n;
	const void *defaults;
	const char *note;
};

/* The daemon's schema tables in file order (conf_load.c), the advisory's after them; fills at
 * most max parts and returns the number. */
size_t conf_load_schema(struct conf_schema_part *parts, size_t max);
/* The advisory's tables (conf_adv.c); defaults from adv_params_default() fitted to ctl. */
size_t conf_adv_schema(struct conf_schema_part *parts, size_t max, const struct ctl_params *ctl);

/* Type, range and unit of a key as the documentation and the effective view write them. */
const char *conf_key_type_name(const struct conf_key *k);
void conf_key_range(const struct conf_key *k, char *buf, size_t len);

/* The walk's context: the main file's name (for settings without a file of their own), where
 * errors go, and the configuration whose origins the walk records (NULL: none). */
struct conf_ctx {
	const char *file;
	struct conf_errors *errs;
	struct conf *conf;
};

/* The file a setting came from (a drop-in's settings carry their own), else c->file. */
const char *conf_src(const struct conf_ctx *c, const config_setting_t *s);

/* Records in c->conf that the setting `shown``path` was given at s's file and line. */
void conf_note(const struct conf_ctx *c, const config_setting_t *s, const char *shown,
	       const char *path);

/*
 * Walks `group` with `schema`: rejects unknown settings, checks and stores every known one into
 * base (defaults are what base holds before). shown is the prefix of paths in messages
 * ("modes[1]."). Problems are appended to c->errs; an unknown setting gets the nearest known
 * name of its group ("did you mean"). Every setting stored is recorded with conf_note().
 */
void conf_walk(const struct conf_ctx *c, config_setting_t *group, const char *shown,
	       const struct conf_key *schema, size_t n, void *base);

/*
 * The effective view's half of a walk: adds to `group` every key of the schema that it lacks,
 * with the value base holds (a default or a derived value), in the file's unit. Unbound
 * bindings stay absent. The tree then loads again to the same configuration.
 */
void conf_fill(config_setting_t *group, const struct conf_key *schema, size_t n, const void *base);

/* A list of groups at `path`: returns it (NULL when absent or wrong, then reported) and its
 * length in *ret_n, after checking the type and that it has 1..max elements. */
config_setting_t *conf_list(const struct conf_ctx *c, config_setting_t *root, const char *path,
			    unsigned int max, unsigned int *ret_n);

/* A number for messages: integers without a fraction, others with %g. */
void conf_fmt_num(char *buf, size_t len, double v);

#endif
