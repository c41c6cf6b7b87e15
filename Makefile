# Thin wrapper over CMake. `make demo` and `make test` work on a fresh Debian 12.
BUILD_DIR ?= build
BUILD_TYPE ?= Release
CMAKE_FLAGS ?=
JOBS ?= $(shell nproc)

.PHONY: deps configure build test demo bench format format-check clean

deps:
	@bash scripts/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS)

demo: build
	$(BUILD_DIR)/bin/stereoguide demo

bench: build
	$(BUILD_DIR)/bin/sg_bench --benchmark_counters_tabular=true

FORMAT_FILES = git ls-files '*.cpp' '*.hpp' ':!:third_party/*'

format:
	$(FORMAT_FILES) | xargs clang-format -i

# Fails (and names the files) when a C++ file is not as clang-format would write it; CI runs it.
format-check: deps
	$(FORMAT_FILES) | xargs clang-format --dry-run --Werror

clean:
	rm -rf $(BUILD_DIR)
