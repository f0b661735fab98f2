#include "lida/workspace.hpp"

#include <sstream>

#include <lida/fields.hpp>
#include <lida/plugin.hpp>

namespace lida {

Manifest WorkspaceModule::manifest() {
  return ManifestBuilder("lida.workspace", TypeKind::Module,
                         "Perceptual buffer, current situational model (CSM) and broadcast queue, with "
                         "structure-building codelets.")
      .param_int("ticks_per_run", 5, 1, 1000000, "period of the CSM update (buffer → CSM, structure building)", "ticks")
      .param_double("decay_rate", 0.02, 0.0, 1.0, "linear decay of CSM node activation per tick")
      .param_double("removal_threshold", 0.01, 0.0, 1.0, "CSM nodes below this activation are dropped")
      .param_int("broadcast_queue_capacity", 20, 1, 100000, "broadcasts kept in the queue")
      .param_yaml("structure_building", false,
                  "list of {name, requires: [labels], absent: [labels] = [], adds: label, strength = 1}")
      .param_int("cue_ticks_per_run", 0, 0, 1000000,
                 "period of the cue task (cues `cue_listeners`, Java LIDA's CueBackgroundTask: 15); 0: no cue task", "ticks")
      .param_double("cue_threshold", 0.4, 0.0, 1.0,
                    "nodes of the cue source with at least this activation form the cue (Java workspace.actThreshold)")
      .param_choice("cue_source", "csm", {"csm", "perceptual_buffer"},
                    "which buffer's nodes are cued: the CSM, or the perceptual buffer (Java's; ours is emptied at every "
                    "CSM update)")
      .connection("cue_listeners", CueListener::kInterface, false, true,
                  "the episodic memories the cue task cues (needs cue_ticks_per_run)")
      .provides(Workspace::kInterface)
      .provides(PerceptListener::kInterface)
      .provides(BroadcastListener::kInterface)
      .provides(LocalAssociationListener::kInterface)
      .build();
}

void WorkspaceModule::configure(const Params& p, Diagnostics& diag) {
  period_ = p.get_int("ticks_per_run");
  decay_ = linear_decay(p.get_double("decay_rate"));
  removal_ = p.get_double("removal_threshold");
  capacity_ = static_cast<std::size_t>(p.get_int("broadcast_queue_capacity"));
  cue_period_ = p.get_int("cue_ticks_per_run");
  cue_threshold_ = p.get_double("cue_threshold");
  cue_from_buffer_ = p.get_string("cue_source") == "perceptual_buffer";
  cue_listeners_ = ctx().connections<CueListener>("cue_listeners");
  if (cue_period_ > 0 && cue_listeners_.empty())
    diag.add(p.error("cue_ticks_per_run", "a cue task needs memories to cue: connect 'cue_listeners'"));
  else if (cue_period_ == 0 && !cue_listeners_.empty())
    diag.add(p.error("cue_ticks_per_run", "'cue_listeners' are connected but cue_ticks_per_run is 0: give the cue task's period"));
  if (expect_list(p, "structure_building", diag)) {
    YAML::Node rules = p.get_yaml("structure_building");
    for (std::size_t i = 0; i < rules.size(); ++i) {
      Fields f(p, rules[i], "structure_building[" + std::to_string(i) + "]", diag);
      StructureRule r;
      r.adds = f.string("adds");
      r.name = f.string("name", "build-" + r.adds);
      r.requires_nodes = f.strings("requires");
      r.absent = f.strings("absent", std::vector<std::string>{});
      r.strength = f.number("strength", 1.0, 0.0, 1.0);
      f.finish();
      if (f.ok() && r.requires_nodes.empty())
        f.error(rules[i]["requires"], f.child("requires"), "a structure-building rule needs at least one required node");
      rules_.push_back(std::move(r));
    }
  }
}

namespace {
class CsmTask final : public Task {
 public:
  CsmTask(WorkspaceModule& m, std::int64_t period) : Task(period, phase::kWorkspace), m_(m) {}
  void run(std::int64_t) override { m_.update_csm(); }

 private:
  WorkspaceModule& m_;
};

// Spawned after the CSM task, in the same phase: on a tick both are due it cues what the CSM
// update has just merged.
class CueTask final : public Task {
 public:
  CueTask(WorkspaceModule& m, std::int64_t period) : Task(period, phase::kWorkspace), m_(m) {}
  void run(std::int64_t) override { m_.cue(); }

 private:
  WorkspaceModule& m_;
};
}  // namespace

void WorkspaceModule::start() {
  ctx().spawn(std::make_unique<CsmTask>(*this, period_));
  if (cue_period_ > 0) ctx().spawn(std::make_unique<CueTask>(*this, cue_period_));
}

void WorkspaceModule::reset() {
  buffer_.clear();
  csm_.clear();
  queue_.clear();
  episodic_.clear();
}

void WorkspaceModule::decay(std::int64_t ticks) {
  if (!csm_.empty()) csm_.decay(ticks);
}

void WorkspaceModule::receive_percept(const NodeStructure& percept) { buffer_.merge(percept); }

void WorkspaceModule::receive_broadcast(const Coalition& winner) {
  queue_.push_back(winner);
  while (queue_.size() > capacity_) queue_.pop_front();
}

void WorkspaceModule::receive_local_association(const NodeStructure& association) { episodic_.merge(association); }

NodeStructure WorkspaceModule::cue() {
  NodeStructure c;
  for (const auto& n : (cue_from_buffer_ ? buffer_ : csm_).nodes())
    if (n.act.activation() >= cue_threshold_) c.add_node(n.label, n.act.activation());
  if (c.empty()) return c;
  ctx().log().debug("cues {} with {}", cue_listeners_.size(), c.summary());
  ctx().emit("cue", [&](Json& d) {
    for (const auto& n : c.nodes()) d["labels"].push_back(n.label);
    d["source"] = cue_from_buffer_ ? "perceptual_buffer" : "csm";
  });
  for (auto* l : cue_listeners_) l->receive_cue(c);
  return c;
}

void WorkspaceModule::update_csm() {
  // "Entered" lists the nodes new to the CSM; nodes already there are only refreshed.
  std::vector<std::string> entered;
  for (auto& n : buffer_.nodes())
    if (!csm_.contains(n.label)) entered.push_back(n.label);
  csm_.merge(buffer_);
  buffer_.clear();
  // Then the local associations of the episodic buffer, after the percepts (a recalled node
  // the percepts brought too is listed once).
  // A recalled node carries no incentive salience of its own: one already in the CSM keeps
  // the salience it has there (merge() would take the buffer's 0).
  for (auto& n : episodic_.nodes()) {
    if (const Node* there = csm_.find(n.label)) n.incentive_salience = there->incentive_salience;
    else entered.push_back(n.label);
  }
  if (!episodic_.empty()) csm_.merge(episodic_);
  episodic_.clear();
  for (const auto& r : rules_) {
    double sum = 0.0;
    bool all = true;
    for (const auto& q : r.requires_nodes) {
      const Node* n = csm_.find(q);
      if (n == nullptr) {
        all = false;
        break;
      }
      sum += n->act.activation();
    }
    bool inhibited = false;
    for (const auto& a : r.absent)
      if (csm_.contains(a)) inhibited = true;
    if (inhibited) {
      // A structure built for a situation that no longer holds is retracted at once.
      if (csm_.remove(r.adds)) ctx().log().trace("structure building {} retracts {}", r.name, r.adds);
      continue;
    }
    if (!all) continue;
    const double act = r.strength * sum / static_cast<double>(r.requires_nodes.size());
    Node* existing = csm_.find(r.adds);
    if (existing == nullptr || existing->act.activation() < act) {
      if (existing == nullptr) entered.push_back(r.adds);
      csm_.add_node(r.adds).act.set_activation(act);
      ctx().log().trace("structure building {} adds {} ({:.3f})", r.name, r.adds, act);
    }
  }
  for (auto& n : csm_.nodes()) {
    n.act.set_decay(decay_);
    n.act.set_removal_threshold(removal_);
  }
  if (entered.empty()) return;
  if (ctx().log().enabled(spdlog::level::debug)) {
    std::string list;
    for (const auto& e : entered) list += (list.empty() ? "" : ", ") + e;
    ctx().log().debug("percepts entering the CSM: {}; CSM now {}", list, csm_.summary());
  }
  ctx().emit("csm_update", [&](Json& d) {
    d["entered"] = entered;
    for (const auto& n : csm_.nodes()) d["csm"][n.label] = n.act.activation();
  });
}

std::string WorkspaceModule::summary() const {
  std::ostringstream os;
  os << "CSM: " << csm_.summary() << " | perceptual buffer: " << buffer_.summary() << " | " << queue_.size()
     << " broadcasts queued";
  if (!queue_.empty()) os << " (latest: " << queue_.back().content.summary() << ")";
  if (!episodic_.empty()) os << " | episodic buffer: " << episodic_.summary();
  return os.str();
}

}  // namespace lida

LIDA_PLUGIN(workspace, registry) {
  registry.add_module(lida::WorkspaceModule::manifest(), [] { return std::make_unique<lida::WorkspaceModule>(); });
}
