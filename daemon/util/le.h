/* SPDX-License-Identifier: MIT */
/*
 * le: little-endian byte access for the pure rings' file formats (the state file, the fault
 * memory's blob), byte by byte, so a format does not depend on the host's endianness or
 * alignment. Header only; includes nothing of the project.
 */
#ifndef SUSPD_LE_H
#define SUSPD_LE_H

#include <stdint.h>
#include <string.h>

static inline void le_put_u16(uint8_t *p, uint16_t v)
{
	p[0] = (uint8_t)v;
	p[1] = (uint8_t)(v >> 8);
}

static inline void le_put_u32(uint8_t *p, uint32_t v)
{
	for (int i = 0; i < 4; i++)
		p[i] = (uint8_t)(v >> (8 * i));
}

static inline void le_put_u64(uint8_t *p, uint64_t v)
{
	for (int i = 0; i < 8; i++)
		p[i] = (uint8_t)(v >> (8 * i));
}

/* An IEEE 754 double by its bit pattern. */
static inline void le_put_f64(uint8_t *p, double v)
{
	uint64_t bits;

	memcpy(&bits, &v, sizeof(bits));
	le_put_u64(p, bits);
}

static inline uint16_t le_get_u16(const uint8_t *p)
{
	return (uint16_t)(p[0] | (uint16_t)p[1] << 8);
}

static inline uint32_t le_get_u32(const uint8_t *p)
{
	uint32_t v = 0;

	for (int i = 3; i >= 0; i--)
		v = v << 8 | p[i];
	return v;
}

static inline uint64_t le_get_u64(const uint8_t *p)
{
	uint64_t v = 0;

	for (int i = 7; i >= 0; i--)
		v = v << 8 | p[i];
	return v;
}

static inline double le_get_f64(const uint8_t *p)
{
	uint64_t bits = le_get_u64(p);
	double v;

	memcpy(&v, &bits, sizeof(v));
	return v;
}

#endif
