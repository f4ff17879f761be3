#include "runtime/component/lifecycle.hpp"

#include <array>

namespace exg::component {

namespace {

struct Row {
  Transition t;
  State from;
  State via;
  State on_success;
  State on_failure;
};

constexpr std::array<Row, 4> kRows{{
    {Transition::CONFIGURE, State::UNCONFIGURED, State::CONFIGURING, State::INACTIVE, State::UNCONFIGURED},
    {Transition::CLEANUP, State::INACTIVE, State::CLEANING_UP, State::UNCONFIGURED, State::INACTIVE},
    {Transition::ACTIVATE, State::INACTIVE, State::ACTIVATING, State::ACTIVE, State::INACTIVE},
    {Transition::DEACTIVATE, State::ACTIVE, State::DEACTIVATING, State::INACTIVE, State::ACTIVE},
}};

constexpr std::array<std::string_view, 11> kStateNames{
    "unknown",  "unconfigured",  "inactive",   "active",       "finalized",       "configuring",
    "cleaning_up", "shutting_down", "activating", "deactivating", "error_processing"};
constexpr std::array<std::string_view, 5> kTransitionNames{"configure", "cleanup", "activate", "deactivate",
                                                           "shutdown"};

CallbackReturn run_guarded(const LifecycleStateMachine::Callbacks& cb, std::optional<Transition> t,
                           std::string& message) {
  try {
    return cb(t);
  } catch (const std::exception& e) {
    message = std::string("exception: ") + e.what();
  } catch (...) {
    message = "unknown exception";
  }
  return CallbackReturn::ERROR;
}

}  // namespace

std::string_view to_string(State s) {
  const auto i = static_cast<std::size_t>(s);
  return i < kStateNames.size() ? kStateNames[i] : "invalid";
}

std::string_view to_string(Transition t) {
  const auto i = static_cast<std::size_t>(t);
  return i < kTransitionNames.size() ? kTransitionNames[i] : "invalid";
}

std::string_view to_string(CallbackReturn r) {
  switch (r) {
    case CallbackReturn::SUCCESS: return "SUCCESS";
    case CallbackReturn::FAILURE: return "FAILURE";
    case CallbackReturn::ERROR: return "ERROR";
  }
  return "?";
}

std::optional<Transition> transition_from_string(std::string_view s) {
  for (std::size_t i = 0; i < kTransitionNames.size(); ++i)
    if (kTransitionNames[i] == s) return static_cast<Transition>(i);
  return std::nullopt;
}

std::optional<State> state_from_string(std::string_view s) {
  for (std::size_t i = 0; i < kStateNames.size(); ++i)
    if (kStateNames[i] == s) return static_cast<State>(i);
  return std::nullopt;
}

bool is_valid(State from, Transition t) {
  if (t == Transition::SHUTDOWN)
    return from == State::UNCONFIGURED || from == State::INACTIVE || from == State::ACTIVE;
  for (const Row& r : kRows)
    if (r.t == t) return r.from == from;
  return false;
}

TransitionResult LifecycleStateMachine::trigger(Transition t, const Callbacks& callbacks) {
  TransitionResult result;
  if (!is_valid(state_, t)) {
    result.state = state_;
    result.message = "cannot " + std::string(to_string(t)) + " from state " + std::string(to_string(state_));
    return result;
  }
  result.accepted = true;
  State on_success = State::FINALIZED, on_failure = State::FINALIZED;
  state_ = State::SHUTTING_DOWN;
  for (const Row& r : kRows) {
    if (r.t == t) {
      state_ = r.via;
      on_success = r.on_success;
      on_failure = r.on_failure;
    }
  }
  result.outcome = run_guarded(callbacks, t, result.message);
  switch (result.outcome) {
    case CallbackReturn::SUCCESS: state_ = on_success; break;
    case CallbackReturn::FAILURE:
      state_ = on_failure;
      if (result.message.empty()) result.message = std::string(to_string(t)) + " failed";
      break;
    case CallbackReturn::ERROR: {
      state_ = State::ERROR_PROCESSING;
      std::string error_message;
      const CallbackReturn handled = run_guarded(callbacks, std::nullopt, error_message);
      state_ = handled == CallbackReturn::SUCCESS ? State::UNCONFIGURED : State::FINALIZED;
      if (result.message.empty()) result.message = std::string(to_string(t)) + " raised an error";
      if (!error_message.empty()) result.message += "; on_error: " + error_message;
      break;
    }
  }
  result.state = state_;
  return result;
}

std::vector<Transition> path(State from, State to) {
  if (from == to || from == State::FINALIZED) return {};
  if (to == State::FINALIZED) return is_valid(from, Transition::SHUTDOWN) ? std::vector{Transition::SHUTDOWN}
                                                                          : std::vector<Transition>{};
  auto rank = [](State s) {
    return s == State::UNCONFIGURED ? 0 : s == State::INACTIVE ? 1 : s == State::ACTIVE ? 2 : -1;
  };
  const int a = rank(from), b = rank(to);
  if (a < 0 || b < 0) return {};
  static constexpr Transition up[] = {Transition::CONFIGURE, Transition::ACTIVATE};
  static constexpr Transition down[] = {Transition::CLEANUP, Transition::DEACTIVATE};
  std::vector<Transition> steps;
  for (int i = a; i < b; ++i) steps.push_back(up[i]);
  for (int i = a; i > b; --i) steps.push_back(down[i - 1]);
  return steps;
}

}  // namespace exg::component
