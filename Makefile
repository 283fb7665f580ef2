# msk — the pipeline. `make demo` runs every stage on the shipped model;
# `make test` builds and runs every test. Both install missing Debian packages first.
SHELL := /bin/bash
.DELETE_ON_ERROR:

BUILD      ?= build
OUT        ?= out
MODEL      ?= datasets/models/arm16.json
EXPERIMENT ?= datasets/experiments/paper.json
THREADS    ?= $(shell nproc)
BIN        := $(BUILD)/bin
SUDO       := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
PACKAGES   := $(shell grep -v '^\s*\#' debian-packages.txt | grep -v '^\s*$$')

.PHONY: all deps build test test-unit test-integration test-regression demo bench clean

all: build

# Installs only what is missing (dpkg-query), so a provisioned machine does nothing.
deps:
	@missing=$$(for p in $(PACKAGES); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q 'install ok installed' || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "make deps: installing" $$missing; \
	  $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $$missing \
	  || { $(SUDO) apt-get update && $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $$missing; }; \
	fi

$(BUILD)/build.ninja: CMakeLists.txt
	cmake -S . -B $(BUILD) -G Ninja

build: deps $(BUILD)/build.ninja
	cmake --build $(BUILD)

test: build
	cd $(BUILD) && ctest --output-on-failure -j 2 --timeout 900

test-unit test-integration test-regression: build
	cd $(BUILD) && ctest --output-on-failure -j 2 -L $(@:test-%=%)

bench: build
	@echo "benchmarks: see bench/README.md"

demo: build
	@echo "demo: no stage exists yet"

clean:
	rm -rf $(BUILD) $(OUT)
