// The trial runner of the dong2015 protocol: its configuration, its conditions and units, and
// what one unit does on the agent (the trials of an exp1 block or of an exp2 sequence and its
// probe), recorded as rows of the tables `trials` and `probe`.

#include "lida/protocols/dong2015.hpp"

#include <cmath>
#include <limits>
#include <map>

#include <lida/agent.hpp>
#include <lida/format.hpp>

#include "dong2015_internal.hpp"

namespace lida::dong2015 {

namespace {

const char* experiment_name(Experiment e) {
  switch (e) {
    case Experiment::kExp1: return kExp1;
    case Experiment::kExp2: return kExp2;
    case Experiment::kExp2Control: return kExp2Control;
  }
  return "?";
}

// The estimate of one control step and the actual height at the moment it was emitted.
struct Sample {
  double estimate = 0.0;
  double actual = 0.0;
  std::optional<double> eta;
};

// Collects a trial's `trial_eta` event and its `estimate` events by lift tick. The actual tip
// height is read from the world when the estimate is emitted: the world advances after the
// tick's tasks, so both refer to the same instant.
class LiftSink final : public EventSink {
 public:
  LiftSink(const World& world, std::string field, std::string truth)
      : world_(world), field_(std::move(field)), truth_(std::move(truth)) {}

  bool wants(const std::string& kind) const override { return kind == "trial_eta" || kind == "estimate"; }

  void on_event(const Event& e) override {
    if (e.kind == "trial_eta") {
      if (!trial_eta_) trial_eta_ = e.data;
      return;
    }
    if (e.kind != "estimate") return;
    auto value = e.data.find(field_);
    auto lift = e.data.find("lift_ticks");
    if (value == e.data.end() || !value->is_number()) {
      if (bad_.empty()) bad_ = "an 'estimate' event at tick " + std::to_string(e.tick) + " has no number '" + field_ + "': " + e.data.dump();
      return;
    }
    if (lift == e.data.end() || !lift->is_number() || lift->get<double>() != std::floor(lift->get<double>())) {
      if (bad_.empty()) bad_ = "an 'estimate' event at tick " + std::to_string(e.tick) + " has no integer 'lift_ticks': " + e.data.dump();
      return;
    }
    Sample s;
    s.estimate = value->get<double>();
    s.actual = world_.truth_value(truth_);
    s.eta = number_of(e.data, "eta");
    last_lift_ = static_cast<std::int64_t>(lift->get<double>());
    if (last_lift_ >= 0) samples_[last_lift_] = s;
    if (last_lift_ == 0) started_ = true;
  }
  void clear() {
    trial_eta_.reset();
    samples_.clear();
    bad_.clear();
    started_ = false;
    last_lift_ = std::numeric_limits<std::int64_t>::min();
  }
  bool started() const { return started_; }
  // lift_ticks of the last estimate (very negative before any).
  std::int64_t last_lift() const { return last_lift_; }
  const std::string& bad() const { return bad_; }
  const std::optional<Json>& trial_eta() const { return trial_eta_; }
  const Sample* sample(std::int64_t lift_ticks) const {
    auto it = samples_.find(lift_ticks);
    return it == samples_.end() ? nullptr : &it->second;
  }

 private:
  const World& world_;
  std::string field_, truth_;
  std::optional<Json> trial_eta_;
  std::map<std::int64_t, Sample> samples_;
  std::string bad_;
  bool started_ = false;
  std::int64_t last_lift_ = std::numeric_limits<std::int64_t>::min();
};

struct SinkGuard {
  Agent& agent;
  EventSink* sink;
  ~SinkGuard() { agent.remove_sink(sink); }
};

std::string lift_text(std::int64_t lift) {
  return lift == std::numeric_limits<std::int64_t>::min() ? std::string("none yet") : std::to_string(lift);
}

}  // namespace

// ---- the trial schedules ---------------------------------------------------------------------

std::vector<std::int64_t> shuffled_block(std::int64_t min_duration, std::int64_t max_duration, Rng& rng) {
  std::vector<std::int64_t> out;
  for (std::int64_t d = min_duration; d <= max_duration; ++d) out.push_back(d);
  for (std::size_t i = out.size(); i > 1; --i) {
    const auto j = static_cast<std::size_t>(rng.below(i));
    std::swap(out[i - 1], out[j]);
  }
  return out;
}

std::vector<bool> object_sequence(std::size_t trials, double switch_rate, Rng& rng) {
  std::vector<bool> heavy;
  heavy.reserve(trials);
  for (std::size_t t = 0; t < trials; ++t) {
    if (t == 0)
      heavy.push_back(rng.below(2) == 1);
    else
      heavy.push_back(rng.uniform() < switch_rate ? !heavy.back() : heavy.back());
  }
  return heavy;
}

Rng sequence_rng(std::uint64_t seed, std::size_t rate_index, std::size_t sequence) {
  return Rng(seed).derive("exp2 sequences").derive(static_cast<std::uint64_t>(rate_index)).derive(static_cast<std::uint64_t>(sequence));
}

// ---- the protocol ----------------------------------------------------------------------------

void Dong2015Protocol::configure(const Params& p, Diagnostics& diag) {
  exp1_overrides_ = p.get_strings("exp1_overrides");
  exp2_overrides_ = p.get_strings("exp2_overrides");
  exp2_control_overrides_ = p.get_strings("exp2_control_overrides");
  blocks_ = p.get_int("blocks");
  min_duration_ = p.get_int("min_duration");
  max_duration_ = p.get_int("max_duration");
  exp1_mass_kg_ = p.get_double("exp1_mass_kg");
  switch_rates_ = p.get_doubles("switch_rates");
  sequences_ = p.get_int("sequences");
  training_trials_ = p.get_int("training_trials");
  training_duration_ = p.get_int("training_duration");
  washout_trials_ = p.get_int("washout_trials");
  light_mass_kg_ = p.get_double("light_mass_kg");
  heavy_mass_kg_ = p.get_double("heavy_mass_kg");
  washout_mass_kg_ = p.get_double("washout_mass_kg");
  probe_duration_ = p.get_int("probe_duration");
  after_tone_ticks_ = p.get_int("after_tone_ticks");
  setup_timeout_ticks_ = p.get_int("setup_timeout_ticks");
  truth_ = p.get_string("truth");
  estimate_field_ = p.get_string("estimate_field");
  tone_signal_ = p.get_string("tone_signal");
  feedback_signal_ = p.get_string("feedback_signal");
  checks_.overestimation_share = p.get_double("overestimation_share");
  checks_.decline_ratio = p.get_double("decline_ratio");
  checks_.eta_low_max = p.get_double("eta_low_max");
  checks_.eta_high_min = p.get_double("eta_high_min");
  checks_.fig3_decline_ratio = p.get_double("fig3_decline_ratio");
  checks_.max_slip_m = p.get_double("max_slip_m");
  slip_truth_ = p.get_string("slip_truth");
  checks_.monotone_tolerance = p.get_double("monotone_tolerance");
  checks_.early_points = static_cast<std::size_t>(p.get_int("early_points"));
  checks_.early_tolerance = p.get_double("early_tolerance");
  checks_.bootstrap_resamples = static_cast<std::size_t>(p.get_int("bootstrap_resamples"));
  checks_.separation_confidence = p.get_double("separation_confidence");
  checks_.control_flat_ratio = p.get_double("control_flat_ratio");
  if (!(checks_.separation_confidence > 0.0 && checks_.separation_confidence < 1.0))
    diag.add(p.error("separation_confidence", "must lie strictly between 0 and 1"));

  // The experiments, always in the order exp1, exp2, exp2_control.
  const auto& names = p.get_strings("experiments");
  experiments_.clear();
  if (names.empty()) diag.add(p.error("experiments", "needs at least one of exp1, exp2, exp2_control"));
  const Experiment all[] = {Experiment::kExp1, Experiment::kExp2, Experiment::kExp2Control};
  bool seen[3] = {false, false, false};
  for (const auto& n : names) {
    std::size_t i = 0;
    while (i < 3 && n != experiment_name(all[i])) ++i;
    if (i == 3) {
      diag.add(p.error("experiments", "unknown experiment \"" + n + "\" (expected exp1, exp2 or exp2_control)"));
    } else if (seen[i]) {
      diag.add(p.error("experiments", "\"" + n + "\" is listed twice"));
    } else {
      seen[i] = true;
    }
  }
  for (std::size_t i = 0; i < 3; ++i)
    if (seen[i]) experiments_.push_back(all[i]);

  for (const char* key : {"exp1_overrides", "exp2_overrides", "exp2_control_overrides"})
    for (const auto& o : p.get_strings(key))
      if (o.find('=') == std::string::npos || o.front() == '=')
        diag.add(p.error(key, "expected key.path=value, got \"" + o + "\""));

  if (min_duration_ > max_duration_)
    diag.add(p.error("min_duration", "must not exceed max_duration (" + std::to_string(min_duration_) + " > " +
                                         std::to_string(max_duration_) + ")"));
  if (min_duration_ > probe_duration_)
    diag.add(p.error("probe_duration", "must be at least min_duration (" + std::to_string(probe_duration_) + " < " +
                                           std::to_string(min_duration_) + ")"));
  if (switch_rates_.empty()) diag.add(p.error("switch_rates", "needs at least one switching rate"));
  // One line per repeated rate, at its second occurrence, however often it repeats.
  std::map<double, std::size_t> rate_count;
  for (std::size_t i = 0; i < switch_rates_.size(); ++i) {
    const double r = switch_rates_[i];
    if (!(r >= 0.0 && r <= 1.0))
      diag.add(p.error("switch_rates", "switching rate " + num(r) + " (item " + std::to_string(i) + ") is not in [0, 1]"));
    if (!std::isnan(r) && ++rate_count[r] == 2)
      diag.add(p.error("switch_rates", "switching rate " + num(r) + " is listed twice"));
  }
  const auto& window = p.get_doubles("peak_window");
  if (window.size() != 2 || window[0] > window[1]) {
    diag.add(p.error("peak_window", "expected [min, max] with min <= max"));
  } else {
    checks_.peak_min = window[0];
    checks_.peak_max = window[1];
  }
  if (!(checks_.eta_low_max <= checks_.eta_high_min))
    diag.add(p.error("eta_low_max", "must not exceed eta_high_min (" + num(checks_.eta_high_min) + ")"));
  for (const char* key : {"truth", "estimate_field", "tone_signal", "feedback_signal"})
    if (p.get_string(key).empty()) diag.add(p.error(key, "must not be empty"));
}

std::vector<std::pair<std::string, std::vector<std::string>>> Dong2015Protocol::conditions() const {
  std::vector<std::pair<std::string, std::vector<std::string>>> out;
  for (Experiment e : experiments_) {
    std::vector<std::string> overrides = e == Experiment::kExp1 ? exp1_overrides_ : exp2_overrides_;
    if (e == Experiment::kExp2Control)
      overrides.insert(overrides.end(), exp2_control_overrides_.begin(), exp2_control_overrides_.end());
    out.emplace_back(experiment_name(e), std::move(overrides));
  }
  return out;
}

std::size_t Dong2015Protocol::units(std::size_t condition) const {
  if (experiments_.at(condition) == Experiment::kExp1) return static_cast<std::size_t>(blocks_);
  return switch_rates_.size() * static_cast<std::size_t>(sequences_);
}

std::size_t Dong2015Protocol::trials_per_unit(std::size_t condition) const {
  if (experiments_.at(condition) == Experiment::kExp1) return static_cast<std::size_t>(max_duration_ - min_duration_ + 1);
  return static_cast<std::size_t>(training_trials_ + washout_trials_ + 1);
}

void Dong2015Protocol::run_unit(std::size_t unit, UnitRunner& runner) {
  Agent& agent = runner.agent();
  World* world = agent.world();
  if (world == nullptr)
    throw ConfigError("protocol dong2015: the agent file '" + agent.config().file + "' has no world");
  world->truth_value(truth_);  // throws ConfigError naming the channels there are
  if (!slip_truth_.empty()) world->truth_value(slip_truth_);
  const std::size_t tone = world->signal_index(tone_signal_);
  const std::size_t feedback = world->signal_index(feedback_signal_);

  const Experiment exp = experiments_.at(runner.condition());
  LiftSink sink(*world, estimate_field_, truth_);
  agent.add_sink(&sink);
  SinkGuard guard{agent, &sink};

  std::size_t trial = 0;  // index within the unit, for messages
  auto where = [&] {
    return "protocol dong2015: condition '" + runner.condition_label() + "', unit " + std::to_string(unit) + ", trial " +
           std::to_string(trial) + ": ";
  };
  auto run_ticks = [&](std::int64_t n) {
    agent.run_ticks(n);
    if (!sink.bad().empty()) throw RuntimeError(where() + sink.bad());
  };
  // Runs single ticks until `done`, at most setup_timeout_ticks of them.
  auto await = [&](auto done, const std::string& what) {
    for (std::int64_t n = 0; !done(); ++n) {
      if (n >= setup_timeout_ticks_)
        throw RuntimeError(where() + "gave up after " + std::to_string(setup_timeout_ticks_) + " ticks waiting for " + what +
                           " (last lift_ticks: " + lift_text(sink.last_lift()) + ")");
      run_ticks(1);
    }
  };

  struct Outcome {
    Json eta, n, s;
    Sample at_tone;
    Json slip;  // the slip truth at the tone, null without a slip_truth
  };
  // One trial: start it, wait for the first lift step, sound the tone so that it is heard on
  // the tick whose estimate has lift_ticks == duration, let the agent stop, show the feedback.
  auto run_trial = [&](double mass, std::int64_t duration, bool clear, std::uint64_t seed) {
    TrialSettings settings;
    settings.seed = seed;
    settings.values = {{"object.mass", mass}, {"start.grasped", 1.0}};
    sink.clear();  // before begin_trial: the trial_eta event may come with the reset
    runner.begin_trial(settings, clear);
    world->signal(tone, 0.0);
    await([&] { return sink.started(); }, "the first lift step (an 'estimate' event with lift_ticks == 0)");
    await([&] { return sink.last_lift() >= duration - 1; },
          "an 'estimate' event with lift_ticks == " + std::to_string(duration - 1));
    if (sink.last_lift() != duration - 1)
      throw RuntimeError(where() + "lift_ticks went from below " + std::to_string(duration - 1) + " to " +
                         std::to_string(sink.last_lift()) + " in one tick; the tone needs one estimate per lift tick");
    world->signal(tone, 1.0);
    await([&] { return sink.last_lift() >= duration; }, "an 'estimate' event with lift_ticks == " + std::to_string(duration));
    const Sample* s = sink.sample(duration);
    if (s == nullptr || sink.last_lift() != duration)
      throw RuntimeError(where() + "no 'estimate' event with lift_ticks == " + std::to_string(duration) +
                         " on the tick of the tone (got lift_ticks " + lift_text(sink.last_lift()) + ")");
    Outcome out;
    out.at_tone = *s;
    if (!slip_truth_.empty()) out.slip = world->truth_value(slip_truth_);
    if (after_tone_ticks_ > 0) run_ticks(after_tone_ticks_);
    world->signal(feedback, out.at_tone.actual);
    agent.run_ticks(2);
    world->signal(tone, 0.0);
    world->signal(feedback, std::numeric_limits<double>::quiet_NaN());
    const Json te = sink.trial_eta().value_or(Json::object());
    auto field = [&](const char* key) {
      auto it = te.find(key);
      return it != te.end() && it->is_number() ? *it : Json();
    };
    out.eta = field("eta");
    if (out.eta.is_null() && out.at_tone.eta) out.eta = *out.at_tone.eta;  // no trial_eta: the estimate's η
    out.n = field("n");
    out.s = field("s");
    return out;
  };
  auto record_trial = [&](const Json& rate, std::size_t sequence, double mass, std::int64_t duration, const Outcome& o) {
    Json row;
    row["experiment"] = experiment_name(exp);
    row["switch_rate"] = rate;
    row["sequence"] = sequence;
    row["trial"] = trial;
    row["object_mass_kg"] = mass;
    row["duration_ticks"] = duration;
    row["eta"] = o.eta;
    row["n"] = o.n;
    row["s"] = o.s;
    row["estimated_m"] = o.at_tone.estimate;
    row["actual_m"] = o.at_tone.actual;
    row["error_m"] = o.at_tone.estimate - o.at_tone.actual;
    row["slip_m"] = o.slip;  // not a column of trials.csv: the grasp_slip check reads it
    runner.record("trials", std::move(row));
    runner.trial_done();
  };

  if (exp == Experiment::kExp1) {
    const std::vector<std::int64_t> block = shuffled_block(min_duration_, max_duration_, runner.rng());
    for (trial = 0; trial < block.size() && !runner.interrupted(); ++trial) {
      const Outcome o = run_trial(exp1_mass_kg_, block[trial], true, runner.rng().next_u64());
      record_trial(Json(), unit, exp1_mass_kg_, block[trial], o);
    }
    return;
  }

  const auto [rate_index, sequence] = exp2_unit(unit, static_cast<std::size_t>(sequences_));
  const double rate = switch_rates_.at(rate_index);
  const auto training = static_cast<std::size_t>(training_trials_);
  const auto washout = static_cast<std::size_t>(washout_trials_);
  // Not the unit's stream, which depends on the condition: exp2_control runs exp2's sequences.
  Rng stream = sequence_rng(runner.experiment_seed(), rate_index, sequence);
  const std::vector<bool> heavy = object_sequence(training, rate, stream);
  const std::size_t total = training + washout + 1;
  for (trial = 0; trial < total && !runner.interrupted(); ++trial) {
    const bool probe = trial == total - 1;
    const double mass = trial < training ? (heavy[trial] ? heavy_mass_kg_ : light_mass_kg_)
                        : probe          ? heavy_mass_kg_
                                         : washout_mass_kg_;
    const std::int64_t duration = probe ? probe_duration_ : training_duration_;
    const Outcome o = run_trial(mass, duration, trial == 0, stream.next_u64());
    if (probe) {
      for (std::int64_t t = min_duration_; t <= probe_duration_; ++t) {
        const Sample* s = sink.sample(t);
        if (s == nullptr)
          throw RuntimeError(where() + "the probe lift has no 'estimate' event with lift_ticks == " + std::to_string(t));
        Json row;
        row["experiment"] = experiment_name(exp);
        row["switch_rate"] = rate;
        row["sequence"] = sequence;
        row["tick"] = t;
        row["estimated_m"] = s->estimate;
        row["actual_m"] = s->actual;
        row["error_m"] = s->estimate - s->actual;
        row["eta"] = s->eta ? Json(*s->eta) : o.eta;
        runner.record("probe", std::move(row));
      }
    }
    record_trial(Json(rate), sequence, mass, duration, o);
  }
}

std::vector<Json> Dong2015Protocol::trial_keys(std::size_t condition, std::size_t unit, Rng rng,
                                               std::uint64_t experiment_seed) const {
  const Experiment exp = experiments_.at(condition);
  std::vector<Json> keys;
  auto key = [&](const Json& rate, std::size_t sequence, std::size_t trial, double mass, std::int64_t duration) {
    Json k;
    k["experiment"] = experiment_name(exp);
    k["switch_rate"] = rate;
    k["sequence"] = sequence;
    k["trial"] = trial;
    k["object_mass_kg"] = mass;
    k["duration_ticks"] = duration;
    keys.push_back(std::move(k));
  };
  if (exp == Experiment::kExp1) {
    const std::vector<std::int64_t> block = shuffled_block(min_duration_, max_duration_, rng);
    for (std::size_t trial = 0; trial < block.size(); ++trial) key(Json(), unit, trial, exp1_mass_kg_, block[trial]);
    return keys;
  }
  const auto [rate_index, sequence] = exp2_unit(unit, static_cast<std::size_t>(sequences_));
  const double rate = switch_rates_.at(rate_index);
  const auto training = static_cast<std::size_t>(training_trials_);
  Rng stream = sequence_rng(experiment_seed, rate_index, sequence);
  const std::vector<bool> heavy = object_sequence(training, rate, stream);
  const std::size_t total = training + static_cast<std::size_t>(washout_trials_) + 1;
  for (std::size_t trial = 0; trial < total; ++trial) {
    const bool probe = trial == total - 1;
    const double mass = trial < training ? (heavy[trial] ? heavy_mass_kg_ : light_mass_kg_)
                        : probe          ? heavy_mass_kg_
                                         : washout_mass_kg_;
    key(Json(rate), sequence, trial, mass, probe ? probe_duration_ : training_duration_);
  }
  return keys;
}

std::vector<std::pair<std::string, std::string>> Dong2015Protocol::trial_key_aliases() const {
  return {{"rate", "switch_rate"}, {"block", "sequence"}, {"duration", "duration_ticks"}, {"mass", "object_mass_kg"}};
}

}  // namespace lida::dong2015
