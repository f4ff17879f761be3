// Typed DDS reader. With a callback and an executor, the callback runs on the
// executor's thread for every valid sample; without, take() polls. Samples are read
// from their CDR straight into the C++ message (exg/msg/cdr.hpp), or, for a callback
// that takes a Borrowed<T>, viewed where Cyclone received them, with no copy of their
// sequences of numbers (types with a View: clouds, object estimates).
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "exg/msg/types.hpp"
#include "runtime/dds/borrowed.hpp"
#include "runtime/dds/cdr_take.hpp"
#include "runtime/dds/error.hpp"
#include "runtime/dds/executor.hpp"
#include "runtime/dds/participant.hpp"
#include "runtime/dds/qos.hpp"

namespace exg::dds {

template <class T>
class Reader {
 public:
  using Tr = exg::msg::Traits<T>;
  using Callback = std::function<void(const T&)>;
  using BorrowedCallback = std::function<void(Borrowed<T>&&)>;  // keep it by moving it away

  Reader(Participant& participant, const std::string& topic, QosProfile profile, int depth = 0)
      : topic_name_(topic) {
    Qos qos(profile);
    if (depth > 0) dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, depth);
    handle_ = check(dds_create_reader(participant.handle(), participant.topic(topic, Tr::descriptor()), qos.get(),
                                      nullptr),
                    "creating reader on '" + topic + "'");
  }

  Reader(Participant& participant, Executor& executor, const std::string& topic, QosProfile profile,
         Callback on_message, int depth = 0)
      : Reader(participant, topic, profile, depth) {
    on_data(executor, [this, cb = std::move(on_message)] { take_each(cb); });
  }

  Reader(Participant& participant, Executor& executor, const std::string& topic, QosProfile profile,
         BorrowedCallback on_sample, int depth = 0)
    requires msg::Viewable<T>
      : Reader(participant, topic, profile, depth) {
    on_data(executor, [this, cb = std::move(on_sample)] {
      take_cdr(handle_, topic_name_, Tr::type_name, [&](ReceivedCdr& bytes) -> const char* {
        Borrowed<T> sample;
        if (const char* why = sample.read(bytes)) return why;
        cb(std::move(sample));
        return nullptr;
      });
    });
  }

  ~Reader() {
    if (executor_) executor_->remove(callback_id_);
    dds_delete(handle_);  // deletes the read condition with it
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // Takes every available valid sample.
  std::vector<T> take() {
    std::vector<T> out;
    if (fixed_size()) {
      take_c([&](const typename Tr::C& c) { Tr::from_c(c, out.emplace_back()); });
      return out;
    }
    take_cdr(handle_, topic_name_, Tr::type_name, [&](msg::CdrReader& r) {
      T& m = out.emplace_back();
      if (Tr::cdr_read(r, m)) return true;
      out.pop_back();
      return false;
    });
    return out;
  }

  // Calls cb for every available valid sample, each read into one message kept
  // between calls, so a large message's buffers are allocated once rather than for
  // every sample (the read overwrites every field). The callback path uses it
  // (so do not call it yourself on a Reader with a callback); cb must not keep the
  // reference.
  void take_each(const Callback& cb) {
    if (!scratch_) scratch_ = std::make_unique<T>();  // on the heap: fixed-size types can be megabytes
    if (fixed_size()) {
      take_c([&](const typename Tr::C& c) {
        Tr::from_c(c, *scratch_);
        cb(*scratch_);
      });
      return;
    }
    take_cdr(handle_, topic_name_, Tr::type_name, [&](msg::CdrReader& r) {
      if (!Tr::cdr_read(r, *scratch_)) return false;
      cb(*scratch_);
      return true;
    });
  }

  // Number of writers currently matched.
  uint32_t matched() const {
    dds_subscription_matched_status_t st;
    check(dds_get_subscription_matched_status(handle_, &st), "getting subscription matched status");
    return st.current_count;
  }

  dds_entity_t handle() const { return handle_; }
  const std::string& topic() const { return topic_name_; }

 private:
  // Runs `take` on the executor's thread whenever samples are there.
  void on_data(Executor& executor, std::function<void()> take) {
    executor_ = &executor;
    condition_ = check(dds_create_readcondition(handle_, DDS_ANY_STATE), "creating read condition");
    callback_id_ = executor.add_condition(condition_, std::move(take));
  }

  // Fixed-size types (no string, no sequence) are taken as idlc's C struct: Cyclone's
  // iceoryx path hands those over in shared memory as the struct, with no CDR to
  // read, and converting one is a single copy either way.
  static bool fixed_size() { return msg::fixed_size<T>(); }

  // Calls f(C struct) for every available valid sample, in order. Each is taken into
  // one C struct the reader keeps (a fixed-size type has no pointers to free): taking
  // Cyclone's loans instead costs a copy into its loan buffer and clearing that buffer
  // on return, three passes over a sample where this is one.
  template <class F>
  void take_c(F&& f) {
    if (!c_scratch_) c_scratch_ = std::make_unique<typename Tr::C>();
    void* buffer = c_scratch_.get();
    while (true) {
      dds_sample_info_t info;
      const dds_return_t n = dds_take(handle_, &buffer, &info, 1, 1);
      if (n < 0) throw DdsError("taking from '" + topic_name_ + "'", n);
      if (n == 0) return;
      if (info.valid_data) f(static_cast<const typename Tr::C&>(*c_scratch_));
    }
  }

  std::string topic_name_;
  dds_entity_t handle_;
  std::unique_ptr<T> scratch_;
  std::unique_ptr<typename Tr::C> c_scratch_;  // fixed-size types' samples are taken into it
  dds_entity_t condition_ = 0;
  Executor* executor_ = nullptr;
  uint64_t callback_id_ = 0;
};

}  // namespace exg::dds
