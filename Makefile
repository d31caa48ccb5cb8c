# The two commands of the README:
#   make demo   install what is needed, build, run the main job on the bundled sample
#   make test   install what is needed, build, run every test (ctest, fuzzers, ASan+UBSan)
JOBS ?= $(shell nproc)
BUILD ?= build/release
ASAN_BUILD ?= build/asan
FUZZ_BUILD ?= build/fuzz
FUZZ_SECONDS ?= 20
DEMO_OUT ?= out/demo

.PHONY: all deps test-deps build demo test unit asan fuzz bench format clean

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

unit: test-deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DFLOORSCAN_BUILD_TESTS=ON >/dev/null
	@cmake --build $(BUILD) -j $(JOBS)
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# Clang: GCC 12 takes over twice as long to compile with -fsanitize=undefined at -O1, and this
# build is most of the time of `make test`.
asan: test-deps
	@cmake -S . -B $(ASAN_BUILD) -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
	    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DFLOORSCAN_SANITIZE=ON \
	    -DFLOORSCAN_BUILD_TESTS=ON >/dev/null
	@cmake --build $(ASAN_BUILD) -j $(JOBS)
	@cd $(ASAN_BUILD) && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
	    FLOORSCAN_SANITIZED=1 ctest --output-on-failure -j $(JOBS) -LE slow

fuzz: test-deps
	@CXX=clang++ cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFLOORSCAN_FUZZ=ON >/dev/null
	@cmake --build $(FUZZ_BUILD) -j $(JOBS)
	@scripts/run-fuzzers.sh $(FUZZ_BUILD)/fuzz $(FUZZ_SECONDS)

test: unit fuzz asan
	@echo "make test: all suites passed"

bench:
	@scripts/setup-deps.sh --test
	@scripts/bench.sh

clean:
	rm -rf build out

# Rewrites the C++ sources as .clang-format has them (ctest "format" checks it).
format:
	@clang-format-14 -i $$(git ls-files '*.cpp' '*.h')
