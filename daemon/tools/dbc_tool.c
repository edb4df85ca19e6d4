/* SPDX-License-Identifier: MIT */
/*
 * dbc_tool.c: the front end of suspd-dbc: argument handling, loading a DBC file with its
 * diagnostics, and the check, list and encode commands. decode lives in dbc_tool_decode.c
 * (and dbc_tool_live.c for -i), compare in dbc_tool_compare.c. Exit status: 0 ok, 1 error,
 * 2 usage.
 */
#include "tools/dbc_tool.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "tools/dbc_tool_compare.h"
#include "tools/dbc_tool_decode.h"
#include "tools/dbc_tool_fmt.h"
#include "tools/dbc_tool_live.h"
#include "tools/dbc_tool_read.h"

static void dbc_tool_usage(FILE *f)
{
	fprintf(f,
		"usage: suspd-dbc check [--strict] FILE\n"
		"       suspd-dbc list [--strict] FILE\n"
		"       suspd-dbc decode [--strict] FILE [LOG]   (candump -L lines, '-' or none: "
		"stdin)\n"
		"       suspd-dbc decode [--strict] FILE -i IFACE\n"
		"       suspd-dbc encode [--strict] FILE MESSAGE [SIGNAL=VALUE...]\n");
}

/*
 * A regular file is mapped (read-only, populated at once): its page-cache pages are mapped
 * instead of copied into fresh memory, which saves one page fault per 4 KB of text. *ret_map
 * tells dbc_tool_unmap() how to release it. Anything else is read.
 */
static int dbc_tool_map_file(const char *path, char **ret_buf, size_t *ret_len, bool *ret_map)
{
	struct stat st;
	int fd;

	*ret_map = false;
	if (strcmp(path, "-") == 0)
		return dbc_tool_read_file(path, ret_buf, ret_len);
	fd = open(path, O_RDONLY | O_CLOEXEC);
	if (fd < 0)
		return -errno;
	if (fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
		void *p = mmap(NULL, (size_t)st.st_size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd,
			       0);

		if (p != MAP_FAILED) {
			close(fd);
			*ret_buf = p;
			*ret_len = (size_t)st.st_size;
			*ret_map = true;
			return 0;
		}
	}
	close(fd);
	return dbc_tool_read_file(path, ret_buf, ret_len);
}

static void dbc_tool_unmap(char *buf, size_t len, bool map)
{
	if (map)
		munmap(buf, len);
	else
		free(buf);
}

/* Huge pages: one fault per 2 MB instead of 512 for a pool the tool touches whole. */
#define DBC_TOOL_HUGE_PAGE (2u * 1024u * 1024u)

void *dbc_tool_alloc_huge(size_t *size)
{
	size_t n = (*size + DBC_TOOL_HUGE_PAGE - 1) & ~(size_t)(DBC_TOOL_HUGE_PAGE - 1);
	void *p;

	if (n < *size)
		return NULL;
	p = aligned_alloc(DBC_TOOL_HUGE_PAGE, n);
	if (!p)
		return NULL;
	/*
	 * A hint only (no effect on the results): where transparent huge pages are "madvise",
	 * the kernel then maps and zeroes 2 MB at once on the first touch.
	 */
	(void)madvise(p, n, MADV_HUGEPAGE);
	*size = n;
	return p;
}

struct dbc_db *dbc_tool_load(const char *path, bool strict, bool print_warnings, FILE *err,
			     size_t *ret_n_warnings)
{
	/* A short-lived tool: huge pages for a fast load of a large file. */
	struct dbc_parse_opts opts = { .strict = strict, .alloc_large = dbc_tool_alloc_huge };
	struct dbc_report rep;
	struct dbc_db *db = NULL;
	size_t len;
	char *text;
	bool map;
	int rc;

	rc = dbc_tool_map_file(path, &text, &len, &map);
	if (rc < 0) {
		fprintf(err, "suspd-dbc: cannot read '%s': %s\n", path, strerror(-rc));
		return NULL;
	}
	rc = dbc_parse(text, len, &opts, &db, &rep);
	dbc_tool_unmap(text, len, map);
	if (print_warnings)
		for (size_t i = 0; i < rep.n_warnings; i++)
			fprintf(err, "%s:%u:%u: warning: %s\n", path, rep.warnings[i].line,
				rep.warnings[i].column, rep.warnings[i].text);
	if (print_warnings && rep.n_warnings_dropped)
		fprintf(err, "%s: %zu more warnings not shown\n", path, rep.n_warnings_dropped);
	if (rc < 0)
		fprintf(err, "%s:%u:%u: error: %s\n", path, rep.error.line, rep.error.column,
			rep.error.text);
	if (ret_n_warnings)
		*ret_n_warnings = rep.n_warnings + rep.n_warnings_dropped;
	dbc_report_free(&rep);
	return db;
}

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

static const char *dbc_tool_mux_text(const struct dbc_signal *s, char *buf, size_t n)
{
	switch (s->mux_role) {
	case DBC_MUX_NONE:
		return "";
	case DBC_MUX_SWITCH:
		return " switch";
	case DBC_MUX_MULTIPLEXED:
	case DBC_MUX_MULTIPLEXED_SWITCH:
		if (!s->mux_switch)
			return " multiplexed (no switch)";
		snprintf(buf, n, " when %s in %lld..%lld%s%s", s->mux_switch->name,
			 s->n_mux_ranges ? (long long)s->mux_ranges[0].lo : 0LL,
			 s->n_mux_ranges ? (long long)s->mux_ranges[0].hi : 0LL,
			 s->n_mux_ranges > 1 ? ",..." : "",
			 s->mux_role == DBC_MUX_MULTIPLEXED_SWITCH ? ", switch" : "");
		return buf;
	}
	return "";
}

static int dbc_tool_list(const char *path, bool strict, FILE *out, FILE *err)
{
	struct dbc_db *db = dbc_tool_load(path, strict, false, err, NULL);

	if (!db)
		return 1;
	for (size_t i = 0; i < dbc_message_count(db); i++) {
		const struct dbc_message *m = dbc_message_at(db, i);

		fprintf(out, "%s 0x%0*x %s: %u bytes%s, cycle %u ms, from %s\n",
			m->extended ? "ext" : "std", m->extended ? 8 : 3, m->id, m->name, m->length,
			m->fd ? " FD" : "", m->cycle_time_ms,
			m->transmitter[0] ? m->transmitter : "-");
		for (uint32_t j = 0; j < m->n_signals; j++) {
			const struct dbc_signal *s = &m->signals[j];
			char mux[160];

			char num[4][40], *unit = malloc(3 * strlen(s->unit) + 3);
			const double v[4] = { s->factor, s->offset, s->min, s->max };

			for (int k = 0; k < 4; k++)
				num[k][dbc_tool_fmt_double(num[k], v[k])] = '\0';
			if (!unit)
				continue;
			unit[dbc_tool_json_str(unit, s->unit)] = '\0';
			fprintf(out, "  %-32s %u|%u@%d%c %s (%s, %s) [%s|%s] %s%s\n", s->name,
				s->start_bit, s->length_bits, s->byte_order == DBC_ORDER_INTEL,
				s->is_signed ? '-' : '+',
				s->value_type == DBC_VALUE_FLOAT    ? "float"
				: s->value_type == DBC_VALUE_DOUBLE ? "double"
								    : "int",
				num[0], num[1], num[2], num[3], unit,
				dbc_tool_mux_text(s, mux, sizeof(mux)));
			free(unit);
		}
	}
	dbc_free(db);
	return 0;
}

static int dbc_tool_encode(const char *path, bool strict, const char *msg_name, int n_assign,
			   char *const *assign, FILE *out, FILE *err)
{
	struct dbc_db *db = dbc_tool_load(path, strict, false, err, NULL);
	uint8_t data[DBC_MAX_FRAME_BYTES] = { 0 };
	const struct dbc_message *m;
	int status = 1;

	if (!db)
		return 1;
	m = dbc_message_by_name(db, msg_name);
	if (!m) {
		fprintf(err, "suspd-dbc: no message '%s' in '%s'\n", msg_name, path);
		goto out_free;
	}
	for (uint32_t j = 0; j < m->n_signals; j++) {
		const struct dbc_signal *s = &m->signals[j];
		double sv = s->has_start_value ? s->start_value_raw : 0;
		uint64_t raw = s->is_signed || sv >= 0 ? (uint64_t)(int64_t)sv : (uint64_t)sv;

		if (s->value_type != DBC_VALUE_INT || s->mux_switch)
			continue;
		dbc_encode_raw(s, raw, data, m->length);
	}
	for (int i = 0; i < n_assign; i++) {
		char *eq = strchr(assign[i], '=');
		const struct dbc_signal *s;
		char *end;
		double v;

		if (!eq) {
			fprintf(err, "suspd-dbc: '%s' is not SIGNAL=VALUE\n", assign[i]);
			goto out_free;
		}
		char name[256];
		size_t nlen = (size_t)(eq - assign[i]);

		if (nlen >= sizeof(name))
			nlen = sizeof(name) - 1;
		memcpy(name, assign[i], nlen);
		name[nlen] = '\0';
		s = dbc_signal_by_name(m, name);
		if (!s) {
			fprintf(err, "suspd-dbc: no signal '%s' in message '%s'\n", name, m->name);
			goto out_free;
		}
		v = strtod(eq + 1, &end);
		if (end == eq + 1 || *end) {
			const struct dbc_value_desc *d = NULL;

			for (uint32_t k = 0; k < s->n_values && !d; k++)
				if (strcmp(s->values[k].text, eq + 1) == 0)
					d = &s->values[k];
			if (!d) {
				fprintf(err, "suspd-dbc: '%s' is not a number or a value of '%s'\n",
					eq + 1, s->name);
				goto out_free;
			}
			dbc_encode_raw(s, (uint64_t)d->raw, data, m->length);
			continue;
		}
		int rc = dbc_encode_signal(s, v, data, m->length);
		if (rc < 0) {
			fprintf(err, "suspd-dbc: cannot encode %s=%s: %s\n", s->name, eq + 1,
				strerror(-rc));
			goto out_free;
		}
		if (rc == DBC_ENCODE_CLAMPED)
			fprintf(err, "suspd-dbc: %s=%s clamped to its range\n", s->name, eq + 1);
	}
	struct timespec ts;
	clock_gettime(CLOCK_REALTIME, &ts);
	fprintf(out, "(%lld.%06ld) vcan0 %0*X%s", (long long)ts.tv_sec, ts.tv_nsec / 1000,
		m->extended ? 8 : 3, m->id, m->fd ? "##0" : "#");
	for (unsigned i = 0; i < m->length; i++)
		fprintf(out, "%02X", data[i]);
	fputc('\n', out);
	status = 0;
out_free:
	dbc_free(db);
	return status;
}

static int dbc_tool_decode(const char *path, bool strict, int argc, char **argv, FILE *in,
			   FILE *out, FILE *err)
{
	struct dbc_db *db = dbc_tool_load(path, strict, false, err, NULL);
	int status;

	if (!db)
		return 1;
	if (argc >= 2 && strcmp(argv[0], "-i") == 0) {
		status = dbc_tool_decode_live(db, argv[1], out, err);
	} else if (argc == 0 || strcmp(argv[0], "-") == 0) {
		status = dbc_tool_decode_stream(db, in, out, err);
	} else {
		FILE *f = fopen(argv[0], "rb");

		if (!f) {
			fprintf(err, "suspd-dbc: cannot read '%s': %s\n", argv[0], strerror(errno));
			dbc_free(db);
			return 1;
		}
		status = dbc_tool_decode_stream(db, f, out, err);
		fclose(f);
	}
	fflush(out);
	dbc_free(db);
	return status;
}

int dbc_tool_main(int argc, char **argv, FILE *in, FILE *out, FILE *err)
{
	bool strict = false;
	const char *cmd;
	int i = 2;

	if (argc < 2) {
		dbc_tool_usage(err);
		return 2;
	}
	cmd = argv[1];
	if (strcmp(cmd, "-h") == 0 || strcmp(cmd, "--help") == 0) {
		dbc_tool_usage(out);
		return 0;
	}
	if (strcmp(cmd, "compare") == 0) {
		if (argc != 4) {
			dbc_tool_usage(err);
			return 2;
		}
		long bad = dbc_tool_compare_files(argv[2], argv[3], out);
		return bad == 0 ? 0 : 1;
	}
	if (i < argc && strcmp(argv[i], "--strict") == 0) {
		strict = true;
		i++;
	}
	if (i >= argc) {
		dbc_tool_usage(err);
		return 2;
	}
	const char *file = argv[i++];
	if (strcmp(cmd, "check") == 0 && i == argc)
		return dbc_tool_check(file, strict, out, err);
	if (strcmp(cmd, "list") == 0 && i == argc)
		return dbc_tool_list(file, strict, out, err);
	if (strcmp(cmd, "decode") == 0 && argc - i <= 2)
		return dbc_tool_decode(file, strict, argc - i, argv + i, in, out, err);
	if (strcmp(cmd, "encode") == 0 && i < argc)
		return dbc_tool_encode(file, strict, argv[i], argc - i - 1, argv + i + 1, out, err);
	dbc_tool_usage(err);
	return 2;
}
