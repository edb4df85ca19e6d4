/* SPDX-License-Identifier: MIT */
/*
 * statefile: encode/decode of the learned-state file image (layout in statefile.h). Every
 * multi-byte field is written byte by byte, so the format does not depend on the host.
 */
#include "core/statefile.h"

#include <errno.h>
#include <math.h>
#include <string.h>

#include "util/le.h"

static const uint8_t statefile_magic[8] = { 'S', 'U', 'S', 'P', 'D', 'S', 'T', '1' };

uint32_t statefile_crc32(const uint8_t *data, size_t len)
{
	uint32_t crc = 0xFFFFFFFFu;

	for (size_t i = 0; i < len; i++) {
		crc ^= data[i];
		for (int b = 0; b < 8; b++)
			crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
	}
	return crc ^ 0xFFFFFFFFu;
}

size_t statefile_size(size_t adv_len)
{
	return STATEFILE_HEADER + STATEFILE_FIXED + adv_len + 4;
}

size_t statefile_record_size(size_t len)
{
	return STATEFILE_REC_HEADER + len;
}

const struct statefile_record *statefile_find(const struct statefile_data *d, uint16_t tag)
{
	for (unsigned int i = 0; i < d->n_rec && i < STATEFILE_REC_MAX; i++)
		if (d->rec[i].tag == tag)
			return &d->rec[i];
	return NULL;
}

/* Bytes of d's records with their headers, or 0 with *ok false when they do not encode. */
static size_t statefile_recs_size(const struct statefile_data *d, bool *ok)
{
	size_t n = 0;

	*ok = d->n_rec <= STATEFILE_REC_MAX;
	for (unsigned int i = 0; *ok && i < d->n_rec; i++) {
		if (!d->rec[i].data || d->rec[i].len > STATEFILE_RECS_MAX)
			*ok = false;
		else
			n += statefile_record_size(d->rec[i].len);
	}
	if (n > STATEFILE_RECS_MAX)
		*ok = false;
	return *ok ? n : 0;
}

int statefile_encode(const struct statefile_data *d, uint8_t *buf, size_t len)
{
	size_t off = STATEFILE_HEADER, need, recs;
	const uint64_t u[7] = { d->mode_switches, d->starts,   d->run_time_s, d->rx_frames,
				d->rx_drops,	  d->tx_drops, d->rx_ignored };
	uint64_t odo_bits;
	bool ok;

	recs = statefile_recs_size(d, &ok);
	if (!ok || !isfinite(d->odometer_m) || d->odometer_m < 0.0 ||
	    d->adv_len > STATEFILE_ADV_MAX || (d->adv_len && !d->adv))
		return -EINVAL;
	need = statefile_size(d->adv_len) + recs;
	if (len < need)
		return -ENOSPC;
	memcpy(buf, statefile_magic, sizeof(statefile_magic));
	le_put_u16(buf + 8, STATEFILE_VERSION);
	le_put_u16(buf + 10, 0);
	le_put_u32(buf + 12, (uint32_t)(STATEFILE_FIXED + d->adv_len + recs));
	memcpy(&odo_bits, &d->odometer_m, sizeof(odo_bits));
	le_put_u64(buf + off, odo_bits);
	off += 8;
	for (int i = 0; i < 7; i++, off += 8)
		le_put_u64(buf + off, u[i]);
	le_put_u32(buf + off, (uint32_t)d->adv_len);
	off += 4;
	if (d->adv_len)
		memcpy(buf + off, d->adv, d->adv_len);
	off += d->adv_len;
	for (unsigned int i = 0; i < d->n_rec; i++) {
		le_put_u16(buf + off, d->rec[i].tag);
		le_put_u16(buf + off + 2, 0);
		le_put_u32(buf + off + 4, (uint32_t)d->rec[i].len);
		memcpy(buf + off + STATEFILE_REC_HEADER, d->rec[i].data, d->rec[i].len);
		off += statefile_record_size(d->rec[i].len);
	}
	le_put_u32(buf + off, statefile_crc32(buf, off));
	return (int)need;
}

/* The records of a version 2 payload, from off to end: -EINVAL for a torn one. */
static int statefile_decode_recs(const uint8_t *buf, size_t off, size_t end,
				 struct statefile_data *d)
{
	while (off < end) {
		size_t rlen;

		if (end - off < STATEFILE_REC_HEADER)
			return -EINVAL;
		rlen = le_get_u32(buf + off + 4);
		if (le_get_u16(buf + off + 2) != 0 || rlen > end - off - STATEFILE_REC_HEADER)
			return -EINVAL;
		if (d->n_rec < STATEFILE_REC_MAX)
			d->rec[d->n_rec++] = (struct statefile_record){
				.tag = le_get_u16(buf + off),
				.data = buf + off + STATEFILE_REC_HEADER,
				.len = rlen,
			};
		off += statefile_record_size(rlen);
	}
	return 0;
}

int statefile_decode(const uint8_t *buf, size_t len, struct statefile_data *ret)
{
	struct statefile_data d;
	uint64_t odo_bits, u[7];
	size_t off = STATEFILE_HEADER, plen;
	uint16_t version;

	if (len < statefile_size(0) || memcmp(buf, statefile_magic, sizeof(statefile_magic)))
		return -EINVAL;
	plen = le_get_u32(buf + 12);
	if (plen < STATEFILE_FIXED ||
	    plen > STATEFILE_FIXED + STATEFILE_ADV_MAX + STATEFILE_RECS_MAX ||
	    len != STATEFILE_HEADER + plen + 4)
		return -EINVAL;
	if (le_get_u32(buf + STATEFILE_HEADER + plen) !=
	    statefile_crc32(buf, STATEFILE_HEADER + plen))
		return -EINVAL;
	version = le_get_u16(buf + 8);
	if (version != 1 && version != STATEFILE_VERSION)
		return -EPROTO;
	memset(&d, 0, sizeof(d));
	odo_bits = le_get_u64(buf + off);
	off += 8;
	memcpy(&d.odometer_m, &odo_bits, sizeof(odo_bits));
	for (int i = 0; i < 7; i++, off += 8)
		u[i] = le_get_u64(buf + off);
	d.adv_len = le_get_u32(buf + off);
	off += 4;
	if (!isfinite(d.odometer_m) || d.odometer_m < 0.0 || d.adv_len > STATEFILE_ADV_MAX ||
	    d.adv_len > plen - STATEFILE_FIXED ||
	    (version == 1 && d.adv_len != plen - STATEFILE_FIXED))
		return -EINVAL;
	d.mode_switches = u[0];
	d.starts = u[1];
	d.run_time_s = u[2];
	d.rx_frames = u[3];
	d.rx_drops = u[4];
	d.tx_drops = u[5];
	d.rx_ignored = u[6];
	d.adv = d.adv_len ? buf + off : NULL;
	off += d.adv_len;
	if (statefile_decode_recs(buf, off, STATEFILE_HEADER + plen, &d) < 0)
		return -EINVAL;
	*ret = d;
	return 0;
}
