#pragma once

#include <lida/cognition.hpp>
#include <lida/module.hpp>

namespace lida {

// Basic action selection (the Java framework's BasicActionSelection): at its period, the
// strongest behaviour whose activation is at or above the candidate threshold is selected
// and sent to the sensory-motor system; the threshold then returns to its initial value and
// selection rests for the refractory period. When nothing qualifies the threshold is lowered
// by the decrement (not below the minimum). Behaviours decay every tick and are dropped
// below the removal threshold; a new behaviour of a scheme already waiting replaces it.
//
// Optional, seeded stochastic selection among the candidates (those at or above the
// threshold; when and whether a selection happens does not change): `selection: softmax`
// draws one with probability ∝ exp(activation / temperature); `noise: sd` ranks them by
// activation + N(0, sd²); `ties: random` splits equal best ones uniformly. All draws come
// from the module's own random stream, and only when one of these options is set.
class BasicActionSelection final : public Module, public BehaviourListener {
 public:
  static Manifest manifest();
  void configure(const Params& p, Diagnostics& diag) override;
  void start() override;
  void reset() override;
  void decay(std::int64_t ticks) override;
  std::string summary() const override;

  void receive_behaviour(const Behaviour& b) override;
  // One selection attempt; returns the selected behaviour's scheme or "".
  std::string select();
  double threshold() const { return threshold_; }
  const std::vector<Behaviour>& behaviours() const { return pool_; }
  // "max, ties first", "softmax (temperature 0.1), ties first", ...
  std::string mode() const;

 private:
  // The candidate chosen by the selection mode, or pool_.end(); `probability` is its softmax
  // probability (−1 for max).
  std::vector<Behaviour>::iterator choose(double& probability);
  std::vector<Behaviour> pool_;
  std::vector<ActionListener*> listeners_;
  double initial_ = 0.8, threshold_ = 0.8, decrement_ = 0.1, min_ = 0.1, decay_rate_ = 0.01, removal_ = 0.01;
  bool softmax_ = false, random_ties_ = false;
  double temperature_ = 0.1, noise_ = 0.0;
  std::int64_t period_ = 10, refractory_ = 80, last_selection_ = 0, selections_ = 0;
};

}  // namespace lida
