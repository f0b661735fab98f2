#include "lida/procedural_memory.hpp"

#include <sstream>

#include <lida/fields.hpp>
#include <lida/plugin.hpp>

namespace lida {

Manifest ProceduralMemoryModule::manifest() {
  return ManifestBuilder("lida.procedural_memory", TypeKind::Module,
                         "Schemes (context, action, result) instantiated as behaviours by matching broadcasts.")
      .param_yaml("schemes", true,
                  "list of {name, context: [labels], absent: [labels] = [], action, result: [labels] = [], "
                  "adding: [labels] = [], deleting: [labels] = [], base_level = 0.5, arguments: {name: number} = {}}")
      .param_double("instantiation_threshold", 0.1, 0.0, 1.0, "behaviours weaker than this are not sent on")
      .param_yaml("learning", false,
                  std::string(BaseLevelLearning::kDescription) +
                      "; reinforces a selected scheme's base level when its result is broadcast within the "
                      "learning window (connect this module as a listener of action selection)")
      .param_int("learning_window", 50, 1, 1000000000,
                 "ticks after a selection within which a broadcast of the scheme's result reinforces it", "ticks")
      .param_double("weakening", 0.0, 0.0, 1.0,
                    "when the window passes without the result: base level excited by −weakening × reinforcement "
                    "(0: unchanged)")
      .connection("action_selection", BehaviourListener::kInterface, true, true, "who receives behaviours")
      .provides("lida.procedural_memory")
      .provides(BroadcastListener::kInterface)
      .provides(ActionListener::kInterface)
      .build();
}

void ProceduralMemoryModule::configure(const Params& p, Diagnostics& diag) {
  threshold_ = p.get_double("instantiation_threshold");
  listeners_ = ctx().connections<BehaviourListener>("action_selection");
  if (!expect_list(p, "schemes", diag, false)) return;
  YAML::Node ss = p.get_yaml("schemes");
  for (std::size_t i = 0; i < ss.size(); ++i) {
    Fields f(p, ss[i], "schemes[" + std::to_string(i) + "]", diag);
    Scheme s;
    s.name = f.string("name");
    s.context = f.strings("context");
    s.absent = f.strings("absent", std::vector<std::string>{});
    s.action = f.string("action");
    s.result = f.strings("result", std::vector<std::string>{});
    s.adding = f.strings("adding", std::vector<std::string>{});
    s.deleting = f.strings("deleting", std::vector<std::string>{});
    s.base_level = f.number("base_level", 0.5, 0.0, 1.0);
    YAML::Node args = f.node("arguments");
    f.finish();
    if (args.IsDefined() && !args.IsNull()) {
      if (!args.IsMap()) {
        f.error(args, f.child("arguments"), "expected a map of name to number");
      } else {
        for (auto it = args.begin(); it != args.end(); ++it) {
          char* end = nullptr;
          const std::string& v = it->second.IsScalar() ? it->second.Scalar() : std::string();
          const double d = std::strtod(v.c_str(), &end);
          if (v.empty() || end != v.c_str() + v.size())
            f.error(it->second, f.child("arguments") + "." + it->first.Scalar(), "expected a number, got \"" + v + "\"");
          else
            s.arguments[it->first.Scalar()] = d;
        }
      }
    }
    if (f.ok() && s.context.empty())
      f.error(ss[i]["context"], f.child("context"), "a scheme needs at least one context node");
    for (const auto& other : schemes_)
      if (f.ok() && other.name == s.name) f.error(ss[i]["name"], f.child("name"), "duplicate scheme '" + s.name + "'");
    for (const auto& d : s.deleting)
      for (const auto& a : s.adding)
        if (f.ok() && a == d)
          f.error(ss[i]["deleting"], f.child("deleting"), "'" + d + "' is in both the adding and the deleting list");
    schemes_.push_back(std::move(s));
  }
  learning_ = BaseLevelLearning::read(p, "learning", diag);
  window_ = p.get_int("learning_window");
  weakening_ = p.get_double("weakening");
  if (weakening_ > 0.0 && !learning_.enabled())
    diag.add(p.error("weakening", "needs a learning map (the weakening is a share of its reinforcement)"));
}

void ProceduralMemoryModule::reset() {
  next_id_ = 1;
  instantiated_ = 0;
  pending_.clear();  // short-term; the learned base levels are kept
}

void ProceduralMemoryModule::learn(std::size_t i, std::int64_t selected, const char* outcome, double scale) {
  Scheme& s = schemes_[i];
  const double before = s.base_level;
  if (scale != 0.0) s.base_level = learning_.reinforce(before, scale);
  ctx().log().debug("scheme {} {}: base level {:.4f} → {:.4f}", s.name, outcome, before, s.base_level);
  ctx().emit("scheme_learning", [&](Json& d) {
    d["scheme"] = s.name;
    d["outcome"] = outcome;
    d["selected_tick"] = selected;
    d["before"] = before;
    d["base_level"] = s.base_level;
  });
}

void ProceduralMemoryModule::decay(std::int64_t ticks) {
  if (!learning_.enabled()) return;
  for (auto& s : schemes_) s.base_level = learning_.decay(s.base_level, ticks);
  if (pending_.empty()) return;
  const std::int64_t now = ctx().tick();
  std::vector<std::pair<std::size_t, std::int64_t>> open;
  for (const auto& [i, selected] : pending_) {
    if (now - selected <= window_)
      open.emplace_back(i, selected);
    else if (weakening_ > 0.0)
      learn(i, selected, "weakened", -weakening_);
    else
      learn(i, selected, "expired", 0.0);
  }
  pending_ = std::move(open);
}

void ProceduralMemoryModule::receive_action(const Behaviour& selected) {
  if (!learning_.enabled()) return;
  for (std::size_t i = 0; i < schemes_.size(); ++i) {
    if (schemes_[i].name != selected.scheme || !schemes_[i].learnable()) continue;
    // A new selection of a scheme still waiting restarts its window.
    std::erase_if(pending_, [&](const auto& p) { return p.first == i; });
    pending_.emplace_back(i, ctx().tick());
  }
}

double ProceduralMemoryModule::match(const Scheme& s, const NodeStructure& content) {
  double sum = 0.0;
  for (const auto& c : s.context) {
    const Node* n = content.find(c);
    if (n == nullptr) return -1.0;
    sum += n->act.activation();
  }
  for (const auto& a : s.absent)
    if (content.contains(a)) return -1.0;
  return s.base_level * sum / static_cast<double>(s.context.size());
}

void ProceduralMemoryModule::receive_broadcast(const Coalition& winner) {
  // Learning first, so that the behaviours this broadcast instantiates use the new base levels.
  if (!pending_.empty()) {
    const std::int64_t now = ctx().tick();
    std::vector<std::pair<std::size_t, std::int64_t>> open;
    for (const auto& [i, selected] : pending_) {
      const Scheme& s = schemes_[i];
      bool result = now > selected && now - selected <= window_;
      for (const auto& e : s.expected()) result = result && winner.content.contains(e);
      for (const auto& d : s.deleting) result = result && !winner.content.contains(d);
      if (result)
        learn(i, selected, "reinforced", 1.0);
      else
        open.emplace_back(i, selected);
    }
    pending_ = std::move(open);
  }
  for (const auto& s : schemes_) {
    const double a = match(s, winner.content);
    if (a < threshold_) continue;
    Behaviour b;
    b.scheme = s.name;
    b.action = s.action;
    b.context = s.context;
    b.result = s.result;
    b.adding = s.adding;
    b.deleting = s.deleting;
    b.arguments = s.arguments;
    b.activation = a;
    b.instantiated_tick = ctx().tick();
    b.id = next_id_++;
    ++instantiated_;
    ctx().log().debug("behaviour instantiated: scheme {} → action {} (activation {:.4f})", s.name, s.action, a);
    ctx().emit("behaviour_instantiated", [&](Json& d) {
      d["scheme"] = s.name;
      d["action"] = s.action;
      d["activation"] = a;
    });
    for (BehaviourListener* l : listeners_) l->receive_behaviour(b);
  }
}

std::string ProceduralMemoryModule::summary() const {
  std::ostringstream os;
  os << schemes_.size() << " schemes, " << instantiated_ << " behaviours instantiated:";
  for (const auto& s : schemes_) {
    os << " [" << s.name << ":";
    for (const auto& c : s.context) os << " " << c;
    for (const auto& a : s.absent) os << " !" << a;
    os << " → " << s.action;
    for (const auto& a : s.adding) os << " +" << a;
    for (const auto& d : s.deleting) os << " -" << d;
    if (learning_.enabled()) os << "; base " << s.base_level;
    os << "]";
  }
  if (learning_.enabled())
    os << "; learning: " << learning_.describe() << ", window " << window_ << " ticks, " << pending_.size()
       << " waiting for their result";
  return os.str();
}

}  // namespace lida

LIDA_PLUGIN(procedural_memory, registry) {
  registry.add_module(lida::ProceduralMemoryModule::manifest(),
                      [] { return std::make_unique<lida::ProceduralMemoryModule>(); });
}
