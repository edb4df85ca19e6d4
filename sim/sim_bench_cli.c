/* SPDX-License-Identifier: MIT */
/*
 * The ride-bench front end: argument parsing, the matrix loop over classes, speeds and
 * scenarios, the tables and the summary. The arithmetic is sim_bench.c's; this file only
 * loads, runs and prints.
 */
#include "sim/sim_bench_cli.h"

#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "shell/clock.h"
#include "sim/sim_args.h"
#include "sim/sim_bench.h"
#include "sim/sim_road.h"
#include "sim/sim_truth.h"
#include "sim/sim_tune_cli.h"
#include "sim/sim_vehicle.h"

#define MAX_SPEEDS   8
#define MAX_VEHICLES 8
#define N_SCEN	     5
#define CURB_KPH     25.0

static const char *const scen_names[N_SCEN] = { "random", "bump", "pothole", "curb", "braking" };

struct bench_args {
	const char *dir;
	const char *vehicle; /* NULL: each scenario's own (escooter), the core's defaults */
	char vehicles_buf[1024];
	const char *vehicles[MAX_VEHICLES]; /* --vehicles: the matrix for each, then the set */
	const char *tuning;		   /* --tuning: the calibration of --vehicle (NULL: none) */
	const char *tunings[MAX_VEHICLES]; /* VEHICLE:TUNING in --vehicles */
	size_t n_vehicles;
	uint32_t class_mask;
	double speeds[MAX_SPEEDS];
	size_t n_speeds;
	long long steps;
	long long seed;
	bool brief;
	bool absolute_gains; /* --absolute-gains: the escooter's derived gains on every vehicle */
};

static void usage(FILE *f)
{
	fprintf(f, "usage: scooter-sim ride-bench [--dir DIR] [--classes BCDE] [--speeds "
		   "10,20,30,45]\n"
		   "                             [--steps N] [--seed N] [--brief]\n"
		   "                             [--vehicle NAME|FILE [--tuning FILE] |\n"
		   "                              --vehicles A[:TUNING],B,...] [--absolute-gains]\n"
		   "  --vehicle   ride this vehicle in every cell, the core set up for it: its\n"
		   "              masses, rates, travels, leverages and damper ranges (the gains\n"
		   "              follow through the relative ones)\n"
		   "  --vehicles  the matrix for each vehicle (set up as --vehicle), a line per\n"
		   "              vehicle and the last line for the whole set; VEHICLE:TUNING\n"
		   "              rides that vehicle with its tuning\n"
		   "  --tuning    a drop-in of scooter-sim tune (the law's relative gains, the\n"
		   "              preview's keys) on top of the core's parameters\n"
		   "  --absolute-gains  ride every vehicle with the absolute law gains that the\n"
		   "              core's defaults derive for the escooter (c_sky_ns_m,\n"
		   "              c_ground_ns_m, mix_cross_hz), not with gains derived for the\n"
		   "              vehicle: what the gains' being relative gives\n");
}

static int parse_speeds(const char *s, struct bench_args *a)
{
	char *end;

	a->n_speeds = 0;
	while (*s) {
		double v = strtod(s, &end);

		if (end == s || !(v >= 5.0 && v <= 60.0) || a->n_speeds >= MAX_SPEEDS ||
		    (*end && *end != ','))
			return -EINVAL;
		a->speeds[a->n_speeds++] = v;
		s = *end ? end + 1 : end;
	}
	return a->n_speeds ? 0 : -EINVAL;
}

static int parse_vehicles(const char *s, struct bench_args *a)
{
	char *tok, *save = NULL;

	if (strlen(s) >= sizeof(a->vehicles_buf))
		return -EINVAL;
	snprintf(a->vehicles_buf, sizeof(a->vehicles_buf), "%s", s);
	a->n_vehicles = 0;
	for (tok = strtok_r(a->vehicles_buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
		char *colon = strchr(tok, ':');

		if (a->n_vehicles >= MAX_VEHICLES)
			return -EINVAL;
		if (colon) {
			*colon = '\0';
			if (!colon[1])
				return -EINVAL;
		}
		a->tunings[a->n_vehicles] = colon ? colon + 1 : NULL;
		a->vehicles[a->n_vehicles++] = tok;
	}
	return a->n_vehicles ? 0 : -EINVAL;
}

/* 0 parsed, 1 help or version printed, -EINVAL (message printed). */
static int parse(int argc, char **argv, struct bench_args *a)
{
	static const struct option opts[] = {
		{ "dir", required_argument, NULL, 'd' },
		{ "classes", required_argument, NULL, 'c' },
		{ "speeds", required_argument, NULL, 'k' },
		{ "steps", required_argument, NULL, 'n' },
		{ "seed", required_argument, NULL, 'S' },
		{ "brief", no_argument, NULL, 'b' },
		{ "vehicle", required_argument, NULL, 'v' },
		{ "vehicles", required_argument, NULL, 'V' },
		{ "tuning", required_argument, NULL, 't' },
		{ "absolute-gains", no_argument, NULL, 'A' },
		{ "help", no_argument, NULL, 'h' },
		{ "version", no_argument, NULL, 'W' },
		{ NULL, 0, NULL, 0 },
	};
	int c;

	*a = (struct bench_args){ .dir = "sim/scenarios", .steps = 9, .seed = 1 };
	sim_road_class_mask_parse("BCDE", &a->class_mask);
	parse_speeds("10,20,30,45", a);
	optind = 1;
	while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
		switch (c) {
		case 'd':
			a->dir = optarg;
			break;
		case 'c':
			if (sim_road_class_mask_parse(optarg, &a->class_mask) < 0) {
				fprintf(stderr, "scooter-sim: --classes '%s' must be letters A-H\n",
					optarg);
				return -EINVAL;
			}
			break;
		case 'k':
			if (parse_speeds(optarg, a) < 0) {
				fprintf(stderr,
					"scooter-sim: --speeds '%s': up to %d values "
					"5..60 km/h, comma-separated\n",
					optarg, MAX_SPEEDS);
				return -EINVAL;
			}
			break;
		case 'n':
			if (sim_args_parse_ll("--steps", optarg, 2, SIM_SWEEP_MAX, &a->steps) < 0)
				return -EINVAL;
			break;
		case 'S':
			if (sim_args_parse_ll("--seed", optarg, 0, LLONG_MAX, &a->seed) < 0)
				return -EINVAL;
			break;
		case 'b':
			a->brief = true;
			break;
		case 'v':
			a->vehicle = optarg;
			break;
		case 't':
			a->tuning = optarg;
			break;
		case 'A':
			a->absolute_gains = true;
			break;
		case 'h':
			usage(stdout);
			return 1;
		case 'W':
			sim_args_version(stdout);
			return 1;
		case 'V':
			if (parse_vehicles(optarg, a) < 0) {
				fprintf(stderr,
					"scooter-sim: --vehicles '%s': 1..%d names or files, "
					"comma-separated\n",
					optarg, MAX_VEHICLES);
				return -EINVAL;
			}
			break;
		default:
			return -EINVAL;
		}
	}
	if (optind < argc) {
		fprintf(stderr, "scooter-sim: ride-bench: unexpected '%s'\n", argv[optind]);
		return -EINVAL;
	}
	return 0;
}

static char class_letter(int cls)
{
	return cls < 0 ? '-' : sim_road_class_letter(cls);
}

static void print_cell(const struct sim_bench_cell *c, uint64_t seed)
{
	const struct sim_bench_figs *f;

	printf("\ncell %c %.0f km/h %s (seed %llu)\n%-9s", class_letter(c->cls), c->speed_kph,
	       scen_names[c->scenario], (unsigned long long)seed, "setting");
	for (size_t j = 0; j < c->n; j++)
		printf(" %6.3f", c->u[j]);
	printf("   core\n%-9s", "acc");
	for (size_t j = 0; j <= c->n; j++) {
		f = j < c->n ? &c->fixed[j] : &c->core;
		printf(" %6.3f", f->acc_rms_m_per_s2);
	}
	printf("\n%-9s", "acc_wk");
	for (size_t j = 0; j <= c->n; j++) {
		f = j < c->n ? &c->fixed[j] : &c->core;
		printf(" %6.3f", f->acc_wk_rms_m_per_s2);
	}
	printf("\n%-9s", "grip%");
	for (size_t j = 0; j <= c->n; j++) {
		f = j < c->n ? &c->fixed[j] : &c->core;
		printf(" %6.2f", 100.0 * f->grip_low_frac);
	}
	printf("\n%-9s", "bo");
	for (size_t j = 0; j <= c->n; j++) {
		f = j < c->n ? &c->fixed[j] : &c->core;
		printf(" %6u", f->bottom_outs);
	}
	printf("\nbest fixed: comfort %.3f grip %.3f; core vs them: comfort %+.1f%% grip %+.1f%%\n",
	       c->u[c->best_comfort], c->u[c->best_grip],
	       100.0 * sim_sweep_gain(c->fixed[c->best_comfort].acc_rms_m_per_s2,
				      c->core.acc_rms_m_per_s2),
	       100.0 * sim_sweep_gain(c->fixed[c->best_grip].grip_low_frac, c->core.grip_low_frac));
}

static struct sim_sweep sweep_storage;

/* Load, prepare, build and sweep one cell. Returns 0 or 1 (message printed). */
static int run_cell(const struct bench_args *a, const struct ctl_params *p, int scen, int cls,
		    double kph, uint64_t seed, struct sim_bench_cell *ret)
{
	struct sim_vehicle_params vp;
	struct sim_scenario sc;
	struct sim_err err = { 0 };
	char path[512];
	int rc;

	snprintf(path, sizeof(path), "%s/%s.scn", a->dir, scen_names[scen]);
	rc = sim_scenario_load(path, &sc, &err);
	if (rc < 0) {
		fprintf(stderr, "scooter-sim: %s:%d: %s\n", path, err.line,
			err.msg[0] ? err.msg : strerror(-rc));
		return 1;
	}
	rc = sim_vehicle_params_load(a->vehicle ? a->vehicle : sc.vehicle, &vp, &err);
	if (rc < 0) {
		fprintf(stderr, "scooter-sim: vehicle '%s':%d: %s\n",
			a->vehicle ? a->vehicle : sc.vehicle, err.line, err.msg);
		return 1;
	}
	rc = sim_bench_prepare(&sc, cls, kph, seed, &vp);
	if (rc < 0) {
		fprintf(stderr, "scooter-sim: %s at class %c, %.0f km/h: %s\n", path,
			class_letter(cls), kph, strerror(-rc));
		return 1;
	}
	rc = sim_scenario_build(&sc);
	if (rc == 0)
		rc = sim_sweep_run(&sc, &vp, (size_t)a->steps, p, &sweep_storage);
	sim_scenario_free(&sc);
	if (rc < 0) {
		fprintf(stderr, "scooter-sim: %s: %s\n", path, strerror(-rc));
		return 1;
	}
	sim_bench_cell_from_sweep(&sweep_storage, cls, kph, scen, ret);
	if (!a->brief)
		print_cell(ret, seed);
	return 0;
}

static void print_gain_line(const char *what, double ref_acc, double ref_grip, double acc,
			    double grip)
{
	printf("  %-24s comfort %+6.1f%%  grip %+6.1f%%\n", what,
	       100.0 * sim_sweep_gain(ref_acc, acc), 100.0 * sim_sweep_gain(ref_grip, grip));
}

/* Where the core wins and loses: per class and per scenario, against setting j. */
static void print_breakdown(const struct sim_bench_cell *cells, size_t n, uint32_t mask, size_t j)
{
	double ra, rg, ca, cg;
	char what[32];

	for (int cls = 0; cls < SIM_ROAD_CLASSES; cls++) {
		if (!(mask & (1u << cls)) ||
		    !sim_bench_sums(cells, n, 1u << cls, -1, j, &ra, &rg, &ca, &cg))
			continue;
		snprintf(what, sizeof(what), "class %c", sim_road_class_letter(cls));
		print_gain_line(what, ra, rg, ca, cg);
	}
	for (int s = 0; s < N_SCEN; s++) {
		if (!sim_bench_sums(cells, n, mask, s, j, &ra, &rg, &ca, &cg))
			continue;
		snprintf(what, sizeof(what), "scenario %s", scen_names[s]);
		print_gain_line(what, ra, rg, ca, cg);
	}
}

static uint64_t cell_seed(uint64_t base, int cls, size_t speed_idx, int scen)
{
	return base + 1000u * (uint64_t)(cls + 1) + 100u * speed_idx + 10u * (uint64_t)scen;
}

/* One vehicle's matrix: what the set's lines need of it. */
struct bench_result {
	bool summarised;
	struct sim_bench_summary s, s_wk; /* comfort as acc, and as the Wk-weighted acc */
	uint32_t curb_bo;
	bool have_worst;
	struct sim_bench_worst worst_wk; /* the worst cell in Wk comfort against its own best */
	char worst_what[48];		 /* that cell: class, speed, scenario */
};

/* A cell's label, "class D 17 km/h pothole". */
static void cell_what(const struct sim_bench_cell *c, char *buf, size_t size)
{
	snprintf(buf, size, "class %c %.0f km/h %s", class_letter(c->cls), c->speed_kph,
		 scen_names[c->scenario]);
}

/*
 * The cells with the Wk-weighted acceleration as their comfort figure, summarised, and the
 * worst of them against its own best. Each cell's best comfort setting is chosen again on the
 * Wk figure: the setting with the lowest unweighted acceleration is not always the one with
 * the lowest Wk-weighted one.
 */
static int summarise_wk(const struct sim_bench_cell *cells, size_t n, uint32_t mask,
			struct bench_result *res)
{
	struct sim_bench_cell *wk = calloc(n ? n : 1, sizeof(*wk));
	int rc;

	if (!wk)
		return -ENOMEM;
	for (size_t i = 0; i < n; i++) {
		wk[i] = cells[i];
		sim_bench_cell_wk(&wk[i]);
	}
	rc = sim_bench_summarise(wk, n, mask, &res->s_wk);
	res->have_worst = sim_bench_worst_cell(wk, n, &res->worst_wk) == 0;
	if (res->have_worst)
		cell_what(&wk[res->worst_wk.cell], res->worst_what, sizeof(res->worst_what));
	free(wk);
	return rc;
}

/*
 * The aim for one vehicle: Wk-weighted comfort and grip at least SIM_BENCH_AIM better
 * than the best single setting on classes C-E, no cell below SIM_BENCH_CELL_FLOOR in Wk
 * comfort against its own best, no bottom-out on the curb.
 */
static void print_aim(const struct bench_result *r)
{
	const struct sim_bench_summary *s = &r->s, *w = &r->s_wk;
	bool floor_ok = r->have_worst && !r->worst_wk.n_below_floor;
	bool ok = r->summarised && w->comfort_gain >= SIM_BENCH_AIM &&
		  s->grip_gain >= SIM_BENCH_AIM && floor_ok && !r->curb_bo;

	if (ok) {
		printf("aim met: at least %.0f%% better in Wk comfort and in grip on classes C-E, "
		       "no cell below %+.0f%% against its own best, no bottom-out on the curb\n",
		       100.0 * SIM_BENCH_AIM, 100.0 * SIM_BENCH_CELL_FLOOR);
		return;
	}
	printf("aim NOT met (at least %+.0f%% in Wk comfort and grip, no cell below %+.0f%%, no "
	       "curb bottom-out):\n",
	       100.0 * SIM_BENCH_AIM, 100.0 * SIM_BENCH_CELL_FLOOR);
	if (r->summarised && w->comfort_gain < SIM_BENCH_AIM)
		printf("  Wk comfort short by %.1f points\n",
		       100.0 * (SIM_BENCH_AIM - w->comfort_gain));
	if (s->grip_gain < SIM_BENCH_AIM)
		printf("  grip short by %.1f points\n", 100.0 * (SIM_BENCH_AIM - s->grip_gain));
	if (!floor_ok)
		printf("  %zu cell(s) below %+.0f%% in Wk comfort against their own best (worst "
		       "%+.1f%%, %s)\n",
		       r->worst_wk.n_below_floor, 100.0 * SIM_BENCH_CELL_FLOOR,
		       100.0 * r->worst_wk.comfort_gain, r->have_worst ? r->worst_what : "none");
	if (r->curb_bo)
		printf("  %u bottom-out(s) on the 100 mm curb at 25 km/h\n", r->curb_bo);
	printf("  why: a passive damper set per cell would gain only comfort %+.1f%% grip %+.1f%% "
	       "over the\n"
	       "  single setting, so choosing settings by road class and speed cannot reach the "
	       "aim: the\n"
	       "  gain has to come from the semi-active law within each ride; the core is at "
	       "comfort\n"
	       "  %+.1f%% grip %+.1f%% against that per-cell bound (docs/simulator.md: what limits "
	       "the law)\n",
	       100.0 * s->comfort_gain_passive, 100.0 * s->grip_gain_passive,
	       100.0 * s->comfort_gain_cell, 100.0 * s->grip_gain_cell);
}

/* The matrix for a->vehicle (NULL: the scenarios' own, the core's defaults), printed. */
static int bench_one(const struct bench_args *ap, struct bench_result *res)
{
	const uint32_t ce = (1u << 2) | (1u << 3) | (1u << 4);
	const struct bench_args a = *ap;
	struct sim_bench_cell *cells, curb;
	struct sim_bench_summary s;
	struct sim_vehicle_params vp;
	struct ctl_params p;
	size_t n = 0, max;
	uint64_t t0_us = clock_now_us();
	char line[160];
	int rc = 1;

	*res = (struct bench_result){ 0 };
	ctl_params_default(&p);
	if (a.vehicle) {
		struct sim_err err = { 0 };

		if (sim_vehicle_params_load(a.vehicle, &vp, &err) < 0) {
			fprintf(stderr, "scooter-sim: vehicle '%s':%d: %s\n", a.vehicle, err.line,
				err.msg);
			return 1;
		}
		sim_truth_ctl_params_vehicle(&vp, &p);
	}
	if (a.tuning && sim_tune_read_dropin(a.tuning, &p, line, sizeof(line)) < 0) {
		fprintf(stderr, "scooter-sim: --tuning: %s\n", line);
		return 1;
	}
	if (a.absolute_gains)
		sim_bench_absolute_gains(&p);
	if (ctl_params_check(&p, line, sizeof(line)) < 0) {
		fprintf(stderr, "scooter-sim: %s control parameters: %s\n",
			a.vehicle ? a.vehicle : "default", line);
		return 1;
	}
	max = SIM_ROAD_CLASSES * a.n_speeds * N_SCEN;
	cells = calloc(max, sizeof(*cells));
	if (!cells) {
		fprintf(stderr, "scooter-sim: out of memory\n");
		return 1;
	}
	printf("ride-bench: %s, %lld fixed settings 0..1 (every adjuster of both axles at "
	       "the "
	       "same fraction) and the core (%s), offline; seed base %lld\n",
	       a.vehicle ? a.vehicle : "escooter", a.steps,
	       a.absolute_gains ? "the escooter's absolute gains"
	       : a.tuning	? a.tuning
	       : a.vehicle	? "set up for the vehicle"
				: "ctl_params_default",
	       a.seed);
	if (a.vehicle)
		printf("braking at most %.2f m/s^2: %.0f %% of the %.2f m/s^2 that lifts the rear "
		       "wheel\n",
		       sim_bench_brake_max_m_per_s2(&vp), 100.0 * SIM_BENCH_BRAKE_LIFT_FRAC,
		       sim_vehicle_lift_decel_m_per_s2(&vp));
	for (int cls = 0; cls < SIM_ROAD_CLASSES; cls++) {
		if (!(a.class_mask & (1u << cls)))
			continue;
		for (size_t k = 0; k < a.n_speeds; k++)
			for (int sc = 0; sc < N_SCEN; sc++, n++)
				if (run_cell(&a, &p, sc, cls, a.speeds[k],
					     cell_seed((uint64_t)a.seed, cls, k, sc), &cells[n]))
					goto out;
	}
	/* The bottom-out test of the issue: the curb scenario as it is, flat road, 25 km/h. */
	if (run_cell(&a, &p, 3, -1, CURB_KPH, (uint64_t)a.seed, &curb))
		goto out;
	printf("\nsummary\n");
	if (sim_bench_summarise(cells, n, ce, &s) < 0) {
		printf("no cell of classes C-E in the matrix: no summary (use --classes with C, D "
		       "or E)\n");
		sim_bench_last_line(line, sizeof(line), 0.0, 0.0, curb.core.bottom_outs);
		printf("%s\n", line);
		rc = 0;
		goto out;
	}
	printf("mean normalised score over %zu cells of classes C-E (1 = best in every cell):\n ",
	       s.n_cells);
	for (size_t j = 0; j < s.n; j++)
		printf(" %.3f:%.3f", cells[0].u[j], s.score[j]);
	printf("\nbest single fixed setting: %.3f (%.1f clicks of 20 on every adjuster)\n",
	       cells[0].u[s.best_single], 20.0 * cells[0].u[s.best_single]);
	printf("core against the best single setting (sums over the cells):\n");
	print_breakdown(cells, n, a.class_mask, s.best_single);
	print_gain_line("classes C-E", s.acc_single, s.grip_single, s.acc_core, s.grip_core);
	printf("core against the best fixed setting of each cell (the passive bound):\n");
	print_breakdown(cells, n, a.class_mask, SIM_BENCH_CELL_BEST);
	print_gain_line("classes C-E", s.acc_cell_best, s.grip_cell_best, s.acc_core, s.grip_core);
	printf("curb 100 mm at %.0f km/h: core %u bottom-out(s); fixed:", CURB_KPH,
	       curb.core.bottom_outs);
	for (size_t j = 0; j < curb.n; j++)
		printf(" %.3f:%u", curb.u[j], curb.fixed[j].bottom_outs);
	printf("\nrun time %.1f s for %zu cells x %zu runs\n",
	       (double)(clock_now_us() - t0_us) * 1e-6, n + 1, (size_t)a.steps + 1);
	res->s = s;
	res->curb_bo = curb.core.bottom_outs;
	res->summarised = summarise_wk(cells, n, ce, res) == 0;
	if (res->summarised)
		printf("comfort as ISO 2631 Wk-weighted acceleration: core %+.1f%% against the "
		       "best "
		       "single setting, %+.1f%% against each cell's best\n",
		       100.0 * res->s_wk.comfort_gain, 100.0 * res->s_wk.comfort_gain_cell);
	if (res->have_worst)
		printf("worst cell in Wk comfort against its own best fixed setting: %+.1f%% (%s); "
		       "%zu of %zu cells below %+.0f%%\n",
		       100.0 * res->worst_wk.comfort_gain, res->worst_what,
		       res->worst_wk.n_below_floor, res->worst_wk.n_cells,
		       100.0 * SIM_BENCH_CELL_FLOOR);
	print_aim(res);
	sim_bench_last_line(line, sizeof(line), s.comfort_gain, s.grip_gain, curb.core.bottom_outs);
	printf("%s\n", line);
	rc = 0;
out:
	free(cells);
	return rc;
}

int sim_bench_main(int argc, char **argv)
{
	struct bench_result r[MAX_VEHICLES];
	struct bench_args a;
	double acc_s = 0, acc_c = 0, grip_s = 0, grip_c = 0;
	uint32_t curb_bo = 0;
	char line[160];

	int rc = parse(argc, argv, &a);

	if (rc > 0)
		return 0;
	if (rc < 0) {
		usage(stderr);
		return 2;
	}
	/* minutes of output into a pipe or file: show each cell as it finishes */
	setvbuf(stdout, NULL, _IOLBF, 0);
	if (!a.n_vehicles)
		return bench_one(&a, &r[0]);
	for (size_t v = 0; v < a.n_vehicles; v++) {
		a.vehicle = a.vehicles[v];
		a.tuning = a.tunings[v];
		if (bench_one(&a, &r[v]))
			return 1;
		if (!r[v].summarised) {
			printf("ride-bench: no summary for %s: no set line\n", a.vehicle);
			return 1;
		}
		printf("\n");
	}
	printf("ride-bench per vehicle, classes C-E: the core against the best single fixed "
	       "setting of that vehicle, and against the best fixed setting of each cell "
	       "(hindsight); comfort unweighted (Wk-weighted)\n");
	for (size_t v = 0; v < a.n_vehicles; v++) {
		const struct bench_result *x = &r[v];

		printf("ride-bench %s%s%s: comfort %+.1f%% (Wk %+.1f%%) grip %+.1f%% vs best "
		       "single; "
		       "comfort %+.1f%% (Wk %+.1f%%) grip %+.1f%% vs per-cell best; curb "
		       "bottom-outs %u; worst cell Wk %+.1f%% (%s)\n",
		       a.vehicles[v], a.tunings[v] ? ":" : "", a.tunings[v] ? a.tunings[v] : "",
		       100.0 * x->s.comfort_gain, 100.0 * x->s_wk.comfort_gain,
		       100.0 * x->s.grip_gain, 100.0 * x->s.comfort_gain_cell,
		       100.0 * x->s_wk.comfort_gain_cell, 100.0 * x->s.grip_gain_cell, x->curb_bo,
		       x->have_worst ? 100.0 * x->worst_wk.comfort_gain : 0.0,
		       x->have_worst ? x->worst_what : "no cell");
		acc_s += x->s.acc_single;
		acc_c += x->s.acc_core;
		grip_s += x->s.grip_single;
		grip_c += x->s.grip_core;
		curb_bo += x->curb_bo;
	}
	/* the set: 1 - sum(core) / sum(best single) over every vehicle's cells */
	sim_bench_last_line(line, sizeof(line), sim_sweep_gain(acc_s, acc_c),
			    sim_sweep_gain(grip_s, grip_c), curb_bo);
	printf("%s\n", line);
	return 0;
}
