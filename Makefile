# irslam: the two set-up commands of the README.
#   make demo   install what is missing, build (Release, build/), run the default scenario into out/demo/
#               and a 50-run Monte Carlo with its plots into out/demo/mc/
#   make test   the same set-up, then the whole test suite
JOBS ?= 2
MAKEFLAGS += --no-print-directory
BUILD ?= build
DEMO_WORLD ?= worlds/rectangle.json

.PHONY: setup configure build demo test test-sanitize fuzz bench docs clean

setup:
	@bash scripts/setup.sh

configure: setup
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release >/dev/null

build: configure
	@cmake --build $(BUILD) -j$(JOBS)

demo: build
	@$(BUILD)/apps/irslam run $(DEMO_WORLD) --seed 1 --duration 600 --estimator oc \
	  --association scenario --out out/demo --png out/demo/final.png --video out/demo/run.mp4 \
	  --overwrite
	@$(BUILD)/apps/irslam mc $(DEMO_WORLD) --runs 50 --duration 120 --seed 1000 --controller vacuum \
	  --estimators oc,fej,ekf --out out/demo/mc \
	  --overwrite

test: build
	@cd $(BUILD) && ctest --output-on-failure -j$(JOBS) -LE target

# The suite again under AddressSanitizer + UndefinedBehaviorSanitizer (RelWithDebInfo, asserts
# on; benchmarks left out), as .ci/run runs it. Third-party leaks: .ci/lsan.supp.
SAN_BUILD ?= build-sanitize
SAN_ENV = ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 \
  LSAN_OPTIONS=suppressions=$(CURDIR)/.ci/lsan.supp:print_suppressions=0 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
test-sanitize: setup
	@cmake -S . -B $(SAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DIRSLAM_SANITIZE=address,undefined \
	  -DIRSLAM_BUILD_BENCHMARKS=OFF >/dev/null
	@$(SAN_ENV) cmake --build $(SAN_BUILD) -j$(JOBS)
	@cd $(SAN_BUILD) && $(SAN_ENV) ctest --output-on-failure -j$(JOBS) -LE target

# libFuzzer (clang, ASan + UBSan): each target runs FUZZ_TIME seconds (make fuzz FUZZ_TIME=600).
FUZZ_BUILD ?= build-fuzz
FUZZ_TIME ?= 60
fuzz:
	@bash scripts/setup.sh fuzz
	@cmake -S . -B $(FUZZ_BUILD) -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
	  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DIRSLAM_SANITIZE=address,undefined -DIRSLAM_BUILD_FUZZERS=ON \
	  -DIRSLAM_BUILD_TESTS=OFF -DIRSLAM_BUILD_BENCHMARKS=OFF -DIRSLAM_BUILD_EXAMPLES=OFF >/dev/null
	@cmake --build $(FUZZ_BUILD) -j$(JOBS) --target world_loader_fuzz r2v_import_fuzz run_config_fuzz irslam
	@bash fuzz/run.sh $(FUZZ_BUILD) $(FUZZ_TIME)

bench: build
	@bash scripts/bench.sh $(BUILD)

# The README's pictures and a preview of every shipped world (docs/worlds/).
docs: build
	@bash scripts/make_docs.sh $(BUILD)

clean:
	@rm -rf $(BUILD)
