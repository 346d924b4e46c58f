# fracfsi top-level Makefile: `make demo` and `make test` do all set-up on a fresh Debian 12.
BUILD  ?= build
JOBS   ?= $(shell nproc)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release
export OMPI_ALLOW_RUN_AS_ROOT=1
export OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

.PHONY: all deps bench-deps build test demo bench fuzz tradeoff layers clean
.DELETE_ON_ERROR:

all: build

deps:
	@scripts/install-deps.sh scripts/apt-packages.txt

bench-deps: deps
	@scripts/install-deps.sh scripts/apt-packages-bench.txt

$(BUILD)/CMakeCache.txt:
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) $(CTEST_ARGS)

demo: build
	@scripts/demo.sh $(BUILD)

bench: build bench-deps
	@scripts/bench.sh $(BUILD)

fuzz: bench-deps
	@scripts/fuzz.sh $(BUILD)-fuzz 60

tradeoff: build
	@/usr/bin/python3 bench/tradeoff/run.py $(BUILD)

# The include graph of docs/architecture.md (scripts/check_includes.py; Graphviz's dot).
layers: deps
	/usr/bin/python3 scripts/check_includes.py --dot docs/layers.dot --render docs/layers.png

clean:
	rm -rf $(BUILD) $(BUILD)-fuzz
