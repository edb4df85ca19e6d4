/* SPDX-License-Identifier: MIT */
/*
 * conf_adv: the "advisory" group of the configuration (spring and linkage per axle, adjuster,
 * spring list, targets, estimator, guided procedure, diagnostic thresholds) loaded into a
 * struct adv_params. Owns the schema of that group, the unit conversions from the file's
 * units (mm, N/mm, bar, cm^3, mm^2, kN, ms) to the advisory's SI, the cross-field checks
 * against the rest of the file (wheel travel and leverage ratio of vehicle.front/rear, vehicle
 * mass and geometry) and the final adv_params_check(). The physics and the field checks of the
 * result are the pure ring's (adv/adv, adv/sag, adv/spring). docs/configuration.md
 * documents every key.
 */
#ifndef SUSPD_CONF_ADV_H
#define SUSPD_CONF_ADV_H

#include <libconfig.h>

#include "adv/adv.h"
#include "core/ctl.h"

struct conf_ctx;
struct conf;

/*
 * Fills *ret from the "advisory" group of root (absent: adv_params_default() with each axle's
 * wheel travel and constant leverage ratio taken from ctl, so the defaults agree with the
 * vehicle), taking the vehicle mass, CG height and wheelbase from ctl. ctl must hold the
 * walked vehicle group. Every problem is appended to c->errs as "file:line: message"; *ret
 * is meaningful only when none was added. Returns true when the file has an advisory group.
 */
bool conf_adv_load(const struct conf_ctx *c, config_setting_t *root, const struct ctl_params *ctl,
		   struct adv_params *ret);

/* The effective view: adds the advisory keys root lacks with c->adv's values (conf_fill()). */
void conf_adv_fill(config_setting_t *root, const struct conf *c);

#endif
