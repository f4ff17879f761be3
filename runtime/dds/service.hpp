// Services over DDS, as ROS 2 does them: a request topic "<name>/request" and a
// reply topic "<name>/reply"; Req and Rep are IDL structs whose first field is
// `RequestId id` (correlation) and, for Rep, whose second is `ReplyStatus status`.
#pragma once
#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "runtime/dds/reader.hpp"
#include "runtime/dds/writer.hpp"

namespace exg::dds {

// Why a call produced no reply.
class ServiceError : public std::runtime_error {
 public:
  enum class Kind { no_server, timeout, abandoned };
  ServiceError(Kind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
  Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

// The two topics of the service NAME (one place for the suffixes every side uses).
inline std::string request_topic(const std::string& service) { return service + "/request"; }
inline std::string reply_topic(const std::string& service) { return service + "/reply"; }

// Replies are kept (transient local, last 16) so a client whose reply reader the
// server discovers a moment after the request still gets its answer.
constexpr int kReplyHistory = 16;

// Serves requests on the executor's thread. An exception from the handler becomes a
// reply with status.ok = false and its message; the service stays up.
template <class Req, class Rep>
class Service {
 public:
  using Handler = std::function<Rep(const Req&)>;

  Service(Participant& participant, Executor& executor, const std::string& name, Handler handler)
      : name_(name),
        replies_(participant, reply_topic(name), QosProfile::state, kReplyHistory),
        requests_(participant, executor, request_topic(name), QosProfile::command,
                  [this, h = std::move(handler)](const Req& req) { serve(req, h); }) {}

  const std::string& name() const { return name_; }

 private:
  void serve(const Req& req, const Handler& handler) {
    Rep rep{};
    try {
      rep = handler(req);
      if (!rep.status.ok && rep.status.message.empty()) rep.status.message = "failed";
    } catch (const std::exception& e) {
      rep = Rep{};
      rep.status.ok = false;
      rep.status.message = e.what();
    }
    rep.id = req.id;
    replies_.write(rep);
  }

  std::string name_;
  Writer<Rep> replies_;
  Reader<Req> requests_;
};

std::string make_client_id();

// Blocking client. One call at a time per Client object.
template <class Req, class Rep>
class Client {
 public:
  Client(Participant& participant, const std::string& name)
      : name_(name),
        client_id_(make_client_id()),
        requests_(participant, request_topic(name), QosProfile::command),
        replies_(participant, reply_topic(name), QosProfile::state, kReplyHistory) {
    waitset_ = check(dds_create_waitset(participant.handle()), "creating waitset");
    condition_ = check(dds_create_readcondition(replies_.handle(), DDS_ANY_STATE), "creating read condition");
    check(dds_waitset_attach(waitset_, condition_, 0), "attaching read condition");
  }
  ~Client() { dds_delete(waitset_); }

  // Waits until a server is discovered; false on timeout (or when `give_up` says so).
  bool wait_for_server(std::chrono::milliseconds timeout, const std::function<bool()>& give_up = {}) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (requests_.matched() == 0 || replies_.matched() == 0) {
      if (std::chrono::steady_clock::now() >= deadline || (give_up && give_up())) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
  }

  // Says, while a call waits, that its answer is no longer wanted (e.g. the server's
  // process was lost: the answer will never come).
  using Abandon = std::function<bool()>;

  // Sends `req` (its id is filled in) and returns the server's reply. The reply's
  // status says whether the server handled it.
  // @throws ServiceError(no_server) when no server appears within `timeout`,
  //         ServiceError(timeout) when the server does not answer within `timeout`,
  //         ServiceError(abandoned) when `abandon` says so first (asked every 50 ms).
  Rep call(Req req, std::chrono::milliseconds timeout = std::chrono::seconds(5), const Abandon& abandon = {}) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    auto give_up = [&] {
      if (abandon && abandon())
        throw ServiceError(ServiceError::Kind::abandoned, "call to service '" + name_ + "' abandoned");
    };
    give_up();
    if (!wait_for_server(timeout, abandon)) {
      give_up();
      throw ServiceError(ServiceError::Kind::no_server,
                         "no server for service '" + name_ + "' (waited " + seconds(timeout) + ")");
    }
    req.id.client = client_id_;
    req.id.seq = ++seq_;
    std::vector<dds_instance_handle_t> sent_to = send(req, deadline, timeout, give_up);
    constexpr auto kAskEvery = std::chrono::milliseconds(50);
    while (true) {
      for (Rep& rep : replies_.take())
        if (rep.id.client == client_id_ && rep.id.seq == seq_) return rep;
      give_up();
      // A request reaches only the servers matched when it was written. A server
      // whose process died stays matched until its lease runs out, and its successor
      // (respawned, restored, answering other calls) may match a moment after the
      // write: it never sees the request, and the call would wait out its timeout.
      // Once every server the request went to is gone, it reached no one alive: send
      // it again, to whoever serves now.
      if (!sent_to.empty() && none_still_matched(sent_to)) sent_to.clear();
      if (sent_to.empty() && requests_.matched() > 0) sent_to = send(req, deadline, timeout, give_up);
      const auto left = deadline - std::chrono::steady_clock::now();
      if (left <= std::chrono::nanoseconds(0))
        throw ServiceError(ServiceError::Kind::timeout,
                           "service '" + name_ + "' did not answer within " + seconds(timeout));
      const auto wait = std::min<std::chrono::nanoseconds>(left, kAskEvery);
      dds_waitset_wait(waitset_, nullptr, 0, std::chrono::duration_cast<std::chrono::nanoseconds>(wait).count());
    }
  }

  // Requests written so far, resends included.
  uint64_t requests_sent() const { return sent_; }

  const std::string& name() const { return name_; }

 private:
  static std::string seconds(std::chrono::milliseconds d) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f s", d.count() / 1000.0);
    return buf;
  }

  // Writes `req` and returns the servers it went to: those matched before the write.
  // (One that matches during the write may get it too, and be sent it again if all
  // of those die before answering: a window of microseconds, against a call lost.)
  template <class GiveUp>
  std::vector<dds_instance_handle_t> send(const Req& req, std::chrono::steady_clock::time_point deadline,
                                          std::chrono::milliseconds timeout, const GiveUp& give_up) {
    std::vector<dds_instance_handle_t> to = requests_.matched_readers();
    // A reliable write blocks while a matched reader does not acknowledge; a server
    // whose process died stays matched until its DDS lease runs out (a few seconds),
    // so a write that times out is tried again until the call's own deadline.
    while (true) {
      try {
        requests_.write(req);
        ++sent_;
        return to;
      } catch (const DdsError& e) {
        if (e.code() != DDS_RETCODE_TIMEOUT) throw;
        give_up();
        if (std::chrono::steady_clock::now() >= deadline)
          throw ServiceError(ServiceError::Kind::timeout,
                             "service '" + name_ + "' took no request within " + seconds(timeout));
      }
    }
  }

  bool none_still_matched(const std::vector<dds_instance_handle_t>& readers) const {
    const std::vector<dds_instance_handle_t> now = requests_.matched_readers();
    return std::none_of(readers.begin(), readers.end(),
                        [&](dds_instance_handle_t r) { return std::find(now.begin(), now.end(), r) != now.end(); });
  }

  std::string name_;
  std::string client_id_;
  uint64_t seq_ = 0;
  std::atomic<uint64_t> sent_{0};
  Writer<Req> requests_;
  Reader<Rep> replies_;
  dds_entity_t waitset_;
  dds_entity_t condition_;
};

}  // namespace exg::dds
