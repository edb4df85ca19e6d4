/* SPDX-License-Identifier: MIT */
/*
 * statefile: encode/decode of the learned-state file image (layout in statefile.h). Every
 * multi-byte field is written byte by byte, so the format does not depend on the host.
 */
#include "core/statefile.h"

#include <errno.h>
#include <math.h>
#include <string.h>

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

static void put_u16(uint8_t *p, uint16_t v)
{
	p[0] = (uint8_t)v;
	p[1] = (uint8_t)(v >> 8);
}

static void put_u32(uint8_t *p, uint32_t v)
{
	for (int i = 0; i < 4; i++)
		p[i] = (uint8_t)(v >> (8 * i));
}

static void put_u64(uint8_t *p, uint64_t v)
{
	for (int i = 0; i < 8; i++)
		p[i] = (uint8_t)(v >> (8 * i));
}

static uint16_t get_u16(const uint8_t *p)
{
	return (uint16_t)(p[0] | (uint16_t)p[1] << 8);
}

static uint32_t get_u32(const uint8_t *p)
{
	uint32_t v = 0;

	for (int i = 3; i >= 0; i--)
		v = v << 8 | p[i];
	return v;
}

static uint64_t get_u64(const uint8_t *p)
{
	uint64_t v = 0;

	for (int i = 7; i >= 0; i--)
		v = v << 8 | p[i];
	return v;
}

size_t statefile_size(size_t adv_len)
{
	return STATEFILE_HEADER + STATEFILE_FIXED + adv_len + 4;
}

int statefile_encode(const struct statefile_data *d, uint8_t *buf, size_t len)
{
	size_t need = statefile_size(d->adv_len), off = STATEFILE_HEADER;
	const uint64_t u[7] = { d->mode_switches, d->starts,   d->run_time_s, d->rx_frames,
				d->rx_drops,	  d->tx_drops, d->rx_ignored };
	uint64_t odo_bits;

	if (!isfinite(d->odometer_m) || d->odometer_m < 0.0 || d->adv_len > STATEFILE_ADV_MAX ||
	    (d->adv_len && !d->adv))
		return -EINVAL;
	if (len < need)
		return -ENOSPC;
	memcpy(buf, statefile_magic, sizeof(statefile_magic));
	put_u16(buf + 8, STATEFILE_VERSION);
	put_u16(buf + 10, 0);
	put_u32(buf + 12, (uint32_t)(STATEFILE_FIXED + d->adv_len));
	memcpy(&odo_bits, &d->odometer_m, sizeof(odo_bits));
	put_u64(buf + off, odo_bits);
	off += 8;
	for (int i = 0; i < 7; i++, off += 8)
		put_u64(buf + off, u[i]);
	put_u32(buf + off, (uint32_t)d->adv_len);
	off += 4;
	if (d->adv_len)
		memcpy(buf + off, d->adv, d->adv_len);
	off += d->adv_len;
	put_u32(buf + off, statefile_crc32(buf, off));
	return (int)need;
}

int statefile_decode(const uint8_t *buf, size_t len, struct statefile_data *ret)
{
	struct statefile_data d;
	uint64_t odo_bits, u[7];
	size_t off = STATEFILE_HEADER, plen;

	if (len < statefile_size(0) || memcmp(buf, statefile_magic, sizeof(statefile_magic)))
		return -EINVAL;
	plen = get_u32(buf + 12);
	if (plen < STATEFILE_FIXED || plen > STATEFILE_FIXED + STATEFILE_ADV_MAX ||
	    len != STATEFILE_HEADER + plen + 4)
		return -EINVAL;
	if (get_u32(buf + STATEFILE_HEADER + plen) != statefile_crc32(buf, STATEFILE_HEADER + plen))
		return -EINVAL;
	if (get_u16(buf + 8) != STATEFILE_VERSION)
		return -EPROTO;
	memset(&d, 0, sizeof(d));
	odo_bits = get_u64(buf + off);
	off += 8;
	memcpy(&d.odometer_m, &odo_bits, sizeof(odo_bits));
	for (int i = 0; i < 7; i++, off += 8)
		u[i] = get_u64(buf + off);
	d.adv_len = get_u32(buf + off);
	off += 4;
	if (!isfinite(d.odometer_m) || d.odometer_m < 0.0 || d.adv_len != plen - STATEFILE_FIXED)
		return -EINVAL;
	d.mode_switches = u[0];
	d.starts = u[1];
	d.run_time_s = u[2];
	d.rx_frames = u[3];
	d.rx_drops = u[4];
	d.tx_drops = u[5];
	d.rx_ignored = u[6];
	d.adv = d.adv_len ? buf + off : NULL;
	*ret = d;
	return 0;
}
