#pragma once

#include <deque>

#include <lida/cognition.hpp>
#include <lida/module.hpp>

namespace lida {

// A structure-building codelet's rule: when every `requires` node is in the current
// situational model (and no `absent` node is), add node `adds` with an activation of
// `strength` × the mean activation of the required nodes. While any `absent` node is in the
// CSM the rule's node is removed (an inhibited structure is retracted, not left to decay).
struct StructureRule {
  std::string name;
  std::vector<std::string> requires_nodes;
  std::vector<std::string> absent;
  std::string adds;
  double strength = 1.0;
};

// The workspace: percepts arrive in the perceptual buffer; at its period the buffer is
// merged into the current situational model (CSM) and the structure-building codelets run;
// the CSM decays every tick; the broadcast queue keeps the latest conscious broadcasts. With
// `cue_ticks_per_run` a cue task probes the episodic memories (`cue_listeners`) with the CSM's
// (or the perceptual buffer's) strong nodes; what they recall arrives as local associations in
// the episodic buffer, merged into the CSM at the next CSM update.
class WorkspaceModule final : public Module,
                              public Workspace,
                              public PerceptListener,
                              public BroadcastListener,
                              public LocalAssociationListener {
 public:
  static Manifest manifest();
  void configure(const Params& p, Diagnostics& diag) override;
  void start() override;
  void reset() override;
  void decay(std::int64_t ticks) override;
  std::string summary() const override;

  void receive_percept(const NodeStructure& percept) override;
  void receive_broadcast(const Coalition& winner) override;
  void receive_local_association(const NodeStructure& association) override;
  const NodeStructure& current_situational_model() const override { return csm_; }
  const NodeStructure& perceptual_buffer() const override { return buffer_; }
  const std::deque<Coalition>& broadcast_queue() const { return queue_; }
  const NodeStructure& episodic_buffer() const { return episodic_; }
  void update_csm();
  // Cues every cue listener with the source's nodes of activation >= cue_threshold (none: no
  // cue); returns the cue.
  NodeStructure cue();

 private:
  NodeStructure buffer_, csm_, episodic_;
  std::deque<Coalition> queue_;
  std::vector<StructureRule> rules_;
  std::shared_ptr<const DecayStrategy> decay_;
  double removal_ = 0.01;
  std::size_t capacity_ = 20;
  std::int64_t period_ = 5;
  std::int64_t cue_period_ = 0;
  double cue_threshold_ = 0.4;
  bool cue_from_buffer_ = false;
  std::vector<CueListener*> cue_listeners_;
};

}  // namespace lida
