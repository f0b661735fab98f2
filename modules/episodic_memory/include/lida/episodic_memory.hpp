#pragma once

// Transient episodic memory (TEM) and declarative memory (DM): sparse distributed memories of
// the node labels of conscious broadcasts, cued by the workspace, recalling local associations
// (docs/modules/episodic_memory.md).

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <lida/cognition.hpp>
#include <lida/module.hpp>
#include <lida/sdm/label_codec.hpp>
#include <lida/sdm/sdm.hpp>

namespace lida {

// What the last cue gave (for summary() and tests).
struct Recall {
  std::int64_t tick = -1;                 // -1: no cue yet
  std::vector<std::string> cue;           // the cue's labels the memory knows
  std::vector<std::string> decoded;       // every label decoded from the word read
  std::vector<std::string> association;   // what went to the listeners
  std::size_t iterations = 0;
  bool converged = false;
  std::size_t distance = 0;               // Hamming distance from the cue's code to the word read
  std::size_t active = 0;                 // active locations of the last read
};

// One class for both types: `lida.transient_episodic_memory` (stores broadcasts, forgets fast,
// consolidates into a declarative memory) and `lida.declarative_memory` (stores what is
// consolidated into it, forgets slowly). Both are cueable.
class EpisodicMemoryModule final : public Module,
                                   public BroadcastListener,
                                   public CueListener,
                                   public EpisodeListener {
 public:
  enum class Kind { Transient, Declarative };
  explicit EpisodicMemoryModule(Kind kind) : kind_(kind) {}
  static Manifest transient_manifest();
  static Manifest declarative_manifest();

  void configure(const Params& p, Diagnostics& diag) override;
  void start() override;
  void reset() override;
  void decay(std::int64_t ticks) override;  // counts the ticks towards the next decay and consolidation
  std::string summary() const override;

  void receive_broadcast(const Coalition& winner) override;
  void receive_cue(const NodeStructure& cue) override;
  void receive_episode(const Episode& episode) override;

  // Stores one episode (its labels' code, auto-associatively, with the write weight).
  void store(const std::vector<std::string>& labels);
  void decay_now();        // one decay: every counter × decay_factor
  std::size_t consolidate_now();  // sends the pending episodes; returns how many

  const sdm::Memory& memory() const { return *memory_; }
  const sdm::LabelCodec& codec() const { return *codec_; }
  std::vector<Episode> episodes() const;
  const std::vector<std::string>& vocabulary() const { return vocabulary_; }
  const Recall& last_recall() const { return last_; }
  std::uint64_t stored() const { return stored_; }
  // Decays after which a trace written once (counters ±write_weight) is 0; 0 without decay.
  std::size_t horizon_decays() const { return horizon_; }

 private:
  struct Entry {
    Episode ep;
    std::vector<std::string> sorted;  // its label set, for recognising a repeated episode
    bool pending = false;             // stored (or recalled) since the last consolidation
  };
  Kind kind_;
  std::unique_ptr<sdm::Memory> memory_;
  std::unique_ptr<sdm::LabelCodec> codec_;
  std::size_t max_iterations_ = 20;
  double match_threshold_ = 0.9;
  int write_weight_ = 8;
  std::int64_t decay_ticks_ = 0, consolidation_ticks_ = 0;
  double decay_factor_ = 0.5;
  double recall_activation_ = 0.5;
  bool include_cued_ = false;
  bool recalled_only_ = false;
  bool clear_on_reset_ = true;
  std::size_t capacity_ = 100;
  std::size_t horizon_ = 0;
  std::vector<LocalAssociationListener*> listeners_;
  EpisodeListener* consolidate_to_ = nullptr;
  std::deque<Entry> ring_;
  std::vector<std::string> vocabulary_;
  std::set<std::string> known_;
  std::uint64_t stored_ = 0, next_id_ = 1, consolidated_ = 0;
  std::size_t decays_ = 0;
  // Ticks since the last decay and consolidation; they survive a reset that keeps the memory.
  std::int64_t since_decay_ = 0, since_consolidation_ = 0;
  Recall last_;
};

}  // namespace lida
