// Every configure-time problem of a `templates` parameter, with its text and position.
// The SMS params block starts on line 13 of the agent file, indented by 6 columns (see
// support.hpp), so a problem on line k, column c of a block here is at 12 + k, 6 + c.
// A map's position is that of its first key (block style) or of its `{` (flow style).

#include <sstream>

#include <catch2/catch.hpp>

#include "support.hpp"

using sms_test::config_errors;

namespace {

// A problem expected on `line` of the params block (1-based), at the first occurrence of
// `at` on that line.
struct Expect {
  int line;
  std::string at;
  std::string path;
  std::string message;
};

int column_of(const std::string& block, int line, const std::string& at) {
  std::istringstream in(block);
  std::string text;
  for (int i = 0; i < line; ++i) std::getline(in, text);
  const auto pos = text.find(at);
  REQUIRE(pos != std::string::npos);
  return static_cast<int>(pos) + 1;
}

void check(const std::string& block, const std::vector<Expect>& want) {
  const std::vector<lida::Diagnostic> got = config_errors(block);
  std::string all;
  for (const auto& d : got) all += d.format() + "\n";
  INFO(all);
  REQUIRE(got.size() == want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    CHECK(got[i].file == "test.yaml");
    CHECK(got[i].line == sms_test::kParamsLine + want[i].line);
    CHECK(got[i].column == sms_test::kParamsIndent + column_of(block, want[i].line, want[i].at));
    CHECK(got[i].path == "modules[1].params.templates" + want[i].path);
    CHECK(got[i].message == want[i].message);
  }
}

}  // namespace

TEST_CASE("a valid template set configures without diagnostics", "[sms][validation]") {
  CHECK(config_errors(R"(templates:
  go:
    defaults: {v: 1}
    layers:
      - name: l
        start: a
        states:
          a:
            command: {a: $v, b: -$v, c: 0.5}
            transitions:
              - {when: "s > 0", to: b}
              - {when: ["s <= 1", "t != $v"], after: 2, to: a}
          b: {done: true}
)").empty());
}

TEST_CASE("unknown actuators, sensor channels, target states and operators are all reported together", "[sms][validation]") {
  const std::string block = R"(templates:
  go:
    layers:
      - name: l
        start: a
        states:
          a:
            command: {a: 1, hand_vx: 2, bb: 3}
            transitions:
              - {when: "speed > 0", to: b}
              - {when: "s => 1", to: b}
              - {when: "s > 1", to: nowhere}
              - {when: "t > fast", to: b}
              - {when: "s", to: b}
          b: {}
)";
  check(block,
        {{8, "hand_vx", ".go.layers[0].states.a.command.hand_vx",
          "unknown actuator 'hand_vx'; the world's actuators are: a, b, c"},
         {8, "bb", ".go.layers[0].states.a.command.bb", "unknown actuator 'bb' (did you mean 'b'?); the world's actuators are: a, b, c"},
         {10, "\"speed", ".go.layers[0].states.a.transitions[0].when",
          "unknown sensor channel 'speed' in \"speed > 0\"; the world's sensors are: s, t"},
         {11, "\"s =>", ".go.layers[0].states.a.transitions[1].when",
          "unknown operator '=>' in \"s => 1\"; the operators are <, <=, >, >=, ==, !="},
         {12, "nowhere", ".go.layers[0].states.a.transitions[2].to",
          "layer 'l' has no state 'nowhere'; its states are: a, b"},
         {13, "\"t > fast", ".go.layers[0].states.a.transitions[3].when",
          "bad value 'fast' in \"t > fast\": expected a number, $name or -$name"},
         {14, "\"s\"", ".go.layers[0].states.a.transitions[4].when",
          "bad condition \"s\": expected \"channel op value\", e.g. \"touching == 1\""}});
}

TEST_CASE("missing and unknown start states, keys and transition parts are reported with positions", "[sms][validation]") {
  const std::string block = R"(templates:
  one:
    layers:
      - name: l
        states:
          a:
            transitions:
              - {to: a}
              - {when: "s > 0"}
              - {when: "s > 0", to: a, unless: 1}
  two:
    layers:
      - name: m
        start: strt
        states:
          start: {command: {a: fast}, done: maybe}
          other: {transitions: [{after: -1, to: start}, {after: 1.5, to: start}]}
  three:
    layer: []
  four:
    layers: []
)";
  check(block,
        {{8, "{to: a}", ".one.layers[0].states.a.transitions[0]",
          "a transition needs `when` (a condition or a list of them) or `after` (ticks in the state), or both"},
         {9, "{when", ".one.layers[0].states.a.transitions[1].to",
          "a transition needs `to`, the state it leads to (one of: a)"},
         {10, "unless", ".one.layers[0].states.a.transitions[2].unless", "unknown key 'unless'; expected one of: when after to"},
         {4, "name: l", ".one.layers[0].start", "layer 'l' needs a `start` state (one of: a)"},
         {16, "fast", ".two.layers[0].states.start.command.a", "expected a number, $name or -$name, got \"fast\""},
         {16, "maybe", ".two.layers[0].states.start.done", "expected true or false, got \"maybe\""},
         {17, "-1", ".two.layers[0].states.other.transitions[0].after",
          "expected a whole number of ticks (at least 0) or $name, got \"-1\""},
         {17, "1.5", ".two.layers[0].states.other.transitions[1].after",
          "expected a whole number of ticks (at least 0) or $name, got \"1.5\""},
         {14, "strt", ".two.layers[0].start", "layer 'm' has no state 'strt' (did you mean 'start'?); its states are: start, other"},
         {19, "layer:", ".three.layer", "unknown key 'layer' (did you mean 'layers'?)"},
         {19, "layer:", ".three", "a template needs `layers`, a list of finite-state machines (bottom first)"},
         {21, "[]", ".four.layers", "expected a non-empty list of layers (bottom first), got a list"}});
}

TEST_CASE("templates, defaults and layers of the wrong shape are reported", "[sms][validation]") {
  check("templates: [reach, grip]\n",
        {{1, "[reach", "", "expected a map of action name to template, got a list"}});
  const std::string block = R"(templates:
  go:
    defaults: {speed: fast, 2x: 1}
    layers:
      - name: l
        start: a
        states: {a: {command: [a, 1]}}
      - name: l
        start: a
        states: {a: {transitions: {to: a}}}
      - 7
)";
  check(block,
        {{3, "fast", ".go.defaults.speed", "expected a number, got \"fast\""},
         {3, "2x", ".go.defaults.2x", "an argument name must start with a letter or '_' and contain only letters, digits and '_'"},
         {7, "[a, 1]", ".go.layers[0].states.a.command", "expected a map of actuator name to value, got a list"},
         {10, "{to: a}", ".go.layers[1].states.a.transitions", "expected a list of transitions, got a map"},
         {8, "name: l", ".go.layers[1].name", "layer name 'l' is used twice"},
         {11, "7", ".go.layers[2]", "expected a layer (a map with name, start, states), got \"7\""}});
}

TEST_CASE("a sensory-motor system without a world is a configuration error", "[sms][validation]") {
  lida::Registry reg = sms_test::registry();
  const std::string text =
      "name: x\nmodules:\n  - name: senses\n    type: test.sensory_memory\n"
      "  - name: sms\n    type: lida.sensory_motor_system\n    connections: {sensory_memory: senses}\n";
  lida::AgentConfig c = lida::parse_agent_config(text, "noworld.yaml", {}, reg);
  try {
    lida::Agent a(c, reg);
    FAIL("expected a ConfigError");
  } catch (const lida::ConfigError& e) {
    bool found = false;
    for (const auto& d : e.diagnostics())
      found = found || d.message == "module 'sms' needs a world: it sends motor commands to the environment's actuators";
    CHECK(found);
  }
}
