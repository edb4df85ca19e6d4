/* SPDX-License-Identifier: MIT */
/*
 * dbc_codec.h: what the codec computes for the model at parse time. The codec itself
 * (decode, encode) is the public API in dbc.h. Internal to daemon/dbc/.
 */
#ifndef SUSPD_DBC_CODEC_H
#define SUSPD_DBC_CODEC_H

#include "dbc/dbc.h"

/* Fills sig's private bit layout (priv_*) from its start bit, length and byte order. */
void dbc_codec_layout(struct dbc_signal *sig);

#endif /* SUSPD_DBC_CODEC_H */
