/* SPDX-License-Identifier: MIT */
/*
 * check_fixture.h: the shipped configuration for the pure unit tests of the mapping ring,
 * from the fixture file that the daemon's own loader wrote (tests/unit/fixture/conf_fixture.h),
 * bound to its DBC with the pure map_load_conf(), as conf_load_all() does. Stdio only. The fixture is read
 * from $SUSPD_TEST_DIR (tests/run-unit sets it to the programs' directory). Fails the running
 * test (Check) when the fixture is missing, of another build, or does not bind.
 */
#ifndef SUSPD_CHECK_FIXTURE_H
#define SUSPD_CHECK_FIXTURE_H

#include <check.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "map/conf.h"
#include "map/map.h"
#include "tests/unit/check_io.h"
#include "tests/unit/fixture/conf_fixture.h"

/* *c and *m: config/suspd.conf as loaded and bound (map_free(m) after use). */
static inline void check_conf_fixture(struct conf *c, struct map *m)
{
	static struct conf_errors e;
	const char *dir = getenv("SUSPD_TEST_DIR");
	struct conf_fixture_header h;
	char path[4096];
	char *dbc;
	size_t n, len;

	ck_assert_msg(dir && *dir, "SUSPD_TEST_DIR is not set (run the tests with tests/run-unit)");
	snprintf(path, sizeof(path), "%s/%s", dir, CONF_FIXTURE_NAME);
	{
		char *buf = check_read_file(path, &n);

		ck_assert_msg(n == sizeof(h) + sizeof(*c),
			      "%s: %zu bytes, want %zu (another build? run make check-unit)", path,
			      n, sizeof(h) + sizeof(*c));
		memcpy(&h, buf, sizeof(h));
		ck_assert_msg(memcmp(h.magic, CONF_FIXTURE_MAGIC, sizeof(h.magic)) == 0 &&
				      h.conf_size == sizeof(*c) && h.order == 0x01020304u,
			      "%s: not a fixture of this build", path);
		memcpy(c, buf + sizeof(h), sizeof(*c));
		free(buf);
	}
	dbc = check_read_file(c->dbc_path, &len);
	memset(&e, 0, sizeof(e));
	ck_assert_msg(map_load_conf(c, dbc, len, m, &e) == 0, "%s", e.text);
	free(dbc);
}

#endif /* SUSPD_CHECK_FIXTURE_H */
