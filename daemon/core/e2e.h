/* SPDX-License-Identifier: MIT */
/*
 * e2e: end-to-end protection shared by the DBC binding, the shell and the simulator: the CRC-8
 * SAE J1850 and CRC-8H2F checksums and an AUTOSAR profile-1 style protect/check (4-bit counter
 * 0..14, 16-bit data id, CRC-8 SAE J1850 with start value 0x00 and final xor 0x00). Pure: the
 * receiver state is caller-owned, time is passed in; no I/O, no clock, no allocation.
 * Frames are byte arrays (works for classic CAN and CAN FD); no unaligned access.
 */
#ifndef SUSPD_E2E_H
#define SUSPD_E2E_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* Result of a receive check. The numbers are part of struct ctl_sample's contract. */
enum e2e_status {
	E2E_STATUS_NONE = 0,	       /* the frame has no E2E protection (or nothing checked) */
	E2E_STATUS_OK = 1,	       /* CRC good, counter = previous + 1 (or first after sync) */
	E2E_STATUS_REPEATED = 2,       /* CRC good, same counter as before: drop as a duplicate */
	E2E_STATUS_WRONG_SEQUENCE = 3, /* CRC good, counter jump > max_delta_counter or invalid */
	E2E_STATUS_LOST = 4,	  /* CRC good, 2..max_delta_counter: some frames lost, use it */
	E2E_STATUS_CRC_ERROR = 5, /* CRC wrong (or frame too short): do not use */
	E2E_STATUS_TIMEOUT = 6,	  /* no valid frame for timeout_us (from e2e_p1_poll) */
};

/* How the 16-bit data id enters the CRC. */
enum e2e_p1_id_mode {
	E2E_P1_ID_BOTH = 0, /* low byte then high byte, every frame */
	E2E_P1_ID_ALT = 1,  /* low byte when the counter is even, high byte when odd */
	E2E_P1_ID_LOW = 2,  /* low byte only */
};

#define E2E_P1_COUNTER_MAX 14 /* counters run 0..14; 15 is invalid */

struct e2e_p1_config {
	uint16_t data_id;
	uint8_t id_mode;	      /* enum e2e_p1_id_mode */
	uint8_t max_delta_counter;    /* largest accepted jump, 1..14 (1 = no loss tolerated) */
	uint16_t len_bytes;	      /* protected frame length, 2..64 */
	uint16_t crc_offset_bits;     /* CRC byte position in bits, a multiple of 8 */
	uint16_t counter_offset_bits; /* counter nibble position in bits, a multiple of 4 */
	uint32_t timeout_us;	      /* no valid frame for this long: timeout; 0 = never */
};

/* Receiver state, caller-owned; zero it (or call e2e_p1_rx_init) before the first frame. */
struct e2e_p1_rx {
	uint64_t last_ok_us; /* receive time of the last frame with a good CRC */
	uint8_t last_counter;
	bool synced; /* false until the first good frame and after a timeout */
	uint32_t n_ok, n_repeated, n_wrong_seq, n_lost, n_crc, n_timeout; /* counts since init */
};

/* CRC-8 SAE J1850: poly 0x1D, init 0xFF, xor-out 0xFF ("123456789" -> 0x4B). */
uint8_t e2e_crc8_j1850(const uint8_t *data, size_t len);
/* CRC-8H2F (AUTOSAR): poly 0x2F, init 0xFF, xor-out 0xFF ("123456789" -> 0xDF). */
uint8_t e2e_crc8_h2f(const uint8_t *data, size_t len);
/* Raw register updates (no init, no xor) for chaining; crc is the running register. */
uint8_t e2e_crc8_j1850_update(uint8_t crc, const uint8_t *data, size_t len);
uint8_t e2e_crc8_h2f_update(uint8_t crc, const uint8_t *data, size_t len);

/* -EINVAL when cfg is inconsistent (offsets outside len_bytes, overlapping, bad mode). */
int e2e_p1_config_check(const struct e2e_p1_config *cfg);

/*
 * Profile-1 CRC of data (len >= cfg->len_bytes) for the counter found in it: data id bytes,
 * then every byte but the CRC byte. cfg must pass e2e_p1_config_check().
 */
uint8_t e2e_p1_crc(const struct e2e_p1_config *cfg, const uint8_t *data);

/*
 * Sender: write *counter into the counter nibble, then the CRC; advance *counter (14 -> 0).
 * Returns 0, or -EINVAL when len < cfg->len_bytes or *counter > 14.
 */
int e2e_p1_protect(const struct e2e_p1_config *cfg, uint8_t *data, size_t len, uint8_t *counter);

void e2e_p1_rx_init(struct e2e_p1_rx *rx);

/*
 * Receiver: check one frame received at rx_us and update rx. Returns the status; only OK and
 * LOST mean "use the data". A wrong sequence resynchronises on the counter received.
 */
enum e2e_status e2e_p1_check(const struct e2e_p1_config *cfg, struct e2e_p1_rx *rx,
			     const uint8_t *data, size_t len, uint64_t rx_us);

/*
 * Receiver, no frame: E2E_STATUS_TIMEOUT when synced and now_us - last_ok_us >= timeout_us (the
 * receiver then resynchronises on the next good frame), else E2E_STATUS_NONE.
 */
enum e2e_status e2e_p1_poll(const struct e2e_p1_config *cfg, struct e2e_p1_rx *rx, uint64_t now_us);

/* Name for reports ("ok", "repeated", ...); never NULL. */
const char *e2e_status_name(unsigned int status);

#endif /* SUSPD_E2E_H */
