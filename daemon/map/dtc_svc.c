/* SPDX-License-Identifier: MIT */
/*
 * dtc_svc: requests, answers, record pages, status text and the fault bits' DTCs of the fault
 * memory service (contract in dtc_svc.h, the protocol in docs/dtc.md). No I/O, no allocation.
 */
#include "map/dtc_svc.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "dbc/dbc.h"

static const char *const dtc_svc_abbr[8] = { "TF",     "TFTOC", "PDTC",	  "CDTC",
					     "TNCSLC", "TFSLC", "TNCTOC", "WIR" };

static const char *const dtc_svc_names[8] = {
	"test_failed",
	"test_failed_this_cycle",
	"pending",
	"confirmed",
	"test_not_completed_since_clear",
	"test_failed_since_clear",
	"test_not_completed_this_cycle",
	"warning_indicator",
};

int dtc_svc_init(struct dtc_svc *s, const struct conf *c, const struct map *m)
{
	const struct dbc_signal *cmd;

	memset(s, 0, sizeof(*s));
	cmd = c->svc_req_cmd.name[0] ? dbc_signal_lookup(m->db, c->svc_req_cmd.name) : NULL;
	if (!m->dtc_svc || !cmd || !m->tx[CONF_FRAME_SERVICE].msg)
		return -ENOTSUP;
	s->map = m;
	s->req_msg = cmd->message;
	s->resp_msg = m->tx[CONF_FRAME_SERVICE].msg;
	s->req_cmd = cmd;
	s->req_seq = c->svc_req_seq.name[0] ? dbc_signal_lookup(m->db, c->svc_req_seq.name) : NULL;
	for (unsigned int k = 0; k < 3; k++) {
		s->req_arg[k] =
			dbc_signal_by_name(s->req_msg, map_dtc_req_name(MAP_RX_SVC_MASK + k));
		if (!s->req_arg[k])
			return -ENOTSUP;
	}
	return 0;
}

int dtc_svc_request(const struct dtc_svc *s, const struct dtc_svc_req *rq, struct map_tx_frame *f)
{
	const struct dbc_message *m = s->req_msg;
	struct dbc_frame pf;
	int r = 0;

	dbc_frame_clear(&pf, m->length);
	r |= dbc_frame_put_raw(&pf, m->length, s->req_cmd, rq->cmd);
	if (s->req_seq)
		r |= dbc_frame_put_raw(&pf, m->length, s->req_seq, rq->seq);
	r |= dbc_frame_put_raw(&pf, m->length, s->req_arg[0], rq->mask);
	r |= dbc_frame_put_raw(&pf, m->length, s->req_arg[1], rq->index);
	r |= dbc_frame_put_raw(&pf, m->length, s->req_arg[2], rq->dtc);
	if (r < 0)
		return -EINVAL;
	f->id = m->id;
	f->flags = (m->extended ? MAP_TX_EXTENDED : 0) | (m->length > 8 ? MAP_TX_FD : 0);
	f->len = (uint8_t)m->length;
	memcpy(f->data, pf.bytes + DBC_FRAME_MARGIN, m->length);
	return 0;
}

bool dtc_svc_is_resp(const struct dtc_svc *s, uint32_t id, bool extended)
{
	return s->resp_msg && s->resp_msg->id == id && s->resp_msg->extended == extended;
}

/*
 * The answer's signals that are always sent, whose raw all-ones is a value (a status byte or
 * mask 0xFF, a counter saturated at 255, every freeze frame flag set), not "not available".
 */
static bool dtc_svc_always_sent(unsigned int i)
{
	return i == MAP_DTC_RESP_MASK || i == MAP_DTC_RESP_AVAIL || i == MAP_DTC_RESP_STATUS ||
	       (i >= MAP_DTC_RESP_REC_STATUS && i <= MAP_DTC_RESP_REC_FF);
}

int dtc_svc_decode(const struct dtc_svc *s, const uint8_t *data, size_t len, struct dtc_svc_resp *a)
{
	const struct map *m = s->map;
	struct dbc_value v;

	if (len != s->resp_msg->length)
		return -EMSGSIZE;
	a->code = dbc_signal_decode(m->out[CONF_OUT_SVC_CODE], data, len, &v) == 0
			  ? (uint8_t)v.raw.u
			  : 0;
	a->have_seq = m->out[CONF_OUT_SVC_SEQ] &&
		      dbc_signal_decode(m->out[CONF_OUT_SVC_SEQ], data, len, &v) == 0;
	a->seq = a->have_seq ? (uint8_t)v.raw.u : 0;
	for (unsigned int i = 0; i < MAP_DTC_RESP_COUNT_SIGS; i++) {
		const struct dbc_signal *sg = m->dtc_out[i];
		uint64_t ones = sg->length_bits >= 64 ? ~0ull : (1ull << sg->length_bits) - 1u;

		a->v[i] = NAN;
		/* the kind is never "not available": its all-ones value is a kind of its own */
		if (dbc_signal_decode(sg, data, len, &v) == 0 &&
		    (!i || dtc_svc_always_sent(i) || v.raw.u != ones))
			a->v[i] = v.phys;
	}
	a->kind = isnan(a->v[MAP_DTC_RESP_KIND]) ? 0xFF : (uint8_t)a->v[MAP_DTC_RESP_KIND];
	if (a->kind < MAP_SVC_DTC_COUNT || a->kind > MAP_SVC_DTC_CLEARED)
		return -ENOMSG;
	return 0;
}

/* A figure of an answer, 0 when not available. */
static uint32_t dtc_svc_u32(double v)
{
	return isnan(v) ? 0 : (uint32_t)v;
}

static uint8_t dtc_svc_u8(double v)
{
	return isnan(v) ? 0 : (uint8_t)v;
}

int dtc_svc_record_page(struct dtc_entry *e, const struct dtc_svc_resp *a)
{
	const double *v = a->v;
	struct dtc_freeze *ff = &e->ff;
	unsigned int flags;

	if (a->code != MAP_DTC_OK || a->kind < MAP_SVC_DTC_STATUS || a->kind > MAP_SVC_DTC_STATE)
		return -EINVAL;
	switch ((enum map_svc_kind)a->kind) {
	case MAP_SVC_DTC_STATUS:
		e->status = dtc_svc_u8(v[MAP_DTC_RESP_REC_STATUS]);
		e->occurrences = dtc_svc_u8(v[MAP_DTC_RESP_REC_OCCUR]);
		e->fail_cycles = dtc_svc_u8(v[MAP_DTC_RESP_REC_FAIL_CYCLES]);
		e->clean_cycles = dtc_svc_u8(v[MAP_DTC_RESP_REC_CLEAN_CYCLES]);
		flags = dtc_svc_u8(v[MAP_DTC_RESP_REC_FF]);
		ff->valid = flags & 1u;
		ff->speed_valid = flags & 2u;
		ff->travel_valid[0] = flags & 4u;
		ff->travel_valid[1] = flags & 8u;
		break;
	case MAP_SVC_DTC_FIRST:
		e->first_cycle = dtc_svc_u32(v[MAP_DTC_RESP_FIRST_CYCLE]);
		e->first_time_s = dtc_svc_u32(v[MAP_DTC_RESP_FIRST_TIME]);
		break;
	case MAP_SVC_DTC_LAST:
		e->last_cycle = dtc_svc_u32(v[MAP_DTC_RESP_LAST_CYCLE]);
		e->last_time_s = dtc_svc_u32(v[MAP_DTC_RESP_LAST_TIME]);
		break;
	case MAP_SVC_DTC_MOTION:
		ff->speed_kph = v[MAP_DTC_RESP_FF_SPEED];
		ff->speed_valid = ff->speed_valid && !isnan(ff->speed_kph);
		ff->travel_mm[0] = v[MAP_DTC_RESP_FF_TRAVEL_F];
		ff->travel_mm[1] = v[MAP_DTC_RESP_FF_TRAVEL_R];
		break;
	case MAP_SVC_DTC_STATE:
		ff->mode = dtc_svc_u8(v[MAP_DTC_RESP_FF_MODE]);
		ff->mode_sel = dtc_svc_u8(v[MAP_DTC_RESP_FF_MODE_SEL]);
		ff->fs_state = dtc_svc_u8(v[MAP_DTC_RESP_FF_FS]);
		ff->bus_state = dtc_svc_u8(v[MAP_DTC_RESP_FF_BUS]);
		ff->oil_c[0] = v[MAP_DTC_RESP_FF_OIL_F];
		ff->oil_c[1] = v[MAP_DTC_RESP_FF_OIL_R];
		/* a one-axle vehicle sends the rear figures as not available */
		ff->n_axles = isnan(ff->oil_c[1]) ? 1 : 2;
		break;
	case MAP_SVC_SAG:
	case MAP_SVC_DTC_COUNT:
	case MAP_SVC_DTC_ENTRY:
	case MAP_SVC_DTC_CLEARED:
		return -EINVAL;
	}
	return a->kind - MAP_SVC_DTC_STATUS;
}

const char *dtc_svc_code_text(uint8_t code)
{
	switch (code) {
	case MAP_DTC_OK:
		return "ok";
	case MAP_DTC_REFUSED_MOVING:
		return "refused: the vehicle is moving (or its speed is unknown)";
	case MAP_DTC_OUT_OF_RANGE:
		return "index or page out of range";
	case MAP_DTC_UNKNOWN:
		return "unknown DTC";
	case MAP_DTC_NO_MEMORY:
		return "suspd keeps no fault memory";
	default:
		return "unexpected answer";
	}
}

const char *dtc_svc_status_abbr(unsigned int bit)
{
	return bit < 8 ? dtc_svc_abbr[bit] : "?";
}

const char *dtc_svc_status_name(unsigned int bit)
{
	return bit < 8 ? dtc_svc_names[bit] : "?";
}

size_t dtc_svc_status_str(uint8_t st, char *buf, size_t len)
{
	size_t n = 0;

	if (len)
		buf[0] = '\0';
	if (!st)
		return (size_t)snprintf(buf, len, "none");
	for (unsigned int b = 0; b < 8; b++) {
		int k;

		if (!(st >> b & 1u))
			continue;
		k = snprintf(n < len ? buf + n : NULL, n < len ? len - n : 0, "%s%s", n ? " " : "",
			     dtc_svc_abbr[b]);
		n += (size_t)k;
	}
	return n;
}

static uint32_t dtc_svc_bits_of(const struct dtc_def *d)
{
	static const uint32_t bus[3] = { CTL_FAULT_BUS_OFF, CTL_FAULT_BUS_PASSIVE,
					 CTL_FAULT_BUS_DOWN };
	uint32_t r, c;

	switch (d->source) {
	case DTC_SRC_SIGNAL:
		r = ctl_fault_of_role(d->arg);
		c = ctl_fault_of_causes(d->cause);
		return r && c ? r | c : 0;
	case DTC_SRC_DAMPER:
		return d->arg == 0 ? CTL_FAULT_DAMPER0 : d->arg == 1 ? CTL_FAULT_DAMPER1 : 0;
	case DTC_SRC_MODE_REQ:
		return CTL_FAULT_MODE_REQ;
	case DTC_SRC_BUS:
		return d->arg < 3 ? bus[d->arg] : 0;
	case DTC_SRC_ACHIEVE:
		return d->arg == 0 ? CTL_FAULT_CMD_NA0 : d->arg == 1 ? CTL_FAULT_CMD_NA1 : 0;
	case DTC_SRC_XCHECK:
		return CTL_FAULT_SPEED_XCHECK;
	default:
		return 0;
	}
}

unsigned int dtc_svc_from_faults(uint32_t fault, unsigned int *idx, unsigned int max)
{
	unsigned int n = 0;

	for (unsigned int i = 0; i < DTC_NUMBER; i++) {
		const struct dtc_def *d = dtc_def(i);
		uint32_t bits = d ? dtc_svc_bits_of(d) : 0;

		if (!bits || (fault & bits) != bits)
			continue;
		if (n < max)
			idx[n] = i;
		n++;
	}
	return n;
}
