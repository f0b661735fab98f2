#include "lida/sdm/label_codec.hpp"

#include <stdexcept>

namespace lida::sdm {

LabelCodec::LabelCodec(std::size_t bits, std::size_t bits_per_label, std::uint64_t seed)
    : bits_(bits), k_(bits_per_label), seed_(seed) {
  if (k_ < 1 || k_ > bits_) throw std::invalid_argument("a label's code has between 1 and all of the bits");
}

BitVector LabelCodec::code(std::string_view label) const {
  BitVector v(bits_);
  SplitMix64 rng(seed_ ^ fnv1a(label));
  std::size_t set = 0;
  while (set < k_) {
    const std::size_t i = rng.below(bits_);
    if (v.get(i)) continue;
    v.set(i);
    ++set;
  }
  return v;
}

BitVector LabelCodec::encode(const std::vector<std::string>& labels) const {
  BitVector v(bits_);
  for (const auto& l : labels) v |= code(l);
  return v;
}

double LabelCodec::match(const BitVector& word, std::string_view label) const {
  BitVector c = code(label);
  c &= word;
  return static_cast<double>(c.count()) / static_cast<double>(k_);
}

std::vector<std::string> LabelCodec::decode(const BitVector& word, const std::vector<std::string>& vocabulary,
                                            double match_threshold) const {
  std::vector<std::string> out;
  for (const auto& l : vocabulary)
    if (match(word, l) >= match_threshold) out.push_back(l);
  return out;
}

}  // namespace lida::sdm
