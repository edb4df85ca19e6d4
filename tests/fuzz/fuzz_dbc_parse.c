/* SPDX-License-Identifier: MIT */
/*
 * fuzz_dbc_parse.c: libFuzzer target for the DBC parser. Any input must parse or fail with
 * an error position inside the text, never crash, hang or leak; a parsed database must
 * answer every lookup and decode a frame of zeros and of ones.
 */
#include "dbc/dbc.h"

#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct dbc_parse_opts opts = { .strict = size > 0 && (data[0] & 1) };
	struct dbc_report rep;
	struct dbc_db *db = NULL;
	int rc = dbc_parse((const char *)data, size, &opts, &db, &rep);

	if (rc < 0) {
		if (db || !rep.failed || rep.error.line == 0 || rep.error.column == 0)
			abort();
		if (memchr(rep.error.text, '\0', sizeof(rep.error.text)) == NULL)
			abort();
	} else {
		uint8_t zeros[64] = { 0 }, ones[64];
		struct dbc_value vals[64];

		memset(ones, 0xff, sizeof(ones));
		for (size_t i = 0; i < dbc_message_count(db); i++) {
			const struct dbc_message *m = dbc_message_at(db, i);
			size_t n;

			if (!dbc_message_by_name(db, m->name) ||
			    !dbc_message_find(db, m->id, m->extended))
				abort();
			dbc_decode_frame(m, zeros, m->length, vals, 64, &n);
			dbc_decode_frame(m, ones, 64, vals, 64, &n);
			for (uint32_t j = 0; j < m->n_signals; j++) {
				uint8_t buf[64] = { 0 };
				struct dbc_value v;

				dbc_encode_signal(&m->signals[j], 1.0, buf, sizeof(buf));
				dbc_signal_decode(&m->signals[j], buf, sizeof(buf), &v);
			}
		}
	}
	dbc_report_free(&rep);
	dbc_free(db);
	return 0;
}
