// Extension types: interfaces the kernel does not know, registered and made by name.
#include <catch2/catch.hpp>

#include <lida/config.hpp>
#include <lida/plugin.hpp>

namespace {

struct Shape {
  static constexpr const char* kExtensionInterface = "test.shape";
  virtual ~Shape() = default;
  virtual double area() const = 0;
};
struct Colour {
  static constexpr const char* kExtensionInterface = "test.colour";
  virtual ~Colour() = default;
};

struct Square final : Shape {
  explicit Square(double side) : side(side) {}
  double area() const override { return side * side; }
  double side;
};

lida::Manifest square_manifest() {
  return lida::ManifestBuilder("square", lida::TypeKind::Extension, "a square")
      .param_double("side", 1.0, 0.0, 10.0, "its side", "m");
}

void add_square(lida::Registry& reg) {
  reg.add_extension<Shape>(square_manifest(),
                           [](const lida::ExtensionArgs& a) { return std::make_unique<Square>(a.params.get_double("side")); });
}

lida::ExtensionRequest request(const std::string& name, const std::string& params_yaml = "") {
  lida::ExtensionRequest r;
  r.name = name;
  r.where = lida::SourceMark{"agent.yaml", 7, 15, "modules[0].params.shape"};
  if (!params_yaml.empty()) r.params = lida::load_yaml_text(params_yaml, "agent.yaml");
  r.params_where = lida::SourceMark{"agent.yaml", 8, 9, "modules[0].params.shape_params"};
  return r;
}

}  // namespace

TEST_CASE("an extension is made by interface and name with its parameters validated", "[registry][extensions]") {
  lida::Registry reg;
  add_square(reg);
  CHECK(reg.find("square") == nullptr);  // not a module, task, world or protocol type
  REQUIRE(reg.find_extension<Shape>("square") != nullptr);
  CHECK(reg.find_extension<Colour>("square") == nullptr);
  CHECK(reg.extension_interfaces() == std::vector<std::string>{"test.shape"});
  CHECK(reg.of_kind(lida::TypeKind::Extension).size() == 1);

  lida::Diagnostics diag;
  auto sq = reg.make_extension<Shape>(request("square", "{side: 3}"), diag);
  REQUIRE(sq);
  CHECK(sq->area() == 9.0);
  auto def = reg.make_extension<Shape>(request("square"), diag);
  REQUIRE(def);
  CHECK(def->area() == 1.0);
  CHECK(diag.empty());

  auto bad = reg.make_extension<Shape>(request("square", "side: 30\nsid: 1\n"), diag);
  CHECK_FALSE(bad);
  REQUIRE(diag.size() == 2);
  CHECK(diag.items()[0].format() == "agent.yaml:1:7: modules[0].params.shape_params.side: expected a number in [0, 10], got 30");
  CHECK(diag.items()[1].format() == "agent.yaml:2:1: modules[0].params.shape_params.sid: unknown key 'sid' (did you mean 'side'?)");
}

TEST_CASE("an unknown extension name is reported where it was given, with a suggestion", "[registry][extensions]") {
  lida::Registry reg;
  add_square(reg);
  lida::Diagnostics diag;
  CHECK_FALSE(reg.make_extension<Shape>(request("sqare"), diag));
  CHECK_FALSE(reg.make_extension<Shape>(request("hexagon"), diag));
  REQUIRE(diag.size() == 2);
  CHECK(diag.items()[0].format() ==
        "agent.yaml:7:15: modules[0].params.shape: unknown test.shape type 'sqare' (did you mean 'square'?)");
  CHECK(diag.items()[1].format() ==
        "agent.yaml:7:15: modules[0].params.shape: unknown test.shape type 'hexagon' (run `lida list --kind test.shape` "
        "to see the registered types)");
}

TEST_CASE("an extension registered twice under one interface is refused, under two it is not", "[registry][extensions]") {
  lida::Registry reg;
  add_square(reg);
  CHECK_THROWS_WITH(add_square(reg), "built-in: offers test.shape type 'square', which is already registered by built-in");
  reg.add_extension<Colour>(lida::ManifestBuilder("square", lida::TypeKind::Extension, "a colour called square"),
                            [](const lida::ExtensionArgs&) { return std::unique_ptr<Colour>(); });
  CHECK(reg.extensions("test.colour").size() == 1);
  lida::Registry staged;
  add_square(staged);
  CHECK_THROWS_WITH(reg.absorb(staged), "built-in: offers test.shape type 'square', which is already registered by built-in");
}

TEST_CASE("inherited values fill an extension's parameters, and may not be given twice", "[registry][extensions]") {
  lida::Registry reg;
  add_square(reg);
  lida::Diagnostics diag;
  auto r = request("square");
  r.inherited["side"] = lida::InheritedValue{2.0, lida::SourceMark{"agent.yaml", 9, 11, "modules[0].params.side"}, true};
  r.inherited["colour"] = lida::InheritedValue{std::string("red"), {}, true};  // not a parameter of square: ignored
  auto sq = reg.make_extension<Shape>(r, diag);
  REQUIRE(sq);
  CHECK(sq->area() == 4.0);
  r.params = lida::load_yaml_text("{side: 3}", "agent.yaml");
  CHECK_FALSE(reg.make_extension<Shape>(r, diag));
  r.params = YAML::Node();
  r.inherited["side"].value = 20.0;
  CHECK_FALSE(reg.make_extension<Shape>(r, diag));
  REQUIRE(diag.size() == 2);
  CHECK(diag.items()[0].format() ==
        "agent.yaml:1:8: modules[0].params.shape_params.side: 'square' takes 'side' from modules[0].params.side; set it there");
  CHECK(diag.items()[1].format() ==
        "agent.yaml:9:11: modules[0].params.side: 'square' takes 'side' as a number in [0, 10], got 20");
}

TEST_CASE("what an extension factory throws is reported where the extension was selected", "[registry][extensions]") {
  lida::Registry reg;
  reg.add_extension<Shape>(lida::ManifestBuilder("circle", lida::TypeKind::Extension, "fails"),
                           [](const lida::ExtensionArgs&) -> std::unique_ptr<Shape> { throw std::invalid_argument("radius must be > 0"); });
  lida::Diagnostics diag;
  CHECK_FALSE(reg.make_extension<Shape>(request("circle"), diag));
  REQUIRE(diag.size() == 1);
  CHECK(diag.items()[0].format() == "agent.yaml:7:15: modules[0].params.shape: radius must be > 0");
}
