// Every transition x outcome of the managed-node state machine, against rcl's table.
#include "runtime/component/lifecycle.hpp"

#include <gtest/gtest.h>

namespace exg::component {
namespace {

// Drives a fresh machine into `state` through successful transitions.
LifecycleStateMachine machine_in(State state) {
  LifecycleStateMachine m;
  auto ok = [](std::optional<Transition>) { return CallbackReturn::SUCCESS; };
  for (Transition t : path(State::UNCONFIGURED, state)) m.trigger(t, ok);
  EXPECT_EQ(m.state(), state);
  return m;
}

struct Case {
  State from;
  Transition t;
  State via;
  State on_success;
  State on_failure;
};

// rcl_lifecycle's default state machine.
const Case kCases[] = {
    {State::UNCONFIGURED, Transition::CONFIGURE, State::CONFIGURING, State::INACTIVE, State::UNCONFIGURED},
    {State::INACTIVE, Transition::CLEANUP, State::CLEANING_UP, State::UNCONFIGURED, State::INACTIVE},
    {State::INACTIVE, Transition::ACTIVATE, State::ACTIVATING, State::ACTIVE, State::INACTIVE},
    {State::ACTIVE, Transition::DEACTIVATE, State::DEACTIVATING, State::INACTIVE, State::ACTIVE},
    {State::UNCONFIGURED, Transition::SHUTDOWN, State::SHUTTING_DOWN, State::FINALIZED, State::FINALIZED},
    {State::INACTIVE, Transition::SHUTDOWN, State::SHUTTING_DOWN, State::FINALIZED, State::FINALIZED},
    {State::ACTIVE, Transition::SHUTDOWN, State::SHUTTING_DOWN, State::FINALIZED, State::FINALIZED},
};

class EveryTransition : public ::testing::TestWithParam<Case> {};

TEST_P(EveryTransition, SuccessReachesTheTargetThroughTheTransitionalState) {
  const Case c = GetParam();
  auto m = machine_in(c.from);
  State seen = State::UNKNOWN;
  auto r = m.trigger(c.t, [&](std::optional<Transition> which) {
    EXPECT_EQ(which, c.t);
    seen = m.state();
    return CallbackReturn::SUCCESS;
  });
  EXPECT_TRUE(r.accepted);
  EXPECT_EQ(seen, c.via);
  EXPECT_EQ(r.outcome, CallbackReturn::SUCCESS);
  EXPECT_EQ(r.state, c.on_success);
  EXPECT_EQ(m.state(), c.on_success);
}

TEST_P(EveryTransition, FailureFallsBack) {
  const Case c = GetParam();
  auto m = machine_in(c.from);
  bool on_error_ran = false;
  auto r = m.trigger(c.t, [&](std::optional<Transition> which) {
    if (!which) on_error_ran = true;
    return CallbackReturn::FAILURE;
  });
  EXPECT_EQ(r.outcome, CallbackReturn::FAILURE);
  EXPECT_EQ(m.state(), c.on_failure);
  EXPECT_FALSE(on_error_ran);
}

TEST_P(EveryTransition, ErrorRunsOnErrorWhoseSuccessGivesUnconfigured) {
  const Case c = GetParam();
  auto m = machine_in(c.from);
  State during_on_error = State::UNKNOWN;
  auto r = m.trigger(c.t, [&](std::optional<Transition> which) {
    if (!which) {
      during_on_error = m.state();
      return CallbackReturn::SUCCESS;
    }
    return CallbackReturn::ERROR;
  });
  EXPECT_EQ(r.outcome, CallbackReturn::ERROR);
  EXPECT_EQ(during_on_error, State::ERROR_PROCESSING);
  EXPECT_EQ(m.state(), State::UNCONFIGURED);
}

TEST_P(EveryTransition, ErrorWithFailingOnErrorGivesFinalized) {
  const Case c = GetParam();
  for (CallbackReturn on_error : {CallbackReturn::FAILURE, CallbackReturn::ERROR}) {
    auto m = machine_in(c.from);
    m.trigger(c.t, [&](std::optional<Transition> which) { return which ? CallbackReturn::ERROR : on_error; });
    EXPECT_EQ(m.state(), State::FINALIZED);
  }
}

TEST_P(EveryTransition, ExceptionCountsAsError) {
  const Case c = GetParam();
  auto m = machine_in(c.from);
  auto r = m.trigger(c.t, [&](std::optional<Transition> which) -> CallbackReturn {
    if (!which) return CallbackReturn::SUCCESS;
    throw std::runtime_error("boom");
  });
  EXPECT_EQ(r.outcome, CallbackReturn::ERROR);
  EXPECT_EQ(r.message, "exception: boom");
  EXPECT_EQ(m.state(), State::UNCONFIGURED);
}

TEST_P(EveryTransition, ExceptionInOnErrorGivesFinalized) {
  const Case c = GetParam();
  auto m = machine_in(c.from);
  m.trigger(c.t, [&](std::optional<Transition>) -> CallbackReturn { throw std::runtime_error("boom"); });
  EXPECT_EQ(m.state(), State::FINALIZED);
}

INSTANTIATE_TEST_SUITE_P(Rcl, EveryTransition, ::testing::ValuesIn(kCases), [](const auto& param_info) {
  return std::string(to_string(param_info.param.t)) + "_from_" + std::string(to_string(param_info.param.from));
});

TEST(Lifecycle, InvalidTransitionsAreRejectedWithoutRunningCallbacks) {
  const State primaries[] = {State::UNCONFIGURED, State::INACTIVE, State::ACTIVE, State::FINALIZED};
  const Transition all[] = {Transition::CONFIGURE, Transition::CLEANUP, Transition::ACTIVATE, Transition::DEACTIVATE,
                            Transition::SHUTDOWN};
  int rejected = 0;
  for (State s : primaries) {
    for (Transition t : all) {
      if (is_valid(s, t)) continue;
      LifecycleStateMachine m = s == State::FINALIZED ? machine_in(State::FINALIZED) : machine_in(s);
      bool ran = false;
      auto r = m.trigger(t, [&](std::optional<Transition>) {
        ran = true;
        return CallbackReturn::SUCCESS;
      });
      EXPECT_FALSE(r.accepted);
      EXPECT_FALSE(ran);
      EXPECT_EQ(m.state(), s);
      EXPECT_EQ(r.message, "cannot " + std::string(to_string(t)) + " from state " + std::string(to_string(s)));
      ++rejected;
    }
  }
  EXPECT_EQ(rejected, 20 - 7);
}

TEST(Lifecycle, PathBetweenPrimaryStates) {
  using V = std::vector<Transition>;
  EXPECT_EQ(path(State::UNCONFIGURED, State::ACTIVE), (V{Transition::CONFIGURE, Transition::ACTIVATE}));
  EXPECT_EQ(path(State::ACTIVE, State::UNCONFIGURED), (V{Transition::DEACTIVATE, Transition::CLEANUP}));
  EXPECT_EQ(path(State::ACTIVE, State::INACTIVE), (V{Transition::DEACTIVATE}));
  EXPECT_EQ(path(State::INACTIVE, State::FINALIZED), (V{Transition::SHUTDOWN}));
  EXPECT_EQ(path(State::ACTIVE, State::ACTIVE), V{});
  EXPECT_EQ(path(State::FINALIZED, State::ACTIVE), V{});
}

TEST(Lifecycle, NamesRoundTrip) {
  for (int i = 0; i <= static_cast<int>(State::ERROR_PROCESSING); ++i)
    EXPECT_EQ(state_from_string(to_string(static_cast<State>(i))), static_cast<State>(i));
  for (int i = 0; i <= static_cast<int>(Transition::SHUTDOWN); ++i)
    EXPECT_EQ(transition_from_string(to_string(static_cast<Transition>(i))), static_cast<Transition>(i));
  EXPECT_FALSE(transition_from_string("explode"));
}

}  // namespace
}  // namespace exg::component
