#pragma once

// Encoding of sets of labels (a node structure's node labels) as sparse bit vectors, for
// storing them in a sparse distributed memory, and decoding of a word read back.
//
// Scheme: every label has a fixed pseudo-random code of exactly `bits_per_label` distinct 1
// bits out of `bits`, drawn by splitmix64 seeded with seed XOR FNV-1a(label); a set of labels
// is the OR of its labels' codes. Decoding a word against a vocabulary returns every label
// of which at least `match_threshold` of the code bits are set in the word.
//
// Limits: only labels of the vocabulary can be decoded (a code cannot be inverted); codes of
// different labels may share bits (expected overlap bits_per_label² / bits), so the OR of many
// labels fills the vector (density 1 - (1 - k/n)^m for m labels) and a label whose bits all
// happen to be covered by others decodes falsely; a threshold below 1 trades missed labels
// for such false ones.

#include <string>
#include <string_view>
#include <vector>

#include "lida/sdm/sdm.hpp"

namespace lida::sdm {

class LabelCodec {
 public:
  // Throws std::invalid_argument unless 1 <= bits_per_label <= bits.
  LabelCodec(std::size_t bits, std::size_t bits_per_label, std::uint64_t seed);

  std::size_t bits() const { return bits_; }
  std::size_t bits_per_label() const { return k_; }
  BitVector code(std::string_view label) const;
  BitVector encode(const std::vector<std::string>& labels) const;
  // The fraction of `label`'s code bits set in `word`.
  double match(const BitVector& word, std::string_view label) const;
  // The labels of `vocabulary` (in its order) that match `word` at least `match_threshold`.
  std::vector<std::string> decode(const BitVector& word, const std::vector<std::string>& vocabulary,
                                  double match_threshold) const;

 private:
  std::size_t bits_, k_;
  std::uint64_t seed_;
};

}  // namespace lida::sdm
