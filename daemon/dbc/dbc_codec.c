/* SPDX-License-Identifier: MIT */
/*
 * dbc_codec.c: bit-exact signal extraction and insertion for Intel and Motorola fields of 1
 * to 64 bits, two's complement and IEEE float/double, scaling, and whole-frame decode with
 * (cascaded) multiplexing. Works on a zero-padded copy of the payload on the stack so every
 * field is one or two 64-bit windows; no alignment is assumed. Never allocates, never
 * touches anything but its arguments.
 */
#include "dbc/dbc_codec.h"

#include <errno.h>
#include <math.h>
#include <string.h>

/* The payload sits at PAD in an 8 + 64 + 8 byte buffer (struct dbc_frame has this layout). */
#define DBC_PAD DBC_FRAME_MARGIN
#define DBC_BUF (DBC_PAD + DBC_MAX_FRAME_BYTES + 8)
_Static_assert(sizeof(struct dbc_frame) == DBC_BUF, "struct dbc_frame is the codec's buffer");

static inline uint64_t dbc_load_le64(const uint8_t *p)
{
	return (uint64_t)p[0] | (uint64_t)p[1] << 8 | (uint64_t)p[2] << 16 | (uint64_t)p[3] << 24 |
	       (uint64_t)p[4] << 32 | (uint64_t)p[5] << 40 | (uint64_t)p[6] << 48 |
	       (uint64_t)p[7] << 56;
}

static inline uint64_t dbc_load_be64(const uint8_t *p)
{
	return (uint64_t)p[7] | (uint64_t)p[6] << 8 | (uint64_t)p[5] << 16 | (uint64_t)p[4] << 24 |
	       (uint64_t)p[3] << 32 | (uint64_t)p[2] << 40 | (uint64_t)p[1] << 48 |
	       (uint64_t)p[0] << 56;
}

static inline void dbc_store_le64(uint8_t *p, uint64_t v)
{
	for (int i = 0; i < 8; i++)
		p[i] = (uint8_t)(v >> (8 * i));
}

static inline void dbc_store_be64(uint8_t *p, uint64_t v)
{
	for (int i = 0; i < 8; i++)
		p[7 - i] = (uint8_t)(v >> (8 * i));
}

void dbc_codec_layout(struct dbc_signal *sig)
{
	uint32_t len = sig->length_bits;

	sig->priv_mask = len >= 64 ? ~0ull : (1ull << len) - 1;
	if (sig->byte_order == DBC_ORDER_INTEL) {
		uint32_t lsb = sig->start_bit;

		sig->priv_shift = (uint8_t)(lsb % 8);
		sig->priv_word_byte = (uint16_t)(DBC_PAD + lsb / 8);
		sig->priv_end_byte = (lsb + len - 1) / 8 + 1;
	} else {
		uint32_t s = sig->start_bit;
		uint32_t msb_be = (s / 8) * 8 + (7 - s % 8);
		uint32_t lsb_be = msb_be + len - 1;

		sig->priv_shift = (uint8_t)(7 - lsb_be % 8);
		/* lsb_be / 8 >= 0, so the window starts at PAD - 7 or later. */
		sig->priv_word_byte = (uint16_t)(DBC_PAD + lsb_be / 8 - 7);
		sig->priv_end_byte = lsb_be / 8 + 1;
	}
	sig->priv_wide = sig->priv_shift + len > 64;
}

/* buf is the padded payload; the caller checked priv_end_byte. */
static inline uint64_t dbc_extract(const struct dbc_signal *sig, const uint8_t *buf)
{
	const uint8_t *w = buf + sig->priv_word_byte;
	uint64_t v;

	if (sig->byte_order == DBC_ORDER_INTEL) {
		v = dbc_load_le64(w) >> sig->priv_shift;
		if (sig->priv_wide)
			v |= (uint64_t)w[8] << (64 - sig->priv_shift);
	} else {
		v = dbc_load_be64(w) >> sig->priv_shift;
		if (sig->priv_wide)
			v |= (uint64_t)w[-1] << (64 - sig->priv_shift);
	}
	return v & sig->priv_mask;
}

static inline void dbc_scale(const struct dbc_signal *sig, uint64_t bits, struct dbc_value *ret)
{
	ret->signal = sig;
	switch (sig->value_type) {
	case DBC_VALUE_FLOAT: {
		uint32_t b32 = (uint32_t)bits;
		float f;

		memcpy(&f, &b32, sizeof(f));
		ret->raw.u = bits;
		ret->phys = (double)f * sig->factor + sig->offset;
		return;
	}
	case DBC_VALUE_DOUBLE: {
		double d;

		memcpy(&d, &bits, sizeof(d));
		ret->raw.u = bits;
		ret->phys = d * sig->factor + sig->offset;
		return;
	}
	case DBC_VALUE_INT:
		break;
	}
	if (sig->is_signed) {
		uint64_t m = 1ull << (sig->length_bits - 1);
		int64_t s = (int64_t)((bits ^ m) - m);

		ret->raw.s = s;
		ret->phys = (double)s * sig->factor + sig->offset;
	} else {
		ret->raw.u = bits;
		ret->phys = (double)bits * sig->factor + sig->offset;
	}
}

/* Only the pads and the bytes after len are zeroed: every window is masked to its field,
 * and the field itself lies within len. */
static inline void dbc_pad_copy(uint8_t *buf, const uint8_t *data, size_t len)
{
	if (len > DBC_MAX_FRAME_BYTES)
		len = DBC_MAX_FRAME_BYTES;
	memset(buf, 0, DBC_PAD);
	if (len == 8) {
		memcpy(buf + DBC_PAD, data, 8);
	} else {
		memcpy(buf + DBC_PAD, data, len);
	}
	memset(buf + DBC_PAD + len, 0, 8);
}

int dbc_signal_decode(const struct dbc_signal *sig, const uint8_t *data, size_t len,
		      struct dbc_value *ret)
{
	uint8_t buf[DBC_BUF];

	if (sig->priv_end_byte > len || sig->priv_end_byte > DBC_MAX_FRAME_BYTES)
		return -ERANGE;
	dbc_pad_copy(buf, data, sig->priv_end_byte);
	dbc_scale(sig, dbc_extract(sig, buf), ret);
	return 0;
}

/* The integer part of a switch's physical value; false if it has none. */
static inline bool dbc_switch_value(double phys, int64_t *ret)
{
	if (!(phys > -9.2e18 && phys < 9.2e18))
		return false;
	*ret = (int64_t)phys;
	return true;
}

static bool dbc_in_ranges(const struct dbc_mux_range *r, uint32_t n, int64_t v)
{
	for (uint32_t i = 0; i < n; i++)
		if (v >= r[i].lo && v <= r[i].hi)
			return true;
	return false;
}

/* Is a switch value one that the DBC knows (selects a signal, or has a VAL_ entry)? */
static bool dbc_switch_known(const struct dbc_signal *sw, int64_t v)
{
	if (dbc_in_ranges(sw->priv_select, sw->priv_n_select, v))
		return true;
	return dbc_value_text(sw, v) != NULL;
}

static const struct dbc_value *dbc_find_out(const struct dbc_value *out, size_t n,
					    const struct dbc_signal *sig)
{
	while (n--)
		if (out[n].signal == sig)
			return &out[n];
	return NULL;
}

int dbc_decode_frame(const struct dbc_message *msg, const uint8_t *data, size_t len,
		     struct dbc_value *out, size_t cap, size_t *ret_n)
{
	uint8_t buf[DBC_BUF];
	size_t n = 0;
	int rc = 0;

	*ret_n = 0;
	if (len < msg->length)
		return -EMSGSIZE;
	if (msg->priv_needed_bytes > msg->length || msg->priv_needed_bytes > len)
		return -ERANGE;
	dbc_pad_copy(buf, data, len);
	if (!msg->priv_has_mux) {
		if (cap < msg->n_signals)
			return -ENOBUFS;
		for (uint32_t i = 0; i < msg->n_signals; i++) {
			const struct dbc_signal *sig = &msg->signals[i];

			dbc_scale(sig, dbc_extract(sig, buf), &out[i]);
		}
		*ret_n = msg->n_signals;
		return 0;
	}
	for (uint32_t k = 0; k < msg->n_signals; k++) {
		const struct dbc_signal *sig = &msg->signals[msg->priv_order[k]];
		int64_t v;

		if (sig->mux_role == DBC_MUX_MULTIPLEXED ||
		    sig->mux_role == DBC_MUX_MULTIPLEXED_SWITCH) {
			const struct dbc_value *sw =
				sig->mux_switch ? dbc_find_out(out, n, sig->mux_switch) : NULL;

			if (!sig->mux_switch || !sw || !dbc_switch_value(sw->phys, &v) ||
			    !dbc_in_ranges(sig->mux_ranges, sig->n_mux_ranges, v))
				continue;
		}
		if (n == cap)
			return -ENOBUFS;
		dbc_scale(sig, dbc_extract(sig, buf), &out[n]);
		if (sig->priv_n_select &&
		    (!dbc_switch_value(out[n].phys, &v) || !dbc_switch_known(sig, v)))
			rc = -ENOENT;
		n++;
	}
	*ret_n = n;
	return rc;
}

/* Inserts raw into the signal's bits of a padded buffer (payload at DBC_PAD), in place. */
static void dbc_insert(const struct dbc_signal *sig, uint64_t raw, uint8_t *buf)
{
	uint64_t v = raw & sig->priv_mask, m = sig->priv_mask;
	uint8_t *w = buf + sig->priv_word_byte;

	if (sig->byte_order == DBC_ORDER_INTEL) {
		uint64_t x = dbc_load_le64(w);

		x = (x & ~(m << sig->priv_shift)) | (v << sig->priv_shift);
		dbc_store_le64(w, x);
		if (sig->priv_wide) {
			unsigned r = 64 - sig->priv_shift;

			w[8] = (uint8_t)((w[8] & ~(m >> r)) | (v >> r));
		}
	} else {
		uint64_t x = dbc_load_be64(w);

		x = (x & ~(m << sig->priv_shift)) | (v << sig->priv_shift);
		dbc_store_be64(w, x);
		if (sig->priv_wide) {
			unsigned r = 64 - sig->priv_shift;

			w[-1] = (uint8_t)((w[-1] & ~(m >> r)) | (v >> r));
		}
	}
}

int dbc_encode_raw(const struct dbc_signal *sig, uint64_t raw, uint8_t *data, size_t len)
{
	uint8_t buf[DBC_BUF];
	size_t n = sig->priv_end_byte;

	if (n > len || n > DBC_MAX_FRAME_BYTES)
		return -ERANGE;
	dbc_pad_copy(buf, data, n);
	dbc_insert(sig, raw, buf);
	memcpy(data, buf + DBC_PAD, n);
	return 0;
}

void dbc_frame_clear(struct dbc_frame *f, size_t len)
{
	if (len > DBC_MAX_FRAME_BYTES)
		len = DBC_MAX_FRAME_BYTES;
	memset(f->bytes, 0, DBC_PAD + len + 8);
}

int dbc_frame_put_raw(struct dbc_frame *f, size_t len, const struct dbc_signal *sig, uint64_t raw)
{
	if (sig->priv_end_byte > len || sig->priv_end_byte > DBC_MAX_FRAME_BYTES)
		return -ERANGE;
	dbc_insert(sig, raw, f->bytes);
	return 0;
}

/* Physical to raw integer bits: round half away from zero, clamp to the raw range. */
static uint64_t dbc_to_raw_int(const struct dbc_signal *sig, double x, int *clamped)
{
	unsigned len = sig->length_bits;

	x = round(x);
	if (sig->is_signed) {
		double lo = -ldexp(1.0, (int)len - 1), hi = ldexp(1.0, (int)len - 1);

		if (x < lo) {
			*clamped = DBC_ENCODE_CLAMPED;
			return 0 - ((uint64_t)1 << (len - 1));
		}
		if (x >= hi) {
			*clamped = DBC_ENCODE_CLAMPED;
			return ((uint64_t)1 << (len - 1)) - 1;
		}
		return (uint64_t)(int64_t)x;
	}
	if (x < 0) {
		*clamped = DBC_ENCODE_CLAMPED;
		return 0;
	}
	if (x >= ldexp(1.0, (int)len)) {
		*clamped = DBC_ENCODE_CLAMPED;
		return sig->priv_mask;
	}
	return (uint64_t)x;
}

/* Physical value to the signal's raw bits: 0, DBC_ENCODE_CLAMPED or -EDOM (NaN). */
static int dbc_phys_bits(const struct dbc_signal *sig, double phys, uint64_t *ret_bits)
{
	int clamped = 0;
	uint64_t bits;
	double x;

	if (isnan(phys))
		return -EDOM;
	if (sig->min < sig->max) {
		if (phys < sig->min) {
			phys = sig->min;
			clamped = DBC_ENCODE_CLAMPED;
		} else if (phys > sig->max) {
			phys = sig->max;
			clamped = DBC_ENCODE_CLAMPED;
		}
	}
	x = sig->factor != 0 ? (phys - sig->offset) / sig->factor : 0;
	switch (sig->value_type) {
	case DBC_VALUE_FLOAT: {
		float f = (float)x;
		uint32_t b32;

		memcpy(&b32, &f, sizeof(b32));
		bits = b32;
		break;
	}
	case DBC_VALUE_DOUBLE:
		memcpy(&bits, &x, sizeof(bits));
		break;
	case DBC_VALUE_INT:
	default:
		if (isnan(x))
			return -EDOM;
		bits = dbc_to_raw_int(sig, x, &clamped);
		break;
	}
	*ret_bits = bits;
	return clamped;
}

/* Physical value to bits, then into data[0..len) through a padded copy, or in place into f. */
static int dbc_put_phys(const struct dbc_signal *sig, double phys, uint8_t *data,
			struct dbc_frame *f, size_t len)
{
	uint64_t bits;
	int clamped = dbc_phys_bits(sig, phys, &bits), rc;

	if (clamped < 0)
		return clamped;
	rc = f ? dbc_frame_put_raw(f, len, sig, bits) : dbc_encode_raw(sig, bits, data, len);
	return rc < 0 ? rc : clamped;
}

int dbc_encode_signal(const struct dbc_signal *sig, double phys, uint8_t *data, size_t len)
{
	return dbc_put_phys(sig, phys, data, NULL, len);
}

int dbc_frame_put(struct dbc_frame *f, size_t len, const struct dbc_signal *sig, double phys)
{
	return dbc_put_phys(sig, phys, NULL, f, len);
}
