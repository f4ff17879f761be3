#include "runtime/component/component.hpp"

#include <cstdlib>
#include <fnmatch.h>
#include <future>
#include <random>
#include <unistd.h>

#include <spdlog/sinks/stdout_color_sinks.h>

#include "runtime/component/log_sink.hpp"

namespace exg::component {

using namespace exg::msg;

std::string full_name(const std::string& ns, const std::string& name) {
  std::string n = ns;
  while (!n.empty() && n.front() == '/') n.erase(0, 1);
  while (!n.empty() && n.back() == '/') n.pop_back();
  if (name.empty()) return n;
  return n.empty() ? name : n + "/" + name;
}

Time now_msg_time() {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                      std::chrono::system_clock::now().time_since_epoch())
                      .count();
  return Time{static_cast<int32_t>(ns / 1000000000), static_cast<uint32_t>(ns % 1000000000)};
}

Component::Component(const ComponentOptions& options)
    : options_(options),
      full_name_(component::full_name(options.ns, options.name)),
      participant_(options.participant ? options.participant
                                       : std::make_shared<dds::Participant>("exg/" + full_name_)),
      incarnation_(std::random_device{}() ^ (static_cast<uint64_t>(getpid()) << 32)),
      executor_(*participant_) {
  if (options.name.empty()) throw std::invalid_argument("a component needs a name");
  for (const char* topic : {"state", "transition_event", "parameter_event", "exg/heartbeat", "exg/log"})
    publishes(topic);
  for (const char* service : {"change_state", "get_state", "get_parameter", "set_parameter", "list_parameters"})
    serves(service);
  logger_ = std::make_shared<spdlog::logger>(
      full_name_, spdlog::sinks_init_list{std::make_shared<spdlog::sinks::stderr_color_sink_mt>(),
                                          std::make_shared<DdsLogSink>(*participant_, full_name_)});
  logger_->set_pattern("[%H:%M:%S.%e] [%^%l%$] [%n] %v");
  executor_.set_error_handler([this](const std::exception& e) { logger_->error("callback failed: {}", e.what()); });
}

Component::~Component() { stop(); }

std::string Component::resolve(const std::string& topic) const {
  if (auto it = options_.remaps.find(topic); it != options_.remaps.end()) return it->second;
  if (topic.rfind("exg/", 0) == 0) return topic;
  if (!topic.empty() && topic.front() == '/') return topic.substr(1);
  const std::string resolved = "exg/" + full_name_ + "/" + topic;
  if (auto it = options_.remaps.find(resolved); it != options_.remaps.end()) return it->second;
  return resolved;
}

void Component::serves(const std::string& service) {
  interfaces_.subscribe.insert(dds::request_topic(resolve(service)));
  interfaces_.publish.insert(dds::reply_topic(resolve(service)));
}

void Component::calls(const std::string& service) {
  interfaces_.publish.insert(dds::request_topic(resolve(service)));
  interfaces_.subscribe.insert(dds::reply_topic(resolve(service)));
}

const std::string& Component::declared(const std::set<std::string>& names, const std::string& topic,
                                       const char* verb) const {
  for (const auto& pattern : names)
    if (fnmatch(pattern.c_str(), topic.c_str(), 0) == 0) return topic;
  throw std::logic_error(full_name_ + " (" + options_.type + ") uses topic '" + topic +
                         "' without declaring it: its constructor must say it " + verb +
                         " it, which is what `exg security` grants it");
}

void Component::start() {
  auto& pp = *participant_;
  state_writer_ = std::make_unique<dds::Writer<LifecycleState>>(pp, resolve("state"), dds::QosProfile::state);
  // Transient-local with a history: a manager that joins late (respawned) still
  // learns what changed while it was away.
  transition_events_ =
      std::make_unique<dds::Writer<TransitionEvent>>(pp, resolve("transition_event"), dds::QosProfile::state, 16);
  parameter_events_ =
      std::make_unique<dds::Writer<ParameterEvent>>(pp, resolve("parameter_event"), dds::QosProfile::state, 64);
  change_state_ = make_service<ChangeStateRequest, ChangeStateReply>("change_state", [this](const auto& req) {
    const TransitionResult r = run_transition(req.transition, req.requester.empty() ? "unknown" : req.requester);
    ChangeStateReply rep;
    rep.status.ok = r.accepted && r.outcome == CallbackReturn::SUCCESS;
    rep.status.message = r.message;
    rep.outcome = r.accepted ? std::string(to_string(r.outcome)) : "REJECTED";
    rep.state = r.state;
    return rep;
  });
  get_state_ = make_service<GetStateRequest, GetStateReply>("get_state", [this](const auto&) {
    GetStateReply rep;
    rep.status.ok = true;
    rep.state = state();
    return rep;
  });
  get_param_ = make_service<GetParameterRequest, GetParameterReply>("get_parameter", [this](const auto& req) {
    GetParameterReply rep;
    rep.param = describe(req.name);
    rep.status.ok = true;
    return rep;
  });
  set_param_ = make_service<SetParameterRequest, SetParameterReply>(
      "set_parameter", [this](const SetParameterRequest& req) { return set_parameter(req); });
  list_params_ = make_service<ListParametersRequest, ListParametersReply>("list_parameters", [this](const auto&) {
    ListParametersReply rep;
    for (const auto& n : params_.names()) rep.params.push_back(describe(n));
    rep.status.ok = true;
    return rep;
  });
  publish_state();
  executor_.start();

  heartbeat_writer_ = std::make_unique<dds::Writer<Heartbeat>>(pp, "exg/heartbeat", dds::QosProfile::sensor);
  heartbeat_thread_ = std::thread([this] { heartbeat_loop(); });
}

void Component::live(const std::string& name, std::function<void()> on_change) {
  params_.set_apply(name, ParamApply::LIVE);
  if (on_change) on_change_[name] = std::move(on_change);
}

SetParameterReply Component::set_parameter(const SetParameterRequest& req) {
  YAML::Node value;
  try {
    value = YAML::Load(req.value);
  } catch (const YAML::Exception& e) {
    throw ParamError("parameter '" + req.name + "': '" + req.value + "' is not valid YAML: " + e.msg);
  }
  const ParamDecl& decl = params_.decl(req.name);
  const std::string parsed = to_yaml(parse_param(decl, value));  // a bad value is refused whatever else holds
  const State s = state();
  const bool configured = s == State::INACTIVE || s == State::ACTIVE;
  if (decl.apply == ParamApply::READ_ONLY) throw ParamError("parameter '" + req.name + "' is read-only", req.name);
  if (decl.apply == ParamApply::AT_CONFIGURE && configured) {
    if (!req.at_configure)
      throw ParamError("parameter '" + req.name + "' takes effect at configure and '" + full_name_ + "' is " +
                           std::string(to_string(s)) +
                           ": setting it now would change nothing (--at-configure stores it for the next configure)",
                       req.name);
    pending_[req.name] = value;
    logger_->info("parameter {} = {} stored for the next configure", req.name, parsed);
  } else {
    const ParamValue before = params_.value(req.name);
    params_.set(req.name, value);
    if (auto cb = on_change_.find(req.name); cb != on_change_.end()) {
      try {
        cb->second();
      } catch (const std::exception& e) {
        params_.set(req.name, YAML::Load(to_yaml(before)));
        throw ParamError("parameter '" + req.name + "' could not be applied: " + e.what() + " (kept " + to_yaml(before) +
                             ")",
                         req.name);
      }
    }
    pending_.erase(req.name);
    logger_->info("parameter {} set to {}", req.name, parsed);
  }
  set_at_runtime_.insert(req.name);
  try {
    parameter_events_->write(ParameterEvent{now_msg_time(), full_name_, incarnation_, req.name, parsed});
  } catch (const std::exception& e) {
    logger_->warn("publishing parameter event: {}", e.what());
  }
  SetParameterReply rep;
  rep.param = describe(req.name);
  rep.status.ok = true;
  return rep;
}

void Component::stop() {
  {
    std::lock_guard lock(heartbeat_mutex_);
    heartbeat_stop_ = true;
  }
  heartbeat_cv_.notify_all();
  if (heartbeat_thread_.joinable()) heartbeat_thread_.join();
  executor_.stop();
}

std::string host_name() {
  if (const char* named = std::getenv("EXG_HOST"); named && *named) return named;
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  return host;
}

void Component::heartbeat_loop() {
  Heartbeat hb;
  hb.component = full_name_;
  hb.pid = getpid();
  hb.incarnation = incarnation_;
  hb.host = host_name();
  std::unique_lock lock(heartbeat_mutex_);
  while (!heartbeat_stop_) {
    hb.state = state();
    hb.stamp = now_msg_time();
    try {
      heartbeat_writer_->write(hb);
    } catch (const std::exception& e) {
      logger_->warn("heartbeat: {}", e.what());
    }
    heartbeat_cv_.wait_for(lock, options_.heartbeat_period, [this] { return heartbeat_stop_; });
  }
}

TransitionResult Component::transition(Transition t, const std::string& requester) {
  if (executor_.in_executor_thread()) return run_transition(t, requester);
  auto done = std::make_shared<std::promise<TransitionResult>>();
  auto result = done->get_future();
  executor_.post([this, t, requester, done] { done->set_value(run_transition(t, requester)); });
  return result.get();
}

void Component::check_overrides() const {
  const YAML::Node& given = options_.params;
  if (!given || given.IsNull()) return;
  if (!given.IsMap()) throw ParamError("parameters must be a map of name: value");
  for (const auto& kv : given) parse_param(params_.decl(kv.first.as<std::string>()), kv.second);
}

CallbackReturn Component::dispatch(std::optional<Transition> t) {
  if (!t) return on_error();
  switch (*t) {
    case Transition::CONFIGURE:
      if (!overrides_applied_) {
        // A bad value is the user's mistake, not the component's: FAILURE, with
        // the message naming the parameter and its range.
        try {
          // A value set at runtime before this first configure is newer than the
          // launch file's (the lifecycle manager restores them so after a respawn).
          // (A yaml-cpp Node is a reference: build the filtered copy apart.)
          if (options_.params && options_.params.IsMap()) {
            YAML::Node launch_values(YAML::NodeType::Map);
            for (const auto& kv : options_.params)
              if (!set_at_runtime_.count(kv.first.as<std::string>())) launch_values[kv.first.as<std::string>()] = kv.second;
            params_.set_all(launch_values);
          } else {
            params_.set_all(options_.params);
          }
        } catch (const ParamError& e) {
          failure_message_ = e.what();
          return CallbackReturn::FAILURE;
        }
        overrides_applied_ = true;
      }
      try {
        for (const auto& [name, value] : pending_) params_.set(name, value);
      } catch (const ParamError& e) {
        failure_message_ = e.what();
        return CallbackReturn::FAILURE;
      }
      pending_.clear();
      return on_configure();
    case Transition::CLEANUP: return on_cleanup();
    case Transition::ACTIVATE: return on_activate();
    case Transition::DEACTIVATE: return on_deactivate();
    case Transition::SHUTDOWN: return on_shutdown();
  }
  return CallbackReturn::ERROR;
}

TransitionResult Component::run_transition(Transition t, const std::string& requester) {
  failure_message_.clear();
  const State start = machine_.state();
  TransitionResult r = machine_.trigger(t, [&](std::optional<Transition> which) {
    state_ = machine_.state();
    publish_state();
    return dispatch(which);
  });
  if (r.outcome == CallbackReturn::FAILURE && !failure_message_.empty()) r.message = failure_message_;
  state_ = machine_.state();
  publish_state();
  if (!r.accepted) logger_->warn("{}", r.message);
  else if (r.outcome == CallbackReturn::SUCCESS) logger_->info("{} -> {}", to_string(t), to_string(r.state));
  else logger_->error("{} {}: {} (now {})", to_string(t), to_string(r.outcome), r.message, to_string(r.state));
  if (transition_events_) {
    try {
      transition_events_->write(TransitionEvent{now_msg_time(), full_name_, incarnation_, t, start, r.state,
                                                r.accepted ? std::string(to_string(r.outcome)) : "REJECTED", requester});
    } catch (const std::exception& e) {
      logger_->warn("publishing transition event: {}", e.what());
    }
  }
  return r;
}

void Component::publish_state() {
  if (!state_writer_) return;
  LifecycleState msg;
  msg.component = full_name_;
  msg.state = state_.load();
  msg.type = options_.type;
  try {
    state_writer_->write(msg);
  } catch (const std::exception& e) {
    logger_->warn("publishing state: {}", e.what());
  }
}

ParameterInfo Component::describe(const std::string& name) const {
  const ParamDecl& d = params_.decl(name);
  ParameterInfo info;
  info.name = d.name;
  info.type = static_cast<ParameterType>(d.type());
  info.value = to_yaml(params_.value(name));
  info.default_value = to_yaml(d.default_value);
  info.range = d.range();
  info.description = d.description;
  info.applies = to_string(d.apply);
  if (auto it = pending_.find(name); it != pending_.end()) info.pending = to_yaml(parse_param(d, it->second));
  return info;
}

}  // namespace exg::component
