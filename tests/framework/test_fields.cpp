// Fields: the strict reader of a map inside a structured parameter; here its lists of numbers.
#include <catch2/catch.hpp>

#include <yaml-cpp/yaml.h>

#include <lida/fields.hpp>

namespace {

struct Reader {
  explicit Reader(const std::string& yaml)
      : params(lida::ManifestBuilder("test.fields", lida::TypeKind::Module, "Fields under test").build(),
               lida::SourceMark{"agent.yaml", 3, 5, "modules[0].params"}),
        root(YAML::Load(yaml)) {}
  lida::Params params;
  YAML::Node root;
  lida::Diagnostics diag;
};

std::vector<std::string> messages(const lida::Diagnostics& diag) {
  std::vector<std::string> out;
  for (const lida::Diagnostic& d : diag.items()) out.push_back(d.format());
  return out;
}

}  // namespace

TEST_CASE("Fields::numbers reads a list of numbers, the default when the key is absent", "[fields]") {
  Reader r("servo:\n  kp: [25, 2.5e1, -0.5]\n  kd: []\n");
  lida::Fields f(r.params, r.root["servo"], "servo", r.diag);
  CHECK(f.numbers("kp", std::nullopt, -1.0, 100.0) == std::vector<double>{25.0, 25.0, -0.5});
  CHECK(f.numbers("kp", std::nullopt, -1.0, 100.0, 3) == std::vector<double>{25.0, 25.0, -0.5});
  CHECK(f.numbers("kd", std::vector<double>{1.0}, 0.0, 1.0).empty());
  CHECK(f.numbers("gain", std::vector<double>{1.0, 2.0}, 0.0, 10.0) == std::vector<double>{1.0, 2.0});
  f.finish();
  CHECK(messages(r.diag).empty());
}

TEST_CASE("Fields::numbers names a bad element by its key path and keeps the default", "[fields]") {
  Reader r("servo:\n  kp: [25, x, 15]\n  kd: [1, 200, 3]\n");
  lida::Fields f(r.params, r.root["servo"], "servo", r.diag);
  const std::vector<double> def{1.0, 2.0, 3.0};
  CHECK(f.numbers("kp", def, 0.0, 100.0) == def);
  CHECK(f.numbers("kd", def, 0.0, 100.0) == def);
  f.finish();
  CHECK(messages(r.diag) ==
        std::vector<std::string>{
            "agent.yaml:2:12: modules[0].params.servo.kp[1]: expected a number in [0, 100], got \"x\"",
            "agent.yaml:3:11: modules[0].params.servo.kd[1]: expected a number in [0, 100], got 200"});
}

TEST_CASE("Fields::numbers reports a list of the wrong length, a scalar and a missing required key", "[fields]") {
  Reader r("object:\n  size: [0.02, 0.05]\n  xyz: 0.5\n");
  lida::Fields f(r.params, r.root["object"], "object", r.diag);
  CHECK(f.numbers("size", std::vector<double>{1.0, 1.0, 1.0}, 0.0, 10.0, 3) == std::vector<double>{1.0, 1.0, 1.0});
  CHECK(f.numbers("xyz", std::vector<double>{0.0}, -1.0, 1.0).size() == 1);
  CHECK(f.numbers("mass", std::nullopt, 0.0, 1.0).empty());
  f.finish();
  CHECK(messages(r.diag) ==
        std::vector<std::string>{
            "agent.yaml:2:9: modules[0].params.object.size: expected a list of 3 numbers in [0, 10], got 2 entries",
            "agent.yaml:3:8: modules[0].params.object.xyz: expected a list of numbers in [-1, 1], got \"0.5\"",
            "agent.yaml:2:3: modules[0].params.object: missing required key 'mass'"});
}
