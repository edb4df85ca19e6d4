/* SPDX-License-Identifier: MIT */
/*
 * statefile: the byte format of the daemon's learned-state file. Encodes and decodes a buffer
 * with a magic, a format version, a payload length, the payload (odometer, counters, the
 * advisory's own state blob) and a CRC-32 (IEEE 802.3, reflected, init and xor-out 0xFFFFFFFF;
 * "123456789" -> 0xCBF43926) of every byte before it. Little-endian, independent of host
 * endianness and alignment. Pure: no I/O, no clock, no allocation; the shell writes the file.
 *
 * Layout (offsets in bytes):
 *   0  "SUSPDST1" magic (8)
 *   8  u16 version (STATEFILE_VERSION)
 *  10  u16 reserved, 0
 *  12  u32 payload length P
 *  16  payload: f64 odometer_m, u64 mode_switches, u64 starts, u64 run_time_s,
 *      u64 rx_frames, u64 rx_drops, u64 tx_drops, u64 rx_ignored, u32 adv_len, adv bytes
 *  16+P u32 CRC-32 of bytes 0..16+P-1
 */
#ifndef SUSPD_STATEFILE_H
#define SUSPD_STATEFILE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define STATEFILE_VERSION 1
#define STATEFILE_HEADER  16
#define STATEFILE_FIXED	  (8 + 8 * 7 + 4) /* payload bytes before the advisory blob */
#define STATEFILE_ADV_MAX (1u << 20)

struct statefile_data {
	double odometer_m; /* finite, >= 0 */
	uint64_t mode_switches;
	uint64_t starts;
	uint64_t run_time_s;
	uint64_t rx_frames, rx_drops, tx_drops, rx_ignored;
	const uint8_t *adv; /* the advisory's saved state (adv_state_save), NULL when none */
	size_t adv_len;	    /* 0..STATEFILE_ADV_MAX */
};

/* Bytes statefile_encode() writes for an advisory blob of adv_len bytes. */
size_t statefile_size(size_t adv_len);

/* Writes the file image of d into buf. Returns its length (> 0), -ENOSPC when len is too small,
 * -EINVAL when d is not encodable (odometer negative or not finite, adv_len too large). */
int statefile_encode(const struct statefile_data *d, uint8_t *buf, size_t len);

/*
 * Reads a file image. Returns 0 and fills *ret (ret->adv then points into buf), -EINVAL when it
 * is truncated, has trailing bytes, a wrong magic, a bad CRC or impossible values, or -EPROTO
 * for another version. *ret is written only on success.
 */
int statefile_decode(const uint8_t *buf, size_t len, struct statefile_data *ret);

/* CRC-32 (IEEE) of len bytes. */
uint32_t statefile_crc32(const uint8_t *data, size_t len);

#endif
