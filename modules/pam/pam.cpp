#include "lida/pam.hpp"

#include <sstream>

#include <lida/fields.hpp>
#include <lida/messages.hpp>
#include <lida/plugin.hpp>

namespace lida {

bool FeatureDetector::holds(double x) const {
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
                  "list of {name, node, channel, op (< <= > >= == !=), value, excitation = 1}: excite `node` by "
                  "`excitation` while `channel op value`")
      .param_double("percept_threshold", 0.5, 0.0, 1.0, "total activation at which a node is perceived")
      .param_double("decay_rate", 0.05, 0.0, 1.0, "linear decay of node activation per tick")
      .param_double("propagation", 0.5, 0.0, 1.0, "share of a source's activation × link weight passed to the sink")
      .param_int("detector_ticks_per_run", 5, 1, 1000000, "period of the feature detectors", "ticks")
      .param_int("percept_ticks_per_run", 5, 1, 1000000, "period of activation passing and percept output", "ticks")
      .connection("sensory_memory", SensoryMemory::kInterface, true, false, "what the feature detectors read")
      .connection("percept_listeners", PerceptListener::kInterface, true, true, "who receives percepts (the workspace)")
      .provides("lida.pam")
      .build();
}

void PerceptualAssociativeMemory::configure(const Params& p, Diagnostics& diag) {
  threshold_ = p.get_double("percept_threshold");
  passing_ = p.get_double("propagation");
  detect_period_ = p.get_int("detector_ticks_per_run");
  percept_period_ = p.get_int("percept_ticks_per_run");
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
  std::vector<std::string> labels;
  for (const auto& n : initial_.nodes()) labels.push_back(n.label);
  auto check_node = [&](Fields& f, YAML::Node at, const std::string& key, const std::string& label) {
    if (label.empty() || initial_.contains(label)) return true;
    std::string msg = "'" + label + "' is not a node of this PAM";
    const std::string hint = did_you_mean(label, labels);
    if (!hint.empty()) msg += " (" + hint + ")";
    f.error(at, f.child(key), msg);
    return false;
  };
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
      const bool good = check_node(f, links[i]["source"], "source", src) & check_node(f, links[i]["sink"], "sink", dst);
      if (good && !src.empty() && !dst.empty()) initial_.add_link(src, dst, cat, 0.0, w);
    }
  }
  if (expect_list(p, "detectors", diag)) {
    YAML::Node dets = p.get_yaml("detectors");
    for (std::size_t i = 0; i < dets.size(); ++i) {
      Fields f(p, dets[i], "detectors[" + std::to_string(i) + "]", diag);
      FeatureDetector d;
      d.node = f.string("node");
      d.name = f.string("name", "detect-" + d.node);
      d.channel = f.string("channel");
      d.op = f.string("op");
      d.value = f.number("value", std::nullopt, -1e300, 1e300);
      d.excitation = f.number("excitation", 1.0, -1.0, 1.0);
      f.finish();
      if (!f.ok()) continue;
      check_node(f, dets[i]["node"], "node", d.node);
      static const std::vector<std::string> ops{"<", "<=", ">", ">=", "==", "!="};
      if (!d.op.empty() && std::find(ops.begin(), ops.end(), d.op) == ops.end())
        f.error(dets[i]["op"], f.child("op"), "expected one of < <= > >= == !=, got \"" + d.op + "\"");
      if (senses_ != nullptr && !d.channel.empty()) {
        try {
          d.channel_index = senses_->channel_index(d.channel);
        } catch (const ConfigError& e) {
          f.error(dets[i]["channel"], f.child("channel"), e.what());
        }
      }
      detectors_.push_back(d);
    }
  }
  graph_ = initial_;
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

void PerceptualAssociativeMemory::reset() { graph_ = initial_; }

void PerceptualAssociativeMemory::decay(std::int64_t ticks) {
  for (auto& n : graph_.nodes()) n.act.decay(ticks);
}

void PerceptualAssociativeMemory::detect() {
  const SensoryFrame& frame = senses_->latest();
  if (!frame.valid()) return;
  for (const auto& d : detectors_) {
    if (!d.holds(frame.values[d.channel_index])) continue;
    Node* n = graph_.find(d.node);
    n->act.excite(d.excitation);
    ctx().log().trace("detector {} excites {} to {:.3f}", d.name, d.node, n->act.activation());
  }
}

void PerceptualAssociativeMemory::propagate() {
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
  NodeStructure percept;
  for (const auto& n : graph_.nodes())
    if (n.act.total() >= threshold_) {
      Node& c = percept.add_node(n.label, n.act.total());
      c.incentive_salience = n.incentive_salience;
    }
  if (percept.empty()) return;
  if (ctx().log().enabled(spdlog::level::debug)) ctx().log().debug("percept: {}", percept.summary());
  ctx().emit("percept", [&](Json& d) {
    for (const auto& n : percept.nodes()) d["nodes"][n.label] = n.act.activation();
  });
  for (PerceptListener* l : listeners_) l->receive_percept(percept);
}

std::string PerceptualAssociativeMemory::summary() const {
  std::ostringstream os;
  os << graph_.size() << " nodes, " << graph_.links().size() << " links, " << detectors_.size()
     << " detectors; activations: " << graph_.summary();
  return os.str();
}

}  // namespace lida

LIDA_PLUGIN(pam, registry) {
  registry.add_module(lida::PerceptualAssociativeMemory::manifest(),
                      [] { return std::make_unique<lida::PerceptualAssociativeMemory>(); });
}
