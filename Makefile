# densus: the two commands of the README are `make figures` and `make test`.
BUILD ?= build
JOBS ?= $(shell nproc)
TIER ?= paper

.PHONY: all deps build test bench figures clean

all: build

deps:
	@bash scripts/install-deps.sh

build: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release > /dev/null
	@cmake --build $(BUILD) -j $(JOBS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -LE paper

bench: build
	@$(BUILD)/bin/densus_bench

figures: build
	@echo "figures: the campaign runner and gnuplot scripts are not built yet (issues 5-7);"
	@echo "         for now this builds the engine; run one point with $(BUILD)/bin/densus_run."

clean:
	rm -rf $(BUILD)
