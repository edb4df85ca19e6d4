/* SPDX-License-Identifier: MIT */
/*
 * dbc_tool.c: the front end of suspd-dbc: runs the command dbc_tool_args.c parsed; the check
 * and decode commands. Loading is in dbc_tool_load.c, list in dbc_tool_list.c, encode in dbc_tool_encode.c,
 * decode's work in dbc_tool_decode.c (and dbc_tool_live.c for -i), compare in
 * dbc_tool_compare.c. Exit status: 0 ok, 1 error, 2 usage.
 */
#include "tools/dbc_tool.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "tools/dbc_tool_args.h"
#include "tools/dbc_tool_compare.h"
#include "tools/dbc_tool_decode.h"
#include "tools/dbc_tool_encode.h"
#include "tools/dbc_tool_list.h"
#include "tools/dbc_tool_live.h"
#include "tools/dbc_tool_load.h"

static int dbc_tool_check(const char *path, bool strict, FILE *out, FILE *err)
{
	size_t nw = 0;
	struct dbc_db *db = dbc_tool_load(path, strict, true, err, &nw);

	if (!db)
		return 1;
	fprintf(out, "%s: %zu messages, %zu signals, %zu nodes, %zu warnings\n", path,
		dbc_message_count(db), dbc_signal_count(db), dbc_node_count(db), nw);
	dbc_free(db);
	return 0;
}

static int dbc_tool_decode(const struct dbc_tool_args *a, FILE *in, FILE *out, FILE *err)
{
	struct dbc_db *db = dbc_tool_load(a->file, a->strict, false, err, NULL);
	struct dbc_tool_decode_opts opts = a->decode;
	int status;

	if (!db)
		return 1;
	for (size_t i = 0; i < a->n_msg_names; i++) {
		opts.msg[i] = dbc_message_by_name(db, a->msg_names[i]);
		if (!opts.msg[i]) {
			fprintf(err, "suspd-dbc: decode: no message '%s' in '%s'\n",
				a->msg_names[i], a->file);
			dbc_free(db);
			return 1;
		}
	}
	opts.n_msgs = a->n_msg_names;
	if (a->live_iface) {
		status = dbc_tool_decode_live(db, &opts, a->live_iface, out, err);
	} else if (a->n_pos == 0 || strcmp(a->pos[0], "-") == 0) {
		status = dbc_tool_decode_stream(db, &opts, in, out, err);
	} else {
		FILE *f = fopen(a->pos[0], "rb");

		if (!f) {
			fprintf(err, "suspd-dbc: cannot read '%s': %s\n", a->pos[0],
				strerror(errno));
			dbc_free(db);
			return 1;
		}
		status = dbc_tool_decode_stream(db, &opts, f, out, err);
		fclose(f);
	}
	fflush(out);
	dbc_free(db);
	return status;
}

/* Runs command a->cmd once its arguments are parsed and counted. */
static int dbc_tool_run(const struct dbc_tool_args *a, FILE *in, FILE *out, FILE *err)
{
	switch (a->id) {
	case DBC_TOOL_CMD_CHECK:
		return dbc_tool_check(a->file, a->strict, out, err);
	case DBC_TOOL_CMD_LIST:
		return dbc_tool_list(a->file, a->strict, a->json, out, err);
	case DBC_TOOL_CMD_DECODE:
		return dbc_tool_decode(a, in, out, err);
	case DBC_TOOL_CMD_ENCODE:
		return dbc_tool_encode(a, out, err);
	case DBC_TOOL_CMD_COMPARE:
		return dbc_tool_compare_files(a->pos[0], a->pos[1], out) == 0 ? 0 : 1;
	}
	return 2;
}

int dbc_tool_main(int argc, char **argv, FILE *in, FILE *out, FILE *err)
{
	struct dbc_tool_args a;
	int rc = dbc_tool_args_parse(&a, argc, argv, out, err);

	if (rc != DBC_TOOL_ARGS_RUN)
		return rc;
	rc = dbc_tool_run(&a, in, out, err);
	if (fflush(out) != 0 || ferror(out)) {
		fprintf(err, "suspd-dbc: writing the output failed\n");
		return 1;
	}
	return rc;
}
