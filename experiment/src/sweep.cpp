#include "lida/experiment/sweep.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <climits>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <memory>
#include <ostream>
#include <set>
#include <sstream>

#include "lida/config.hpp"
#include "lida/experiment/distributed.hpp"
#include "lida/experiment/experiment_file.hpp"
#include "lida/experiment/output_dir.hpp"
#include "lida/experiment/output_lock.hpp"
#include "lida/experiment/plot_scripts.hpp"
#include "lida/experiment/unit_store.hpp"
#include "lida/format.hpp"
#include "lida/protocol.hpp"
#include "lida/yaml_source.hpp"

namespace lida {
namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------------------------------------
// Summary paths against the summary a protocol writes for no data

// Collects what a protocol writes, without touching the disk.
class MemoryOutputDir final : public OutputDir {
 public:
  std::string path(const std::string& name) const override { return "(no data)/" + name; }
  void write_text(const std::string& name, const std::string& text) override { texts_[name] = text; }
  void write_csv(const std::string&, const std::vector<std::string>&, const std::vector<Json>&) override {}
  void write_json(const std::string& name, const Json& value) override { texts_[name] = value.dump(); }
  const std::string* text(const std::string& name) const {
    auto it = texts_.find(name);
    return it == texts_.end() ? nullptr : &it->second;
  }

 private:
  std::map<std::string, std::string> texts_;
};

// summary.json as a configured protocol writes it for no trials (the figures null, the maps
// complete); null when the protocol cannot do that.
Json summary_shape(Protocol& protocol, const std::vector<ConditionConfig>& conditions) {
  try {
    ExperimentData data;
    for (const auto& c : conditions) data.condition_labels.push_back(c.label);
    MemoryOutputDir dir;
    Json brief = protocol.write_outputs(data, dir);
    if (const std::string* t = dir.text("summary.json")) return Json::parse(*t, nullptr, false);
    return brief;
  } catch (const std::exception&) {
    return Json();
  }
}

// Runs `take` on rank 0, the sweep's writer; in an MPI job of several ranks every rank then
// learns whether it failed and throws too (rank 0 says why, the others end with its exit code).
// The others wait meanwhile, watching rank 0 (--rank-timeout), which keeps itself alive.
void take_on_writer(const SweepRequest& req, const std::function<void()>& take) {
  const bool writer = process_rank() == 0;
  std::exception_ptr failure;
  std::uint8_t kind = 0;  // 1: bad input, 2: a failure
  if (writer) {
    try {
      mpi::keep_alive_while(take, mpi::heartbeat_interval(req.rank_timeout));
    } catch (const ConfigError&) {
      failure = std::current_exception();
      kind = 1;
    } catch (...) {
      failure = std::current_exception();
      kind = 2;
    }
  }
  if (req.mpi && process_count() > 1) {
    const std::vector<mpi::Bytes> all = mpi::all_gather(mpi::Bytes{kind}, req.rank_timeout);
    const std::uint8_t rank0 = all.empty() || all[0].empty() ? 0 : all[0][0];
    if (!writer && rank0 == 1) throw ConfigError("rank 0 cannot write into " + req.out_dir);
    if (!writer && rank0 == 2) throw RuntimeError("rank 0 cannot write into " + req.out_dir);
  }
  if (failure) std::rethrow_exception(failure);
}

// ---------------------------------------------------------------------------------------------
// Diagnostics of the points

// The text of the override a diagnostic names ("--set[k] text" or "--set text"), or "".
std::string named_override(const std::string& file) {
  if (file.rfind("--set ", 0) == 0) return file.substr(6);
  if (file.rfind("--set[", 0) != 0) return {};
  const std::size_t close = file.find("] ");
  return close == std::string::npos ? std::string() : file.substr(close + 2);
}

// A problem of a point's value points at the value in the sweep file; its own key path and
// message follow. The experiment names each override by its text and its place in the list it
// was given (the file's `set`, the command line's, the point's): one of the file is named by
// its position, one of the command line by its place there (`--set[k] text`). A key an
// override added where the file has none (a misspelt `protocl.…`) is named by the file alone,
// with its key path, which leads back to the override too.
Diagnostic remap(Diagnostic d, const SweepPoint* point, const SweepSpec& spec, const std::vector<std::string>& cli_sets) {
  const std::string text = named_override(d.file);
  const bool by_text = !text.empty();
  if (!by_text && (d.line != 0 || d.path.empty())) return d;
  // For a diagnostic without a position: the override whose key path lies under d.path, in
  // the experiment file or (without its `agent.` prefix) in the agent file.
  auto under = [&](const std::string& override_text) {
    std::string path = path_of_override(override_text);
    if (d.file != spec.experiment_file) {
      if (path.rfind("agent.", 0) != 0) return false;
      path = path.substr(6);
    }
    return path == d.path ||
           (path.size() > d.path.size() && path.compare(0, d.path.size(), d.path) == 0 &&
            (path[d.path.size()] == '.' || path[d.path.size()] == '['));
  };
  auto matches = [&](const std::string& t) { return by_text ? t == text : under(t); };
  const SourceMark* m = nullptr;
  if (point != nullptr)
    for (const auto& [t, mark] : point->marks)
      if (m == nullptr && matches(t)) m = &mark;
  for (const auto& [t, mark] : spec.set_marks)
    if (m == nullptr && matches(t)) m = &mark;
  if (m == nullptr && by_text) {
    const auto it = std::find(cli_sets.begin(), cli_sets.end(), text);
    if (it != cli_sets.end()) d.file = override_label(text, static_cast<int>(it - cli_sets.begin()));
    return d;
  }
  if (m == nullptr) return d;
  if (!d.path.empty()) d.message = d.path + ": " + d.message;
  d.file = m->file;
  d.line = m->line;
  d.column = m->column;
  d.path = m->path;
  return d;
}

std::string points_text(const std::vector<std::size_t>& pts, const SweepSpec& spec) {
  if (pts.size() == 1) {
    const SweepPoint& p = spec.points[pts.front()];
    return "point " + std::to_string(p.index) + (p.values.empty() ? "" : ": " + p.label());
  }
  std::string out = "points";
  constexpr std::size_t kShown = 10;
  for (std::size_t i = 0; i < pts.size() && i < kShown; ++i) out += (i ? ", " : " ") + std::to_string(pts[i]);
  if (pts.size() > kShown) out += ", … (" + std::to_string(pts.size()) + " of " + std::to_string(spec.points.size()) + ")";
  return out;
}

// ---------------------------------------------------------------------------------------------
// Files

constexpr const char* kPlotScript = "sweep.py";

// The plot script's arguments after the directory.
std::vector<std::string> plot_args(const SweepSpec& spec) {
  std::vector<std::string> a{"--x", spec.plot_x};
  for (const auto& y : spec.plot_y) a.insert(a.end(), {"--y", y});
  for (const auto& k : spec.keys)
    if (k != spec.plot_x) a.insert(a.end(), {"--by", k});
  return a;
}

// As the experiment runner runs a protocol's script: a missing interpreter or matplotlib is a
// warning (returned), any other failure a RuntimeError.
std::string run_sweep_plot(const SweepSpec& spec, const std::string& dir, const SweepRequest& req) {
  return run_plot_script(
      PlotScript{kPlotScript, plot_args(spec), "sweep.png was not drawn", "sweep.csv in " + dir + " is complete"}, dir,
      plot_python(req.python), req.plot_dirs);
}

// A value of the sweep as YAML: the text read back (a list stays a list), else the text.
YAML::Node yaml_value(const std::string& text) {
  try {
    YAML::Node n = YAML::Load(text);
    if (n.IsDefined() && !n.IsNull()) return n;
  } catch (const YAML::Exception&) {
  }
  return YAML::Node(text);
}

std::string shell_quote(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-/=") == std::string::npos)
    return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string sweep_yaml(const SweepPlan& plan, const SweepRequest& req) {
  const SweepSpec& spec = plan.spec;
  YAML::Node n(YAML::NodeType::Map);
  n["name"] = spec.name;
  n["file"] = spec.file;
  n["experiment"] = spec.experiment_file;
  if (req.seed)
    n["seed"] = *req.seed;
  else if (spec.seed)
    n["seed"] = *spec.seed;
  for (const auto& s : spec.sets) n["set"].push_back(s);
  // The command line's overrides, as typed.
  for (const auto& s : req.sets) n["overrides"].push_back(s);
  if (req.seed) n["overrides"].push_back("--seed " + std::to_string(*req.seed));
  n["keys"] = YAML::Node(YAML::NodeType::Sequence);
  for (const auto& k : spec.keys) n["keys"].push_back(k);
  if (spec.summary_all) {
    n["summary"] = "all";
  } else {
    n["summary"] = YAML::Node(YAML::NodeType::Sequence);
    for (const auto& s : spec.summary) n["summary"].push_back(s);
  }
  if (spec.plot) {
    n["plot"]["x"] = spec.plot_x;
    for (const auto& y : spec.plot_y) n["plot"]["y"].push_back(y);
  } else {
    n["plot"] = false;
  }
  n["points"] = YAML::Node(YAML::NodeType::Sequence);
  for (const auto& p : spec.points) {
    YAML::Node pn(YAML::NodeType::Map);
    pn["point"] = p.index;
    pn["dir"] = p.dir;
    pn["values"] = YAML::Node(YAML::NodeType::Map);
    for (const auto& [k, v] : p.values) pn["values"][k] = yaml_value(v);
    n["points"].push_back(pn);
  }
  YAML::Emitter e;
  e << n;
  std::string head =
      "# The sweep as run. Each point is the experiment run as\n"
      "#   lida experiment <experiment> --out <DIR>/<dir> --set <set>... --set <overrides>... --set <key>=<value>...\n"
      "# into its own directory; every point uses the same seed (the experiment's, or `seed`)\n"
      "# unless `seed` is one of the keys. sweep.csv lists the completed points.\n";
  if (spec.plot) {
    head += "# sweep.png: python3 tools/plots/sweep.py <DIR>";
    for (const auto& a : plot_args(spec)) head += " " + shell_quote(a);
    head += "\n";
  }
  return head + e.c_str() + "\n";
}

}  // namespace

SweepPlan validate_sweep(const SweepRequest& req, Registry& registry) {
  ParsedSweep ps = read_sweep_file(req.file);
  SweepPlan plan;
  plan.spec = std::move(ps.spec);
  const SweepSpec& spec = plan.spec;
  Diagnostics diag = ps.diag;

  // The command line's overrides must not fight the swept keys either.
  for (std::size_t i = 0; i < req.sets.size(); ++i) {
    const std::string& s = req.sets[i];
    const std::string path = path_of_override(s);
    if (std::find(spec.keys.begin(), spec.keys.end(), path) != spec.keys.end())
      diag.add(Diagnostic{override_label(s, static_cast<int>(i)), 0, 0, path, "'" + path + "' is swept by " + spec.file + "; fix it or sweep it, not both"});
  }
  if (req.seed && std::find(spec.keys.begin(), spec.keys.end(), "seed") != spec.keys.end())
    diag.add(Diagnostic{"--seed " + std::to_string(*req.seed), 0, 0, "seed", "the seed is swept by " + spec.file});
  if (req.mpi && !mpi_built())
    diag.add(Diagnostic{"--mpi", 0, 0, "", "this lida was built without MPI (configure with -DLIDA_WITH_MPI=ON)"});
  if (!ps.usable) {
    diag.throw_if_any();
    throw ConfigError(req.file + ": the sweep has no points");
  }

  // Every point as `lida experiment` would check it, each problem once, with the points it concerns.
  std::vector<std::pair<Diagnostic, std::vector<std::size_t>>> found;
  std::map<std::string, std::size_t> where;  // formatted diagnostic → index in found
  const std::optional<std::uint64_t> seed = req.seed ? req.seed : spec.seed;
  for (const SweepPoint& pt : spec.points) {
    ExperimentRequest er;
    er.file = spec.experiment_file;
    er.out_dir = (fs::path(req.out_dir) / pt.dir).string();
    er.seed = seed;
    er.sets = spec.sets;
    er.sets.insert(er.sets.end(), req.sets.begin(), req.sets.end());
    for (auto& o : pt.overrides()) er.sets.push_back(std::move(o));
    er.threads = req.threads;
    er.mpi = req.mpi;
    er.rank_timeout = req.rank_timeout;
    er.plots = req.plots;
    er.overwrite = req.overwrite;
    er.resume = req.resume;
    er.progress = req.progress;
    er.stop = req.stop;
    er.stop_signal = req.stop_signal;
    er.log_sink = req.log_sink;
    er.logs = req.logs;
    er.python = req.python;
    er.plot_dirs = req.plot_dirs;

    std::vector<Diagnostic> ds;
    try {
      const SplitOverrides ov = split_experiment_overrides(er.sets, er.seed);
      const ExperimentSpec es = load_experiment(er.file, ov, registry);
      std::unique_ptr<Protocol> protocol = es.protocol->make_protocol();
      Diagnostics pd;
      protocol->configure(es.protocol_params, pd);
      pd.throw_if_any();
      const std::vector<ConditionConfig> conditions = build_conditions(es, *protocol, registry);
      const Json shape = summary_shape(*protocol, conditions);
      if (!shape.is_null()) {
        for (std::size_t i = 0; i < spec.summary.size(); ++i)
          if (std::string why = check_summary_path(shape, spec.summary[i]); !why.empty()) {
            const SourceMark& m = spec.summary_marks[i];
            ds.push_back(Diagnostic{m.file, m.line, m.column, m.path, why});
          }
        for (std::size_t i = 0; i < spec.plot_y.size(); ++i) {
          if (std::find(spec.summary.begin(), spec.summary.end(), spec.plot_y[i]) != spec.summary.end()) continue;
          if (std::string why = check_summary_path(shape, spec.plot_y[i]); !why.empty()) {
            const SourceMark& m = spec.plot_y_marks[i];
            ds.push_back(Diagnostic{m.file, m.line, m.column, m.path, why});
          }
        }
      }
    } catch (const ConfigError& e) {
      ds = e.diagnostics();
    }
    for (const auto& d0 : ds) {
      const Diagnostic d = remap(d0, &pt, spec, req.sets);
      const std::string key = d.format();
      auto [it, fresh] = where.emplace(key, found.size());
      if (fresh) found.emplace_back(d, std::vector<std::size_t>{});
      found[it->second].second.push_back(pt.index);
    }
    plan.requests.push_back(std::move(er));
  }
  for (auto& [d, pts] : found) {
    // A problem every point has is the experiment's (or the fixed overrides'), said once.
    if (pts.size() < spec.points.size()) d.message += " (" + points_text(pts, spec) + ")";
    diag.add(d);
  }
  diag.throw_if_any();
  return plan;
}

SweepOutcome run_sweep(const SweepRequest& req, Registry& registry, std::ostream& out, std::ostream& err) {
  const SweepPlan plan = validate_sweep(req, registry);
  const SweepSpec& spec = plan.spec;
  SweepOutcome result;
  result.name = spec.name;
  result.points_total = spec.points.size();

  // Rank 0 writes the sweep's files and prints; every rank runs every point (their units are
  // shared among the ranks by run_experiment).
  auto writer = [] { return process_rank() == 0; };
  // --resume: the sweep in DIR must be this one; its sweep.yaml stays as it is.
  std::optional<OutputLock> lock;  // rank 0 holds the directory until the sweep returns
  take_on_writer(req, [&] {
    // --resume: checked before the lock (which would make DIR) and again while holding it.
    if (req.resume) check_same_config(req.out_dir, "sweep.yaml", sweep_yaml(plan, req));
    lock.emplace(req.out_dir);
    if (req.resume) check_same_config(req.out_dir, "sweep.yaml", sweep_yaml(plan, req));
    claim_output_dir(req.out_dir, sweep_output_kind(registry), req.overwrite, req.resume);
  });
  FileOutputDir dir(req.out_dir);
  bool yaml_written = req.resume;
  auto write_yaml = [&] {
    if (yaml_written) return;
    yaml_written = true;
    if (writer()) dir.write_text("sweep.yaml", sweep_yaml(plan, req));
  };
  // With --mpi the ranks may only be known once the first point started MPI.
  if (!req.mpi || process_count() > 1) write_yaml();

  const bool show = req.progress != ProgressMode::kNone;
  if (show && writer()) {
    err << "sweep " << spec.name << ": " << spec.points.size() << " point" << (spec.points.size() == 1 ? "" : "s")
        << " of " << spec.experiment_file << ", output in " << req.out_dir << "\n";
    err.flush();
  }

  // The summary columns: the `summary` list, or every scalar of the completed points' summaries
  // (in the order first met); then the plotted paths not among them.
  std::vector<std::string> flat_columns;
  std::map<std::string, std::string> flat_names;  // flattened path → its column (renamed on a clash)
  std::vector<std::vector<std::pair<std::string, Json>>> values;  // per completed point: column → value
  auto summary_columns = [&] {
    std::vector<std::string> cols = spec.summary_all ? flat_columns : spec.summary;
    for (const auto& y : spec.plot_y) {
      auto it = flat_names.find(y);
      const std::string& col = it == flat_names.end() ? y : it->second;
      if (std::find(cols.begin(), cols.end(), col) == cols.end()) cols.push_back(col);
    }
    return cols;
  };

  // checks.csv: the checks of the completed points' summaries (rank 0 reads the summaries).
  std::vector<CheckTally> tallies;
  auto write_checks = [&] {
    if (tallies.empty()) return;
    result.checks = check_rows(tallies);
    if (writer()) dir.write_csv("checks.csv", check_columns(), result.checks);
  };

  auto write_csv = [&] {
    result.columns = {"point", "dir"};
    result.columns.insert(result.columns.end(), spec.keys.begin(), spec.keys.end());
    const std::vector<std::string> scols = summary_columns();
    result.columns.insert(result.columns.end(), scols.begin(), scols.end());
    result.rows.clear();
    for (std::size_t i = 0; i < values.size(); ++i) {
      const SweepPoint& p = spec.points[i];
      Json row = Json::object();
      row["point"] = p.index;
      row["dir"] = p.dir;
      for (const auto& k : spec.keys) {
        row[k] = Json();
        for (const auto& [key, v] : p.values)
          if (key == k) row[k] = v;
      }
      for (const auto& c : scols) row[c] = Json();
      for (const auto& [c, v] : values[i]) row[c] = v;
      result.rows.push_back(std::move(row));
    }
    if (writer()) dir.write_csv("sweep.csv", result.columns, result.rows);
  };

  // Whether to start no further point: the signal that asked for it (a stop without one counts
  // as SIGINT), 0 for none. In an MPI job the ranks decide together, since every rank must run
  // the same points (a rank alone would wait for the others forever), and take the same signal:
  // rank 0's, else the lowest rank's.
  auto stop_requested = [&]() -> int {
    int mine = 0;
    if (req.stop != nullptr && req.stop->load()) {
      const int s = req.stop_signal != nullptr ? req.stop_signal->load() : 0;
      mine = s > 0 && s < 256 ? s : SIGINT;
    }
    if (!req.mpi || process_count() < 2) return mine;
    for (const auto& b : mpi::all_gather(mpi::Bytes{static_cast<std::uint8_t>(mine)}, req.rank_timeout))
      if (!b.empty() && b[0] != 0) return b[0];
    return 0;
  };

  std::string resume_at;  // the point an interrupted sweep continues with
  for (std::size_t i = 0; i < spec.points.size(); ++i) {
    if (const int signal = stop_requested()) {
      result.interrupted = true;
      result.stop_signal = signal;
      resume_at = spec.points[i].dir;
      break;
    }
    const SweepPoint& pt = spec.points[i];
    ExperimentRequest er = plan.requests[i];
    // A point that had started resumes (or is found complete); one that had not starts afresh.
    std::error_code ec;
    er.resume = req.resume && fs::is_regular_file(fs::path(er.out_dir) / "effective_config.yaml", ec);
    const std::string what = pt.dir + (pt.values.empty() ? "" : " (" + pt.label() + ")");
    if (show && writer()) {
      err << "sweep " << spec.name << ": point " << i + 1 << "/" << spec.points.size() << ": " << what << "\n";
      err.flush();
    }
    std::ostringstream point_out;  // the experiment's own listing: the sweep prints one line instead
    ExperimentOutcome o;
    try {
      o = run_experiment(er, registry, point_out, err);
    } catch (const ConfigError& e) {
      // Checks a protocol can make only when it runs (e.g. a truth channel of the world).
      std::vector<Diagnostic> ds;
      for (const auto& d : e.diagnostics()) {
        Diagnostic x = remap(d, &pt, spec, req.sets);
        x.message += " (" + what + ")";
        ds.push_back(std::move(x));
      }
      throw ConfigError(ds);
    } catch (const std::exception& e) {
      throw RuntimeError(what + ": " + e.what());
    }
    write_yaml();
    if (o.interrupted) {
      result.interrupted = true;
      result.stop_signal = o.stop_signal;
      resume_at = pt.dir;
      if (writer())
        out << what << ": interrupted after " << o.trials_done << "/" << o.trials_total << " trials (not in sweep.csv; "
            << "its completed trials are in " << dir.path(pt.dir) << ")\n";
      break;
    }
    if (writer()) {
      Json summary = o.summary;
      const std::string sfile = (fs::path(er.out_dir) / "summary.json").string();
      std::error_code ec;
      if (fs::is_regular_file(sfile, ec)) {
        std::ifstream in(sfile, std::ios::binary);
        std::stringstream ss;
        ss << in.rdbuf();
        summary = Json::parse(ss.str(), nullptr, false);
        if (summary.is_discarded()) throw RuntimeError(what + ": cannot read " + sfile + " as JSON");
      }
      std::vector<std::pair<std::string, Json>> row;
      if (spec.summary_all) {
        for (auto& [path, v] : flatten_summary(summary)) {
          auto it = flat_names.find(path);
          if (it == flat_names.end()) {
            const bool clash = path == "point" || path == "dir" ||
                               std::find(spec.keys.begin(), spec.keys.end(), path) != spec.keys.end();
            it = flat_names.emplace(path, clash ? "summary." + path : path).first;
            flat_columns.push_back(it->second);
          }
          row.emplace_back(it->second, std::move(v));
        }
        for (const auto& y : spec.plot_y)
          if (flat_names.find(y) == flat_names.end()) row.emplace_back(y, summary_value(summary, y));
      } else {
        for (const auto& c : summary_columns()) row.emplace_back(c, summary_value(summary, c));
      }
      values.push_back(std::move(row));
      tally_checks(summary, tallies);
    } else {
      values.emplace_back();
    }
    ++result.points_done;
    write_csv();
    write_checks();
    if (writer() && o.already_complete)
      out << what << ": complete before (--resume), " << dir.path(pt.dir) << "\n";
    else if (writer())
      out << what << ": " << o.trials_done << "/" << o.trials_total << " trials in " << format_fixed(o.seconds, 1)
          << " s, " << dir.path(pt.dir) << "\n";
  }
  write_yaml();
  if (values.empty()) write_csv();  // the header alone: nothing completed

  // The other ranks wait for the plot (watching rank 0), rather than in MPI_Finalize, which
  // has no timeout.
  bool drawn = false;
  if (spec.plot && req.plots && !values.empty())
    take_on_writer(req, [&] {
      result.plot_warning = run_sweep_plot(spec, req.out_dir, req);
      drawn = result.plot_warning.empty();
    });
  if (writer()) {
    // Only what this run wrote (the directory may hold an older sweep's files).
    result.files = dir.written();
    if (drawn) result.files.emplace_back("sweep.png");
    out << "sweep " << spec.name << ": " << result.points_done << "/" << result.points_total << " points"
        << (result.interrupted ? " (interrupted: the completed points are kept)" : "") << "\n";
    if (result.interrupted && !resume_at.empty())
      out << "resume: the same command with --resume keeps the completed points and continues with " << resume_at
          << "\n";
    for (const auto& f : result.files) out << "  " << dir.path(f) << "\n";
    for (const auto& t : tallies) out << "checks: " << check_line(t) << "\n";
    if (!result.plot_warning.empty()) err << "lida: warning: " << result.plot_warning << "\n";
  }
  return result;
}

int sweep_main(const SweepRequest& req, Registry& registry, std::ostream& out, std::ostream& err) {
  try {
    const SweepOutcome r = run_sweep(req, registry, out, err);
    return r.interrupted ? interrupt_exit_code(r.stop_signal) : 0;
  } catch (const ConfigError& e) {
    // In an MPI job every rank fails alike (run_experiment rethrows rank 0's failure on the
    // others); rank 0 says so.
    if (process_rank() == 0) {
      err << "lida: configuration error" << (e.diagnostics().size() > 1 ? "s" : "") << ":\n";
      for (const auto& d : e.diagnostics()) err << "  " << d.format() << "\n";
    }
    return 2;
  } catch (const std::exception& e) {
    if (process_rank() == 0) err << "lida: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace lida
