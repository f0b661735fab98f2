#include "lida/experiment/runner.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>
#include <thread>

#include <spdlog/sinks/stdout_sinks.h>

#include "lida/agent.hpp"
#include "lida/experiment/distributed.hpp"
#include "lida/experiment/experiment_file.hpp"
#include "lida/experiment/output_dir.hpp"
#include "lida/experiment/output_lock.hpp"
#include "lida/experiment/plot_scripts.hpp"
#include "lida/experiment/trial_traces.hpp"
#include "lida/experiment/unit_store.hpp"
#include "lida/format.hpp"
#include "mpi_runner.hpp"
#include "units.hpp"

namespace lida {
namespace fs = std::filesystem;

namespace {

using detail::Prepared;
using detail::UnitPool;
using detail::UnitRunnerImpl;
using detail::UnitSlot;
using detail::UnitStopped;
using detail::agree_on_setup;
using detail::error_from_json;
using detail::send_verdict;
using detail::serve_units;
using detail::wait_for_verdict;
using detail::with_rank;
using detail::work_for_rank0;

Prepared prepare(const ExperimentRequest& req, Registry& registry) {
  Prepared p;
  PreparedExperiment e0 = prepare_experiment(req.file, split_experiment_overrides(req.sets, req.seed), registry);
  p.spec = std::move(e0.spec);
  p.protocol = std::move(e0.protocol);
  p.conditions = std::move(e0.conditions);

  for (std::size_t c = 0; c < p.conditions.size(); ++c) {
    const std::size_t n = p.protocol->units(c);
    p.trials_total += n * p.protocol->trials_per_unit(c);
    for (std::size_t u = 0; u < n; ++u) {
      UnitSlot s;
      s.condition = c;
      s.unit = u;
      p.slots.push_back(std::move(s));
    }
  }

  if (!req.trace_trials.empty()) {
    if (req.mpi) throw ConfigError("--trace-trials: not with --mpi (the traces are written where the units run)");
    std::vector<std::string> labels;
    for (const auto& c : p.conditions) labels.push_back(c.label);
    std::vector<std::pair<std::size_t, std::size_t>> units;
    for (const auto& s : p.slots) units.emplace_back(s.condition, s.unit);
    p.traced = resolve_trace_trials(req.trace_trials, *p.protocol, p.spec.protocol_type, labels, units, p.spec.seed);
  }

  YAML::Node eff = p.spec.to_yaml();
  eff["units"] = p.slots.size();
  eff["trials"] = p.trials_total;
  for (const auto& c : p.conditions) {
    YAML::Node cn(YAML::NodeType::Map);
    cn["label"] = c.label;
    cn["overrides"] = YAML::Node(YAML::NodeType::Sequence);
    for (const auto& o : c.overrides) cn["overrides"].push_back(o);
    cn["agent"] = c.agent.to_yaml();
    eff["conditions"].push_back(cn);
  }
  tidy_numbers(eff);
  YAML::Emitter e;
  e << eff;
  p.effective_config =
      "# The experiment as run: every default filled in, and the agent configuration of each\n"
      "# condition. Each unit's agent seed is derived from `seed` and the unit's index.\n" +
      std::string(e.c_str()) + "\n";
  return p;
}

std::string read_text(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw RuntimeError("cannot read " + file);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void print_summary_value(std::ostream& out, const std::string& indent, const std::string& key, const Json& v) {
  if (v.is_object()) {
    out << indent << key << ":\n";
    for (const auto& [k, x] : v.items()) print_summary_value(out, indent + "  ", k, x);
    return;
  }
  out << indent << key << ": " << (v.is_string() ? v.get<std::string>() : v.dump()) << "\n";
}

}  // namespace

ExperimentOutcome run_experiment(const ExperimentRequest& req, Registry& registry, std::ostream& out, std::ostream& err) {
  if (req.mpi) start_mpi(req.rank_timeout);
  const bool distributed = req.mpi && process_count() > 1;
  const int rank = distributed ? process_rank() : 0;

  Prepared p;
  std::optional<OutputLock> lock;  // held by rank 0 (the only writer) until the run returns
  std::optional<FileOutputDir> dir;
  std::optional<UnitStore> store;  // rank 0
  bool already_complete = false;
  std::size_t resumed = 0, resumed_trials = 0;
  auto setup = [&] {
    p = prepare(req, registry);
    if (rank != 0) return;
    // --resume checks DIR before the lock (which would make DIR: "nothing to resume" leaves no
    // trace) and again once it holds it (no other run can change DIR then).
    if (req.resume) check_same_config(req.out_dir, "effective_config.yaml", p.effective_config);
    lock.emplace(req.out_dir);
    if (req.resume) check_same_config(req.out_dir, "effective_config.yaml", p.effective_config);
    claim_output_dir(req.out_dir, experiment_output_kind(registry), req.overwrite, req.resume);
    dir.emplace(req.out_dir);
    store.emplace(req.out_dir);
    if (!req.resume) {
      store->remove();  // another run's units, if an earlier run into DIR was not completed
      dir->write_text("effective_config.yaml", p.effective_config);
    } else if (!store->exists() && fs::is_regular_file(dir->path("summary.json"))) {
      already_complete = true;
      for (auto& s : p.slots) s.saved = true;
      for (const TracedTrial& t : p.traced)
        if (!fs::is_regular_file(dir->path(t.file)))
          throw ConfigError("--trace-trials " + t.spec + ": the run in " + req.out_dir +
                            " is complete and --resume runs nothing; its trace is not in " + dir->path("traces") +
                            " (trace it into another directory)");
    } else if (store->exists()) {
      // A kept unit with a chosen trial whose trace is missing runs again (its rows come out the same).
      auto untraced = [&](const UnitSlot& s) {
        return std::any_of(p.traced.begin(), p.traced.end(), [&](const TracedTrial& t) {
          return t.slot == static_cast<std::size_t>(&s - p.slots.data()) && !fs::is_regular_file(dir->path(t.file));
        });
      };
      for (auto& s : p.slots)
        if (untraced(s)) {
          continue;
        } else if (std::optional<UnitRecord> r = store->load(s.condition, s.unit)) {
          s.tables = std::move(r->tables);
          s.trials_done = r->trials;
          s.fault = std::move(r->fault);
          s.saved = true;
          ++resumed;
          resumed_trials += s.trials_done;
        }
      // The interrupted run's result files: this run writes its own.
      for (const auto& name : store->outputs())
        if (name != "effective_config.yaml" && name.find('/') == std::string::npos && name != "." && name != "..") {
          std::error_code ec;
          fs::remove(dir->path(name), ec);
          if (ec) throw RuntimeError("cannot remove " + dir->path(name) + ": " + ec.message());
        }
    }
    if (!already_complete) store->create();
    if (!p.traced.empty() && !already_complete) {
      std::error_code ec;
      fs::create_directories(dir->path("traces"), ec);
      if (ec) throw RuntimeError("cannot create " + dir->path("traces") + ": " + ec.message());
    }
  };
  if (distributed)
    agree_on_setup(setup, p, req.rank_timeout, err);
  else
    setup();
  const ExperimentSpec& spec = p.spec;
  const std::vector<ConditionConfig>& conditions = p.conditions;
  std::vector<UnitSlot>& slots = p.slots;

  ExperimentOutcome result;
  result.name = spec.name;
  result.trials_total = p.trials_total;

  result.units_resumed = resumed;
  result.already_complete = already_complete;

  const unsigned threads = std::max(1u, std::min<unsigned>(req.threads, static_cast<unsigned>(std::max<std::size_t>(1, slots.size()))));
  Progress progress(rank == 0 && !already_complete ? req.progress : ProgressMode::kNone, err, result.trials_total);
  const std::string per_process = std::to_string(threads) + " thread" + (threads == 1 ? "" : "s");
  const std::string workers = distributed ? std::to_string(process_count()) + " ranks × " + per_process : per_process;
  progress.begin("experiment " + spec.name + ": " + std::to_string(result.trials_total) + " trials in " +
                 std::to_string(slots.size()) + " units (" + std::to_string(conditions.size()) + " condition" +
                 (conditions.size() == 1 ? "" : "s") + ") on " + workers + ", output in " + req.out_dir +
                 (req.resume ? " (resumed: " + std::to_string(resumed) + " of " + std::to_string(slots.size()) +
                                   " units done before)"
                             : ""));
  progress.done_before(resumed_trials);

  spdlog::sink_ptr sink = req.log_sink ? req.log_sink : std::make_shared<spdlog::sinks::stderr_sink_mt>();
  std::atomic<bool> failed{false};
  std::atomic<bool> stop_elsewhere{false};
  auto stop = [&] { return failed.load() || stop_elsewhere.load() || (req.stop != nullptr && req.stop->load()); };

  // Rank 0: a unit's result is in; one that ran to its end is kept for --resume.
  std::atomic<std::size_t> kept{0};
  auto keep = [&](std::size_t g) {
    UnitSlot& slot = slots[g];
    if (!store || slot.saved || !unit_finished(slot)) return;
    try {
      store->save(UnitRecord{slot.condition, slot.unit, slot.trials_done, slot.fault, slot.tables});
      ++kept;
    } catch (...) {
      slot.error = std::current_exception();
      failed = true;
    }
  };

  auto run_slot = [&](std::size_t g) {
    UnitSlot& slot = slots[g];
    try {
      const UnitSeeds seeds = unit_seeds(spec.seed, g);
      AgentConfig cfg = conditions[slot.condition].agent;
      cfg.seed = seeds.agent_seed;
      req.logs.apply_to(cfg.logging.levels);
      Agent agent(cfg, registry, sink);
      std::unique_ptr<Protocol> unit_protocol = configured_protocol(spec);
      UnitRunnerImpl runner(agent, seeds.protocol_rng, spec.seed, slot.condition, conditions[slot.condition].label, slot,
                            stop, progress);
      std::vector<const TracedTrial*> traced;
      for (const TracedTrial& t : p.traced)
        if (t.slot == g) traced.push_back(&t);
      if (!traced.empty()) runner.trace_trials(std::move(traced), req.out_dir, spec.name, req.trace_world);
      try {
        unit_protocol->run_unit(slot.unit, runner);
      } catch (const UnitStopped&) {
      }
      agent.stop();
      runner.end_trace();
    } catch (const RuntimeError& e) {
      // Name where it happened: the condition, the unit and the trial (the world names the tick).
      const std::string where = "condition '" + conditions[slot.condition].label + "', unit " + std::to_string(slot.unit) +
                                ", trial " + std::to_string(slot.trials_begun) + ": ";
      if (spec.on_fault == "continue") {
        slot.fault = where + e.what();  // the unit ends; its completed trials stay
      } else {
        slot.error = std::make_exception_ptr(RuntimeError(where + e.what()));
        failed = true;
      }
    } catch (...) {
      slot.error = std::current_exception();
      failed = true;
    }
    if (rank == 0) keep(g);
  };

  std::string lost;  // rank 0: why it gave up on a silent rank ("" when it did not)
  int stop_signal_elsewhere = 0;  // rank 0: the signal another rank reported (UnitPool)
  if (!distributed) {
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
      while (!stop()) {
        const std::size_t g = next.fetch_add(1);
        if (g >= slots.size()) break;
        if (!slots[g].saved) run_slot(g);
      }
    };
    if (threads == 1) {
      worker();
    } else {
      std::vector<std::thread> pool;
      for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
      for (auto& t : pool) t.join();
    }
  } else {
    UnitPool pool{slots,    threads, run_slot, stop,           failed, stop_elsewhere, stop_signal_elsewhere,
                  progress, keep,    req.rank_timeout};
    // A failure here (not in a unit: those are results) leaves the ranks unable to agree on an
    // end; ending the whole job is the way not to leave any of them waiting.
    Json verdict;
    try {
      if (rank == 0) {
        lost = serve_units(pool, err);
      } else {
        work_for_rank0(pool, req);
        verdict = wait_for_verdict(req.rank_timeout);
      }
    } catch (const std::exception& e) {
      mpi::abort_job(std::string("internal error while running the units: ") + e.what());
    } catch (...) {
      mpi::abort_job("internal error while running the units: an exception of unknown type");
    }
    if (rank != 0) {
      result.trials_done = verdict.at("trials_done").get<std::size_t>();
      result.interrupted = verdict.at("interrupted").get<bool>();
      result.stop_signal = verdict.value("stop_signal", 0);
      if (verdict.contains("summary")) result.summary = verdict.at("summary");
      result.seconds = progress.elapsed();
      if (verdict.contains("error")) std::rethrow_exception(error_from_json(verdict.at("error"), -1));
      return result;
    }
  }

  // Rank 0 (or the only process): merge, write, plot and print.
  auto finish = [&] {
    if (already_complete) {
      // Nothing ran: the files in DIR are those of the completed run.
      result.trials_done = result.trials_total;
      result.summary = Json::parse(read_text(dir->path("summary.json")), nullptr, false);
      if (result.summary.is_discarded()) throw RuntimeError("cannot read " + dir->path("summary.json") + " as JSON");
      result.files = list_output_files(req.out_dir);
      out << "experiment " << spec.name << ": already complete in " << req.out_dir
          << " (--resume: no unit was run and no file was written)\n";
      return;
    }
    result.trials_done = progress.done();
    const bool stopped_here = req.stop != nullptr && req.stop->load();
    result.interrupted = (stopped_here || stop_elsewhere.load()) && !failed.load() &&
                         result.trials_done < result.trials_total;
    // This process's own signal first: a rank's report may have come before it, but rank 0 was
    // stopped by its own anyway.
    if (result.interrupted)
      result.stop_signal = stopped_here ? (req.stop_signal != nullptr ? req.stop_signal->load() : 0) : stop_signal_elsewhere;
    result.units_saved = resumed + kept.load();
    const std::string resume_hint = std::to_string(result.units_saved) + " of " + std::to_string(slots.size()) +
                                    " units are saved in " + store->path() + "; the same command with --resume runs the other " +
                                    std::to_string(slots.size() - result.units_saved);
    if (failed) {
      progress.finish(true);
      if (result.units_saved > 0) err << "lida: note: " << resume_hint << "\n";
      for (const auto& s : slots)
        if (s.error) std::rethrow_exception(distributed ? with_rank(s.error, s.rank) : s.error);
    }
    progress.finish(result.interrupted);

    ExperimentData data;
    data.interrupted = result.interrupted;
    if (result.interrupted) data.interrupted_reason = lost;
    data.seed = spec.seed;
    for (const auto& c : conditions) data.condition_labels.push_back(c.label);
    for (auto& s : slots)
      for (auto& [table, rows] : s.tables) {
        auto& dst = data.tables[table];
        dst.insert(dst.end(), std::make_move_iterator(rows.begin()), std::make_move_iterator(rows.end()));
      }
    result.summary = p.protocol->write_outputs(data, *dir);
    Json faults = Json::array();
    for (const auto& s : slots)
      if (!s.fault.empty())
        faults.push_back(Json{{"condition", conditions[s.condition].label}, {"unit", s.unit}, {"error", s.fault}});
    if (!faults.empty()) {
      dir->write_json("faults.json", faults);
      err << "lida: warning: " << faults.size() << " unit" << (faults.size() == 1 ? "" : "s")
          << " stopped on a runtime failure (on_fault: continue); see " << dir->path("faults.json") << "\n";
    }

    const std::vector<std::string> before_plots = list_output_files(req.out_dir);
    const std::string script = p.protocol->plot_script();
    if (spec.plots && req.plots && !script.empty())
      result.plot_warning = run_plot_script(
          PlotScript{script, {}, "no plots were drawn", "the data files in " + req.out_dir + " are complete"}, req.out_dir,
          plot_python(req.python), req.plot_dirs);
    result.files = list_output_files(req.out_dir);
    // Complete: every unit ran to its end, so nothing is left to resume.
    if (std::all_of(slots.begin(), slots.end(), [](const UnitSlot& s) { return detail::unit_finished(s); })) {
      store->remove();
      result.units_saved = 0;
    } else {
      // What this run wrote (the plot script's files are those that appeared while it ran).
      std::vector<std::string> outputs = dir->written();
      for (const auto& f : result.files)
        if (!std::binary_search(before_plots.begin(), before_plots.end(), f) &&
            std::find(outputs.begin(), outputs.end(), f) == outputs.end())
          outputs.push_back(f);
      store->save_outputs(outputs);
    }
    result.seconds = progress.elapsed();

    out << "experiment " << spec.name << ": " << result.trials_done << "/" << result.trials_total << " trials, "
        << conditions.size() << " condition" << (conditions.size() == 1 ? "" : "s") << ", " << slots.size() << " units"
        << (result.interrupted ? " (interrupted: the completed trials are kept)" : "") << "\n";
    if (result.interrupted) out << "resume: " << resume_hint << "\n";
    for (const auto& f : result.files) out << "  " << dir->path(f) << "\n";
    if (!result.plot_warning.empty()) err << "lida: warning: " << result.plot_warning << "\n";
    if (result.summary.is_object())
      for (const auto& [k, v] : result.summary.items()) print_summary_value(out, "", k, v);
  };
  if (!distributed) {
    finish();
    return result;
  }
  // The other ranks wait meanwhile, watching rank 0: it keeps itself alive for them.
  const auto heartbeat = mpi::heartbeat_interval(req.rank_timeout);
  if (!lost.empty()) {
    // The lost rank waits for no verdict and MPI_Finalize would wait for it: end the job here.
    try {
      mpi::keep_alive_while(finish, heartbeat);
    } catch (...) {
      report_experiment_error(std::current_exception(), req, err);
    }
    mpi::end_job(1);
  }
  try {
    mpi::keep_alive_while(finish, heartbeat);
  } catch (...) {
    send_verdict(std::current_exception(), result, req.rank_timeout);
    throw;
  }
  send_verdict(nullptr, result, req.rank_timeout);
  return result;
}

int report_experiment_error(const std::exception_ptr& error, const ExperimentRequest& req, std::ostream& err) {
  if (!error) return 0;
  const bool quiet = req.mpi && process_rank() != 0;  // rank 0 reports the job's failure
  try {
    std::rethrow_exception(error);
  } catch (const ConfigError& e) {
    if (!quiet) {
      err << "lida: configuration error" << (e.diagnostics().size() > 1 ? "s" : "") << ":\n";
      for (const auto& d : e.diagnostics()) err << "  " << d.format() << "\n";
    }
    return 2;
  } catch (const std::exception& e) {
    if (!quiet) err << "lida: error: " << e.what() << "\n";
    return 1;
  } catch (...) {
    if (!quiet) err << "lida: error: an exception of unknown type\n";
    return 1;
  }
}

namespace {

// The checks a protocol's summary reports as failed (for --strict): the names of the entries of
// `checks` that are "fail" or have `passed: false`; "passed" alone when only `passed` is false.
std::vector<std::string> failed_checks(const Json& summary) {
  std::vector<std::string> names;
  if (!summary.is_object()) return names;
  auto checks = summary.find("checks");
  if (checks != summary.end() && checks->is_object())
    for (const auto& [name, c] : checks->items()) {
      const bool failed = (c.is_string() && c.get<std::string>() == "fail") ||
                          (c.is_object() && c.contains("passed") && c.at("passed").is_boolean() && !c.at("passed").get<bool>());
      if (failed) names.push_back(name);
    }
  auto passed = summary.find("passed");
  if (names.empty() && passed != summary.end() && passed->is_boolean() && !passed->get<bool>()) names.push_back("passed");
  return names;
}

}  // namespace

int experiment_main(const ExperimentRequest& req, Registry& registry, std::ostream& out, std::ostream& err) {
  try {
    const ExperimentOutcome r = run_experiment(req, registry, out, err);
    if (r.interrupted) return interrupt_exit_code(r.stop_signal);
    if (req.strict) {
      const std::vector<std::string> failed = failed_checks(r.summary);
      if (!failed.empty()) {
        if (!(req.mpi && process_rank() != 0)) {
          err << "lida: --strict: not passed:";
          for (std::size_t i = 0; i < failed.size(); ++i) err << (i ? ", " : " ") << failed[i];
          err << "\n";
        }
        return 3;
      }
    }
    return 0;
  } catch (const std::exception&) {
    return report_experiment_error(std::current_exception(), req, err);
  }
}

}  // namespace lida
