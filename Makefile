# irslam: the two set-up commands of the README.
#   make demo   install what is missing, build (Release, build/), run the default scenario into out/demo/
#               and a 50-run Monte Carlo with its plots into out/demo/mc/
#   make test   the same set-up, then the whole test suite
JOBS ?= 2
MAKEFLAGS += --no-print-directory
BUILD ?= build
DEMO_WORLD ?= worlds/rectangle.json

.PHONY: setup configure build demo test bench docs clean

setup:
	@bash scripts/setup.sh

configure: setup
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release >/dev/null

build: configure
	@cmake --build $(BUILD) -j$(JOBS)

demo: build
	@$(BUILD)/apps/irslam run $(DEMO_WORLD) --seed 1 --duration 600 --estimator fej \
	  --association scenario --out out/demo --png out/demo/final.png --video out/demo/run.mp4 \
	  --overwrite
	@$(BUILD)/apps/irslam mc $(DEMO_WORLD) --runs 50 --duration 120 --seed 1000 --out out/demo/mc \
	  --overwrite

test: build
	@cd $(BUILD) && ctest --output-on-failure -j$(JOBS) -LE target

bench: build
	@bash scripts/bench.sh $(BUILD)

# The README's pictures and a preview of every shipped world (docs/worlds/).
docs: build
	@bash scripts/make_docs.sh $(BUILD)

clean:
	@rm -rf $(BUILD)
