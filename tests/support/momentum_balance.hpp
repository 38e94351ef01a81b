#pragma once
// Newton's third law on a random cluster of 300 overlapping grains in random motion, away from
// the periodic seam: over 50 steps of contacts only, the summed forces and torques vanish to
// round-off (tests/unit/test_integrator.cpp serially, test_threads.cpp on threads).
#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/free_grains.hpp"

namespace densus::scenes {

inline void expect_newton_third_law(const Threads& threads) {
  LudingParams c = luding_from_restitution(1e4, 0.5, 0.4);
  Scene s = free_grains(200.0);
  Rng rng(9);
  add_random_grains(s, rng, 300, 80, 100, 0, 20);
  s.dt = 1e-4;
  StepPipeline pipeline = contacts_only(c);
  pipeline.set_threads(threads);
  finish(s, pipeline);
  for (int step = 0; step < 50; ++step) {
    advance(s, pipeline);
    const NetForce net = net_force(s);
    ASSERT_GT(net.scale, 0.0);
    EXPECT_LT(std::abs(net.fx), 1e-12 * net.scale);
    EXPECT_LT(std::abs(net.fy), 1e-12 * net.scale);
    EXPECT_LT(std::abs(net.lz), 1e-12 * net.scale * 100.0);  // arms up to ~100
  }
}

}  // namespace densus::scenes
