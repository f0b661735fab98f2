#include "lida/sdm/sdm.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>

namespace lida::sdm {

std::uint64_t SplitMix64::below(std::uint64_t n) {
  // Rejection of the top, incomplete block of 2^64 so that every residue is equally likely.
  const std::uint64_t limit = ~std::uint64_t{0} - (~std::uint64_t{0} % n);
  std::uint64_t x = next();
  while (x >= limit) x = next();
  return x % n;
}

BitVector BitVector::random(std::size_t bits, SplitMix64& rng) {
  BitVector v(bits);
  for (auto& w : v.words_) w = rng.next();
  if (bits % 64 != 0 && !v.words_.empty()) v.words_.back() &= (std::uint64_t{1} << (bits % 64)) - 1;
  return v;
}

BitVector BitVector::from_string(std::string_view s) {
  BitVector v(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '1') v.set(i);
    else if (s[i] != '0') throw std::invalid_argument("a bit vector is written with '0' and '1' only");
  }
  return v;
}

std::size_t BitVector::count() const {
  std::size_t c = 0;
  for (auto w : words_) c += static_cast<std::size_t>(std::popcount(w));
  return c;
}

void BitVector::check_size(const BitVector& o) const {
  if (o.bits_ != bits_)
    throw std::invalid_argument("bit vectors of " + std::to_string(bits_) + " and " + std::to_string(o.bits_) + " bits");
}

std::size_t BitVector::distance(const BitVector& o) const {
  check_size(o);
  std::size_t d = 0;
  for (std::size_t i = 0; i < words_.size(); ++i) d += static_cast<std::size_t>(std::popcount(words_[i] ^ o.words_[i]));
  return d;
}

BitVector& BitVector::operator|=(const BitVector& o) {
  check_size(o);
  for (std::size_t i = 0; i < words_.size(); ++i) words_[i] |= o.words_[i];
  return *this;
}
BitVector& BitVector::operator&=(const BitVector& o) {
  check_size(o);
  for (std::size_t i = 0; i < words_.size(); ++i) words_[i] &= o.words_[i];
  return *this;
}
BitVector& BitVector::operator^=(const BitVector& o) {
  check_size(o);
  for (std::size_t i = 0; i < words_.size(); ++i) words_[i] ^= o.words_[i];
  return *this;
}

std::string BitVector::to_string() const {
  std::string s(bits_, '0');
  for (std::size_t i = 0; i < bits_; ++i)
    if (get(i)) s[i] = '1';
  return s;
}

Memory::Memory(const Config& c) : config_(c) {
  if (c.locations == 0 || c.address_bits == 0 || c.word_bits == 0)
    throw std::invalid_argument("a sparse distributed memory needs at least one location, address bit and word bit");
  if (c.radius > c.address_bits)
    throw std::invalid_argument("activation radius " + std::to_string(c.radius) + " exceeds the address length " +
                                std::to_string(c.address_bits));
  SplitMix64 rng(c.seed);
  addresses_.reserve(c.locations);
  for (std::size_t i = 0; i < c.locations; ++i) {
    addresses_.push_back(BitVector::random(c.address_bits, rng));
    flat_.insert(flat_.end(), addresses_.back().words().begin(), addresses_.back().words().end());
  }
  counters_.assign(c.locations * c.word_bits, 0);
}

void Memory::check(const BitVector& v, std::size_t bits, const char* what) const {
  if (v.size() != bits)
    throw std::invalid_argument(std::string(what) + " of " + std::to_string(v.size()) + " bits; the memory's are " +
                                std::to_string(bits) + " bits");
}

namespace {

// The scan for active locations: the addresses of all locations, one after the other in
// `flat` (nw words each). Compiled twice: portable, and with the POPCNT instruction (x86-64
// builds without -march have only a software popcount, several times slower), picked once at
// run time by what the processor supports.
template <bool kHardware>
void scan(const std::uint64_t* flat, std::size_t locations, std::size_t nw, const std::uint64_t* a, std::size_t radius,
          std::vector<std::size_t>& out) {
  for (std::size_t l = 0; l < locations; ++l) {
    const std::uint64_t* h = flat + l * nw;
    std::size_t d = 0;
    for (std::size_t i = 0; i < nw && d <= radius; ++i) {
      if constexpr (kHardware) d += static_cast<std::size_t>(__builtin_popcountll(a[i] ^ h[i]));
      else d += static_cast<std::size_t>(std::popcount(a[i] ^ h[i]));
    }
    if (d <= radius) out.push_back(l);
  }
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
__attribute__((target("popcnt"))) void scan_popcnt(const std::uint64_t* flat, std::size_t locations, std::size_t nw,
                                                   const std::uint64_t* a, std::size_t radius,
                                                   std::vector<std::size_t>& out) {
  scan<true>(flat, locations, nw, a, radius, out);
}
bool has_popcnt() {
  static const bool yes = __builtin_cpu_supports("popcnt");
  return yes;
}
#endif

}  // namespace

std::vector<std::size_t> Memory::active_locations(const BitVector& address) const {
  check(address, config_.address_bits, "an address");
  std::vector<std::size_t> out;
  const std::size_t nw = address.words().size();
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  if (has_popcnt()) {
    scan_popcnt(flat_.data(), config_.locations, nw, address.words().data(), config_.radius, out);
    return out;
  }
#endif
  scan<false>(flat_.data(), config_.locations, nw, address.words().data(), config_.radius, out);
  return out;
}

std::size_t Memory::active_count(const BitVector& address) const { return active_locations(address).size(); }

std::size_t Memory::write(const BitVector& address, const BitVector& word, int weight) {
  check(word, config_.word_bits, "a word");
  if (weight < 1 || weight > kCounterMax) throw std::invalid_argument("a write's weight is in [1, 32767]");
  const auto active = active_locations(address);
  const std::size_t n = config_.word_bits;
  for (std::size_t l : active) {
    Counter* c = &counters_[l * n];
    for (std::size_t i = 0; i < n; ++i) {
      const int v = c[i] + (word.get(i) ? weight : -weight);
      c[i] = static_cast<Counter>(std::clamp(v, -kCounterMax, kCounterMax));
    }
  }
  return active.size();
}

ReadResult Memory::read(const BitVector& address) const {
  const auto active = active_locations(address);
  const std::size_t n = config_.word_bits;
  // 64-bit sums: up to 32767 per active location, and a memory may have millions of them.
  std::vector<std::int64_t> sum(n, 0);
  for (std::size_t l : active) {
    const Counter* c = &counters_[l * n];
    for (std::size_t i = 0; i < n; ++i) sum[i] += c[i];
  }
  ReadResult r{BitVector(n), active.size()};
  // A sum of exactly 0 (a tie, or no active location) reads as a 0 bit. Java LIDA draws a
  // random bit there; a fixed 0 keeps reads deterministic and suits sparse words.
  for (std::size_t i = 0; i < n; ++i)
    if (sum[i] > 0) r.word.set(i);
  return r;
}

IterationResult Memory::read_iterated(const BitVector& address, std::size_t max_iterations) const {
  if (config_.word_bits != config_.address_bits)
    throw std::invalid_argument("an iterated read needs words as long as the addresses");
  IterationResult r;
  BitVector a = address;
  while (r.iterations < max_iterations) {
    ReadResult x = read(a);
    ++r.iterations;
    r.active = x.active;
    r.word = std::move(x.word);
    if (r.active == 0) break;
    if (r.word == a) {
      r.converged = true;
      break;
    }
    a = r.word;
  }
  if (r.iterations == 0) r.word = BitVector(config_.word_bits);
  return r;
}

void Memory::scale(double factor) {
  if (!(factor >= 0.0 && factor <= 1.0)) throw std::invalid_argument("a scale factor is in [0, 1]");
  for (auto& c : counters_) c = static_cast<Counter>(std::trunc(static_cast<double>(c) * factor));
}

void Memory::clear() { std::fill(counters_.begin(), counters_.end(), Counter{0}); }

std::uint64_t Memory::total_magnitude() const {
  std::uint64_t s = 0;
  for (auto c : counters_) s += static_cast<std::uint64_t>(c < 0 ? -c : c);
  return s;
}

double activation_probability(std::size_t n, std::size_t r) {
  // sum_{k=0}^{r} C(n,k) 2^-n, each term from log-gamma to stay in range for n in the thousands.
  double p = 0.0;
  const double ln2n = static_cast<double>(n) * std::log(2.0);
  for (std::size_t k = 0; k <= r && k <= n; ++k)
    p += std::exp(std::lgamma(static_cast<double>(n) + 1) - std::lgamma(static_cast<double>(k) + 1) -
                  std::lgamma(static_cast<double>(n - k) + 1) - ln2n);
  return std::min(1.0, p);
}

}  // namespace lida::sdm
