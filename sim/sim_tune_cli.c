/* SPDX-License-Identifier: MIT */
/*
 * The tune front end: arguments, the configuration and vehicle, the rides on worker threads,
 * the search and the drop-in. The arithmetic is sim_tune.c's and sim_opt.c's; this file loads,
 * runs and prints.
 */
#include "sim/sim_tune_cli.h"

#include <errno.h>
#include <getopt.h>
#include <libconfig.h>
#include <limits.h>
#include <math.h>
#include <pthread.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "map/map.h"
#include "shell/clock.h"
#include "shell/conf_load.h"
#include "sim/sim_args.h"
#include "sim/sim_ctl.h"
#include "sim/sim_offline.h"
#include "sim/sim_road.h"
#include "sim/sim_truth.h"
#include "sim/sim_tune.h"
#include "util/version.h"

#define MAX_THREADS 8

struct tune_args {
	const char *prog;
	const char *conf;    /* -c: the configuration (the core's parameters, the vehicle) */
	const char *vehicle; /* --vehicle: ride this simulator vehicle instead */
	const char *base;    /* --base: what a configuration does not state */
	const char *tuning;  /* --tuning: a drop-in on top of the core's parameters (the start) */
	const char *dir;
	const char *out;
	uint32_t class_mask;
	long long seed, budget, fixed, threads;
};

static void usage(FILE *f, const char *prog)
{
	fprintf(f,
		"usage: %s -c CONF [-o FILE] [--seed N] [--budget N] [--classes ABCDE]\n"
		"       %*s [--fixed N] [--threads N] [--vehicle NAME|FILE] [--base NAME|FILE]\n"
		"       %*s [--tuning FILE] [--dir DIR]\n"
		"Calibrate the semi-active law's relative gains for the configured vehicle in the\n"
		"simulator and write a drop-in with them and their figures (docs/tuning.md).\n"
		"  -c, --config CONF   the configuration and its drop-ins, as suspd reads them: "
		"the\n"
		"                      vehicle ridden and the core's parameters\n"
		"  -o, --output FILE   write the drop-in to FILE (default: stdout)\n"
		"  -s, --seed N        the roads, speeds and halves of the set (default 1)\n"
		"  -b, --budget N      objective evaluations of the search, 8..10000 (default 40;\n"
		"                      one evaluation rides the training half once)\n"
		"      --classes L     ISO 8608 classes of the set, letters of A-E (default "
		"ABCDE)\n"
		"      --fixed N       fixed settings of the reference grid, 2..%d (default 6)\n"
		"  -j, --threads N     rides at once, 1..%d (default 2)\n"
		"      --vehicle V     ride the simulator vehicle V (escooter, naked or a file of\n"
		"                      sim/vehicles/) instead of the one built from CONF; without\n"
		"                      -c the core is set up for V as the ride-bench does\n"
		"      --base V        the simulator vehicle that fills in what CONF does not\n"
		"                      state (default escooter)\n"
		"      --tuning FILE   a drop-in of this tool (gains, the preview's keys) on top\n"
		"                      of the core's parameters: the search starts from it\n"
		"      --dir DIR       the scenario files (default sim/scenarios)\n"
		"  -h, --help          this help\n"
		"      --version       the version\n",
		prog, (int)strlen(prog), "", (int)strlen(prog), "", SIM_TUNE_FIXED_MAX,
		MAX_THREADS);
}

/* Letters of A-E only: the set's roads (ISO 8608 classes F-H are not ridden on scooters). */
static int parse_classes(const char *s, uint32_t *ret)
{
	if (sim_road_class_mask_parse(s, ret) < 0 || (*ret & ~0x1fu))
		return -EINVAL;
	return 0;
}

/* 0 parsed, 1 help or version printed, -EINVAL (message printed). */
static int parse(int argc, char **argv, struct tune_args *a)
{
	static const struct option opts[] = {
		{ "config", required_argument, NULL, 'c' },
		{ "output", required_argument, NULL, 'o' },
		{ "seed", required_argument, NULL, 's' },
		{ "budget", required_argument, NULL, 'b' },
		{ "classes", required_argument, NULL, 'C' },
		{ "fixed", required_argument, NULL, 'f' },
		{ "threads", required_argument, NULL, 'j' },
		{ "vehicle", required_argument, NULL, 'v' },
		{ "base", required_argument, NULL, 'B' },
		{ "tuning", required_argument, NULL, 't' },
		{ "dir", required_argument, NULL, 'd' },
		{ "help", no_argument, NULL, 'h' },
		{ "version", no_argument, NULL, 'V' },
		/* the name in messages: suspctl tune runs this with its own */
		{ "prog", required_argument, NULL, 'P' },
		{ NULL, 0, NULL, 0 },
	};
	int c;

	*a = (struct tune_args){ .prog = a->prog,
				 .base = "escooter",
				 .dir = "sim/scenarios",
				 .seed = 1,
				 .budget = 40,
				 .fixed = 6,
				 .threads = 2,
				 .class_mask = 0x1f };
	optind = 1;
	opterr = 0;
	while ((c = getopt_long(argc, argv, ":c:o:s:b:j:h", opts, NULL)) != -1) {
		switch (c) {
		case 'c':
			a->conf = optarg;
			break;
		case 'o':
			a->out = optarg;
			break;
		case 's':
			if (sim_args_parse_ll("--seed", optarg, 0, LLONG_MAX, &a->seed) < 0)
				return -EINVAL;
			break;
		case 'b':
			if (sim_args_parse_ll("--budget", optarg, 8, 10000, &a->budget) < 0)
				return -EINVAL;
			break;
		case 'C':
			if (parse_classes(optarg, &a->class_mask) < 0) {
				fprintf(stderr, "%s: --classes '%s' must be letters of A-E\n",
					a->prog, optarg);
				return -EINVAL;
			}
			break;
		case 'f':
			if (sim_args_parse_ll("--fixed", optarg, 2, SIM_TUNE_FIXED_MAX, &a->fixed) <
			    0)
				return -EINVAL;
			break;
		case 'j':
			if (sim_args_parse_ll("--threads", optarg, 1, MAX_THREADS, &a->threads) < 0)
				return -EINVAL;
			break;
		case 'v':
			a->vehicle = optarg;
			break;
		case 'B':
			a->base = optarg;
			break;
		case 't':
			a->tuning = optarg;
			break;
		case 'd':
			a->dir = optarg;
			break;
		case 'P':
			a->prog = optarg;
			break;
		case 'h':
			usage(stdout, a->prog);
			return 1;
		case 'V':
			/* the program's name, not the command's: "scooter-sim 0.1.0" */
			printf("%.*s %s\n", (int)strcspn(a->prog, " "), a->prog, version_string());
			return 1;
		case ':':
			fprintf(stderr, "%s: %s needs a value\n", a->prog, argv[optind - 1]);
			return -EINVAL;
		default:
			fprintf(stderr, "%s: unknown option '%s'\n", a->prog, argv[optind - 1]);
			return -EINVAL;
		}
	}
	if (optind < argc) {
		fprintf(stderr, "%s: unexpected '%s'\n", a->prog, argv[optind]);
		return -EINVAL;
	}
	if (!a->conf && !a->vehicle) {
		fprintf(stderr, "%s: no configuration: give -c CONF (or --vehicle V)\n", a->prog);
		return -EINVAL;
	}
	return 0;
}

/* Everything the rides need, shared by the worker threads. */
struct tune {
	const struct tune_args *a;
	struct sim_vehicle_params vp;
	struct ctl_params base; /* the core as configured */
	struct sim_tune_knob knobs[SIM_OPT_MAX];
	size_t n_knobs;
	struct sim_tune_cell cells[SIM_TUNE_MAX_CELLS];
	struct sim_scenario sc[SIM_TUNE_MAX_CELLS];
	size_t n_cells, j_single;
	uint64_t t0_us;
	/* the current batch */
	const struct ctl_params *p; /* the core of this batch (NULL: the fixed grid) */
	bool train_only;
	pthread_mutex_t lock;
	size_t next; /* next job */
	int rc;	     /* first error of the batch */
	unsigned int evals;
	double f_best;
};

/* Jobs of a batch: the fixed grid (cell k, setting j: k * n_fixed + j) or the core on cell k. */
static size_t n_jobs(const struct tune *t)
{
	return t->p ? t->n_cells : t->n_cells * (size_t)t->a->fixed;
}

static int run_job(struct tune *t, size_t job, struct sim_ctl *ctl)
{
	struct sim_offline_opts o;
	struct sim_metrics m;
	struct sim_tune_cell *c;
	size_t k = t->p ? job : job / (size_t)t->a->fixed;
	int rc;

	c = &t->cells[k];
	if (t->p && t->train_only && !c->train)
		return 0;
	if (!t->p) {
		size_t j = job % (size_t)t->a->fixed;

		sim_offline_opts_fixed(&o, (double)j / (double)(t->a->fixed - 1));
		rc = sim_offline_run(&t->sc[k], &t->vp, &o, &m);
		if (rc == 0)
			sim_bench_figs_of(&m, &c->fixed[j]);
		return rc;
	}
	rc = sim_ctl_init(ctl, t->p, t->sc[k].seed);
	if (rc < 0)
		return rc;
	sim_ctl_opts(ctl, &o);
	rc = sim_offline_run(&t->sc[k], &t->vp, &o, &m);
	if (rc == 0)
		sim_bench_figs_of(&m, &c->core);
	return rc;
}

static void *worker(void *arg)
{
	struct tune *t = arg;
	struct sim_ctl *ctl = malloc(sizeof(*ctl));

	for (;;) {
		size_t job;
		int rc;

		pthread_mutex_lock(&t->lock);
		if (!ctl && t->rc == 0)
			t->rc = -ENOMEM;
		job = t->next++;
		if (t->rc < 0 || job >= n_jobs(t)) {
			pthread_mutex_unlock(&t->lock);
			break;
		}
		pthread_mutex_unlock(&t->lock);
		rc = run_job(t, job, ctl);
		if (rc < 0) {
			pthread_mutex_lock(&t->lock);
			if (t->rc == 0)
				t->rc = rc;
			pthread_mutex_unlock(&t->lock);
		}
	}
	free(ctl);
	return NULL;
}

/* Ride one batch on the threads: the fixed grid (p NULL) or the core p. */
static int batch(struct tune *t, const struct ctl_params *p, bool train_only)
{
	pthread_t th[MAX_THREADS];
	long long n = t->a->threads, started = 0;

	t->p = p;
	t->train_only = train_only;
	t->next = 0;
	t->rc = 0;
	for (; started < n; started++)
		if (pthread_create(&th[started], NULL, worker, t) != 0)
			break;
	if (started == 0)
		worker(t);
	for (long long i = 0; i < started; i++)
		pthread_join(th[i], NULL);
	return t->rc;
}

static double elapsed_s(const struct tune *t)
{
	return (double)(clock_now_us() - t->t0_us) * 1e-6;
}

static int objective(void *ctx, const double *x, double *ret_f)
{
	struct tune *t = ctx;
	struct ctl_params p;
	char msg[160];
	int rc;

	sim_tune_apply(&t->base, t->knobs, t->n_knobs, x, &p);
	if (ctl_params_check(&p, msg, sizeof(msg)) < 0) {
		*ret_f = HUGE_VAL; /* a corner the core refuses: never the best */
		return 0;
	}
	rc = batch(t, &p, true);
	if (rc < 0)
		return rc;
	*ret_f = sim_tune_objective(t->cells, t->n_cells, t->j_single);
	t->evals++;
	return 0;
}

static void progress(void *ctx, const struct sim_opt_result *r)
{
	struct tune *t = ctx;

	/* a few lines: every tenth iteration and the first */
	if (r->iters % 10 == 0)
		fprintf(stderr,
			"%s: iteration %u, %u evaluations, objective %.4f (start %.4f), "
			"%.0f s\n",
			t->a->prog, r->iters, r->evals, r->f, r->f0, elapsed_s(t));
}

/* The configuration (-c) or the vehicle alone (--vehicle): t->vp, t->base, t->knobs. */
static int setup(struct tune *t)
{
	static struct conf conf;
	static struct map map;
	static struct conf_errors errs;
	const struct tune_args *a = t->a;
	struct sim_vehicle_params base;
	struct sim_err err = { 0 };
	char msg[256];
	int n;

	if (sim_vehicle_params_load(a->vehicle ? a->vehicle : a->base, &base, &err) < 0) {
		fprintf(stderr, "%s: vehicle '%s':%d: %s\n", a->prog,
			a->vehicle ? a->vehicle : a->base, err.line,
			err.msg[0] ? err.msg : "cannot read");
		return -EINVAL;
	}
	if (a->conf) {
		memset(&errs, 0, sizeof(errs));
		if (conf_load_all(a->conf, NULL, &conf, &map, &errs) < 0) {
			fprintf(stderr, "%s", errs.text);
			fprintf(stderr, "%s: %s: the configuration has %u error%s\n", a->prog,
				a->conf, errs.count, errs.count == 1 ? "" : "s");
			return -EINVAL;
		}
		map_free(&map);
		t->base = conf.ctl;
		if (a->vehicle)
			t->vp = base;
		else if (sim_tune_vehicle_of_conf(&conf, &base, &t->vp, msg, sizeof(msg)) < 0) {
			fprintf(stderr, "%s: %s: %s\n", a->prog, a->conf, msg);
			return -EINVAL;
		}
	} else {
		t->vp = base;
		ctl_params_default(&t->base);
		sim_truth_ctl_params_vehicle(&t->vp, &t->base);
	}
	if (a->tuning && sim_tune_read_dropin(a->tuning, &t->base, msg, sizeof(msg)) < 0) {
		fprintf(stderr, "%s: --tuning: %s\n", a->prog, msg);
		return -EINVAL;
	}
	if (ctl_params_check(&t->base, msg, sizeof(msg)) < 0) {
		fprintf(stderr, "%s: the control parameters: %s\n", a->prog, msg);
		return -EINVAL;
	}
	n = sim_tune_knobs(&t->base, t->knobs, msg, sizeof(msg));
	if (n < 0) {
		fprintf(stderr, "%s: %s: %s\n", a->prog, a->conf ? a->conf : a->vehicle, msg);
		return -EINVAL;
	}
	if (n == 0) {
		fprintf(stderr, "%s: no axle has a law with a gain to tune (law none or add)\n",
			a->prog);
		return -EINVAL;
	}
	t->n_knobs = (size_t)n;
	return 0;
}

/* Load, prepare and build every cell's scenario. */
static int build_cells(struct tune *t)
{
	const struct tune_args *a = t->a;
	int n = sim_tune_design((uint64_t)a->seed, a->class_mask, t->cells);

	if (n < 0)
		return n;
	for (int k = 0; k < n; k++) {
		struct sim_tune_cell *c = &t->cells[k];
		struct sim_err err = { 0 };
		char path[512];
		int rc;

		c->n_fixed = (size_t)a->fixed;
		snprintf(path, sizeof(path), "%s/%s.scn", a->dir, sim_tune_scen_names[c->scenario]);
		rc = sim_scenario_load(path, &t->sc[k], &err);
		if (rc < 0) {
			fprintf(stderr, "%s: %s:%d: %s\n", a->prog, path, err.line,
				err.msg[0] ? err.msg : strerror(-rc));
			return rc;
		}
		rc = sim_bench_prepare(&t->sc[k], c->cls, c->speed_kph, c->seed, &t->vp);
		if (rc == 0)
			rc = sim_scenario_build(&t->sc[k]);
		t->n_cells = (size_t)k + 1;
		if (rc < 0) {
			fprintf(stderr, "%s: %s at %.0f km/h: %s\n", a->prog, path, c->speed_kph,
				strerror(-rc));
			return rc;
		}
	}
	return 0;
}

static const char *const axle_names[SIM_AXLES] = { "front", "rear" };

static void print_figs(FILE *f, const char *what, const struct sim_tune_figs *x)
{
	fprintf(f,
		"#   %-24s comfort Wk %+6.1f%% (unweighted %+6.1f%%) grip %+6.1f%% vs best single;"
		" Wk %+6.1f%% (%+6.1f%%) grip %+6.1f%% vs per-ride best; bottom-outs %u (single "
		"%u)\n",
		what, 100.0 * x->wk_gain_single, 100.0 * x->acc_gain_single,
		100.0 * x->grip_gain_single, 100.0 * x->wk_gain_cell, 100.0 * x->acc_gain_cell,
		100.0 * x->grip_gain_cell, x->bottom_outs, x->bottom_outs_single);
}

struct report {
	struct sim_tune_figs start_train, start_held, train, held;
	struct sim_opt_result r;
	uint32_t curb_bo, curb_bo_start;
	double run_s;
};

static void write_dropin(FILE *f, const struct tune *t, const struct report *rep)
{
	const struct tune_args *a = t->a;
	size_t n_train = rep->train.n_cells, n_held = rep->held.n_cells;

	fprintf(f, "# suspd drop-in written by %s %s (docs/tuning.md): the law's relative gains\n",
		a->prog, version_string());
	fprintf(f, "# calibrated in the simulator for %s%s%s.\n",
		a->vehicle ? "the simulator vehicle " : "the vehicle of ",
		a->vehicle ? a->vehicle : a->conf,
		a->vehicle || !a->base ? "" : " (what it does not state from escooter)");
	fprintf(f,
		"# Set: seed %lld, ISO 8608 classes %s%s%s%s%s x random/bump/pothole/curb/braking "
		"at 10-45 km/h:\n#   %zu training rides (searched), %zu held-out (reported "
		"only); the 100 mm curb at 25 km/h as a constraint.\n",
		a->seed, a->class_mask & 1 ? "A" : "", a->class_mask & 2 ? "B" : "",
		a->class_mask & 4 ? "C" : "", a->class_mask & 8 ? "D" : "",
		a->class_mask & 16 ? "E" : "", n_train, n_held);
	fprintf(f,
		"# Objective %.1f x Wk comfort + %.1f x grip (time below 33 %% static tyre force), "
		"each against the per-ride best, + %.3f x bottom-out depth (mm per ride) beyond "
		"the best single setting's; curb bottom-outs a constraint.\n",
		SIM_TUNE_W_COMFORT, SIM_TUNE_W_GRIP, SIM_TUNE_P_DEPTH);
	fprintf(f,
		"# Search: bounded Nelder-Mead, %u of %lld evaluations (%s), objective %.4f -> "
		"%.4f; run time %.0f s on %lld thread%s.\n",
		rep->r.evals, a->budget, rep->r.converged ? "converged" : "budget spent", rep->r.f0,
		rep->r.f, rep->run_s, a->threads, a->threads == 1 ? "" : "s");
	fprintf(f,
		"# Best single fixed setting (chosen on the training rides): %.3f of every "
		"adjuster's range.\n",
		(double)t->j_single / (double)(a->fixed - 1));
	fprintf(f, "# Figures (gain = 1 - sum(core) / sum(reference); positive is better):\n");
	print_figs(f, "train, tuned", &rep->train);
	print_figs(f, "held-out, tuned", &rep->held);
	print_figs(f, "train, as configured", &rep->start_train);
	print_figs(f, "held-out, as configured", &rep->start_held);
	fprintf(f, "#   curb 100 mm at 25 km/h: %u bottom-out(s) tuned, %u as configured\n",
		rep->curb_bo, rep->curb_bo_start);
	fprintf(f, "vehicle = {\n");
	for (int i = 0; i < SIM_AXLES; i++) {
		bool any = false;

		for (size_t k = 0; k < t->n_knobs; k++) {
			if (t->knobs[k].axle != i)
				continue;
			if (!any)
				fprintf(f, "\t%s = {\n", axle_names[i]);
			any = true;
			fprintf(f, "\t\t%s = %.4f;  # was %.4f, searched %g..%g\n",
				sim_tune_gain_key(t->knobs[k].gain), rep->r.x[k], t->knobs[k].x0,
				t->knobs[k].lo, t->knobs[k].hi);
		}
		/* the preview is not searched, but the pitch ratio needs it: the drop-in says
		 * what it was tuned with */
		if (i == SIM_REAR && t->base.preview_window_us) {
			if (!any)
				fprintf(f, "\t%s = {\n", axle_names[i]);
			any = true;
			fprintf(f,
				"\t\tpreview_window_ms = %g;  # as configured, not searched\n"
				"\t\tpreview_lead_ms = %g;\n\t\tpreview_span_ms = %g;\n",
				t->base.preview_window_us / 1000.0,
				t->base.preview_lead_us / 1000.0, t->base.preview_span_us / 1000.0);
		}
		if (any)
			fprintf(f, "\t};\n");
	}
	fprintf(f, "};\n");
}

/* The core p on every ride: the figures of both halves and the curb's bottom-outs. */
static int measure(struct tune *t, const struct ctl_params *p, struct sim_tune_figs *train,
		   struct sim_tune_figs *held, uint32_t *curb_bo)
{
	int rc = batch(t, p, false);

	if (rc < 0)
		return rc;
	sim_tune_figures(t->cells, t->n_cells, true, t->j_single, train);
	sim_tune_figures(t->cells, t->n_cells, false, t->j_single, held);
	*curb_bo = t->cells[t->n_cells - 1].core.bottom_outs;
	return 0;
}

/* The drop-in goes to a temporary file beside -o FILE, renamed over it when complete: a
 * failed or interrupted run leaves FILE as it was, and a folder that cannot take the file is
 * found before the rides. */
struct output {
	char tmp[CONF_PATH_MAX + 16];
	FILE *f;
};

static int output_open(const struct tune_args *a, struct output *o)
{
	int fd;

	o->f = stdout;
	o->tmp[0] = '\0';
	if (!a->out)
		return 0;
	if ((size_t)snprintf(o->tmp, sizeof(o->tmp), "%s.XXXXXX", a->out) >= sizeof(o->tmp)) {
		fprintf(stderr, "%s: %s: the name is too long\n", a->prog, a->out);
		return -ENAMETOOLONG;
	}
	fd = mkstemp(o->tmp);
	if (fd < 0 || !(o->f = fdopen(fd, "w"))) {
		int rc = -errno;

		if (fd >= 0) {
			close(fd);
			unlink(o->tmp);
		}
		fprintf(stderr, "%s: %s: cannot write: %s\n", a->prog, a->out, strerror(-rc));
		o->tmp[0] = '\0';
		return rc;
	}
	return 0;
}

/* Finish (ok) or drop the output. Returns 0 or -errno (message printed). */
static int output_close(const struct tune_args *a, struct output *o, bool ok)
{
	int rc = 0;

	if (!o->tmp[0])
		return fflush(stdout) == 0 ? 0 : -errno;
	if (fflush(o->f) != 0 || fsync(fileno(o->f)) != 0)
		rc = -errno;
	if (fclose(o->f) != 0 && rc == 0)
		rc = -errno;
	if (ok && rc == 0 && rename(o->tmp, a->out) != 0)
		rc = -errno;
	if (!ok || rc < 0)
		unlink(o->tmp);
	if (ok && rc < 0)
		fprintf(stderr, "%s: %s: %s\n", a->prog, a->out, strerror(-rc));
	return rc;
}

static int tune_run(struct tune *t, FILE *out)
{
	const struct tune_args *a = t->a;
	static struct report rep;
	struct sim_opt_problem pr = { .n = t->n_knobs, .budget = (unsigned int)a->budget };
	struct ctl_params best;
	int rc;

	fprintf(stderr, "%s: %zu rides (%zu to train), %zu gains, grid of %lld fixed settings\n",
		a->prog, t->n_cells, (t->n_cells - 1) / 2, t->n_knobs, a->fixed);
	rc = batch(t, NULL, false);
	if (rc < 0)
		return rc;
	t->j_single = sim_tune_best_single(t->cells, t->n_cells);
	rc = measure(t, &t->base, &rep.start_train, &rep.start_held, &rep.curb_bo_start);
	if (rc < 0)
		return rc;
	fprintf(stderr,
		"%s: fixed grid and the configured gains ridden in %.0f s; best single setting "
		"%.3f; as configured: held-out comfort Wk %+.1f%% grip %+.1f%%\n",
		a->prog, elapsed_s(t), (double)t->j_single / (double)(a->fixed - 1),
		100.0 * rep.start_held.wk_gain_single, 100.0 * rep.start_held.grip_gain_single);
	for (size_t k = 0; k < t->n_knobs; k++) {
		pr.lo[k] = t->knobs[k].lo;
		pr.hi[k] = t->knobs[k].hi;
		pr.x0[k] = t->knobs[k].x0;
	}
	rc = sim_opt_minimise(&pr, objective, t, progress, t, &rep.r);
	if (rc < 0)
		return rc;
	sim_tune_apply(&t->base, t->knobs, t->n_knobs, rep.r.x, &best);
	rc = measure(t, &best, &rep.train, &rep.held, &rep.curb_bo);
	if (rc < 0)
		return rc;
	rep.run_s = elapsed_s(t);
	fprintf(stderr,
		"%s: done in %.0f s, %u evaluations: held-out comfort Wk %+.1f%% grip %+.1f%% vs "
		"best single, Wk %+.1f%% vs per-ride best\n",
		a->prog, rep.run_s, rep.r.evals, 100.0 * rep.held.wk_gain_single,
		100.0 * rep.held.grip_gain_single, 100.0 * rep.held.wk_gain_cell);
	write_dropin(out, t, &rep);
	return ferror(out) ? -EIO : 0;
}

int sim_tune_main(int argc, char **argv, const char *prog)
{
	static struct tune t;
	struct tune_args a = { .prog = prog };
	struct output out;
	int rc;

	rc = parse(argc, argv, &a);
	if (rc != 0) {
		if (rc < 0)
			fprintf(stderr, "%s: usage: %s -c CONF [OPTIONS]; see '%s --help'\n",
				a.prog, a.prog, a.prog);
		return rc < 0 ? 2 : 0;
	}
	memset(&t, 0, sizeof(t));
	t.a = &a;
	t.t0_us = clock_now_us();
	pthread_mutex_init(&t.lock, NULL);
	rc = setup(&t);
	if (rc == 0)
		rc = output_open(&a, &out);
	if (rc == 0) {
		rc = build_cells(&t);
		if (rc == 0) {
			rc = tune_run(&t, out.f);
			if (rc < 0)
				fprintf(stderr, "%s: the calibration stopped: %s\n", a.prog,
					strerror(-rc));
		}
		if (output_close(&a, &out, rc == 0) < 0)
			rc = -EIO;
	}
	for (size_t k = 0; k < t.n_cells; k++)
		sim_scenario_free(&t.sc[k]);
	pthread_mutex_destroy(&t.lock);
	return rc == 0 ? 0 : 1;
}

/*
 * The keys a tuning may hold in vehicle.AXLE, each with its upper bound (the lower is 0): the
 * axle's relative gains, and the preview's keys of docs/configuration.md (the rear's window,
 * lead and span in ms, the front's pitch ratio), which are the core's, not the axle's.
 */
static const struct {
	const char *name;
	int axle; /* -1: either */
	double hi;
	enum {
		TK_AXLE,
		TK_CORE,
		TK_CORE_MS
	} kind;	    /* a double of the axle, of the core, ms -> µs */
	size_t off; /* in struct ctl_axle_params, or struct ctl_params */
} tuned_keys[] = {
	{ "sky_damping_ratio", -1, 20.0, TK_AXLE,
	  offsetof(struct ctl_axle_params, sky_damping_ratio) },
	{ "ground_damping_ratio", -1, 20.0, TK_AXLE,
	  offsetof(struct ctl_axle_params, ground_damping_ratio) },
	{ "mix_cross_frac", -1, 1.0, TK_AXLE, offsetof(struct ctl_axle_params, mix_cross_frac) },
	{ "sky_vrel_rms_ratio", -1, 10.0, TK_AXLE,
	  offsetof(struct ctl_axle_params, sky_vrel_rms_ratio) },
	{ "preview_pitch_ratio", SIM_FRONT, 2.0, TK_CORE,
	  offsetof(struct ctl_params, preview_pitch_ratio) },
	{ "preview_window_ms", SIM_REAR, 100.0, TK_CORE_MS,
	  offsetof(struct ctl_params, preview_window_us) },
	{ "preview_lead_ms", SIM_REAR, 200.0, TK_CORE_MS,
	  offsetof(struct ctl_params, preview_lead_us) },
	{ "preview_span_ms", SIM_REAR, 1000.0, TK_CORE_MS,
	  offsetof(struct ctl_params, preview_span_us) },
};

/* One group vehicle.AXLE (i) of a tuning into q (a copy; the caller keeps it only on success). */
static int read_axle(const char *path, config_setting_t *g, struct ctl_params *q, int i, char *msg,
		     size_t msg_len)
{
	for (int k = 0; g && k < config_setting_length(g); k++) {
		config_setting_t *s = config_setting_get_elem(g, (unsigned int)k);
		const char *name = config_setting_name(s);
		int type = config_setting_type(s);
		size_t j = 0, n = sizeof(tuned_keys) / sizeof(tuned_keys[0]);
		double v;

		while (j < n && !(name && strcmp(name, tuned_keys[j].name) == 0 &&
				  (tuned_keys[j].axle < 0 || tuned_keys[j].axle == i)))
			j++;
		if (j == n) {
			snprintf(msg, msg_len, "%s:%u: '%s' is not a tuned gain", path,
				 config_setting_source_line(s), name ? name : "?");
			return -EINVAL;
		}
		if (type != CONFIG_TYPE_FLOAT && type != CONFIG_TYPE_INT) {
			snprintf(msg, msg_len, "%s:%u: %s must be a number", path,
				 config_setting_source_line(s), name);
			return -EINVAL;
		}
		v = type == CONFIG_TYPE_INT ? (double)config_setting_get_int(s)
					    : config_setting_get_float(s);
		if (!(v >= 0.0 && v <= tuned_keys[j].hi)) {
			snprintf(msg, msg_len, "%s:%u: %s = %g is outside 0..%g", path,
				 config_setting_source_line(s), name, v, tuned_keys[j].hi);
			return -EINVAL;
		}
		char *at = tuned_keys[j].kind == TK_AXLE ? (char *)&q->axle[i] : (char *)q;
		at += tuned_keys[j].off;
		if (tuned_keys[j].kind == TK_CORE_MS) {
			uint32_t us = (uint32_t)lround(v * 1000.0);

			memcpy(at, &us, sizeof(us));
		} else {
			memcpy(at, &v, sizeof(v));
		}
	}
	return 0;
}

int sim_tune_read_dropin(const char *path, struct ctl_params *p, char *msg, size_t msg_len)
{
	static const char *const groups[SIM_AXLES] = { "vehicle.front", "vehicle.rear" };
	struct ctl_params q = *p;
	config_setting_t *root, *veh;
	config_t cfg;
	int rc = 0;

	config_init(&cfg);
	if (config_read_file(&cfg, path) != CONFIG_TRUE) {
		if (config_error_type(&cfg) == CONFIG_ERR_FILE_IO)
			snprintf(msg, msg_len, "%s: cannot read the tuning", path);
		else
			snprintf(msg, msg_len, "%s:%d: %s", path, config_error_line(&cfg),
				 config_error_text(&cfg));
		config_destroy(&cfg);
		return -EINVAL;
	}
	root = config_root_setting(&cfg);
	veh = config_setting_get_member(root, "vehicle");
	for (int k = 0; k < config_setting_length(root) && rc == 0; k++) {
		config_setting_t *s = config_setting_get_elem(root, (unsigned int)k);

		if (s != veh) {
			snprintf(msg, msg_len,
				 "%s:%u: '%s': a tuning holds the vehicle group alone", path,
				 config_setting_source_line(s), config_setting_name(s));
			rc = -EINVAL;
		}
	}
	for (int k = 0; veh && k < config_setting_length(veh) && rc == 0; k++) {
		config_setting_t *s = config_setting_get_elem(veh, (unsigned int)k);
		const char *name = config_setting_name(s);

		if (!name || (strcmp(name, "front") != 0 && strcmp(name, "rear") != 0)) {
			snprintf(msg, msg_len,
				 "%s:%u: vehicle.%s: a tuning has front and rear only", path,
				 config_setting_source_line(s), name ? name : "?");
			rc = -EINVAL;
		}
	}
	for (int i = 0; i < SIM_AXLES && rc == 0; i++)
		rc = read_axle(path, config_lookup(&cfg, groups[i]), &q, i, msg, msg_len);
	config_destroy(&cfg);
	if (rc < 0)
		return rc;
	ctl_params_resolve(&q);
	*p = q;
	return 0;
}
