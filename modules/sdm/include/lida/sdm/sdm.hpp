#pragma once

// Sparse distributed memory (P. Kanerva, "Sparse Distributed Memory", MIT Press 1988).
//
// A memory of `locations` hard locations. Each has a fixed random address of `address_bits`
// bits and `word_bits` counters. Writing a word at an address adds +1 to a location's counter
// for every 1 bit of the word and -1 for every 0 bit, at every location whose address lies
// within the activation radius (Hamming distance <= radius) of the address. Reading at an
// address sums, bit by bit, the counters of the locations within the radius and thresholds the
// sums at 0. Iterated reading uses what was read as the next address (auto-associative memory:
// word = address), until two successive reads agree or a maximum count is reached.
//
// This library stands alone: it includes no other project header and draws its random
// addresses from its own generator (splitmix64), so that a seed gives the same memory with
// every compiler and standard library.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace lida::sdm {

// splitmix64 (Steele, Lea, Flood 2014): the memory's generator of hard-location addresses and
// of label codes. Fully specified by its arithmetic, so portable.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform integer in [0, n), n > 0 (modulo with rejection).
  std::uint64_t below(std::uint64_t n);

 private:
  std::uint64_t state_;
};

// FNV-1a, 64 bits: a portable hash of a name.
constexpr std::uint64_t fnv1a(std::string_view s) {
  std::uint64_t h = 0xCBF29CE484222325ull;
  for (char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001B3ull;
  }
  return h;
}

// A fixed-length vector of bits packed in 64-bit words (bit i is bit i % 64 of word i / 64;
// the unused high bits of the last word are always 0).
class BitVector {
 public:
  BitVector() = default;
  explicit BitVector(std::size_t bits) : bits_(bits), words_((bits + 63) / 64, 0) {}
  // A vector of independent fair bits from `rng`.
  static BitVector random(std::size_t bits, SplitMix64& rng);
  // From a string of '0' and '1' (bit 0 first); throws std::invalid_argument otherwise.
  static BitVector from_string(std::string_view s);

  std::size_t size() const { return bits_; }
  bool get(std::size_t i) const { return (words_[i >> 6] >> (i & 63)) & 1u; }
  void set(std::size_t i, bool v = true) {
    const std::uint64_t m = std::uint64_t{1} << (i & 63);
    if (v) words_[i >> 6] |= m;
    else words_[i >> 6] &= ~m;
  }
  void flip(std::size_t i) { words_[i >> 6] ^= std::uint64_t{1} << (i & 63); }
  std::size_t count() const;  // the number of 1 bits
  // The Hamming distance; the sizes must agree (throws std::invalid_argument).
  std::size_t distance(const BitVector& other) const;
  BitVector& operator|=(const BitVector& o);
  BitVector& operator&=(const BitVector& o);
  BitVector& operator^=(const BitVector& o);
  bool operator==(const BitVector& o) const = default;
  const std::vector<std::uint64_t>& words() const { return words_; }
  std::string to_string() const;  // '0'/'1', bit 0 first

 private:
  void check_size(const BitVector& o) const;
  std::size_t bits_ = 0;
  std::vector<std::uint64_t> words_;
};

struct Config {
  std::size_t locations = 10000;   // hard locations (Java LIDA's tem.numOfHardLoc)
  std::size_t address_bits = 1000; // tem.addressLength
  std::size_t word_bits = 1000;    // tem.wordLength
  std::size_t radius = 451;        // tem.activationRadius: active when distance <= radius
  std::uint64_t seed = 1;          // of the hard locations' addresses
};

// What a read gives: the word and how many locations were active. With no active location the
// word is all 0 bits (every sum is 0, and a tie reads as 0).
struct ReadResult {
  BitVector word;
  std::size_t active = 0;
};

// An iterated read: the last word read, the reads done, and whether it converged (the last read
// equals its address). A read with no active location stops the iteration, unconverged.
struct IterationResult {
  BitVector word;
  std::size_t iterations = 0;
  bool converged = false;
  std::size_t active = 0;  // active locations of the last read
};

class Memory {
 public:
  // Counters are 16-bit signed integers saturating at -32767 and +32767 (Kanerva's counters
  // are small; 16 bits hold 32767 writes of the same bit without saturating).
  using Counter = std::int16_t;
  static constexpr int kCounterMax = 32767;

  // Throws std::invalid_argument for zero locations or bits, or a radius above address_bits.
  explicit Memory(const Config& config);

  const Config& config() const { return config_; }
  const BitVector& address(std::size_t location) const { return addresses_[location]; }
  // The counters of one location (word_bits of them).
  const Counter* counters(std::size_t location) const { return &counters_[location * config_.word_bits]; }

  // The locations within the radius of `address`, in index order.
  std::vector<std::size_t> active_locations(const BitVector& address) const;
  std::size_t active_count(const BitVector& address) const;

  // Writes `word` at `address`: every active location's counter i gets +weight if bit i of the
  // word is 1, -weight if 0 (saturating). Returns the number of active locations.
  std::size_t write(const BitVector& address, const BitVector& word, int weight = 1);
  std::size_t write(const BitVector& word) { return write(word, word); }  // auto-associative
  ReadResult read(const BitVector& address) const;
  // Reads with the word read as the next address, at most `max_iterations` reads (needs
  // word_bits == address_bits; throws std::invalid_argument otherwise). Java LIDA stops after 19.
  IterationResult read_iterated(const BitVector& address, std::size_t max_iterations = 20) const;

  // Every counter c becomes trunc(c × factor), factor in [0, 1]: forgetting by weakening every
  // trace alike, so that what is written afterwards outweighs what was written before.
  void scale(double factor);
  void clear();
  // The sum over all counters of |c| (a size of what the memory holds; 0 when empty).
  std::uint64_t total_magnitude() const;

 private:
  void check(const BitVector& v, std::size_t bits, const char* what) const;
  Config config_;
  std::vector<BitVector> addresses_;
  std::vector<std::uint64_t> flat_;  // the addresses' words, location after location
  std::vector<Counter> counters_;  // locations × word_bits, row-major
};

// Theory, for tests and documentation.
// P(distance <= r) for the distance between a fixed and a uniformly random n-bit vector: the
// probability that a location is activated (the binomial tail sum_{k<=r} C(n,k) / 2^n).
double activation_probability(std::size_t n, std::size_t r);

}  // namespace lida::sdm
