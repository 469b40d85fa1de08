# The two commands of README's Quick start, and a few more. Every target installs what is missing
# first (scripts/install-deps.sh is idempotent and quick when nothing is missing).
BUILD ?= build
SANITIZE_BUILD ?= build-sanitize
JOBS ?= $(shell nproc)
CTEST_FLAGS ?= --output-on-failure -j$(JOBS) --timeout 600

.PHONY: all deps build demo reproduce test test-sanitize bench readme-examples fuzz clean

all: build

deps:
	@./scripts/install-deps.sh

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j$(JOBS)

demo: build
	@mkdir -p results
	./$(BUILD)/hhv compare --cycle nedc --mass 7000 --cap-demand -o results/demo.h5
	@echo "every thesis study beside hhv's: make reproduce (about 20 s) writes results/reproduce/index.html"

# `hhv reproduce --quick`: the thesis's figures beside hhv's, one page (docs/reproduce.md).
reproduce: build
	./$(BUILD)/hhv reproduce --quick -o results/reproduce

# ctest runs $(JOBS) tests at once on $(JOBS) cores, and OpenMP's spinning barriers then cost a
# scheduler slice each (a 1800-step DP: 7 s instead of 7 ms); passive waiting halves the suite's time.
TEST_ENV ?= OMP_WAIT_POLICY=PASSIVE

test: build
	$(TEST_ENV) ctest --test-dir $(BUILD) $(CTEST_FLAGS)

# ASan + UBSan with assertions on, at -O1 -g1: about half the compile time of -O2 -g, and stack
# traces still name file and line (CI runs this after `make test`; keep both under 30 min). Without the
# Python package: ASan inside the interpreter is not workable (cmake/hhv_python.cmake).
test-sanitize: deps
	cmake -S . -B $(SANITIZE_BUILD) -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" -DHHV_SANITIZE=ON -DHHV_BUILD_BENCH=OFF -DHHV_PYTHON=OFF
	cmake --build $(SANITIZE_BUILD) -j$(JOBS)
	$(TEST_ENV) ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --test-dir $(SANITIZE_BUILD) $(CTEST_FLAGS)

bench: build
	@for b in $(BUILD)/bench/hhv_bench_*; do echo "== $$b"; $$b; done

# libFuzzer harnesses of fuzz/ (clang, ASan + UBSan), each for FUZZ_SECONDS, FUZZ_JOBS at a time
# (scripts/fuzz.sh; its log and any crashing input under $(FUZZ_BUILD)/).
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_JOBS ?= 2
FUZZERS ?= cycle_csv map_csv vehicle_toml set_override study_toml checkpoint driveline_toml quarter_car_toml rule_params_toml
fuzz: deps
	cmake -S fuzz -B $(FUZZ_BUILD) -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang
	cmake --build $(FUZZ_BUILD) -j$(JOBS)
	./scripts/fuzz.sh $(FUZZ_BUILD) $(FUZZ_SECONDS) $(FUZZ_JOBS) $(FUZZERS)

# Every `sh` example of README.md, those marked slow too (ctest runs the others).
readme-examples: build
	/usr/bin/python3 tools/readme_examples.py --hhv $(BUILD)/hhv --source . --all

clean:
	rm -rf $(BUILD) $(SANITIZE_BUILD) $(FUZZ_BUILD)
