/* SPDX-License-Identifier: MIT */
/*
 * Closed-form and standards checks of the simulator (see sim_validate.h). Writes only in
 * sim_validate_print, to the caller's stream.
 */
#include "sim/sim_validate.h"

#include <complex.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim/sim_offline.h"
#include "sim/sim_vehicle.h"
#include "sim/sim_wk.h"

const double sim_validate_wk_table[SIM_VALIDATE_WK_POINTS][2] = {
	{ 0.5, 418 },  { 0.63, 459 }, { 0.8, 477 },  { 1.0, 482 },  { 1.25, 484 }, { 1.6, 494 },
	{ 2.0, 531 },  { 2.5, 631 },  { 3.15, 804 }, { 4.0, 967 },  { 5.0, 1039 }, { 6.3, 1054 },
	{ 8.0, 1036 }, { 10.0, 988 }, { 12.5, 902 }, { 16.0, 768 }, { 20.0, 636 }, { 25.0, 513 },
	{ 31.5, 405 }, { 40.0, 314 }, { 50.0, 246 }, { 63.0, 186 }, { 80.0, 132 },
};

int sim_validate_decay(const double *x, size_t n, double dt_s, double *ret_fd_hz, double *ret_zeta)
{
	double first = -1.0, last = -1.0, peak[2];
	int n_cross = 0, n_peak = 0;

	for (size_t i = 1; i + 1 < n; i++) {
		if (x[i - 1] < 0.0 && x[i] >= 0.0) {
			last = (double)(i - 1) + -x[i - 1] / (x[i] - x[i - 1]);
			if (n_cross++ == 0)
				first = last;
		}
		if (n_peak < 2 && x[i] > x[i - 1] && x[i] >= x[i + 1] && x[i] > 0.0) {
			double den = x[i - 1] - 2.0 * x[i] + x[i + 1];

			peak[n_peak++] =
				x[i] - 0.125 * (x[i - 1] - x[i + 1]) * (x[i - 1] - x[i + 1]) / den;
		}
	}
	if (n_cross < 3 || n_peak < 2 || !(peak[1] > 0.0))
		return -EINVAL;
	double delta = log(peak[0] / peak[1]);

	*ret_fd_hz = (double)(n_cross - 1) / ((last - first) * dt_s);
	*ret_zeta = delta / sqrt(4.0 * M_PI * M_PI + delta * delta);
	return 0;
}

int sim_validate_free_response(double k_n_per_m, double c_ns_per_m, struct sim_validate_free *ret)
{
	static const struct sim_damper_setting mid[SIM_AXLES] = { { 0.5, 0.5, 0.5 },
								  { 0.5, 0.5, 0.5 } };
	const double t_end = 1.5, dt = SIM_VEHICLE_DT_S, push = 0.010;
	size_t n = (size_t)(t_end / dt);
	struct sim_vehicle_params p;
	struct sim_vehicle *v;
	struct sim_road flat;
	double fd, s0, *x;
	int rc;

	sim_road_init(&flat);
	sim_vehicle_params_escooter(&p);
	p.pitch_inertia_kgm2 = 0.0;
	for (int i = 0; i < SIM_AXLES; i++) {
		struct sim_axle_params *a = &p.axle[i];
		struct sim_damper_params *d = &a->damper;

		a->unsprung_mass_kg = 0.0;
		a->spring.coil.rate_n_per_m = k_n_per_m;
		a->spring.coil.preload_m = 0.0;
		a->spring.lr.ratio = 1.0;
		a->spring.wheel_travel_m = 0.150;
		d->comp_low_min_ns_per_m = d->comp_low_max_ns_per_m = c_ns_per_m;
		d->comp_high_min_ns_per_m = d->comp_high_max_ns_per_m = c_ns_per_m;
		d->reb_min_ns_per_m = d->reb_max_ns_per_m = c_ns_per_m;
		d->reb_high_ratio = 1.0;
		d->tau_s = 0.0;
		d->temp_ref_c = 20.0;
	}
	v = malloc(sizeof(*v));
	x = malloc(n * sizeof(*x));
	if (!v || !x) {
		rc = -ENOMEM;
		goto out;
	}
	rc = sim_vehicle_init(v, &p, &flat, 0.0, mid, 20.0);
	if (rc < 0)
		goto out;
	s0 = v->static_travel_m[SIM_FRONT];
	ret->mass_kg = v->static_load_n[SIM_FRONT] / SIM_G;
	ret->fn_formula_hz = sqrt(k_n_per_m / ret->mass_kg) / (2.0 * M_PI);
	ret->zeta_formula = c_ns_per_m / (2.0 * sqrt(k_n_per_m * ret->mass_kg));
	/* Compress the front only: with I = m a b the rear does not move. */
	v->st.theta_rad -= push / p.wheelbase_m;
	v->st.z_m -= push * v->b_m / p.wheelbase_m;
	x[0] = push;
	for (size_t i = 1; i < n; i++) {
		sim_vehicle_step(v, &flat, dt, 0.0, 0.0);
		x[i] = v->obs.travel_m[SIM_FRONT] - s0;
	}
	rc = sim_validate_decay(x, n, dt, &fd, &ret->zeta_meas);
	if (rc == 0)
		ret->fn_meas_hz = fd / sqrt(1.0 - ret->zeta_meas * ret->zeta_meas);
out:
	free(x);
	free(v);
	return rc;
}

int sim_validate_psd_ratio(const struct sim_road_profile *p, double x0_m, double win_m, double dx_m,
			   double n_lo, double n_hi, double *ret_ratio)
{
	size_t m = (size_t)(win_m / dx_m);
	double *z, *w, wss = 0.0, sum = 0.0;
	int nb = 0;

	if (m < 16 || !(n_lo > 0.0) || !(n_hi > n_lo) || n_hi >= 0.5 / dx_m)
		return -EINVAL;
	z = malloc(m * sizeof(*z));
	w = malloc(m * sizeof(*w));
	if (!z || !w) {
		free(z);
		free(w);
		return -ENOMEM;
	}
	for (size_t j = 0; j < m; j++) {
		w[j] = 0.5 - 0.5 * cos(2.0 * M_PI * (double)j / (double)(m - 1));
		z[j] = w[j] * sim_road_profile_height_m(p, x0_m + (double)j * dx_m, NULL);
		wss += w[j] * w[j];
	}
	for (int k = 0;; k++) {
		double n = n_lo + 0.01 * k;
		double complex acc = 0.0, rot, ph = 1.0;

		if (n > n_hi + 1e-9)
			break;
		rot = cexp(-2.0 * M_PI * I * n * dx_m);
		for (size_t j = 0; j < m; j++) {
			acc += z[j] * ph;
			ph *= rot;
		}
		sum += 2.0 * dx_m * creal(acc * conj(acc)) / wss / sim_road_psd_m3(p->gd0_m3, n);
		nb++;
	}
	free(z);
	free(w);
	*ret_ratio = sum / nb;
	return 0;
}

/* Energy balance over the 0.1 m bump at 25 km/h: residual / largest road work. */
static int energy_residual(double *ret_rel, double *ret_work_j)
{
	static const struct sim_damper_setting mid[SIM_AXLES] = { { 0.5, 0.5, 0.5 },
								  { 0.5, 0.5, 0.5 } };
	struct sim_road_seg s = {
		.kind = SIM_ROAD_BUMP, .start_m = 2.0, .length_m = 0.6, .height_m = 0.10
	};
	struct sim_vehicle_params p;
	struct sim_vehicle *v;
	struct sim_road r;
	double e0, wmax = 0.0;
	int rc;

	sim_road_init(&r);
	rc = sim_road_add(&r, &s);
	if (rc < 0)
		return rc;
	sim_vehicle_params_escooter(&p);
	v = malloc(sizeof(*v));
	if (!v)
		return -ENOMEM;
	rc = sim_vehicle_init(v, &p, &r, 0.0, mid, 20.0);
	if (rc < 0)
		goto out;
	e0 = sim_vehicle_energy_j(v, &v->st, &r);
	while (v->x_m < 12.0) {
		sim_vehicle_step(v, &r, SIM_VEHICLE_DT_S, 25.0 / 3.6, 0.0);
		wmax = fmax(wmax, fabs(v->st.e_road_j));
	}
	*ret_rel =
		fabs(sim_vehicle_energy_j(v, &v->st, &r) - e0 - (v->st.e_road_j - v->st.e_diss_j)) /
		wmax;
	*ret_work_j = wmax;
out:
	free(v);
	return rc;
}

int sim_validate_run(struct sim_validate_results *ret)
{
	static const double fr[SIM_VALIDATE_FREE_CASES][2] = { { 20e3, 200.0 },
							       { 50e3, 300.0 },
							       { 25e3, 800.0 } };
	int rc;

	memset(ret, 0, sizeof(*ret));
	for (size_t i = 0; i < SIM_VALIDATE_FREE_CASES; i++) {
		struct sim_validate_free_case *c = &ret->free[i];

		c->k_n_per_m = fr[i][0];
		c->c_ns_per_m = fr[i][1];
		rc = sim_validate_free_response(c->k_n_per_m, c->c_ns_per_m, &c->r);
		if (rc < 0)
			return rc;
	}
	rc = energy_residual(&ret->energy_rel, &ret->energy_work_j);
	if (rc < 0)
		return rc;
	for (int i = 0; i < SIM_VALIDATE_PSD_CASES; i++) {
		struct sim_validate_psd_case *c = &ret->psd[i];
		struct sim_road_profile p;

		c->cls = SIM_VALIDATE_PSD_FIRST + i;
		rc = sim_road_profile_make(&p, sim_road_class_gd0_m3(c->cls), 300.0, SIM_ROAD_DX_M,
					   SIM_ROAD_N_MIN, SIM_ROAD_N_MAX, 100 + (uint64_t)c->cls);
		if (rc < 0)
			return rc;
		rc = sim_validate_psd_ratio(&p, 37.3, 160.0, 0.02, 0.05, 5.0, &c->ratio);
		sim_road_profile_free(&p);
		if (rc < 0)
			return rc;
		c->est_cls = sim_road_class_of_gd0(c->ratio * sim_road_class_gd0_m3(c->cls));
	}
	for (int i = 0; i < SIM_VALIDATE_WK_POINTS; i++) {
		double e = sim_wk_gain(sim_validate_wk_table[i][0]) /
				   (sim_validate_wk_table[i][1] / 1000.0) -
			   1.0;

		if (fabs(e) > fabs(ret->wk_worst_rel)) {
			ret->wk_worst_rel = e;
			ret->wk_worst_hz = sim_validate_wk_table[i][0];
		}
	}
	return 0;
}

bool sim_validate_free_ok(const struct sim_validate_free *r)
{
	return fabs(r->fn_meas_hz / r->fn_formula_hz - 1.0) < SIM_VALIDATE_FREE_TOL &&
	       fabs(r->zeta_meas / r->zeta_formula - 1.0) < SIM_VALIDATE_FREE_TOL;
}

bool sim_validate_energy_ok(const struct sim_validate_results *r)
{
	return r->energy_rel < SIM_VALIDATE_ENERGY_TOL;
}

bool sim_validate_psd_ok(const struct sim_validate_psd_case *c)
{
	return fabs(c->ratio - 1.0) < SIM_VALIDATE_PSD_TOL;
}

bool sim_validate_wk_ok(const struct sim_validate_results *r)
{
	return fabs(r->wk_worst_rel) < SIM_VALIDATE_WK_TOL;
}

int sim_validate_failures(const struct sim_validate_results *r)
{
	int bad = 0;

	for (size_t i = 0; i < SIM_VALIDATE_FREE_CASES; i++)
		bad += !sim_validate_free_ok(&r->free[i].r);
	bad += !sim_validate_energy_ok(r);
	for (size_t i = 0; i < SIM_VALIDATE_PSD_CASES; i++)
		bad += !sim_validate_psd_ok(&r->psd[i]);
	bad += !sim_validate_wk_ok(r);
	return bad;
}

static void check(FILE *f, bool ok, const char *what)
{
	fprintf(f, "  %s %s\n", ok ? "ok  " : "FAIL", what);
}

int sim_validate_print(FILE *f)
{
	struct sim_validate_results res;
	char line[160];
	int rc;

	rc = sim_validate_run(&res);
	if (rc < 0)
		return rc;
	fprintf(f, "free response, 1-DOF linear (front axle, rigid wheel):\n");
	for (size_t i = 0; i < SIM_VALIDATE_FREE_CASES; i++) {
		const struct sim_validate_free *r = &res.free[i].r;

		snprintf(line, sizeof(line),
			 "k %.0f N/mm c %.0f N s/m m %.2f kg: f_n %.4f Hz (formula %.4f, %+.3f %%),"
			 " zeta %.4f (formula %.4f, %+.3f %%)",
			 res.free[i].k_n_per_m / 1e3, res.free[i].c_ns_per_m, r->mass_kg,
			 r->fn_meas_hz, r->fn_formula_hz,
			 100.0 * (r->fn_meas_hz / r->fn_formula_hz - 1.0), r->zeta_meas,
			 r->zeta_formula, 100.0 * (r->zeta_meas / r->zeta_formula - 1.0));
		check(f, sim_validate_free_ok(r), line);
	}

	fprintf(f, "energy balance, escooter over a 0.1 m bump at 25 km/h:\n");
	snprintf(line, sizeof(line), "road work up to %.1f J, residual %.2e of it",
		 res.energy_work_j, res.energy_rel);
	check(f, sim_validate_energy_ok(&res), line);

	fprintf(f, "ISO 8608 synthesis (periodogram 0.05-5 cycles/m over 160 m / class PSD):\n");
	for (size_t i = 0; i < SIM_VALIDATE_PSD_CASES; i++) {
		const struct sim_validate_psd_case *c = &res.psd[i];

		snprintf(line, sizeof(line), "class %c: ratio %.3f, estimated class %c",
			 sim_road_class_letter(c->cls), c->ratio,
			 sim_road_class_letter(c->est_cls));
		check(f, sim_validate_psd_ok(c), line);
	}

	fprintf(f, "ISO 2631-1 Wk (exact gain / table):\n");
	snprintf(line, sizeof(line), "%d bands 0.5-80 Hz, worst %+.2f %% at %g Hz",
		 SIM_VALIDATE_WK_POINTS, 100.0 * res.wk_worst_rel, res.wk_worst_hz);
	check(f, sim_validate_wk_ok(&res), line);
	return sim_validate_failures(&res);
}
