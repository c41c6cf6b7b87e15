# Thin wrapper over CMake. `make demo` and `make test` work on a fresh Debian 12.
BUILD_DIR ?= build
BUILD_TYPE ?= Release
CMAKE_FLAGS ?=
JOBS ?= $(shell nproc)

.PHONY: deps configure build test install demo bench format format-check clean test-sanitize test-tsan fuzz fuzz-build

deps:
	@bash scripts/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS)

# Headers, libraries, the CLI, the CMake package, the pkg-config file and the Python module under
# PREFIX (README "Install"). Writing to /usr/local needs root: sudo make install, or PREFIX=$$HOME/.local.
PREFIX ?= /usr/local
install: build
	cmake --install $(BUILD_DIR) --prefix $(PREFIX)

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

# Reliability (docs/reliability.md). Each in its own build folder; a sanitizer finding aborts the
# test with its own exit code (86 ASan, 87 UBSan, 88 TSan), never one a test expects.
# OpenCV's USB camera backends (gphoto2, FireWire) are off in these runs: probing them for a missing
# camera or a non-video file leaks libusb device lists inside those uninstrumented libraries (from a
# plugin already unloaded, so no suppression can name it); CI machines have no such cameras.
SANITIZE_DIR ?= build-sanitize
TSAN_DIR ?= build-tsan
FUZZ_DIR ?= build-fuzz
FUZZ_SECONDS ?= 30
SANITIZER_ENV = ASAN_OPTIONS=exitcode=86:detect_leaks=1:abort_on_error=0 \
	LSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitizer/lsan.supp:print_suppressions=0 \
	UBSAN_OPTIONS=exitcode=87:print_stacktrace=1 TSAN_OPTIONS=exitcode=88:halt_on_error=1:suppressions=$(CURDIR)/tests/sanitizer/tsan.supp \
	OPENCV_VIDEOIO_PRIORITY_GPHOTO2=0 OPENCV_VIDEOIO_PRIORITY_FIREWIRE=0

# AddressSanitizer + UndefinedBehaviorSanitizer over the whole test suite. Without the Python
# module: an uninstrumented interpreter cannot load instrumented libraries (ASan must come first).
test-sanitize: deps
	cmake -S . -B $(SANITIZE_DIR) -DCMAKE_BUILD_TYPE=Release -DSG_SANITIZE=address,undefined \
		-DSG_BUILD_BENCH=OFF -DSG_BUILD_PYTHON=OFF $(CMAKE_FLAGS)
	cmake --build $(SANITIZE_DIR) -j $(JOBS)
	$(SANITIZER_ENV) ctest --test-dir $(SANITIZE_DIR) --output-on-failure -j $(JOBS)

# ThreadSanitizer over what runs on several threads: the Monte-Carlo experiments, the progress bar.
# Races inside uninstrumented OpenCV and TBB are suppressed (tests/sanitizer/tsan.supp): TSan cannot
# see their synchronisation; our threads are what this run checks.
TSAN_TESTS = test_experiments test_core
test-tsan: deps
	cmake -S . -B $(TSAN_DIR) -DCMAKE_BUILD_TYPE=Release -DSG_SANITIZE=thread \
		-DSG_BUILD_BENCH=OFF -DSG_BUILD_PYTHON=OFF $(CMAKE_FLAGS)
	cmake --build $(TSAN_DIR) -j $(JOBS) --target $(TSAN_TESTS)
	for t in $(TSAN_TESTS); do $(SANITIZER_ENV) $(TSAN_DIR)/bin/$$t || exit 1; done

# libFuzzer targets (fuzz/README.md), built with clang; each runs FUZZ_SECONDS from its corpus.
fuzz-build: deps
	cmake -S . -B $(FUZZ_DIR) -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++-14 \
		-DSG_SANITIZE=fuzzer-no-link,address,undefined -DSG_BUILD_FUZZERS=ON -DSG_BUILD_BENCH=OFF \
		$(CMAKE_FLAGS)
	cmake --build $(FUZZ_DIR) -j $(JOBS) --target sg_fuzzers

fuzz: fuzz-build
	bash fuzz/run.sh $(FUZZ_DIR)/bin $(FUZZ_SECONDS)

clean:
	rm -rf $(BUILD_DIR)
