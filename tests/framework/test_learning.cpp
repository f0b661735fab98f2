#include <catch2/catch.hpp>

#include <lida/learning.hpp>

TEST_CASE("base-level learning that is off leaves the base level alone", "[learning]") {
  const lida::BaseLevelLearning off;
  CHECK_FALSE(off.enabled());
  CHECK(off.reinforce(0.3) == 0.3);
  CHECK(off.decay(0.3, 100) == 0.3);
  CHECK(off.describe() == "off");
}
