/* SPDX-License-Identifier: MIT */
/*
 * conf_print: writes the effective configuration (conf_print.h). The tree comes from
 * conf_load_effective() with conf_fill_effective(); the values printed are the tree's (the
 * files' as given, the filled ones from struct conf), the origins struct conf's records, or the
 * setting's own file and line for settings no schema walk records (lists of numbers, the
 * spring type). Units follow from the key's name (docs/configuration.md: units in names) or,
 * for the input roles' min/max/tolerance, from the role.
 */
#include "shell/conf_print.h"

#include <errno.h>
#include <libconfig.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "map/map.h"
#include "shell/conf_load.h"

#define TABS "\t\t\t\t\t\t\t\t\t\t\t\t\t\t\t\t" /* indentation, one per level */

static const struct {
	const char *suffix;
	const char *unit;
} unit_suffixes[] = {
	{ "_n_per_mm", "N/mm" }, { "mm_per_turn", "mm/turn" },
	{ "_per_c", "1/degC" },	 { "recover_n", "samples" },
	{ "_ns_m", "N s/m" },	 { "_m_s2", "m/s^2" },
	{ "_mm_s", "mm/s" },	 { "_m_s", "m/s" },
	{ "_per_km", "1/km" },	 { "_per_s", "1/s" },
	{ "_mm2", "mm^2" },	 { "_kgm2", "kg m^2" },
	{ "_mm", "mm" },	 { "_ms", "ms" },
	{ "_kg", "kg" },	 { "_km", "km" },
	{ "_kph", "km/h" },	 { "_hz", "Hz" },
	{ "_pct", "%" },	 { "_bar", "bar" },
	{ "_kn", "kN" },	 { "_cc", "cm^3" },
	{ "_bytes", "bytes" },	 { "_c", "degC" },
	{ "_s", "s" },		 { "_m", "m" },
	{ "_n", "N" },		 { "_turns", "turns" },
};

/* The unit of an input role's value and of its rate of change, by the role's group name. */
static const struct {
	const char *role;
	const char *unit;
	const char *rate;
} role_units[] = {
	{ "stroke_", "mm", "mm/s" },
	{ "speed", "km/h", "km/h/s" },
	{ "accel_", "m/s^2", "m/s^3" },
	{ "temp_", "degC", "degC/s" },
	{ "damper_", "clicks", "clicks/s" },
	{ "mode_request", "index", "1/s" },
	{ "brake", "", "1/s" },
};

const char *conf_print_unit(const char *key)
{
	const char *leaf = strrchr(key, '.');
	size_t n;

	leaf = leaf ? leaf + 1 : key;
	n = strlen(leaf);
	if (strncmp(key, "inputs.", 7) == 0 &&
	    (!strcmp(leaf, "min") || !strcmp(leaf, "max") || !strcmp(leaf, "tolerance") ||
	     !strcmp(leaf, "stuck_tolerance") || !strcmp(leaf, "max_rate_per_s"))) {
		for (size_t i = 0; i < sizeof(role_units) / sizeof(role_units[0]); i++)
			if (strncmp(key + 7, role_units[i].role, strlen(role_units[i].role)) == 0)
				return strcmp(leaf, "max_rate_per_s") ? role_units[i].unit
								      : role_units[i].rate;
		return "";
	}
	if (!strcmp(leaf, "comp_ls") || !strcmp(leaf, "comp_hs") || !strcmp(leaf, "rebound") ||
	    !strncmp(leaf, "act_", 4) || !strcmp(leaf, "front_comp_add") ||
	    !strcmp(leaf, "sky_soft") || !strcmp(leaf, "rear_reb_add") || !strcmp(leaf, "reb_add"))
		return "clicks";
	for (size_t i = 0; i < sizeof(unit_suffixes) / sizeof(unit_suffixes[0]); i++) {
		size_t m = strlen(unit_suffixes[i].suffix);

		if (n >= m && strcmp(leaf + n - m, unit_suffixes[i].suffix) == 0)
			return unit_suffixes[i].unit;
	}
	return "";
}

static void conf_value(const config_setting_t *s, char *buf, size_t len)
{
	const char *str;
	double v;

	switch (config_setting_type(s)) {
	case CONFIG_TYPE_INT:
		if (config_setting_get_format(s) == CONFIG_FORMAT_HEX)
			snprintf(buf, len, "0x%04X", (unsigned int)config_setting_get_int(s));
		else
			snprintf(buf, len, "%d", config_setting_get_int(s));
		break;
	case CONFIG_TYPE_INT64:
		snprintf(buf, len, "%lld", (long long)config_setting_get_int64(s));
		break;
	case CONFIG_TYPE_FLOAT:
		v = config_setting_get_float(s);
		/* the shortest text that reads back as the same double */
		for (int prec = 6; prec <= 17; prec++) {
			snprintf(buf, len, "%.*g", prec, v);
			if (strtod(buf, NULL) == v)
				break;
		}
		if (!strpbrk(buf, ".eEn"))
			snprintf(buf + strlen(buf), len - strlen(buf), ".0");
		break;
	case CONFIG_TYPE_BOOL:
		snprintf(buf, len, "%s", config_setting_get_bool(s) ? "true" : "false");
		break;
	case CONFIG_TYPE_STRING:
		str = config_setting_get_string(s);
		snprintf(buf, len, "\"%s\"", str ? str : "");
		break;
	default:
		snprintf(buf, len, "?");
		break;
	}
}

/* The origin of the setting `key` (s itself for settings no walk recorded). */
static void conf_origin_text(const struct conf *c, const char *key, const config_setting_t *s,
			     char *buf, size_t len)
{
	const struct conf_origin *o = conf_origin_find(c, key);

	if (o)
		conf_where(c, key, buf, len);
	else if (s->file && s->line)
		snprintf(buf, len, "%s:%u", s->file, s->line);
	else
		snprintf(buf, len, "default");
}

struct conf_printer {
	FILE *f; /* nested output, or NULL for flat */
	void (*emit)(const char *key, const char *value, const char *comment, void *arg);
	void *arg;
	const struct conf *c;
};

static void conf_comment(const struct conf *c, const char *key, const config_setting_t *s,
			 char *buf, size_t len)
{
	char where[CONF_PATH_MAX + 64];
	/* a string (a signal name, an enum) has no unit even when its key names one */
	const char *unit = config_setting_type(s) == CONFIG_TYPE_STRING ? "" : conf_print_unit(key);

	conf_origin_text(c, key, s, where, sizeof(where));
	snprintf(buf, len, "%s%s%s", unit, *unit ? ", " : "", where);
}

static void conf_put(struct conf_printer *o, const config_setting_t *s, const char *key, int depth,
		     bool last);

static void conf_put_array(struct conf_printer *o, const config_setting_t *s, const char *key,
			   int depth, bool last)
{
	char val[8192] = "[ ", one[256], comment[CONF_PATH_MAX + 96];
	int n = config_setting_length(s);

	for (int i = 0; i < n; i++) {
		conf_value(config_setting_get_elem(s, (unsigned int)i), one, sizeof(one));
		snprintf(val + strlen(val), sizeof(val) - strlen(val), "%s%s", one,
			 i + 1 < n ? ", " : " ");
	}
	snprintf(val + strlen(val), sizeof(val) - strlen(val), "]");
	conf_comment(o->c, key, s, comment, sizeof(comment));
	if (o->emit)
		o->emit(key, val, comment, o->arg);
	else if (config_setting_name(s))
		fprintf(o->f, "%.*s%s = %s;  # %s\n", depth, TABS, config_setting_name(s), val,
			comment);
	else
		fprintf(o->f, "%.*s%s%s  # %s\n", depth, TABS, val, last ? "" : ",", comment);
}

static void conf_put_children(struct conf_printer *o, const config_setting_t *s, const char *key,
			      int depth, bool list)
{
	int n = config_setting_length(s);

	for (int i = 0; i < n; i++) {
		const config_setting_t *e = config_setting_get_elem(s, (unsigned int)i);
		char sub[CONF_KEY_MAX * 2];

		if (list)
			snprintf(sub, sizeof(sub), "%s[%d]", key, i);
		else
			snprintf(sub, sizeof(sub), "%s%s%s", key, *key ? "." : "",
				 config_setting_name(e));
		conf_put(o, e, sub, depth, i + 1 == n);
	}
}

static void conf_put(struct conf_printer *o, const config_setting_t *s, const char *key, int depth,
		     bool last)
{
	const char *name = config_setting_name(s);
	char val[512], comment[CONF_PATH_MAX + 96];
	int t = config_setting_type(s);
	bool named = name && !(s->parent && config_setting_is_list(s->parent));

	if (t == CONFIG_TYPE_GROUP || t == CONFIG_TYPE_LIST) {
		if (o->f && named)
			fprintf(o->f, "%.*s%s = %s\n", depth, TABS, name,
				t == CONFIG_TYPE_GROUP ? "{" : "(");
		else if (o->f)
			fprintf(o->f, "%.*s%s\n", depth, TABS, t == CONFIG_TYPE_GROUP ? "{" : "(");
		conf_put_children(o, s, key, depth + 1, t == CONFIG_TYPE_LIST);
		if (o->f)
			fprintf(o->f, "%.*s%s%s\n", depth, TABS, t == CONFIG_TYPE_GROUP ? "}" : ")",
				named ? ";" : (last ? "" : ","));
		return;
	}
	if (t == CONFIG_TYPE_ARRAY) {
		conf_put_array(o, s, key, depth, last);
		return;
	}
	conf_value(s, val, sizeof(val));
	conf_comment(o->c, key, s, comment, sizeof(comment));
	if (o->emit)
		o->emit(key, val, comment, o->arg);
	else if (named)
		fprintf(o->f, "%.*s%s = %s;  # %s\n", depth, TABS, name, val, comment);
	else
		fprintf(o->f, "%.*s%s%s  # %s\n", depth, TABS, val, last ? "" : ",", comment);
}

/* The dbc path as resolved (absolute), so the printed configuration loads from anywhere. */
static void conf_absolute_dbc(config_t *tree, const struct conf *c)
{
	config_setting_t *s = config_setting_lookup(config_root_setting(tree), "dbc");
	char *abs = realpath(c->dbc_path, NULL);

	if (s && abs)
		config_setting_set_string(s, abs);
	free(abs);
}

static int conf_print_run(struct conf_printer *o, const char *file, const char *ifname_override,
			  struct conf_errors *errs)
{
	static struct conf c, raw; /* large: kept off the stack */
	static struct map m;
	config_t tree;
	int r;

	/* The whole load (DBC, binding, checks) gives the values; the tree gives the structure. */
	r = conf_load_all(file, ifname_override, &c, &m, errs);
	if (r < 0)
		return r;
	map_free(&m);
	r = conf_load_effective(file, &raw, &tree, errs);
	if (r < 0)
		return r;
	if (ifname_override)
		config_setting_remove(config_root_setting(&tree), "interface");
	conf_absolute_dbc(&tree, &c);
	conf_fill_effective(&tree, &c);
	o->c = &c;
	if (o->f) {
		fprintf(o->f, "# The effective configuration of %s", file);
		for (unsigned int i = 0; i < c.n_files; i++)
			fprintf(o->f, "%s%s", i ? ", " : " (files: ", c.files[i]);
		fprintf(o->f, ")\n# Each key: its unit and origin (file:line, derived from KEY, "
			      "default). This loads again.\n");
	}
	/* Origins of settings are recorded against raw's file names, which the tree points at. */
	conf_put_children(o, config_root_setting(&tree), "", 0, false);
	config_destroy(&tree);
	return 0;
}

int conf_print_file(FILE *f, const char *file, const char *ifname_override,
		    struct conf_errors *errs)
{
	struct conf_printer o = { .f = f };

	return conf_print_run(&o, file, ifname_override, errs);
}

int conf_print_flat(const char *file,
		    void (*emit)(const char *key, const char *value, const char *comment,
				 void *arg),
		    void *arg, struct conf_errors *errs)
{
	struct conf_printer o = { .emit = emit, .arg = arg };

	return conf_print_run(&o, file, NULL, errs);
}
