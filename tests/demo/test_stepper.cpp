// The step prompt (lida::Stepper over a StepControl) driven by string streams: the exact text
// a session prints, its digests, breakpoints, errors, and the global workspace's summary.
#include <sstream>

#include <catch2/catch.hpp>

#include <lida/agent.hpp>
#include <lida/stepper.hpp>

namespace {

const char* const kBanner =
    "stepping: Enter = next cycle, t [N] = tick(s), c = continue, p <module> = print, b = breakpoints, q = quit, "
    "h = help\n";

struct Session {
  std::string out;
  bool quit = false;
  std::int64_t tick = 0;
};

// `stop_at`: the external stop holds from that tick on (0: no stop).
Session step(const std::string& input, std::int64_t ticks, std::int64_t stop_at = 0) {
  lida::Registry reg;
  lida::register_builtins(reg);
  auto cfg = lida::load_agent_config(std::string(LIDA_SOURCE_DIR) + "/config/agents/demo.yaml", {}, reg);
  lida::Agent agent(cfg, reg);
  std::istringstream in(input);
  std::ostringstream out;
  lida::Stepper stepper(agent, in, out, ticks);
  if (stop_at > 0) stepper.set_stop([&] { return agent.current_tick() >= stop_at; });
  Session s;
  s.quit = stepper.run();
  s.out = out.str();
  s.tick = agent.current_tick();
  return s;
}

}  // namespace

TEST_CASE("the step prompt echoes piped commands and prints a digest of each cycle Enter runs", "[stepper]") {
  const Session s = step("\n\np global_workspace\n", 40);
  CHECK_FALSE(s.quit);
  CHECK(s.out == std::string(kBanner) +
                     "lida[tick 0 cycle 0]> \n"
                     "ticks 1 to 2, cycle 1:\n"
                     "  winner [broadcast, tick 2]: trigger=individual codelet=notice-object activation=0.4 content={object-wanted=1} coalitions=[1 object]\n"
                     "  behaviour selected [action_selected, tick 2]: scheme=reach-for-object action=reach activation=0.9 threshold=0.5\n"
                     "  motor plan [motor_plan, tick 2]: action=reach scheme=reach-for-object template=reach arguments={}\n"
                     "lida[tick 2 cycle 1]> \n"
                     "ticks 3 to 32, cycle 2:\n"
                     "  winner [broadcast, tick 32]: trigger=individual codelet=notice-object activation=0.4 content={object-wanted=1} coalitions=[1 object]\n"
                     "  behaviour selected [action_selected, tick 32]: scheme=reach-for-object action=reach activation=0.9 threshold=0.5\n"
                     "  motor plan [motor_plan, tick 32]: action=reach scheme=reach-for-object template=reach arguments={} replaced=reach\n"
                     "lida[tick 32 cycle 2]> p global_workspace\n"
                     "global_workspace: 0 coalitions, 2 broadcasts\n"
                     "  last winner: notice-object (activation 0.4000, broadcast #2 at tick 32): object-wanted=1\n"
                     "lida[tick 32 cycle 2]> \n"
                     "(end of input: continuing)\n"
                     "done at tick 40 cycle 2\n");
}

TEST_CASE("p global_workspace lists the waiting coalitions and the last winner", "[stepper]") {
  const Session s = step("t 78\np global_workspace\nq\n", 100);
  CHECK(s.quit);
  CHECK(s.out == std::string(kBanner) +
                     "lida[tick 0 cycle 0]> t 78\n"
                     "lida[tick 78 cycle 4]> p global_workspace\n"
                     "global_workspace: 1 coalition, 4 broadcasts\n"
                     "  coalition notice-grip (activation 0.4000): object-liftable=1\n"
                     "  last winner: notice-contact (activation 0.4000, broadcast #4 at tick 72): object-graspable=1\n"
                     "lida[tick 78 cycle 4]> q\n"
                     "quit at tick 78\n");
}

TEST_CASE("breakpoints stop a run after the tick of their event and are listed and deleted", "[stepper]") {
  const Session s = step(
      "b broadcast codelet=notice-contact\nb action_selected activation=0.9\nb\nc\nc\nb\nd 2\nd 2\nd x\n"
      "b broadcast codelet\nc\nq\n",
      100);
  CHECK(s.quit);
  CHECK(s.out ==
        std::string(kBanner) +
            "lida[tick 0 cycle 0]> b broadcast codelet=notice-contact\n"
            "breakpoint 1: broadcast codelet=notice-contact\n"
            "lida[tick 0 cycle 0]> b action_selected activation=0.9\n"
            "breakpoint 2: action_selected activation=0.9\n"
            "lida[tick 0 cycle 0]> b\n"
            "breakpoints:\n"
            "  1: broadcast codelet=notice-contact (0 hits)\n"
            "  2: action_selected activation=0.9 (0 hits)\n"
            "lida[tick 0 cycle 0]> c\n"
            "breakpoint 2 (action_selected activation=0.9) hit at tick 2 cycle 1: action_selection action_selected "
            "scheme=reach-for-object action=reach activation=0.9 threshold=0.5\n"
            "lida[tick 2 cycle 1]> c\n"
            "breakpoint 2 (action_selected activation=0.9) hit at tick 32 cycle 2: action_selection action_selected "
            "scheme=reach-for-object action=reach activation=0.9 threshold=0.5\n"
            "lida[tick 32 cycle 2]> b\n"
            "breakpoints:\n"
            "  1: broadcast codelet=notice-contact (0 hits)\n"
            "  2: action_selected activation=0.9 (2 hits)\n"
            "lida[tick 32 cycle 2]> d 2\n"
            "deleted breakpoint 2: action_selected activation=0.9\n"
            "lida[tick 32 cycle 2]> d 2\n"
            "d: no breakpoint 2 (breakpoints: 1)\n"
            "lida[tick 32 cycle 2]> d x\n"
            "d: expected one breakpoint number, got 'x'\n"
            "lida[tick 32 cycle 2]> b broadcast codelet\n"
            "b: expected key=value after the event kind, got 'codelet'\n"
            "lida[tick 32 cycle 2]> c\n"
            "breakpoint 1 (broadcast codelet=notice-contact) hit at tick 72 cycle 4: global_workspace broadcast "
            "trigger=individual codelet=notice-contact activation=0.4 content={object-graspable=1} coalitions=[1 object]\n"
            "lida[tick 72 cycle 4]> q\n"
            "quit at tick 72\n");
}

TEST_CASE("a breakpoint's number matches however it is written, and a dotted key reaches into objects", "[stepper]") {
  // content.object-graspable is 1.0 in the event: 1 matches it; notice-grip's broadcast has no
  // such key and does not.
  const Session s = step("b broadcast content.object-graspable=1\nb broadcast content.object-graspable=2\nc\n", 100);
  CHECK(s.out == std::string(kBanner) +
                     "lida[tick 0 cycle 0]> b broadcast content.object-graspable=1\n"
                     "breakpoint 1: broadcast content.object-graspable=1\n"
                     "lida[tick 0 cycle 0]> b broadcast content.object-graspable=2\n"
                     "breakpoint 2: broadcast content.object-graspable=2\n"
                     "lida[tick 0 cycle 0]> c\n"
                     "breakpoint 1 (broadcast content.object-graspable=1) hit at tick 72 cycle 4: global_workspace "
                     "broadcast trigger=individual codelet=notice-contact activation=0.4 content={object-graspable=1} coalitions=[1 object]\n"
                     "lida[tick 72 cycle 4]> \n"
                     "(end of input: continuing)\n"
                     "done at tick 100 cycle 4\n");
}

TEST_CASE("bad step commands are errors that run nothing, and name the valid commands", "[stepper]") {
  const Session s = step("t 0\nt -3\nt x\nt 1 2\nzz\nc 3\np a b\nq now\nt 3\nq\n", 100);
  CHECK(s.quit);
  CHECK(s.tick == 3);
  CHECK(s.out == std::string(kBanner) +
                     "lida[tick 0 cycle 0]> t 0\n"
                     "t: the number of ticks must be a whole number of at least 1, got '0'\n"
                     "lida[tick 0 cycle 0]> t -3\n"
                     "t: the number of ticks must be a whole number of at least 1, got '-3'\n"
                     "lida[tick 0 cycle 0]> t x\n"
                     "t: the number of ticks must be a whole number of at least 1, got 'x'\n"
                     "lida[tick 0 cycle 0]> t 1 2\n"
                     "t: expected at most one number of ticks, got 't 1 2'\n"
                     "lida[tick 0 cycle 0]> zz\n"
                     "unknown command 'zz'; commands: Enter, t [N], c, p [module], b [KIND key=value...], d N, q, h\n"
                     "lida[tick 0 cycle 0]> c 3\n"
                     "c: takes no argument, got '3'\n"
                     "lida[tick 0 cycle 0]> p a b\n"
                     "p: expected at most one module name, got 'p a b'\n"
                     "lida[tick 0 cycle 0]> q now\n"
                     "q: takes no argument, got 'now'\n"
                     "lida[tick 0 cycle 0]> t 3\n"
                     "lida[tick 3 cycle 1]> q\n"
                     "quit at tick 3\n");
}

TEST_CASE("end of input runs to the end past the breakpoints, and the external stop ends a run", "[stepper]") {
  const Session dry = step("b broadcast\n", 100);
  CHECK(dry.tick == 100);
  CHECK(dry.out == std::string(kBanner) +
                       "lida[tick 0 cycle 0]> b broadcast\n"
                       "breakpoint 1: broadcast\n"
                       "lida[tick 0 cycle 0]> \n"
                       "(end of input: continuing)\n"
                       "done at tick 100 cycle 4\n");
  const Session stopped = step("t 3\nc\nt\n", 100, 5);
  CHECK(stopped.tick == 5);
  CHECK(stopped.out == std::string(kBanner) +
                           "lida[tick 0 cycle 0]> t 3\n"
                           "lida[tick 3 cycle 1]> c\n"
                           "done at tick 5 cycle 1\n");
}

TEST_CASE("the digest renders event data on one line, numbers to 4 digits, cut to a width", "[stepper]") {
  lida::Json d = lida::Json::object();
  d["tip_z"] = 0.12020150194733631;
  d["lift_ticks"] = -1;
  d["plan"] = "";
  d["ok"] = true;
  d["nodes"] = {{"a", 1.0}, {"b", 0.25}};
  d["list"] = {1, 2.5, "x"};
  d["records"] = lida::Json::array({{{"a", 1}}, {{"a", 2}}});
  CHECK(lida::StepControl::format_data(d) ==
        "tip_z=0.1202 lift_ticks=-1 plan=\"\" ok=true nodes={a=1, b=0.25} list=[1, 2.5, x] records=[2 objects]");
  CHECK(lida::StepControl::format_data(d, 20) == "tip_z=0.1202 lift...");
}
