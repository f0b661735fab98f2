#include "lida/attention.hpp"

#include <cmath>
#include <sstream>

#include <lida/fields.hpp>
#include <lida/plugin.hpp>

namespace lida {

AttentionCodelet::AttentionCodelet(AttentionModule& owner, std::string name, std::vector<std::string> seeks,
                                   std::int64_t period, std::int64_t refractory)
    : Codelet(period, phase::kAttend), owner_(owner), seeks_(std::move(seeks)), refractory_(refractory) {
  set_name(std::move(name));
}

void AttentionCodelet::run(std::int64_t) {
  if (owner_.try_form(*this) >= 0.0) {
    ++formed_;
    set_next_delay(refractory_);
  }
}

const char* to_string(CodeletKind k) {
  switch (k) {
    case CodeletKind::Basic: return "basic";
    case CodeletKind::Neighbourhood: return "neighbourhood";
    case CodeletKind::Default: return "default";
  }
  return "?";
}

Manifest AttentionModule::manifest() {
  return ManifestBuilder("lida.attention", TypeKind::Module,
                         "Attention codelets: each seeks nodes in the CSM and brings them to the global workspace "
                         "as a coalition.")
      .param_yaml("codelets", true,
                  "list of {name, kind: basic | neighbourhood | default = basic, seeks: [labels] (not for "
                  "default), depth (neighbourhood = 1, default = 0), attention_threshold (neighbourhood = 0, "
                  "default = 0.5), base_level = 0.5, ticks_per_run = 5, refractory = 50}")
      .param_double("min_activation", 0.0, 0.0, 1.0, "coalitions weaker than this are not formed")
      .param_yaml("learning", false,
                  std::string(BaseLevelLearning::kDescription) +
                      "; reinforces the base level of the codelet whose coalition wins a broadcast (connect "
                      "this module as a listener of the global workspace)")
      .connection("workspace", Workspace::kInterface, true, false, "whose current situational model is searched")
      .connection("global_workspace", GlobalWorkspace::kInterface, true, false, "where coalitions go")
      .provides("lida.attention")
      .provides(BroadcastListener::kInterface)
      .build();
}

void AttentionModule::configure(const Params& p, Diagnostics& diag) {
  workspace_ = ctx().connection<Workspace>("workspace");
  gw_ = ctx().connection<GlobalWorkspace>("global_workspace");
  min_activation_ = p.get_double("min_activation");
  if (!expect_list(p, "codelets", diag, false)) return;
  YAML::Node cs = p.get_yaml("codelets");
  for (std::size_t i = 0; i < cs.size(); ++i) {
    Fields f(p, cs[i], "codelets[" + std::to_string(i) + "]", diag);
    Spec s;
    const std::string kind = f.string("kind", std::string("basic"));
    if (kind == "neighbourhood" || kind == "neighborhood") {
      s.kind = CodeletKind::Neighbourhood;
    } else if (kind == "default") {
      s.kind = CodeletKind::Default;
    } else if (kind != "basic") {
      f.error(cs[i]["kind"], f.child("kind"), "expected one of basic, neighbourhood, default, got \"" + kind + "\"");
    }
    const bool is_default = s.kind == CodeletKind::Default;
    s.seeks = is_default ? f.strings("seeks", std::vector<std::string>{}) : f.strings("seeks");
    s.name = f.string("name", is_default ? std::string("attend-default")
                                         : "attend-" + (s.seeks.empty() ? std::string("?") : s.seeks.front()));
    s.base_level = f.number("base_level", 0.5, 0.0, 1.0);
    s.period = f.integer("ticks_per_run", 5, 1, 1000000);
    s.refractory = f.integer("refractory", 50, 1, 1000000);
    const bool has_depth = f.has("depth"), has_threshold = f.has("attention_threshold");
    s.depth = static_cast<int>(f.integer("depth", s.kind == CodeletKind::Neighbourhood ? 1 : 0, 0, 1000));
    s.attention_threshold = f.number("attention_threshold", is_default ? 0.5 : 0.0, 0.0, 1.0);
    f.finish();
    if (f.ok() && s.kind == CodeletKind::Basic && has_depth)
      f.error(cs[i]["depth"], f.child("depth"), "depth is for kind: neighbourhood or default");
    if (f.ok() && s.kind == CodeletKind::Basic && has_threshold)
      f.error(cs[i]["attention_threshold"], f.child("attention_threshold"),
              "attention_threshold is for kind: neighbourhood or default");
    if (f.ok() && !is_default && s.seeks.empty())
      f.error(cs[i]["seeks"], f.child("seeks"), "an attention codelet must seek at least one node");
    if (f.ok() && is_default && !s.seeks.empty())
      f.error(cs[i]["seeks"], f.child("seeks"),
              "a default codelet seeks nothing: it takes the most active node of the CSM");
    // Learning credits the winning codelet by name, and logs and traces name it: one name, one
    // codelet (a name left out is made from the kind and the first sought node).
    if (f.ok())
      for (const auto& other : specs_)
        if (other.name == s.name) {
          const bool named = cs[i]["name"].IsDefined();
          f.error(named ? cs[i]["name"] : cs[i], named ? f.child("name") : "codelets[" + std::to_string(i) + "]",
                  "duplicate codelet name '" + s.name + "'" + (named ? "" : " (the name made for it): give it a name"));
          break;
        }
    specs_.push_back(std::move(s));
  }
  learning_ = BaseLevelLearning::read(p, "learning", diag);
  base_.clear();
  for (const auto& s : specs_) base_.push_back(s.base_level);
}

void AttentionModule::start() {
  codelets_.clear();
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    const Spec& s = specs_[i];
    auto c = std::make_unique<AttentionCodelet>(*this, s.name, s.seeks, s.period, s.refractory);
    c->set_base_level_activation(base_[i]);
    c->kind = s.kind;
    c->depth = s.depth;
    c->attention_threshold = s.attention_threshold;
    codelets_.push_back(static_cast<AttentionCodelet*>(ctx().spawn(std::move(c))));
  }
}

void AttentionModule::decay(std::int64_t ticks) {
  if (!learning_.enabled()) return;
  for (std::size_t i = 0; i < base_.size(); ++i) {
    base_[i] = learning_.decay(base_[i], ticks);
    if (i < codelets_.size()) codelets_[i]->set_base_level_activation(base_[i]);
  }
}

void AttentionModule::receive_broadcast(const Coalition& winner) {
  if (!learning_.enabled()) return;
  for (std::size_t i = 0; i < codelets_.size(); ++i) {
    AttentionCodelet& c = *codelets_[i];
    if (c.name() != winner.codelet) continue;
    const double before = base_[i];
    base_[i] = learning_.reinforce(before);
    c.set_base_level_activation(base_[i]);
    c.count_win();
    ctx().log().debug("codelet {} won the broadcast: base level {:.4f} → {:.4f}", c.name(), before, base_[i]);
    ctx().emit("codelet_learning", [&](Json& d) {
      d["codelet"] = c.name();
      d["before"] = before;
      d["base_level"] = base_[i];
    });
  }
}

double AttentionModule::try_form(const AttentionCodelet& c) {
  const NodeStructure& csm = workspace_->current_situational_model();
  Coalition co;
  if (c.kind == CodeletKind::Basic) {
    for (const auto& label : c.seeks()) {
      const Node* n = csm.find(label);
      if (n == nullptr) return -1.0;
      co.content.add_node(n->label, n->act.activation()).incentive_salience = n->incentive_salience;
    }
  } else {
    std::vector<std::string> origins;
    if (c.kind == CodeletKind::Neighbourhood) {
      for (const auto& label : c.seeks())
        if (!csm.contains(label)) return -1.0;
      origins = c.seeks();
    } else {
      // The most active node at or above the threshold; the first in the CSM's order on a tie.
      const Node* best = nullptr;
      for (const auto& n : csm.nodes())
        if (n.act.activation() >= c.attention_threshold && (best == nullptr || n.act.activation() > best->act.activation()))
          best = &n;
      if (best == nullptr) return -1.0;
      origins.push_back(best->label);
    }
    const NodeStructure sub = csm.neighbourhood(origins, c.depth, c.attention_threshold);
    for (const auto& n : sub.nodes()) co.content.add_node(n.label, n.act.activation()).incentive_salience = n.incentive_salience;
    for (const auto& l : sub.links()) co.content.add_link(l.source, l.sink, l.category, l.act.activation(), l.weight);
  }
  co.activation = c.base_level_activation() * co.content.mean_salience();
  if (co.activation < min_activation_ || co.activation <= 0.0) return -1.0;
  co.codelet = c.name();
  co.formed_tick = ctx().tick();
  if (ctx().log().enabled(spdlog::level::debug))
    ctx().log().debug("coalition formed by {}: {} (activation {:.4f})", c.name(), co.content.summary(), co.activation);
  ctx().emit("coalition", [&](Json& d) {
    d["codelet"] = co.codelet;
    d["activation"] = co.activation;
    for (const auto& n : co.content.nodes()) d["content"][n.label] = n.act.activation();
    // Links only for the codelet kinds that take them, so a basic coalition's event is as before.
    if (!co.content.links().empty())
      for (const auto& l : co.content.links())
        d["links"].push_back(Json{{"source", l.source}, {"sink", l.sink}, {"category", l.category}});
  });
  const double a = co.activation;
  gw_->add_coalition(std::move(co));
  return a;
}

std::string AttentionModule::summary() const {
  std::ostringstream os;
  os << codelets_.size() << " attention codelets:";
  for (const auto* c : codelets_) {
    os << " " << c->name() << " (";
    if (c->kind == CodeletKind::Default) {
      os << "default: most active ≥ " << c->attention_threshold << ", depth " << c->depth;
    } else {
      os << "seeks";
      for (const auto& s : c->seeks()) os << " " << s;
      if (c->kind == CodeletKind::Neighbourhood) os << ", neighbourhood depth " << c->depth;
    }
    os << "; base " << c->base_level_activation() << ", formed " << c->formed();
    if (learning_.enabled()) os << ", won " << c->won();
    os << ")";
  }
  if (learning_.enabled()) os << "; learning: " << learning_.describe();
  return os.str();
}

}  // namespace lida

LIDA_PLUGIN(attention, registry) {
  registry.add_module(lida::AttentionModule::manifest(), [] { return std::make_unique<lida::AttentionModule>(); });
}
