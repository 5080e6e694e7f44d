// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <cstdlib>
#include <stdexcept>

#include "support.hpp"

using namespace xcsrr;
using test::unit_bounds;

namespace {
Agent trained(std::uint64_t seed, int window = 1, double noise_share = 1.0, double gamma = 0.0) {
  Params p;
  p.N = 200;
  p.noise_share = noise_share;
  if (window > 1) p.gamma = gamma, p.credit_window = window;
  Agent a(p, unit_bounds(2), unit_bounds(1), seed);
  Rng env(seed + 1);
  for (int t = 0; t < 500; ++t) {
    const double x[2] = {env.uniform(), env.uniform()};
    const double* out = a.act(x, true, true);
    a.reward(10.0 * (1.0 - std::fabs(out[0] - x[0] * x[1])), t % 3 == 0);
  }
  return a;
}
}  // namespace

TEST_CASE("a saved agent loads to the same bytes and continues identically") {
  Agent a = trained(3);
  const std::string bytes = a.serialize();
  Agent b = Agent::deserialize(bytes);
  CHECK(b.serialize() == bytes);
  const double x[2] = {0.4, 0.6};
  for (int t = 0; t < 20; ++t) {
    const double va = a.act(x, true, true)[0];
    const double vb = b.act(x, true, true)[0];
    CHECK(va == vb);
    a.reward(va, true);
    b.reward(vb, true);
  }
  CHECK(a.serialize() == b.serialize());
}

TEST_CASE("pending n-step credit is saved and continues identically") {
  for (int window : {2, 5, -5, 102, 105}) {
    // -5: a window of 5 with noise_share 0.5, whose pending sets carry a noisy-step flag;
    // 102, 105: windows of 2 and 5 with gamma 0.5 (n-step Q credit), where after a reward
    // the oldest set, its window full, awaits the next state's max PA.
    const int w = std::abs(window) % 100;
    Agent a = trained(7, w, window < 0 ? 0.5 : 1.0, window > 100 ? 0.5 : 0.0);
    const double x[2] = {0.4, 0.6};
    const double v = a.act(x, true, true)[0];
    a.reward(v, false);  // leaves sets pending in the window
    const std::string bytes = a.serialize();
    Agent b = Agent::deserialize(bytes);
    CHECK(b.serialize() == bytes);
    for (int t = 0; t < 20; ++t) {
      const double va = a.act(x, true, true)[0];
      CHECK(va == b.act(x, true, true)[0]);
      a.reward(va, t == 19);
      b.reward(va, t == 19);
    }
    CHECK(a.serialize() == b.serialize());
  }
}

TEST_CASE("truncated, flipped and foreign bytes are rejected") {
  const std::string bytes = trained(4).serialize();
  CHECK_THROWS_AS(Agent::deserialize(bytes.substr(0, bytes.size() / 2)), std::invalid_argument);
  CHECK_THROWS_AS(Agent::deserialize(""), std::invalid_argument);
  for (std::size_t at : {std::size_t(9), bytes.size() / 3, bytes.size() - 2}) {
    std::string bad = bytes;
    bad[at] = static_cast<char>(bad[at] ^ 0x10);
    CHECK_THROWS_AS(Agent::deserialize(bad), std::invalid_argument);
  }
  CHECK_THROWS_AS(Agent::deserialize(std::string(64, 'x')), std::invalid_argument);
}
