#include "lida/sensory_motor/motor_plan.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>

#include <lida/messages.hpp>

namespace lida::sms {

namespace {

bool is_identifier(const std::string& s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  for (char c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  return true;
}

std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

std::string format_number(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

std::optional<Operand> Operand::parse(const std::string& raw) {
  const std::string text = trim(raw);
  if (text.empty()) return std::nullopt;
  Operand o;
  std::size_t i = 0;
  if (text[0] == '-' && text.size() > 1 && text[1] == '$') {
    o.negate = true;
    i = 1;
  }
  if (text[i] == '$') {
    const std::string name = text.substr(i + 1);
    if (!is_identifier(name)) return std::nullopt;
    o.arg = name;
    return o;
  }
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(v)) return std::nullopt;
  o.number = v;
  return o;
}

std::string Operand::text() const {
  if (!is_placeholder()) return format_number(number);
  return std::string(negate ? "-$" : "$") + arg;
}

double Arguments::resolve(const Operand& o) const {
  if (!o.is_placeholder()) return o.number;
  double v = 0.0;
  if (auto it = given_.find(o.arg); it != given_.end())
    v = it->second;
  else if (auto d = defaults_.find(o.arg); d != defaults_.end())
    v = d->second;
  else
    throw SpecifyError("argument '" + o.arg + "' has no value (the behaviour does not give it and the template has no default)");
  return o.negate ? -v : v;
}

const char* to_string(Compare c) {
  switch (c) {
    case Compare::Less: return "<";
    case Compare::LessEqual: return "<=";
    case Compare::Greater: return ">";
    case Compare::GreaterEqual: return ">=";
    case Compare::Equal: return "==";
    case Compare::NotEqual: return "!=";
  }
  return "?";
}

std::optional<Compare> parse_compare(const std::string& op) {
  if (op == "<") return Compare::Less;
  if (op == "<=") return Compare::LessEqual;
  if (op == ">") return Compare::Greater;
  if (op == ">=") return Compare::GreaterEqual;
  if (op == "==") return Compare::Equal;
  if (op == "!=") return Compare::NotEqual;
  return std::nullopt;
}

bool compare(double lhs, Compare op, double rhs) {
  switch (op) {
    case Compare::Less: return lhs < rhs;
    case Compare::LessEqual: return lhs <= rhs;
    case Compare::Greater: return lhs > rhs;
    case Compare::GreaterEqual: return lhs >= rhs;
    case Compare::Equal: return lhs == rhs;
    case Compare::NotEqual: return lhs != rhs;
  }
  return false;
}

std::string Condition::text() const { return channel + " " + to_string(op) + " " + value.text(); }

const State* Layer::find(const std::string& state) const {
  for (const auto& s : states)
    if (s.name == state) return &s;
  return nullptr;
}

std::vector<std::string> MotorPlanTemplate::channels() const {
  std::set<std::string> out;
  for (const auto& l : layers)
    for (const auto& s : l.states)
      for (const auto& t : s.transitions)
        for (const auto& c : t.when) out.insert(c.channel);
  return {out.begin(), out.end()};
}

std::vector<std::string> MotorPlanTemplate::placeholders() const {
  std::set<std::string> out;
  auto add = [&](const Operand& o) {
    if (o.is_placeholder()) out.insert(o.arg);
  };
  for (const auto& l : layers)
    for (const auto& s : l.states) {
      for (const auto& c : s.commands) add(c.value);
      for (const auto& t : s.transitions) {
        for (const auto& c : t.when) add(c.value);
        if (t.after) add(*t.after);
      }
    }
  return {out.begin(), out.end()};
}

// ---------------------------------------------------------------------------------------
// LayeredMotorPlan

LayeredMotorPlan::LayeredMotorPlan(std::string name, std::vector<BoundLayer> layers)
    : name_(std::move(name)), layers_(std::move(layers)) {
  for (const auto& l : layers_) {
    current_.push_back(l.start);
    ticks_.push_back(0);
  }
}

void LayeredMotorPlan::step(const SensoryFrame& frame, MotorCommands& out) {
  if (done_) return;
  const bool sensed = frame.valid();
  auto holds = [&](const BoundCondition& c) {
    return sensed && c.channel < frame.values.size() && compare(frame.values[c.channel], c.op, c.value);
  };
  for (std::size_t li = 0; li < layers_.size(); ++li) {
    const BoundLayer& layer = layers_[li];
    const BoundState& state = layer.states[current_[li]];
    for (const auto& t : state.transitions) {
      if (ticks_[li] < t.after) continue;
      if (!std::all_of(t.when.begin(), t.when.end(), holds)) continue;
      if (hook_) hook_(layer.name, state.name, layer.states[t.to].name);
      current_[li] = t.to;
      ticks_[li] = 0;
      break;
    }
  }
  for (std::size_t li = 0; li < layers_.size(); ++li) {
    const BoundState& state = layers_[li].states[current_[li]];
    for (const auto& [actuator, value] : state.commands)
      if (actuator < out.size()) out.set(actuator, value);
    ++ticks_[li];
    if (state.done) done_ = true;
  }
}

const std::string& LayeredMotorPlan::state_of(std::size_t layer) const {
  return layers_.at(layer).states.at(current_.at(layer)).name;
}

std::vector<std::pair<std::string, std::string>> LayeredMotorPlan::layer_states() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (std::size_t i = 0; i < layers_.size(); ++i) out.emplace_back(layers_[i].name, state_of(i));
  return out;
}

std::string LayeredMotorPlan::describe() const {
  std::ostringstream os;
  os << name_ << (done_ ? " (done)" : "") << ":";
  for (std::size_t i = layers_.size(); i-- > 0;)  // top first, as the stack is drawn
    os << " " << layers_[i].name << "=" << state_of(i) << " (" << ticks_[i] << " ticks)";
  return os.str();
}

std::unique_ptr<LayeredMotorPlan> specify(const MotorPlanTemplate& t, const std::map<std::string, double>& arguments,
                                          const std::map<std::string, std::size_t>& channel_index) {
  const Arguments args(arguments, t.defaults);
  std::vector<LayeredMotorPlan::BoundLayer> layers;
  for (const auto& layer : t.layers) {
    LayeredMotorPlan::BoundLayer bl;
    bl.name = layer.name;
    auto index_of = [&](const std::string& state) -> std::size_t {
      for (std::size_t i = 0; i < layer.states.size(); ++i)
        if (layer.states[i].name == state) return i;
      throw SpecifyError("layer '" + layer.name + "' has no state '" + state + "'");
    };
    bl.start = index_of(layer.start);
    for (const auto& s : layer.states) {
      LayeredMotorPlan::BoundState bs;
      bs.name = s.name;
      bs.done = s.done;
      for (const auto& c : s.commands) bs.commands.emplace_back(c.index, args.resolve(c.value));
      for (const auto& tr : s.transitions) {
        LayeredMotorPlan::BoundTransition bt;
        bt.to = index_of(tr.to);
        if (tr.after) {
          const double a = args.resolve(*tr.after);
          if (!(a >= 0.0)) throw SpecifyError("`after` of a transition to '" + tr.to + "' is " + format_number(a) + "; it must be at least 0");
          bt.after = static_cast<std::int64_t>(std::ceil(a));
        }
        for (const auto& c : tr.when) {
          auto ch = channel_index.find(c.channel);
          if (ch == channel_index.end()) throw SpecifyError("sensor channel '" + c.channel + "' is not in the sensory frame");
          bt.when.push_back({ch->second, c.op, args.resolve(c.value)});
        }
        bs.transitions.push_back(std::move(bt));
      }
      bl.states.push_back(std::move(bs));
    }
    layers.push_back(std::move(bl));
  }
  return std::make_unique<LayeredMotorPlan>(t.name, std::move(layers));
}

// ---------------------------------------------------------------------------------------
// Parsing and validation

namespace {

std::string join(const std::vector<std::string>& xs) {
  std::string out;
  for (std::size_t i = 0; i < xs.size(); ++i) out += (i ? ", " : "") + xs[i];
  return xs.empty() ? std::string("(none)") : out;
}

std::vector<std::string> names_of(const std::vector<Channel>& cs) {
  std::vector<std::string> out;
  for (const auto& c : cs) out.push_back(c.name);
  return out;
}

class Parser {
 public:
  Parser(const Params& p, const std::vector<Channel>& actuators, const std::vector<Channel>& sensors, Diagnostics& diag)
      : p_(p), actuators_(names_of(actuators)), sensors_(names_of(sensors)), diag_(diag) {}

  std::map<std::string, MotorPlanTemplate> templates(const YAML::Node& node, const std::string& path) {
    std::map<std::string, MotorPlanTemplate> out;
    if (!node || node.IsNull()) return out;
    if (!node.IsMap()) {
      error(node, path, "expected a map of action name to template, got " + describe_node(node));
      return out;
    }
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string action = it->first.Scalar();
      const std::size_t before = diag_.size();
      MotorPlanTemplate t = one_template(action, it->second, path + "." + action);
      if (diag_.size() == before) out.emplace(action, std::move(t));
    }
    return out;
  }

 private:
  void error(const YAML::Node& n, const std::string& path, const std::string& msg) { diag_.add(p_.error_at(n, path, msg)); }

  // Reports keys of `n` not in `known`; returns false when `n` is not a map.
  bool check_keys(const YAML::Node& n, const std::string& path, const std::vector<std::string>& known, const std::string& what) {
    if (!n.IsMap()) {
      error(n, path, "expected " + what + " (a map with " + join(known) + "), got " + describe_node(n));
      return false;
    }
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (std::find(known.begin(), known.end(), key) != known.end()) continue;
      error(it->first, path + "." + key, unknown_key_message(key, known));
    }
    return true;
  }

  MotorPlanTemplate one_template(const std::string& action, const YAML::Node& n, const std::string& path) {
    MotorPlanTemplate t;
    t.name = action;
    if (!check_keys(n, path, {"doc", "defaults", "layers"}, "a template")) return t;
    if (auto d = n["doc"]) t.doc = d.IsScalar() ? d.Scalar() : "";
    if (auto d = n["defaults"]) {
      if (!d.IsMap()) {
        error(d, path + ".defaults", "expected a map of argument name to number, got " + describe_node(d));
      } else {
        for (auto it = d.begin(); it != d.end(); ++it) {
          const std::string name = it->first.Scalar();
          const std::string p = path + ".defaults." + name;
          if (!is_identifier(name)) {
            error(it->first, p, "an argument name must start with a letter or '_' and contain only letters, digits and '_'");
            continue;
          }
          auto o = it->second.IsScalar() ? Operand::parse(it->second.Scalar()) : std::nullopt;
          if (!o || o->is_placeholder()) {
            error(it->second, p, "expected a number, got " + describe_node(it->second));
            continue;
          }
          t.defaults[name] = o->number;
        }
      }
    }
    const YAML::Node layers = n["layers"];
    if (!layers) {
      error(n, path, "a template needs `layers`, a list of finite-state machines (bottom first)");
      return t;
    }
    if (!layers.IsSequence() || layers.size() == 0) {
      error(layers, path + ".layers", "expected a non-empty list of layers (bottom first), got " + describe_node(layers));
      return t;
    }
    std::set<std::string> layer_names;
    for (std::size_t i = 0; i < layers.size(); ++i) {
      const std::string lp = path + ".layers[" + std::to_string(i) + "]";
      Layer l = layer(layers[i], lp, i);
      if (!layer_names.insert(l.name).second) error(layers[i], lp + ".name", "layer name '" + l.name + "' is used twice");
      t.layers.push_back(std::move(l));
    }
    return t;
  }

  Layer layer(const YAML::Node& n, const std::string& path, std::size_t index) {
    Layer l;
    l.name = "layer" + std::to_string(index);
    if (!check_keys(n, path, {"name", "start", "states"}, "a layer")) return l;
    if (auto nm = n["name"]) {
      if (nm.IsScalar() && !nm.Scalar().empty())
        l.name = nm.Scalar();
      else
        error(nm, path + ".name", "expected a layer name, got " + describe_node(nm));
    }
    const YAML::Node states = n["states"];
    if (!states || !states.IsMap() || states.size() == 0) {
      error(states ? states : n, path + ".states", "layer '" + l.name + "' needs `states`, a map of state name to state");
      return l;
    }
    for (auto it = states.begin(); it != states.end(); ++it) l.states.push_back(state_head(it->first.Scalar()));
    std::vector<std::string> state_names;
    for (const auto& s : l.states) state_names.push_back(s.name);
    std::size_t i = 0;
    for (auto it = states.begin(); it != states.end(); ++it, ++i)
      state_body(l.states[i], it->second, path + ".states." + l.states[i].name, l.name, state_names);

    const YAML::Node start = n["start"];
    if (!start) {
      error(n, path + ".start", "layer '" + l.name + "' needs a `start` state (one of: " + join(state_names) + ")");
    } else if (!start.IsScalar()) {
      error(start, path + ".start", "expected a state name, got " + describe_node(start));
    } else {
      l.start = start.Scalar();
      if (l.find(l.start) == nullptr) error(start, path + ".start", unknown_state(l.start, l.name, state_names));
    }
    return l;
  }

  static State state_head(const std::string& name) {
    State s;
    s.name = name;
    return s;
  }

  static std::string unknown_state(const std::string& state, const std::string& layer, const std::vector<std::string>& names) {
    std::string msg = "layer '" + layer + "' has no state '" + state + "'";
    const std::string hint = did_you_mean(state, names);
    if (!hint.empty()) msg += " (" + hint + ")";
    return msg + "; its states are: " + join(names);
  }

  void state_body(State& s, const YAML::Node& n, const std::string& path, const std::string& layer,
                  const std::vector<std::string>& state_names) {
    if (!n || n.IsNull()) return;  // a state with no outputs and no way out
    if (!check_keys(n, path, {"command", "transitions", "done"}, "a state")) return;
    if (auto c = n["command"]) {
      if (!c.IsMap()) {
        error(c, path + ".command", "expected a map of actuator name to value, got " + describe_node(c));
      } else {
        for (auto it = c.begin(); it != c.end(); ++it) {
          const std::string act = it->first.Scalar();
          const std::string p = path + ".command." + act;
          auto pos = std::find(actuators_.begin(), actuators_.end(), act);
          if (pos == actuators_.end()) {
            std::string msg = "unknown actuator '" + act + "'";
            const std::string hint = did_you_mean(act, actuators_);
            if (!hint.empty()) msg += " (" + hint + ")";
            error(it->first, p, msg + "; the world's actuators are: " + join(actuators_));
            continue;
          }
          auto o = it->second.IsScalar() ? Operand::parse(it->second.Scalar()) : std::nullopt;
          if (!o) {
            error(it->second, p, "expected a number, $name or -$name, got " + describe_node(it->second));
            continue;
          }
          s.commands.push_back({act, static_cast<std::size_t>(pos - actuators_.begin()), *o});
        }
      }
    }
    if (auto d = n["done"]) {
      bool v = false;
      if (!d.IsScalar() || !YAML::convert<bool>::decode(d, v))
        error(d, path + ".done", "expected true or false, got " + describe_node(d));
      s.done = v;
    }
    if (auto ts = n["transitions"]) {
      if (!ts.IsSequence()) {
        error(ts, path + ".transitions", "expected a list of transitions, got " + describe_node(ts));
        return;
      }
      for (std::size_t i = 0; i < ts.size(); ++i) {
        Transition t;
        if (transition(ts[i], path + ".transitions[" + std::to_string(i) + "]", layer, state_names, t))
          s.transitions.push_back(std::move(t));
      }
    }
  }

  bool transition(const YAML::Node& n, const std::string& path, const std::string& layer,
                  const std::vector<std::string>& state_names, Transition& t) {
    if (!check_keys(n, path, {"when", "after", "to"}, "a transition")) return false;
    bool ok = true;
    const YAML::Node when = n["when"], after = n["after"], to = n["to"];
    if (!when && !after) {
      error(n, path, "a transition needs `when` (a condition or a list of them) or `after` (ticks in the state), or both");
      ok = false;
    }
    if (when) {
      if (when.IsScalar()) {
        ok = condition(when, path + ".when", t) && ok;
      } else if (when.IsSequence() && when.size() > 0) {
        for (std::size_t i = 0; i < when.size(); ++i) ok = condition(when[i], path + ".when[" + std::to_string(i) + "]", t) && ok;
      } else {
        error(when, path + ".when", "expected a condition such as \"touching == 1\" or a list of them, got " + describe_node(when));
        ok = false;
      }
    }
    if (after) {
      auto o = after.IsScalar() ? Operand::parse(after.Scalar()) : std::nullopt;
      if (!o || (!o->is_placeholder() && (o->number < 0 || o->number != std::floor(o->number))) || (o && o->negate)) {
        error(after, path + ".after", "expected a whole number of ticks (at least 0) or $name, got " + describe_node(after));
        ok = false;
      } else {
        t.after = *o;
      }
    }
    if (!to) {
      error(n, path + ".to", "a transition needs `to`, the state it leads to (one of: " + join(state_names) + ")");
      ok = false;
    } else if (!to.IsScalar()) {
      error(to, path + ".to", "expected a state name, got " + describe_node(to));
      ok = false;
    } else {
      t.to = to.Scalar();
      if (std::find(state_names.begin(), state_names.end(), t.to) == state_names.end()) {
        error(to, path + ".to", unknown_state(t.to, layer, state_names));
        ok = false;
      }
    }
    return ok;
  }

  bool condition(const YAML::Node& n, const std::string& path, Transition& t) {
    if (!n.IsScalar()) {
      error(n, path, "expected a condition such as \"touching == 1\", got " + describe_node(n));
      return false;
    }
    const std::string text = n.Scalar();
    auto is_op_char = [](char c) { return c == '<' || c == '>' || c == '=' || c == '!'; };
    std::size_t i = 0;
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    const std::size_t cb = i;
    while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i])) && !is_op_char(text[i])) ++i;
    const std::string channel = text.substr(cb, i - cb);
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    const std::size_t ob = i;
    while (i < text.size() && is_op_char(text[i])) ++i;
    const std::string op = text.substr(ob, i - ob);
    const std::string rest = trim(text.substr(i));
    if (channel.empty() || op.empty() || rest.empty()) {
      error(n, path, "bad condition \"" + text + "\": expected \"channel op value\", e.g. \"touching == 1\"");
      return false;
    }
    bool ok = true;
    Condition c;
    c.channel = channel;
    if (std::find(sensors_.begin(), sensors_.end(), channel) == sensors_.end()) {
      std::string msg = "unknown sensor channel '" + channel + "' in \"" + text + "\"";
      const std::string hint = did_you_mean(channel, sensors_);
      if (!hint.empty()) msg += " (" + hint + ")";
      error(n, path, msg + "; the world's sensors are: " + join(sensors_));
      ok = false;
    }
    if (auto cmp = parse_compare(op)) {
      c.op = *cmp;
    } else {
      error(n, path, "unknown operator '" + op + "' in \"" + text + "\"; the operators are <, <=, >, >=, ==, !=");
      ok = false;
    }
    if (auto o = Operand::parse(rest)) {
      c.value = *o;
    } else {
      error(n, path, "bad value '" + rest + "' in \"" + text + "\": expected a number, $name or -$name");
      ok = false;
    }
    if (ok) t.when.push_back(std::move(c));
    return ok;
  }

  const Params& p_;
  std::vector<std::string> actuators_;
  std::vector<std::string> sensors_;
  Diagnostics& diag_;
};

}  // namespace

std::map<std::string, MotorPlanTemplate> parse_templates(const YAML::Node& node, const std::string& path,
                                                          const Params& params, const std::vector<Channel>& actuators,
                                                          const std::vector<Channel>& sensors, Diagnostics& diag) {
  return Parser(params, actuators, sensors, diag).templates(node, path);
}

}  // namespace lida::sms
