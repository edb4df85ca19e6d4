/* SPDX-License-Identifier: MIT */
/*
 * Fixed-setting sweep and core run of one scenario (see sim_sweep.h). Offline only: no I/O.
 */
#include "sim/sim_sweep.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "sim/sim_ctl.h"
#include "sim/sim_offline.h"

double sim_sweep_gain(double best, double x)
{
	if (best > 0.0)
		return (best - x) / best;
	return x > 0.0 ? -1.0 : 0.0;
}

int sim_sweep_run(const struct sim_scenario *sc, const struct sim_vehicle_params *vp,
		  size_t n_settings, const struct ctl_params *p, struct sim_sweep *ret)
{
	struct sim_offline_opts o;
	struct sim_ctl *c;
	int rc;

	if (n_settings < 2 || n_settings > SIM_SWEEP_MAX)
		return -EINVAL;
	memset(ret, 0, sizeof(*ret));
	ret->n = n_settings;
	for (size_t i = 0; i < n_settings; i++) {
		ret->u[i] = (double)i / (double)(n_settings - 1);
		sim_offline_opts_fixed(&o, ret->u[i]);
		rc = sim_offline_run(sc, vp, &o, &ret->fixed[i]);
		if (rc < 0)
			return rc;
		if (ret->fixed[i].acc_rms_m_per_s2 < ret->fixed[ret->best_comfort].acc_rms_m_per_s2)
			ret->best_comfort = i;
		if (ret->fixed[i].grip_low_any_frac < ret->fixed[ret->best_grip].grip_low_any_frac)
			ret->best_grip = i;
	}
	if (!p)
		return 0;
	c = malloc(sizeof(*c));
	if (!c)
		return -ENOMEM;
	rc = sim_ctl_init(c, p, sc->seed);
	if (rc == 0) {
		sim_ctl_opts(c, &o);
		rc = sim_offline_run(sc, vp, &o, &ret->core);
	}
	free(c);
	if (rc < 0)
		return rc;
	ret->comfort_gain = sim_sweep_gain(ret->fixed[ret->best_comfort].acc_rms_m_per_s2,
					   ret->core.acc_rms_m_per_s2);
	ret->grip_gain = sim_sweep_gain(ret->fixed[ret->best_grip].grip_low_any_frac,
					ret->core.grip_low_any_frac);
	return 0;
}
