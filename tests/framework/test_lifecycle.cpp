// The order in which an agent calls its modules' lifecycle functions (docs/architecture.md,
// "The order of start, stop and reset"): every call goes to the modules in the order the agent
// file lists them.

#include <memory>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include <lida/agent.hpp>
#include <lida/config.hpp>

namespace {

// What every module of the test agent was asked to do, in order: "a.start", "b.reset", ...
std::vector<std::string> g_journal;

class Journal final : public lida::Module {
 public:
  void configure(const lida::Params&, lida::Diagnostics&) override { note("configure"); }
  void start() override { note("start"); }
  void stop() override { note("stop"); }
  void reset() override { note("reset"); }

 private:
  void note(const std::string& what) { g_journal.push_back(name() + "." + what); }
};

lida::Registry journal_registry() {
  lida::Registry reg;
  reg.add_module(lida::ManifestBuilder("test.journal", lida::TypeKind::Module, "records its lifecycle calls"),
                 [] { return std::make_unique<Journal>(); });
  return reg;
}

// Three modules listed c, a, b: the file's order, not the names', decides.
lida::AgentConfig journal_config(lida::Registry& reg) {
  return lida::parse_agent_config(R"(modules:
  - {name: c, type: test.journal}
  - {name: a, type: test.journal}
  - {name: b, type: test.journal}
)",
                                  "journal.yaml", {}, reg);
}

std::vector<std::string> calls(const std::string& what) {
  return {"c." + what, "a." + what, "b." + what};
}

std::vector<std::string> operator+(std::vector<std::string> x, const std::vector<std::string>& y) {
  x.insert(x.end(), y.begin(), y.end());
  return x;
}

}  // namespace

TEST_CASE("an agent configures, starts, stops and resets its modules in the agent file's order", "[agent][lifecycle]") {
  auto reg = journal_registry();
  const auto cfg = journal_config(reg);
  g_journal.clear();
  {
    lida::Agent agent(cfg, reg);
    CHECK(g_journal == calls("configure"));

    g_journal.clear();
    agent.run_ticks(3);  // the first tick starts the agent
    CHECK(g_journal == calls("start"));

    // A new trial of a started agent: stop, reset, start again, each in file order.
    g_journal.clear();
    agent.reset_trial(lida::TrialSettings{cfg.seed, {}});
    CHECK(g_journal == calls("stop") + calls("reset") + calls("start"));

    g_journal.clear();
    agent.stop();
    agent.stop();  // a second stop does nothing
    CHECK(g_journal == calls("stop"));

    // A new trial of a stopped agent resets it and leaves it stopped.
    g_journal.clear();
    agent.reset_trial(lida::TrialSettings{cfg.seed, {}});
    CHECK(g_journal == calls("reset"));

    g_journal.clear();
    agent.start();
    agent.start();  // a second start does nothing
    CHECK(g_journal == calls("start"));
    g_journal.clear();
  }
  // Destroying a started agent stops it.
  CHECK(g_journal == calls("stop"));
}
