/* SPDX-License-Identifier: MIT */
/*
 * e2e: CRC-8 SAE J1850, CRC-8H2F and the AUTOSAR profile-1 style protect/check. Owns only
 * the arithmetic and the receiver's sequence logic; it does not decide what a status means for
 * a signal (the control core does). No I/O, no clock, no allocation.
 */
#include "core/e2e.h"

#include <errno.h>

static uint8_t crc8_update(uint8_t crc, uint8_t poly, const uint8_t *data, size_t len)
{
	for (size_t i = 0; i < len; i++) {
		crc ^= data[i];
		for (int b = 0; b < 8; b++)
			crc = (crc & 0x80u) ? (uint8_t)((crc << 1) ^ poly) : (uint8_t)(crc << 1);
	}
	return crc;
}

uint8_t e2e_crc8_j1850_update(uint8_t crc, const uint8_t *data, size_t len)
{
	return crc8_update(crc, 0x1Du, data, len);
}

uint8_t e2e_crc8_h2f_update(uint8_t crc, const uint8_t *data, size_t len)
{
	return crc8_update(crc, 0x2Fu, data, len);
}

uint8_t e2e_crc8_j1850(const uint8_t *data, size_t len)
{
	return (uint8_t)(e2e_crc8_j1850_update(0xFFu, data, len) ^ 0xFFu);
}

uint8_t e2e_crc8_h2f(const uint8_t *data, size_t len)
{
	return (uint8_t)(e2e_crc8_h2f_update(0xFFu, data, len) ^ 0xFFu);
}

int e2e_p1_config_check(const struct e2e_p1_config *cfg)
{
	if (cfg->len_bytes < 2 || cfg->len_bytes > 64)
		return -EINVAL;
	if (cfg->crc_offset_bits % 8 || cfg->counter_offset_bits % 4)
		return -EINVAL;
	if (cfg->crc_offset_bits / 8 >= cfg->len_bytes ||
	    cfg->counter_offset_bits / 8 >= cfg->len_bytes)
		return -EINVAL;
	if (cfg->counter_offset_bits / 8 == cfg->crc_offset_bits / 8)
		return -EINVAL;
	if (cfg->max_delta_counter < 1 || cfg->max_delta_counter > E2E_P1_COUNTER_MAX)
		return -EINVAL;
	switch ((enum e2e_p1_id_mode)cfg->id_mode) {
	case E2E_P1_ID_BOTH:
	case E2E_P1_ID_ALT:
	case E2E_P1_ID_LOW:
		return 0;
	}
	return -EINVAL;
}

static uint8_t get_counter(const struct e2e_p1_config *cfg, const uint8_t *data)
{
	uint8_t byte = data[cfg->counter_offset_bits / 8];

	return (cfg->counter_offset_bits % 8) ? (uint8_t)(byte >> 4) : (uint8_t)(byte & 0x0Fu);
}

static void set_counter(const struct e2e_p1_config *cfg, uint8_t *data, uint8_t counter)
{
	uint8_t *byte = &data[cfg->counter_offset_bits / 8];

	if (cfg->counter_offset_bits % 8)
		*byte = (uint8_t)((*byte & 0x0Fu) | (uint8_t)(counter << 4));
	else
		*byte = (uint8_t)((*byte & 0xF0u) | (counter & 0x0Fu));
}

uint8_t e2e_p1_crc(const struct e2e_p1_config *cfg, const uint8_t *data)
{
	uint8_t id[2] = { (uint8_t)(cfg->data_id & 0xFFu), (uint8_t)(cfg->data_id >> 8) };
	size_t crc_pos = cfg->crc_offset_bits / 8;
	uint8_t crc = 0x00u;

	switch ((enum e2e_p1_id_mode)cfg->id_mode) {
	case E2E_P1_ID_BOTH:
		crc = e2e_crc8_j1850_update(crc, id, 2);
		break;
	case E2E_P1_ID_ALT:
		crc = e2e_crc8_j1850_update(crc, &id[get_counter(cfg, data) & 1u], 1);
		break;
	case E2E_P1_ID_LOW:
		crc = e2e_crc8_j1850_update(crc, id, 1);
		break;
	}
	crc = e2e_crc8_j1850_update(crc, data, crc_pos);
	crc = e2e_crc8_j1850_update(crc, data + crc_pos + 1, cfg->len_bytes - crc_pos - 1);
	return crc; /* final xor 0x00 */
}

int e2e_p1_protect(const struct e2e_p1_config *cfg, uint8_t *data, size_t len, uint8_t *counter)
{
	if (len < cfg->len_bytes || *counter > E2E_P1_COUNTER_MAX)
		return -EINVAL;
	set_counter(cfg, data, *counter);
	data[cfg->crc_offset_bits / 8] = e2e_p1_crc(cfg, data);
	*counter = (uint8_t)((*counter + 1u) % (E2E_P1_COUNTER_MAX + 1u));
	return 0;
}

void e2e_p1_rx_init(struct e2e_p1_rx *rx)
{
	*rx = (struct e2e_p1_rx){ 0 };
}

enum e2e_status e2e_p1_check(const struct e2e_p1_config *cfg, struct e2e_p1_rx *rx,
			     const uint8_t *data, size_t len, uint64_t rx_us)
{
	uint8_t counter, delta;

	if (len < cfg->len_bytes || data[cfg->crc_offset_bits / 8] != e2e_p1_crc(cfg, data)) {
		rx->n_crc++;
		return E2E_STATUS_CRC_ERROR;
	}
	counter = get_counter(cfg, data);
	if (counter > E2E_P1_COUNTER_MAX) {
		rx->n_wrong_seq++;
		return E2E_STATUS_WRONG_SEQUENCE;
	}
	rx->last_ok_us = rx_us;
	if (!rx->synced) {
		rx->synced = true;
		rx->last_counter = counter;
		rx->n_ok++;
		return E2E_STATUS_OK;
	}
	delta = (uint8_t)((counter + (E2E_P1_COUNTER_MAX + 1u) - rx->last_counter) %
			  (E2E_P1_COUNTER_MAX + 1u));
	rx->last_counter = counter;
	if (delta == 0) {
		rx->n_repeated++;
		return E2E_STATUS_REPEATED;
	}
	if (delta == 1) {
		rx->n_ok++;
		return E2E_STATUS_OK;
	}
	if (delta <= cfg->max_delta_counter) {
		rx->n_lost++;
		return E2E_STATUS_LOST;
	}
	rx->n_wrong_seq++;
	return E2E_STATUS_WRONG_SEQUENCE;
}

enum e2e_status e2e_p1_poll(const struct e2e_p1_config *cfg, struct e2e_p1_rx *rx, uint64_t now_us)
{
	if (!cfg->timeout_us || !rx->synced || now_us < rx->last_ok_us ||
	    now_us - rx->last_ok_us < cfg->timeout_us)
		return E2E_STATUS_NONE;
	rx->synced = false;
	rx->n_timeout++;
	return E2E_STATUS_TIMEOUT;
}

const char *e2e_status_name(unsigned int status)
{
	static const char *const names[] = {
		[E2E_STATUS_NONE] = "none",	    [E2E_STATUS_OK] = "ok",
		[E2E_STATUS_REPEATED] = "repeated", [E2E_STATUS_WRONG_SEQUENCE] = "wrong sequence",
		[E2E_STATUS_LOST] = "lost",	    [E2E_STATUS_CRC_ERROR] = "crc error",
		[E2E_STATUS_TIMEOUT] = "timeout",
	};

	if (status < sizeof(names) / sizeof(names[0]))
		return names[status];
	return "unknown";
}
