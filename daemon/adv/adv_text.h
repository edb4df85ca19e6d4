/* SPDX-License-Identifier: MIT */
/*
 * adv_text.h: the two message forms of the advisory modules (spring, sag, diag, adv), built
 * with the pure rings' text builder (util/strbuf.h). Owns no memory. Pure.
 */
#ifndef SUSPD_ADV_TEXT_H
#define SUSPD_ADV_TEXT_H

#include <stddef.h>

/*
 * The validation message of every check function in the advisory modules: writes
 * "FIELD: VALUE WHY" (VALUE as strbuf_num_g) into msg[len] and returns -EINVAL, so a check
 * can `return adv_text_fail(...)`.
 */
int adv_text_fail(char *msg, size_t len, const char *field, double value, const char *why);

/* "base[index]" into buf[len] (for a field name in a message); returns buf. */
const char *adv_text_indexed(char *buf, size_t len, const char *base, unsigned index);

#endif /* SUSPD_ADV_TEXT_H */
