# Front door: `make` builds Release into build/, `make test` and `make demo` also install
# what they need first (scripts/install-deps.sh).
BUILD_DIR ?= build
BUILD_TYPE ?= Release
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?=
PYTHON ?= /usr/bin/python3
RESULTS ?= results

.PHONY: all build deps test demo bench check-sanitize fuzz clean format

all: build

deps:
	@bash scripts/install-deps.sh

$(BUILD_DIR)/CMakeCache.txt:
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) -DPython3_EXECUTABLE=$(PYTHON) $(CMAKE_FLAGS)

build: $(BUILD_DIR)/CMakeCache.txt
	cmake --build $(BUILD_DIR) -j $(JOBS)

test: deps
	$(MAKE) build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

demo: deps
	$(MAKE) build
	$(BUILD_DIR)/tron run all --out $(RESULTS)
	@cat $(RESULTS)/summary.md

# The whole C++ test suite under AddressSanitizer and UndefinedBehaviorSanitizer. -O1 and
# line tables only (-g1): instrumenting at -O2 with full debug information takes over twice
# as long to compile, and the sanitizers' reports need no more than file and line.
SANITIZE_DIR ?= build-sanitize
SANITIZE_FLAGS ?= -O1 -g1 -DNDEBUG
check-sanitize: deps
	cmake -S . -B $(SANITIZE_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTRON_SANITIZE=address,undefined \
	  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$(SANITIZE_FLAGS)" \
	  -DTRON_BUILD_BENCHMARKS=OFF -DTRON_BUILD_PYTHON=OFF -DPython3_EXECUTABLE=$(PYTHON)
	cmake --build $(SANITIZE_DIR) -j $(JOBS)
	cd $(SANITIZE_DIR) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
	  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ctest --output-on-failure -j $(JOBS)

# libFuzzer targets (tests/fuzz/): each runs FUZZ_SECONDS seconds; installs clang if missing.
FUZZ_SECONDS ?= 60
fuzz:
	JOBS=$(JOBS) bash tests/fuzz/run.sh $(FUZZ_SECONDS)

bench: deps
	$(MAKE) build
	$(BUILD_DIR)/bench/tron_bench

format:
	find include src apps experiments tests bench python -name '*.hpp' -o -name '*.cpp' | xargs clang-format -i

clean:
	rm -rf $(BUILD_DIR)
