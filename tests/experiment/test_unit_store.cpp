#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include <lida/error.hpp>
#include <lida/experiment/unit_store.hpp>

#include "support.hpp"

using Catch::Matchers::Equals;
using namespace lida;
using namespace lida::test;

namespace {

std::uint64_t bits(double x) {
  std::uint64_t b = 0;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

// Doubles whose text forms are hard to get right, and the ones JSON has no text
// for.
const std::vector<double> &awkward_doubles() {
  static const std::vector<double> values{
      0.1,
      1.0 / 3.0,
      -0.0,
      0.0,
      1e-310, // subnormal
      std::numeric_limits<double>::denorm_min(),
      std::numeric_limits<double>::min(),
      std::numeric_limits<double>::max(),
      std::numeric_limits<double>::lowest(),
      std::numeric_limits<double>::epsilon(),
      9007199254740993.0,
      2.5, // exactly a float: CBOR may write it in 4 bytes
      123456789.123456789,
      std::nextafter(1.0, 2.0),
      std::numeric_limits<double>::infinity(),
      -std::numeric_limits<double>::infinity(),
      std::numeric_limits<double>::quiet_NaN()};
  return values;
}

} // namespace

TEST_CASE("a unit record reads back bit for bit: every double, integers, "
          "strings, nulls and the key order of rows",
          "[experiment][resume]") {
  UnitRecord r;
  r.condition = 2;
  r.unit = 17;
  r.trials = 5;
  r.fault = "condition 'eta=1', unit 17, trial 5: hand1d: the force command is "
            "not finite";
  for (std::size_t i = 0; i < awkward_doubles().size(); ++i) {
    Json row;
    row["z_last"] = awkward_doubles()[i]; // keys out of alphabetical order
    row["a_index"] = i;
    row["negative"] = -static_cast<std::int64_t>(i) - 1;
    row["label"] = "η=1, \"quoted\"\n";
    row["missing"] = nullptr;
    row["flag"] = i % 2 == 0;
    r.tables["trials"].push_back(row);
  }
  r.tables["empty"] = {};

  const UnitRecord back = unit_record_from_bytes(unit_record_bytes(r), "test");
  CHECK(back.condition == 2);
  CHECK(back.unit == 17);
  CHECK(back.trials == 5);
  CHECK(back.fault == r.fault);
  REQUIRE(back.tables.size() == 2);
  CHECK(back.tables.at("empty").empty());
  const std::vector<Json> &rows = back.tables.at("trials");
  REQUIRE(rows.size() == awkward_doubles().size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    INFO("row " << i << ": " << rows[i].dump());
    const double x = rows[i].at("z_last").get<double>();
    CHECK(rows[i].at("z_last").is_number_float());
    if (std::isnan(awkward_doubles()[i]))
      CHECK(std::isnan(x));
    else
      CHECK(bits(x) == bits(awkward_doubles()[i]));
    // What the CSV and JSON writers see is the same: the text of every value
    // and the key order.
    CHECK(rows[i].dump() == r.tables.at("trials")[i].dump());
    std::vector<std::string> keys;
    for (const auto &[k, v] : rows[i].items())
      keys.push_back(k);
    CHECK_THAT(keys,
               Equals(std::vector<std::string>{"z_last", "a_index", "negative",
                                               "label", "missing", "flag"}));
    CHECK(rows[i].at("negative").get<std::int64_t>() ==
          -static_cast<std::int64_t>(i) - 1);
  }
}

TEST_CASE("JSON text reads back every finite double but not NaN or infinity, "
          "so unit records are not JSON text",
          "[experiment][resume]") {
  for (const double x : awkward_doubles()) {
    const Json back = Json::parse(Json(x).dump());
    if (std::isfinite(x)) {
      INFO(Json(x).dump());
      CHECK(bits(back.get<double>()) == bits(x));
    } else {
      CHECK(back.is_null()); // the value would be lost
    }
  }
}

TEST_CASE("a unit record that is not one is refused with the file named",
          "[experiment][resume]") {
  CHECK_THROWS_WITH(unit_record_from_bytes("\xff\x01", "x.cbor"),
                    "x.cbor: not a unit record (unreadable CBOR)");
  CHECK_THROWS_WITH(unit_record_from_bytes("\x05", "x.cbor"),
                    "x.cbor: not a unit record (not a CBOR map)");
  const std::vector<std::uint8_t> other = Json::to_cbor(Json{{"format", 9}});
  CHECK_THROWS_WITH(
      unit_record_from_bytes(std::string(other.begin(), other.end()), "x.cbor"),
      "x.cbor: a unit record of format 9, this lida reads format 1");
}

TEST_CASE(
    "the unit store keeps one file per unit in DIR/.units until it is removed",
    "[experiment][resume]") {
  const std::string dir = fresh_dir("unit-store");
  UnitStore store(dir);
  CHECK(store.path() == dir + "/.units");
  CHECK_FALSE(store.exists());
  CHECK_FALSE(store.load(0, 0).has_value());
  store.create();
  CHECK(store.exists());
  UnitRecord r;
  r.condition = 1;
  r.unit = 3;
  r.trials = 2;
  r.tables["trials"] = {Json{{"x", 0.1}},
                        Json{{"x", std::numeric_limits<double>::quiet_NaN()}}};
  store.save(r);
  CHECK(files_in(dir + "/.units") == std::vector<std::string>{"c1-u3.cbor"});
  const std::optional<UnitRecord> back = store.load(1, 3);
  REQUIRE(back.has_value());
  CHECK(back->trials == 2);
  CHECK(std::isnan(back->tables.at("trials")[1].at("x").get<double>()));
  CHECK_FALSE(store.load(0, 3).has_value());

  // A file under another unit's name (renamed by hand) is not taken for that
  // unit.
  std::filesystem::copy_file(dir + "/.units/c1-u3.cbor",
                             dir + "/.units/c0-u3.cbor");
  CHECK_THROWS_WITH(store.load(0, 3),
                    dir + "/.units/c0-u3.cbor: the record of condition 1, unit "
                          "3 (remove it to run "
                          "the unit again)");
  write_file(dir + "/.units/c0-u4.cbor", "");
  CHECK_THROWS_WITH(store.load(0, 4),
                    dir + "/.units/c0-u4.cbor: not a unit record (unreadable "
                          "CBOR) (remove it to run "
                          "the unit again)");
  store.remove();
  CHECK_FALSE(store.exists());
  CHECK(files_in(dir).empty());
}

TEST_CASE("resuming compares the configuration file byte for byte and names "
          "the first line that differs",
          "[experiment][resume]") {
  const std::string dir = fresh_dir("resume-config");
  CHECK_THROWS_WITH(check_same_config(dir, "effective_config.yaml", "a: 1\n"),
                    dir + ": --resume: nothing to resume: there is no "
                          "effective_config.yaml (run without --resume to "
                          "start)");
  write_file(dir + "/effective_config.yaml", "# head\na: 1\nb: 2\n");
  CHECK_NOTHROW(
      check_same_config(dir, "effective_config.yaml", "# head\na: 1\nb: 2\n"));
  auto message = [&](const std::string &text) {
    try {
      check_same_config(dir, "effective_config.yaml", text);
    } catch (const ConfigError &e) {
      REQUIRE(e.diagnostics().size() == 1);
      return e.diagnostics()[0].format();
    }
    return std::string("(no error)");
  };
  const std::string file = dir + "/effective_config.yaml";
  const std::string advice = " for this run; resume with the files and options "
                             "it was started with, or choose another --out";
  CHECK(message("# head\na: 1\nb: 3\n") ==
        file + ":3: --resume: the run in " + dir +
            " has another configuration: line 3 is 'b: 2' there and 'b: 3'" +
            advice);
  CHECK(message("# head\na: 1\nb: 2\nc: 4\n") ==
        file + ":4: --resume: the run in " + dir +
            " has another configuration: line 4 is the end of the file there "
            "and 'c: 4'" +
            advice);
  CHECK(message("# head\na: 1\n") ==
        file + ":3: --resume: the run in " + dir +
            " has another configuration: line 3 is 'b: 2' there and the end of "
            "the file" +
            advice);
}
