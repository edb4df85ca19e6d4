/* SPDX-License-Identifier: MIT */
/*
 * suspctl: the command table, the option parser and JSON writers every subcommand shares
 * (suspctl_internal.h), and the subcommands over the pure physics (sag, spring, wheel-rate).
 * "advise" is in suspctl_advise.c, "replay" in suspctl_replay.c. Thin: each command parses its
 * options, calls into core/ and prints the result as text or JSON. Writes only to the FILE
 * handles it is given; never exits.
 */
#include "tools/suspctl.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "adv/sag.h"
#include "adv/spring.h"
#include "tools/suspctl_internal.h"

struct suspctl_cmd {
	const char *name;
	const char *args;
	const char *help;
	int (*run)(struct suspctl_ctx *c, int argc, char **argv);
};

int suspctl_usage_error(struct suspctl_ctx *c, const char *fmt, ...)
{
	va_list ap;

	fprintf(c->err, "suspctl: %s%s", c->cmd ? c->cmd : "", c->cmd ? ": " : "");
	va_start(ap, fmt);
	vfprintf(c->err, fmt, ap);
	va_end(ap);
	fputs("\n(see 'suspctl --help')\n", c->err);
	return EXIT_USAGE;
}

static int parse_number(struct suspctl_ctx *c, struct suspctl_opt *o, const char *text)
{
	char *end;
	double v;

	errno = 0;
	v = strtod(text, &end);
	if (end == text || *end != '\0' || errno == ERANGE || !isfinite(v))
		return suspctl_usage_error(c, "--%s: '%s' is not a number", o->name, text);
	if (!(v > o->lo && v <= o->hi))
		return suspctl_usage_error(c, "--%s: %s must be > %g and <= %g", o->name, text,
					   o->lo, o->hi);
	*o->num = v;
	return 0;
}

static struct suspctl_opt *find_opt(struct suspctl_opt *opts, size_t n, const char *name,
				    size_t len)
{
	size_t k;

	for (k = 0; k < n; k++)
		if (strlen(opts[k].name) == len && strncmp(opts[k].name, name, len) == 0)
			return &opts[k];
	return NULL;
}

static int take_value(struct suspctl_ctx *c, struct suspctl_opt *o, const char *val)
{
	if (o->seen)
		return suspctl_usage_error(c, "--%s given twice", o->name);
	o->seen = true;
	if (o->num)
		return parse_number(c, o, val);
	*o->str = val;
	return 0;
}

int suspctl_parse_opts(struct suspctl_ctx *c, int argc, char **argv, struct suspctl_opt *opts,
		       size_t n)
{
	int i;
	size_t k;

	for (i = 1; i < argc; i++) {
		const char *a = argv[i], *val, *eq;
		struct suspctl_opt *o;
		size_t len;
		int err;

		if (strcmp(a, "--json") == 0) {
			c->json = true;
			continue;
		}
		if (strncmp(a, "--", 2) != 0) {
			/* "-" is a positional too: stdin */
			o = find_opt(opts, n, "", 0);
			if (!o || o->seen)
				return suspctl_usage_error(c, "unexpected argument '%s'", a);
			o->seen = true;
			*o->str = a;
			continue;
		}
		a += 2;
		eq = strchr(a, '=');
		len = eq ? (size_t)(eq - a) : strlen(a);
		o = len ? find_opt(opts, n, a, len) : NULL;
		if (!o)
			return suspctl_usage_error(c, "unknown option '%s'", argv[i]);
		if (o->flag) {
			if (eq)
				return suspctl_usage_error(c, "--%s takes no value", o->name);
			*o->flag = true;
			continue;
		}
		if (eq) {
			val = eq + 1;
		} else {
			if (i + 1 >= argc)
				return suspctl_usage_error(c, "--%s needs a value", o->name);
			val = argv[++i];
		}
		err = take_value(c, o, val);
		if (err)
			return err;
	}
	for (k = 0; k < n; k++) {
		if (!opts[k].required || opts[k].seen)
			continue;
		if (opts[k].name[0])
			return suspctl_usage_error(c, "--%s is required", opts[k].name);
		return suspctl_usage_error(c, "the %s argument is missing",
					   opts[k].str ? "file" : "positional");
	}
	return 0;
}

void suspctl_json_num(FILE *f, const char *key, double v, bool last)
{
	if (isfinite(v))
		fprintf(f, "\"%s\":%.10g%s", key, v, last ? "" : ",");
	else
		fprintf(f, "\"%s\":null%s", key, last ? "" : ",");
}

void suspctl_json_str(FILE *f, const char *key, const char *v, bool last)
{
	const char *p;

	fprintf(f, "\"%s\":\"", key);
	for (p = v; *p; p++) {
		if ((unsigned char)*p < 0x20) {
			fprintf(f, "\\u%04x", (unsigned char)*p);
			continue;
		}
		if (*p == '"' || *p == '\\')
			fputc('\\', f);
		fputc(*p, f);
	}
	fprintf(f, "\"%s", last ? "" : ",");
}

void suspctl_json_bool(FILE *f, const char *key, bool v, bool last)
{
	fprintf(f, "\"%s\":%s%s", key, v ? "true" : "false", last ? "" : ",");
}

int suspctl_finish(struct suspctl_ctx *c)
{
	if (fflush(c->out) != 0 || ferror(c->out)) {
		fprintf(c->err, "suspctl: writing the output failed\n");
		return 1;
	}
	return 0;
}

/* suspctl sag */

static const char *verdict_hint(enum sag_verdict v)
{
	switch (v) {
	case SAG_VERDICT_IN_BAND:
		return "sag is in the band";
	case SAG_VERDICT_ADD_PRELOAD:
		return "too much sag: add preload (or pressure)";
	case SAG_VERDICT_REDUCE_PRELOAD:
		return "too little sag: reduce preload (or pressure)";
	case SAG_VERDICT_SPRING_TOO_SOFT:
		return "spring too soft: fit a stiffer spring, then trim with preload";
	case SAG_VERDICT_SPRING_TOO_STIFF:
		return "spring too stiff: fit a softer spring, then trim with preload";
	case SAG_VERDICT_OUT_OF_RANGE:
		return "beyond the adjuster's range";
	}
	return "?";
}

static int cmd_sag(struct suspctl_ctx *c, int argc, char **argv)
{
	double l1 = 0, l2 = 0, l3 = 0, travel = 0;
	const char *style_name = "street";
	struct suspctl_opt opts[] = {
		{ "l1", &l1, NULL, true, 0.0, 10000.0 },
		{ "l2", &l2, NULL, true, 0.0, 10000.0 },
		{ "l3", &l3, NULL, true, 0.0, 10000.0 },
		{ "travel", &travel, NULL, true, 0.0, 1000.0 },
		{ "style", NULL, &style_name, false, 0, 0 },
	};
	struct sag_targets t = sag_targets_default();
	enum sag_style style;
	struct sag_band band;
	enum sag_verdict v;
	double sag, pct, mid_pct, hyst;
	int err = suspctl_parse_opts(c, argc, argv, opts, sizeof(opts) / sizeof(opts[0]));

	if (err)
		return err;
	if (sag_style_parse(style_name, &style))
		return suspctl_usage_error(c, "--style: '%s' is not one of street, race, heavy",
					   style_name);
	if (l2 > l1 || l3 > l1)
		return suspctl_usage_error(c, "L2 and L3 must not exceed L1 (fully extended)");
	sag = sag_race_tech(l1, l2, l3);
	if (!(sag > 0.0))
		return suspctl_usage_error(c, "L1 - (L2 + L3) / 2 is not positive: no sag");
	if (sag >= travel)
		return suspctl_usage_error(c, "sag %g mm is not below --travel %g mm", sag, travel);
	pct = 100.0 * sag / travel;
	band = t.rider_pct[style];
	mid_pct = 0.5 * (band.lo + band.hi);
	hyst = l3 - l2;
	v = sag_classify(pct, band, t.swap_lo_pct, t.swap_hi_pct);
	if (c->json) {
		fputc('{', c->out);
		suspctl_json_num(c->out, "l1_mm", l1, false);
		suspctl_json_num(c->out, "l2_mm", l2, false);
		suspctl_json_num(c->out, "l3_mm", l3, false);
		suspctl_json_num(c->out, "travel_mm", travel, false);
		suspctl_json_num(c->out, "sag_mm", sag, false);
		suspctl_json_num(c->out, "sag_pct", pct, false);
		suspctl_json_num(c->out, "stiction_mm", hyst, false);
		suspctl_json_str(c->out, "style", sag_style_name(style), false);
		suspctl_json_num(c->out, "target_lo_pct", band.lo, false);
		suspctl_json_num(c->out, "target_hi_pct", band.hi, false);
		suspctl_json_num(c->out, "target_mid_pct", mid_pct, false);
		suspctl_json_num(c->out, "target_mid_mm", mid_pct / 100.0 * travel, false);
		suspctl_json_num(c->out, "change_to_mid_mm", mid_pct / 100.0 * travel - sag, false);
		suspctl_json_str(c->out, "verdict", sag_verdict_name(v), false);
		suspctl_json_num(c->out, "verdict_code", (double)v, true);
		fputs("}\n", c->out);
		return suspctl_finish(c);
	}
	fprintf(c->out, "sag:      %.1f mm = %.1f %% of %.1f mm travel\n", sag, pct, travel);
	fprintf(c->out, "stiction: %.1f mm between L3 and L2 (averaged out)\n", hyst);
	fprintf(c->out, "target:   %s %.0f-%.0f %% (%.1f-%.1f mm), middle %.1f %% = %.1f mm\n",
		sag_style_name(style), band.lo, band.hi, band.lo / 100.0 * travel,
		band.hi / 100.0 * travel, mid_pct, mid_pct / 100.0 * travel);
	fprintf(c->out, "verdict:  %s", verdict_hint(v));
	if (v == SAG_VERDICT_ADD_PRELOAD || v == SAG_VERDICT_REDUCE_PRELOAD)
		fprintf(c->out, " (%+.1f mm of sag to the middle)", mid_pct / 100.0 * travel - sag);
	fputc('\n', c->out);
	return suspctl_finish(c);
}

/* suspctl spring */

static int cmd_spring(struct suspctl_ctx *c, int argc, char **argv)
{
	double rate = 0, mass = 0, lr = 1.0;
	struct suspctl_opt opts[] = {
		{ "rate", &rate, NULL, true, 0.0, 100000.0 },
		{ "mass", &mass, NULL, true, 0.0, 10000.0 },
		{ "lr", &lr, NULL, false, 0.0, 20.0 },
	};
	struct sag_targets t = sag_targets_default();
	double kw, f, defl_m, lo_m, hi_m;
	bool in_band;
	int err = suspctl_parse_opts(c, argc, argv, opts, sizeof(opts) / sizeof(opts[0]));

	if (err)
		return err;
	kw = spring_wheel_rate_n_per_m(rate * 1000.0, lr);
	f = spring_natural_freq_hz(kw, mass);
	defl_m = mass * SPRING_G_M_PER_S2 / kw;
	lo_m = spring_static_deflection_m(t.ride_freq_hz.lo);
	hi_m = spring_static_deflection_m(t.ride_freq_hz.hi);
	in_band = f >= t.ride_freq_hz.lo && f <= t.ride_freq_hz.hi;
	if (c->json) {
		fputc('{', c->out);
		suspctl_json_num(c->out, "spring_rate_n_per_mm", rate, false);
		suspctl_json_num(c->out, "mass_kg", mass, false);
		suspctl_json_num(c->out, "leverage_ratio", lr, false);
		suspctl_json_num(c->out, "wheel_rate_n_per_mm", kw / 1000.0, false);
		suspctl_json_num(c->out, "f_n_hz", f, false);
		suspctl_json_num(c->out, "static_deflection_mm", defl_m * 1000.0, false);
		suspctl_json_num(c->out, "shock_deflection_mm", defl_m * 1000.0 / lr, false);
		suspctl_json_num(c->out, "band_lo_hz", t.ride_freq_hz.lo, false);
		suspctl_json_num(c->out, "band_hi_hz", t.ride_freq_hz.hi, false);
		suspctl_json_num(c->out, "band_lo_deflection_mm", lo_m * 1000.0, false);
		suspctl_json_num(c->out, "band_hi_deflection_mm", hi_m * 1000.0, false);
		suspctl_json_bool(c->out, "in_band", in_band, true);
		fputs("}\n", c->out);
		return suspctl_finish(c);
	}
	fprintf(c->out, "wheel rate:        %.2f N/mm (%.1f N/mm at leverage %.2f)\n", kw / 1000.0,
		rate, lr);
	fprintf(c->out, "ride frequency:    %.2f Hz with %.1f kg (%s %.1f-%.1f Hz)\n", f, mass,
		in_band ? "inside" : "outside", t.ride_freq_hz.lo, t.ride_freq_hz.hi);
	fprintf(c->out, "static deflection: %.1f mm at the wheel, %.1f mm at the shock\n",
		defl_m * 1000.0, defl_m * 1000.0 / lr);
	fprintf(c->out, "band:              %.1f Hz needs %.1f mm, %.1f Hz needs %.1f mm\n",
		t.ride_freq_hz.lo, lo_m * 1000.0, t.ride_freq_hz.hi, hi_m * 1000.0);
	return suspctl_finish(c);
}

/* suspctl wheel-rate */

static int cmd_wheel_rate(struct suspctl_ctx *c, int argc, char **argv)
{
	double rate = 0, lr = 0;
	struct suspctl_opt opts[] = {
		{ "spring", &rate, NULL, true, 0.0, 100000.0 },
		{ "lr", &lr, NULL, true, 0.0, 20.0 },
	};
	double kw;
	int err = suspctl_parse_opts(c, argc, argv, opts, sizeof(opts) / sizeof(opts[0]));

	if (err)
		return err;
	kw = spring_wheel_rate_n_per_m(rate * 1000.0, lr) / 1000.0;
	if (c->json) {
		fputc('{', c->out);
		suspctl_json_num(c->out, "spring_rate_n_per_mm", rate, false);
		suspctl_json_num(c->out, "leverage_ratio", lr, false);
		suspctl_json_num(c->out, "wheel_rate_n_per_mm", kw, true);
		fputs("}\n", c->out);
		return suspctl_finish(c);
	}
	fprintf(c->out, "wheel rate: %.2f N/mm (%.1f N/mm / %.2f^2)\n", kw, rate, lr);
	return suspctl_finish(c);
}

static const struct suspctl_cmd commands[] = {
	{ "sag", "--l1 MM --l2 MM --l3 MM --travel MM [--style street|race|heavy]",
	  "sag = L1 - (L2 + L3) / 2 against the style's band", cmd_sag },
	{ "spring", "--rate N_PER_MM --mass KG [--lr RATIO]",
	  "wheel rate, ride frequency and static deflection", cmd_spring },
	{ "wheel-rate", "--spring N_PER_MM --lr RATIO", "spring rate / LR^2", cmd_wheel_rate },
	{ "advise", "--config FILE --sag-mm MM [--axle front|rear] [--style street|race|heavy]",
	  "the sag advice the daemon gives for this configuration and a measured sag",
	  suspctl_cmd_advise },
	{ "replay",
	  "--config FILE [--all-frames|--no-frames] [--state FILE] [--save-state FILE] LOG|-",
	  "a candump -L ride log through the daemon's decode, core and encode, offline: the\n"
	  "      frames it would send (candump -L) and the advisory report at the end; --state\n"
	  "      starts from suspd's state file, --save-state writes the one it would save",
	  suspctl_cmd_replay },
	{ "dtc",
	  "read|show CODE|clear [CODE|all] -i IFACE [--config FILE] [--mask M] [--state FILE]",
	  "suspd's fault memory over the bus, or from a state file (suspctl dtc --help)",
	  suspctl_cmd_dtc },
};

#define N_COMMANDS (sizeof(commands) / sizeof(commands[0]))

static void usage(FILE *f)
{
	size_t i;

	fputs("usage: suspctl [--json] COMMAND [OPTIONS]\n\ncommands:\n", f);
	for (i = 0; i < N_COMMANDS; i++)
		fprintf(f, "  %s %s\n      %s\n", commands[i].name, commands[i].args,
			commands[i].help);
	fputs("\n--json prints one JSON object; keys name their units (sag_mm, f_n_hz).\n"
	      "Exit status: 0 done, 2 bad usage, 1 bad configuration or log, or output failed.\n",
	      f);
}

int suspctl_main(int argc, char **argv, FILE *out, FILE *err)
{
	struct suspctl_ctx c = { out, err, false, NULL };
	int first = 1;
	size_t i;

	while (first < argc && strcmp(argv[first], "--json") == 0) {
		c.json = true;
		first++;
	}
	if (first < argc &&
	    (strcmp(argv[first], "--help") == 0 || strcmp(argv[first], "-h") == 0)) {
		usage(out);
		return suspctl_finish(&c);
	}
	if (first >= argc) {
		usage(err);
		return EXIT_USAGE;
	}
	for (i = 0; i < N_COMMANDS; i++) {
		if (strcmp(argv[first], commands[i].name) == 0) {
			c.cmd = commands[i].name;
			return commands[i].run(&c, argc - first, argv + first);
		}
	}
	return suspctl_usage_error(&c, "unknown command '%s'", argv[first]);
}
