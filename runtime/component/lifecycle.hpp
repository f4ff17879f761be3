// The ROS 2 managed-node state machine (rcl_lifecycle's default), with no DDS in it.
//
//   transition   from          via           SUCCESS       FAILURE       ERROR
//   configure    Unconfigured  Configuring   Inactive      Unconfigured  ErrorProcessing
//   cleanup      Inactive      CleaningUp    Unconfigured  Inactive      ErrorProcessing
//   activate     Inactive      Activating    Active        Inactive      ErrorProcessing
//   deactivate   Active        Deactivating  Inactive      Active        ErrorProcessing
//   shutdown     Unconfigured, ShuttingDown  Finalized     Finalized     ErrorProcessing
//                Inactive, Active
//   (on_error)   ErrorProcessing             Unconfigured  Finalized     Finalized
//
// An exception thrown by a callback counts as ERROR.
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "exg/msg/types.hpp"

namespace exg::component {

using State = exg::msg::LifecycleStateId;
using Transition = exg::msg::Transition;

enum class CallbackReturn { SUCCESS, FAILURE, ERROR };

std::string_view to_string(State s);
std::string_view to_string(Transition t);
std::string_view to_string(CallbackReturn r);
std::optional<Transition> transition_from_string(std::string_view s);
std::optional<State> state_from_string(std::string_view s);

struct TransitionResult {
  bool accepted = false;  // false: the transition is not valid from the current state
  CallbackReturn outcome = CallbackReturn::SUCCESS;
  State state = State::UNKNOWN;  // state afterwards
  std::string message;           // why it was rejected, failed or errored
};

class LifecycleStateMachine {
 public:
  // Runs the user callback for `t` (called with the transition) or on_error
  // (called with std::nullopt). Exceptions are caught by trigger().
  using Callbacks = std::function<CallbackReturn(std::optional<Transition>)>;

  State state() const { return state_; }

  // Performs `t`. @returns accepted = false (state unchanged) when `t` is not valid now.
  TransitionResult trigger(Transition t, const Callbacks& callbacks);

 private:
  State state_ = State::UNCONFIGURED;
};

// Primary state a transition starts from is valid for; for shutdown any of three.
bool is_valid(State from, Transition t);

// The transitions that bring a component from primary state `from` to primary state
// `to`, e.g. UNCONFIGURED -> ACTIVE: configure, activate. Empty when equal or impossible.
std::vector<Transition> path(State from, State to);

}  // namespace exg::component
