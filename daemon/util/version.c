/* SPDX-License-Identifier: MIT */
/* version.c: the version string generated from debian/changelog (see version.h). */
#include "util/version.h"

#include "util/version_gen.h"

const char *version_string(void)
{
	return SUSPD_VERSION;
}
