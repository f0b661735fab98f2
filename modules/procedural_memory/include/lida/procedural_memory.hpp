#pragma once

#include <utility>

#include <lida/cognition.hpp>
#include <lida/learning.hpp>
#include <lida/module.hpp>

namespace lida {

// A scheme: context → action → result, with a base-level activation (its reliability).
struct Scheme {
  std::string name;
  std::vector<std::string> context;  // nodes that must be in the broadcast
  std::vector<std::string> absent;   // nodes that must not be in it
  std::string action;
  std::vector<std::string> result;
  std::vector<std::string> adding;    // nodes expected to appear after the action
  std::vector<std::string> deleting;  // nodes expected to disappear
  std::map<std::string, double> arguments;
  double base_level = 0.5;
  // What procedural learning checks a later broadcast for: the adding list (or, when it is
  // empty, the result), and the deleting list.
  const std::vector<std::string>& expected() const { return adding.empty() ? result : adding; }
  bool learnable() const { return !expected().empty() || !deleting.empty(); }
};

// Procedural memory: every broadcast is matched against the schemes' contexts. A scheme
// whose context nodes are all in the broadcast (and whose `absent` nodes are not) is
// instantiated as a behaviour with activation = base level × mean activation of its context
// nodes in the broadcast, and sent to action selection when that reaches the threshold.
//
// Procedural learning (with a `learning` map; docs/modules/procedural_memory.md): connected as
// an action listener of action selection, it learns which behaviour was selected; when a
// broadcast within `learning_window` ticks after the selection contains the scheme's expected
// nodes and none of its deleting list, the scheme's base level is reinforced; when the window
// passes without that, it is weakened by `weakening` × the reinforcement. Base levels decay
// every tick.
class ProceduralMemoryModule final : public Module, public BroadcastListener, public ActionListener {
 public:
  static Manifest manifest();
  void configure(const Params& p, Diagnostics& diag) override;
  void reset() override;
  void decay(std::int64_t ticks) override;
  std::string summary() const override;
  void receive_broadcast(const Coalition& winner) override;
  void receive_action(const Behaviour& selected) override;
  const BaseLevelLearning& learning() const { return learning_; }
  // Schemes selected and waiting for their result: (scheme index, tick of the selection).
  const std::vector<std::pair<std::size_t, std::int64_t>>& pending() const { return pending_; }
  const std::vector<Scheme>& schemes() const { return schemes_; }
  // The activation a scheme gets from this content, or −1 when its context does not match.
  static double match(const Scheme& s, const NodeStructure& content);

 private:
  std::vector<Scheme> schemes_;
  void learn(std::size_t scheme, std::int64_t selected, const char* outcome, double scale);
  std::vector<BehaviourListener*> listeners_;
  BaseLevelLearning learning_;
  std::int64_t window_ = 50;
  double weakening_ = 0.0;
  std::vector<std::pair<std::size_t, std::int64_t>> pending_;
  double threshold_ = 0.1;
  std::uint64_t next_id_ = 1;
  std::int64_t instantiated_ = 0;
};

}  // namespace lida
