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
 *      u64 rx_frames, u64 rx_drops, u64 tx_drops, u64 rx_ignored, u32 adv_len, adv bytes,
 *      then (version 2) records to the end of the payload, each u16 tag, u16 reserved 0,
 *      u32 length L, L bytes (tags STATEFILE_TAG_*; a reader skips tags it does not know)
 *  16+P u32 CRC-32 of bytes 0..16+P-1
 * Version 1 (the first release) has no records; it still decodes. New kinds of saved state
 * are new tags, not new versions.
 */
#ifndef SUSPD_STATEFILE_H
#define SUSPD_STATEFILE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define STATEFILE_VERSION    2
#define STATEFILE_HEADER     16
#define STATEFILE_FIXED	     (8 + 8 * 7 + 4) /* payload bytes before the advisory blob */
#define STATEFILE_ADV_MAX    (1u << 20)
#define STATEFILE_REC_HEADER 8		/* tag, reserved, length */
#define STATEFILE_REC_MAX    8		/* records one file carries */
#define STATEFILE_RECS_MAX   (1u << 16) /* record bytes (headers included) one file carries */
/* The largest file image. */
#define STATEFILE_MAX                                                                              \
	(STATEFILE_HEADER + STATEFILE_FIXED + STATEFILE_ADV_MAX + STATEFILE_RECS_MAX + 4)

/* Record tags. */
enum statefile_tag {
	STATEFILE_TAG_DTC = 1,	/* the fault memory (core/dtc's dtc_save blob) */
	STATEFILE_TAG_MODE = 2, /* the rider's selected mode (map/runner's runner_mode_save) */
};

struct statefile_record {
	uint16_t tag;
	const uint8_t *data; /* len bytes (into the decoded buffer after statefile_decode) */
	size_t len;
};

struct statefile_data {
	double odometer_m; /* finite, >= 0 */
	uint64_t mode_switches;
	uint64_t starts;
	uint64_t run_time_s;
	uint64_t rx_frames, rx_drops, tx_drops, rx_ignored;
	const uint8_t *adv; /* the advisory's saved state (adv_state_save), NULL when none */
	size_t adv_len;	    /* 0..STATEFILE_ADV_MAX */
	struct statefile_record rec[STATEFILE_REC_MAX]; /* in file order */
	unsigned int n_rec;
};

/* Bytes statefile_encode() writes for an advisory blob of adv_len bytes and no records; each
 * record adds statefile_record_size() of its length. */
size_t statefile_size(size_t adv_len);
size_t statefile_record_size(size_t len);

/* The first record with tag in d, or NULL. */
const struct statefile_record *statefile_find(const struct statefile_data *d, uint16_t tag);

/* Writes the file image of d (version STATEFILE_VERSION) into buf. Returns its length (> 0),
 * -ENOSPC when len is too small, -EINVAL when d is not encodable (odometer negative or not
 * finite, adv_len too large, more than STATEFILE_REC_MAX records or STATEFILE_RECS_MAX bytes of
 * them, a record without data). */
int statefile_encode(const struct statefile_data *d, uint8_t *buf, size_t len);

/*
 * Reads a file image of version 1 or 2. Returns 0 and fills *ret (ret->adv and the records'
 * data then point into buf; beyond STATEFILE_REC_MAX records the rest are skipped), -EINVAL
 * when it is truncated, has trailing bytes, a wrong magic, a bad CRC, a torn record or
 * impossible values, or -EPROTO for another version. *ret is written only on success.
 */
int statefile_decode(const uint8_t *buf, size_t len, struct statefile_data *ret);

/* CRC-32 (IEEE) of len bytes. */
uint32_t statefile_crc32(const uint8_t *data, size_t len);

#endif
