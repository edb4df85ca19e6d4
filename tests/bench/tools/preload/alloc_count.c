/* SPDX-License-Identifier: MIT */
/*
 * alloc_count.so: an LD_PRELOAD counter of heap calls for tests/bench/cpu.sh, which builds it
 * with -shared -fPIC (it lives in a subdirectory so the Makefile, which builds every C file
 * directly in tests/bench/tools as a program, leaves it alone). Counts malloc, calloc,
 * realloc, the aligned allocators and free in three phases split by the daemon's own
 * sd_notify() calls, which it interposes and passes on: before READY=1 (start-up), from
 * READY=1 to STOPPING=1 (the running daemon: must be zero), after STOPPING=1 (shutdown). The
 * sizes of the first few running-phase allocations are kept to show where they come from. At
 * exit it writes one line to $ALLOC_COUNT_OUT. Not part of the daemon; no locking (suspd is
 * single-threaded).
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <fcntl.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define KEEP 8

void *__libc_malloc(size_t n);
void *__libc_calloc(size_t n, size_t size);
void *__libc_realloc(void *p, size_t n);
void *__libc_memalign(size_t align, size_t n);
void __libc_free(void *p);

int sd_notify(int unset_environment, const char *state);
void *memalign(size_t align, size_t n);

static unsigned long n_alloc[3], n_free[3];
static size_t run_sizes[KEEP];
static int phase;
static int (*real_sd_notify)(int, const char *);

static void count(size_t n)
{
	if (phase == 1 && n_alloc[1] < KEEP)
		run_sizes[n_alloc[1]] = n;
	n_alloc[phase]++;
}

void *malloc(size_t n)
{
	count(n);
	return __libc_malloc(n);
}

void *calloc(size_t n, size_t size)
{
	count(n * size);
	return __libc_calloc(n, size);
}

void *realloc(void *p, size_t n)
{
	count(n);
	return __libc_realloc(p, n);
}

void *memalign(size_t align, size_t n)
{
	count(n);
	return __libc_memalign(align, n);
}

void *aligned_alloc(size_t align, size_t n)
{
	count(n);
	return __libc_memalign(align, n);
}

int posix_memalign(void **ret, size_t align, size_t n)
{
	void *p;

	count(n);
	p = __libc_memalign(align, n);
	if (!p)
		return 12; /* ENOMEM */
	*ret = p;
	return 0;
}

void free(void *p)
{
	if (p)
		n_free[phase]++;
	__libc_free(p);
}

int sd_notify(int unset_environment, const char *state)
{
	int r = real_sd_notify ? real_sd_notify(unset_environment, state) : 0;

	/* The phase changes after the message is out: its own cost belongs to the phase before. */
	if (state && strstr(state, "READY=1") && phase == 0)
		phase = 1;
	if (state && strstr(state, "STOPPING=1"))
		phase = 2;
	return r;
}

__attribute__((constructor)) static void alloc_count_init(void)
{
	real_sd_notify = (int (*)(int, const char *))dlsym(RTLD_NEXT, "sd_notify");
}

__attribute__((destructor)) static void alloc_count_report(void)
{
	const char *path = getenv("ALLOC_COUNT_OUT");
	char line[512];
	int len, fd;

	if (!path)
		return;
	len = snprintf(line, sizeof(line),
		       "start-up %lu allocs %lu frees; running (READY=1 to STOPPING=1) %lu allocs "
		       "%lu frees; shutdown %lu allocs %lu frees; first running sizes:",
		       n_alloc[0], n_free[0], n_alloc[1], n_free[1], n_alloc[2], n_free[2]);
	for (unsigned long i = 0; i < n_alloc[1] && i < KEEP && len < (int)sizeof(line) - 24; i++)
		len += snprintf(line + len, sizeof(line) - (size_t)len, " %zu", run_sizes[i]);
	if (len < (int)sizeof(line) - 1)
		line[len++] = '\n';
	fd = open(path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
	if (fd < 0)
		return;
	if (write(fd, line, (size_t)len) < 0)
		len = 0;
	close(fd);
}
