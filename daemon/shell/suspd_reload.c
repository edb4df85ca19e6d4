/* SPDX-License-Identifier: MIT */
/*
 * suspd_reload: the configuration and DBC as one unit. Loads them into a slot, starts the core
 * and the schedule on them and, on SIGHUP, builds a complete new pair in the other slot and
 * swaps only when every check passes; otherwise the previous configuration keeps running and
 * the reasons are logged and put in STATUS=.
 */
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#include "adv/adv.h"
#include "core/dtc.h"
#include "map/busstate.h"
#include "map/map.h"
#include "shell/clock.h"
#include "shell/conf_load.h"
#include "shell/log.h"
#include "shell/notify.h"
#include "map/runner.h"
#include "shell/suspd_internal.h"

int suspd_reload_cfg_load(struct suspd *d, unsigned int slot, struct conf_errors *errs)
{
	struct suspd_cfg *c = &d->cfg[slot];

	memset(c, 0, sizeof(*c));
	return conf_load_all(d->conf_file, d->ifname_override, &c->conf, &c->map, errs);
}

/* The core and the schedule for the current configuration, first tick one period after now.
 * A reload keeps the advisory and the counters (runner_restart). */
int suspd_reload_core_init(struct suspd *d, uint64_t now, bool reload)
{
	d->status_valid = false;
	int r;

	if (reload)
		return runner_restart(&d->run, suspd_conf(d), suspd_bind(d), now);
	r = runner_init(&d->run, suspd_conf(d), suspd_bind(d), d->adv_on ? &d->adv : NULL,
			suspd_can_send, d, now);
	runner_set_dtc(&d->run, &d->dtc);
	return r;
}

/* New advisory parameters; what was learned stays unless a wheel travel changed. */
static void suspd_reload_adv(struct suspd *d)
{
	int r = adv_set_params(&d->adv, &suspd_conf(d)->adv);

	d->adv_on = r >= 0;
	if (r == 1)
		log_notice("advisory: a wheel travel changed, learned sag and diagnostics reset");
	else if (r < 0)
		log_warn("advisory disabled: its parameters do not check");
}

void suspd_reload(struct suspd *d)
{
	static struct conf_errors errs;
	unsigned int slot = d->cur ^ 1u, old = d->cur;
	uint64_t now;
	int r;

	(void)notify_reloading();
	memset(&errs, 0, sizeof(errs));
	r = suspd_reload_cfg_load(d, slot, &errs);
	if (r < 0) {
		char first[160];
		size_t n = strcspn(errs.text, "\n");

		for (char *line = errs.text; *line;) {
			size_t len = strcspn(line, "\n");

			log_err("reload refused: %.*s", (int)len, line);
			line += len + (line[len] == '\n');
		}
		snprintf(first, sizeof(first), "%.*s", (int)(n < 150 ? n : 150), errs.text);
		map_free(&d->cfg[slot].map);
		dtc_event(&d->dtc, DTC_EV_CONF_RELOAD, true, d->run.have_out ? &d->run.out : NULL,
			  clock_now_us());
		d->status[0] = '\0';
		suspd_set_status(d,
				 "reload refused (%u error%s, the previous configuration runs): %s",
				 errs.count, errs.count == 1 ? "" : "s", first);
		(void)notify_ready();
		return;
	}
	/* The core restarts with the new parameters; what it counted moves to the bases. */
	if (d->run.have_out)
		d->odo_base_m += d->run.out.distance_m;
	d->cur = slot;
	map_free(&d->cfg[old].map);
	suspd_reload_adv(d);
	busstate_set_restart(&d->bus, suspd_conf(d)->can_restart_on_bus_off,
			     suspd_conf(d)->can_restart_delay_us);
	suspd_can_close(d);
	r = suspd_can_open(d);
	if (r < 0)
		suspd_can_lost(d, r);
	now = clock_now_us();
	(void)suspd_reload_core_init(d, now, true);
	dtc_event(&d->dtc, DTC_EV_CONF_RELOAD, false, NULL, now);
	log_info("configuration reloaded from '%s' (interface '%s', DBC '%s')", d->conf_file,
		 suspd_conf(d)->interface, suspd_conf(d)->dbc_path);
	d->status[0] = '\0';
	suspd_set_status(d, "configuration reloaded; %s %s", suspd_conf(d)->interface,
			 d->can_up ? "up" : "down");
	(void)notify_ready();
}
