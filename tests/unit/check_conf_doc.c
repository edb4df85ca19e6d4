/* SPDX-License-Identifier: MIT */
/*
 * The schema tables are the one source of the key reference (issue 14, item 7): the committed
 * docs/man/suspd.conf.5 must be exactly what conf_doc_write() writes from them, and so must the
 * generated section of docs/configuration.md (between CONF_DOC_MD_BEGIN and _END). A key added
 * to a table, a changed range or default, fails here until the files are regenerated with
 * "make conf-doc" (tests/conf-doc-update).
 * Also: every derived key and every key of the shipped file is in the reference.
 */
#include "tests/unit/check_main.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "map/conf.h"
#include "shell/conf_doc.h"

static char *slurp(const char *path)
{
	FILE *f = fopen(path, "r");
	char *buf;
	long n;

	ck_assert_msg(f != NULL, "cannot open %s", path);
	fseek(f, 0, SEEK_END);
	n = ftell(f);
	rewind(f);
	buf = malloc((size_t)n + 1);
	ck_assert_ptr_nonnull(buf);
	ck_assert_uint_eq(fread(buf, 1, (size_t)n, f), (size_t)n);
	buf[n] = '\0';
	fclose(f);
	return buf;
}

static char *generate(enum conf_doc_format fmt)
{
	char *out = NULL;
	size_t n = 0;
	FILE *f = open_memstream(&out, &n);

	ck_assert_ptr_nonnull(f);
	ck_assert_int_eq(conf_doc_write(f, fmt), 0);
	fclose(f);
	return out;
}

START_TEST(test_man_page_is_generated)
{
	char *want = generate(CONF_DOC_MAN), *have = slurp("docs/man/suspd.conf.5");

	ck_assert_msg(strcmp(want, have) == 0,
		      "docs/man/suspd.conf.5 differs from the schema tables: regenerate it with "
		      "suspd-conf-doc --man");
	free(want);
	free(have);
}
END_TEST

START_TEST(test_reference_is_generated)
{
	char *want = generate(CONF_DOC_MD), *doc = slurp("docs/configuration.md");
	char *begin = strstr(doc, CONF_DOC_MD_BEGIN), *end;

	ck_assert_msg(begin != NULL, "docs/configuration.md has no generated key reference");
	end = strstr(begin, CONF_DOC_MD_END);
	ck_assert_ptr_nonnull(end);
	end[strlen(CONF_DOC_MD_END)] = '\0';
	ck_assert_msg(strcmp(want, begin) == 0 || (strlen(want) == strlen(begin) + 1 &&
						   strncmp(want, begin, strlen(begin)) == 0),
		      "the key reference of docs/configuration.md differs from the schema tables: "
		      "regenerate it with suspd-conf-doc --md");
	free(want);
	free(doc);
}
END_TEST

/* Each key the shipped file sets, and each derived key, has its row. */
START_TEST(test_reference_covers)
{
	static const char *const keys[] = {
		"vehicle.front_load_pct",
		"vehicle.front.unsprung_mass_kg",
		"anti_dive.full_n",
		"vehicle.rear.wheel_rate_n_per_mm",
		"inputs.stroke_front.max",
		"advisory.AXLE.travel_mm",
		"advisory.AXLE.spring.rate_n_per_mm",
		"modes[N].front.comp_ls",
		"e2e[N].data_id",
		"outputs.advice.distance_km",
	};
	char *md = generate(CONF_DOC_MD);
	char row[128];

	for (size_t i = 0; i < sizeof(keys) / sizeof(keys[0]); i++) {
		snprintf(row, sizeof(row), "| `%s` |", keys[i]);
		ck_assert_msg(strstr(md, row) != NULL, "no row for %s", keys[i]);
	}
	ck_assert_ptr_nonnull(strstr(md, "| `anti_dive.full_n` | number | N | 1..1000000 | 735 | "
					 "vehicle.mass_kg, vehicle.cg_height_m and "
					 "vehicle.wheelbase_m |"));
	free(md);
}
END_TEST

static Suite *conf_doc_suite(void)
{
	Suite *s = suite_create("conf_doc");
	TCase *tc = tcase_create("doc");

	tcase_add_test(tc, test_man_page_is_generated);
	tcase_add_test(tc, test_reference_is_generated);
	tcase_add_test(tc, test_reference_covers);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(conf_doc_suite)
