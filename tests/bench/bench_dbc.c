/* SPDX-License-Identifier: MIT */
/*
 * bench_dbc.c: speed figures of the DBC engine (issue 8), printed, not asserted:
 *  1. load MB/s on generated/vw_meb_2024_generated.dbc (best of many runs);
 *  2. load MB/s on a several-MB text of renamed copies of it (each copy's messages get a
 *     name suffix and distinct 29-bit ids, references included);
 *  3. in-memory frames/s: id lookup + whole-frame decode of random payloads of every message;
 *  4. end to end: suspd-dbc decode of a generated 1,000,000-frame candump -L log to
 *     /dev/null, timed around fork/exec (set BENCH_E2E_FRAMES to change the count).
 *  5. cold loads: one dbc_parse in a freshly exec'd process (this program run as
 *     'bench_dbc --cold FILE', the file read before the clock starts), and a whole
 *     'suspd-dbc check FILE' process, on the 266 KB file, on 3 renamed copies of it (800 KB)
 *     and on a merge of different opendbc files (800 KB, distinct ids): best and median of
 *     BENCH_COLD_RUNS (default 15), with the minor page faults.
 * Times are CPU time (the machine may be shared); end to end also prints wall time.
 * BENCH_DUMP_CONCAT / BENCH_DUMP_MERGE=PATH write the 24-copies text / the merged text.
 * Env: DBC_CORPUS (the corpus folder, default tests/data/dbc-corpus: relative to the
 * repository root, where 'make bench' runs this program), B (build folder holding
 * bin/suspd-dbc, default build/host).
 */
#include "dbc/dbc.h"

#include <fcntl.h>
#include <malloc.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

/* CPU time of this thread: the machine is shared, so wall time would measure the others. */
static double bench_now_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
	return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static char *bench_read(const char *path, size_t *ret_len)
{
	FILE *f = fopen(path, "rb");
	char *buf;
	long n;

	if (!f)
		return NULL;
	fseek(f, 0, SEEK_END);
	n = ftell(f);
	fseek(f, 0, SEEK_SET);
	buf = malloc((size_t)n + 1);
	if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) {
		free(buf);
		buf = NULL;
	}
	fclose(f);
	*ret_len = (size_t)n;
	return buf;
}

/* The folder of the DBC corpora (tests/data/dbc-corpus/README.md). */
static const char *bench_corpus(void)
{
	const char *s = getenv("DBC_CORPUS");

	return s ? s : "tests/data/dbc-corpus";
}

/* Best time of runs parses of text. */
static double bench_load(const char *text, size_t len, int runs, size_t *ret_msgs)
{
	double best = 1e9;

	for (int i = 0; i < runs; i++) {
		struct dbc_db *db = NULL;
		struct dbc_report rep;
		double t0 = bench_now_s();

		if (dbc_parse(text, len, NULL, &db, &rep) < 0) {
			fprintf(stderr, "bench: parse failed: %u:%u: %s\n", rep.error.line,
				rep.error.column, rep.error.text);
			exit(1);
		}
		double t = bench_now_s() - t0;
		if (t < best)
			best = t;
		*ret_msgs = dbc_message_count(db);
		dbc_report_free(&rep);
		dbc_free(db);
	}
	return best;
}

/* Copy k of a message id: 29-bit, flagged, distinct per copy (bits 24..28 carry k). */
static unsigned long bench_copy_id(unsigned long raw, int k)
{
	return k ? 0x80000000ul | ((raw & 0x1ffffffful) ^ ((unsigned long)k << 24)) : raw;
}

/* Where the message id of a line starts: after "BO_ ", "VAL_ ", "SIG_VALTYPE_ ",
 * "SG_MUL_VAL_ ", "BO_TX_BU_ ", and after the "BO_ "/"SG_ " of CM_ and BA_ lines. */
static const char *bench_id_at(const char *p, size_t l)
{
	static const char *const direct[] = { "BO_ ", "VAL_ ", "SIG_VALTYPE_ ", "SG_MUL_VAL_ ",
					      "BO_TX_BU_ " };
	const char *q = NULL;

	for (size_t i = 0; i < sizeof(direct) / sizeof(direct[0]) && !q; i++)
		if (l > strlen(direct[i]) && memcmp(p, direct[i], strlen(direct[i])) == 0)
			q = p + strlen(direct[i]);
	if (!q && l > 4 && (memcmp(p, "CM_ ", 4) == 0 || memcmp(p, "BA_ ", 4) == 0)) {
		const char *end = p + l;

		for (const char *r = p + 4; r + 4 < end && *r != '\n'; r++) {
			if (*r == '"') { /* skip the attribute name */
				for (r++; r < end && *r != '"'; r++)
					;
				continue;
			}
			if ((memcmp(r, "BO_ ", 4) == 0 || memcmp(r, "SG_ ", 4) == 0) &&
			    (r == p + 4 || r[-1] == ' ')) {
				q = r + 4;
				break;
			}
			if (*r != ' ')
				break;
		}
	}
	return q && *q >= '0' && *q <= '9' ? q : NULL;
}

/* Appends copy k of text to out at *n: every message gets a "_k" suffix and a distinct id. */
static void bench_append_copy(char *out, size_t *ret_n, const char *text, size_t len, int k)
{
	const char *p = text, *end = text + len;
	size_t n = *ret_n;

	while (p < end) {
		const char *nl = memchr(p, '\n', (size_t)(end - p));
		size_t l = nl ? (size_t)(nl - p) + 1 : (size_t)(end - p);
		const char *id = bench_id_at(p, l), *rest = p;

		if (id) {
			char *after;
			unsigned long raw = strtoul(id, &after, 10);

			memcpy(out + n, p, (size_t)(id - p));
			n += (size_t)(id - p);
			n += (size_t)sprintf(out + n, "%lu", bench_copy_id(raw, k));
			rest = after;
			if (memcmp(p, "BO_ ", 4) == 0) {
				const char *colon = memchr(rest, ':', (size_t)(p + l - rest));

				if (colon) {
					memcpy(out + n, rest, (size_t)(colon - rest));
					n += (size_t)(colon - rest);
					n += (size_t)sprintf(out + n, "_%d", k);
					rest = colon;
				}
			}
		}
		memcpy(out + n, rest, (size_t)(p + l - rest));
		n += (size_t)(p + l - rest);
		p += l;
	}
	out[n++] = '\n';
	*ret_n = n;
}

/* copies renamed copies of text. */
static char *bench_concat(const char *text, size_t len, int copies, size_t *ret_len)
{
	char *out = malloc((len + len / 2 + 64) * (size_t)copies);
	size_t n = 0;

	if (!out)
		exit(1);
	for (int k = 0; k < copies; k++)
		bench_append_copy(out, &n, text, len, k);
	*ret_len = n;
	return out;
}

static uint64_t bench_rng(uint64_t *s)
{
	*s ^= *s << 13;
	*s ^= *s >> 7;
	*s ^= *s << 17;
	return *s;
}

static void bench_decode(const struct dbc_db *db)
{
	size_t nm = dbc_message_count(db), total_signals = 0;
	uint8_t(*payload)[64] = malloc(nm * 64);
	struct dbc_value vals[512];
	uint64_t seed = 12345, sink = 0;
	long frames = 0, errors = 0;

	if (!payload)
		exit(1);
	for (size_t i = 0; i < nm * 64; i++)
		((uint8_t *)payload)[i] = (uint8_t)bench_rng(&seed);
	double t0 = bench_now_s(), t;
	do {
		for (int rep = 0; rep < 20; rep++) {
			for (size_t i = 0; i < nm; i++) {
				const struct dbc_message *m = dbc_message_at(db, i);
				const struct dbc_message *f =
					dbc_message_find(db, m->id, m->extended);
				size_t n = 0;

				if (dbc_decode_frame(f, payload[i], f->length, vals, 512, &n) < 0)
					errors++;
				total_signals += n;
				sink += n ? (uint64_t)vals[0].raw.u : 0;
			}
			frames += (long)nm;
		}
		t = bench_now_s() - t0;
	} while (t < 1.0);
	printf("dbc decode in memory: %.2f M frames/s (%ld frames of %zu messages, id lookup + "
	       "dbc_decode_frame, %.1f signals/frame, %ld with errors, CPU time of one core) [sink "
	       "%llu]\n",
	       (double)frames / t / 1e6, frames, nm, (double)total_signals / (double)frames, errors,
	       (unsigned long long)(sink & 1));
	free(payload);
}

static void bench_e2e(const struct dbc_db *db, const char *dbc_path)
{
	const char *b = getenv("B") ? getenv("B") : "build/host";
	const char *env_n = getenv("BENCH_E2E_FRAMES");
	long frames = env_n ? atol(env_n) : 1000000;
	char tool[512], log[] = "/tmp/bench_dbc_XXXXXX";
	size_t nm = dbc_message_count(db);
	uint64_t seed = 777;
	int fd;

	snprintf(tool, sizeof(tool), "%s/bin/suspd-dbc", b);
	if (access(tool, X_OK) != 0) {
		printf("dbc decode end to end: skipped (no %s)\n", tool);
		return;
	}
	fd = mkstemp(log);
	if (fd < 0)
		return;
	FILE *f = fdopen(fd, "w");
	for (long i = 0; i < frames; i++) {
		const struct dbc_message *m = dbc_message_at(db, (size_t)i % nm);

		fprintf(f, "(%ld.%06ld) vcan0 %0*X%s", 1700000000L + i / 1000000, i % 1000000,
			m->extended ? 8 : 3, m->id, m->length > 8 || m->fd ? "##0" : "#");
		for (unsigned k = 0; k < m->length; k++)
			fprintf(f, "%02X", (unsigned)(bench_rng(&seed) & 0xff));
		fputc('\n', f);
	}
	long log_bytes = ftell(f);
	fclose(f);
	fflush(stdout);
	struct timespec w0, w1;
	clock_gettime(CLOCK_MONOTONIC, &w0);
	pid_t pid = fork();
	if (pid == 0) {
		FILE *null = freopen("/dev/null", "w", stdout);

		(void)null;
		execl(tool, tool, "decode", dbc_path, log, (char *)NULL);
		_exit(127);
	}
	int status = 0;
	struct rusage ru;
	wait4(pid, &status, 0, &ru);
	clock_gettime(CLOCK_MONOTONIC, &w1);
	double wall = (double)(w1.tv_sec - w0.tv_sec) + (double)(w1.tv_nsec - w0.tv_nsec) * 1e-9;
	double t = (double)ru.ru_utime.tv_sec + (double)ru.ru_utime.tv_usec * 1e-6 +
		   (double)ru.ru_stime.tv_sec + (double)ru.ru_stime.tv_usec * 1e-6;
	unlink(log);
	if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
		printf("dbc decode end to end: suspd-dbc failed (status %d)\n", status);
		return;
	}
	printf("dbc decode end to end: %.2f M frames/s (%s decode %s LOG >/dev/null, %ld frames, "
	       "%.1f MB of candump -L text, %.3f s CPU (user+sys) incl. DBC load, %.3f s wall)\n",
	       (double)frames / t / 1e6, tool, dbc_path, frames, (double)log_bytes / 1e6, t, wall);
}

/* Different opendbc files (and one of cantools') merged into one text of about 800 KB. */
static const char *const bench_merge_files[] = {
	"opendbc-corpus/generated/hyundai_canfd_generated.dbc",
	"opendbc-corpus/repo/opendbc/dbc/vw_pq.dbc",
	"opendbc-corpus/repo/opendbc/dbc/hyundai_2015_ccan.dbc",
	"opendbc-corpus/repo/opendbc/dbc/hyundai_2015_mcan.dbc",
	"dbc-corpus-cantools/vehicle.dbc",
	"opendbc-corpus/generated/tesla_radar_continental_generated.dbc",
	"opendbc-corpus/repo/opendbc/dbc/ESR.dbc",
	"opendbc-corpus/repo/opendbc/dbc/psa_aee2010_r3.dbc",
	"opendbc-corpus/repo/opendbc/dbc/tesla_can.dbc",
	"opendbc-corpus/repo/opendbc/dbc/ford_cgea1_2_bodycan_2011.dbc",
	"opendbc-corpus/generated/hyundai_palisade_2023_generated.dbc",
};

/* File k of the list gets copy number k + 1: its own suffix and id bits 24..28. */
static char *bench_merge(size_t *ret_len)
{
	size_t nf = sizeof(bench_merge_files) / sizeof(bench_merge_files[0]), n = 0, cap = 0;
	char *texts[sizeof(bench_merge_files) / sizeof(bench_merge_files[0])];
	size_t lens[sizeof(bench_merge_files) / sizeof(bench_merge_files[0])];
	char path[1024], *out;

	for (size_t i = 0; i < nf; i++) {
		snprintf(path, sizeof(path), "%s/%s", bench_corpus(), bench_merge_files[i]);
		texts[i] = bench_read(path, &lens[i]);
		if (!texts[i])
			return NULL;
		cap += lens[i] + lens[i] / 2 + 64;
	}
	out = malloc(cap);
	if (!out)
		exit(1);
	for (size_t i = 0; i < nf; i++) {
		bench_append_copy(out, &n, texts[i], lens[i], (int)i + 1);
		free(texts[i]);
	}
	*ret_len = n;
	return out;
}

static double bench_tv_s(const struct timeval *tv)
{
	return (double)tv->tv_sec + (double)tv->tv_usec * 1e-6;
}

/*
 * 'bench_dbc --cold FILE': the child of bench_cold(). Reads FILE, then times one dbc_parse
 * (CPU time of the process, minor page faults) and prints "ms faults". A fresh process:
 * nothing of the parse is in its memory yet.
 */
static int bench_cold_child(const char *path)
{
	struct dbc_db *db = NULL;
	struct rusage r0, r1;
	size_t len;
	char *text = bench_read(path, &len);

	if (!text)
		return 1;
	getrusage(RUSAGE_SELF, &r0);
	double t0 = bench_now_s();
	int rc = dbc_parse(text, len, NULL, &db, NULL);
	double t = bench_now_s() - t0;
	getrusage(RUSAGE_SELF, &r1);
	if (rc < 0)
		return 1;
	printf("%.4f %ld %zu\n", t * 1e3, r1.ru_minflt - r0.ru_minflt, dbc_message_count(db));
	dbc_free(db);
	free(text);
	return 0;
}

static int bench_cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return x < y ? -1 : x > y;
}

/* Runs argv (stdout to out_fd or /dev/null, stderr to /dev/null); CPU s and faults. */
static int bench_spawn(char *const argv[], int out_fd, double *ret_cpu_s, long *ret_faults)
{
	struct rusage ru;
	int status = 0;
	pid_t pid = fork();

	if (pid < 0)
		return -1;
	if (pid == 0) {
		int null = open("/dev/null", O_WRONLY);

		dup2(out_fd >= 0 ? out_fd : null, 1);
		dup2(null, 2);
		execv(argv[0], argv);
		_exit(127);
	}
	if (wait4(pid, &status, 0, &ru) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
		return -1;
	*ret_cpu_s = bench_tv_s(&ru.ru_utime) + bench_tv_s(&ru.ru_stime);
	*ret_faults = ru.ru_minflt;
	return 0;
}

/* Cold figures for one file: dbc_parse alone in a fresh process, and suspd-dbc check. */
static void bench_cold(const char *self, const char *path, const char *label, size_t len)
{
	const char *b = getenv("B") ? getenv("B") : "build/host";
	const char *env_runs = getenv("BENCH_COLD_RUNS");
	int runs = env_runs ? atoi(env_runs) : 15;
	double parse_ms[64], check_ms[64];
	long parse_faults = -1, check_faults = -1;
	char tool[512], out[128];
	size_t msgs = 0;
	int np = 0, nc = 0;

	if (runs < 1 || runs > 64)
		runs = 15;
	snprintf(tool, sizeof(tool), "%s/bin/suspd-dbc", b);
	for (int i = 0; i < runs; i++) {
		char *argv[] = { (char *)self, "--cold", (char *)path, NULL };
		int pfd[2];
		double cpu;
		long faults;

		if (pipe(pfd) < 0)
			break;
		int rc = bench_spawn(argv, pfd[1], &cpu, &faults);
		close(pfd[1]);
		ssize_t got = read(pfd[0], out, sizeof(out) - 1);
		close(pfd[0]);
		double ms;
		long f;
		if (rc == 0 && got > 0) {
			out[got] = '\0';
			if (sscanf(out, "%lf %ld %zu", &ms, &f, &msgs) == 3) {
				parse_ms[np++] = ms;
				if (parse_faults < 0 || f < parse_faults)
					parse_faults = f;
			}
		}
		char *targv[] = { tool, "check", (char *)path, NULL };
		if (access(tool, X_OK) == 0 && bench_spawn(targv, -1, &cpu, &faults) == 0) {
			check_ms[nc++] = cpu * 1e3;
			if (check_faults < 0 || faults < check_faults)
				check_faults = faults;
		}
	}
	if (!np) {
		printf("dbc cold load: %s: failed\n", label);
		return;
	}
	qsort(parse_ms, (size_t)np, sizeof(double), bench_cmp_double);
	printf("dbc cold load: %.3f ms best, %.3f ms median, %.1f MB/s, %ld page faults (%s, "
	       "%zu bytes, %zu messages; one dbc_parse in a fresh process, CPU time, %d runs: "
	       "%s --cold FILE)\n",
	       parse_ms[0], parse_ms[np / 2], (double)len / parse_ms[0] / 1e3, parse_faults, label,
	       len, msgs, np, self);
	if (!nc)
		return;
	qsort(check_ms, (size_t)nc, sizeof(double), bench_cmp_double);
	printf("dbc cold check: %.3f ms best, %.3f ms median, %ld page faults (%s check FILE, "
	       "whole process: exec, read, parse, print; user+sys CPU time, %d runs)\n",
	       check_ms[0], check_ms[nc / 2], check_faults, tool, nc);
}

/* Writes text to a temporary file; its name in path (PATH_MAX room). */
static int bench_tmpfile(const char *text, size_t len, char *path)
{
	strcpy(path, "/tmp/bench_dbc_XXXXXX.dbc");
	int fd = mkstemps(path, 4);

	if (fd < 0)
		return -1;
	if (write(fd, text, len) != (ssize_t)len) {
		close(fd);
		unlink(path);
		return -1;
	}
	close(fd);
	return 0;
}

static void bench_cold_all(const char *self, const char *path, const char *text, size_t len)
{
	char tmp[64];
	size_t n;
	char *big;

	bench_cold(self, path, path, len);
	big = bench_concat(text, len, 3, &n);
	if (bench_tmpfile(big, n, tmp) == 0) {
		bench_cold(self, tmp, "3 renamed copies of it", n);
		unlink(tmp);
	}
	free(big);
	big = bench_merge(&n);
	if (big && getenv("BENCH_DUMP_MERGE")) {
		FILE *f = fopen(getenv("BENCH_DUMP_MERGE"), "wb");

		if (f) {
			fwrite(big, 1, n, f);
			fclose(f);
		}
	}
	if (big && bench_tmpfile(big, n, tmp) == 0) {
		bench_cold(self, tmp, "11 different opendbc/cantools files merged, distinct ids",
			   n);
		unlink(tmp);
	}
	free(big);
}

int main(int argc, char **argv)
{
	char path[1024];
	size_t len, big_len, msgs = 0;
	char *text, *big;

	if (argc == 3 && strcmp(argv[1], "--cold") == 0)
		return bench_cold_child(argv[2]);
	snprintf(path, sizeof(path), "%s/opendbc-corpus/generated/vw_meb_2024_generated.dbc",
		 bench_corpus());
	text = bench_read(path, &len);
	if (!text) {
		printf("dbc bench: cannot read %s (run from the repository root, or set "
		       "DBC_CORPUS)\n",
		       path);
		return 1;
	}
	/* First the cold loads, each in a fresh process (the kernel's page faults are part of
	 * them), then warm ones with freed memory kept in this process (mallopt), which
	 * measure the parser itself. */
	bench_cold_all(argc > 0 && argv[0][0] == '/' ? argv[0] : "/proc/self/exe", path, text, len);
	big = bench_concat(text, len, 24, &big_len);
	double t = bench_load(big, big_len, 1, &msgs);
	printf("dbc load: %.1f MB/s (24 renamed copies of it, %zu bytes, %zu messages, %.2f ms, "
	       "first load in this process: includes page faults)\n",
	       (double)big_len / t / 1e6, big_len, msgs, t * 1e3);
	mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
	mallopt(M_MMAP_THRESHOLD, 256 * 1024 * 1024);
	t = bench_load(text, len, 50, &msgs);
	printf("dbc load: %.1f MB/s (%s, %zu bytes, %zu messages, %.3f ms, best of 50 warm)\n",
	       (double)len / t / 1e6, path, len, msgs, t * 1e3);
	t = bench_load(big, big_len, 6, &msgs);
	printf("dbc load: %.1f MB/s (24 renamed copies of it, %zu bytes, %zu messages, %.2f ms, "
	       "best of 6 warm)\n",
	       (double)big_len / t / 1e6, big_len, msgs, t * 1e3);
	if (getenv("BENCH_DUMP_CONCAT")) {
		FILE *f = fopen(getenv("BENCH_DUMP_CONCAT"), "wb");

		if (f) {
			fwrite(big, 1, big_len, f);
			fclose(f);
		}
	}
	free(big);

	struct dbc_db *db = NULL;
	if (dbc_parse(text, len, NULL, &db, NULL) == 0) {
		bench_decode(db);
		bench_e2e(db, path);
		dbc_free(db);
	}
	free(text);
	return 0;
}
