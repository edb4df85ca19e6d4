/* SPDX-License-Identifier: MIT */
/*
 * version.h: the one version string of the project (suspd, suspd-dbc, suspctl, the package),
 * taken from the first entry of debian/changelog without its Debian revision and generated
 * into $(B)/gen/util/version_gen.h at build time. Pure: a constant, no I/O.
 */
#ifndef SUSPD_VERSION_H
#define SUSPD_VERSION_H

/* The version, e.g. "0.1.0"; a static string, never NULL. */
const char *version_string(void);

#endif /* SUSPD_VERSION_H */
