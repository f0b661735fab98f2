#include "lida/episodic_memory.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>

#include <lida/plugin.hpp>

namespace lida {

namespace {

// The parameters both memories share; `tem` selects the transient memory's defaults.
ManifestBuilder common(ManifestBuilder b, bool tem) {
  return b
      .param_int("locations", 4000, 1, 1000000, "hard locations of the SDM (Java LIDA's tem.numOfHardLoc: 10000)")
      .param_int("bits", 256, 8, 100000,
                 "address and word length, one length: the memory is auto-associative (Java tem.addressLength = "
                 "tem.wordLength = 1000)",
                 "bits")
      .param_int("radius", 111, 0, 100000,
                 "activation radius: a location is active within this Hamming distance (Java tem.activationRadius: 451 of "
                 "1000 bits; 111 of 256 activates about 2% of the locations)",
                 "bits")
      .param_int("bits_per_label", 16, 1, 100000, "1 bits of every label's code (the label codec)", "bits")
      .param_int("seed", 0, 0, 2147483647,
                 "seed of the hard-location addresses and the label codes; 0: drawn from the module's random stream (the "
                 "agent's seed)")
      .param_int("max_iterations", 20, 1, 1000, "reads of an iterated read at most (Java LIDA: 19)")
      .param_double("match_threshold", 0.9, 0.01, 1.0,
                    "a label is recalled when at least this fraction of its code bits is set in the word read")
      .param_int("write_weight", 8, 1, 32767,
                 "counter increment of a write (the counters are scaled by the decay, so it sets how many decays a trace "
                 "survives)")
      .param_int("decay_ticks", tem ? 100 : 2000, 0, 100000000, "period of the decay; 0: the memory never forgets",
                 "ticks")
      .param_double("decay_factor", 0.5, 0.0, 1.0, "every counter c becomes trunc(c × factor) at each decay")
      .param_double("recall_activation", 0.5, 0.0, 1.0, "activation of the recalled nodes sent as a local association")
      .param_bool("include_cued", false, "the local association holds the cue's own labels too (false: only the others)")
      .param_int("episode_capacity", 100, 1, 1000000, "episodes kept (a ring: the oldest drops out)", "episodes")
      .param_bool("clear_on_reset", tem,
                  "reset() between trials empties the memory (the transient memory's content lasts a trial)")
      .connection("local_association_listeners", LocalAssociationListener::kInterface, false, true,
                  "where recalled associations go (the workspace's episodic buffer)")
      .provides(CueListener::kInterface);
}

std::vector<std::string> labels_of(const NodeStructure& ns) {
  std::vector<std::string> out;
  for (const auto& n : ns.nodes()) out.push_back(n.label);
  return out;
}

std::vector<std::string> sorted_set(std::vector<std::string> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return "[" + s + "]";
}

class PeriodicTask final : public Task {
 public:
  PeriodicTask(std::int64_t period, std::function<void()> f) : Task(period, phase::kDefault), f_(std::move(f)) {}
  void run(std::int64_t) override { f_(); }

 private:
  std::function<void()> f_;
};

}  // namespace

Manifest EpisodicMemoryModule::transient_manifest() {
  return common(ManifestBuilder("lida.transient_episodic_memory", TypeKind::Module,
                                "Transient episodic memory: a sparse distributed memory of the broadcasts' node labels; "
                                "cued, it recalls local associations; it forgets within a horizon and consolidates "
                                "into a declarative memory."),
                true)
      .param_int("consolidation_ticks", 0, 0, 100000000,
                 "period of the consolidation into `consolidate_to`; 0: none", "ticks")
      .param_choice("consolidate", "all", {"all", "recalled"},
                    "which pending episodes a consolidation writes: all, or only those a cue has recalled")
      .connection("consolidate_to", EpisodeListener::kInterface, false, false,
                  "the declarative memory the consolidation writes into")
      .provides(BroadcastListener::kInterface)
      .build();
}

Manifest EpisodicMemoryModule::declarative_manifest() {
  return common(ManifestBuilder("lida.declarative_memory", TypeKind::Module,
                                "Declarative memory: a sparse distributed memory of the episodes consolidated from a "
                                "transient episodic memory; cueable like it, forgets slowly."),
                false)
      .provides(EpisodeListener::kInterface)
      .build();
}

void EpisodicMemoryModule::configure(const Params& p, Diagnostics& diag) {
  const auto bits = static_cast<std::size_t>(p.get_int("bits"));
  const auto radius = static_cast<std::size_t>(p.get_int("radius"));
  const auto k = static_cast<std::size_t>(p.get_int("bits_per_label"));
  bool ok = true;
  if (radius > bits) {
    diag.add(p.error("radius", "the activation radius (" + std::to_string(radius) + ") exceeds the address length (bits: " +
                                   std::to_string(bits) + ")"));
    ok = false;
  }
  if (k > bits) {
    diag.add(p.error("bits_per_label", "a label's code (" + std::to_string(k) + " bits) is longer than the word (bits: " +
                                           std::to_string(bits) + ")"));
    ok = false;
  }
  // The counters take locations × bits × 2 bytes: bounded, so that a typo cannot ask for
  // gigabytes (Java LIDA's TEM, 10000 × 1000, takes 20 MB).
  constexpr std::uint64_t kMaxCounters = std::uint64_t{1} << 27;  // 256 MiB of counters
  const auto counters = static_cast<std::uint64_t>(p.get_int("locations")) * static_cast<std::uint64_t>(bits);
  if (counters > kMaxCounters) {
    diag.add(p.error("locations", "locations × bits = " + std::to_string(counters) + " counters (" +
                                      std::to_string(counters * 2 / (1024 * 1024)) + " MiB) exceeds the limit of " +
                                      std::to_string(kMaxCounters) + " counters (256 MiB)"));
    ok = false;
  }
  std::uint64_t seed = static_cast<std::uint64_t>(p.get_int("seed"));
  if (seed == 0) seed = ctx().rng().next_u64();
  max_iterations_ = static_cast<std::size_t>(p.get_int("max_iterations"));
  match_threshold_ = p.get_double("match_threshold");
  write_weight_ = static_cast<int>(p.get_int("write_weight"));
  decay_ticks_ = p.get_int("decay_ticks");
  decay_factor_ = p.get_double("decay_factor");
  recall_activation_ = p.get_double("recall_activation");
  include_cued_ = p.get_bool("include_cued");
  capacity_ = static_cast<std::size_t>(p.get_int("episode_capacity"));
  clear_on_reset_ = p.get_bool("clear_on_reset");
  listeners_ = ctx().connections<LocalAssociationListener>("local_association_listeners");
  if (kind_ == Kind::Transient) {
    consolidation_ticks_ = p.get_int("consolidation_ticks");
    recalled_only_ = p.get_string("consolidate") == "recalled";
    consolidate_to_ = ctx().connection<EpisodeListener>("consolidate_to");
    if (consolidation_ticks_ > 0 && consolidate_to_ == nullptr)
      diag.add(p.error("consolidation_ticks",
                       "a consolidation needs a declarative memory to write into: connect 'consolidate_to'"));
    else if (consolidation_ticks_ == 0 && consolidate_to_ != nullptr)
      diag.add(p.error("consolidation_ticks",
                       "'consolidate_to' is connected but consolidation_ticks is 0: give the consolidation's period"));
  }
  // The horizon: how many decays take a counter of ±write_weight (a trace written once, in a
  // location no other write touched) to 0 by repeated truncation.
  horizon_ = 0;
  if (decay_ticks_ > 0 && decay_factor_ < 1.0) {
    double c = write_weight_;
    while (c > 0.0) {
      c = std::trunc(c * decay_factor_);
      ++horizon_;
    }
  }
  if (!ok) return;
  const auto locations = static_cast<std::size_t>(p.get_int("locations"));
  memory_ = std::make_unique<sdm::Memory>(sdm::Config{locations, bits, bits, radius, seed});
  codec_ = std::make_unique<sdm::LabelCodec>(bits, k, seed ^ 0xC0DEC0DEC0DEC0DEull);
}

// A trial's reset clears the agent's tasks and sets its clock back to 0, so the periodic tasks
// are spawned anew at every start(): each first runs after what is left of its period, counted
// in ticks that survive the reset, so that a memory kept across trials shorter than its period
// still decays and consolidates on time (the first trial's first runs come at tick P, as a
// task's first run always does).
void EpisodicMemoryModule::start() {
  const auto remaining = [](std::int64_t period, std::int64_t since) { return std::max<std::int64_t>(1, period - since); };
  if (decay_ticks_ > 0)
    ctx().spawn(std::make_unique<PeriodicTask>(decay_ticks_, [this] { decay_now(); }), remaining(decay_ticks_, since_decay_));
  if (consolidation_ticks_ > 0)
    ctx().spawn(std::make_unique<PeriodicTask>(consolidation_ticks_, [this] { consolidate_now(); }),
                remaining(consolidation_ticks_, since_consolidation_));
}

void EpisodicMemoryModule::decay(std::int64_t ticks) {
  since_decay_ += ticks;
  since_consolidation_ += ticks;
}

void EpisodicMemoryModule::reset() {
  if (!clear_on_reset_) return;
  // What the trial left pending still reaches the declarative memory before it is forgotten.
  if (consolidate_to_ != nullptr) consolidate_now();
  memory_->clear();
  ring_.clear();
  vocabulary_.clear();
  known_.clear();
  stored_ = 0;
  next_id_ = 1;
  consolidated_ = 0;
  decays_ = 0;
  since_decay_ = since_consolidation_ = 0;
  last_ = Recall{};
}

void EpisodicMemoryModule::receive_broadcast(const Coalition& winner) {
  if (!winner.content.empty()) store(labels_of(winner.content));
}

void EpisodicMemoryModule::receive_episode(const Episode& episode) {
  if (!episode.labels.empty()) store(episode.labels);
}

void EpisodicMemoryModule::store(const std::vector<std::string>& labels) {
  const sdm::BitVector code = codec_->encode(labels);
  const std::size_t active = memory_->write(code, code, write_weight_);
  ++stored_;
  for (const auto& l : labels)
    if (known_.insert(l).second) vocabulary_.push_back(l);
  std::vector<std::string> set = sorted_set(labels);
  auto it = std::find_if(ring_.begin(), ring_.end(), [&](const Entry& e) { return e.sorted == set; });
  if (it == ring_.end()) {
    Entry e;
    e.ep.labels = labels;
    e.ep.id = next_id_++;
    e.ep.first_tick = ctx().tick();
    e.sorted = std::move(set);
    ring_.push_back(std::move(e));
    while (ring_.size() > capacity_) ring_.pop_front();
    it = std::prev(ring_.end());
  }
  it->ep.last_tick = ctx().tick();
  ++it->ep.writes;
  it->pending = true;
  ctx().log().debug("stores episode {} {} (write {}, {} locations)", it->ep.id, join(labels), it->ep.writes, active);
  ctx().emit("episode_stored", [&](Json& d) {
    d["labels"] = labels;
    d["episode"] = it->ep.id;
    d["writes"] = it->ep.writes;
    d["active"] = active;
  });
}

void EpisodicMemoryModule::receive_cue(const NodeStructure& cue) {
  Recall r;
  r.tick = ctx().tick();
  for (const auto& n : cue.nodes())
    if (known_.count(n.label) != 0) r.cue.push_back(n.label);
  if (!r.cue.empty()) {
    const sdm::BitVector address = codec_->encode(r.cue);
    const sdm::IterationResult res = memory_->read_iterated(address, max_iterations_);
    r.iterations = res.iterations;
    r.converged = res.converged;
    r.active = res.active;
    r.distance = res.word.distance(address);
    r.decoded = codec_->decode(res.word, vocabulary_, match_threshold_);
    for (const auto& l : r.decoded)
      if (include_cued_ || !cue.contains(l)) r.association.push_back(l);
  }
  if (!r.decoded.empty()) {
    // An episode is recalled when the cue and the word read together cover all its labels.
    std::set<std::string> covered(r.decoded.begin(), r.decoded.end());
    covered.insert(r.cue.begin(), r.cue.end());
    for (auto& e : ring_)
      if (std::all_of(e.sorted.begin(), e.sorted.end(), [&](const std::string& l) { return covered.count(l) != 0; })) {
        ++e.ep.recalls;
        e.pending = true;
      }
  }
  last_ = r;
  ctx().log().debug("cue {} recalls {} ({} reads, {}converged, distance {})", join(r.cue), join(r.association),
                    r.iterations, r.converged ? "" : "not ", r.distance);
  ctx().emit("local_association", [&](Json& d) {
    d["cue"] = r.cue;
    d["labels"] = r.association;
    d["decoded"] = r.decoded;
    d["iterations"] = r.iterations;
    d["converged"] = r.converged;
    d["distance"] = r.distance;
    d["active"] = r.active;
  });
  if (r.association.empty()) return;
  NodeStructure assoc;
  for (const auto& l : r.association) assoc.add_node(l, recall_activation_);
  for (auto* l : listeners_) l->receive_local_association(assoc);
}

void EpisodicMemoryModule::decay_now() {
  since_decay_ = 0;
  memory_->scale(decay_factor_);
  ++decays_;
  ctx().emit("memory_decay", [&](Json& d) {
    d["factor"] = decay_factor_;
    d["magnitude"] = memory_->total_magnitude();
  });
}

std::size_t EpisodicMemoryModule::consolidate_now() {
  since_consolidation_ = 0;
  if (consolidate_to_ == nullptr) return 0;
  std::vector<std::vector<std::string>> sent;
  for (auto& e : ring_) {
    if (!e.pending || (recalled_only_ && e.ep.recalls == 0)) continue;
    consolidate_to_->receive_episode(e.ep);
    e.pending = false;
    sent.push_back(e.ep.labels);
  }
  consolidated_ += sent.size();
  if (!sent.empty()) {
    ctx().log().debug("consolidates {} episodes", sent.size());
    ctx().emit("consolidation", [&](Json& d) {
      d["to"] = dynamic_cast<Module*>(consolidate_to_)->name();
      d["count"] = sent.size();
      d["episodes"] = sent;
    });
  }
  return sent.size();
}

std::vector<Episode> EpisodicMemoryModule::episodes() const {
  std::vector<Episode> out;
  for (const auto& e : ring_) out.push_back(e.ep);
  return out;
}

std::string EpisodicMemoryModule::summary() const {
  std::ostringstream os;
  os << ring_.size() << " episodes (" << stored_ << " writes), " << vocabulary_.size() << " labels, magnitude "
     << (memory_ ? memory_->total_magnitude() : 0);
  if (horizon_ > 0) os << ", forgets a single trace within " << horizon_ * static_cast<std::size_t>(decay_ticks_) << " ticks";
  if (kind_ == Kind::Transient && consolidation_ticks_ > 0) os << ", " << consolidated_ << " consolidated";
  if (last_.tick >= 0) {
    os << " | last cue " << join(last_.cue) << " at tick " << last_.tick << " → " << join(last_.association) << " ("
       << last_.iterations << " reads, " << (last_.converged ? "converged" : "not converged") << ", distance "
       << last_.distance << ")";
  }
  return os.str();
}

}  // namespace lida

LIDA_PLUGIN(episodic_memory, registry) {
  using M = lida::EpisodicMemoryModule;
  registry.add_module(M::transient_manifest(), [] { return std::make_unique<M>(M::Kind::Transient); });
  registry.add_module(M::declarative_manifest(), [] { return std::make_unique<M>(M::Kind::Declarative); });
}
