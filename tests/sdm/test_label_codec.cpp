// The label codec (lida/sdm/label_codec.hpp) and the episodic use of the memory it serves: store
// episodes as the OR of their labels' codes, cue with part of one, decode the recalled word.

#include <catch2/catch.hpp>

#include <stdexcept>

#include <lida/sdm/label_codec.hpp>

using lida::sdm::BitVector;
using lida::sdm::Config;
using lida::sdm::LabelCodec;
using lida::sdm::Memory;

TEST_CASE("label codes: fixed, exactly k bits, a set is the OR of its codes", "[sdm]") {
  const LabelCodec codec(256, 16, 7);
  CHECK(codec.code("cup").count() == 16);
  CHECK(codec.code("cup") == LabelCodec(256, 16, 7).code("cup"));
  CHECK_FALSE(codec.code("cup") == codec.code("ball"));
  CHECK_FALSE(codec.code("cup") == LabelCodec(256, 16, 8).code("cup"));  // the seed matters
  BitVector both = codec.code("cup");
  both |= codec.code("ball");
  CHECK(codec.encode({"cup", "ball"}) == both);
  CHECK(codec.encode({}) == BitVector(256));
  CHECK_THROWS_AS(LabelCodec(8, 0, 1), std::invalid_argument);
  CHECK_THROWS_AS(LabelCodec(8, 9, 1), std::invalid_argument);
}

TEST_CASE("decoding: a label matches by the fraction of its code bits set", "[sdm]") {
  const LabelCodec codec(256, 16, 7);
  const BitVector cup = codec.code("cup");
  // Clear 4 of cup's 16 bits: it matches 12/16 = 0.75.
  BitVector partial = cup;
  std::size_t cleared = 0;
  for (std::size_t i = 0; i < 256 && cleared < 4; ++i)
    if (partial.get(i)) partial.set(i, false), ++cleared;
  CHECK(codec.match(partial, "cup") == Approx(0.75));
  CHECK(codec.decode(partial, {"cup"}, 0.75) == std::vector<std::string>{"cup"});
  CHECK(codec.decode(partial, {"cup"}, 0.8).empty());
  // A full word contains every code: every label decodes (the limit of a saturated word).
  BitVector full(256);
  for (std::size_t i = 0; i < 256; ++i) full.set(i);
  CHECK(codec.decode(full, {"a", "b", "c"}, 1.0).size() == 3);
}

TEST_CASE("episodes: cue with part of B, recall B's other labels", "[sdm]") {
  const std::vector<std::string> a{"a1", "a2", "a3", "a4"}, b{"b1", "b2", "b3", "b4"}, c{"c1", "c2", "c3", "c4"};
  std::vector<std::string> vocabulary = a;
  vocabulary.insert(vocabulary.end(), b.begin(), b.end());
  vocabulary.insert(vocabulary.end(), c.begin(), c.end());
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    INFO("seed " << seed);
    // Each episode is about 4 × 16 = 64 bits (less the overlaps); the cue {b1, b2} is about 32
    // bits from B and about 96 from A and C: well inside B's basin (docs/modules/sdm.md).
    const LabelCodec codec(256, 16, seed);
    Memory mem(Config{4000, 256, 256, 111, seed});
    for (const auto* e : {&a, &b, &c}) mem.write(codec.encode(*e));
    const auto r = mem.read_iterated(codec.encode({"b1", "b2"}), 20);
    CHECK(r.converged);
    CHECK(r.word == codec.encode(b));
    CHECK(codec.decode(r.word, vocabulary, 0.9) == b);
  }
}
