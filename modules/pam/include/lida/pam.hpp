#pragma once

#include <optional>

#include <lida/cognition.hpp>
#include <lida/fields.hpp>
#include <lida/learning.hpp>
#include <lida/module.hpp>

namespace lida {

// One test of one sensor channel. Exactly one of three forms:
//   compare:  x op value            (op one of < <= > >= == !=)
//   range:    min <= x < max        (either bound may be left out)
//   category: x == index of `is`    (a categorical channel's value is its category's index)
struct DetectorCondition {
  enum class Kind { Compare, Range, Category };
  Kind kind = Kind::Compare;
  std::string channel;  // the resolved channel name ("cell[4]" for channel: cell, index: 4)
  std::optional<std::int64_t> index;  // as given: a member of the channel family `channel`
  std::size_t channel_index = 0;
  std::string op;       // Compare
  double value = 0.0;   // Compare; Category: the category's index
  std::optional<double> min, max;  // Range
  std::string category;            // Category: the category's name
  bool holds(double x) const;
};

// A feature detector: excites its node by `excitation` while all of its conditions hold.
struct FeatureDetector {
  std::string name;
  std::string node;
  std::vector<DetectorCondition> when;  // all must hold
  double excitation = 1.0;
};

// Perceptual associative memory: nodes and links from the agent file; feature-detector
// codelets excite nodes from sensory memory; activation spreads along links; everything
// decays every tick; nodes above the percept threshold go, as a percept, to every connected
// percept listener (the workspace). Two ways of spreading (docs/modules/pam.md):
//   passing: every percept period each link passes source activation × weight × propagation
//            to its sink (the default, and the behaviour of every existing agent);
//   lida:    as the Java LIDA framework: each detector excitation starts a wave that sends
//            upscale × total activation up to a node's parents (link sinks) and downscale ×
//            total activation down to its children (link sources), times the link weight.
// With `learning`, PAM listens to the conscious broadcast and reinforces the base level of
// the PAM nodes it contains; base levels decay every tick by the learning's decay strategy.
class PerceptualAssociativeMemory final : public Module, public BroadcastListener {
 public:
  enum class Mode { Passing, Lida };

  static Manifest manifest();
  void configure(const Params& p, Diagnostics& diag) override;
  void start() override;
  void reset() override;
  void decay(std::int64_t ticks) override;
  std::string summary() const override;
  void receive_broadcast(const Coalition& winner) override;

  void detect();     // one run of every feature detector (and, in lida mode, their waves)
  void propagate();  // passing mode: activation passing along links; then the percept
  const NodeStructure& nodes() const { return graph_; }
  const std::vector<FeatureDetector>& detectors() const { return detectors_; }
  Mode mode() const { return mode_; }
  const BaseLevelLearning& learning() const { return learning_; }

 private:
  void read_detector(const Params& p, const YAML::Node& at, const std::string& path, Diagnostics& diag);
  bool read_condition(Fields& f, const YAML::Node& at, const std::string& path, DetectorCondition& c);
  bool resolve_condition(Fields& f, const YAML::Node& at, const std::string& path, DetectorCondition& c);
  bool check_node(Fields& f, const YAML::Node& at, const std::string& key, const std::string& label) const;
  void wave(const std::string& start);  // lida mode: spreading from one excited node

  Mode mode_ = Mode::Passing;
  NodeStructure graph_;
  NodeStructure initial_;
  std::vector<FeatureDetector> detectors_;
  SensoryMemory* senses_ = nullptr;
  std::vector<PerceptListener*> listeners_;
  double threshold_ = 0.5, passing_ = 0.5;
  double upscale_ = 0.9, downscale_ = 0.5, selectivity_ = 0.5, propagation_threshold_ = 0.05;
  std::int64_t detect_period_ = 5, percept_period_ = 5;
  BaseLevelLearning learning_;
};

}  // namespace lida
