/* SPDX-License-Identifier: MIT */
/*
 * conf_schema: the schema-table walker over a libconfig tree (the tables themselves are the
 * loaders': conf_load.c, conf_adv.c). libconfig's typed lookups cannot tell a missing key from
 * a wrongly typed one, so each setting's type is checked here, its range is checked with the
 * value found, enums and overlay lists are matched by name, and settings no key names are
 * rejected. Every problem is one "file:line: message" line in the context's errors.
 */
#include "shell/conf_schema.h"

#include <errno.h>
#include <libconfig.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/ctl.h"
#include "map/conf.h"

static const struct {
	const char *name;
	uint32_t bit;
} overlay_names[] = {
	{ "bottom_out", CTL_REASON_BOTTOM_OUT }, { "anti_dive", CTL_REASON_ANTI_DIVE },
	{ "top_out", CTL_REASON_TOP_OUT },	 { "roughness", CTL_REASON_ROUGH },
	{ "speed_map", CTL_REASON_SPEED_MAP },	 { "law", CTL_REASON_LAW },
	{ "temp_comp", CTL_REASON_TEMP_COMP },
};

static unsigned int conf_file_index(const struct conf_ctx *c, const config_setting_t *s);

static const char *conf_key_path(const struct conf_key *k, size_t schema_index)
{
	if (k->path)
		return k->path;
	/* Output keys: their index in the schema follows out_paths[]; find it by offset. */
	for (size_t i = 0; i < CONF_OUT_COUNT; i++)
		if (k->off == offsetof(struct conf, out[i]))
			return conf_out_path((enum conf_out)i);
	(void)schema_index;
	return "?";
}

/* A number for messages: integers without a fraction, others with up to 6 digits. */
void conf_fmt_num(char *buf, size_t len, double v)
{
	if (fabs(v) < 1e15 && v == floor(v))
		snprintf(buf, len, "%.0f", v);
	else
		snprintf(buf, len, "%g", v);
}

const char *conf_src(const struct conf_ctx *c, const config_setting_t *s)
{
	return s && s->file ? s->file : c->file;
}

/* The index in c->conf->files of the file s came from (0 when unknown). */
static unsigned int conf_file_index(const struct conf_ctx *c, const config_setting_t *s)
{
	for (unsigned int i = 0; c->conf && s->file && i < c->conf->n_files; i++)
		if (s->file == c->conf->files[i] || !strcmp(s->file, c->conf->files[i]))
			return i;
	return 0;
}

void conf_note(const struct conf_ctx *c, const config_setting_t *s, const char *shown,
	       const char *path)
{
	char key[CONF_KEY_MAX];

	if (!c->conf || !s)
		return;
	snprintf(key, sizeof(key), "%s%s", shown, path);
	(void)conf_origin_set(c->conf, key, conf_file_index(c, s), config_setting_source_line(s));
}

/* The names a schema knows one level below rel ("" or "failsafe"), for "did you mean". */
static const char *conf_suggest(const struct conf_key *schema, size_t n, const char *shown,
				const char *rel, const char *name, char *buf, size_t len)
{
	const char *cands[512];
	char store[512][CONF_KEY_MAX];
	size_t rl = strlen(rel), m = 0;
	const char *pick;

	for (size_t i = 0; i < n && m < N_OF(cands); i++) {
		const char *k = conf_key_path(&schema[i], i), *tail, *dot;

		if (rl && (strncmp(k, rel, rl) != 0 || k[rl] != '.'))
			continue;
		tail = rl ? k + rl + 1 : k;
		dot = strchr(tail, '.');
		snprintf(store[m], sizeof(store[m]), "%.*s",
			 dot ? (int)(dot - tail) : (int)strlen(tail), tail);
		cands[m] = store[m];
		m++;
	}
	pick = conf_nearest(name, cands, m);
	if (!pick)
		return "";
	snprintf(buf, len, " (did you mean '%s%s%s%s'?)", shown, rel, rl ? "." : "", pick);
	return buf;
}

static bool conf_known(const struct conf_key *schema, size_t n, const char *path)
{
	size_t len = strlen(path);

	for (size_t i = 0; i < n; i++) {
		const char *k = conf_key_path(&schema[i], i);

		if (strcmp(k, path) == 0)
			return true;
		if (strncmp(k, path, len) == 0 && k[len] == '.')
			return true;
	}
	return false;
}

static const struct conf_key *conf_find(const struct conf_key *schema, size_t n, const char *path)
{
	for (size_t i = 0; i < n; i++)
		if (strcmp(conf_key_path(&schema[i], i), path) == 0)
			return &schema[i];
	return NULL;
}

/* Rejects settings of `group` that no key of the schema names. rel is group's path relative to
 * the walked root ("" for the root), shown is the prefix for messages ("modes[1]."). */
static void conf_check_unknown(const struct conf_ctx *c, const config_setting_t *group,
			       const char *rel, const char *shown, const struct conf_key *schema,
			       size_t n)
{
	int len = config_setting_length(group);

	for (int i = 0; i < len; i++) {
		config_setting_t *s = config_setting_get_elem(group, (unsigned int)i);
		const struct conf_key *k;
		char path[256];

		snprintf(path, sizeof(path), "%s%s%s", rel, *rel ? "." : "",
			 config_setting_name(s) ? config_setting_name(s) : "?");
		if (!conf_known(schema, n, path)) {
			char hint[CONF_KEY_MAX + 32];
			const char *nm = config_setting_name(s) ? config_setting_name(s) : "?";

			conf_errors_add(
				c->errs, "%s:%u: unknown setting '%s%s'%s", conf_src(c, s),
				config_setting_source_line(s), shown, path,
				conf_suggest(schema, n, shown, rel, nm, hint, sizeof(hint)));
			continue;
		}
		k = conf_find(schema, n, path);
		if (config_setting_type(s) == CONFIG_TYPE_GROUP && !k)
			conf_check_unknown(c, s, path, shown, schema, n);
		else if (!k)
			/* a group of the schema given as a value: its keys would go unread */
			conf_errors_add(c->errs, "%s:%u: '%s%s' must be a group { ... }",
					conf_src(c, s), config_setting_source_line(s), shown, path);
		else if (config_setting_type(s) == CONFIG_TYPE_GROUP && k->type != CONF_T_LIST)
			conf_errors_add(c->errs, "%s:%u: '%s%s' must not be a group",
					conf_src(c, s), config_setting_source_line(s), shown, path);
	}
}

static bool conf_is_number(const config_setting_t *s)
{
	int t = config_setting_type(s);

	return t == CONFIG_TYPE_INT || t == CONFIG_TYPE_INT64 || t == CONFIG_TYPE_FLOAT;
}

static bool conf_is_int(const config_setting_t *s)
{
	int t = config_setting_type(s);

	return t == CONFIG_TYPE_INT || t == CONFIG_TYPE_INT64;
}

static double conf_number(const config_setting_t *s)
{
	if (config_setting_type(s) == CONFIG_TYPE_FLOAT)
		return config_setting_get_float(s);
	return (double)config_setting_get_int64(s);
}

static int conf_range(const struct conf_ctx *c, const config_setting_t *s, const char *shown,
		      const char *path, const struct conf_key *k, double v, const char *unit)
{
	char lo[32], hi[32], found[32];

	if (v >= k->min && v <= k->max && isfinite(v))
		return 0;
	conf_fmt_num(lo, sizeof(lo), k->min);
	conf_fmt_num(hi, sizeof(hi), k->max);
	conf_fmt_num(found, sizeof(found), v);
	conf_errors_add(c->errs, "%s:%u: '%s%s' must be in %s..%s%s, found %s", conf_src(c, s),
			config_setting_source_line(s), shown, path, lo, hi, unit, found);
	return -EINVAL;
}

static int conf_overlays(const struct conf_ctx *c, const config_setting_t *s, const char *shown,
			 const char *path, uint32_t *ret)
{
	uint32_t bits = 0;
	int n;

	if (config_setting_type(s) != CONFIG_TYPE_ARRAY &&
	    config_setting_type(s) != CONFIG_TYPE_LIST)
		goto out_type;
	n = config_setting_length(s);
	for (int i = 0; i < n; i++) {
		const config_setting_t *e = config_setting_get_elem(s, (unsigned int)i);
		const char *v = config_setting_get_string(e);
		bool found = false;

		if (!v)
			goto out_type;
		for (size_t j = 0; j < N_OF(overlay_names); j++) {
			if (strcmp(v, overlay_names[j].name) == 0) {
				bits |= overlay_names[j].bit;
				found = true;
			}
		}
		if (!found) {
			conf_errors_add(
				c->errs,
				"%s:%u: '%s%s' has an unknown overlay \"%s\" (known: "
				"bottom_out, anti_dive, top_out, roughness, speed_map, law, "
				"temp_comp)",
				conf_src(c, s), config_setting_source_line(s), shown, path, v);
			return -EINVAL;
		}
	}
	*ret = bits;
	return 0;
out_type:
	conf_errors_add(c->errs, "%s:%u: '%s%s' must be an array of overlay names", conf_src(c, s),
			config_setting_source_line(s), shown, path);
	return -EINVAL;
}

static int conf_enum(const struct conf_ctx *c, const config_setting_t *s, const char *shown,
		     const char *path, const struct conf_key *k, uint8_t *ret)
{
	const char *v = config_setting_get_string(s);
	char known[160] = "";
	size_t off = 0;

	if (v) {
		for (uint8_t i = 0; k->names[i]; i++) {
			if (strcmp(v, k->names[i]) == 0) {
				*ret = i;
				return 0;
			}
		}
	}
	for (size_t i = 0; k->names[i] && off < sizeof(known); i++) {
		int w = snprintf(known + off, sizeof(known) - off, "%s\"%s\"", i ? ", " : "",
				 k->names[i]);

		if (w < 0)
			break;
		off += (size_t)w;
	}
	if (!v)
		conf_errors_add(c->errs, "%s:%u: '%s%s' must be a string, one of %s",
				conf_src(c, s), config_setting_source_line(s), shown, path, known);
	else
		conf_errors_add(c->errs, "%s:%u: '%s%s' must be one of %s, found \"%s\"",
				conf_src(c, s), config_setting_source_line(s), shown, path, known,
				v);
	return -EINVAL;
}

static int conf_apply(const struct conf_ctx *c, config_setting_t *root, const char *shown,
		      const struct conf_key *k, size_t idx, void *base)
{
	const char *path = conf_key_path(k, idx);
	config_setting_t *s = config_setting_lookup(root, path);
	char *field = (char *)base + k->off;
	unsigned int line = s ? config_setting_source_line(s) : 0;
	const char *str;
	double v;

	if (k->type == CONF_T_LIST)
		return 0;
	if (!s) {
		if (!k->required)
			return 0;
		line = config_setting_source_line(root);
		conf_errors_add(c->errs, "%s:%u: missing required setting '%s%s'",
				conf_src(c, root), line ? line : 1u, shown, path);
		return -EINVAL;
	}
	if (config_setting_type(s) == CONFIG_TYPE_GROUP)
		return 0; /* reported by conf_check_unknown() */
	switch (k->type) {
	case CONF_T_STR:
	case CONF_T_BIND:
		str = config_setting_get_string(s);
		if (config_setting_type(s) != CONFIG_TYPE_STRING || !str) {
			conf_errors_add(c->errs, "%s:%u: '%s%s' must be a string", conf_src(c, s),
					line, shown, path);
			return -EINVAL;
		}
		if (k->type == CONF_T_BIND) {
			struct conf_binding *b = (struct conf_binding *)(void *)field;

			if (strlen(str) >= sizeof(b->name)) {
				conf_errors_add(
					c->errs, "%s:%u: '%s%s' is longer than %zu characters",
					conf_src(c, s), line, shown, path, sizeof(b->name) - 1);
				return -EINVAL;
			}
			snprintf(b->name, sizeof(b->name), "%s", str);
			b->line = line;
			b->file = (uint8_t)conf_file_index(c, s);
			return 0;
		}
		if (strlen(str) >= k->size) {
			conf_errors_add(c->errs,
					"%s:%u: '%s%s' is longer than %zu characters: \"%s\"",
					conf_src(c, s), line, shown, path, k->size - 1, str);
			return -EINVAL;
		}
		snprintf(field, k->size, "%s", str);
		return 0;
	case CONF_T_U8:
	case CONF_T_U32:
	case CONF_T_INT:
		if (!conf_is_int(s)) {
			conf_errors_add(c->errs, "%s:%u: '%s%s' must be an integer", conf_src(c, s),
					line, shown, path);
			return -EINVAL;
		}
		v = (double)config_setting_get_int64(s);
		if (conf_range(c, s, shown, path, k, v, ""))
			return -EINVAL;
		if (k->type == CONF_T_U8)
			*(uint8_t *)(void *)field = (uint8_t)v;
		else if (k->type == CONF_T_U32)
			*(uint32_t *)(void *)field = (uint32_t)v;
		else
			*(int *)(void *)field = (int)v;
		return 0;
	case CONF_T_MS:
	case CONF_T_DBL:
		if (!conf_is_number(s)) {
			conf_errors_add(c->errs, "%s:%u: '%s%s' must be a number", conf_src(c, s),
					line, shown, path);
			return -EINVAL;
		}
		v = conf_number(s);
		if (conf_range(c, s, shown, path, k, v, k->type == CONF_T_MS ? " ms" : ""))
			return -EINVAL;
		/* llround: lround's long has 32 bits on armhf, and 3600000 ms is 3.6e9 µs. */
		if (k->type == CONF_T_MS && k->size == sizeof(uint64_t))
			*(uint64_t *)(void *)field = (uint64_t)llround(v * 1000.0);
		else if (k->type == CONF_T_MS)
			*(uint32_t *)(void *)field = (uint32_t)llround(v * 1000.0);
		else
			*(double *)(void *)field = k->scale != 0.0 ? v * k->scale : v;
		return 0;
	case CONF_T_BOOL:
		if (config_setting_type(s) != CONFIG_TYPE_BOOL) {
			conf_errors_add(c->errs, "%s:%u: '%s%s' must be true or false",
					conf_src(c, s), line, shown, path);
			return -EINVAL;
		}
		*(bool *)(void *)field = config_setting_get_bool(s) != 0;
		return 0;
	case CONF_T_ENUM:
		return conf_enum(c, s, shown, path, k, (uint8_t *)(void *)field);
	case CONF_T_OVERLAYS:
		return conf_overlays(c, s, shown, path, (uint32_t *)(void *)field);
	case CONF_T_LIST:
		break;
	}
	return 0;
}

void conf_walk(const struct conf_ctx *c, config_setting_t *group, const char *shown,
	       const struct conf_key *schema, size_t n, void *base)
{
	conf_check_unknown(c, group, "", shown, schema, n);
	for (size_t i = 0; i < n; i++) {
		const char *path = conf_key_path(&schema[i], i);
		config_setting_t *s = config_setting_lookup(group, path);

		if (conf_apply(c, group, shown, &schema[i], i, base) == 0 && s &&
		    schema[i].type != CONF_T_LIST && config_setting_type(s) != CONFIG_TYPE_GROUP)
			conf_note(c, s, shown, path);
	}
}

/* A list of groups at `path`: returns it (NULL when absent) and its length in *ret_n, after
 * checking the type and the element count. */
config_setting_t *conf_list(const struct conf_ctx *c, config_setting_t *root, const char *path,
			    unsigned int max, unsigned int *ret_n)
{
	config_setting_t *s = config_setting_lookup(root, path);
	int n;

	*ret_n = 0;
	if (!s)
		return NULL;
	if (config_setting_type(s) != CONFIG_TYPE_LIST) {
		conf_errors_add(c->errs, "%s:%u: '%s' must be a list of groups: ( { ... }, ... )",
				conf_src(c, s), config_setting_source_line(s), path);
		return NULL;
	}
	n = config_setting_length(s);
	if (n < 1 || (unsigned int)n > max) {
		conf_errors_add(c->errs, "%s:%u: '%s' must have 1..%u entries, found %d",
				conf_src(c, s), config_setting_source_line(s), path, max, n);
		return NULL;
	}
	for (int i = 0; i < n; i++) {
		config_setting_t *e = config_setting_get_elem(s, (unsigned int)i);

		if (config_setting_type(e) != CONFIG_TYPE_GROUP) {
			conf_errors_add(c->errs, "%s:%u: '%s[%d]' must be a group { ... }",
					conf_src(c, e), config_setting_source_line(e), path, i);
			return NULL;
		}
	}
	*ret_n = (unsigned int)n;
	return s;
}

/* ---- the effective view: defaults and derived values written into the tree --------------- */

static config_setting_t *conf_fill_parent(config_setting_t *group, const char *path,
					  const char **ret_leaf)
{
	char part[CONF_KEY_MAX];
	const char *p = path, *dot;

	while ((dot = strchr(p, '.'))) {
		config_setting_t *g;

		snprintf(part, sizeof(part), "%.*s", (int)(dot - p), p);
		g = config_setting_get_member(group, part);
		if (!g)
			g = config_setting_add(group, part, CONFIG_TYPE_GROUP);
		if (!g || !config_setting_is_group(g))
			return NULL;
		group = g;
		p = dot + 1;
	}
	*ret_leaf = p;
	return group;
}

static void conf_fill_number(config_setting_t *g, const char *leaf, double v, bool integer)
{
	config_setting_t *s;

	if (integer) {
		s = config_setting_add(g, leaf, CONFIG_TYPE_INT64);
		if (s)
			config_setting_set_int64(s, (long long)llround(v));
		return;
	}
	s = config_setting_add(g, leaf, CONFIG_TYPE_FLOAT);
	if (s)
		config_setting_set_float(s, v);
}

static void conf_fill_one(config_setting_t *group, const struct conf_key *k, size_t idx,
			  const void *base)
{
	const char *path = conf_key_path(k, idx), *leaf;
	const char *field = (const char *)base + k->off;
	config_setting_t *g, *s;
	double v;

	if (k->type == CONF_T_LIST || config_setting_lookup(group, path))
		return;
	if (k->type == CONF_T_BIND && !((const struct conf_binding *)(const void *)field)->name[0])
		return; /* an unbound role or output is absent, not defaulted */
	g = conf_fill_parent(group, path, &leaf);
	if (!g)
		return;
	switch (k->type) {
	case CONF_T_STR:
		s = config_setting_add(g, leaf, CONFIG_TYPE_STRING);
		if (s)
			config_setting_set_string(s, field);
		break;
	case CONF_T_BIND:
		s = config_setting_add(g, leaf, CONFIG_TYPE_STRING);
		if (s)
			config_setting_set_string(
				s, ((const struct conf_binding *)(const void *)field)->name);
		break;
	case CONF_T_U8:
		conf_fill_number(g, leaf, *(const uint8_t *)(const void *)field, true);
		break;
	case CONF_T_U32:
		conf_fill_number(g, leaf, *(const uint32_t *)(const void *)field, true);
		break;
	case CONF_T_INT:
		conf_fill_number(g, leaf, *(const int *)(const void *)field, true);
		break;
	case CONF_T_MS:
		v = k->size == sizeof(uint64_t) ? (double)*(const uint64_t *)(const void *)field
						: (double)*(const uint32_t *)(const void *)field;
		conf_fill_number(g, leaf, v / 1000.0, fmod(v, 1000.0) == 0.0);
		break;
	case CONF_T_DBL:
		v = *(const double *)(const void *)field;
		conf_fill_number(g, leaf, k->scale != 0.0 ? v / k->scale : v, false);
		break;
	case CONF_T_BOOL:
		s = config_setting_add(g, leaf, CONFIG_TYPE_BOOL);
		if (s)
			config_setting_set_bool(s, *(const bool *)(const void *)field);
		break;
	case CONF_T_ENUM:
		s = config_setting_add(g, leaf, CONFIG_TYPE_STRING);
		if (s)
			config_setting_set_string(s,
						  k->names[*(const uint8_t *)(const void *)field]);
		break;
	case CONF_T_OVERLAYS:
		s = config_setting_add(g, leaf, CONFIG_TYPE_ARRAY);
		for (size_t j = 0; s && j < N_OF(overlay_names); j++)
			if (*(const uint32_t *)(const void *)field & overlay_names[j].bit)
				config_setting_set_string(
					config_setting_add(s, NULL, CONFIG_TYPE_STRING),
					overlay_names[j].name);
		break;
	case CONF_T_LIST:
		break;
	}
}

void conf_fill(config_setting_t *group, const struct conf_key *schema, size_t n, const void *base)
{
	for (size_t i = 0; i < n; i++)
		conf_fill_one(group, &schema[i], i, base);
}

const char *conf_key_type_name(const struct conf_key *k)
{
	switch (k->type) {
	case CONF_T_STR:
		return "string";
	case CONF_T_BIND:
		return "signal name";
	case CONF_T_U8:
	case CONF_T_U32:
	case CONF_T_INT:
		return "integer";
	case CONF_T_MS:
	case CONF_T_DBL:
		return "number";
	case CONF_T_BOOL:
		return "bool";
	case CONF_T_ENUM:
		return "string";
	case CONF_T_OVERLAYS:
		return "array of strings";
	case CONF_T_LIST:
		break;
	}
	return "list or group";
}

void conf_key_range(const struct conf_key *k, char *buf, size_t len)
{
	char lo[32], hi[32];
	size_t off = 0;

	buf[0] = '\0';
	switch (k->type) {
	case CONF_T_U8:
	case CONF_T_U32:
	case CONF_T_INT:
	case CONF_T_MS:
	case CONF_T_DBL:
		conf_fmt_num(lo, sizeof(lo), k->min);
		conf_fmt_num(hi, sizeof(hi), k->max);
		snprintf(buf, len, "%s..%s", lo, hi);
		break;
	case CONF_T_ENUM:
		for (size_t i = 0; k->names[i] && off < len; i++) {
			int w = snprintf(buf + off, len - off, "%s\"%s\"", i ? " | " : "",
					 k->names[i]);

			if (w < 0)
				break;
			off += (size_t)w;
		}
		break;
	case CONF_T_OVERLAYS:
		snprintf(buf, len, "overlay names");
		break;
	case CONF_T_BIND:
		snprintf(buf, len, "\"MESSAGE.SIGNAL\" of the DBC");
		break;
	case CONF_T_STR:
	case CONF_T_BOOL:
	case CONF_T_LIST:
		break;
	}
}
