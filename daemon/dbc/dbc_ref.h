/* SPDX-License-Identifier: MIT */
/*
 * dbc_ref.h: the reference sections of a DBC (CM_, VAL_, SIG_VALTYPE_, SG_MUL_VAL_, BO_TX_BU_)
 * and the resolution of the message ids and signal names they name. Each section parser is
 * called after its keyword and returns 0, or -1 with the fatal error set. Internal to
 * daemon/dbc/.
 */
#ifndef SUSPD_DBC_REF_H
#define SUSPD_DBC_REF_H

#include "dbc/dbc_pstate.h"

/*
 * A message id in a reference (CM_, BA_, VAL_, ...): returns the message index, -2 for the
 * pseudo-message (silently ignored), -1 after a warning for an unknown id. stmt names the
 * section in the warning.
 */
long dbc_ref_message(struct dbc_pstate *ps, const struct dbc_tok *t, uint64_t raw_id,
		     const char *stmt);
/* A signal name after a message reference (msg as dbc_ref_message returned it): the global
 * signal index, or -1 (after a warning when msg was known). */
long dbc_ref_signal(struct dbc_pstate *ps, long msg, const struct dbc_tok *t, const char *stmt);
/* "(int "text")* ;" (VAL_, VAL_TABLE_) into an arena array sorted by raw value. */
int dbc_ref_value_list(struct dbc_pstate *ps, const struct dbc_value_desc **ret, uint32_t *ret_n);

int dbc_ref_parse_tx_bu(struct dbc_pstate *ps);
int dbc_ref_parse_comment(struct dbc_pstate *ps);
int dbc_ref_parse_val(struct dbc_pstate *ps);
int dbc_ref_parse_sig_valtype(struct dbc_pstate *ps);
int dbc_ref_parse_mul_val(struct dbc_pstate *ps);

#endif /* SUSPD_DBC_REF_H */
