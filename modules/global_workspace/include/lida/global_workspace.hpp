#pragma once

#include <lida/cognition.hpp>
#include <lida/module.hpp>

namespace lida {

// The global workspace: coalitions compete; when a trigger fires and the broadcast
// refractory period has passed, the strongest coalition is broadcast to every listener and
// leaves the workspace. Each broadcast starts a new cognitive cycle.
//
// Triggers, checked in this order (the Java framework's four):
//   individual     a coalition's activation is above individual_threshold
//   aggregate      the sum of activations is above aggregate_threshold
//   no_coalition   no new coalition for no_coalition_ticks (and some are waiting)
//   no_broadcast   no broadcast for no_broadcast_ticks (and some are waiting)
class GlobalWorkspaceModule final : public Module, public GlobalWorkspace {
 public:
  static Manifest manifest();
  void configure(const Params& p, Diagnostics& diag) override;
  void start() override;
  void reset() override;
  void decay(std::int64_t ticks) override;
  std::string summary() const override;

  void add_coalition(Coalition c) override;
  // Checks the triggers; broadcasts and returns the trigger's name, or "" when none fired.
  std::string check_triggers();
  const std::vector<Coalition>& coalitions() const { return coalitions_; }
  std::int64_t broadcasts() const { return broadcasts_; }

 private:
  void broadcast(const std::string& trigger);
  std::vector<Coalition> coalitions_;
  std::vector<BroadcastListener*> listeners_;
  double individual_ = 0.5, aggregate_ = 0.8, decay_rate_ = 0.01, removal_ = 0.01;
  std::int64_t no_coalition_ = 50, no_broadcast_ = 100, refractory_ = 40, period_ = 1;
  std::int64_t last_coalition_ = 0, last_broadcast_ = 0, broadcasts_ = 0;
  std::uint64_t next_id_ = 1;
  Coalition last_winner_;  // the last broadcast's, for summary()
  std::int64_t last_winner_tick_ = 0;
};

}  // namespace lida
