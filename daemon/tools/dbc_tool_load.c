/* SPDX-License-Identifier: MIT */
/*
 * dbc_tool_load.c: how suspd-dbc reads and parses a DBC file (see dbc_tool_load.h): mapped
 * when it is a regular file, parsed with huge pages for the large blocks, diagnostics printed
 * as file:line:column.
 */
#include "tools/dbc_tool_load.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "tools/dbc_tool_read.h"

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
		for (size_t i = 0; i < rep.n_warnings; i++) {
			const struct dbc_diag *w = &rep.warnings[i];

			/* strict: the warning that became the error is said once, as the error */
			if (rc < 0 && w->line == rep.error.line && w->column == rep.error.column &&
			    strcmp(w->text, rep.error.text) == 0)
				continue;
			fprintf(err, "%s:%u:%u: warning: %s\n", path, w->line, w->column, w->text);
		}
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
