# msk — the pipeline. `make demo` runs every stage on the shipped model;
# `make test` builds and runs every test. Both install missing Debian packages
# first (debian-packages.txt is the one list).
#
# One target per artefact, so make re-runs only what is stale:
#   make movements | cmc | synergies | trials | report
# Staleness follows the experiment *sections* a stage reads (out/.config/*.json
# stamps, rewritten only when their content changes), so editing /synergies
# in the experiment re-runs synergies onwards but not CMC.
#   EXPERIMENT=datasets/experiments/ci.json OUT=out-ci make demo
SHELL := /bin/bash
.DELETE_ON_ERROR:
.SUFFIXES:

BUILD      ?= build
OUT        ?= out
MODEL      ?= datasets/models/arm16.json
EXPERIMENT ?= datasets/experiments/paper.json
THREADS    ?= $(shell nproc)
# Compile jobs of every `cmake --build` below: one per core unless set. Ninja's own default
# is cores + 2 (3 on 2 cores); the third compile time-shares the cores and costs more CPU
# than it hides (a clean build 10-18 % slower on this 2-core VM, docs/benchmarks.md §6.1).
export CMAKE_BUILD_PARALLEL_LEVEL ?= $(shell nproc)
BIN        := $(BUILD)/bin
SUDO       := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
PACKAGES   := $(shell grep -v '^\s*\#' debian-packages.txt | grep -v '^\s*$$')
PY         := /usr/bin/python3
STAGE_ARGS := --model $(MODEL) --experiment $(EXPERIMENT) --threads $(THREADS)

have = $(wildcard stages/msk-$(1)/main.cpp)

.PHONY: all deps build test test-unit test-integration test-regression demo bench clean \
        movements cmc synergies trials report docs sweep reference reference-trials sanitize \
        build-by-file

all: build

# The package check runs only when debian-packages.txt is newer than its stamp (a warm
# `make demo` must not ask dpkg about every package): one dpkg-query call lists what is
# installed, and only what is missing goes to apt-get.
DEPS_STAMP := $(BUILD)/.deps-installed
deps: $(DEPS_STAMP)
$(DEPS_STAMP): debian-packages.txt
	@installed=$$(dpkg-query -W -f='$${Package} $${Status}\n' $(PACKAGES) 2>/dev/null | awk '/install ok installed/ {print $$1}'); \
	missing=$$(for p in $(PACKAGES); do echo "$$installed" | grep -qx "$$p" || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "make deps: installing" $$missing; \
	  $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $$missing \
	  || { $(SUDO) apt-get update && $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $$missing; }; \
	fi
	@mkdir -p $(@D) && touch $@

$(BUILD)/build.ninja:
	cmake -S . -B $(BUILD) -G Ninja

build: deps $(BUILD)/build.ninja
	cmake --build $(BUILD)

# Tests are labelled unit / integration / regression (ctest -L).
test: build
	cd $(BUILD) && ctest --output-on-failure -j 2 --timeout 900

test-unit test-integration test-regression: build
	cd $(BUILD) && ctest --output-on-failure -j 2 -L $(@:test-%=%)

# ---------------------------------------------------------------- artefacts
# Executables: every goal that runs a stage goes through `build` first (one ninja call for
# all of them; ninja leaves an unchanged binary's mtime alone, so artefacts are not needlessly
# redone). Here they are only made when missing, so a warm run checks no binary twice.
$(BIN)/msk-%: | $(BUILD)/build.ninja
	@cmake --build $(BUILD) --target msk-$* > /dev/null

# Section stamps: out/.config/<stage>.json holds the canonical JSON of the experiment sections
# the stage reads and is rewritten only when that content changes, so a stage re-runs only when
# its sections did; <stage>.checked marks when it was last compared. The comparison runs while
# make reads this file, for the stamps that exist, when the experiment (or msk-inspect) is newer
# than their .checked: then `make -q` and `make -n`, which run no recipe, judge staleness exactly
# as a real run does (a stamp with a rule of its own was always "to be remade" for them, since an
# unchanged .json stays older than its .checked). A stamp that does not exist yet is made by the
# rule below (by then msk-inspect is built).
STAMP_FOR = $(BIN)/msk-inspect --stage-config msk-$(1) $(EXPERIMENT) > $(OUT)/.config/$(1).json.tmp \
  && { cmp -s $(OUT)/.config/$(1).json.tmp $(OUT)/.config/$(1).json && rm -f $(OUT)/.config/$(1).json.tmp \
       || mv $(OUT)/.config/$(1).json.tmp $(OUT)/.config/$(1).json; } && touch $(OUT)/.config/$(1).checked
STAMPS_NOW := $(patsubst $(OUT)/.config/%.json,%,$(wildcard $(OUT)/.config/*.json))
ifneq ($(and $(STAMPS_NOW),$(wildcard $(BIN)/msk-inspect),$(wildcard $(EXPERIMENT))),)
STAMP_ERRORS := $(shell for s in $(STAMPS_NOW); do c=$(OUT)/.config/$$s.checked; \
  if [ ! -e $$c ] || [ $(EXPERIMENT) -nt $$c ] || [ $(BIN)/msk-inspect -nt $$c ]; then \
    $(call STAMP_FOR,$$s) || { rm -f $(OUT)/.config/$$s.json.tmp; echo $$s; }; fi; done)
$(if $(STAMP_ERRORS),$(error msk-inspect could not read the sections of $(STAMP_ERRORS) in $(EXPERIMENT)))
endif
$(OUT)/.config/%.json: | $(BIN)/msk-inspect
	@mkdir -p $(@D)
	@$(call STAMP_FOR,$*)
.PRECIOUS: $(OUT)/.config/%.json

$(OUT)/movements.h5: $(BIN)/msk-movements $(MODEL) $(OUT)/.config/movements.json
	$(BIN)/msk-movements $(STAGE_ARGS) --out $@

$(OUT)/activations.h5: $(BIN)/msk-cmc $(MODEL) $(OUT)/.config/cmc.json $(OUT)/movements.h5
	$(BIN)/msk-cmc $(STAGE_ARGS) --in $(OUT)/movements.h5 --out $@

$(OUT)/synergies.h5: $(BIN)/msk-synergies $(OUT)/.config/synergies.json $(OUT)/activations.h5 $(OUT)/movements.h5
	$(BIN)/msk-synergies $(STAGE_ARGS) --in $(OUT)/activations.h5 $(OUT)/movements.h5 --out $@

CONDITIONS := $(shell $(PY) -c 'import json,sys; print(" ".join(json.load(open(sys.argv[1]))["conditions"]))' $(EXPERIMENT) 2>/dev/null)
TRIALS     := $(CONDITIONS:%=$(OUT)/trials/%.h5)

$(OUT)/trials/%.h5: $(BIN)/msk-trials $(MODEL) $(OUT)/.config/trials.json $(OUT)/synergies.h5 $(OUT)/activations.h5
	@mkdir -p $(@D)
	$(BIN)/msk-trials $(STAGE_ARGS) --condition $* --in $(OUT)/synergies.h5 $(OUT)/activations.h5 --out $@

# The report takes every trials file there is: all conditions once msk-trials exists,
# else whichever are present (the page marks the others missing). Its templates
# and gnuplot scripts are inputs too.
REPORT_TRIALS := $(if $(call have,trials),$(TRIALS),$(wildcard $(TRIALS)))
REPORT_FILES  := $(wildcard reports/*.html reports/*.css reports/gnuplot/*.gp)
# A sweep, when there is one, gets its section in the report (make sweep makes it).
REPORT_SWEEP  ?= $(wildcard $(OUT)/sweep.h5)

$(OUT)/report/index.html: $(BIN)/msk-report $(OUT)/.config/report.json $(REPORT_TRIALS) $(REPORT_FILES) \
                          $(OUT)/movements.h5 $(OUT)/activations.h5 $(OUT)/synergies.h5 $(REPORT_SWEEP)
	$(BIN)/msk-report $(STAGE_ARGS) --in $(OUT)/movements.h5 $(OUT)/activations.h5 $(OUT)/synergies.h5 \
	  $(REPORT_TRIALS) $(REPORT_SWEEP) --out $(OUT)/report

# The sweep (docs/sweep.md): the learned controllers of the feedback kinds its /sweep uses,
# over start states and random dysfunction sets; then the report with its sweep section.
# Not part of the demo (about 15-25 min on 2 cores for paper.json).
SWEEP_FEEDBACK := $(shell $(PY) -c 'import json,sys; s=json.load(open(sys.argv[1])).get("sweep"); print(" ".join(sorted({f for f in s["start_grid"]["feedback"] if s["start_grid"]["controller"]["kind"] == "learned"} | ({s["robustness"]["feedback"]} if s["robustness"]["controller"]["kind"] == "learned" else set()))) if s else "")' $(EXPERIMENT) 2>/dev/null)
SWEEP_TRIALS   := $(SWEEP_FEEDBACK:%=$(OUT)/trials/%.h5)

$(OUT)/sweep.h5: $(BIN)/msk-sweep $(MODEL) $(OUT)/.config/sweep.json $(OUT)/synergies.h5 $(SWEEP_TRIALS)
	$(BIN)/msk-sweep $(STAGE_ARGS) --in $(OUT)/synergies.h5 $(SWEEP_TRIALS) --out $@

# Its report needs only what the sweep needs (the conditions it did not run show as missing);
# out/report/ gets the sweep section too once sweep.h5 exists (REPORT_SWEEP).
$(OUT)/sweep-report/index.html: $(BIN)/msk-report $(OUT)/.config/report.json $(OUT)/sweep.h5 $(REPORT_FILES) \
                                $(OUT)/movements.h5 $(OUT)/activations.h5 $(OUT)/synergies.h5 $(SWEEP_TRIALS)
	$(BIN)/msk-report $(STAGE_ARGS) --in $(OUT)/movements.h5 $(OUT)/activations.h5 $(OUT)/synergies.h5 \
	  $(SWEEP_TRIALS) $(OUT)/sweep.h5 --out $(OUT)/sweep-report

sweep: build $(OUT)/sweep-report/index.html
	@echo; echo "sweep: $(OUT)/sweep.h5, report: $(OUT)/sweep-report/index.html#sweep"; cat $(OUT)/sweep-report/sweep_table.txt

# Each goal builds first, then makes its artefacts in a sub-make: as plain prerequisites
# `make -j2 synergies` ran a stage while the full build was still linking its binary.
movements: build ; @$(MAKE) --no-print-directory $(OUT)/movements.h5
cmc: build ; @$(MAKE) --no-print-directory $(OUT)/activations.h5
synergies: build ; @$(MAKE) --no-print-directory $(OUT)/synergies.h5
trials: build ; @$(MAKE) --no-print-directory $(TRIALS)
report: build ; @$(MAKE) --no-print-directory $(OUT)/report/index.html

# The demo runs every stage that exists so far, in pipeline order.
DEMO_GOALS := $(if $(call have,movements),$(OUT)/movements.h5) \
              $(if $(call have,cmc),$(OUT)/activations.h5) \
              $(if $(call have,synergies),$(OUT)/synergies.h5) \
              $(if $(call have,trials),$(TRIALS)) \
              $(if $(call have,report),$(OUT)/report/index.html)

demo: build
	@$(MAKE) --no-print-directory $(DEMO_GOALS) $(if $(strip $(DEMO_GOALS)),,_no_stages)
	@echo
	@echo "msk demo ($(EXPERIMENT)) produced:"
	@for f in $(DEMO_GOALS); do [ -e $$f ] && printf '  %s\n' $$f; done
	@if [ -e $(OUT)/report/index.html ]; then echo; echo "report: $(OUT)/report/index.html"; \
	   cat $(OUT)/report/key_table.txt; \
	 else echo "(no report yet: stages not built so far are: $(foreach s,movements cmc synergies trials report,$(if $(call have,$(s)),,msk-$(s))))"; fi

_no_stages:
	@echo "no pipeline stage exists yet"

# ---------------------------------------------------------------- stored reference datasets
# datasets/reference/ci/: each stage's input and expected output on the ci experiment, for
# tests/regression/reference_datasets_test.cpp. Regenerate only for a deliberate, explained
# change of results (datasets/reference/README.md). The stages record their inputs' absolute
# paths in provenance (informational: checks and comparisons use sha256 and datasets, so a
# clone elsewhere passes). `make reference-trials` redoes only
# the trials and the report summary (for gain changes: the stages before them are untouched).
REF        := datasets/reference/ci
REF_EXP    := datasets/experiments/ci.json
REF_MODEL  := datasets/models/arm16.json
REF_ARGS    = --model $(REF_MODEL) --experiment $(REF_EXP) --threads $(THREADS) --force --quiet
REF_CONDITIONS := $(shell $(PY) -c 'import json,sys; print(" ".join(json.load(open(sys.argv[1]))["conditions"]))' $(REF_EXP) 2>/dev/null)

reference: build
	@mkdir -p $(REF)
	$(BIN)/msk-movements $(REF_ARGS) --out $(REF)/movements.h5
	$(BIN)/msk-cmc $(REF_ARGS) --in $(REF)/movements.h5 --out $(REF)/activations.h5
	$(BIN)/msk-synergies $(REF_ARGS) --in $(REF)/activations.h5 $(REF)/movements.h5 --out $(REF)/synergies.h5
	@$(MAKE) --no-print-directory reference-trials

reference-trials: build
	@mkdir -p $(REF)/trials
	rm -f $(REF)/trials/*.h5
	for c in $(REF_CONDITIONS); do \
	  $(BIN)/msk-trials $(REF_ARGS) --condition $$c --in $(REF)/synergies.h5 $(REF)/activations.h5 \
	    --out $(REF)/trials/$$c.h5 || exit 1; done
	tmp=$$(mktemp -d) && $(BIN)/msk-report $(REF_ARGS) --in $(REF)/movements.h5 $(REF)/activations.h5 \
	  $(REF)/synergies.h5 $(REF_CONDITIONS:%=$(REF)/trials/%.h5) --out $$tmp/report \
	  && cp $$tmp/report/summary.json $(REF)/summary.json; rc=$$?; rm -rf $$tmp; exit $$rc

# ---------------------------------------------------------------- sanitizers
# The whole suite built with AddressSanitizer (+ LeakSanitizer) and UndefinedBehaviorSanitizer
# in its own build directory, at -O1 with Eigen's asserts on (never NDEBUG: Simbody,
# CMakeLists.txt). Any report fails the test that triggered it: UBSan halts on the first
# error, ASan/LSan exit non-zero. Durations and why CI does (not) run it: docs/benchmarks.md §5.
# Every file compiled on its own, without the unity batches and the precompiled Simbody header
# of the normal build: a file that does not include what it uses fails here, where a batch or
# the precompiled header would hide it (docs/benchmarks.md §6). ≈ 10 min on 2 cores.
BY_FILE_BUILD ?= build-by-file
build-by-file: deps
	cmake -S . -B $(BY_FILE_BUILD) -G Ninja -DMSK_UNITY_BUILD=OFF -DMSK_PCH=OFF
	cmake --build $(BY_FILE_BUILD) --target all benchmarks

SANITIZE_BUILD ?= build-sanitize
SANITIZE_FLAGS := -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined
sanitize: deps
	cmake -S . -B $(SANITIZE_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Sanitize \
	  -DCMAKE_CXX_FLAGS_SANITIZE="$(SANITIZE_FLAGS)" -DCMAKE_C_FLAGS_SANITIZE="$(SANITIZE_FLAGS)" \
	  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined"
	cmake --build $(SANITIZE_BUILD)
	cd $(SANITIZE_BUILD) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 \
	  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ctest --output-on-failure -j 2 --timeout 3600

# Benchmarks (Google Benchmark binaries in $(BUILD)/bench, plus scripts).
bench: build
	cmake --build $(BUILD) --target benchmarks
	@for b in $(BUILD)/bench/*_bench; do [ -x $$b ] && { echo "== $$b"; $$b --benchmark_min_time=0.5 || exit 1; }; done; true
	@for s in bench/*.sh; do [ -x $$s ] && { echo "== $$s"; BUILD=$(BUILD) $$s || exit 1; }; done; true

# docs/artefacts.md is generated from the artefact schemas.
docs: $(BIN)/msk-inspect
	$(BIN)/msk-inspect --schema-docs > docs/artefacts.md

clean:
	rm -rf $(BUILD) $(OUT)
