#include "lida/pam.hpp"

#include <algorithm>
#include <deque>
#include <set>
#include <sstream>

#include <lida/fields.hpp>
#include <lida/messages.hpp>
#include <lida/plugin.hpp>

namespace lida {

bool DetectorCondition::holds(double x) const {
  if (kind == Kind::Range) return (!min || x >= *min) && (!max || x < *max);
  if (kind == Kind::Category) return x == value;
  if (op == "<") return x < value;
  if (op == "<=") return x <= value;
  if (op == ">") return x > value;
  if (op == ">=") return x >= value;
  if (op == "==") return x == value;
  return x != value;
}

Manifest PerceptualAssociativeMemory::manifest() {
  return ManifestBuilder("lida.pam", TypeKind::Module,
                         "Perceptual associative memory: feature detectors excite nodes, activation passes along "
                         "links, nodes above the percept threshold go to the workspace.")
      .param_yaml("nodes", true, "list of {label, base_level = 0, incentive_salience = 0}")
      .param_yaml("links", false, "list of {source, sink, category = lateral, weight = 1}")
      .param_yaml("detectors", false,
                  "list of {name, node, excitation = 1} with one condition {channel, index, op (< <= > >= == !=) "
                  "and value | min and/or max (min <= x < max) | is (a category)} or `when`: a list of such "
                  "conditions, all of which must hold: excite `node` by `excitation` while they hold")
      .param_double("percept_threshold", 0.5, 0.0, 1.0, "total activation at which a node is perceived")
      .param_double("decay_rate", 0.05, 0.0, 1.0, "linear decay of node activation per tick")
      .param_double("propagation", 0.5, 0.0, 1.0, "share of a source's activation × link weight passed to the sink")
      .param_int("detector_ticks_per_run", 5, 1, 1000000, "period of the feature detectors", "ticks")
      .param_int("percept_ticks_per_run", 5, 1, 1000000, "period of activation passing and percept output", "ticks")
      .param_choice("propagation_mode", std::string("passing"), {"passing", "lida"},
                    "passing: every percept period each link passes `propagation` of its source; lida: each "
                    "detector excitation spreads up (upscale) and down (downscale) the node graph, as Java LIDA")
      .param_double("upscale", 0.9, 0.0, 1.0,
                    "lida mode: share of a node's total activation sent to each parent (the sink of a link "
                    "from it), times the link weight (Java pam.upscale)")
      .param_double("downscale", 0.5, 0.0, 1.0,
                    "lida mode: share of a node's total activation sent to each child (the source of a link "
                    "to it), times the link weight (Java pam.downscale)")
      .param_double("selectivity", 0.5, 0.0, 1.0,
                    "lida mode: the percept threshold: a node goes to the percept while its total activation is "
                    "above it (Java pam.Selectivity); percept_threshold is not used in lida mode")
      .param_double("propagation_threshold", 0.05, 0.0, 1.0,
                    "lida mode: total activation a node needs to spread (Java pam.propagateActivationThreshold)")
      .param_yaml("learning", false, BaseLevelLearning::kDescription)
      .connection("sensory_memory", SensoryMemory::kInterface, true, false, "what the feature detectors read")
      .connection("percept_listeners", PerceptListener::kInterface, true, true, "who receives percepts (the workspace)")
      .provides("lida.pam")
      .provides(BroadcastListener::kInterface)
      .build();
}

void PerceptualAssociativeMemory::configure(const Params& p, Diagnostics& diag) {
  threshold_ = p.get_double("percept_threshold");
  passing_ = p.get_double("propagation");
  detect_period_ = p.get_int("detector_ticks_per_run");
  percept_period_ = p.get_int("percept_ticks_per_run");
  mode_ = p.get_string("propagation_mode") == "lida" ? Mode::Lida : Mode::Passing;
  upscale_ = p.get_double("upscale");
  downscale_ = p.get_double("downscale");
  selectivity_ = p.get_double("selectivity");
  propagation_threshold_ = p.get_double("propagation_threshold");
  learning_ = BaseLevelLearning::read(p, "learning", diag);
  senses_ = ctx().connection<SensoryMemory>("sensory_memory");
  listeners_ = ctx().connections<PerceptListener>("percept_listeners");
  const auto decay = linear_decay(p.get_double("decay_rate"));

  if (expect_list(p, "nodes", diag, false)) {
    YAML::Node nodes = p.get_yaml("nodes");
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      Fields f(p, nodes[i], "nodes[" + std::to_string(i) + "]", diag);
      const std::string label = f.string("label");
      const double base = f.number("base_level", 0.0, 0.0, 1.0);
      const double salience = f.number("incentive_salience", 0.0, -1.0, 1.0);
      f.finish();
      if (!f.ok() || label.empty()) continue;
      if (initial_.contains(label)) {
        f.error(nodes[i]["label"], f.child("label"), "duplicate node '" + label + "'");
        continue;
      }
      Node& n = initial_.add_node(label, 0.0);
      n.act.set_base_level(base);
      n.act.set_decay(decay);
      n.incentive_salience = salience;
    }
  }
  if (expect_list(p, "links", diag)) {
    YAML::Node links = p.get_yaml("links");
    for (std::size_t i = 0; i < links.size(); ++i) {
      Fields f(p, links[i], "links[" + std::to_string(i) + "]", diag);
      const std::string src = f.string("source");
      const std::string dst = f.string("sink");
      const std::string cat = f.string("category", std::string("lateral"));
      const double w = f.number("weight", 1.0, 0.0, 1.0);
      f.finish();
      if (!f.ok()) continue;
      // Both ends are checked (each wrong one is reported), so no short-circuit here.
      const bool good_source = check_node(f, links[i]["source"], "source", src);
      const bool good_sink = check_node(f, links[i]["sink"], "sink", dst);
      if (good_source && good_sink && !src.empty() && !dst.empty()) {
        Link& l = initial_.add_link(src, dst, cat, 0.0, w);
        // In lida mode a link's activation (what the last wave sent along it) decays like the
        // nodes'; the passing mode never sets a link's activation.
        if (mode_ == Mode::Lida) l.act.set_decay(decay);
      }
    }
  }
  if (expect_list(p, "detectors", diag)) {
    YAML::Node dets = p.get_yaml("detectors");
    for (std::size_t i = 0; i < dets.size(); ++i)
      read_detector(p, dets[i], "detectors[" + std::to_string(i) + "]", diag);
  }
  graph_ = initial_;
}

bool PerceptualAssociativeMemory::check_node(Fields& f, const YAML::Node& at, const std::string& key,
                                             const std::string& label) const {
  if (label.empty() || initial_.contains(label)) return true;
  std::vector<std::string> labels;
  for (const auto& n : initial_.nodes()) labels.push_back(n.label);
  std::string msg = "'" + label + "' is not a node of this PAM";
  const std::string hint = did_you_mean(label, labels);
  if (!hint.empty()) msg += " (" + hint + ")";
  f.error(at, f.child(key), msg);
  return false;
}

namespace {
const char* const kConditionKeys[] = {"channel", "index", "op", "value", "min", "max", "is"};

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}
}  // namespace

void PerceptualAssociativeMemory::read_detector(const Params& p, const YAML::Node& at, const std::string& path,
                                                Diagnostics& diag) {
  Fields f(p, at, path, diag);
  FeatureDetector d;
  d.node = f.string("node");
  d.name = f.string("name", "detect-" + d.node);
  d.excitation = f.number("excitation", 1.0, -1.0, 1.0);
  // Where each condition came from, for the checks against the channels below.
  std::vector<std::pair<YAML::Node, std::string>> where;
  bool parsed = true;
  if (f.has("when")) {
    for (const char* k : kConditionKeys)
      if (f.has(k)) {
        f.error(at[k], f.child(k),
                std::string("a detector with `when` takes its conditions from that list: move '") + k +
                    "' into one of them");
        return;
      }
    const YAML::Node when = f.node("when");
    if (!when.IsSequence() || when.size() == 0) {
      f.error(when, f.child("when"), "expected a non-empty list of conditions {channel, index, op, value, min, max, is}");
      return;
    }
    for (std::size_t k = 0; k < when.size(); ++k) {
      const std::string cpath = f.child("when[" + std::to_string(k) + "]");
      Fields c(p, when[k], cpath, diag);
      DetectorCondition cond;
      const bool good = read_condition(c, when[k], cpath, cond);
      c.finish();
      if (good && c.ok()) {
        d.when.push_back(cond);
        where.emplace_back(when[k], cpath);
      } else {
        parsed = false;
      }
    }
  } else {
    DetectorCondition cond;
    if (read_condition(f, at, path, cond)) {
      d.when.push_back(cond);
      where.emplace_back(at, path);
    } else {
      parsed = false;
    }
  }
  f.finish();
  if (!f.ok() || !parsed) return;
  bool good = check_node(f, at["node"], "node", d.node);
  for (std::size_t k = 0; k < d.when.size(); ++k)
    if (!resolve_condition(f, where[k].first, where[k].second, d.when[k])) good = false;
  if (good) detectors_.push_back(d);
}

// Reads one condition's keys (no checks against the channels yet).
bool PerceptualAssociativeMemory::read_condition(Fields& f, const YAML::Node& at, const std::string& path,
                                                 DetectorCondition& c) {
  c.channel = f.string("channel");
  if (f.has("index")) c.index = f.integer("index", std::nullopt, 0, 1000000);
  const bool compare = f.has("op") || f.has("value");
  const bool range = f.has("min") || f.has("max");
  const bool category = f.has("is");
  if (int(compare) + int(range) + int(category) > 1) {
    for (const char* k : {"op", "value", "min", "max", "is"}) (void)f.node(k);  // known keys, not unknown ones
    f.error(at, path, "a condition has one test: op and value, min and/or max, or is; not several");
    return false;
  }
  if (range) {
    c.kind = DetectorCondition::Kind::Range;
    if (f.has("min")) c.min = f.number("min", std::nullopt, -1e300, 1e300);
    if (f.has("max")) c.max = f.number("max", std::nullopt, -1e300, 1e300);
    if (c.min && c.max && !(*c.min < *c.max)) {
      f.error(at["max"], f.child("max"), "the range is empty: max must be above min (min <= x < max)");
      return false;
    }
  } else if (category) {
    c.kind = DetectorCondition::Kind::Category;
    c.category = f.string("is");
  } else {
    // The classic form; with none of the forms given, op and value are reported missing.
    c.kind = DetectorCondition::Kind::Compare;
    c.op = f.string("op");
    c.value = f.number("value", std::nullopt, -1e300, 1e300);
  }
  return f.ok() && !c.channel.empty();
}

// Checks a read condition against the operators and the sensory memory's channels; resolves
// its channel index, a family member's name and a category's index.
bool PerceptualAssociativeMemory::resolve_condition(Fields& f, const YAML::Node& at, const std::string& path,
                                                    DetectorCondition& c) {
  bool good = true;
  static const std::vector<std::string> ops{"<", "<=", ">", ">=", "==", "!="};
  if (c.kind == DetectorCondition::Kind::Compare && std::find(ops.begin(), ops.end(), c.op) == ops.end()) {
    f.error(at["op"], path + ".op", "expected one of < <= > >= == !=, got \"" + c.op + "\"");
    good = false;  // the channel is checked all the same
  }
  if (senses_ == nullptr) return good;
  const std::string family = c.channel;
  if (c.index) {
    // A channel family: channels named NAME[0], NAME[1], … NAME[n-1].
    std::size_t n = 0;
    for (;; ++n) {
      try {
        (void)senses_->channel_index(family + "[" + std::to_string(n) + "]");
      } catch (const ConfigError&) {
        break;
      }
    }
    if (n == 0) {
      f.error(at["channel"], path + ".channel",
              "'" + family + "' is not an indexed channel family (there is no channel '" + family + "[0]')");
      return false;
    }
    if (static_cast<std::size_t>(*c.index) >= n) {
      f.error(at["index"], path + ".index",
              "index " + std::to_string(*c.index) + " is out of range: channel family '" + family + "' has " +
                  family + "[0] to " + family + "[" + std::to_string(n - 1) + "]");
      return false;
    }
    c.channel = family + "[" + std::to_string(*c.index) + "]";
  }
  try {
    c.channel_index = senses_->channel_index(c.channel);
  } catch (const ConfigError& e) {
    f.error(at["channel"], path + ".channel", e.what());
    return false;
  }
  if (c.kind == DetectorCondition::Kind::Category) {
    std::vector<std::string> categories;
    if (const Environment* env = ctx().environment())
      for (const auto& ch : env->sensors())
        if (ch.name == c.channel) categories = ch.categories;
    if (categories.empty()) {
      f.error(at["is"], path + ".is",
              "channel '" + c.channel + "' is numeric (it has no categories): test it with op and value, or min/max");
      return false;
    }
    const auto it = std::find(categories.begin(), categories.end(), c.category);
    if (it == categories.end()) {
      const std::string hint = did_you_mean(c.category, categories);
      f.error(at["is"], path + ".is",
              "'" + c.category + "' is not a category of channel '" + c.channel + "' (" +
                  (hint.empty() ? "" : hint + "; ") + "its categories: " + join(categories) + ")");
      return false;
    }
    c.value = static_cast<double>(it - categories.begin());
  }
  return good;
}

namespace {
template <void (PerceptualAssociativeMemory::*Fn)()>
class PamTask final : public Task {
 public:
  PamTask(PerceptualAssociativeMemory& m, std::int64_t period, int phase) : Task(period, phase), m_(m) {}
  void run(std::int64_t) override { (m_.*Fn)(); }

 private:
  PerceptualAssociativeMemory& m_;
};
}  // namespace

void PerceptualAssociativeMemory::start() {
  ctx().spawn(std::make_unique<PamTask<&PerceptualAssociativeMemory::detect>>(*this, detect_period_, phase::kPerceive));
  ctx().spawn(std::make_unique<PamTask<&PerceptualAssociativeMemory::propagate>>(*this, percept_period_, phase::kPerceive + 1));
}

void PerceptualAssociativeMemory::reset() {
  // Activations start afresh each trial; learned base levels are long-term and stay.
  NodeStructure fresh = initial_;
  if (learning_.enabled())
    for (auto& n : fresh.nodes()) n.act.set_base_level(graph_.find(n.label)->act.base_level());
  graph_ = std::move(fresh);
}

void PerceptualAssociativeMemory::decay(std::int64_t ticks) {
  for (auto& n : graph_.nodes()) n.act.decay(ticks);
  if (mode_ == Mode::Lida)
    for (auto& l : graph_.links()) l.act.decay(ticks);
  if (learning_.enabled())
    for (auto& n : graph_.nodes()) n.act.set_base_level(learning_.decay(n.act.base_level(), ticks));
}

void PerceptualAssociativeMemory::detect() {
  const SensoryFrame& frame = senses_->latest();
  if (!frame.valid()) return;
  for (const auto& d : detectors_) {
    bool all = true;
    for (const auto& c : d.when) all = all && c.holds(frame.values[c.channel_index]);
    if (!all) continue;
    Node* n = graph_.find(d.node);
    n->act.excite(d.excitation);
    ctx().log().trace("detector {} excites {} to {:.3f}", d.name, d.node, n->act.activation());
    if (mode_ == Mode::Lida) wave(d.node);
  }
}

// Java LIDA's propagation, in one synchronous pass: a node reached by the wave (the excited
// one first) whose total activation is at least the propagation threshold sends
// upscale × total × weight to each parent (the sink of each link from it), then
// downscale × total × weight to each child (the source of each link to it), in the order of
// the links; the nodes it excited spread in turn, in the order they were reached. Each node
// is reached once per wave, which keeps cycles finite.
void PerceptualAssociativeMemory::wave(const std::string& start) {
  std::set<std::string> reached{start};
  std::deque<std::string> queue{start};
  while (!queue.empty()) {
    const std::string label = queue.front();
    queue.pop_front();
    const double total = graph_.find(label)->act.total();
    if (total < propagation_threshold_) continue;
    for (const bool up : {true, false}) {
      for (auto& l : graph_.links()) {
        const std::string& from = up ? l.source : l.sink;
        const std::string& to = up ? l.sink : l.source;
        if (from != label || reached.contains(to)) continue;
        const double amount = (up ? upscale_ : downscale_) * total;
        l.act.excite(amount);
        Node* n = graph_.find(to);
        n->act.excite(amount * l.weight);
        ctx().log().trace("{} sends {:.3f} {} to {}, now {:.3f}", label, amount * l.weight, up ? "up" : "down", to,
                          n->act.activation());
        reached.insert(to);
        queue.push_back(to);
      }
    }
  }
}

void PerceptualAssociativeMemory::propagate() {
  NodeStructure percept;
  if (mode_ == Mode::Lida) {
    // Percept: every node whose total activation is above the selectivity, and the links
    // between two such nodes.
    for (const auto& n : graph_.nodes())
      if (n.act.total() > selectivity_) {
        Node& c = percept.add_node(n.label, n.act.total());
        c.incentive_salience = n.incentive_salience;
      }
    for (const auto& l : graph_.links())
      if (percept.contains(l.source) && percept.contains(l.sink))
        percept.add_link(l.source, l.sink, l.category, l.act.total(), l.weight);
  } else {
    // Activation passing uses the activations from before this pass, so the result does not
    // depend on the order of the links.
    std::vector<double> before;
    before.reserve(graph_.size());
    for (const auto& n : graph_.nodes()) before.push_back(n.act.activation());
    for (const auto& l : graph_.links()) {
      std::size_t si = 0;
      while (graph_.nodes()[si].label != l.source) ++si;
      if (before[si] > 0.0) graph_.find(l.sink)->act.excite(before[si] * l.weight * passing_);
    }
    for (const auto& n : graph_.nodes())
      if (n.act.total() >= threshold_) {
        Node& c = percept.add_node(n.label, n.act.total());
        c.incentive_salience = n.incentive_salience;
      }
  }
  if (percept.empty()) return;
  if (ctx().log().enabled(spdlog::level::debug)) ctx().log().debug("percept: {}", percept.summary());
  ctx().emit("percept", [&](Json& d) {
    for (const auto& n : percept.nodes()) d["nodes"][n.label] = n.act.activation();
    for (const auto& l : percept.links())
      d["links"].push_back(
          {{"source", l.source}, {"sink", l.sink}, {"category", l.category}, {"activation", l.act.activation()}});
  });
  for (PerceptListener* l : listeners_) l->receive_percept(percept);
}

void PerceptualAssociativeMemory::receive_broadcast(const Coalition& winner) {
  if (!learning_.enabled()) return;
  std::vector<const Node*> learned;
  for (const auto& c : winner.content.nodes()) {
    Node* n = graph_.find(c.label);
    if (n == nullptr) continue;
    n->act.set_base_level(learning_.reinforce(n->act.base_level()));
    learned.push_back(n);
  }
  if (learned.empty()) return;
  ctx().emit("pam_learning", [&](Json& d) {
    for (const Node* n : learned) d["nodes"][n->label] = n->act.base_level();
  });
}

std::string PerceptualAssociativeMemory::summary() const {
  std::ostringstream os;
  os << graph_.size() << " nodes, " << graph_.links().size() << " links, " << detectors_.size()
     << " detectors; activations: " << graph_.summary();
  if (mode_ == Mode::Lida || learning_.enabled()) {
    os.precision(3);
    os << "; base levels:";
    for (std::size_t i = 0; i < graph_.size(); ++i)
      os << (i ? ", " : " ") << graph_.nodes()[i].label << "=" << graph_.nodes()[i].act.base_level();
    if (learning_.enabled()) os << " (learning: " << learning_.describe() << ")";
  }
  return os.str();
}

}  // namespace lida

LIDA_PLUGIN(pam, registry) {
  registry.add_module(lida::PerceptualAssociativeMemory::manifest(),
                      [] { return std::make_unique<lida::PerceptualAssociativeMemory>(); });
}
