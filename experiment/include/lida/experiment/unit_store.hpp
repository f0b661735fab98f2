#pragma once

// The finished units of a run that is not complete yet, kept on disk so that
// `--resume` (docs/experiments.md) runs only the others: one file per unit in
// DIR/.units, written as the unit finishes and removed with the folder once the
// run completes.

#include <cstddef>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "lida/events.hpp"
#include "lida/experiment/output_dir.hpp"

namespace lida {

// What the merge needs of a finished unit: its rows (table → rows, in the order
// recorded), its completed trials, and the failure that ended it under
// on_fault: continue ("" for none).
struct UnitRecord {
  std::size_t condition = 0;
  std::size_t unit = 0; // within its condition
  std::size_t trials = 0;
  std::string fault;
  std::map<std::string, std::vector<Json>> tables;
};

// A record as the bytes of its file and back. CBOR, not JSON text: JSON has no
// NaN or infinity (nlohmann writes them as null), and CBOR keeps every double
// bit for bit, the key order of every row and the integers as integers, so a
// merged table is the one the unit recorded.
std::string unit_record_bytes(const UnitRecord &record);
// Throws RuntimeError naming `where` when the bytes are not such a record.
UnitRecord unit_record_from_bytes(const std::string &bytes,
                                  const std::string &where);

// --resume: DIR/NAME (effective_config.yaml, sweep.yaml) must hold `text`, the
// file this run writes, byte for byte. Throws ConfigError naming the first line
// that differs (old and new), or saying there is nothing to resume when DIR has
// no such file.
void check_same_config(const std::string &out_dir, const std::string &name,
                       const std::string &text);

// DIR/.units: the records of the finished units of the run writing into DIR.
class UnitStore {
public:
  static constexpr const char *kFolder = ".units";

  explicit UnitStore(const std::string &out_dir);
  // DIR/.units
  const std::string &path() const { return path_; }
  // Whether the folder exists (the run in DIR did not complete).
  bool exists() const;
  // Creates the folder (and DIR) if needed; throws RuntimeError if it cannot.
  void create();
  // Writes the unit's file atomically (a temporary name, fsync, rename);
  // callable from several threads at once. Throws RuntimeError on an I/O
  // failure.
  void save(const UnitRecord &record);
  // The saved record of the unit, if there is one; throws RuntimeError when its
  // file cannot be read or is not the record of that unit.
  std::optional<UnitRecord> load(std::size_t condition, std::size_t unit) const;
  // The result files an interrupted run wrote into DIR (names,
  // DIR/.units/outputs.txt): a resumed run removes them before it runs, so that
  // every file in DIR comes from one run.
  void save_outputs(const std::vector<std::string> &names);
  std::vector<std::string> outputs() const;
  // Removes the folder and everything in it (the run completed).
  void remove();
  // The file of a unit, relative to the folder: c<condition>-u<unit>.cbor
  static std::string file_name(std::size_t condition, std::size_t unit);

private:
  std::string path_;
  std::optional<FileOutputDir> dir_;
  std::mutex mutex_;
};

} // namespace lida
