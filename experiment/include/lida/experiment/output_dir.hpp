#pragma once

// Result files: a directory whose files are each written atomically, and CSV text.

#include <string>
#include <vector>

#include "lida/events.hpp"
#include "lida/protocol.hpp"

namespace lida {

// Writes result files into a directory, each atomically: the text goes to NAME.part.<pid>, which
// is flushed, synced and renamed to NAME. A failure throws RuntimeError and leaves neither NAME
// (unless an older complete one was there) nor the temporary file.
class FileOutputDir final : public OutputDir {
 public:
  // Creates the directory (and its parents) if needed; throws RuntimeError if it cannot.
  explicit FileOutputDir(std::string dir);
  std::string path(const std::string& name) const override;
  void write_text(const std::string& name, const std::string& text) override;
  void write_csv(const std::string& name, const std::vector<std::string>& columns,
                 const std::vector<Json>& rows) override;
  void write_json(const std::string& name, const Json& value) override;
  // The names written so far, in order.
  const std::vector<std::string>& written() const { return written_; }

 private:
  std::string dir_;
  std::vector<std::string> written_;
};

// CSV text: a header line, then one line per row, values looked up by column name. Numbers are
// written in the shortest form that reads back to the same double, strings are quoted when
// they contain a comma, a quote or a line break, null is an empty field. A row without one of
// the columns throws RuntimeError (before anything is written).
std::string csv_text(const std::string& name, const std::vector<std::string>& columns,
                     const std::vector<Json>& rows);

// The regular files of `dir`, sorted by name, leaving out unfinished temporary files
// (is_temporary_output) and the lock file of a run (kOutputLockName).
std::vector<std::string> list_output_files(const std::string& dir);

}  // namespace lida
