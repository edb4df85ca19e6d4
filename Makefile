# SPDX-License-Identifier: MIT
#
# suspd: one non-recursive GNU Makefile for the daemon, its tools, the simulator and every test.
#
# Sources are discovered by directory, so a new module needs no edit here:
#   daemon/util/*.c         -> lib libsuspd_util.a   (pure ring, the lowest: text builder)
#   daemon/dbc/*.c          -> lib libsuspd_dbc.a    (pure ring: DBC engine)
#   daemon/core/*.c         -> lib libsuspd_core.a   (pure ring: control core)
#   daemon/adv/*.c          -> lib libsuspd_adv.a    (pure ring: spring models, sag, advisory)
#   daemon/map/*.c          -> lib libsuspd_map.a    (pure ring: DBC <-> core mapping, schedule)
#   daemon/shell/*.c        -> lib libsuspd_shell.a  (I/O shell)
#   daemon/tools/*.c        -> lib libsuspd_tools.a  (front ends of the tools)
#   sim/*.c                 -> lib libsuspd_sim.a    (scooter simulator)
#   any *_main.c            -> a program named after it, '_' -> '-' (suspd_dbc_main.c -> suspd-dbc)
#   tests/unit/check_*.c, sim/tests/check_*.c -> one Check program per module
#   tests/bench/bench_*.c   -> benchmarks run by 'make bench'
#   tests/fuzz/fuzz_*.c     -> libFuzzer targets (clang) run by 'make fuzz'
# Only the *_main.c files stay out of the test programs.

.SUFFIXES:
.DELETE_ON_ERROR:
# Plain 'make' (and 'make ARCH=arm64') builds everything: without this the first rule read, the
# version header's dependency below, would be the goal.
.DEFAULT_GOAL := all
.SECONDARY:
SHELL := /bin/bash

PREFIX ?= /usr/local
BINDIR ?= $(PREFIX)/bin
SBINDIR ?= $(PREFIX)/sbin
DATADIR ?= $(PREFIX)/share
MANDIR ?= $(DATADIR)/man
COMPLETIONDIR ?= $(DATADIR)/bash-completion/completions
SYSCONFDIR ?= $(if $(filter /usr,$(PREFIX)),/etc,$(PREFIX)/etc)
DESTDIR ?=

# Cross targets (Raspberry Pi): ARCH=arm64 or ARCH=armhf.
ARCH ?=
ifeq ($(ARCH),arm64)
TRIPLET := aarch64-linux-gnu
QEMU := qemu-aarch64-static
else ifeq ($(ARCH),armhf)
TRIPLET := arm-linux-gnueabihf
QEMU := qemu-arm-static
# 32-bit: 64-bit off_t and ino_t (otherwise readdir() and stat() fail with EOVERFLOW on
# 64-bit inode numbers and directory hashes, e.g. under qemu-user or on NFS) and a 64-bit time_t
# (2038). Part of CC because it must reach every compile and link of this target.
TRIPLET_FLAGS := -D_FILE_OFFSET_BITS=64 -D_TIME_BITS=64
else ifeq ($(ARCH),all)
# 'all' means both targets, and only 'make deps' understands it.
ifneq ($(MAKECMDGOALS),deps)
$(error ARCH=all is only for 'make deps'; use ARCH=arm64 or ARCH=armhf)
endif
else ifneq ($(ARCH),)
$(error ARCH must be arm64 or armhf, not '$(ARCH)')
endif
ifneq ($(TRIPLET),)
CC := $(TRIPLET)-gcc $(TRIPLET_FLAGS)
PKG_CONFIG := $(TRIPLET)-pkg-config
else
PKG_CONFIG ?= pkg-config
endif

SANITIZE ?=
WERROR ?= 1
BUILD_ROOT := build
comma := ,
B := $(BUILD_ROOT)/$(if $(ARCH),$(ARCH),host)$(if $(SANITIZE),-san-$(subst $(comma),-,$(SANITIZE)))

CC_IS_CLANG := $(shell $(CC) --version 2>/dev/null | grep -q clang && echo 1)

WARN := -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wformat=2 -Wvla \
	-Wimplicit-fallthrough -Wswitch-enum -Wpointer-arith -Wcast-align -Wundef \
	-Wno-missing-field-initializers
ifneq ($(CC_IS_CLANG),1)
WARN += -Wlogical-op -Wduplicated-cond -Wduplicated-branches -Wformat-overflow=2
endif
ifeq ($(WERROR),1)
WARN += -Werror
endif

HARDEN_CFLAGS := -D_FORTIFY_SOURCE=2 -fstack-protector-strong -fPIE
HARDEN_LDFLAGS := -pie -Wl,-z,relro,-z,now
OPT := -O2 -g
ifneq ($(SANITIZE),)
OPT := -O1 -g -fno-omit-frame-pointer
SAN_FLAGS := -fsanitize=$(SANITIZE) -fno-sanitize-recover=all
endif

PKGS := libsocketcan libsystemd libconfig
# Evaluated once per make run (simple variables), not once per compile.
PKG_CFLAGS := $(shell $(PKG_CONFIG) --cflags $(PKGS) 2>/dev/null)
PKG_LIBS := $(shell $(PKG_CONFIG) --libs $(PKGS) 2>/dev/null)
CHECK_CFLAGS := $(shell $(PKG_CONFIG) --cflags check 2>/dev/null)
CHECK_LIBS := $(shell $(PKG_CONFIG) --libs check 2>/dev/null)

# Build output in the kernel's style ("  CC      daemon/core/ctl.c"); V=1 prints full commands.
# make -s silences these lines too, as in the kernel's build.
V ?= 0
ifeq ($(V),1)
Q :=
msg =
else ifneq ($(findstring s,$(firstword -$(MAKEFLAGS))),)
Q := @
msg = @
else
Q := @
msg = @printf '  %-7s %s\n' '$(1)' '$(2)';
endif

# Generated headers (the version) live in $(B)/gen, under the ring that includes them.
GEN := $(B)/gen
INCLUDES := -Idaemon -I$(GEN) -I.
BASE_CFLAGS := -std=c17 -D_DEFAULT_SOURCE -D_GNU_SOURCE $(OPT) $(WARN) $(HARDEN_CFLAGS) \
	$(SAN_FLAGS) $(INCLUDES) -MMD -MP
# The user's CFLAGS and LDFLAGS come last so they can override ours.
ALL_CFLAGS = $(BASE_CFLAGS) $(PKG_CFLAGS) $(CHECK_CFLAGS) $(CFLAGS)
PURE_CFLAGS = $(BASE_CFLAGS) $(CFLAGS)
ALL_LDFLAGS = $(HARDEN_LDFLAGS) $(SAN_FLAGS) $(LDFLAGS)

main_srcs = $(filter %_main.c,$(1))
lib_srcs = $(filter-out %_main.c,$(1))
objs = $(patsubst %.c,$(B)/obj/%.o,$(1))

UTIL_SRCS := $(call lib_srcs,$(wildcard daemon/util/*.c))
DBC_SRCS := $(call lib_srcs,$(wildcard daemon/dbc/*.c))
CORE_SRCS := $(call lib_srcs,$(wildcard daemon/core/*.c))
ADV_SRCS := $(call lib_srcs,$(wildcard daemon/adv/*.c))
MAP_SRCS := $(call lib_srcs,$(wildcard daemon/map/*.c))
SHELL_SRCS := $(call lib_srcs,$(wildcard daemon/shell/*.c))
TOOLS_SRCS := $(call lib_srcs,$(wildcard daemon/tools/*.c))
SIM_SRCS := $(call lib_srcs,$(wildcard sim/*.c))
MAIN_SRCS := $(call main_srcs,$(wildcard daemon/*/*.c sim/*.c))
UNIT_SRCS := $(wildcard tests/unit/check_*.c sim/tests/check_*.c)
BENCH_SRCS := $(wildcard tests/bench/bench_*.c)
# Helper programs of the benchmarks (e.g. the minimal receive-and-send floor): built, not run.
BENCH_TOOL_SRCS := $(wildcard tests/bench/tools/*.c)
FUZZ_SRCS := $(wildcard tests/fuzz/fuzz_*.c)

LIB_UTIL := $(B)/lib/libsuspd_util.a
LIB_DBC := $(B)/lib/libsuspd_dbc.a
LIB_CORE := $(B)/lib/libsuspd_core.a
LIB_ADV := $(B)/lib/libsuspd_adv.a
LIB_MAP := $(B)/lib/libsuspd_map.a
LIB_SHELL := $(B)/lib/libsuspd_shell.a
LIB_TOOLS := $(B)/lib/libsuspd_tools.a
LIB_SIM := $(B)/lib/libsuspd_sim.a
# Link order: users before what they use.
LIBS_ALL := $(LIB_TOOLS) $(LIB_SIM) $(LIB_SHELL) $(LIB_MAP) $(LIB_ADV) $(LIB_CORE) $(LIB_DBC) \
	$(LIB_UTIL)
PURE_LIBS := $(LIB_UTIL) $(LIB_DBC) $(LIB_CORE) $(LIB_ADV) $(LIB_MAP)
# The pure rings in link order, for the tests that must link nothing else.
PURE_LINK := $(LIB_MAP) $(LIB_ADV) $(LIB_CORE) $(LIB_DBC) $(LIB_UTIL)
# Unit tests of the pure rings: compiled without the I/O libraries' include paths and linked
# against PURE_LINK, libm and Check only, so the link proves the module needs no shell. A test
# that needs a data file reads it itself with stdio. The others link every library.
PURE_TESTS := check_adv check_busstate check_conf_finish check_dbc check_dbc_noalloc \
	check_dbc_pool check_diag check_evlog check_map check_names_dbc check_ratelimit \
	check_runner check_sag check_sched check_spring check_strbuf check_view check_ride check_svg \
	check_dtc_svc

bin_name = $(subst _,-,$(patsubst %_main,%,$(basename $(notdir $(1)))))
PROGS := $(foreach m,$(MAIN_SRCS),$(B)/bin/$(call bin_name,$(m)))
UNIT_PROGS := $(foreach u,$(UNIT_SRCS),$(B)/tests/$(basename $(notdir $(u))))
# The shipped configuration as the daemon's loader reads it, for the pure tests of the mapping
# ring (tests/unit/fixture/conf_fixture.h): the tool is built with the tests, the fixture made
# by check-unit (tests/check-cross makes it under the target's emulator).
CONF_FIXTURE_TOOL := $(B)/tests/fixture/conf-fixture
CONF_FIXTURE := $(B)/tests/suspd-conf.fixture
BENCH_PROGS := $(patsubst tests/bench/%.c,$(B)/bench/%,$(BENCH_SRCS))
BENCH_TOOLS := $(patsubst tests/bench/tools/%.c,$(B)/bench/tools/%,$(BENCH_TOOL_SRCS))
# The integration tests' allocation-failure seam (LD_PRELOAD; nothing of it in the daemon).
FAILALLOC := $(B)/tests/failalloc.so

# The one version string: the top entry of debian/changelog without its Debian revision
# ("0.1.0-1" -> "0.1.0"). The header is rewritten only when the text changes.
VERSION := $(shell sed -n '1s/^[^(]*(\([^)]*\)).*/\1/p' debian/changelog | sed 's/-[^-]*$$//')
ifeq ($(VERSION),)
$(error cannot read the version from debian/changelog)
endif
# Written when the Makefile is read (not by a rule): a rule whose output keeps its old date
# when the text is unchanged would run on every make.
VERSION_H := $(GEN)/util/version_gen.h
$(shell mkdir -p $(GEN)/util && \
	printf '/* Generated from debian/changelog by the Makefile. */\n#define SUSPD_VERSION "%s"\n' \
	'$(VERSION)' >$(VERSION_H).tmp && \
	{ cmp -s $(VERSION_H).tmp $(VERSION_H) && rm -f $(VERSION_H).tmp || mv -f $(VERSION_H).tmp $(VERSION_H); })
$(B)/obj/daemon/util/version.o: $(VERSION_H)

.PHONY: all
all: $(PROGS) $(UNIT_PROGS) $(CONF_FIXTURE_TOOL) $(BENCH_PROGS) $(BENCH_TOOLS) $(FAILALLOC)

$(FAILALLOC): tests/integration/failalloc.c
	@mkdir -p $(@D)
	$(call msg,CC,$@)$(CC) -std=c17 -O2 -fPIC -shared $(WARN) -Wno-missing-prototypes \
		-o $@ $<

# Pure rings: compiled without the I/O libraries' include paths, so a stray include fails.
PURE_RINGS := util dbc core adv map
define make_pure_obj
$(B)/obj/daemon/$(1)/%.o: daemon/$(1)/%.c
	@mkdir -p $$(@D)
	$$(call msg,CC,$$<)$$(CC) $$(PURE_CFLAGS) -c -o $$@ $$<
endef
$(foreach r,$(PURE_RINGS),$(eval $(call make_pure_obj,$(r))))

$(B)/obj/%.o: %.c
	@mkdir -p $(@D)
	$(call msg,CC,$<)$(CC) $(ALL_CFLAGS) -c -o $@ $<

define make_lib
$(1): $(call objs,$(2))
	@mkdir -p $$(@D)
	$$(call msg,AR,$$@)rm -f $$@ && $$(AR) rcs $$@ $$^
endef
$(eval $(call make_lib,$(LIB_UTIL),$(UTIL_SRCS)))
$(eval $(call make_lib,$(LIB_DBC),$(DBC_SRCS)))
$(eval $(call make_lib,$(LIB_CORE),$(CORE_SRCS)))
$(eval $(call make_lib,$(LIB_ADV),$(ADV_SRCS)))
$(eval $(call make_lib,$(LIB_MAP),$(MAP_SRCS)))
$(eval $(call make_lib,$(LIB_SHELL),$(SHELL_SRCS)))
$(eval $(call make_lib,$(LIB_TOOLS),$(TOOLS_SRCS)))
$(eval $(call make_lib,$(LIB_SIM),$(SIM_SRCS)))

# An archive may have no module yet; give ar one empty object so the link still works.
$(B)/obj/empty.o:
	@mkdir -p $(@D)
	$(Q)echo 'typedef int suspd_empty_unit;' | $(CC) $(PURE_CFLAGS) -x c -c -o $@ -
$(LIBS_ALL): $(B)/obj/empty.o

define make_prog
$(B)/bin/$(call bin_name,$(1)): $(call objs,$(1)) $(LIBS_ALL)
	@mkdir -p $$(@D)
	$$(call msg,LD,$$@)$$(CC) $$(ALL_LDFLAGS) -pthread -o $$@ $$< $(LIBS_ALL) $$(PKG_LIBS) -lm
endef
$(foreach m,$(MAIN_SRCS),$(eval $(call make_prog,$(m))))

$(B)/tests/check_sim_%: $(B)/obj/sim/tests/check_sim_%.o $(LIBS_ALL)
	@mkdir -p $(@D)
	$(call msg,LD,$@)$(CC) $(ALL_LDFLAGS) -pthread -o $@ $< $(LIBS_ALL) $(PKG_LIBS) $(CHECK_LIBS) -lm

# A pure-ring test ($(1)) is compiled without the I/O libraries' include paths and linked with
# the libraries $(2) alone, Check and libm: the link proves the module needs nothing above them.
define make_pure_test
$(B)/obj/tests/unit/$(1).o: tests/unit/$(1).c
	@mkdir -p $$(@D)
	$$(call msg,CC,$$<)$$(CC) $$(PURE_CFLAGS) $$(CHECK_CFLAGS) -c -o $$@ $$<

$(B)/tests/$(1): $(B)/obj/tests/unit/$(1).o $(2)
	@mkdir -p $$(@D)
	$$(call msg,LD,$$@)$$(CC) $$(ALL_LDFLAGS) -pthread -o $$@ $$< $(2) $$(CHECK_LIBS) -lm
endef
$(foreach t,$(PURE_TESTS),$(eval $(call make_pure_test,$(t),$(PURE_LINK))))
# The unit test of a control-core module (tests/unit/check_<module>.c for daemon/core/<module>.c)
# links the core library and the util ring below it alone.
CORE_TESTS := $(filter $(patsubst daemon/core/%.c,check_%,$(CORE_SRCS)), \
	$(basename $(notdir $(UNIT_SRCS))))
$(foreach t,$(CORE_TESTS),$(eval $(call make_pure_test,$(t),$(LIB_CORE) $(LIB_UTIL))))

$(B)/tests/%: $(B)/obj/tests/unit/%.o $(LIBS_ALL)
	@mkdir -p $(@D)
	$(call msg,LD,$@)$(CC) $(ALL_LDFLAGS) -pthread -o $@ $< $(LIBS_ALL) $(PKG_LIBS) $(CHECK_LIBS) -lm

$(B)/bench/tools/%: $(B)/obj/tests/bench/tools/%.o $(LIBS_ALL)
	@mkdir -p $(@D)
	$(call msg,LD,$@)$(CC) $(ALL_LDFLAGS) -pthread -o $@ $< $(LIBS_ALL) $(PKG_LIBS) -lm

$(B)/bench/%: $(B)/obj/tests/bench/%.o $(LIBS_ALL)
	@mkdir -p $(@D)
	$(call msg,LD,$@)$(CC) $(ALL_LDFLAGS) -pthread -o $@ $< $(LIBS_ALL) $(PKG_LIBS) -lm

-include $(shell find $(B)/obj -name '*.d' 2>/dev/null)

# ---------------------------------------------------------------------------------------------
# Set-up: install the Debian packages that are missing (as root), or print the command.
.PHONY: deps
deps:
	@ARCH='$(ARCH)' vcan-scripts/install-deps

# ---------------------------------------------------------------------------------------------
# Tests. Every suite prints one line 'SUITE: N passed, N failed[, N skipped]'; 'check' adds them
# up and ends with the closing line 'N passed, N failed'.
.PHONY: check check-unit check-integration check-corpus check-systemd check-valgrind \
	check-purity check-layers format-check check-cross check-arm bench fuzz demo

check: deps
	@B='$(B)' MAKE='$(MAKE)' MAKEFLAGS='$(MAKEFLAGS)' tests/run-all

check-unit: $(UNIT_PROGS) $(CONF_FIXTURE)
	@tests/run-unit $(UNIT_PROGS)

$(CONF_FIXTURE_TOOL): $(B)/obj/tests/unit/fixture/conf_fixture_main.o $(LIBS_ALL)
	@mkdir -p $(@D)
	$(call msg,LD,$@)$(CC) $(ALL_LDFLAGS) -pthread -o $@ $< $(LIBS_ALL) $(PKG_LIBS) -lm

$(CONF_FIXTURE): $(CONF_FIXTURE_TOOL) config/suspd.conf
	$(call msg,GEN,$@)$(CONF_FIXTURE_TOOL) config/suspd.conf $@

check-integration: $(PROGS) $(FAILALLOC)
	@B='$(B)' vcan-scripts/run-integration

check-valgrind: $(PROGS) $(FAILALLOC)
	@B='$(B)' SUSPD_WRAP=valgrind vcan-scripts/run-integration

check-corpus: $(PROGS)
	@B='$(B)' tests/corpus/run

# The command-line conventions (issue 18): --help/--version of every program and subcommand,
# the man pages against the help, decode --choices and plain candump on the DBC corpus.
.PHONY: check-tools
check-tools: $(PROGS)
	@B='$(B)' tests/tools/run

check-systemd:
	@tests/systemd/check-units

check-purity: $(PURE_LIBS)
	@tests/check-purity $(PURE_LIBS)

# Nothing in the tree names a place outside the checkout (issue 20).
.PHONY: check-paths
check-paths:
	@tests/check-paths

# suspd.conf(5) and the key reference of docs/configuration.md from the schema tables (issue 14;
# tests/unit/check_conf_doc.c fails until they are regenerated after a table changes).
.PHONY: conf-doc
conf-doc: $(B)/bin/suspd-conf-doc
	@B='$(B)' tests/conf-doc-update

# docs/codes.md is suspctl codes --md (the table of daemon/core/names.c);
# tests/unit/check_codes_doc.c fails until it is regenerated after the table changes.
.PHONY: codes-doc
codes-doc: $(B)/bin/suspctl
	$(call msg,GEN,docs/codes.md)$(B)/bin/suspctl codes --md >docs/codes.md.new && \
		mv docs/codes.md.new docs/codes.md

# The include rules of the rings and no include cycles between modules (tests/check-layers).
check-layers:
	@rc=0; tests/check-layers || rc=1; tests/check-layers-selftest || rc=1; exit $$rc

format-check:
	@files=$$(git ls-files '*.c' '*.h' 2>/dev/null || find daemon tests vcan-scripts -name '*.[ch]'); \
	clang-format --dry-run --Werror $$files && echo "format-check: $$(echo $$files | wc -w) files clean"

check-cross:
	@tests/check-cross

# The cross-built daemon on ARM kernels (arm64, armhf) under qemu-system: the integration
# subset on vcan and the .deb under systemd (tests/arm/check-arm).
check-arm:
	@MAKE='$(MAKE)' tests/arm/check-arm

# Debian packages for the host and the cross targets (see debian/).
.PHONY: deb
deb:
	@MAKE='$(MAKE)' debian/make-deb $(if $(ARCH),$(ARCH),host arm64 armhf)

bench: $(BENCH_PROGS) $(BENCH_TOOLS) $(PROGS)
	@B='$(B)' tests/bench/run $(BENCH_PROGS)

# The ride-quality matrix of issue 6 (docs/simulator.md): first one cell end to end on vcan0
# against the offline run (RIDE_E2E=0 leaves it out; its verdict does not stop the matrix),
# then the matrix for each of RIDE_BENCH_VEHICLES (issue 13 item 5: the core set up for each
# vehicle, and VEHICLE:TUNING with the drop-in of scooter-sim tune where its held-out figures beat
# the default ratios, docs/tuning.md; empty: the escooter with the core's defaults alone, as
# before); RIDE_BENCH_ARGS for a subset or another seed set. The last lines: one per vehicle,
# then the summary of the set.
RIDE_BENCH_ARGS ?=
RIDE_BENCH_VEHICLES ?= escooter,sim/vehicles/kick.conf,sim/vehicles/seated.conf:sim/vehicles/tuned/seated.conf
RIDE_E2E ?= 1
.PHONY: ride-bench truth
ride-bench: $(PROGS)
	@if [ '$(RIDE_E2E)' = 1 ]; then B='$(B)' sim/ride-e2e || \
		echo "ride-e2e: exit $$? (see above; the matrix below is offline)"; fi
	@rc=0; $(B)/bin/scooter-sim truth $(TRUTH_ARGS) || rc=$$?; \
	$(B)/bin/scooter-sim ride-bench $(if $(RIDE_BENCH_VEHICLES),--vehicles $(RIDE_BENCH_VEHICLES)) \
		$(RIDE_BENCH_ARGS) || rc=$$?; exit $$rc

# The advisory against the simulator's ground truth alone (also the start of ride-bench).
truth: $(PROGS)
	@$(B)/bin/scooter-sim truth $(TRUTH_ARGS)

FUZZ_SECONDS ?= 60
fuzz:
	@B='$(B)' FUZZ_SECONDS='$(FUZZ_SECONDS)' tests/fuzz/run $(FUZZ_SRCS)

# A ride on vcan with a fault injected every minute, SOAK_SECONDS long (tests/soak/soak.sh);
# not part of make check.
SOAK_SECONDS ?= 3600
.PHONY: soak
soak: $(PROGS)
	@B='$(B)' SOAK_SECONDS='$(SOAK_SECONDS)' tests/soak/soak.sh

# Every fuzz target once over the seeds of the tree, under ASan and UBSan (part of make check).
.PHONY: check-fuzz-seeds
check-fuzz-seeds: $(VERSION_H)
	@B='$(B)' tests/fuzz/run --replay $(FUZZ_SRCS)

DEMO_SECONDS ?= 30
demo: deps
	@$(MAKE) --no-print-directory all
	@B='$(B)' DEMO_SECONDS='$(DEMO_SECONDS)' vcan-scripts/demo

# ---------------------------------------------------------------------------------------------
SYSTEMDUNITDIR ?= $(shell $(PKG_CONFIG) --variable=systemdsystemunitdir systemd 2>/dev/null || echo /lib/systemd/system)
INSTALL ?= install

.PHONY: install uninstall clean
install: $(PROGS)
	@B='$(B)' DESTDIR='$(DESTDIR)' PREFIX='$(PREFIX)' BINDIR='$(BINDIR)' SBINDIR='$(SBINDIR)' \
		DATADIR='$(DATADIR)' MANDIR='$(MANDIR)' COMPLETIONDIR='$(COMPLETIONDIR)' \
		DOCDIR='$(DOCDIR)' SYSCONFDIR='$(SYSCONFDIR)' SYSTEMDUNITDIR='$(SYSTEMDUNITDIR)' \
		INSTALL='$(INSTALL)' systemd/install.sh install

uninstall:
	@DESTDIR='$(DESTDIR)' PREFIX='$(PREFIX)' BINDIR='$(BINDIR)' SBINDIR='$(SBINDIR)' \
		DATADIR='$(DATADIR)' MANDIR='$(MANDIR)' COMPLETIONDIR='$(COMPLETIONDIR)' \
		DOCDIR='$(DOCDIR)' SYSCONFDIR='$(SYSCONFDIR)' SYSTEMDUNITDIR='$(SYSTEMDUNITDIR)' \
		systemd/install.sh uninstall

clean:
	rm -rf $(BUILD_ROOT)
