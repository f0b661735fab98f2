// The dong2015 protocol's manifest (its parameters, their defaults and ranges, as `lida list`
// shows them) and its registration.

#include "lida/protocols/dong2015.hpp"

#include <limits>

#include <lida/plugin.hpp>

#include "dong2015_internal.hpp"

namespace lida::dong2015 {

Manifest Dong2015Protocol::manifest() {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  return ManifestBuilder("dong2015", TypeKind::Protocol,
                         "Dong, Franklin & Agrawal (2015), Sect. 4.3-4.4: lifts stopped by a tone; the estimated "
                         "gripper-tip height against the actual one. exp1: blocks of lift durations without memory of "
                         "errors (Fig. 2); exp2: training sequences with a light or heavy object switching at a given "
                         "rate, then a heavy probe lift recorded every tick (Fig. 3); exp2_control: exp2's sequences "
                         "again with η fixed at 1.")
      .param_strings("experiments", std::vector<std::string>{kExp1, kExp2, kExp2Control},
                     "which experiments to run, one condition each: exp1 (Fig. 2), exp2 (Fig. 3), exp2_control (exp2's "
                     "sequences with η fixed at 1, the control of Fig. 3)")
      .param_strings("exp1_overrides",
                     std::vector<std::string>{"modules.sms.params.eta_policy=fixed", "modules.sms.params.eta=1.0"},
                     "agent overrides (key.path=value) of the exp1 condition")
      .param_strings("exp2_overrides", std::vector<std::string>{},
                     "agent overrides (key.path=value) of the exp2 condition (and of exp2_control, before its own)")
      .param_strings("exp2_control_overrides",
                     std::vector<std::string>{"modules.sms.params.eta_policy=fixed", "modules.sms.params.eta=1.0"},
                     "agent overrides (key.path=value) of the exp2_control condition, applied after exp2_overrides")
      .param_int("blocks", 40, 1, 1000000, "exp1: units, each one block of every duration in a shuffled order")
      .param_int("min_duration", 6, 1, 1000000,
                 "the shortest lift (exp1) and the first recorded tick of the probe (exp2); lift ticks count from 0 at the first lift step",
                 "ticks")
      .param_int("max_duration", 65, 1, 1000000, "exp1: the longest lift", "ticks")
      .param_double("exp1_mass_kg", 0.3, 1e-9, 1e6, "exp1: the object's mass", "kg")
      .param_doubles("switch_rates", std::vector<double>{0.9, 0.7, 0.5, 0.3, 0.1}, -kInf, kInf,
                     "exp2: the probabilities, each in [0, 1], that the next training object is the other one; "
                     "curves (a), (b), ... in this order")
      .param_int("sequences", 25, 1, 1000000, "exp2: units (training + probe sequences) per switching rate")
      .param_int("training_trials", 30, 0, 1000000, "exp2: training lifts per sequence, light or heavy object")
      .param_int("training_duration", 65, 1, 1000000, "exp2: the duration of each training and washout lift", "ticks")
      .param_int("washout_trials", 0, 0, 1000000, "exp2: lifts with the washout object between training and probe")
      .param_double("light_mass_kg", 0.1, 1e-9, 1e6, "exp2: the lighter object", "kg")
      .param_double("heavy_mass_kg", 0.3, 1e-9, 1e6, "exp2: the heavier object (also the probe's)", "kg")
      .param_double("washout_mass_kg", 0.2, 1e-9, 1e6, "exp2: the washout object", "kg")
      .param_int("probe_duration", 65, 1, 1000000, "exp2: the probe lift's duration; recorded from min_duration to here",
                 "ticks")
      .param_int("after_tone_ticks", 2, 0, 1000000,
                 "ticks run after the tone before the feedback is shown (the agent selects hold on the tick after it "
                 "hears the tone; what the trial records is fixed at the tone)",
                 "ticks")
      .param_int("setup_timeout_ticks", 600, 1, 100000000,
                 "ticks to wait for the first lift step (and for each next lift tick) before giving up", "ticks")
      .param_string("truth", std::string("tip.z"), "the world's ground-truth channel of the gripper-tip height")
      .param_string("estimate_field", std::string("tip_z"), "the field of the 'estimate' event with the estimated height")
      .param_string("tone_signal", std::string("tone"), "the world's experimenter signal of the stop tone (1 on, 0 off)")
      .param_string("feedback_signal", std::string("feedback.tip_z"),
                    "the world's experimenter signal that shows the actual tip height after a trial (NaN clears)")
      .param_double("overestimation_share", 0.9, 0.0, 1.0,
                    "check fig2_overestimation: the share of durations with a mean error > 0")
      .param_doubles("peak_window", std::vector<double>{10.0, 40.0}, 0.0, kInf,
                     "check fig2_peak_window: the peak duration lies in [min, max]", "ticks")
      .param_double("decline_ratio", 0.7, 0.0, kInf, "check fig2_decline: the error at max_duration is at most this × the peak")
      .param_double("eta_low_max", 0.65, -kInf, kInf, "check fig3_eta_extremes: mean η below this at the highest rate")
      .param_double("eta_high_min", 1.35, -kInf, kInf, "check fig3_eta_extremes: mean η above this at the lowest rate")
      .param_double("max_slip_m", 0.002, 0.0, kInf, "check grasp_slip: the largest slip of the object in the hand at a tone",
                    "m")
      .param_string("slip_truth", std::string("object.slip"),
                    "the world's ground-truth channel of the object's slip in the hand, read at each tone (\"\": none)")
      .param_double("fig3_decline_ratio", 0.9, 0.0, kInf,
                    "check fig3_decline: every curve but the highest rate's ends at most this × its peak")
      .param_double("monotone_tolerance", 0.1, 0.0, kInf,
                    "check fig2_decline_monotone: after the peak the error rises at most this × the peak above its "
                    "running minimum")
      .param_int("early_points", 3, 0, 1000000,
                 "checks fig2/fig3_overestimation_all: the first recorded points of a curve that may be slightly negative")
      .param_double("early_tolerance", 0.05, 0.0, kInf,
                    "checks fig2/fig3_overestimation_all: the first early_points are at least −this × the curve's peak; "
                    "every later point is > 0")
      .param_int("bootstrap_resamples", 2000, 1, 10000000,
                 "check fig3_separation: bootstrap resamples of the sequences of each rate")
      .param_double("separation_confidence", 0.95, 0.0, 1.0,
                    "check fig3_separation: the level of the percentile intervals of the differences")
      .param_double("control_flat_ratio", 0.25, 0.0, kInf,
                    "check fig3_control_flat: the spread of the control curves' mean errors is at most this × the "
                    "spread with the memory of errors")
      .build();
}

}  // namespace lida::dong2015

LIDA_PLUGIN(dong2015, registry) {
  registry.add_protocol(lida::dong2015::Dong2015Protocol::manifest(),
                        [] { return std::make_unique<lida::dong2015::Dong2015Protocol>(); });
}
