# Two commands on a fresh Debian 12 machine: `make demo` and `make test`. Both install what is missing first.
BUILD ?= build
JOBS ?= $(shell nproc)
# Tests, benchmarks, TBB and MPI are optional for the library; this repository builds all of them.
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release $(if $(CI),-DDECONFLICT_WERROR=ON) -DDECONFLICT_TESTS=ON \
  -DDECONFLICT_BENCHMARKS=ON -DDECONFLICT_TBB=ON -DDECONFLICT_MPI=ON

.PHONY: deps configure build test demo bench clean

deps:
	bash scripts/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD) -j $(JOBS)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

demo: build
	$(BUILD)/bin/deconflict paper --out $(BUILD)/paper

bench: build
	$(BUILD)/bin/deconflict_bench --benchmark_repetitions=3 --benchmark_display_aggregates_only=true \
	  --benchmark_out=$(BUILD)/bench.json --benchmark_out_format=json

clean:
	rm -rf $(BUILD)
