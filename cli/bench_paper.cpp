// `lida bench paper`: what the agent costs on top of the physics. The same trials of an
// experiment run twice: through the full agent (every module, every tick), and as bare
// physics, a world of the same configuration replaying the agent's recorded resets and motor
// commands with no cognition at all. The ratio of the two times is the agent's overhead.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <ostream>
#include <sstream>

#include <lida/agent.hpp>
#include <lida/experiment/experiment_file.hpp>

#include "bench_paper.hpp"

namespace lida::cli {
namespace {

namespace fs = std::filesystem;

double now_s() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

// Thrown by trial_done() once a condition's share of the trials is done.
struct EnoughTrials {};

class BenchRunner final : public UnitRunner {
 public:
  BenchRunner(Agent& agent, Rng rng, std::uint64_t seed, std::size_t condition, const std::string& label,
              std::size_t& trials_left)
      : agent_(agent), rng_(rng), seed_(seed), condition_(condition), label_(label), left_(trials_left) {}
  Agent& agent() override { return agent_; }
  Rng& rng() override { return rng_; }
  std::uint64_t experiment_seed() const override { return seed_; }
  std::size_t condition() const override { return condition_; }
  const std::string& condition_label() const override { return label_; }
  void begin_trial(const TrialSettings& settings, bool clear_ltm) override {
    if (clear_ltm) clear_long_term_memory(agent_);
    agent_.reset_trial(settings);
  }
  void record(const std::string&, Json) override {}
  bool interrupted() const override { return false; }
  void trial_done() override {
    ++done_;
    if (--left_ == 0) throw EnoughTrials{};
  }
  std::size_t done() const { return done_; }

 private:
  Agent& agent_;
  Rng rng_;
  std::uint64_t seed_;
  std::size_t condition_;
  const std::string& label_;
  std::size_t& left_;
  std::size_t done_ = 0;
};

// One unit of work as the bench runs it: which condition and unit, how many trials it may
// run, and what the agent did to its world.
struct BenchUnit {
  std::size_t condition = 0;
  std::size_t unit = 0;
  std::size_t budget = 0;  // trials
  std::size_t trials = 0;  // run
  WorldTape tape;
  std::vector<double> final_truth;
};

// Equal element by element, bit for bit (a NaN equals a NaN).
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

}  // namespace

PaperBenchResult bench_paper(const PaperBenchRequest& req, Registry& registry) {
  std::string file = req.experiment;
  if (file.empty()) {
    file = "config/experiments/paper.yaml";
    std::error_code ec;
    if (!fs::exists(file, ec))
      throw ConfigError("lida bench paper: no " + file + " in the current directory; name the experiment with --experiment");
  }
  const PreparedExperiment prepared = prepare_experiment(file, split_experiment_overrides(req.sets, req.seed), registry);
  const ExperimentSpec& spec = prepared.spec;
  const Protocol* protocol = prepared.protocol.get();
  const std::vector<ConditionConfig>& conditions = prepared.conditions;
  for (const auto& c : conditions)
    if (!c.agent.world.present)
      throw ConfigError("lida bench paper: condition '" + c.label + "' has no world: there is no physics to compare with");

  // Each condition's share of the trials, in proportion to its share of the experiment; its
  // units in order (the unit index also derives the seeds, exactly as `lida experiment` does).
  std::vector<std::size_t> totals;
  std::size_t total = 0;
  for (std::size_t c = 0; c < conditions.size(); ++c) {
    totals.push_back(protocol->units(c) * protocol->trials_per_unit(c));
    total += totals.back();
  }
  if (total == 0) throw ConfigError("lida bench paper: the experiment has no trials");
  std::vector<BenchUnit> units;
  std::size_t global = 0;
  std::size_t assigned = 0;
  for (std::size_t c = 0; c < conditions.size(); ++c) {
    std::size_t want = c + 1 == conditions.size()
                           ? req.trials - std::min(req.trials, assigned)
                           : static_cast<std::size_t>(std::llround(static_cast<double>(req.trials) *
                                                                   static_cast<double>(totals[c]) / static_cast<double>(total)));
    want = std::min(want, totals[c]);
    assigned += want;
    const std::size_t per = protocol->trials_per_unit(c);
    for (std::size_t u = 0; u < protocol->units(c); ++u, ++global) {
      if (want == 0 || per == 0) continue;
      BenchUnit b;
      b.condition = c;
      b.unit = global;
      b.budget = std::min(want, per);
      want -= b.budget;
      units.push_back(std::move(b));
    }
  }

  // One unit through the agent: returns the seconds spent running it (agent construction
  // excluded) and fills its tape and final ground truth.
  auto agent_run = [&](BenchUnit& b) {
    const UnitSeeds seeds = unit_seeds(spec.seed, b.unit);
    AgentConfig cfg = conditions[b.condition].agent;
    cfg.seed = seeds.agent_seed;
    Agent agent(cfg, registry, req.log_sink);
    std::unique_ptr<Protocol> p = configured_protocol(spec);
    std::size_t left = b.budget;
    BenchRunner runner(agent, seeds.protocol_rng, spec.seed, b.condition, conditions[b.condition].label, left);
    b.tape.clear();
    agent.record_world(&b.tape);
    // The unit index within its condition, as the protocol numbers them.
    std::size_t first = 0;
    for (std::size_t c = 0; c < b.condition; ++c) first += protocol->units(c);
    const double t0 = now_s();
    try {
      p->run_unit(b.unit - first, runner);
    } catch (const EnoughTrials&) {
    }
    agent.stop();
    const double seconds = now_s() - t0;
    agent.record_world(nullptr);
    b.trials = runner.done();
    agent.world()->truth(b.final_truth);
    return seconds;
  };

  PaperBenchResult r;
  r.experiment = spec.name;
  // Pass 1 warms every cache (the youBot's grasped starts) and records the tapes.
  for (BenchUnit& b : units) agent_run(b);
  // The bare physics: a world per unit, configured like the agent's, replaying its tape.
  auto bare_world = [&](const BenchUnit& b) {
    const AgentConfig& cfg = conditions[b.condition].agent;
    std::unique_ptr<World> w = cfg.world.registered->make_world();
    Diagnostics diag;
    w->configure(cfg.world.params, diag);
    diag.throw_if_any();
    return w;
  };
  std::vector<BenchUnit> again = units;
  std::vector<std::vector<double>> replayed(units.size());
  // Unit by unit, the replay and the agent run alternate, so that a change in the machine's
  // load during the bench reaches both timings alike.
  for (int rep = 0; rep < std::max(1, req.repeats); ++rep) {
    double physics = 0.0, agent = 0.0;
    for (std::size_t i = 0; i < units.size(); ++i) {
      std::unique_ptr<World> w = bare_world(units[i]);
      const double t0 = now_s();
      units[i].tape.replay(*w);
      physics += now_s() - t0;
      w->truth(replayed[i]);
      agent += agent_run(again[i]);
    }
    r.physics_s.push_back(physics);
    r.agent_s.push_back(agent);
  }
  // The replay went through exactly the agent's world states, and the agent ran the same
  // trials every time.
  r.identical = true;
  for (std::size_t i = 0; i < units.size(); ++i) {
    r.identical = r.identical && same_bits(replayed[i], units[i].final_truth) &&
                  again[i].tape.entries == units[i].tape.entries && same_bits(again[i].final_truth, units[i].final_truth);
    r.trials += units[i].trials;
    r.ticks += units[i].tape.advances();
  }
  return r;
}

namespace {
double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

std::string format_paper_bench(const PaperBenchResult& r) {
  const double a = median(r.agent_s);
  const double p = median(r.physics_s);
  std::ostringstream os;
  os << std::fixed << std::setprecision(3);
  os << "agent_s=" << a << " physics_s=" << p << " overhead_ratio=" << (p > 0 ? a / p : 0.0)
     << " overhead_pct=" << std::setprecision(1) << (p > 0 ? 100.0 * (a - p) / p : 0.0) << " trials=" << r.trials
     << " ticks=" << r.ticks << " repeats=" << r.agent_s.size() << " replay_identical=" << (r.identical ? "yes" : "no")
     << " experiment=" << r.experiment << "\n";
  return os.str();
}

}  // namespace lida::cli
