#include "lida/action_selection.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <lida/plugin.hpp>

namespace lida {

Manifest BasicActionSelection::manifest() {
  return ManifestBuilder("lida.action_selection", TypeKind::Module,
                         "Basic action selection: the strongest behaviour above a candidate threshold, which is "
                         "lowered while nothing qualifies; a refractory period after each selection.")
      .param_int("ticks_per_run", 10, 1, 1000000, "period of selection", "ticks")
      .param_double("candidate_threshold", 0.8, 0.0, 1.0, "initial candidate threshold")
      .param_double("threshold_decrement", 0.1, 0.0, 1.0, "lowering of the threshold when nothing qualifies")
      .param_double("min_threshold", 0.1, 0.0, 1.0, "the threshold never goes below this")
      .param_int("refractory_ticks", 80, 0, 1000000000, "no selection sooner than this after the last", "ticks")
      .param_double("behaviour_decay_rate", 0.01, 0.0, 1.0, "linear decay of behaviour activation per tick")
      .param_double("behaviour_removal_threshold", 0.01, 0.0, 1.0, "behaviours below this are dropped")
      .param_choice("selection", std::string("max"), {"max", "softmax"},
                    "among the candidates: the strongest (max) or one drawn with probability ∝ exp(activation / "
                    "temperature) (softmax)")
      .param_double("temperature", 0.1, 0.0, 100.0, "softmax temperature (selection: softmax; must be > 0)")
      .param_double("noise", 0.0, 0.0, 10.0,
                    "standard deviation of Gaussian noise added to each candidate's activation when it is ranked "
                    "(0: none)")
      .param_choice("ties", std::string("first"), {"first", "random"},
                    "equal best candidates: the one waiting longest (first) or one drawn uniformly (random)")
      .connection("listeners", ActionListener::kInterface, true, true, "who executes the selected behaviour (the SMS)")
      .provides("lida.action_selection")
      .provides(BehaviourListener::kInterface)
      .build();
}

void BasicActionSelection::configure(const Params& p, Diagnostics& diag) {
  period_ = p.get_int("ticks_per_run");
  initial_ = threshold_ = p.get_double("candidate_threshold");
  decrement_ = p.get_double("threshold_decrement");
  min_ = p.get_double("min_threshold");
  refractory_ = p.get_int("refractory_ticks");
  decay_rate_ = p.get_double("behaviour_decay_rate");
  removal_ = p.get_double("behaviour_removal_threshold");
  listeners_ = ctx().connections<ActionListener>("listeners");
  if (min_ > initial_) diag.add(p.error("min_threshold", "must not exceed candidate_threshold"));
  softmax_ = p.get_string("selection") == "softmax";
  temperature_ = p.get_double("temperature");
  noise_ = p.get_double("noise");
  random_ties_ = p.get_string("ties") == "random";
  if (softmax_ && temperature_ <= 0.0)
    diag.add(p.error("temperature", "must be greater than 0 for selection: softmax"));
  if (softmax_ && noise_ > 0.0)
    diag.add(p.error("noise", "is for selection: max; softmax draws its own randomness (set noise: 0)"));
}

namespace {
class SelectTask final : public Task {
 public:
  SelectTask(BasicActionSelection& m, std::int64_t period) : Task(period, phase::kSelect), m_(m) {}
  void run(std::int64_t) override { m_.select(); }

 private:
  BasicActionSelection& m_;
};
}  // namespace

void BasicActionSelection::start() { ctx().spawn(std::make_unique<SelectTask>(*this, period_)); }

void BasicActionSelection::reset() {
  pool_.clear();
  threshold_ = initial_;
  last_selection_ = selections_ = 0;
}

void BasicActionSelection::decay(std::int64_t ticks) {
  if (pool_.empty()) return;
  for (auto& b : pool_) b.activation = std::max(0.0, b.activation - decay_rate_ * static_cast<double>(ticks));
  std::erase_if(pool_, [&](const Behaviour& b) { return b.activation < removal_; });
}

void BasicActionSelection::receive_behaviour(const Behaviour& b) {
  for (auto& waiting : pool_)
    if (waiting.scheme == b.scheme) {
      waiting = b;
      return;
    }
  pool_.push_back(b);
}

std::string BasicActionSelection::mode() const {
  std::ostringstream os;
  if (softmax_)
    os << "softmax (temperature " << temperature_ << ")";
  else
    os << "max";
  if (noise_ > 0.0) os << ", noise sd " << noise_;
  os << ", ties " << (random_ties_ ? "random" : "first");
  return os.str();
}

std::vector<Behaviour>::iterator BasicActionSelection::choose(double& probability) {
  probability = -1.0;
  std::vector<std::vector<Behaviour>::iterator> candidates;
  for (auto it = pool_.begin(); it != pool_.end(); ++it)
    if (it->activation >= threshold_) candidates.push_back(it);
  if (candidates.empty()) return pool_.end();
  if (softmax_) {
    // P(i) = exp((a_i − a_max) / T) / Σ_j exp((a_j − a_max) / T): shifting by the largest
    // activation keeps every exponent ≤ 0, so nothing overflows for a small temperature.
    double top = candidates.front()->activation;
    for (auto it : candidates) top = std::max(top, it->activation);
    std::vector<double> w;
    double sum = 0.0;
    for (auto it : candidates) sum += w.emplace_back(std::exp((it->activation - top) / temperature_));
    std::size_t pick = candidates.size() - 1;
    if (candidates.size() > 1) {
      const double u = ctx().rng().uniform() * sum;
      double acc = 0.0;
      for (std::size_t i = 0; i < w.size(); ++i) {
        acc += w[i];
        if (u < acc) {
          pick = i;
          break;
        }
      }
    }
    probability = w[pick] / sum;
    return candidates[pick];
  }
  // max, with optional noise: one normal draw per candidate, in pool order.
  std::vector<double> score;
  for (auto it : candidates) score.push_back(noise_ > 0.0 ? it->activation + noise_ * ctx().rng().normal() : it->activation);
  const double best = *std::max_element(score.begin(), score.end());
  std::vector<std::size_t> tied;
  for (std::size_t i = 0; i < score.size(); ++i)
    if (score[i] == best) tied.push_back(i);
  std::size_t pick = tied.front();
  if (random_ties_ && tied.size() > 1) pick = tied[ctx().rng().below(tied.size())];
  return candidates[pick];
}

std::string BasicActionSelection::select() {
  if (selections_ > 0 && ctx().tick() - last_selection_ < refractory_) return {};
  double probability = -1.0;
  auto best = choose(probability);
  if (best == pool_.end()) {
    if (!pool_.empty()) {
      threshold_ = std::max(min_, threshold_ - decrement_);
      ctx().log().trace("no behaviour at or above the threshold; lowered to {:.3f}", threshold_);
    }
    return {};
  }
  Behaviour chosen = *best;
  pool_.erase(best);
  const double used = threshold_;
  threshold_ = initial_;
  last_selection_ = ctx().tick();
  ++selections_;
  ctx().log().debug("behaviour selected: scheme {} → action {} (activation {:.4f}, threshold {:.3f})", chosen.scheme,
                    chosen.action, chosen.activation, used);
  ctx().emit("action_selected", [&](Json& d) {
    d["scheme"] = chosen.scheme;
    d["action"] = chosen.action;
    d["activation"] = chosen.activation;
    d["threshold"] = used;
    if (probability >= 0.0) d["probability"] = probability;
  });
  for (ActionListener* l : listeners_) l->receive_action(chosen);
  return chosen.scheme;
}

std::string BasicActionSelection::summary() const {
  std::ostringstream os;
  os << pool_.size() << " behaviours waiting, threshold " << threshold_ << ", " << selections_ << " selections";
  if (softmax_ || noise_ > 0.0 || random_ties_) os << " (selection " << mode() << ")";
  for (const auto& b : pool_) os << "; " << b.scheme << " " << b.activation;
  return os.str();
}

}  // namespace lida

LIDA_PLUGIN(action_selection, registry) {
  registry.add_module(lida::BasicActionSelection::manifest(), [] { return std::make_unique<lida::BasicActionSelection>(); });
}
