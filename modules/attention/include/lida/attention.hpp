#pragma once

#include <lida/codelet.hpp>
#include <lida/cognition.hpp>
#include <lida/learning.hpp>
#include <lida/module.hpp>

namespace lida {

class AttentionModule;

// What an attention codelet puts in its coalition.
enum class CodeletKind {
  Basic,          // the sought nodes alone (when all are in the CSM)
  Neighbourhood,  // the sought nodes (all in the CSM) and their neighbourhood up to `depth` links
  Default,        // the most active CSM node at or above the attention threshold, and its neighbourhood
};
const char* to_string(CodeletKind k);

// An attention codelet: when its content is in the current situational model, it forms a
// coalition of it and sends it to the global workspace, then rests for its refractory period.
// Coalition activation = base-level activation × mean over the coalition's nodes of
// (activation + |incentive salience|) / 2 (the Java framework's rule).
class AttentionCodelet final : public Codelet {
 public:
  AttentionCodelet(AttentionModule& owner, std::string name, std::vector<std::string> seeks, std::int64_t period,
                   std::int64_t refractory);
  void run(std::int64_t tick) override;
  const std::vector<std::string>& seeks() const { return seeks_; }
  std::int64_t refractory() const { return refractory_; }
  std::int64_t formed() const { return formed_; }
  std::int64_t won() const { return won_; }
  void count_win() { ++won_; }

  CodeletKind kind = CodeletKind::Basic;
  int depth = 0;                   // links followed from the sought (or chosen) nodes
  double attention_threshold = 0;  // neighbours (and the default codelet's choice) need this activation

 private:
  AttentionModule& owner_;
  std::vector<std::string> seeks_;
  std::int64_t refractory_;
  std::int64_t formed_ = 0;
  std::int64_t won_ = 0;
};

// Holds the attention codelets of the agent file and connects them to the workspace and
// the global workspace. With a `learning` map it also listens to the broadcasts: the
// codelet whose coalition won has its base level reinforced, and every codelet's base level
// decays each tick (docs/modules/attention.md).
class AttentionModule final : public Module, public BroadcastListener {
 public:
  static Manifest manifest();
  void configure(const Params& p, Diagnostics& diag) override;
  void start() override;
  // A trial's reset frees the codelet tasks (the agent clears its tasks); the learned base
  // levels stay, and start() spawns the codelets again with them.
  void reset() override { codelets_.clear(); }
  void decay(std::int64_t ticks) override;
  std::string summary() const override;
  void receive_broadcast(const Coalition& winner) override;
  // Forms a coalition from the codelet's content if it is in the CSM; returns its activation or −1.
  double try_form(const AttentionCodelet& c);
  const std::vector<AttentionCodelet*>& codelets() const { return codelets_; }
  // The base levels as learned so far, in the order of the agent file (they survive reset()).
  const std::vector<double>& base_levels() const { return base_; }
  const BaseLevelLearning& learning() const { return learning_; }

 private:
  struct Spec {
    std::string name;
    std::vector<std::string> seeks;
    double base_level;
    std::int64_t period, refractory;
    CodeletKind kind = CodeletKind::Basic;
    int depth = 0;
    double attention_threshold = 0.0;
  };
  std::vector<Spec> specs_;
  std::vector<double> base_;
  std::vector<AttentionCodelet*> codelets_;
  Workspace* workspace_ = nullptr;
  GlobalWorkspace* gw_ = nullptr;
  double min_activation_ = 0.0;
  BaseLevelLearning learning_;
};

}  // namespace lida
