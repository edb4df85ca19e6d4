/* SPDX-License-Identifier: MIT */
/*
 * suspctl replay: a candump -L ride log through the daemon's receive -> core -> send path,
 * offline. The configuration and DBC are loaded as suspd loads them; each frame goes through
 * shell/bind (bind_rx_find, bind_rx_apply with its E2E check) at its log time as the receive
 * time; the control core steps when suspd would step it (on a stroke frame, on the command
 * tick, on a deadline the core asks for between ticks); the frames suspd would send are built
 * with bind_build_* and printed as candump -L lines on the log's time base; the advisory is fed
 * from the conditioned output as suspd feeds it, and its report ends the output.
 *
 * The schedule below mirrors daemon/shell/suspd.c (suspd_on_can, suspd_step, suspd_feed_adv,
 * suspd_send_periodic, suspd_arm_deadline, suspd_on_tick, suspd_loop), which keeps it static
 * there: keep the two in step until that schedule moves into a shared module. What replay does
 * not model: the bus state (error frames are counted, the core always sees CTL_BUS_OK), kernel
 * drops, transmit drops, SIGHUP. The advisory starts fresh, or from the daemon's state file with
 * --state; --save-state writes the state file suspd would write on exit.
 *
 * Deterministic: time comes only from the log (no clock is read), nothing depends on
 * addresses, so the same log and configuration give byte-identical output.
 */
#include "tools/suspctl.h"

#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "core/adv.h"
#include "core/ctl.h"
#include "core/statefile.h"
#include "shell/bind.h"
#include "shell/conf.h"
#include "tools/dbc_tool.h"
#include "tools/suspctl_internal.h"

#define RP_BASE_US	     1000000ull /* monotonic time given to the log's first frame */
#define RP_DEADLINE_SLACK_US 500u	/* suspd: a deadline this close to the tick waits for it */
#define RP_IFNAME_MAX	     32
#define RP_LINE_MAX	     512

struct rp_counters {
	uint64_t lines;
	uint64_t frames;       /* data, remote and error frames read */
	uint64_t rx_frames;    /* applied, as suspd counts rx_frames */
	uint64_t rx_ignored;   /* unbound id, remote, FD on classic, wrong length */
	uint64_t error_frames; /* counted only: the bus state is not modelled */
	uint64_t rx_overflow;
	uint64_t steps;
	uint64_t tx[CONF_FRAME_COUNT];
	uint64_t backwards; /* lines whose time went backwards (held at the last time) */
	uint64_t other_if;  /* frames of another interface than the first frame's: skipped */
};

struct rp {
	struct suspctl_ctx *c;
	const char *log_name;
	bool print_frames, all_frames;

	struct conf conf;
	struct bind bind;
	struct ctl_state ctl;
	struct ctl_inputs in;
	struct ctl_output out;
	bool have_out;
	bool brake_on;
	struct adv_state adv;
	bool adv_on;
	struct statefile_data saved; /* what --state loaded (the bases), zero otherwise */

	bool started;
	uint64_t log0_us; /* log time of the first frame */
	uint64_t last_us; /* monotonic time of the latest frame */
	uint64_t period_us, next_tick_us, deadline_armed_us;
	uint64_t next_status_us, next_counters_us, next_advice_us;
	bool in_wake, wake_stroke;
	uint64_t wake_us;
	uint32_t wake_frames;
	char ifname[RP_IFNAME_MAX];
	struct rp_counters cnt;
};

/* ---- sending: what suspd_send would put on the bus, as a candump -L line ------------------- */

static void rp_emit(struct rp *r, enum conf_frame kind, uint64_t now, const uint8_t *data, int len)
{
	const struct dbc_message *m = r->bind.tx[kind].msg;
	uint64_t t = r->log0_us + (now - RP_BASE_US);
	FILE *f = r->c->out;

	if (!m || len < 0)
		return;
	r->cnt.tx[kind]++;
	if (!r->print_frames || (kind != CONF_FRAME_COMMAND && !r->all_frames))
		return;
	fprintf(f, "(%010" PRIu64 ".%06" PRIu64 ") %s %0*" PRIX32 "#%s", t / 1000000u, t % 1000000u,
		r->ifname, m->extended ? 8 : 3, m->id, m->fd ? "#0" : "");
	for (int i = 0; i < len; i++)
		fprintf(f, "%02X", data[i]);
	fputc('\n', f);
}

/* suspd_service */
static void rp_service(struct rp *r, const struct bind_svc *svc, uint64_t now)
{
	static struct adv_report rep;
	uint8_t data[DBC_MAX_FRAME_BYTES];
	enum sag_proc_resp resp = SAG_RESP_BAD_REQUEST;
	unsigned int n = 1;

	if (r->adv_on && svc->cmd <= SAG_REQ_STATUS)
		resp = adv_service_request(&r->adv, now, (enum sag_proc_req)svc->cmd);
	if (r->adv_on)
		adv_report(&r->adv, &rep);
	if (resp == SAG_RESP_DONE)
		n = r->bind.n_axles;
	for (unsigned int axle = 0; axle < n; axle++)
		rp_emit(r, CONF_FRAME_SERVICE, now, data,
			bind_build_service(&r->bind, (uint8_t)resp, svc->seq,
					   r->adv_on ? &rep : NULL, axle, data));
}

/* suspd_feed_adv */
static void rp_feed_adv(struct rp *r, uint64_t now)
{
	struct adv_sample s = { .t_us = now };

	if (!r->adv_on)
		return;
	for (int i = 0; i < ADV_AXLES && i < r->out.n_axles; i++) {
		s.travel_mm[i] = r->out.axle[i].travel_mm;
		s.velocity_mm_per_s[i] = r->out.axle[i].wheel_vel_mm_s;
		s.valid[i] = r->out.axle[i].valid;
		s.oil_c[i] = r->out.axle[i].oil_temp_c;
	}
	s.speed_kph = r->out.speed_valid ? r->out.speed_kph : 0.0;
	s.brake = r->brake_on;
	s.decel_m_per_s2 = -r->out.accel_m_s2;
	if (adv_feed(&r->adv, &s)) {
		struct bind_svc svc = { .seen = true, .cmd = SAG_REQ_STATUS, .seq = 0 };

		rp_service(r, &svc, now);
	}
}

/* suspd_send_periodic */
static void rp_send_periodic(struct rp *r, uint64_t now)
{
	struct bind *b = &r->bind;
	uint8_t data[DBC_MAX_FRAME_BYTES];
	struct bind_counters cnt;

	if (b->tx[CONF_FRAME_STATUS].msg && b->tx[CONF_FRAME_STATUS].cycle_us &&
	    now >= r->next_status_us) {
		r->next_status_us = now + b->tx[CONF_FRAME_STATUS].cycle_us;
		rp_emit(r, CONF_FRAME_STATUS, now, data, bind_build_status(b, &r->out, data));
	}
	if (b->tx[CONF_FRAME_COUNTERS].msg && b->tx[CONF_FRAME_COUNTERS].cycle_us &&
	    now >= r->next_counters_us) {
		r->next_counters_us = now + b->tx[CONF_FRAME_COUNTERS].cycle_us;
		cnt = (struct bind_counters){
			.rx_frames = r->cnt.rx_frames,
			.rx_ignored = r->cnt.rx_ignored,
			.mode_switches = r->out.mode_switches,
		};
		rp_emit(r, CONF_FRAME_COUNTERS, now, data, bind_build_counters(b, &cnt, data));
	}
	if (b->tx[CONF_FRAME_ADVICE].msg && b->tx[CONF_FRAME_ADVICE].cycle_us &&
	    now >= r->next_advice_us) {
		static struct adv_report rep;

		r->next_advice_us = now + b->tx[CONF_FRAME_ADVICE].cycle_us;
		if (r->adv_on)
			adv_report(&r->adv, &rep);
		rp_emit(r, CONF_FRAME_ADVICE, now, data,
			bind_build_advice(b, &r->out, r->adv_on ? &rep : NULL, data));
	}
}

/* suspd_arm_deadline. A timerfd armed in the past fires at once: here one microsecond after
 * the step that armed it, so time still moves forward. */
static void rp_arm_deadline(struct rp *r, uint64_t now)
{
	uint64_t t = r->out.next_deadline_us;

	if (!t || t == r->deadline_armed_us || t + RP_DEADLINE_SLACK_US >= r->next_tick_us)
		return;
	r->deadline_armed_us = t > now ? t : now + 1;
}

/* suspd_step (the bus is always CTL_BUS_OK here) */
static void rp_step(struct rp *r, uint64_t now)
{
	uint8_t data[DBC_MAX_FRAME_BYTES];

	if (r->in.n_brake)
		r->brake_on = r->in.brake[r->in.n_brake - 1].value > 0.5;
	r->in.bus_state = CTL_BUS_OK;
	if (ctl_step(&r->ctl, &r->in, now, &r->out) < 0)
		return;
	ctl_inputs_clear(&r->in);
	r->have_out = true;
	r->cnt.steps++;
	if (r->out.cmd_due)
		rp_emit(r, CONF_FRAME_COMMAND, now, data,
			bind_build_command(&r->bind, &r->out, data));
	rp_send_periodic(r, now);
	rp_feed_adv(r, now);
	rp_arm_deadline(r, now);
}

/* The timers (the absolute command tick, the one-shot deadline) that expire before `until`
 * (or at it, when inclusive), in time order; the deadline first on a tie. */
static void rp_run_timers(struct rp *r, uint64_t until, bool inclusive)
{
	for (;;) {
		bool deadline = r->deadline_armed_us && r->deadline_armed_us <= r->next_tick_us;
		uint64_t t = deadline ? r->deadline_armed_us : r->next_tick_us;

		if (t > until || (t == until && !inclusive))
			return;
		if (deadline) {
			r->deadline_armed_us = 0;
		} else {
			while (r->next_tick_us <= t)
				r->next_tick_us += r->period_us;
		}
		rp_step(r, t);
	}
}

/* The end of one epoll wake in suspd_loop: a stroke frame steps at once, then the timers that
 * expired at the same time. */
static void rp_end_wake(struct rp *r)
{
	if (!r->in_wake)
		return;
	if (r->wake_stroke)
		rp_step(r, r->wake_us);
	rp_run_timers(r, r->wake_us, true);
	r->in_wake = false;
	r->wake_stroke = false;
	r->wake_frames = 0;
}

/* One received frame at monotonic time t: suspd_on_can's checks, then bind_rx_apply. Frames
 * with the same time share a wake, up to the rx_budget suspd drains per wake. */
static void rp_frame(struct rp *r, const struct dbc_tool_frame *fr, uint64_t t)
{
	struct bind_svc svc = { .seen = false };
	struct bind_rx_msg *rm;
	uint32_t overflow = 0;

	if (r->in_wake && (t != r->wake_us || r->wake_frames >= r->conf.rx_budget))
		rp_end_wake(r);
	if (!r->in_wake) {
		rp_run_timers(r, t, false);
		r->in_wake = true;
		r->wake_us = t;
	}
	r->wake_frames++;
	r->cnt.frames++;
	if (fr->error_frame) {
		r->cnt.error_frames++;
		return;
	}
	rm = bind_rx_find(&r->bind, fr->id, fr->extended);
	if (!rm || fr->remote || (fr->fd && !rm->msg->fd) ||
	    bind_rx_apply(rm, fr->data, fr->len, t, &r->in, &svc, &overflow) < 0) {
		r->cnt.rx_ignored++;
		return;
	}
	r->cnt.rx_frames++;
	r->cnt.rx_overflow += overflow;
	r->wake_stroke |= rm->has_stroke;
	if (svc.seen)
		rp_service(r, &svc, t);
}

/* "SECONDS.FRACTION" of a candump -L line to microseconds (digits beyond the sixth dropped). */
static int rp_parse_time(const char *ts, size_t n, uint64_t *ret_us)
{
	uint64_t sec = 0, frac = 0;
	size_t i = 0, nf = 0;

	for (; i < n && ts[i] >= '0' && ts[i] <= '9'; i++) {
		if (i >= 12)
			return -EINVAL;
		sec = sec * 10u + (uint64_t)(ts[i] - '0');
	}
	if (i == 0 || i >= n || ts[i] != '.')
		return -EINVAL;
	for (i++; i < n && ts[i] >= '0' && ts[i] <= '9'; i++, nf++)
		if (nf < 6)
			frac = frac * 10u + (uint64_t)(ts[i] - '0');
	if (i != n || nf == 0)
		return -EINVAL;
	for (; nf < 6; nf++)
		frac *= 10u;
	*ret_us = sec * 1000000u + frac;
	return 0;
}

__attribute__((format(printf, 3, 4))) static int rp_log_error(struct rp *r, uint64_t lineno,
							      const char *fmt, ...)
{
	va_list ap;

	fprintf(r->c->err, "suspctl: replay: %s:%" PRIu64 ": ", r->log_name, lineno);
	va_start(ap, fmt);
	vfprintf(r->c->err, fmt, ap);
	va_end(ap);
	fputc('\n', r->c->err);
	return 1;
}

/* The interface name of a candump -L line (the word after the time). */
static void rp_ifname_of(const char *line, size_t n, const char **ret_p, size_t *ret_len)
{
	const char *p = memchr(line, ')', n), *end = line + n, *q;

	*ret_p = line;
	*ret_len = 0;
	if (!p)
		return;
	for (p++; p < end && *p == ' '; p++)
		;
	for (q = p; q < end && *q != ' '; q++)
		;
	*ret_p = p;
	*ret_len = (size_t)(q - p);
}

/* One line of the log: 0, or 1 after printing what is wrong with it. */
static int rp_line(struct rp *r, const char *line, size_t n, uint64_t lineno)
{
	struct dbc_tool_frame fr;
	const char *ifname;
	uint64_t log_us, t;
	size_t k, iflen;

	while (n && (line[n - 1] == '\n' || line[n - 1] == '\r'))
		n--;
	for (k = 0; k < n && (line[k] == ' ' || line[k] == '\t'); k++)
		;
	if (k == n || line[k] == '#') /* blank, or a comment (our own report lines) */
		return 0;
	if (n > RP_LINE_MAX || dbc_tool_parse_candump(line, n, &fr) < 0)
		return rp_log_error(r, lineno, "not a candump -L frame: '%.*s'",
				    (int)(n < 80 ? n : 80), line);
	if (rp_parse_time(fr.ts, fr.ts_len, &log_us) < 0)
		return rp_log_error(r, lineno, "bad time '(%.*s)': want (SECONDS.MICROSECONDS)",
				    (int)(fr.ts_len < 40 ? fr.ts_len : 40), fr.ts);
	rp_ifname_of(line, n, &ifname, &iflen);
	if (!r->started) {
		r->started = true;
		r->log0_us = log_us;
		r->last_us = RP_BASE_US;
		r->next_tick_us = RP_BASE_US + r->period_us;
		snprintf(r->ifname, sizeof(r->ifname), "%.*s", (int)iflen, ifname);
	} else if (iflen != strlen(r->ifname) || memcmp(ifname, r->ifname, iflen) != 0) {
		/* suspd listens on one interface: the first frame's (candump -L any logs) */
		r->cnt.other_if++;
		return 0;
	}
	if (log_us < r->log0_us || log_us - r->log0_us < r->last_us - RP_BASE_US) {
		r->cnt.backwards++;
		t = r->last_us;
	} else {
		t = RP_BASE_US + (log_us - r->log0_us);
	}
	r->last_us = t;
	rp_frame(r, &fr, t);
	return 0;
}

/* ---- the report ----------------------------------------------------------------------------- */

static const char *const rp_frame_key[CONF_FRAME_COUNT] = {
	[CONF_FRAME_COMMAND] = "command",   [CONF_FRAME_STATUS] = "status",
	[CONF_FRAME_COUNTERS] = "counters", [CONF_FRAME_ADVICE] = "advice",
	[CONF_FRAME_SERVICE] = "service",
};

static const char *rp_axle_name(unsigned int i)
{
	return i ? "rear" : "front";
}

static double rp_duration_s(const struct rp *r)
{
	return r->started ? (double)(r->last_us - RP_BASE_US) / 1e6 : 0.0;
}

/* adv_* text into a buffer that grows to what the text needs; NULL on allocation failure. */
static char *rp_text(const struct adv_report *rep,
		     size_t (*fn)(const struct adv_report *, char *, size_t))
{
	size_t need = fn(rep, NULL, 0) + 1;
	char *buf = malloc(need);

	if (buf)
		fn(rep, buf, need);
	return buf;
}

static void rp_print_text(struct rp *r, const struct adv_report *rep)
{
	FILE *f = r->c->out;
	const struct ctl_output *o = &r->out;
	char *text = rp_text(rep, adv_report_text), *status = rp_text(rep, adv_status_text);
	const char *p;

	fprintf(f,
		"# replay %s: %" PRIu64 " lines, %" PRIu64 " frames over %.3f s: %" PRIu64
		" applied, %" PRIu64 " ignored, %" PRIu64 " error frames (bus state not "
		"modelled)\n",
		r->log_name, r->cnt.lines, r->cnt.frames, rp_duration_s(r), r->cnt.rx_frames,
		r->cnt.rx_ignored, r->cnt.error_frames);
	fprintf(f, "# %" PRIu64 " core steps; sent", r->cnt.steps);
	for (int i = 0; i < CONF_FRAME_COUNT; i++)
		fprintf(f, "%s %" PRIu64 " %s", i ? "," : "", r->cnt.tx[i], rp_frame_key[i]);
	fprintf(f,
		"; %" PRIu64 " lines back in time (held), %" PRIu64 " samples overflowed, %" PRIu64
		" frames of other interfaces than '%s' skipped\n",
		r->cnt.backwards, r->cnt.rx_overflow, r->cnt.other_if, r->ifname);
	if (r->have_out)
		fprintf(f,
			"# last step: mode %u (selected %u), fail-safe %s, reason 0x%04" PRIx32
			", faults 0x%05" PRIx32 ", %.1f m ridden\n",
			o->mode, o->mode_sel, ctl_fs_state_name(o->fs_state), o->reason, o->fault,
			o->distance_m);
	if (!r->adv_on) {
		fputs("# advisory disabled: its parameters do not check\n", f);
		goto out;
	}
	fprintf(f, "# advisory: %s\n", status ? status : "?");
	for (p = text ? text : ""; *p;) {
		size_t len = strcspn(p, "\n");

		fprintf(f, "# %.*s\n", (int)len, p);
		p += len + (p[len] == '\n');
	}
out:
	free(text);
	free(status);
}

static void rp_json_estimate(FILE *f, const char *key, const struct sag_estimate *e, bool last)
{
	fprintf(f, "\"%s\":{", key);
	suspctl_json_bool(f, "valid", e->valid, false);
	suspctl_json_num(f, "sag_mm", e->valid ? e->sag_m * 1e3 : NAN, false);
	suspctl_json_num(f, "spread_mm", e->valid ? e->spread_m * 1e3 : NAN, false);
	suspctl_json_num(f, "hysteresis_mm", e->valid ? e->hysteresis_m * 1e3 : NAN, false);
	suspctl_json_num(f, "n", (double)e->n, false);
	suspctl_json_num(f, "confidence", e->confidence, true);
	fprintf(f, "}%s", last ? "" : ",");
}

static void rp_json_advice(FILE *f, const struct sag_advice *a)
{
	struct suspctl_adj_disp d = suspctl_adj_disp(a->adj_unit);
	char key[40];

	fputs("\"advice\":{", f);
	suspctl_json_num(f, "sag_mm", a->sag_m * 1e3, false);
	suspctl_json_num(f, "sag_pct", a->sag_pct, false);
	suspctl_json_num(f, "target_mid_pct", a->target_pct, false);
	suspctl_json_str(f, "verdict", sag_verdict_name(a->verdict), false);
	suspctl_json_num(f, "verdict_code", (double)a->verdict, false);
	suspctl_json_num(f, "load_n", a->load_n, false);
	suspctl_json_num(f, "mass_kg", a->mass_kg, false);
	suspctl_json_num(f, "wheel_rate_n_per_mm", a->wheel_rate_n_per_m / 1e3, false);
	suspctl_json_num(f, "f_n_hz", a->ride_freq_hz, false);
	suspctl_json_bool(f, "f_n_in_band", a->freq_in_band, false);
	snprintf(key, sizeof(key), "adjuster_change_%s", d.key);
	suspctl_json_num(f, key, a->adj_delta * d.scale, false);
	suspctl_json_bool(f, "adjuster_in_range", a->adj_in_range, false);
	suspctl_json_num(f, "rate_needed_n_per_mm", a->rate_needed_n_per_m / 1e3, false);
	suspctl_json_num(f, "nearest_rate_n_per_mm",
			 a->nearest_rate_n_per_m > 0 ? a->nearest_rate_n_per_m / 1e3 : NAN, true);
	fputs("},", f);
}

static void rp_json_finding(FILE *f, const struct adv_finding *fd)
{
	const struct adv_code_info *ci = adv_code_info(fd->code);
	char text[320];

	adv_finding_text(fd, text, sizeof(text));
	fputc('{', f);
	suspctl_json_num(f, "code", (double)fd->code, false);
	suspctl_json_str(f, "name", ci ? ci->name : "?", false);
	suspctl_json_str(f, "axle", rp_axle_name(fd->axle), false);
	suspctl_json_num(f, "value", fd->value, false);
	suspctl_json_num(f, "limit", fd->limit, false);
	suspctl_json_str(f, "unit", ci ? ci->unit : "", false);
	fputs("\"aux\":[", f);
	for (int k = 0; k < ADV_FINDING_AUX; k++) {
		if (isfinite(fd->aux[k]))
			fprintf(f, "%s%.10g", k ? "," : "", fd->aux[k]);
		else
			fprintf(f, "%snull", k ? "," : "");
	}
	fputs("],", f);
	suspctl_json_num(f, "knob", (double)fd->knob, false);
	suspctl_json_num(f, "clicks", (double)fd->clicks, false);
	suspctl_json_str(f, "text", text, true);
	fputc('}', f);
}

static void rp_print_json(struct rp *r, const struct adv_report *rep)
{
	FILE *f = r->c->out;
	const struct ctl_output *o = &r->out;
	char *status = rp_text(rep, adv_status_text);

	fputs("{\"replay\":{", f);
	suspctl_json_str(f, "log", r->log_name, false);
	suspctl_json_num(f, "lines", (double)r->cnt.lines, false);
	suspctl_json_num(f, "frames", (double)r->cnt.frames, false);
	suspctl_json_num(f, "rx_frames", (double)r->cnt.rx_frames, false);
	suspctl_json_num(f, "rx_ignored", (double)r->cnt.rx_ignored, false);
	suspctl_json_num(f, "error_frames", (double)r->cnt.error_frames, false);
	suspctl_json_num(f, "rx_overflow", (double)r->cnt.rx_overflow, false);
	suspctl_json_num(f, "time_backwards", (double)r->cnt.backwards, false);
	suspctl_json_str(f, "interface", r->ifname, false);
	suspctl_json_num(f, "other_interfaces", (double)r->cnt.other_if, false);
	suspctl_json_num(f, "duration_s", rp_duration_s(r), false);
	suspctl_json_num(f, "steps", (double)r->cnt.steps, false);
	fputs("\"sent\":{", f);
	for (int i = 0; i < CONF_FRAME_COUNT; i++)
		suspctl_json_num(f, rp_frame_key[i], (double)r->cnt.tx[i],
				 i == CONF_FRAME_COUNT - 1);
	fputs("},\"last\":", f);
	if (r->have_out) {
		fputc('{', f);
		suspctl_json_num(f, "mode", o->mode, false);
		suspctl_json_num(f, "mode_sel", o->mode_sel, false);
		suspctl_json_str(f, "fs_state", ctl_fs_state_name(o->fs_state), false);
		suspctl_json_num(f, "reason", (double)o->reason, false);
		suspctl_json_num(f, "fault", (double)o->fault, false);
		suspctl_json_num(f, "distance_m", o->distance_m, true);
		fputc('}', f);
	} else {
		fputs("null", f);
	}
	fputs("},\"advisory\":", f);
	if (!r->adv_on) {
		fputs("null}\n", f);
		free(status);
		return;
	}
	fputc('{', f);
	suspctl_json_str(f, "status", status ? status : "", false);
	suspctl_json_num(f, "distance_km", rep->distance_km, false);
	suspctl_json_num(f, "n_fired", (double)rep->n_fired, false);
	fputs("\"findings\":[", f);
	for (size_t i = 0; i < rep->n_findings; i++) {
		if (i)
			fputc(',', f);
		rp_json_finding(f, &rep->findings[i]);
	}
	fputs("],\"axles\":[", f);
	for (unsigned int i = 0; i < ADV_AXLES; i++) {
		fprintf(f, "%s{", i ? "," : "");
		suspctl_json_str(f, "axle", rp_axle_name(i), false);
		rp_json_estimate(f, "rider_sag", &rep->rider[i], false);
		rp_json_estimate(f, "free_sag", &rep->free[i], false);
		if (rep->have_advice[i])
			rp_json_advice(f, &rep->advice[i]);
		suspctl_json_num(f, "travel_max_pct", rep->travel_max_pct[i], false);
		suspctl_json_num(f, "travel_p95_pct", rep->travel_p95_pct[i], false);
		suspctl_json_num(f, "bottom_outs", rep->bottom_outs[i], false);
		suspctl_json_num(f, "top_outs", rep->top_outs[i], true);
		fputc('}', f);
	}
	fputs("],\"procedure\":{", f);
	suspctl_json_num(f, "state", (double)rep->proc_state, false);
	suspctl_json_str(f, "response", sag_proc_resp_name(rep->proc_resp), true);
	fputs("}}}\n", f);
	free(status);
}

/* ---- the saved state (suspd_state_load / suspd_state_save) ---------------------------------- */

/* --state FILE: the daemon's state file, so the advisory goes on from what it had learned. */
static int rp_state_load(struct rp *r, const char *file)
{
	struct statefile_data sd;
	char *buf;
	size_t len;
	int e = dbc_tool_read_file(file, &buf, &len);

	if (e < 0) {
		fprintf(r->c->err, "suspctl: replay: cannot read the state '%s': %s\n", file,
			strerror(-e));
		return 1;
	}
	e = statefile_decode((const uint8_t *)buf, len, &sd);
	if (e == 0 && r->adv_on && sd.adv_len)
		e = adv_state_load(&r->adv, sd.adv, sd.adv_len);
	if (e < 0) {
		fprintf(r->c->err, "suspctl: replay: state '%s' not usable: %s\n", file,
			e == -EPROTO   ? "another version"
			: e == -ESTALE ? "saved for other wheel travels"
				       : "corrupt");
		free(buf);
		return 1;
	}
	sd.adv = NULL;
	sd.adv_len = 0;
	r->saved = sd;
	free(buf);
	return 0;
}

/* --save-state FILE: what suspd saves on exit, after this ride. */
static int rp_state_save(struct rp *r, const char *file)
{
	size_t adv_len = r->adv_on ? adv_state_bytes() : 0;
	uint8_t *adv = adv_len ? malloc(adv_len) : NULL, *img = NULL;
	struct statefile_data sd = {
		.odometer_m = r->saved.odometer_m + (r->have_out ? r->out.distance_m : 0.0),
		.mode_switches = r->saved.mode_switches + (r->have_out ? r->out.mode_switches : 0u),
		.starts = r->saved.starts + 1,
		.run_time_s = r->saved.run_time_s + (r->last_us - RP_BASE_US) / 1000000u,
		.rx_frames = r->cnt.rx_frames,
		.rx_ignored = r->cnt.rx_ignored,
	};
	FILE *f;
	int len = -ENOMEM, rc = 1;

	if (adv_len && adv && adv_state_save(&r->adv, adv, adv_len) > 0) {
		sd.adv = adv;
		sd.adv_len = adv_len;
	}
	img = (adv || !adv_len) ? malloc(statefile_size(sd.adv_len)) : NULL;
	if (img)
		len = statefile_encode(&sd, img, statefile_size(sd.adv_len));
	if (len < 0) {
		fprintf(r->c->err, "suspctl: replay: cannot encode the state: %s\n",
			strerror(-len));
		goto out;
	}
	f = fopen(file, "wb");
	if (f) {
		bool ok = fwrite(img, 1, (size_t)len, f) == (size_t)len;

		if (fclose(f) == 0 && ok)
			rc = 0;
	}
	if (rc)
		fprintf(r->c->err, "suspctl: replay: cannot write the state '%s': %s\n", file,
			strerror(errno));
out:
	free(img);
	free(adv);
	return rc;
}

/* ---- the command ---------------------------------------------------------------------------- */

static int rp_setup(struct rp *r, const char *config)
{
	struct adv_params ap;

	if (suspctl_load_config(r->c, config, &r->conf, &r->bind))
		return 1;
	/* suspd_core_init */
	if (ctl_init(&r->ctl, &r->conf.ctl) < 0) {
		fprintf(r->c->err, "suspctl: replay: control core refused the parameters\n");
		return 1;
	}
	ctl_inputs_clear(&r->in);
	r->period_us = r->conf.ctl.cmd_period_us;
	/* suspd_setup_state */
	(void)suspctl_adv_params(&r->conf, &ap);
	r->adv_on = adv_init(&r->adv, &ap) == 0;
	snprintf(r->ifname, sizeof(r->ifname), "%s", r->conf.interface);
	return 0;
}

static int rp_run(struct rp *r, FILE *in)
{
	char *line = NULL;
	size_t cap = 0;
	ssize_t n;
	int rc = 0;

	while ((n = getline(&line, &cap, in)) >= 0) {
		r->cnt.lines++;
		rc = rp_line(r, line, (size_t)n, r->cnt.lines);
		if (rc)
			break;
	}
	if (!rc && ferror(in)) {
		fprintf(r->c->err, "suspctl: replay: reading '%s' failed\n", r->log_name);
		rc = 1;
	}
	free(line);
	if (rc)
		return rc;
	rp_end_wake(r);
	return 0;
}

int suspctl_cmd_replay(struct suspctl_ctx *c, int argc, char **argv)
{
	const char *config = NULL, *log = NULL, *state = NULL, *save = NULL;
	bool all = false, no_frames = false;
	struct suspctl_opt opts[] = {
		{ "config", NULL, &config, true, 0, 0 },
		{ "state", NULL, &state, false, 0, 0 },
		{ "save-state", NULL, &save, false, 0, 0 },
		{ "", NULL, &log, true, 0, 0 },
		{ "all-frames", NULL, NULL, false, 0, 0, false, &all },
		{ "no-frames", NULL, NULL, false, 0, 0, false, &no_frames },
	};
	struct adv_report *rep = NULL;
	struct rp *r = NULL;
	FILE *in = NULL;
	int rc = suspctl_parse_opts(c, argc, argv, opts, sizeof(opts) / sizeof(opts[0]));

	if (rc)
		return rc;
	if (all && no_frames)
		return suspctl_usage_error(c, "--all-frames and --no-frames contradict each other");
	r = calloc(1, sizeof(*r));
	rep = calloc(1, sizeof(*rep));
	if (!r || !rep) {
		fprintf(c->err, "suspctl: replay: out of memory\n");
		rc = 1;
		goto out_free;
	}
	r->c = c;
	r->log_name = strcmp(log, "-") == 0 ? "stdin" : log;
	r->print_frames = !no_frames;
	r->all_frames = all;
	in = strcmp(log, "-") == 0 ? stdin : fopen(log, "r");
	if (!in) {
		fprintf(c->err, "suspctl: replay: cannot open '%s': %s\n", log, strerror(errno));
		rc = 1;
		goto out_free;
	}
	rc = rp_setup(r, config);
	if (rc)
		goto out_close;
	if (state)
		rc = rp_state_load(r, state);
	if (!rc)
		rc = rp_run(r, in);
	if (!rc && save)
		rc = rp_state_save(r, save);
	if (rc)
		goto out_bind;
	adv_report(&r->adv, rep);
	if (c->json)
		rp_print_json(r, rep);
	else
		rp_print_text(r, rep);
	rc = suspctl_finish(c);
out_bind:
	bind_free(&r->bind);
out_close:
	if (in != stdin)
		fclose(in);
out_free:
	free(rep);
	free(r);
	return rc;
}
