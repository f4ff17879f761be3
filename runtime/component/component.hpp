// The Component base: a ROS 2 style managed node on DDS.
//
// A component publishes its lifecycle state on exg/<name>/state, each transition
// on exg/<name>/transition_event and each runtime parameter change on
// exg/<name>/parameter_event (both kept for late joiners), serves
// exg/<name>/{change_state,get_state,get_parameter,set_parameter,list_parameters},
// sends a heartbeat on exg/heartbeat from its own thread (liveliness of the
// process, even while a callback is busy), and publishes its log on exg/log.
// All callbacks — lifecycle, readers, timers, services — run on the component's
// one executor thread.
//
// Constructor contract for subclasses (what EXG_REGISTER_COMPONENT calls):
//   explicit MyComponent(const exg::component::ComponentOptions& options);
// The constructor declares parameters and the topics and services the component uses
// (publishes, subscribes, serves, calls) and creates nothing on DDS; writers, readers
// and services are made in on_configure / on_activate, each on a declared name.
#pragma once
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <functional>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include <spdlog/logger.h>
#include <yaml-cpp/yaml.h>

#include "exg/msg/types.hpp"
#include "runtime/component/lifecycle.hpp"
#include "runtime/component/parameters.hpp"
#include "runtime/dds/executor.hpp"
#include "runtime/dds/participant.hpp"
#include "runtime/dds/reader.hpp"
#include "runtime/dds/service.hpp"
#include "runtime/dds/writer.hpp"

namespace exg::component {

struct ComponentOptions {
  std::string type;  // plugin type, e.g. "demo::Talker"
  std::string name;  // e.g. "talker"
  std::string ns;    // namespace, e.g. "robot1"; may be empty
  YAML::Node params;                          // values applied at the first configure
  std::map<std::string, std::string> remaps;  // topic name (as the component writes it) -> actual name
  std::shared_ptr<dds::Participant> participant;
  std::chrono::milliseconds heartbeat_period{100};
};

// The topics a component may publish and subscribe (names or fnmatch patterns, '*'
// matching '/' too): what `exg security create-enclave` grants it and nothing more.
struct Interfaces {
  std::set<std::string> publish;
  std::set<std::string> subscribe;
};

// "ns/name", or "name" without a namespace.
std::string full_name(const std::string& ns, const std::string& name);

class Component {
 public:
  explicit Component(const ComponentOptions& options);
  virtual ~Component();
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;

  // Creates the lifecycle and parameter services and starts the executor and the
  // heartbeat. Called once, after construction, by whoever hosts the component.
  void start();
  // Stops heartbeat and executor; the component answers nothing afterwards.
  void stop();

  // Performs a lifecycle transition on the executor thread and waits for it.
  // `requester` is who asked, as its transition event says.
  TransitionResult transition(Transition t, const std::string& requester = "host");

  const std::string& full_name() const { return full_name_; }
  const std::string& type() const { return options_.type; }
  State state() const { return state_.load(); }
  Parameters& params() { return params_; }
  // Checks the parameter overrides it was given against its declarations without
  // applying them (configure does), so that a host can refuse it at load.
  // @throws ParamError naming the first bad one.
  void check_overrides() const;

  // Where a topic name points: a remap if one matches; names starting with "exg/"
  // or "/" are absolute; anything else is private: exg/<full name>/<topic>.
  std::string resolve(const std::string& topic) const;

  // Every topic it declared, resolved, with the base's own (state, events, lifecycle
  // and parameter services, exg/heartbeat, exg/log); a service is its request and
  // reply topics.
  const Interfaces& interfaces() const { return interfaces_; }

 protected:
  virtual CallbackReturn on_configure() { return CallbackReturn::SUCCESS; }
  virtual CallbackReturn on_cleanup() { return CallbackReturn::SUCCESS; }
  virtual CallbackReturn on_activate() { return CallbackReturn::SUCCESS; }
  virtual CallbackReturn on_deactivate() { return CallbackReturn::SUCCESS; }
  virtual CallbackReturn on_shutdown() { return CallbackReturn::SUCCESS; }
  virtual CallbackReturn on_error() { return CallbackReturn::SUCCESS; }

  template <class T>
  T param(const std::string& name) const {
    return params_.get<T>(name);
  }

  // The topics and services it uses, declared in the constructor (names as make_writer
  // and the rest take them; patterns allowed). Writers, readers and services on names
  // not declared are refused, so the declaration is what the component does, and the
  // permissions made from it (`exg security`) hold under EXG_SECURITY.
  void publishes(const std::string& topic) { interfaces_.publish.insert(resolve(topic)); }
  void subscribes(const std::string& topic) { interfaces_.subscribe.insert(resolve(topic)); }
  void serves(const std::string& service);  // its request topic subscribed, its reply published
  void calls(const std::string& service);   // the other way round

  template <class T>
  std::unique_ptr<dds::Writer<T>> make_writer(const std::string& topic, dds::QosProfile qos, int depth = 0) {
    return std::make_unique<dds::Writer<T>>(*participant_, declared(interfaces_.publish, resolve(topic), "publishes"),
                                            qos, depth);
  }
  template <class T>
  std::unique_ptr<dds::Reader<T>> make_reader(const std::string& topic, dds::QosProfile qos,
                                              typename dds::Reader<T>::Callback cb) {
    return std::make_unique<dds::Reader<T>>(
        *participant_, executor_, declared(interfaces_.subscribe, resolve(topic), "subscribes"), qos, std::move(cb));
  }
  // The same, handing each sample over in place (dds::Borrowed): for large messages.
  template <class T>
    requires msg::Viewable<T>
  std::unique_ptr<dds::Reader<T>> make_reader(const std::string& topic, dds::QosProfile qos,
                                              typename dds::Reader<T>::BorrowedCallback cb) {
    return std::make_unique<dds::Reader<T>>(
        *participant_, executor_, declared(interfaces_.subscribe, resolve(topic), "subscribes"), qos, std::move(cb));
  }
  template <class Req, class Rep>
  std::unique_ptr<dds::Service<Req, Rep>> make_service(const std::string& name,
                                                       typename dds::Service<Req, Rep>::Handler h) {
    const std::string resolved = resolve(name);
    declared(interfaces_.subscribe, dds::request_topic(resolved), "serves");
    declared(interfaces_.publish, dds::reply_topic(resolved), "serves");
    return std::make_unique<dds::Service<Req, Rep>>(*participant_, executor_, resolved, std::move(h));
  }

  // Declares that `name` takes effect at once when set (read where it is used, or
  // applied by `on_change`, which runs on the executor thread after the new value is
  // stored; if it throws, the old value is put back and the setter told why).
  void live(const std::string& name, std::function<void()> on_change = {});
  // Declares that `name` cannot be set after launch.
  void read_only(const std::string& name) { params_.set_apply(name, ParamApply::READ_ONLY); }

  // Makes the current transition's FAILURE carry `why` (shown by `exg lifecycle set`).
  CallbackReturn fail(const std::string& why) {
    failure_message_ = why;
    return CallbackReturn::FAILURE;
  }

  spdlog::logger& log() { return *logger_; }
  dds::Executor& executor() { return executor_; }
  dds::Participant& participant() { return *participant_; }

 private:
  TransitionResult run_transition(Transition t, const std::string& requester);  // on the executor thread
  CallbackReturn dispatch(std::optional<Transition> t);
  void publish_state();
  void heartbeat_loop();
  exg::msg::ParameterInfo describe(const std::string& name) const;
  // `topic` when one of `names` matches it. @throws std::logic_error otherwise.
  const std::string& declared(const std::set<std::string>& names, const std::string& topic, const char* verb) const;

  ComponentOptions options_;
  std::string full_name_;
  Interfaces interfaces_;
  std::shared_ptr<dds::Participant> participant_;
  std::shared_ptr<spdlog::logger> logger_;
  Parameters params_;
  bool overrides_applied_ = false;
  std::set<std::string> set_at_runtime_;  // these keep their value over the launch's at the first configure
  std::map<std::string, std::function<void()>> on_change_;  // live parameters' callbacks
  std::map<std::string, YAML::Node> pending_;  // set --at-configure: applied at the next configure
  exg::msg::SetParameterReply set_parameter(const exg::msg::SetParameterRequest& req);
  std::string failure_message_;  // set by a callback that fails with a reason
  LifecycleStateMachine machine_;
  std::atomic<State> state_{State::UNCONFIGURED};
  uint64_t incarnation_;

  dds::Executor executor_;
  std::unique_ptr<dds::Writer<exg::msg::LifecycleState>> state_writer_;
  std::unique_ptr<dds::Writer<exg::msg::TransitionEvent>> transition_events_;
  std::unique_ptr<dds::Writer<exg::msg::ParameterEvent>> parameter_events_;
  std::unique_ptr<dds::Service<exg::msg::ChangeStateRequest, exg::msg::ChangeStateReply>> change_state_;
  std::unique_ptr<dds::Service<exg::msg::GetStateRequest, exg::msg::GetStateReply>> get_state_;
  std::unique_ptr<dds::Service<exg::msg::GetParameterRequest, exg::msg::GetParameterReply>> get_param_;
  std::unique_ptr<dds::Service<exg::msg::SetParameterRequest, exg::msg::SetParameterReply>> set_param_;
  std::unique_ptr<dds::Service<exg::msg::ListParametersRequest, exg::msg::ListParametersReply>> list_params_;

  std::unique_ptr<dds::Writer<exg::msg::Heartbeat>> heartbeat_writer_;
  std::thread heartbeat_thread_;
  std::mutex heartbeat_mutex_;
  std::condition_variable heartbeat_cv_;
  bool heartbeat_stop_ = false;
};

exg::msg::Time now_msg_time();
// This host's name, as every heartbeat carries it (Heartbeat.host): EXG_HOST when set
// (hosts that share a kernel, as network namespaces do, share gethostname's answer
// and their process ids), else gethostname's.
std::string host_name();

}  // namespace exg::component
