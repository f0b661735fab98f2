#include "lida/global_workspace.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include <lida/plugin.hpp>

namespace lida {

Manifest GlobalWorkspaceModule::manifest() {
  return ManifestBuilder("lida.global_workspace", TypeKind::Module,
                         "Coalitions compete for consciousness; the winner is broadcast to every listener.")
      .param_double("individual_threshold", 0.5, 0.0, 10.0, "trigger: one coalition's activation above this")
      .param_double("aggregate_threshold", 0.8, 0.0, 100.0, "trigger: the sum of activations above this")
      .param_int("no_coalition_ticks", 50, 1, 1000000000, "trigger: no new coalition for this long", "ticks")
      .param_int("no_broadcast_ticks", 100, 1, 1000000000, "trigger: no broadcast for this long", "ticks")
      .param_int("refractory_ticks", 40, 0, 1000000000, "no broadcast sooner than this after the last", "ticks")
      .param_double("coalition_decay_rate", 0.01, 0.0, 1.0, "linear decay of coalition activation per tick")
      .param_double("coalition_removal_threshold", 0.01, 0.0, 1.0, "coalitions below this are dropped")
      .param_int("ticks_per_run", 1, 1, 1000000, "period of the trigger check", "ticks")
      .connection("listeners", BroadcastListener::kInterface, true, true, "modules that receive every broadcast")
      .provides(GlobalWorkspace::kInterface)
      .build();
}

void GlobalWorkspaceModule::configure(const Params& p, Diagnostics&) {
  individual_ = p.get_double("individual_threshold");
  aggregate_ = p.get_double("aggregate_threshold");
  no_coalition_ = p.get_int("no_coalition_ticks");
  no_broadcast_ = p.get_int("no_broadcast_ticks");
  refractory_ = p.get_int("refractory_ticks");
  decay_rate_ = p.get_double("coalition_decay_rate");
  removal_ = p.get_double("coalition_removal_threshold");
  period_ = p.get_int("ticks_per_run");
  listeners_ = ctx().connections<BroadcastListener>("listeners");
}

namespace {
class TriggerTask final : public Task {
 public:
  TriggerTask(GlobalWorkspaceModule& m, std::int64_t period) : Task(period, phase::kBroadcast), m_(m) {}
  void run(std::int64_t) override { m_.check_triggers(); }

 private:
  GlobalWorkspaceModule& m_;
};
}  // namespace

void GlobalWorkspaceModule::start() { ctx().spawn(std::make_unique<TriggerTask>(*this, period_)); }

void GlobalWorkspaceModule::reset() {
  coalitions_.clear();
  last_winner_ = Coalition{};
  last_winner_tick_ = 0;
  last_coalition_ = last_broadcast_ = broadcasts_ = 0;
  next_id_ = 1;
}

void GlobalWorkspaceModule::decay(std::int64_t ticks) {
  if (coalitions_.empty()) return;
  for (auto& c : coalitions_) c.activation = std::max(0.0, c.activation - decay_rate_ * static_cast<double>(ticks));
  std::erase_if(coalitions_, [&](const Coalition& c) { return c.activation < removal_; });
}

void GlobalWorkspaceModule::add_coalition(Coalition c) {
  c.id = next_id_++;
  last_coalition_ = ctx().tick();
  coalitions_.push_back(std::move(c));
}

std::string GlobalWorkspaceModule::check_triggers() {
  if (coalitions_.empty()) return {};
  const std::int64_t now = ctx().tick();
  if (broadcasts_ > 0 && now - last_broadcast_ < refractory_) return {};
  double max = 0.0, sum = 0.0;
  for (const auto& c : coalitions_) {
    max = std::max(max, c.activation);
    sum += c.activation;
  }
  std::string trigger;
  if (max > individual_) trigger = "individual";
  else if (sum > aggregate_) trigger = "aggregate";
  else if (now - last_coalition_ >= no_coalition_) trigger = "no_coalition";
  else if (now - last_broadcast_ >= no_broadcast_) trigger = "no_broadcast";
  if (!trigger.empty()) broadcast(trigger);
  return trigger;
}

void GlobalWorkspaceModule::broadcast(const std::string& trigger) {
  // The strongest coalition wins; ties go to the one formed first.
  auto winner = std::max_element(coalitions_.begin(), coalitions_.end(), [](const Coalition& a, const Coalition& b) {
    return a.activation < b.activation || (a.activation == b.activation && a.id > b.id);
  });
  Coalition w = std::move(*winner);
  coalitions_.erase(winner);
  last_broadcast_ = ctx().tick();
  ++broadcasts_;
  // The broadcast event starts the new cognitive cycle, so everything it causes is logged
  // under the new cycle number.
  ctx().emit("broadcast", [&](Json& d) {
    d["trigger"] = trigger;
    d["codelet"] = w.codelet;
    d["activation"] = w.activation;
    for (const auto& n : w.content.nodes()) d["content"][n.label] = n.act.activation();
    // Every coalition of this competition, the winner among them, in the order they formed.
    auto entry = [](const Coalition& c) {
      Json j;
      j["codelet"] = c.codelet;
      j["activation"] = c.activation;
      Json& content = j["content"] = Json::object();
      for (const auto& n : c.content.nodes()) content[n.label] = n.act.activation();
      return j;
    };
    Json& all = d["coalitions"] = Json::array();
    bool placed = false;
    for (const Coalition& c : coalitions_) {
      if (!placed && c.id > w.id) all.push_back(entry(w)), placed = true;
      all.push_back(entry(c));
    }
    if (!placed) all.push_back(entry(w));
  });
  if (ctx().log().enabled(spdlog::level::debug))
    ctx().log().debug("broadcast #{} ({} trigger): winner from {} with activation {:.4f}: {}", broadcasts_, trigger,
                      w.codelet, w.activation, w.content.summary());
  for (BroadcastListener* l : listeners_) l->receive_broadcast(w);
  last_winner_ = std::move(w);
  last_winner_tick_ = ctx().tick();
}

std::string GlobalWorkspaceModule::summary() const {
  // The coalitions waiting, strongest first, then the last winner: one line each.
  std::vector<const Coalition*> order;
  for (const auto& c : coalitions_) order.push_back(&c);
  std::stable_sort(order.begin(), order.end(), [](const Coalition* a, const Coalition* b) { return a->activation > b->activation; });
  const auto act = [](double a) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4f", a);
    return std::string(buf);
  };
  std::ostringstream os;
  os << coalitions_.size() << (coalitions_.size() == 1 ? " coalition, " : " coalitions, ") << broadcasts_
     << (broadcasts_ == 1 ? " broadcast" : " broadcasts");
  for (const Coalition* c : order)
    os << "\n  coalition " << c->codelet << " (activation " << act(c->activation) << "): " << c->content.summary();
  if (broadcasts_ == 0)
    os << "\n  no winner yet";
  else
    os << "\n  last winner: " << last_winner_.codelet << " (activation " << act(last_winner_.activation) << ", broadcast #"
       << broadcasts_ << " at tick " << last_winner_tick_ << "): " << last_winner_.content.summary();
  return os.str();
}

}  // namespace lida

LIDA_PLUGIN(global_workspace, registry) {
  registry.add_module(lida::GlobalWorkspaceModule::manifest(), [] { return std::make_unique<lida::GlobalWorkspaceModule>(); });
}
