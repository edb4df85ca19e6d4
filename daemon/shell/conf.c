/* SPDX-License-Identifier: MIT */
/*
 * conf: the schema table and its walker over a libconfig tree. libconfig's typed lookups
 * cannot tell a missing key from a wrongly typed one, so each setting's type is checked here.
 */
#include "shell/conf.h"

#include <errno.h>
#include <libconfig.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "shell/cansock.h"

enum conf_type {
	CONF_T_INT,
	CONF_T_STR,
};

struct conf_key {
	const char *path;
	enum conf_type type;
	double min, max;
	double def_num;
	const char *def_str;
	bool required;
	size_t offset;
	size_t size; /* string buffer size */
};

#define CONF_U32(p, lo, hi, def, field)                                                            \
	{                                                                                          \
		.path = p, .type = CONF_T_INT, .min = lo, .max = hi, .def_num = def,               \
		.offset = offsetof(struct conf, field)                                             \
	}
#define CONF_STR(p, def, req, field)                                                               \
	{                                                                                          \
		.path = p, .type = CONF_T_STR, .def_str = def, .required = req,                    \
		.offset = offsetof(struct conf, field), .size = sizeof(((struct conf *)0)->field)  \
	}

static const struct conf_key conf_schema[] = {
	CONF_STR("interface", "vcan0", false, interface),
	CONF_U32("heartbeat.id", 0, 0x7FF, 0x3F0, heartbeat_id),
	CONF_U32("heartbeat.period_ms", 10, 10000, 100, heartbeat_period_ms),
};

void conf_errors_add(struct conf_errors *errs, const char *fmt, ...)
{
	va_list ap;
	int n;

	errs->count++;
	if (errs->len >= sizeof(errs->text) - 1)
		return;
	va_start(ap, fmt);
	n = vsnprintf(errs->text + errs->len, sizeof(errs->text) - errs->len, fmt, ap);
	va_end(ap);
	if (n < 0)
		return;
	errs->len += (size_t)n;
	if (errs->len >= sizeof(errs->text) - 1)
		errs->len = sizeof(errs->text) - 1;
	else
		errs->text[errs->len++] = '\n';
	errs->text[errs->len] = '\0';
}

static void conf_setting_path(const config_setting_t *s, char *buf, size_t len)
{
	const char *parts[32];
	size_t n = 0, off = 0;

	for (; s && config_setting_name(s) && n < 32; s = config_setting_parent(s))
		parts[n++] = config_setting_name(s);
	buf[0] = '\0';
	while (n > 0 && off < len) {
		int w = snprintf(buf + off, len - off, "%s%s", off ? "." : "", parts[--n]);

		if (w < 0)
			break;
		off += (size_t)w;
	}
}

static bool conf_known(const char *path)
{
	size_t n = strlen(path);

	for (size_t i = 0; i < sizeof(conf_schema) / sizeof(conf_schema[0]); i++) {
		const char *k = conf_schema[i].path;

		if (strcmp(k, path) == 0)
			return true;
		/* A group is known when some key lies inside it. */
		if (strncmp(k, path, n) == 0 && k[n] == '.')
			return true;
	}
	return false;
}

static void conf_check_unknown(const char *file, const config_setting_t *group,
			       struct conf_errors *errs)
{
	int n = config_setting_length(group);

	for (int i = 0; i < n; i++) {
		config_setting_t *s = config_setting_get_elem(group, (unsigned int)i);
		char path[256];

		conf_setting_path(s, path, sizeof(path));
		if (!conf_known(path)) {
			conf_errors_add(errs, "%s:%u: unknown setting '%s'", file,
					config_setting_source_line(s), path);
			continue;
		}
		if (config_setting_type(s) == CONFIG_TYPE_GROUP)
			conf_check_unknown(file, s, errs);
	}
}

static int conf_apply(const char *file, const config_t *cfg, const struct conf_key *k,
		      struct conf *out, struct conf_errors *errs)
{
	config_setting_t *s = config_lookup(cfg, k->path);
	char *field = (char *)out + k->offset;
	unsigned int line = s ? config_setting_source_line(s) : 0;

	if (!s) {
		if (k->required) {
			conf_errors_add(errs, "%s:%u: missing required setting '%s'", file, 0u,
					k->path);
			return -EINVAL;
		}
		if (k->type == CONF_T_STR)
			snprintf(field, k->size, "%s", k->def_str);
		else
			*(uint32_t *)(void *)field = (uint32_t)k->def_num;
		return 0;
	}
	switch (k->type) {
	case CONF_T_STR: {
		const char *v = config_setting_get_string(s);

		if (config_setting_type(s) != CONFIG_TYPE_STRING || !v) {
			conf_errors_add(errs, "%s:%u: '%s' must be a string", file, line, k->path);
			return -EINVAL;
		}
		if (strlen(v) >= k->size) {
			conf_errors_add(errs, "%s:%u: '%s' is longer than %zu characters: \"%s\"",
					file, line, k->path, k->size - 1, v);
			return -EINVAL;
		}
		snprintf(field, k->size, "%s", v);
		return 0;
	}
	case CONF_T_INT: {
		long long v;

		if (config_setting_type(s) != CONFIG_TYPE_INT &&
		    config_setting_type(s) != CONFIG_TYPE_INT64) {
			conf_errors_add(errs, "%s:%u: '%s' must be an integer", file, line,
					k->path);
			return -EINVAL;
		}
		v = config_setting_get_int64(s);
		if ((double)v < k->min || (double)v > k->max) {
			conf_errors_add(errs, "%s:%u: '%s' must be in %.0f..%.0f, found %lld", file,
					line, k->path, k->min, k->max, v);
			return -EINVAL;
		}
		*(uint32_t *)(void *)field = (uint32_t)v;
		return 0;
	}
	}
	return -EINVAL;
}

int conf_load(const char *file, struct conf *ret, struct conf_errors *errs)
{
	struct conf out;
	config_t cfg;
	FILE *f;
	int r = 0;

	memset(&out, 0, sizeof(out));
	if (strlen(file) >= sizeof(out.file)) {
		conf_errors_add(errs, "%s: path too long", file);
		return -ENAMETOOLONG;
	}
	f = fopen(file, "r");
	if (!f) {
		r = -errno;
		conf_errors_add(errs, "%s: cannot open: %s", file, strerror(-r));
		return r;
	}
	config_init(&cfg);
	if (config_read(&cfg, f) != CONFIG_TRUE) {
		conf_errors_add(errs, "%s:%d: %s", file, config_error_line(&cfg),
				config_error_text(&cfg));
		r = -EINVAL;
		goto out_cfg;
	}
	snprintf(out.file, sizeof(out.file), "%s", file);
	conf_check_unknown(file, config_root_setting(&cfg), errs);
	for (size_t i = 0; i < sizeof(conf_schema) / sizeof(conf_schema[0]); i++)
		(void)conf_apply(file, &cfg, &conf_schema[i], &out, errs);
	if (errs->count == 0 && !cansock_ifname_valid(out.interface)) {
		config_setting_t *s = config_lookup(&cfg, "interface");

		conf_errors_add(errs, "%s:%u: 'interface' is not a valid interface name: \"%s\"",
				file, s ? config_setting_source_line(s) : 0u, out.interface);
	}
	if (errs->count)
		r = -EINVAL;
	else
		*ret = out;
out_cfg:
	config_destroy(&cfg);
	fclose(f);
	return r;
}
