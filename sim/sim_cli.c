/* SPDX-License-Identifier: MIT */
/*
 * scooter-sim front end: argument parsing, loading, running and printing. The only module of
 * the simulator that writes to stdout/stderr on its own.
 */
#include "sim/sim_cli.h"

#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/ctl.h"
#include "dbc/dbc.h"
#include "sim/sim_args.h"
#include "sim/sim_bench_cli.h"
#include "sim/sim_tune_cli.h"
#include "sim/sim_bus.h"
#include "sim/sim_kv.h"
#include "sim/sim_ctl.h"
#include "sim/sim_offline.h"
#include "sim/sim_road.h"
#include "sim/sim_scenario.h"
#include "sim/sim_log.h"
#include "sim/sim_sweep.h"
#include "sim/sim_truth.h"
#include "sim/sim_validate.h"
#include "sim/sim_vehicle.h"

struct cli_args {
	const char *scenario, *vehicle, *trace, *iface, *dbc, *candump;
	double fixed, speed_kph, realtime;
	long steps;
	long long cmd_delay_ms;
	int cls;
	long long seed;
	bool use_ctl, noiseless;
};

/* The top-level help: the commands, each with its own --help. */
static void usage(FILE *f)
{
	fprintf(f, "usage: scooter-sim COMMAND [OPTIONS]   (scooter-sim COMMAND --help for its "
		   "options)\n"
		   "commands:\n"
		   "  validate    the simulator's own checks against the physics' worked numbers\n"
		   "  offline     ride a scenario offline, the dampers fixed or set by the core\n"
		   "  bus         ride in real time on a CAN interface against suspd\n"
		   "  sweep       every fixed setting and the core on one scenario\n"
		   "  truth       the advisory (sag, preload) against the simulator's truth\n"
		   "  ride-bench  the ride-quality benchmark: the core against fixed settings\n"
		   "  tune        calibrate the law's relative gains\n"
		   "\n"
		   "options:\n"
		   "  -h, --help     this help\n"
		   "      --version  the version\n");
}

static void usage_offline(FILE *f)
{
	fprintf(f, "usage: scooter-sim offline --scenario FILE [--fixed U | --ctl]\n"
		   "                          [--vehicle escooter|naked|FILE] [--speed KPH]\n"
		   "                          [--class A-H] [--seed N] [--trace FILE]\n"
		   "                          [--candump FILE [--dbc FILE] [--iface NAME]]\n"
		   "  --fixed U   passive run, every adjuster at fraction U of its range (0..1,\n"
		   "              default 0.5)\n"
		   "  --ctl       the control core with ctl_params_default() sets the dampers\n"
		   "  --cmd-delay MS  with --ctl: the dampers get each command MS ms late\n"
		   "              (0..5000; a loaded bus, to reproduce offline)\n"
		   "  --candump FILE  passive: the frames the vehicle would send on the bus, as\n"
		   "              candump -L lines on simulated time (no daemon commands them)\n");
}

static void usage_bus(FILE *f)
{
	fprintf(f,
		"usage: scooter-sim bus --scenario FILE [--iface vcan0] [--dbc FILE]\n"
		"                      [--realtime X] [--fixed U] [--vehicle ...] [--speed KPH]\n"
		"                      [--class A-H] [--seed N] [--noiseless]\n"
		"  ride in real time on a CAN interface against suspd: send the vehicle's\n"
		"  frames, apply its damper commands (U until the first)\n"
		"  --noiseless sensors without noise: only the DBC's resolution (a smooth road\n"
		"              then reads constant, as a high-resolution sensor would)\n"
		"  --realtime X  run X times faster than real time (default 1)\n");
}

static void usage_sweep(FILE *f)
{
	fprintf(f, "usage: scooter-sim sweep --scenario FILE [--steps N] [--vehicle ...] [--speed "
		   "KPH]\n"
		   "                        [--class A-H] [--seed N]\n"
		   "  every fixed setting 0..1 in N steps (default 9) and the core: a table and\n"
		   "  the core's gains against the best fixed setting\n");
}

/* The help of command cmd (offline, bus or sweep). */
static void usage_cmd(FILE *f, const char *cmd)
{
	if (strcmp(cmd, "bus") == 0)
		usage_bus(f);
	else if (strcmp(cmd, "sweep") == 0)
		usage_sweep(f);
	else
		usage_offline(f);
}

/* True, after printing, when args (after the program's or a command's name) are only --help
 * or --version. */
static bool help_or_version(int argc, char **argv, void (*help)(FILE *))
{
	if (argc != 2)
		return false;
	if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
		help(stdout);
		return true;
	}
	if (strcmp(argv[1], "--version") == 0) {
		sim_args_version(stdout);
		return true;
	}
	return false;
}

static void usage_validate(FILE *f)
{
	fprintf(f, "usage: scooter-sim validate\n"
		   "  the simulator's own checks against the physics' worked numbers; exit 1 when\n"
		   "  one fails\n");
}

/* 0 parsed, 1 help or version printed, -EINVAL (message printed). argv[0] is the command. */
static int parse_args(int argc, char **argv, struct cli_args *a)
{
	static const struct option opts[] = {
		{ "scenario", required_argument, NULL, 's' },
		{ "fixed", required_argument, NULL, 'f' },
		{ "ctl", no_argument, NULL, 'c' },
		{ "vehicle", required_argument, NULL, 'v' },
		{ "speed", required_argument, NULL, 'k' },
		{ "class", required_argument, NULL, 'C' },
		{ "seed", required_argument, NULL, 'S' },
		{ "trace", required_argument, NULL, 't' },
		{ "iface", required_argument, NULL, 'i' },
		{ "dbc", required_argument, NULL, 'd' },
		{ "realtime", required_argument, NULL, 'r' },
		{ "steps", required_argument, NULL, 'n' },
		{ "cmd-delay", required_argument, NULL, 'D' },
		{ "candump", required_argument, NULL, 'L' },
		{ "noiseless", no_argument, NULL, 'N' },
		{ "help", no_argument, NULL, 'h' },
		{ "version", no_argument, NULL, 'V' },
		{ NULL, 0, NULL, 0 },
	};
	long long ll;
	char *end;
	int c;

	memset(a, 0, sizeof(*a));
	a->fixed = 0.5;
	a->cls = -1;
	a->iface = "vcan0";
	a->dbc = "dbc/suspension.dbc";
	a->realtime = 1.0;
	a->steps = 9;
	a->seed = -1;
	optind = 1;
	while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
		switch (c) {
		case 's':
			a->scenario = optarg;
			break;
		case 'f':
			a->fixed = strtod(optarg, &end);
			if (*end || !(a->fixed >= 0.0 && a->fixed <= 1.0)) {
				fprintf(stderr, "scooter-sim: --fixed '%s' must be 0..1\n", optarg);
				return -EINVAL;
			}
			break;
		case 'c':
			a->use_ctl = true;
			break;
		case 'N':
			a->noiseless = true;
			break;
		case 'v':
			a->vehicle = optarg;
			break;
		case 'k':
			a->speed_kph = strtod(optarg, &end);
			if (*end || !(a->speed_kph >= 1.0 && a->speed_kph <= 200.0)) {
				fprintf(stderr, "scooter-sim: --speed '%s' must be 1..200 km/h\n",
					optarg);
				return -EINVAL;
			}
			break;
		case 'C':
			a->cls = strlen(optarg) == 1 ? sim_road_class_parse(optarg[0]) : -1;
			if (a->cls < 0) {
				fprintf(stderr, "scooter-sim: --class '%s' must be A-H\n", optarg);
				return -EINVAL;
			}
			break;
		case 'S':
			if (sim_args_parse_ll("--seed", optarg, 0, LLONG_MAX, &a->seed) < 0)
				return -EINVAL;
			break;
		case 't':
			a->trace = optarg;
			break;
		case 'L':
			a->candump = optarg;
			break;
		case 'i':
			a->iface = optarg;
			break;
		case 'd':
			a->dbc = optarg;
			break;
		case 'n':
			if (sim_args_parse_ll("--steps", optarg, 2, SIM_SWEEP_MAX, &ll) < 0)
				return -EINVAL;
			a->steps = (long)ll;
			break;
		case 'D':
			if (sim_args_parse_ll("--cmd-delay", optarg, 0, 5000, &a->cmd_delay_ms) < 0)
				return -EINVAL;
			break;
		case 'r':
			a->realtime = strtod(optarg, &end);
			if (*end || !(a->realtime >= 0.1 && a->realtime <= 100.0)) {
				fprintf(stderr, "scooter-sim: --realtime '%s' must be 0.1..100\n",
					optarg);
				return -EINVAL;
			}
			break;
		case 'h':
			usage_cmd(stdout, argv[0]);
			return 1;
		case 'V':
			sim_args_version(stdout);
			return 1;
		default:
			return -EINVAL;
		}
	}
	if (!a->scenario) {
		fprintf(stderr, "scooter-sim: --scenario is required\n");
		return -EINVAL;
	}
	if (a->candump && a->use_ctl) {
		fprintf(stderr, "scooter-sim: --candump is a passive run: not with --ctl\n");
		return -EINVAL;
	}
	return 0;
}

/* One core per process run; big, so not on the stack. */
static struct sim_ctl ctl_storage;
static struct sim_ctl *const ctl = &ctl_storage;

static int run_ctl(const struct sim_scenario *sc, const struct sim_vehicle_params *vp,
		   const struct sim_offline_opts *base, uint64_t cmd_delay_us,
		   struct sim_metrics *m)
{
	struct sim_offline_opts o;
	struct ctl_params p;
	char msg[160];
	int rc;

	ctl_params_default(&p);
	rc = ctl_params_check(&p, msg, sizeof(msg));
	if (rc < 0) {
		fprintf(stderr, "scooter-sim: default control parameters: %s\n", msg);
		return rc;
	}
	rc = sim_ctl_init(ctl, &p, sc->seed);
	if (rc < 0) {
		fprintf(stderr, "scooter-sim: ctl_init: %s\n", strerror(-rc));
		return rc;
	}
	rc = sim_ctl_set_cmd_delay(ctl, cmd_delay_us);
	if (rc < 0)
		return rc;
	sim_ctl_opts(ctl, &o);
	o.trace = base->trace;
	o.trace_every = base->trace_every;
	rc = sim_offline_run(sc, vp, &o, m);
	if (rc < 0)
		fprintf(stderr, "scooter-sim: run failed: %s\n", strerror(-rc));
	return rc;
}

static void print_ctl_stats(const struct sim_ctl_stats *st)
{
	static const char *const reasons[12] = {
		"failsafe", "bottom_out", "anti_dive", "top_out", "rough",    "speed_map",
		"law",	    "temp_comp",  "auto",      "clipped", "no_speed", "mode_held"
	};
	double total = 0.0;

	for (int i = 0; i < 5; i++)
		total += (double)st->fs_us[i];
	if (total <= 0.0)
		total = 1.0;
	printf("ctl.steps %u\nctl.commands %u\n", st->steps, st->cmds);
	for (unsigned int i = 0; i < 5; i++)
		if (st->fs_us[i])
			printf("ctl.fs.%s %.1f %%\n", ctl_fs_state_name(i),
			       100.0 * (double)st->fs_us[i] / total);
	for (int b = 0; b < 12; b++)
		if (st->reason_us[b])
			printf("ctl.reason.%s %.1f %%\n", reasons[b],
			       100.0 * (double)st->reason_us[b] / total);
	printf("ctl.faults_seen 0x%x\n", st->fault_union);
	if (st->class_us)
		printf("ctl.road_class_exact %.1f %%\nctl.road_class_within_one %.1f %%\n",
		       100.0 * (double)st->class_exact_us / (double)st->class_us,
		       100.0 * (double)st->class_near_us / (double)st->class_us);
	if (st->last_road_class < SIM_ROAD_CLASSES)
		printf("ctl.road_class %c\n", sim_road_class_letter(st->last_road_class));
	else
		printf("ctl.road_class -\n");
}

/* Scenario (with the overrides) and vehicle, road built. Returns 0 or 1 (message printed). */
static int load(const struct cli_args *a, struct sim_scenario *sc, struct sim_vehicle_params *vp)
{
	struct sim_err err = { 0 };
	int rc;

	rc = sim_scenario_load(a->scenario, sc, &err);
	if (rc < 0) {
		fprintf(stderr, "scooter-sim: %s:%d: %s\n", a->scenario, err.line, err.msg);
		return 1;
	}
	if (a->seed >= 0) {
		sc->seed = (uint64_t)a->seed;
		for (size_t i = 0; i < sc->road.n; i++)
			sc->road.seg[i].seed = sc->seed + i;
	}
	if (a->cls >= 0)
		sim_scenario_set_class(sc, a->cls);
	if (a->speed_kph > 0.0 && sim_scenario_set_speed(sc, a->speed_kph) < 0) {
		fprintf(stderr, "scooter-sim: --speed %g does not fit the braking events\n",
			a->speed_kph);
		return 1;
	}
	rc = sim_vehicle_params_load(a->vehicle ? a->vehicle : sc->vehicle, vp, &err);
	if (rc < 0) {
		fprintf(stderr, "scooter-sim: vehicle '%s':%d: %s\n",
			a->vehicle ? a->vehicle : sc->vehicle, err.line, err.msg);
		return 1;
	}
	rc = sim_scenario_build(sc);
	if (rc < 0) {
		fprintf(stderr, "scooter-sim: building the road: %s\n", strerror(-rc));
		return 1;
	}
	return 0;
}

/* The passive run with the vehicle's frames written to a->candump. */
static int run_candump(const struct cli_args *a, const struct sim_scenario *sc,
		       const struct sim_vehicle_params *vp, const struct sim_offline_opts *o,
		       struct sim_metrics *m)
{
	struct sim_log_opts lo = { .iface = a->iface, .seed = sc->seed };
	struct sim_err err = { 0 };
	struct dbc_db *db;
	int rc;

	if (sim_cli_load_dbc("scooter-sim", a->dbc, &db) < 0)
		return -EINVAL;
	lo.out = fopen(a->candump, "w");
	if (!lo.out) {
		rc = -errno;
		fprintf(stderr, "scooter-sim: '%s': %s\n", a->candump, strerror(-rc));
		dbc_free(db);
		return rc;
	}
	rc = sim_log_run(sc, vp, db, o, &lo, m, &err);
	if (fclose(lo.out) != 0 && rc == 0)
		rc = -EIO;
	if (rc < 0 && err.msg[0])
		fprintf(stderr, "scooter-sim: %s\n", err.msg);
	dbc_free(db);
	return rc;
}

static int run_offline(const struct cli_args *a)
{
	struct sim_vehicle_params vp;
	struct sim_offline_opts o;
	struct sim_scenario sc;
	struct sim_metrics m;
	FILE *trace = NULL;
	int rc;

	if (load(a, &sc, &vp))
		return 1;
	sim_offline_opts_fixed(&o, a->fixed);
	if (a->trace) {
		trace = fopen(a->trace, "w");
		if (!trace) {
			fprintf(stderr, "scooter-sim: '%s': %s\n", a->trace, strerror(errno));
			rc = -errno;
			goto out_road;
		}
		o.trace = trace;
		o.trace_every = 10;
	}
	if (a->use_ctl) {
		rc = run_ctl(&sc, &vp, &o, (uint64_t)a->cmd_delay_ms * 1000, &m);
		if (rc < 0)
			goto out_trace;
		printf("scenario %s\nvehicle %s\ncontrol suspd core (ctl_params_default)\n",
		       a->scenario, vp.name);
		print_ctl_stats(&ctl->stats);
	} else {
		rc = a->candump ? run_candump(a, &sc, &vp, &o, &m)
				: sim_offline_run(&sc, &vp, &o, &m);
		if (rc < 0) {
			fprintf(stderr, "scooter-sim: run failed: %s\n", strerror(-rc));
			goto out_trace;
		}
		printf("scenario %s\nvehicle %s\ncontrol fixed %.3f\n", a->scenario, vp.name,
		       a->fixed);
	}
	sim_metrics_print(stdout, &m);
out_trace:
	if (trace)
		fclose(trace);
out_road:
	sim_scenario_free(&sc);
	return rc < 0 ? 1 : 0;
}

int sim_cli_load_dbc(const char *prog, const char *path, struct dbc_db **ret)
{
	struct dbc_report rep;
	char *text;
	int rc;

	rc = sim_kv_read_file(path, &text);
	if (rc < 0) {
		fprintf(stderr, "%s: '%s': %s\n", prog, path, strerror(-rc));
		return rc;
	}
	rc = dbc_parse(text, strlen(text), NULL, ret, &rep);
	if (rc < 0)
		fprintf(stderr, "%s: %s:%u:%u: %s\n", prog, path, rep.error.line, rep.error.column,
			rep.error.text);
	dbc_report_free(&rep);
	free(text);
	return rc;
}

static int run_bus(const struct cli_args *a)
{
	struct sim_bus_opts o = { .iface = a->iface,
				  .realtime_factor = a->realtime,
				  .initial = a->fixed,
				  .noiseless = a->noiseless };
	struct sim_vehicle_params vp;
	struct sim_scenario sc;
	struct sim_bus_stats st;
	struct sim_metrics m;
	struct sim_err err = { 0 };
	struct dbc_db *db;
	int rc;

	if (sim_cli_load_dbc("scooter-sim", a->dbc, &db) < 0)
		return 1;
	if (load(a, &sc, &vp)) {
		dbc_free(db);
		return 1;
	}
	o.seed = sc.seed;
	rc = sim_bus_run(&sc, &vp, db, &o, &m, &st, &err);
	if (rc < 0 && rc != -EINTR) {
		fprintf(stderr, "scooter-sim: bus: %s\n", err.msg[0] ? err.msg : strerror(-rc));
		goto out;
	}
	printf("scenario %s\nvehicle %s\ncontrol suspd over %s%s\n", a->scenario, vp.name, a->iface,
	       rc == -EINTR ? " (interrupted)" : "");
	printf("bus.tx_frames %llu\nbus.tx_drops %llu\nbus.rx_frames %llu\n",
	       (unsigned long long)st.tx_frames, (unsigned long long)st.tx_drops,
	       (unsigned long long)st.rx_frames);
	printf("bus.commands_ok %u\nbus.commands_bad %u\nbus.first_command %.3f s\n", st.cmd_ok,
	       st.cmd_bad, (double)st.first_cmd_us / 1e6);
	printf("bus.late_max %.3f ms\n", (double)st.late_max_us / 1e3);
	if (rc == 0)
		sim_metrics_print(stdout, &m);
out:
	sim_scenario_free(&sc);
	dbc_free(db);
	return rc < 0 && rc != -EINTR ? 1 : 0;
}

static void sweep_row(const char *what, const struct sim_metrics *m)
{
	printf("%-8s %8.3f %8.3f %7.3f %7.2f %7.2f %7.2f %4u %6.1f %6.1f\n", what,
	       m->acc_rms_m_per_s2, m->acc_wk_rms_m_per_s2, m->vel_rms_norm,
	       100.0 * m->grip_low_any_frac, 100.0 * m->liftoff_frac[SIM_FRONT],
	       100.0 * m->liftoff_frac[SIM_REAR],
	       m->bottom_outs[SIM_FRONT] + m->bottom_outs[SIM_REAR], m->max_travel_pct[SIM_FRONT],
	       m->max_travel_pct[SIM_REAR]);
}

static struct sim_sweep sweep_storage;

static int run_sweep(const struct cli_args *a)
{
	struct sim_sweep *w = &sweep_storage;
	struct sim_vehicle_params vp;
	struct sim_scenario sc;
	struct ctl_params p;
	char what[16];
	int rc;

	if (load(a, &sc, &vp))
		return 1;
	ctl_params_default(&p);
	rc = sim_sweep_run(&sc, &vp, (size_t)a->steps, &p, w);
	sim_scenario_free(&sc);
	if (rc < 0) {
		fprintf(stderr, "scooter-sim: sweep: %s\n", strerror(-rc));
		return 1;
	}
	printf("scenario %s\nvehicle %s\n", a->scenario, vp.name);
	printf("%-8s %8s %8s %7s %7s %7s %7s %4s %6s %6s\n", "setting", "acc_rms", "acc_wk",
	       "v_norm", "grip%", "liftF%", "liftR%", "bo", "trvF%", "trvR%");
	for (size_t i = 0; i < w->n; i++) {
		snprintf(what, sizeof(what), "%.3f", w->u[i]);
		sweep_row(what, &w->fixed[i]);
	}
	sweep_row("core", &w->core);
	printf("best fixed for comfort %.3f, for grip %.3f\n", w->u[w->best_comfort],
	       w->u[w->best_grip]);
	printf("sweep: comfort %+.1f%% grip %+.1f%% vs best fixed setting of this cell\n",
	       100.0 * w->comfort_gain, 100.0 * w->grip_gain);
	return 0;
}

int sim_cli_main(int argc, char **argv)
{
	struct cli_args a;
	int rc;

	if (help_or_version(argc, argv, usage))
		return 0;
	if (argc >= 2 && strcmp(argv[1], "validate") == 0) {
		if (help_or_version(argc - 1, argv + 1, usage_validate))
			return 0;
		if (argc != 2) {
			usage_validate(stderr);
			return 2;
		}
		int bad = sim_validate_print(stdout);

		if (bad < 0) {
			fprintf(stderr, "scooter-sim: validate: %s\n", strerror(-bad));
			return 1;
		}
		printf("validate: %s\n", bad ? "FAILED" : "all checks passed");
		return bad ? 1 : 0;
	}
	if (argc >= 2 && strcmp(argv[1], "truth") == 0)
		return sim_truth_main(argc - 1, argv + 1, stdout, stderr);
	if (argc >= 2 && strcmp(argv[1], "ride-bench") == 0)
		return sim_bench_main(argc - 1, argv + 1);
	if (argc >= 2 && strcmp(argv[1], "tune") == 0)
		return sim_tune_main(argc - 1, argv + 1, "scooter-sim tune");
	if (argc < 2 || (strcmp(argv[1], "offline") != 0 && strcmp(argv[1], "bus") != 0 &&
			 strcmp(argv[1], "sweep") != 0)) {
		if (argc >= 2)
			fprintf(stderr, "scooter-sim: unknown command '%s'\n", argv[1]);
		usage(stderr);
		return 2;
	}
	rc = parse_args(argc - 1, argv + 1, &a);
	if (rc > 0)
		return 0;
	if (rc < 0) {
		usage_cmd(stderr, argv[1]);
		return 2;
	}
	if (strcmp(argv[1], "sweep") == 0)
		return run_sweep(&a);
	return strcmp(argv[1], "bus") == 0 ? run_bus(&a) : run_offline(&a);
}
