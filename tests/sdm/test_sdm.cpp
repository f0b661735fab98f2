// The sparse distributed memory against hand-computed values and against Kanerva's theory
// (P. Kanerva, Sparse Distributed Memory, MIT Press 1988, ch. 7; docs/modules/sdm.md).
//
// The theory tests use a reduced memory: n = 256-bit addresses and words, M = 4000 hard
// locations, activation radius r = 111. A location is active for a random address with
// probability p = sum_{k<=111} C(256,k) / 2^256 = 0.019476, so a write or a read reaches
// M p = 77.9 locations on average.
//
// Critical distance. Reading at x, at distance d from a stored word ξ, sums at every bit the
// counters of the ~M p locations around x. ξ's own contribution is the S = M q(d) locations
// within r of both x and ξ, all with ξ's bit, where
//   q(d) = sum_{i<=d, j<=n-d, i+j<=r, d-i+j<=r} C(d,i) C(n-d,j) / 2^n
// (S = 77.9, 49.3, 37.8 at d = 0, 10, 20; measured 79, 48, 41). Each of the T-1 other (random)
// stored words η shares N = Bin(M, q(D)) locations with x's circle, D ~ Bin(n, 1/2) its distance
// from x, all with η's bit: it adds ±N, of variance v = E_D[M q(D) + (M q(D))^2] = 4.145 (the
// naive M p^2 = 1.52 misses that a word's shared locations all agree). A bit comes out wrong
// with probability Φ(-S / sqrt((T-1) v)): the read lands e(d) = n Φ(...) bits from ξ (the noise
// of 199 words: sqrt(199 × 4.145) = 28.7, measured 29.7). Iterated reading converges to ξ while
// e(d) < d; the critical distance d* is where e(d) = d:
//   T = 10:   e(26) = 0.00001                    (recall from n/10 = 26 bits away is exact)
//   T = 50:   e(40) = 12.6, e(100) = 96.1: d* > 100
//   T = 100:  e(15) = 5.0, e(57) = 57.8: d* = 57; e(80) = 86.5
//   T = 200:  e(0) = 0.9, e(40) = 52.8: the memory is at its capacity, d* near 0
//   T = 1000: e(0) = 28.9: even a read at the stored word itself is far off (measured 10-13).
// One read's error e(d) is tested too; measured at seed 1: e(10) = 2.05, e(20) = 7.95 for
// T = 100 (theory 1.92, 7.9). An iterated read may converge to a fixed point a few bits from ξ
// (a spurious attractor) rather than to ξ: only exact convergence counts as recall here.
// The tests check the direction (d* shrinks as T grows) and the bounds: recall from d well
// below d* converges to ξ, from well above it does not.

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include <lida/sdm/sdm.hpp>

using lida::sdm::BitVector;
using lida::sdm::Config;
using lida::sdm::Memory;
using lida::sdm::SplitMix64;

namespace {

// `v` with `d` distinct bits flipped, chosen by `rng`.
BitVector perturb(const BitVector& v, std::size_t d, SplitMix64& rng) {
  BitVector out = v;
  BitVector flipped(v.size());
  std::size_t done = 0;
  while (done < d) {
    const std::size_t i = rng.below(v.size());
    if (flipped.get(i)) continue;
    flipped.set(i);
    out.flip(i);
    ++done;
  }
  return out;
}

struct Trial {
  Memory mem;
  std::vector<BitVector> words;
};

// A memory of the reduced size with T random words stored auto-associatively.
Trial store_random(std::size_t T, std::uint64_t seed) {
  Trial t{Memory(Config{4000, 256, 256, 111, seed}), {}};
  SplitMix64 rng(seed * 7919 + 17);
  for (std::size_t i = 0; i < T; ++i) {
    t.words.push_back(BitVector::random(256, rng));
    t.mem.write(t.words.back());
  }
  return t;
}

// Of `cues` cues at distance d from stored words, how many iterated reads converge to the word
// itself (exactly).
int recalls(const Trial& t, std::size_t d, int cues, std::uint64_t seed) {
  SplitMix64 rng(seed);
  int ok = 0;
  for (int c = 0; c < cues; ++c) {
    const BitVector& w = t.words[static_cast<std::size_t>(c) % t.words.size()];
    const auto r = t.mem.read_iterated(perturb(w, d, rng), 20);
    if (r.converged && r.word == w) ++ok;
  }
  return ok;
}

// The mean distance from the stored word of one read at `cues` cues d bits away from it.
double mean_read_error(const Trial& t, std::size_t d, int cues, std::uint64_t seed) {
  SplitMix64 rng(seed + 1000);
  double sum = 0.0;
  for (int c = 0; c < cues; ++c) {
    const BitVector& w = t.words[static_cast<std::size_t>(c) % t.words.size()];
    sum += static_cast<double>(t.mem.read(perturb(w, d, rng)).word.distance(w));
  }
  return sum / cues;
}

}  // namespace

TEST_CASE("bit vectors: packing, popcount and Hamming distance", "[sdm]") {
  BitVector a = BitVector::from_string("1010000000000000000000000000000000000000000000000000000000000000011");
  REQUIRE(a.size() == 67);
  REQUIRE(a.words().size() == 2);
  CHECK(a.count() == 4);
  CHECK(a.get(0));
  CHECK_FALSE(a.get(1));
  CHECK(a.get(66));
  BitVector b(67);
  b.set(1);
  b.set(66);
  // a = {0, 2, 65, 66}, b = {1, 66}: they differ at 0, 1, 2, 65.
  CHECK(a.distance(b) == 4);
  BitVector c = a;
  c ^= b;
  CHECK(c.to_string() == "1110000000000000000000000000000000000000000000000000000000000000010");
  CHECK_THROWS_AS(a.distance(BitVector(66)), std::invalid_argument);
  CHECK_THROWS_AS(BitVector::from_string("01x"), std::invalid_argument);
  // Random vectors keep the unused bits of the last word at 0.
  SplitMix64 rng(3);
  const BitVector r = BitVector::random(67, rng);
  CHECK((r.words()[1] >> 3) == 0);
}

TEST_CASE("the generator is splitmix64 exactly", "[sdm]") {
  // splitmix64 seeded with 0: the published first outputs.
  SplitMix64 g(0);
  CHECK(g.next() == 0xE220A8397B1DCDAFull);
  CHECK(g.next() == 0x6E789E6AA1B965F4ull);
  SplitMix64 h(5);
  for (int i = 0; i < 1000; ++i) CHECK(h.below(7) < 7);
}

TEST_CASE("write and read by hand: counters, ties and no active location", "[sdm]") {
  // Radius = address length: every location is active for every address.
  Memory m(Config{3, 4, 4, 4, 1});
  CHECK(m.write(BitVector::from_string("1010"), BitVector::from_string("1010")) == 3);
  CHECK(m.write(BitVector::from_string("0000"), BitVector::from_string("1100")) == 3);
  // Counters at every location: bit0 +1+1 = 2, bit1 -1+1 = 0, bit2 +1-1 = 0, bit3 -1-1 = -2.
  for (std::size_t l = 0; l < 3; ++l) {
    CHECK(m.counters(l)[0] == 2);
    CHECK(m.counters(l)[1] == 0);
    CHECK(m.counters(l)[2] == 0);
    CHECK(m.counters(l)[3] == -2);
  }
  // Sums over the 3 locations: 6, 0, 0, -6: the ties (bits 1, 2) read as 0.
  const auto r = m.read(BitVector::from_string("1111"));
  CHECK(r.active == 3);
  CHECK(r.word.to_string() == "1000");
  CHECK(m.total_magnitude() == 12);  // 3 locations × (2 + 0 + 0 + 2)

  // Radius 0: a location is active only at its own address.
  Memory z(Config{2, 64, 64, 0, 9});
  BitVector far = z.address(0);
  far.flip(0);
  if (far == z.address(1)) far.flip(1);
  CHECK(z.write(z.address(0), BitVector(64)) == 1);
  const auto none = z.read(far);
  CHECK(none.active == 0);
  CHECK(none.word == BitVector(64));  // no active location: every bit 0
  const auto it = z.read_iterated(far, 5);
  CHECK(it.iterations == 1);
  CHECK_FALSE(it.converged);
}

TEST_CASE("counters saturate at ±32767 and scale by truncation", "[sdm]") {
  Memory m(Config{1, 2, 2, 2, 1});
  const BitVector w = BitVector::from_string("10");
  m.write(w, w, 30000);
  m.write(w, w, 30000);
  CHECK(m.counters(0)[0] == 32767);   // 60000 saturates
  CHECK(m.counters(0)[1] == -32767);
  m.scale(0.5);
  CHECK(m.counters(0)[0] == 16383);   // trunc(16383.5)
  CHECK(m.counters(0)[1] == -16383);  // trunc(-16383.5), toward zero
  m.write(w, w, 3);
  m.scale(0.25);
  CHECK(m.counters(0)[0] == 4096);    // trunc((16383 + 3) × 0.25) = trunc(4096.5)
  CHECK(m.counters(0)[1] == -4096);
  m.clear();
  CHECK(m.total_magnitude() == 0);
  CHECK_THROWS_AS(m.scale(1.5), std::invalid_argument);
  CHECK_THROWS_AS(m.write(w, w, 0), std::invalid_argument);
  CHECK_THROWS_AS(Memory(Config{1, 4, 4, 5, 1}), std::invalid_argument);
  CHECK_THROWS_AS(Memory(Config{0, 4, 4, 1, 1}), std::invalid_argument);
  CHECK_THROWS_AS(m.read(BitVector(3)), std::invalid_argument);
}

TEST_CASE("the same seed gives the same memory", "[sdm]") {
  Memory a(Config{50, 100, 100, 45, 42}), b(Config{50, 100, 100, 45, 42}), c(Config{50, 100, 100, 45, 43});
  for (std::size_t l = 0; l < 50; ++l) CHECK(a.address(l) == b.address(l));
  CHECK_FALSE(a.address(0) == c.address(0));
}

TEST_CASE("activation probability is the binomial tail", "[sdm]") {
  // Hand-computed: n = 8, r = 3: (C(8,0) + C(8,1) + C(8,2) + C(8,3)) / 2^8 = (1+8+28+56)/256.
  CHECK(lida::sdm::activation_probability(8, 3) == Approx(93.0 / 256.0).epsilon(1e-12));
  CHECK(lida::sdm::activation_probability(256, 111) == Approx(0.019476).epsilon(1e-4));
  // Java LIDA's TEM: 1000 bits, radius 451: p = 0.0010719 (10.7 of its 10000 locations).
  CHECK(lida::sdm::activation_probability(1000, 451) == Approx(0.0010719).epsilon(1e-4));
  // Measured: the mean number of active locations over 2000 random addresses. For a uniformly
  // random address every fixed location is active with probability p, so the mean is M p = 77.90
  // whatever the locations; its standard error is about sqrt(M p / 2000) = 0.2: a band of ±3.
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    Memory m(Config{4000, 256, 256, 111, seed});
    SplitMix64 rng(seed + 100);
    double sum = 0.0;
    for (int i = 0; i < 2000; ++i) sum += static_cast<double>(m.active_count(BitVector::random(256, rng)));
    CHECK(sum / 2000.0 == Approx(4000 * 0.019476).margin(3.0));
  }
}

TEST_CASE("recall below the critical distance, not above it, and d* shrinks as T grows", "[sdm]") {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    INFO("seed " << seed);
    const Trial t50 = store_random(50, seed);
    const Trial t100 = store_random(100, seed);
    const Trial t200 = store_random(200, seed);
    // One read from 20 bits away lands e(20) bits from the word: 1.0 for T = 50, 7.9 for T = 100.
    CHECK(mean_read_error(t50, 20, 40, seed) == Approx(1.0).margin(1.5));
    CHECK(mean_read_error(t100, 20, 40, seed) == Approx(7.9).margin(4.0));
    // T = 50 recalls exactly from 30 bits away (e(30) = 4.7, then e(5) = 0.01). T = 100, d* = 57,
    // fails from 80 bits away (e(80) = 86.5 > 80).
    CHECK(recalls(t50, 30, 20, seed) >= 18);
    CHECK(recalls(t100, 80, 20, seed) <= 4);
    // At d = 40: below d* (> 100) for T = 50, above it for T = 200 (e(40) = 52.8 > 40).
    CHECK(recalls(t50, 40, 20, seed) >= 18);
    CHECK(recalls(t200, 40, 20, seed) <= 2);
  }
}

TEST_CASE("capacity: 10 words recall exactly from n/10 bits away, far beyond capacity nothing", "[sdm]") {
  for (std::uint64_t seed : {4u, 5u, 6u}) {
    INFO("seed " << seed);
    const Trial few = store_random(10, seed);
    CHECK(recalls(few, 26, 20, seed) == 20);  // e(26) = 0.00001 for T = 10
    // T = 1000 (a quarter of M): e(0) = 28.9, so even the stored word itself does not come back.
    const Trial many = store_random(1000, seed);
    CHECK(recalls(many, 0, 20, seed) <= 1);
    std::size_t off = 0;
    for (std::size_t i = 0; i < 20; ++i) off += many.mem.read(many.words[i]).word.distance(many.words[i]);
    // Measured 10 to 13 bits off on average: fewer than the Gaussian estimate's 28.9 (the noise
    // is a sum of T-1 terms ±N with a small, skewed N, not quite Gaussian), far from exact.
    CHECK(off / 20 >= 5);
  }
}

TEST_CASE("hetero-associative: a word read back from a noisy address", "[sdm]") {
  for (std::uint64_t seed : {7u, 8u}) {
    Memory m(Config{4000, 256, 64, 111, seed});
    SplitMix64 rng(seed);
    std::vector<BitVector> addrs, words;
    for (int i = 0; i < 30; ++i) {
      addrs.push_back(BitVector::random(256, rng));
      words.push_back(BitVector::random(64, rng));
      m.write(addrs.back(), words.back());
    }
    int exact = 0;
    for (int i = 0; i < 30; ++i)
      if (m.read(perturb(addrs[static_cast<std::size_t>(i)], 10, rng)).word == words[static_cast<std::size_t>(i)]) ++exact;
    CHECK(exact >= 29);
    CHECK_THROWS_AS(m.read_iterated(addrs[0]), std::invalid_argument);
  }
}

TEST_CASE("a read's sums do not overflow with many saturated locations", "[sdm]") {
  // 70000 locations of 8 bits, radius 8: every location is active. One write of weight 32767
  // saturates every counter at ±32767, so each bit's sum is ±70000 × 32767 = ±2,293,690,000,
  // beyond a 32-bit integer (2,147,483,647): the word must still read back exactly.
  Memory m(Config{70000, 8, 8, 8, 5});
  const BitVector word = BitVector::from_string("10110010");
  REQUIRE(m.write(word, word, 32767) == 70000);
  const auto r = m.read(word);
  CHECK(r.active == 70000);
  CHECK(r.word == word);
}
