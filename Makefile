# densus: the two commands of the README are `make figures` and `make test`.
BUILD ?= build
JOBS ?= $(shell nproc)
TIER ?= paper

.PHONY: all deps build test bench figures campaign speed-error clean

all: build

deps:
	@bash scripts/install-deps.sh

build: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release > /dev/null
	@cmake --build $(BUILD) -j $(JOBS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

bench: build
	@$(BUILD)/bin/densus_bench

# Every campaign in tier $(TIER) (default paper), then the tables, the fits and the figures.
figures: build
	@bash scripts/reproduce.sh $(TIER) $(JOBS) $(if $(filter 0,$(RUN)),--analyse-only)

# One campaign file: make campaign FILE=campaigns/fig2_fig3.toml TIER=quick
campaign: build
	@$(BUILD)/bin/densus_campaign $(FILE) --tier $(TIER) --jobs $(JOBS)

# The speed-and-error study (campaigns/speed_error.toml): make speed-error [SPEED_TIER=study]  (quick: CI; study: 4 points, ~35 core-min)
SPEED_TIER ?= quick
speed-error: build
	@sh scripts/speed_error.sh $(SPEED_TIER) $(JOBS)

clean:
	rm -rf $(BUILD)
