/* SPDX-License-Identifier: MIT */
/*
 * dbc_model.h: the model built once every statement is read. Internal to daemon/dbc/.
 */
#ifndef SUSPD_DBC_MODEL_H
#define SUSPD_DBC_MODEL_H

#include "dbc/dbc_pstate.h"

/* Resolves multiplexing, lays out signals, checks overlaps, applies attributes, builds the
 * indices and moves the arrays into ps->db. 0 or -1 (ps->diag.error set). */
int dbc_model_finish(struct dbc_pstate *ps);

#endif /* SUSPD_DBC_MODEL_H */
