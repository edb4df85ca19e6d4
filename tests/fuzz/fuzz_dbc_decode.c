/* SPDX-License-Identifier: MIT */
/*
 * fuzz_dbc_decode.c: libFuzzer target for the codec. A fixed DBC with Intel, Motorola,
 * signed, float, double, 64-bit, FD and (cascaded) multiplexed signals is loaded once; each
 * input is a frame (first byte: message index, the rest: payload of any length). Decoding
 * must never read outside the payload; encoding the decoded values again must give back
 * the same raw bits for every integer signal.
 */
#include "dbc/dbc.h"

#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static const char fuzz_dbc[] = "VERSION \"\"\nBU_: A B\n"
			       "BO_ 100 Intel: 8 A\n"
			       " SG_ a : 0|1@1+ (1,0) [0|1] \"\" B\n"
			       " SG_ b : 3|13@1- (0.5,-3) [0|0] \"\" B\n"
			       " SG_ c : 7|64@1+ (1,0) [0|0] \"\" B\n"
			       "BO_ 101 Moto: 8 A\n"
			       " SG_ d : 7|12@0+ (1,0) [0|0] \"\" B\n"
			       " SG_ e : 13|64@0- (1,0) [0|0] \"\" B\n"
			       " SG_ f : 39|32@0+ (1,0) [0|0] \"\" B\n"
			       "BO_ 2147484000 Fd: 64 A\n"
			       " SG_ g : 500|12@1+ (1,0) [0|0] \"\" B\n"
			       " SG_ h : 64|64@1+ (1,0) [0|0] \"\" B\n"
			       " SG_ i : 128|32@1+ (1,0) [0|0] \"\" B\n"
			       "BO_ 102 Mux: 8 A\n"
			       " SG_ S M : 0|8@1+ (1,0) [0|0] \"\" B\n"
			       " SG_ T m1M : 8|8@1+ (1,0) [0|0] \"\" B\n"
			       " SG_ u m0 : 8|16@1+ (1,0) [0|0] \"\" B\n"
			       " SG_ v m2 : 16|8@1- (1,0) [0|0] \"\" B\n"
			       " SG_ w m3 : 16|8@1+ (1,0) [0|0] \"\" B\n"
			       "SIG_VALTYPE_ 2147484000 h : 2;\n"
			       "SIG_VALTYPE_ 2147484000 i : 1;\n"
			       "SG_MUL_VAL_ 102 T S 1-1;\n"
			       "SG_MUL_VAL_ 102 u S 0-0, 4-9;\n"
			       "SG_MUL_VAL_ 102 v T 2-2;\n"
			       "SG_MUL_VAL_ 102 w T 3-200;\n";

static struct dbc_db *fuzz_db;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct dbc_value vals[16];
	uint8_t frame[64], again[64];
	size_t n = 0;

	if (!fuzz_db && dbc_parse(fuzz_dbc, sizeof(fuzz_dbc) - 1, NULL, &fuzz_db, NULL) < 0)
		abort();
	if (size < 1)
		return 0;
	const struct dbc_message *m = dbc_message_at(fuzz_db, data[0] % dbc_message_count(fuzz_db));
	size_t len = size - 1 > 64 ? 64 : size - 1;
	/* A copy of exactly len bytes on the heap, so ASan sees any overread. */
	uint8_t *payload = malloc(len ? len : 1);
	if (!payload)
		return 0;
	memcpy(payload, data + 1, len);
	int rc = dbc_decode_frame(m, payload, len, vals, 16, &n);
	for (uint32_t j = 0; j < m->n_signals; j++) {
		struct dbc_value v;

		dbc_signal_decode(&m->signals[j], payload, len, &v);
	}
	if (rc == 0 || rc == -2 /* -ENOENT */) {
		memset(frame, 0, sizeof(frame));
		memcpy(frame, payload, len);
		memcpy(again, frame, sizeof(again));
		for (size_t k = 0; k < n; k++) {
			const struct dbc_signal *s = vals[k].signal;

			if (s->value_type != DBC_VALUE_INT)
				continue;
			if (dbc_encode_raw(s, vals[k].raw.u, again, len) != 0)
				abort();
			struct dbc_value back;
			if (dbc_signal_decode(s, again, len, &back) != 0 ||
			    back.raw.u != vals[k].raw.u)
				abort();
		}
		if (memcmp(frame, again, len) != 0)
			abort();
	}
	free(payload);
	return 0;
}
