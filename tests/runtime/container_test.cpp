// Container: load and unload the demo plugin at runtime over its DDS services; a
// service call outlives the container process that was serving it.
#include <gtest/gtest.h>

#include <csignal>
#include <future>
#include <spawn.h>
#include <sys/wait.h>

#include "runtime/component/registry.hpp"
#include "runtime/container/container.hpp"
#include "runtime/container/plugin_loader.hpp"
#include "tests/support/wait.hpp"

extern char** environ;

namespace exg::container {
namespace {

using namespace std::chrono_literals;
using namespace exg::msg;

TEST(Container, LoadListUnloadOverDds) {
  Container c("test_container");
  dds::Participant pp("client");
  dds::Client<LoadComponentRequest, LoadComponentReply> load(pp, "exg/test_container/load_component");
  dds::Client<ListComponentsRequest, ListComponentsReply> list(pp, "exg/test_container/list_components");
  dds::Client<UnloadComponentRequest, UnloadComponentReply> unload(pp, "exg/test_container/unload_component");

  LoadComponentRequest req;
  req.type = "demo::Talker";
  req.name = "t1";
  req.ns = "ns";
  req.params_yaml = "{rate_hz: 50}";
  auto rep = load.call(req, 10s);
  ASSERT_TRUE(rep.status.ok) << rep.status.message;
  EXPECT_EQ(rep.full_name, "ns/t1");
  EXPECT_NE(component::ComponentRegistry::instance().find("demo::Listener"), nullptr) << "the whole plugin is loaded";

  auto again = load.call(req, 10s);
  EXPECT_FALSE(again.status.ok);
  EXPECT_EQ(again.status.message, "container 'test_container' already has a component named 'ns/t1'");

  auto l = list.call({}, 5s);
  ASSERT_EQ(l.components.size(), 1u);
  EXPECT_EQ(l.components[0].type, "demo::Talker");
  EXPECT_EQ(l.components[0].state, LifecycleStateId::UNCONFIGURED);

  EXPECT_TRUE(unload.call(UnloadComponentRequest{{}, "ns/t1"}, 5s).status.ok);
  EXPECT_TRUE(list.call({}, 5s).components.empty());
  auto missing = unload.call(UnloadComponentRequest{{}, "ns/t1"}, 5s);
  EXPECT_FALSE(missing.status.ok);
  EXPECT_EQ(missing.status.message, "container 'test_container' has no component 'ns/t1' (it has: none)");
}

TEST(Container, UnknownPluginIsAnErrorAndTheContainerStaysUp) {
  Container c("test_container2");
  dds::Participant pp("client");
  dds::Client<LoadComponentRequest, LoadComponentReply> load(pp, "exg/test_container2/load_component");
  LoadComponentRequest req;
  req.type = "nosuch::Thing";
  auto rep = load.call(req, 10s);
  EXPECT_FALSE(rep.status.ok);
  EXPECT_NE(rep.status.message.find("unknown component type 'nosuch::Thing'"), std::string::npos) << rep.status.message;
  EXPECT_NE(rep.status.message.find("demo::Talker"), std::string::npos) << "lists the known types";
  req.type = "demo::Listener";
  EXPECT_TRUE(load.call(req, 10s).status.ok);
}

TEST(Container, InitialStateAndOrderedShutdown) {
  Container c("test_container3");
  const auto specs = parse_specs(YAML::Load("[{type: demo::Talker, name: a, state: active}, {type: demo::Listener}]"));
  for (const auto& s : specs) c.load(s);
  auto l = c.list();
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0].state, LifecycleStateId::ACTIVE);
  EXPECT_EQ(l[1].full_name, "listener");
  c.shutdown_all();
  EXPECT_TRUE(c.list().empty());
}

// What exg launch passes: each component with where its launch file declares it and
// its parameters; a load that fails points there.
TEST(Container, LoadErrorsFromALaunchFileSayWhere) {
  Container c("test_container4");
  auto error = [&](const std::string& yaml) {
    try {
      c.load(parse_specs(YAML::Load(yaml)).front());
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string unknown = error("[{type: nope::Nope, origin: 'demo.yaml:5:11'}]");
  EXPECT_EQ(unknown.rfind("demo.yaml:5:11: unknown component type 'nope::Nope'", 0), 0u) << unknown;
  EXPECT_EQ(error("[{type: demo::Talker, params: {rate_hz: -5}, origin: 'demo.yaml:9:11', "
                  "param_origins: {rate_hz: 'demo.yaml:11:20'}}]"),
            "demo.yaml:11:20: parameter 'rate_hz' = -5 is out of range [0.1, 1000]");
  EXPECT_EQ(error("[{type: demo::Talker, params: {rate: 5}, origin: 'demo.yaml:9:11', "
                  "param_origins: {rate: 'demo.yaml:11:20'}}]"),
            "demo.yaml:11:20: unknown parameter 'rate' (declared: rate_hz, text)");
}

TEST(Container, SpecErrors) {
  auto error = [](const std::string& yaml) {
    try {
      parse_specs(YAML::Load(yaml));
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error("[{name: x}]"), "line 1, column 2: a component needs a type");
  EXPECT_EQ(error("[{type: a::B, colour: red}]"),
            "line 1, column 15: unknown key 'colour' (expected type, name, namespace, params, remaps, state)");
  EXPECT_EQ(error("[{type: a::B, state: flying}]"), "line 1, column 22: state must be one of: unconfigured, inactive, active");
}

// An exg_container process hosting `spec`, SIGKILLed when destroyed.
class ContainerProcess {
 public:
  ContainerProcess(const std::string& name, const std::string& spec) {
    const std::string exe = EXG_BIN_DIR "/exg_container";
    std::vector<std::string> args{exe, "--name", name, "--spec", spec};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, exe.c_str(), nullptr, nullptr, argv.data(), environ) != 0) pid_ = -1;
  }
  ~ContainerProcess() { kill(); }
  void kill() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }

 private:
  pid_t pid_ = -1;
};

// A call made when the only server matched is one whose process has just died
// (matched until its DDS lease runs out) reaches the server that takes its place, as
// a respawned component does, though that one matched after the request was written.
TEST(Container, ACallToADeadServerIsAnsweredByItsSuccessor) {
  const std::string spec = "[{type: demo::Talker, name: successor_test}]";
  dds::Participant pp("client");
  dds::Client<GetStateRequest, GetStateReply> state(pp, "exg/successor_test/get_state");
  ContainerProcess first("first", spec);
  ASSERT_TRUE(state.wait_for_server(30s)) << "the first container never served";
  first.kill();
  auto reply = std::async(std::launch::async, [&] { return state.call({}, 60s); });
  ASSERT_TRUE(exg::testing::eventually([&] { return state.requests_sent() == 1; }, 10s));  // to the dead one only
  ContainerProcess second("second", spec);
  ASSERT_EQ(reply.wait_for(90s), std::future_status::ready);
  EXPECT_EQ(reply.get().state, LifecycleStateId::UNCONFIGURED);  // throws had it timed out
  EXPECT_EQ(state.requests_sent(), 2u) << "sent again once the dead server was gone";
}

}  // namespace
}  // namespace exg::container
