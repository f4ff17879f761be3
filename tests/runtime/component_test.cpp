// A Component over DDS: lifecycle and parameter services, state topic, heartbeat.
#include <gtest/gtest.h>

#include <atomic>

#include "runtime/component/component.hpp"
#include "tests/support/wait.hpp"

namespace exg::component {
namespace {

using namespace std::chrono_literals;
using namespace exg::msg;

class Probe : public Component {
 public:
  explicit Probe(const ComponentOptions& o) : Component(o) {
    params().declare("gain", 1.0, "a gain", 0.0, 2.0);
    params().declare("configure_result", std::string("SUCCESS"), "what on_configure returns");
  }
  std::atomic<int> activations{0};  // written on the executor thread

 protected:
  CallbackReturn on_configure() override {
    const auto r = param<std::string>("configure_result");
    if (r == "THROW") throw std::runtime_error("sensor missing");
    if (r == "FAILURE") return fail("no calibration file");
    return r == "ERROR" ? CallbackReturn::ERROR : CallbackReturn::SUCCESS;
  }
  CallbackReturn on_activate() override {
    ++activations;
    return CallbackReturn::SUCCESS;
  }
};

std::unique_ptr<Probe> make_probe(const std::string& name, const std::string& params_yaml = "{}") {
  ComponentOptions o;
  o.type = "test::Probe";
  o.name = name;
  o.params = YAML::Load(params_yaml);
  o.participant = std::make_shared<dds::Participant>("component_test");
  auto p = std::make_unique<Probe>(o);
  p->start();
  return p;
}

ChangeStateReply change(const std::string& name, Transition t) {
  dds::Participant pp("client");
  dds::Client<ChangeStateRequest, ChangeStateReply> c(pp, "exg/" + name + "/change_state");
  ChangeStateRequest req;
  req.transition = t;
  return c.call(req, 5s);
}

TEST(Component, LifecycleOverDds) {
  auto probe = make_probe("probe_a");
  auto r = change("probe_a", Transition::CONFIGURE);
  EXPECT_TRUE(r.status.ok);
  EXPECT_EQ(r.outcome, "SUCCESS");
  EXPECT_EQ(r.state, LifecycleStateId::INACTIVE);
  r = change("probe_a", Transition::ACTIVATE);
  EXPECT_EQ(r.state, LifecycleStateId::ACTIVE);
  EXPECT_EQ(probe->activations, 1);
  r = change("probe_a", Transition::CONFIGURE);
  EXPECT_FALSE(r.status.ok);
  EXPECT_EQ(r.outcome, "REJECTED");
  EXPECT_EQ(r.status.message, "cannot configure from state active");
  EXPECT_EQ(probe->state(), State::ACTIVE);

  // The state topic (transient local) tells a late reader the current state.
  dds::Participant pp("reader");
  dds::Reader<LifecycleState> states(pp, "exg/probe_a/state", dds::QosProfile::state);
  const auto got = exg::testing::first_sample(states, 3s);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->state, LifecycleStateId::ACTIVE);
  EXPECT_EQ(got->type, "test::Probe");
}

TEST(Component, OutcomesOverDds) {
  auto failing = make_probe("probe_f", "{configure_result: FAILURE}");
  auto r = change("probe_f", Transition::CONFIGURE);
  EXPECT_EQ(r.outcome, "FAILURE");
  EXPECT_EQ(r.status.message, "no calibration file");
  EXPECT_EQ(r.state, LifecycleStateId::UNCONFIGURED);

  auto throwing = make_probe("probe_t", "{configure_result: THROW}");
  r = change("probe_t", Transition::CONFIGURE);
  EXPECT_EQ(r.outcome, "ERROR");
  EXPECT_EQ(r.status.message, "exception: sensor missing");
  EXPECT_EQ(r.state, LifecycleStateId::UNCONFIGURED) << "on_error succeeded";
}

TEST(Component, BadParameterFailsConfigureNamingTheParameterAndRange) {
  auto probe = make_probe("probe_p", "{gain: 7}");
  auto r = change("probe_p", Transition::CONFIGURE);
  EXPECT_EQ(r.outcome, "FAILURE");
  EXPECT_EQ(r.status.message, "parameter 'gain' = 7 is out of range [0, 2]");
  EXPECT_EQ(probe->state(), State::UNCONFIGURED);

  auto unknown = make_probe("probe_u", "{gian: 1}");
  r = change("probe_u", Transition::CONFIGURE);
  EXPECT_EQ(r.status.message, "unknown parameter 'gian' (declared: gain, configure_result)");
}

TEST(Component, ParameterServices) {
  auto probe = make_probe("probe_s");
  dds::Participant pp("client");
  dds::Client<SetParameterRequest, SetParameterReply> set(pp, "exg/probe_s/set_parameter");
  auto rep = set.call(SetParameterRequest{{}, "gain", "1.5", false}, 5s);
  EXPECT_TRUE(rep.status.ok);
  EXPECT_EQ(rep.param.value, "1.5");
  EXPECT_EQ(rep.param.range, "[0, 2]");
  EXPECT_DOUBLE_EQ(probe->params().get<double>("gain"), 1.5);
  rep = set.call(SetParameterRequest{{}, "gain", "3", false}, 5s);
  EXPECT_FALSE(rep.status.ok);
  EXPECT_EQ(rep.status.message, "parameter 'gain' = 3 is out of range [0, 2]");
  dds::Client<ListParametersRequest, ListParametersReply> list(pp, "exg/probe_s/list_parameters");
  auto all = list.call({}, 5s);
  ASSERT_EQ(all.params.size(), 2u);
  EXPECT_EQ(all.params[0].description, "a gain");
}

// A component with a parameter of each kind: read at configure, live, read-only.
class Tunable : public Component {
 public:
  explicit Tunable(const ComponentOptions& o) : Component(o) {
    params().declare("gain", 1.0, "read at configure", 0.0, 2.0);
    params().declare("rate", 1.0, "applied at once", 0.0, 100.0);
    params().declare("model", std::string("m1"), "fixed at launch");
    live("rate", [this] {
      if (param<double>("rate") == 13) throw std::runtime_error("unlucky");
      ++rate_changes;
    });
    read_only("model");
  }
  std::atomic<int> rate_changes{0};
  double configured_gain = 0;

 protected:
  CallbackReturn on_configure() override {
    configured_gain = param<double>("gain");
    return CallbackReturn::SUCCESS;
  }
};

TEST(Component, ParametersSayWhenTheyTakeEffect) {
  ComponentOptions o;
  o.type = "test::Tunable";
  o.name = "tunable";
  o.participant = std::make_shared<dds::Participant>("component_test");
  Tunable t(o);
  t.start();
  ASSERT_EQ(change("tunable", Transition::CONFIGURE).state, LifecycleStateId::INACTIVE);
  ASSERT_EQ(change("tunable", Transition::ACTIVATE).state, LifecycleStateId::ACTIVE);
  dds::Participant pp("client");
  dds::Client<SetParameterRequest, SetParameterReply> set(pp, "exg/tunable/set_parameter");

  // Read at configure: refused while configured, unless stored for the next configure.
  auto rep = set.call(SetParameterRequest{{}, "gain", "1.5", false}, 5s);
  EXPECT_FALSE(rep.status.ok);
  EXPECT_EQ(rep.status.message,
            "parameter 'gain' takes effect at configure and 'tunable' is active: setting it now would change nothing "
            "(--at-configure stores it for the next configure)");
  rep = set.call(SetParameterRequest{{}, "gain", "1.5", true}, 5s);
  ASSERT_TRUE(rep.status.ok) << rep.status.message;
  EXPECT_EQ(rep.param.applies, "at configure");
  EXPECT_EQ(rep.param.value, "1") << "not yet";
  EXPECT_EQ(rep.param.pending, "1.5");
  for (auto tr : {Transition::DEACTIVATE, Transition::CLEANUP, Transition::CONFIGURE}) change("tunable", tr);
  EXPECT_DOUBLE_EQ(t.configured_gain, 1.5);

  // Live: applied at once through the callback; a value the callback refuses is undone.
  rep = set.call(SetParameterRequest{{}, "rate", "5", false}, 5s);
  ASSERT_TRUE(rep.status.ok) << rep.status.message;
  EXPECT_EQ(rep.param.applies, "live");
  EXPECT_EQ(t.rate_changes, 1);
  rep = set.call(SetParameterRequest{{}, "rate", "13", false}, 5s);
  EXPECT_FALSE(rep.status.ok);
  EXPECT_EQ(rep.status.message, "parameter 'rate' could not be applied: unlucky (kept 5)");
  EXPECT_DOUBLE_EQ(t.params().get<double>("rate"), 5);

  rep = set.call(SetParameterRequest{{}, "model", "m2", false}, 5s);
  EXPECT_FALSE(rep.status.ok);
  EXPECT_EQ(rep.status.message, "parameter 'model' is read-only");
  t.stop();
}

TEST(Component, HeartbeatsCarryStateAndIncarnation) {
  auto probe = make_probe("probe_h");
  dds::Participant pp("reader");
  dds::Reader<Heartbeat> hb(pp, "exg/heartbeat", dds::QosProfile::sensor, 16);
  std::vector<Heartbeat> got;
  ASSERT_TRUE(exg::testing::eventually([&] {
    for (auto& h : hb.take())
      if (h.component == "probe_h") got.push_back(h);
    return got.size() >= 2;
  }, 3s));
  EXPECT_EQ(got[0].incarnation, got[1].incarnation);
  EXPECT_EQ(got[0].pid, getpid());
}

TEST(Component, LogLinesArePublished) {
  dds::Participant pp("reader");
  dds::Reader<LogRecord> logs(pp, "exg/log", dds::QosProfile::sensor, 64);
  auto probe = make_probe("probe_l");
  // Discovery first, so the line is not sent to nobody: the probe's log writer matched.
  ASSERT_TRUE(exg::testing::eventually([&] { return logs.matched() > 0; }, 5s));
  change("probe_l", Transition::CONFIGURE);
  EXPECT_TRUE(exg::testing::first_sample(
      logs, [](const LogRecord& r) { return r.component == "probe_l" && r.message == "configure -> inactive"; }, 3s));
}

TEST(Component, TopicResolutionAndRemaps) {
  ComponentOptions o;
  o.name = "cam";
  o.ns = "robot";
  o.remaps = {{"points", "exg/sim/points"}};
  o.participant = std::make_shared<dds::Participant>("component_test");
  Probe p(o);
  EXPECT_EQ(p.full_name(), "robot/cam");
  EXPECT_EQ(p.resolve("image"), "exg/robot/cam/image");
  EXPECT_EQ(p.resolve("points"), "exg/sim/points");
  EXPECT_EQ(p.resolve("exg/clock"), "exg/clock");
  EXPECT_EQ(p.resolve("/other"), "other");
}

}  // namespace
}  // namespace exg::component
