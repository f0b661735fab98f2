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

Manifest AttentionModule::manifest() {
  return ManifestBuilder("lida.attention", TypeKind::Module,
                         "Attention codelets: each seeks nodes in the CSM and brings them to the global workspace "
                         "as a coalition.")
      .param_yaml("codelets", true,
                  "list of {name, seeks: [labels], base_level = 0.5, ticks_per_run = 5, refractory = 50}")
      .param_double("min_activation", 0.0, 0.0, 1.0, "coalitions weaker than this are not formed")
      .connection("workspace", Workspace::kInterface, true, false, "whose current situational model is searched")
      .connection("global_workspace", GlobalWorkspace::kInterface, true, false, "where coalitions go")
      .provides("lida.attention")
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
    s.seeks = f.strings("seeks");
    s.name = f.string("name", "attend-" + (s.seeks.empty() ? std::string("?") : s.seeks.front()));
    s.base_level = f.number("base_level", 0.5, 0.0, 1.0);
    s.period = f.integer("ticks_per_run", 5, 1, 1000000);
    s.refractory = f.integer("refractory", 50, 1, 1000000);
    f.finish();
    if (f.ok() && s.seeks.empty()) f.error(cs[i]["seeks"], f.child("seeks"), "an attention codelet must seek at least one node");
    specs_.push_back(std::move(s));
  }
}

void AttentionModule::start() {
  codelets_.clear();
  for (const auto& s : specs_) {
    auto c = std::make_unique<AttentionCodelet>(*this, s.name, s.seeks, s.period, s.refractory);
    c->set_base_level_activation(s.base_level);
    codelets_.push_back(static_cast<AttentionCodelet*>(ctx().spawn(std::move(c))));
  }
}

double AttentionModule::try_form(const AttentionCodelet& c) {
  const NodeStructure& csm = workspace_->current_situational_model();
  Coalition co;
  for (const auto& label : c.seeks()) {
    const Node* n = csm.find(label);
    if (n == nullptr) return -1.0;
    co.content.add_node(n->label, n->act.activation()).incentive_salience = n->incentive_salience;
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
  });
  const double a = co.activation;
  gw_->add_coalition(std::move(co));
  return a;
}

std::string AttentionModule::summary() const {
  std::ostringstream os;
  os << codelets_.size() << " attention codelets:";
  for (const auto* c : codelets_) {
    os << " " << c->name() << " (seeks";
    for (const auto& s : c->seeks()) os << " " << s;
    os << "; base " << c->base_level_activation() << ", formed " << c->formed() << ")";
  }
  return os.str();
}

}  // namespace lida

LIDA_PLUGIN(attention, registry) {
  registry.add_module(lida::AttentionModule::manifest(), [] { return std::make_unique<lida::AttentionModule>(); });
}
