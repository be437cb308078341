# motornet - build, test, benchmark. `make` builds build/motornet and build/libmotornet.a
# (the physics core: no I/O). `make check` installs what is missing, then runs every test,
# plainly and under AddressSanitizer + UBSan (the four slowest sanitizer runs in
# `make check-asan-long`).

.DEFAULT_GOAL := all
CC      ?= cc
# The Python of `motornet report` and the plot tools: Debian's, which has matplotlib.
PYTHON  ?= /usr/bin/python3
CFLAGS  ?= -O2 -g
WARN     = -std=c11 -Wall -Wextra -Werror -D_XOPEN_SOURCE=700
# The code version stored with every campaign (falls back to the source's own when not in git).
VERSION := $(shell git describe --always --dirty 2>/dev/null)
WARN    += $(if $(VERSION),-DMOTORNET_VERSION='"$(VERSION)"')
# A -D flag is no prerequisite: the three files that use it depend on this file, rewritten only
# when the version changes (else --version and campaigns' created_by go stale after a commit).
build/gen/version.txt: FORCE
	@mkdir -p $(@D); [ -f $@ ] && [ "$$(cat $@)" = '$(VERSION)' ] || echo '$(VERSION)' > $@
FORCE:
# Where the libraries are (docs/CLUSTER.md, "Building without root"): pkg-config for those
# that ship a .pc (GSL, SQLite, libyaml); SUITESPARSE_INC and SUITESPARSE_LIB for CHOLMOD
# (SuiteSparse 5 ships none); PREFIX, one prefix holding them all (a conda or spack
# environment, a site's install), searched first and linked with its rpath.
PREFIX          ?=
PKG_CONFIG      ?= pkg-config
PKGS             = gsl sqlite3 yaml-0.1
SUITESPARSE_INC ?= $(if $(PREFIX),$(PREFIX)/include/suitesparse,/usr/include/suitesparse)
SUITESPARSE_LIB ?= $(if $(PREFIX),-L$(PREFIX)/lib -Wl$(comma)-rpath$(comma)$(PREFIX)/lib)
comma := ,
PKG_ENV   = $(if $(PREFIX),PKG_CONFIG_PATH=$(PREFIX)/lib/pkgconfig:$$PKG_CONFIG_PATH)
PKG_CFLAGS := $(shell $(PKG_ENV) $(PKG_CONFIG) --cflags $(PKGS) 2>/dev/null)
PKG_LIBS   := $(or $(shell $(PKG_ENV) $(PKG_CONFIG) --libs $(PKGS) 2>/dev/null),-lgsl -lgslcblas -lsqlite3 -lyaml)
INCS     = -Iinclude $(if $(PREFIX),-I$(PREFIX)/include) -I$(SUITESPARSE_INC) $(PKG_CFLAGS)
OMP      = -fopenmp
# GSL's CBLAS before CHOLMOD: both it and CHOLMOD's libblas define cblas_*, and the first
# loaded wins; GSL's minimizers must keep the rounding of GSL's own (same bytes as ever).
LIBS     = $(SUITESPARSE_LIB) $(PKG_LIBS) -lcholmod -lm
TESTLIBS = -lcmocka

CORE_SRC = $(wildcard src/core/*.c)
APP_SRC  = $(filter-out src/app/main.c,$(wildcard src/app/*.c))
TEST_SRC = $(wildcard tests/test_*.c)
# The store's migrations: schema/*.sql is the only copy, compiled in as C strings.
SCHEMA_SQL = $(sort $(wildcard schema/*.sql))

build/gen/store_schema.c: $(SCHEMA_SQL) tools/schema_c.sh
	@mkdir -p $(@D)
	sh tools/schema_c.sh $(SCHEMA_SQL) > $@.tmp && mv $@.tmp $@

# One build tree per flavour: build/ (optimised), build/asan/ (sanitizers) and build/pic/ (the
# objects of the shared library).
define flavour
$(1)/core/%.o: src/core/%.c $$(wildcard include/*.h src/core/*.h) | $(1)/core
	$$(CC) $$(WARN) $(2) $$(INCS) $$(OMP) -c $$< -o $$@
$(1)/app/%.o: src/app/%.c $$(wildcard include/*.h) | $(1)/app
	$$(CC) $$(WARN) $(2) $$(INCS) $$(OMP) -c $$< -o $$@
$(1)/app/main.o $(1)/app/cli_run.o $(1)/app/api.o: build/gen/version.txt
$(1)/app/cli_report.o: WARN += -DMOTORNET_PYDIR='"$(CURDIR)/src/python"' -DMOTORNET_PYTHON='"$(PYTHON)"'
$(1)/libmotornet.a: $$(patsubst src/core/%.c,$(1)/core/%.o,$$(CORE_SRC))
	rm -f $$@ && ar rcs $$@ $$^
$(1)/app/store_schema.o: build/gen/store_schema.c $$(wildcard include/*.h) | $(1)/app
	$$(CC) $$(WARN) $(2) $$(INCS) -c $$< -o $$@
$(1)/libmotornet_app.a: $$(patsubst src/app/%.c,$(1)/app/%.o,$$(APP_SRC)) $(1)/app/store_schema.o
	rm -f $$@ && ar rcs $$@ $$^
$(1)/motornet: $(1)/app/main.o $(1)/libmotornet_app.a $(1)/libmotornet.a
	$$(CC) $(2) $$(OMP) $$^ $$(LIBS) -o $$@
$(1)/tests/%: tests/%.c $(1)/libmotornet_app.a $(1)/libmotornet.a $$(wildcard tests/*.h) | $(1)/tests
	$$(CC) $$(WARN) $(2) $$(INCS) $$(OMP) $$< $(1)/libmotornet_app.a $(1)/libmotornet.a $$(LIBS) $$(TESTLIBS) -o $$@
$(1)/core $(1)/app $(1)/tests:
	mkdir -p $$@
endef

ASAN = -O1 -g -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
$(eval $(call flavour,build,$(CFLAGS)))
$(eval $(call flavour,build/asan,$(ASAN)))
$(eval $(call flavour,build/pic,$(CFLAGS) -fPIC))

# build/libmotornet.so, for bindings (src/python): the core and the app pieces of one realization
# (its options, the JSON, job texts for stored realizations), exporting only motornet_api.h's
# mn_* entry points. It links $(LIBS) as build/motornet does, in the same order: the order
# decides whether GSL's cblas_* calls bind to libgslcblas or to the libblas that CHOLMOD
# brings (LD_DEBUG=bindings), and so the last bits of G and of the ramps (a sigma_c 1.5e-11
# apart at W = 8); tests/check_python.sh compares them with the program's.
SO_APP  = api realize_cmd realize_opts cli_opts json_out mem_limit job job_axes yaml_check canon
build/pic/api.map: | build/pic/app
	echo '{ global: mn_*; local: *; };' > $@
build/libmotornet.so: $(patsubst %,build/pic/app/%.o,$(SO_APP)) build/pic/libmotornet.a build/pic/api.map
	$(CC) -shared $(CFLAGS) $(OMP) -Wl,--no-undefined -Wl,--version-script=build/pic/api.map \
	  $(filter %.o %.a,$^) $(LIBS) -o $@

# The benchmark and study tools (make bench, tools/*.sh) are built by make check too, so that
# a change of the library's interfaces cannot leave them broken unseen.
TOOLS      = $(patsubst tools/%.c,build/tools/%,$(wildcard tools/*.c))
build/tools/%: tools/%.c build/libmotornet_app.a build/libmotornet.a | build/tools
	$(CC) $(WARN) $(CFLAGS) $(INCS) $(OMP) $< build/libmotornet_app.a build/libmotornet.a $(LIBS) -o $@
build/tools:
	mkdir -p $@

TESTS      = $(patsubst tests/%.c,build/tests/%,$(TEST_SRC))
ASAN_TESTS = $(patsubst tests/%.c,build/asan/tests/%,$(TEST_SRC))

.PHONY: all deps run check check-build check-fast check-asan-long bench figures report clean format \
        python FORCE
all: build/motornet build/libmotornet.a build/libmotornet.so

# Debian packages the build, the tests and the peer checks need; installs only what is missing.
DEPS = gcc make libgsl-dev libsqlite3-dev sqlite3 libyaml-dev libsuitesparse-dev \
       libcmocka-dev lammps python3 python3-matplotlib clang libclang-rt-14-dev valgrind \
       librsvg2-bin chromium python3-numpy python3-pandas python3-cffi python3-pytest python3-venv
# $(call install-missing,PACKAGES): apt-get install those of PACKAGES that are not installed.
define install-missing
	@missing=$$(for p in $(1); do dpkg -s $$p >/dev/null 2>&1 || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "installing:" $$missing; \
	  if [ "$$(id -u)" = 0 ]; then SUDO=; else SUDO=sudo; fi; \
	  $$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq $$missing; \
	fi
endef
deps:
	$(call install-missing,$(DEPS))
	@# the report pages' browser check drives Debian's chromium with playwright-core (npm)
	@command -v npm >/dev/null 2>&1 || DEBIAN_FRONTEND=noninteractive apt-get install -y -qq npm
	@[ -d tests/browser/node_modules/playwright-core ] || \
	  npm ci --prefix tests/browser --no-audit --no-fund --loglevel=error

# `import motornet` (docs/PYTHON.md): build/venv, a virtual environment over Debian's packages
# (numpy, pandas, matplotlib: --system-site-packages) with src/python installed editable, so an
# edit of the package or a rebuilt build/libmotornet.so needs no reinstall.
python: deps build/libmotornet.so
	[ -x build/venv/bin/python ] || /usr/bin/python3 -m venv --system-site-packages build/venv
	build/venv/bin/python -m pip install --quiet --no-build-isolation --no-deps -e src/python

# The README's first command: the embedded default campaign into results.db.
run: deps build/motornet
	./build/motornet run jobs/quick.yaml --db results.db

# The tests as FLAVOUR:TEST for tests/run_all.sh, which runs TEST_JOBS of them at a time:
# every tests/test_*.c and tests/check_*.sh, plainly (build) and under sanitizers (build/asan),
# but for the sanitizer runs of the slowest (ASAN_LONG, shell checks and unit tests alike),
# which check-asan-long runs, longest first (CI runs both). SLOW_TESTS are make check's tests
# of 8 CPU s or more on this machine (the CPU column of its output), longest first: they start
# first and the short ones fill in behind them, so that the CPUs finish together.
TEST_JOBS   ?= $(shell nproc 2>/dev/null || echo 2)
UNIT_TESTS   = $(notdir $(basename $(TEST_SRC)))
SHELL_CHECKS = $(notdir $(wildcard tests/check_*.sh))
ASAN_LONG    = check_adaptive.sh check_docs.sh check_report.sh check_plot.sh test_relax_trust \
               check_figures.sh check_limits.sh test_realize check_campaign.sh check_span.sh \
               test_lammps check_merge.sh test_realize_grule check_grule.sh test_realize_fallback \
               test_realize_default
SLOW_TESTS   = build:check_docs.sh build:check_adaptive.sh build:check_figures.sh \
               build:check_report.sh build:check_plot.sh build:test_relax_trust \
               build:test_lammps build:test_nullmodes build:test_realize_default \
               build/asan:check_signals.sh build/asan:check_torture.sh build:check_python.sh \
               build/asan:check_fuzz_regress.sh build/asan:test_nullmodes \
               build:check_campaign.sh build/asan:test_job \
               build:check_fuzz_regress.sh build:test_realize_extreme
FAST_TESTS   = $(addprefix build:,$(SHELL_CHECKS) $(UNIT_TESTS)) \
               $(addprefix build/asan:,$(filter-out $(ASAN_LONG),$(SHELL_CHECKS) $(UNIT_TESTS)))
RUN_TESTS    = sh tests/run_all.sh -j $(TEST_JOBS)

# build/motornet first, then the rest beside the quick store (make -j starts jobs in the order
# of its walk through all prerequisites, and links only on its next walk)
check: deps
	$(MAKE) --no-print-directory -j$(TEST_JOBS) build/motornet
	$(MAKE) --no-print-directory -j$(TEST_JOBS) check-build
	$(MAKE) --no-print-directory check-fast

check-build: build/tests/quick.db build/motornet build/asan/motornet build/libmotornet.so \
             $(TESTS) $(ASAN_TESTS) $(TOOLS)

# The store of the quick campaign, made once by build/motornet for the plain checks that read
# it (check_docs, check_report: tests/lib.sh's quick_store), again whenever the binary or the
# job changes.
build/tests/quick.db: build/motornet jobs/quick.yaml | build/tests
	rm -f $@ $@.tmp*
	build/motornet run jobs/quick.yaml --db $@.tmp --threads 1 --quiet && mv $@.tmp $@

check-fast: check-build
	@$(RUN_TESTS) $(filter $(FAST_TESTS),$(SLOW_TESTS)) $(filter-out $(SLOW_TESTS),$(FAST_TESTS))

check-asan-long: deps
	$(MAKE) --no-print-directory -j$(TEST_JOBS) build/asan/motornet build/libmotornet.so \
	  $(addprefix build/asan/tests/,$(filter test_%,$(ASAN_LONG)))
	@$(RUN_TESTS) $(addprefix build/asan:,$(ASAN_LONG))

bench: deps build/motornet
	sh tools/bench.sh

# The paper's figures: the figure campaigns into out/figures.db, then the plots (docs/REPRODUCTION.md).
# `make figures SCALE=paper`: the W = 64 campaigns into docs/data/figures.db (tools/figures.sh).
figures: deps build/motornet
	sh tools/figures.sh

# The report of the shipped W = 64 store (docs/report/, linked from the README).
report: deps build/motornet
	./build/motornet report --db docs/data/figures.db --out docs/report

clean:
	rm -rf build

format:
	clang-format -i src/*/*.c include/*.h tests/*.c

# ---- Hardening (docs/RELIABILITY.md): libFuzzer targets, valgrind, crash torture.
# The fuzz targets and the code they reach are built with clang (libFuzzer + ASan + UBSan)
# into build/fuzz/; the run engine and the commands that use OpenMP (runner.c, cli_run.c,
# cli_validate.c) are not needed by either target.
FUZZ_CC      = clang
FUZZ_SAN     = -O1 -g -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
FUZZ_SECONDS ?= 60
FUZZ_SRC     = $(CORE_SRC) $(filter-out src/app/runner.c src/app/cli_run.c src/app/cli_validate.c,$(APP_SRC))
FUZZ_TARGETS = build/fuzz/fuzz_job build/fuzz/fuzz_realize_args
.PHONY: fuzz fuzz-build fuzz-regress check-valgrind torture
build/fuzz/obj/%.o: src/%.c $(wildcard include/*.h)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(WARN) $(FUZZ_SAN) -fsanitize=fuzzer-no-link $(INCS) -c $< -o $@
build/fuzz/obj/gen/store_schema.o: build/gen/store_schema.c $(wildcard include/*.h)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(WARN) $(FUZZ_SAN) -fsanitize=fuzzer-no-link $(INCS) -c $< -o $@
build/fuzz/libfuzzed.a: $(patsubst src/%.c,build/fuzz/obj/%.o,$(FUZZ_SRC)) build/fuzz/obj/gen/store_schema.o
	rm -f $@ && ar rcs $@ $^
build/fuzz/fuzz_%: tests/fuzz/fuzz_%.c build/fuzz/libfuzzed.a
	$(FUZZ_CC) $(WARN) $(FUZZ_SAN) -fsanitize=fuzzer $(INCS) $< build/fuzz/libfuzzed.a $(LIBS) -o $@
fuzz-build: $(FUZZ_TARGETS)
# Each target FUZZ_SECONDS seconds from its seed corpus (new inputs go to build/fuzz/corpus_*;
# a crash leaves build/fuzz/crash-* and fails the target: add it to tests/fuzz/regress/).
fuzz: deps $(FUZZ_TARGETS)
	@sh tests/fuzz/run.sh $(FUZZ_SECONDS)
# The regression inputs once each through both targets (make check replays them through
# motornet itself: tests/check_fuzz_regress.sh).
fuzz-regress: $(FUZZ_TARGETS)
	@sh tests/fuzz/run.sh regress
check-valgrind: deps build/motornet
	@MOTORNET=build/motornet sh tests/valgrind.sh
torture: deps build/motornet
	@MOTORNET=build/motornet sh tests/torture.sh $(or $(KILLS),300)

# ---- A campaign on a real SLURM (docs/CLUSTER.md): a one-node cluster on this machine
# (munged, slurmctld, slurmd as root), 4 shards submitted, cancelled, resubmitted, merged and
# compared with the single-machine run; stops the daemons it started. About 30 s.
SLURM_DEPS = slurm-wlm munge
.PHONY: check-slurm
check-slurm: deps build/motornet
	$(call install-missing,$(SLURM_DEPS))
	@MOTORNET=build/motornet sh tests/slurm/check_slurm.sh
