/* SPDX-License-Identifier: MIT */
/*
 * dbc_attr.h: the attribute statements of a DBC and the attributes the engine applies to its
 * model. The parsers are called after their keyword and return 0, or -1 with the fatal error
 * set; a value that does not match its definition is a warning and is ignored. Internal to
 * daemon/dbc/ (dbc_attr_get() is in dbc.h).
 */
#ifndef SUSPD_DBC_ATTR_H
#define SUSPD_DBC_ATTR_H

#include "dbc/dbc_pstate.h"

/* BA_DEF_ (rel false) or BA_DEF_REL_ (rel true). */
int dbc_attr_parse_def(struct dbc_pstate *ps, bool rel);
/* BA_DEF_DEF_ and BA_DEF_DEF_REL_. */
int dbc_attr_parse_default(struct dbc_pstate *ps);
/* BA_ (rel false) or BA_REL_ (rel true). */
int dbc_attr_parse_value(struct dbc_pstate *ps, bool rel);

/* Applies GenMsgCycleTime, VFrameFormat (and a length above 8: FD), GenSigStartValue and the
 * System{Message,Signal,Node}LongSymbol names to the finished arrays of db. */
void dbc_attr_apply(struct dbc_db *db);

#endif /* SUSPD_DBC_ATTR_H */
