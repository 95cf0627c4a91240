# Two commands on a fresh Debian 12 machine: `make demo` and `make test`. Both install what is missing first.
BUILD ?= build
JOBS ?= $(shell nproc)
# Tests, benchmarks, TBB, MPI and Python are optional for the library; this repository builds all of them. The
# Python module is built for Debian's interpreter, which has numpy and pybind11 (a pyenv python3 earlier on PATH
# need not).
PYTHON ?= /usr/bin/python3
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release $(if $(CI),-DDECONFLICT_WERROR=ON) -DDECONFLICT_TESTS=ON \
  -DDECONFLICT_BENCHMARKS=ON -DDECONFLICT_TBB=ON -DDECONFLICT_MPI=ON -DDECONFLICT_PYTHON=ON \
  -DPython3_EXECUTABLE=$(PYTHON)

.PHONY: deps configure build test demo bench python clean

deps:
	bash scripts/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD) -j $(JOBS)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

# `import deconflict` from build/python: PYTHONPATH=build/python /usr/bin/python3 (docs/python.md).
python: configure
	cmake --build $(BUILD) -j $(JOBS) --target python

demo: build
	$(BUILD)/bin/deconflict paper --out $(BUILD)/paper

bench: build
	$(BUILD)/bin/deconflict_bench --benchmark_repetitions=3 --benchmark_display_aggregates_only=true \
	  --benchmark_out=$(BUILD)/bench.json --benchmark_out_format=json

clean:
	rm -rf $(BUILD)
