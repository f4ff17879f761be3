// Launch files: a valid one with args, include, group and params_file, and every
// kind of invalid one, each failing with file:line:column and what was expected.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>

#include "runtime/container/container.hpp"
#include "runtime/launch/check.hpp"
#include "runtime/launch/launch_file.hpp"
#include "runtime/launch/proc_file.hpp"
#include "runtime/launch/respawn_backoff.hpp"
#include "runtime/launch/supervisor.hpp"
#include "tests/support/wait.hpp"

namespace exg::launch {
namespace {

namespace fs = std::filesystem;

class LaunchFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("exg_launch_test_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  std::string error_of(const std::string& path, const std::map<std::string, std::string>& args = {}) {
    try {
      parse_launch_file(path, args);
    } catch (const LaunchError& e) {
      std::string msg = e.what();
      // Paths are temporary; compare relative to the test directory.
      const std::string prefix = dir_.string() + "/";
      for (auto pos = msg.find(prefix); pos != std::string::npos; pos = msg.find(prefix))
        msg.erase(pos, prefix.size());
      return msg;
    }
    return "no error";
  }

  fs::path dir_;
};

TEST_F(LaunchFiles, ValidFileWithArgsIncludeGroupAndParams) {
  write("talker.yaml", "rate_hz: 5\ntext: from file\n");
  write("inner.yaml", R"yaml(launch:
  - arg: {name: who, default: nobody}
  - container:
      name: inner
      components:
        - {type: demo::Listener, name: $(var who)}
)yaml");
  const auto main = write("main.yaml", R"yaml(launch:
  - arg: {name: rate, default: "10"}
  - arg: {name: respawn, default: "false"}
  - group:
      namespace: robot
      launch:
        - container:
            name: talkers
            respawn: $(var respawn)
            respawn_delay: 0.25
            components:
              - type: demo::Talker
                name: talker
                params_file: talker.yaml
                params: {rate_hz: $(var rate)}
                remaps: {chatter: exg/chatter}
                state: active
        - include: {file: inner.yaml, args: {who: ear}}
  - executable: {name: perf, cmd: "ddsperf -D 1 pub", env: {X: "$(dirname)"}}
)yaml");
  const auto d = parse_launch_file(main, {{"rate", "20"}, {"respawn", "true"}});
  ASSERT_EQ(d.processes.size(), 3u);
  const auto& talkers = d.processes[0];
  EXPECT_EQ(talkers.name, "robot/talkers");
  EXPECT_TRUE(talkers.respawn);
  EXPECT_DOUBLE_EQ(talkers.respawn_delay_s, 0.25);
  ASSERT_EQ(talkers.argv.size(), 5u);
  EXPECT_EQ(talkers.argv[4],
            "[{type: demo::Talker, name: talker, namespace: robot, params: {rate_hz: 20, text: from file}, remaps: "
            "{chatter: exg/chatter}, state: active, origin: " + main + ":12:17, param_origins: {rate_hz: " + main +
                ":15:35, text: " + (dir_ / "talker.yaml").string() + ":2:7}}]");
  EXPECT_EQ(d.processes[1].name, "robot/inner");
  EXPECT_NE(d.processes[1].argv[4].find("name: ear, namespace: robot"), std::string::npos) << d.processes[1].argv[4];
  EXPECT_EQ(d.processes[2].argv, (std::vector<std::string>{"ddsperf", "-D", "1", "pub"}));
  EXPECT_EQ(d.processes[2].env.at("X"), dir_.string());
}

TEST_F(LaunchFiles, EveryKindOfInvalidFile) {
  EXPECT_EQ(error_of(write("bad_yaml.yaml", "launch:\n  - container: {name: x\n")),
            "bad_yaml.yaml:3:1: invalid YAML: end of map flow not found");
  EXPECT_EQ(error_of(write("no_launch.yaml", "processes: []\n")),
            "no_launch.yaml:1:1: expected a map with the key 'launch' holding a list of entities");
  EXPECT_EQ(error_of(write("unknown_entity.yaml", "launch:\n  - node: {name: x}\n")),
            "unknown_entity.yaml:2:5: unknown entity 'node' (expected arg, include, group, container, executable)");
  EXPECT_EQ(error_of(write("unknown_key.yaml", "launch:\n  - container: {name: x, respwan: true}\n")),
            "unknown_key.yaml:2:26: unknown key 'respwan' (expected one of: name, respawn, respawn_delay, respawn_max_delay, "
            "respawn_max_failures, respawn_window, env, components, if, unless)");
  EXPECT_EQ(error_of(write("fractional.yaml", "launch:\n  - container: {name: x, respawn_max_failures: 2.5}\n")),
            "fractional.yaml:2:48: expected a whole number of failures");
  EXPECT_EQ(error_of(write("wrong_type.yaml", "launch:\n  - container: {name: x, respawn: often}\n")),
            "wrong_type.yaml:2:35: expected a bool (true or false), got 'often'");
  EXPECT_EQ(error_of(write("negative.yaml", "launch:\n  - container: {name: x, respawn_delay: -1}\n")),
            "negative.yaml:2:41: expected a number >= 0.000000, got '-1'");
  EXPECT_EQ(error_of(write("unknown_arg.yaml", "launch:\n  - container: {name: $(var who)}\n")),
            "unknown_arg.yaml:2:23: unknown arg 'who' in $(var who) (declared before this point: none)");
  EXPECT_EQ(error_of(write("missing_include.yaml", "launch:\n  - include: {file: nowhere.yaml}\n")),
            "missing_include.yaml:2:21: launch file 'nowhere.yaml' does not exist");
  EXPECT_EQ(error_of(write("dir_include.yaml", "launch:\n  - include: {file: $(dirname)/..}\n")),
            "dir_include.yaml:2:21: launch file '..' is not a file")
      << "found by the fuzzer: reading a directory ended the process";
  const std::string long_name(300, 'x');  // longer than a file name may be (NAME_MAX, 255)
  EXPECT_EQ(error_of(write("long_include.yaml", "launch:\n  - include: {file: " + long_name + ".yaml}\n")),
            "long_include.yaml:2:21: launch file '" + long_name + ".yaml' does not exist (File name too long)")
      << "found by the fuzzer: a name the system refuses threw from std::filesystem and ended the process";
  EXPECT_EQ(error_of(dir_.string()), "launch file '" + dir_.string() + "' is not a file");
  write("a.yaml", "launch:\n  - include: {file: b.yaml}\n");
  write("b.yaml", "launch:\n  - include: {file: a.yaml}\n");
  EXPECT_EQ(error_of((dir_ / "a.yaml").string()),
            "b.yaml:2:21: cyclic include: a.yaml -> b.yaml -> a.yaml");
  EXPECT_EQ(error_of(write("no_type.yaml", "launch:\n  - container:\n      name: x\n      components: [{name: y}]\n")),
            "no_type.yaml:4:20: a component needs a type");
  EXPECT_EQ(error_of(write("bad_state.yaml",
                           "launch:\n  - container:\n      name: x\n      components: [{type: a::B, state: on}]\n")),
            "bad_state.yaml:4:40: state must be one of: unconfigured, inactive, active");
  EXPECT_EQ(error_of(write("dup.yaml", "launch:\n  - container: {name: x}\n  - container: {name: x}\n")),
            "dup.yaml:3:23: a process named 'x' exists already (dup.yaml:2:16)");
  EXPECT_EQ(error_of(write("arg_needed.yaml", "launch:\n  - arg: {name: robot}\n")),
            "arg_needed.yaml:2:10: arg 'robot' has no default and was not given (pass robot:=VALUE)");
  EXPECT_EQ(error_of(write("ok.yaml", "launch: []\n"), {{"nope", "1"}}),
            "ok.yaml: no arg 'nope' is declared (declared: none)");
  EXPECT_EQ(error_of((dir_ / "absent.yaml").string()), "launch file 'absent.yaml' does not exist");
}

// One host's share of a system: `if` and `unless` keep or drop any entity but an arg.
TEST_F(LaunchFiles, IfAndUnlessKeepOrDropEntities) {
  write("part.yaml", "launch:\n  - container: {name: included}\n");
  const auto main = write("hosts.yaml", R"yaml(launch:
  - arg: {name: cell_host, default: "true"}
  - arg: {name: compute_host, default: "true"}
  - container: {name: sim, if: $(var cell_host)}
  - container: {name: perception, if: $(var compute_host)}
  - executable: {name: probe, cmd: "true", unless: $(var cell_host)}
  - group: {namespace: g, if: $(var compute_host), launch: [{container: {name: grouped}}]}
  - include: {file: part.yaml, unless: $(var compute_host)}
)yaml");
  auto names = [&](const std::map<std::string, std::string>& args) {
    std::vector<std::string> out;
    for (const auto& p : parse_launch_file(main, args).processes) out.push_back(p.name);
    return out;
  };
  EXPECT_EQ(names({}), (std::vector<std::string>{"sim", "perception", "g/grouped"}));
  EXPECT_EQ(names({{"compute_host", "false"}}), (std::vector<std::string>{"sim", "included"}));
  EXPECT_EQ(names({{"cell_host", "false"}}), (std::vector<std::string>{"perception", "probe", "g/grouped"}));
  EXPECT_EQ(error_of(main, {{"cell_host", "maybe"}}), "hosts.yaml:4:32: expected a bool (true or false), got 'maybe'");
}

// Plugins and parameter ranges are known only where the component loads: the spec
// handed to exg_container carries where each component and parameter is declared.
TEST_F(LaunchFiles, ComponentsCarryWhereTheyAreDeclared) {
  const auto file = write("where.yaml", "launch:\n  - container:\n      name: c\n      components:\n"
                                        "        - type: nope::Nope\n          params: {rate_hz: -5}\n");
  const auto d = parse_launch_file(file);
  ASSERT_EQ(d.processes.size(), 1u);
  const auto& argv = d.processes[0].argv;
  const auto spec = container::parse_specs(YAML::Load(argv.back())).front();
  EXPECT_EQ(spec.origin, file + ":5:11");
  EXPECT_EQ(spec.param_origins.at("rate_hz"), file + ":6:29");
}

TEST_F(LaunchFiles, CheckFindsEveryProblemWithoutStartingAProcess) {
  const std::string file = write("bad.yaml",
                                 "launch:\n"
                                 "  - container:\n"
                                 "      name: a\n"
                                 "      components:\n"
                                 "        - {type: demo::Talker, params: {rate_hz: 5000, txt: hi}}\n"
                                 "        - {type: demo::Talkr}\n"
                                 "        - {type: demo::Listener, remaps: {input: 'exg/a b'}}\n"
                                 "  - container:\n"
                                 "      name: b\n"
                                 "      components:\n"
                                 "        - {type: demo::Talker, params: {rate_hz: fast}}\n"
                                 "  - executable: {name: c, cmd: no_such_program_here}\n");
  const auto problems = check_launch(parse_launch_file(file));
  ASSERT_EQ(problems.size(), 7u) << ::testing::PrintToString(problems);
  EXPECT_EQ(problems[0], file + ":5:50: parameter 'rate_hz' = 5000 is out of range [0.1, 1000]");
  EXPECT_EQ(problems[1], file + ":5:61: demo::Talker has no parameter 'txt' (it has: rate_hz, text)");
  EXPECT_EQ(problems[2].rfind(file + ":6:11: unknown component type 'demo::Talkr'", 0), 0u) << problems[2];
  EXPECT_EQ(problems[3].rfind(file + ":7:11: remap 'input' -> 'exg/a b'", 0), 0u) << problems[3];
  EXPECT_EQ(problems[4], file + ":11:11: a component named 'talker' is declared already (" + file +
                             ":5:11); `exg lifecycle` would reach only one of them");
  EXPECT_EQ(problems[5].rfind(file + ":11:", 0), 0u) << problems[5];
  EXPECT_NE(problems[5].find("rate_hz"), std::string::npos) << problems[5];
  EXPECT_EQ(problems[6], file + ":12:17: cmd 'no_such_program_here' is not an executable on PATH");
}

TEST(LaunchArgs, Overrides) {
  EXPECT_EQ(parse_arg_overrides({"a:=1", "b:=x:=y"}), (std::map<std::string, std::string>{{"a", "1"}, {"b", "x:=y"}}));
  EXPECT_THROW(parse_arg_overrides({"a=1"}), LaunchError);
}

// How many lines of `file` are `line`.
int count_lines(const fs::path& file, const std::string& line) {
  std::ifstream in(file);
  int n = 0;
  for (std::string l; std::getline(in, l);) n += l == line;
  return n;
}

TEST(Supervisor, RespawnsAndStopsInReverseOrder) {
  const auto log = fs::temp_directory_path() / ("exg_supervisor_" + std::to_string(getpid()));
  fs::remove(log);
  // "first" exits at once and is respawned; "second" runs until terminated, and
  // records its SIGTERM. SIGTERM reaches the supervisor itself once "first" has
  // started three times and "second" is ready for it.
  std::vector<ProcessSpec> ps(2);
  ps[0].name = "first";
  ps[0].argv = {"sh", "-c", "echo start >> " + log.string()};
  ps[0].respawn = true;
  ps[0].respawn_delay_s = 0.2;
  ps[1].name = "second";
  ps[1].argv = {"sh", "-c", "trap 'echo term >> " + log.string() + "; exit 0' TERM; echo ready >> " + log.string() +
                               "; while true; do sleep 0.05; done"};
  std::thread stopper([&] {
    // The signal is for the supervisor's thread: this one must not take it (the
    // kernel hands a process's signal to any thread that does not block it).
    sigset_t mine;
    sigemptyset(&mine);
    sigaddset(&mine, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &mine, nullptr);
    exg::testing::eventually([&] { return count_lines(log, "start") >= 3 && count_lines(log, "ready") == 1; },
                             std::chrono::seconds(10));
    kill(getpid(), SIGTERM);
  });
  EXPECT_EQ(Supervisor(ps, std::chrono::milliseconds(2000)).run(), 0);
  stopper.join();
  EXPECT_GE(count_lines(log, "start"), 3) << "respawned";
  EXPECT_EQ(count_lines(log, "term"), 1) << "terminated gracefully";
  fs::remove(log);
}

TEST(RespawnBackoff, DoublesAfterQuickDeathsCapsAndGivesUp) {
  using std::chrono::milliseconds;
  RespawnBackoff b(RespawnLimits{milliseconds(500), milliseconds(3000), 5, milliseconds(10000)});
  EXPECT_EQ(b.on_exit(milliseconds(100)), milliseconds(500));
  EXPECT_EQ(b.on_exit(milliseconds(100)), milliseconds(1000));
  EXPECT_EQ(b.on_exit(milliseconds(100)), milliseconds(2000));
  EXPECT_EQ(b.on_exit(milliseconds(100)), milliseconds(3000)) << "capped";
  EXPECT_EQ(b.on_exit(milliseconds(100)), std::nullopt) << "the fifth quick death in a row ends it";
}

TEST(RespawnBackoff, ARunAsLongAsTheWindowStartsAfresh) {
  using std::chrono::milliseconds;
  RespawnBackoff b(RespawnLimits{milliseconds(500), milliseconds(30000), 3, milliseconds(10000)});
  EXPECT_EQ(b.on_exit(milliseconds(100)), milliseconds(500));
  EXPECT_EQ(b.on_exit(milliseconds(100)), milliseconds(1000));
  EXPECT_EQ(b.on_exit(milliseconds(10000)), milliseconds(500)) << "it ran well: a crash, not a crash loop";
  EXPECT_EQ(b.on_exit(milliseconds(100)), milliseconds(1000));
  EXPECT_EQ(b.on_exit(milliseconds(100)), std::nullopt);
}

TEST(Supervisor, GivesUpOnAProcessThatCannotStart) {
  // A process that fails at once, respawned with a 50 ms base delay and at most 3
  // quick deaths: started 3 times (waits 50 + 100 ms), then given up on, and run()
  // returns its exit code because nothing is left running.
  const auto log = fs::temp_directory_path() / ("exg_supervisor_give_up_" + std::to_string(getpid()));
  fs::remove(log);
  std::vector<ProcessSpec> ps(1);
  ps[0].name = "broken";
  ps[0].argv = {"sh", "-c", "echo start >> " + log.string() + "; exit 3"};
  ps[0].respawn = true;
  ps[0].respawn_delay_s = 0.05;
  ps[0].respawn_max_failures = 3;
  EXPECT_EQ(Supervisor(ps).run(), 3);
  std::ifstream in(log);
  int starts = 0;
  for (std::string line; std::getline(in, line);) starts += line == "start";
  EXPECT_EQ(starts, 3);
  fs::remove(log);
}

// A process that ends between its /proc file's opening and reading reads as nothing.
// An ifstream throws there instead ("No such process"), which once failed the
// faults test while it looked for a container among processes that were exiting.
TEST(ProcFile, AProcessGoneBetweenOpenAndReadReadsAsNothing) {
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    pause();
    _exit(0);
  }
  EXPECT_NE(read_proc_file(child, "stat"), "");
  const int fd = open(("/proc/" + std::to_string(child) + "/cmdline").c_str(), O_RDONLY | O_CLOEXEC);
  ASSERT_GE(fd, 0);
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  EXPECT_EQ(read_until_error(fd), "");
  close(fd);
  EXPECT_EQ(read_proc_file(child, "cmdline"), "");
  EXPECT_EQ(read_proc_file(child, "stat"), "");
}

}  // namespace
}  // namespace exg::launch
