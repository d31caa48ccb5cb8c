# The two commands of the README:
#   make demo   install what is needed, build, run the main job on the bundled sample
#   make test   install what is needed, build, run every test (ctest, fuzzers, ASan+UBSan)
JOBS ?= $(shell nproc)
BUILD ?= build/release
ASAN_BUILD ?= build/asan
# Wall seconds of the whole fuzz run (every target, as many at once as there are cores).
FUZZ_SECONDS ?= 60
DEMO_OUT ?= out/demo

.PHONY: all deps test-deps build demo test unit slow release-tests asan-configure asan fuzz tidy \
        tidy-naming bench format clean

all: build

deps:
	@scripts/setup-deps.sh

test-deps:
	@scripts/setup-deps.sh --test

build: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DFLOORSCAN_BUILD_TESTS=OFF >/dev/null
	@cmake --build $(BUILD) -j $(JOBS) --target floorscan

demo: build
	@scripts/demo.sh $(BUILD)/bin/floorscan $(DEMO_OUT)

# Every test in the Release build (the quick loop while developing).
unit: test-deps release-tests
	@cmake --build $(BUILD) -j $(JOBS)
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The suites that plan whole scans ("slow": real scans, golden outputs, the accuracy guard,
# drawings, viewer, IFC) in the Release build users run; only what they need is built.
slow: test-deps release-tests
	@cmake --build $(BUILD) -j $(JOBS) --target floorscan floorscan_slow_cli_tests
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -L slow

release-tests:
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DFLOORSCAN_BUILD_TESTS=ON >/dev/null

# Clang: GCC 12 takes over twice as long to compile with -fsanitize=undefined at -O1. The fuzz
# targets are built in the same tree (their parsers also instrumented for coverage).
asan-configure: test-deps
	@cmake -S . -B $(ASAN_BUILD) -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
	    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DFLOORSCAN_SANITIZE=ON \
	    -DFLOORSCAN_FUZZ=ON -DFLOORSCAN_BUILD_TESTS=ON >/dev/null

# Every test but the "slow" ones under ASan+UBSan; the longest takes about 1.5 min, so a test that
# hangs fails after 10 instead of ctest's default 25.
asan: asan-configure
	@cmake --build $(ASAN_BUILD) -j $(JOBS)
	@cd $(ASAN_BUILD) && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
	    FLOORSCAN_SANITIZED=1 ctest --output-on-failure -j $(JOBS) -LE slow --timeout 600

fuzz: asan-configure
	@cmake --build $(ASAN_BUILD) -j $(JOBS) --target fuzzers
	@scripts/run-fuzzers.sh $(ASAN_BUILD)/fuzz $(FUZZ_SECONDS)

# clang-tidy-14 with the checks of .clang-tidy on src/ and apps/, every warning an error; it reads
# the sanitizer tree's compile_commands.json, so only its configuration is needed.
tidy: asan-configure
	@JOBS=$(JOBS) scripts/tidy.sh $(ASAN_BUILD)

# The part of tidy that make test runs: the naming, function-size and override rules (the
# bugprone and performance checks analyse every included Eigen and OpenCV header and take three
# times as long).
TIDY_NAMING = -*,readability-identifier-naming,readability-function-size,modernize-use-override
tidy-naming: asan-configure
	@JOBS=$(JOBS) TIDY_CHECKS='$(TIDY_NAMING)' scripts/tidy.sh $(ASAN_BUILD)

# Every suite, each in one of two builds: the whole-scan suites in Release (GCC), every other
# test and the fuzzers under ASan+UBSan (clang), then clang-tidy's naming rules. `make unit` runs
# the tests in Release.
test: slow asan fuzz tidy-naming
	@echo "make test: all suites passed"

bench:
	@scripts/setup-deps.sh --test
	@scripts/bench.sh

clean:
	rm -rf build out

# Rewrites the C++ sources as .clang-format has them (ctest "format" checks it).
format:
	@clang-format-14 -i $$(git ls-files '*.cpp' '*.h')
