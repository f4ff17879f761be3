// Typed DDS writer for a message type generated from idl/.
#pragma once
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include <dds/ddsc/dds_loan_api.h>

#include "exg/msg/types.hpp"
#include "runtime/dds/error.hpp"
#include "runtime/dds/participant.hpp"
#include "runtime/dds/qos.hpp"
#include "runtime/dds/shared_memory.hpp"

namespace exg::dds {

template <class T>
class Writer {
 public:
  using Tr = exg::msg::Traits<T>;

  // @throws DdsError when the topic exists with another type or DDS refuses the writer.
  Writer(Participant& participant, const std::string& topic, QosProfile profile, int depth = 0)
      : topic_name_(topic) {
    Qos qos(profile);
    if (depth > 0) dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, depth);
    keep_keyed_writer_off_shared_memory(qos.get(), Tr::descriptor());
    handle_ = check(dds_create_writer(participant.handle(), participant.topic(topic, Tr::descriptor()), qos.get(),
                                      nullptr),
                    "creating writer on '" + topic + "'");
    // Cyclone lends fixed-size types' samples in shared memory when iceoryx carries the
    // topic (bench/cyclonedds-shm.xml): the message is then built in the chunk the
    // readers get, with no copy on the way.
    loans_ = msg::fixed_size<T>() && dds_is_loan_available(handle_);
  }
  ~Writer() { dds_delete(handle_); }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // @throws DdsError when the write fails (e.g. a reliable write blocked past its timeout).
  void write(const T& msg) {
    if (loans_) {
      void* sample = nullptr;
      if (const dds_return_t rc = dds_loan_sample(handle_, &sample); rc < 0)
        throw DdsError("loaning a sample to write to '" + topic_name_ + "'", rc);
      exg::msg::Arena arena;  // a fixed-size type has nothing to alias
      Tr::to_c(msg, *static_cast<typename Tr::C*>(sample), arena);
      if (const dds_return_t rc = dds_write(handle_, sample); rc < 0) throw DdsError("writing to '" + topic_name_ + "'", rc);
      return;
    }
    write_c(msg);
  }

  // Writes a message's View as it is (a received Borrowed<T> passed on, a cloud
  // filtered in place): serialised straight from the bytes it views.
  void write(const msg::View<T>& view)
    requires msg::Viewable<T>
  {
    write_c(view);
  }

  // Number of readers currently matched.
  uint32_t matched() const {
    dds_publication_matched_status_t st;
    check(dds_get_publication_matched_status(handle_, &st), "getting publication matched status");
    return st.current_count;
  }

  // The readers matched now, by instance handle (each stays the same while matched).
  std::vector<dds_instance_handle_t> matched_readers() const {
    std::vector<dds_instance_handle_t> readers(8);
    while (true) {
      const dds_return_t n = dds_get_matched_subscriptions(handle_, readers.data(), readers.size());
      check(n, "getting matched subscriptions of '" + topic_name_ + "'");
      const bool all = static_cast<size_t>(n) <= readers.size();  // else more matched than there was room for
      readers.resize(static_cast<size_t>(n));
      if (all) return readers;
    }
  }

  // Waits until at least `n` readers matched; false on timeout.
  bool wait_for_readers(uint32_t n, std::chrono::milliseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (matched() < n) {
      if (std::chrono::steady_clock::now() >= deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
  }

  dds_entity_t handle() const { return handle_; }
  const std::string& topic() const { return topic_name_; }

 private:
  // Converts a message or a view into idlc's C struct (aliasing its sequences) and
  // writes that.
  template <class Source>
  void write_c(const Source& source) {
    exg::msg::Arena arena;
    typename Tr::C c;
    Tr::to_c(source, c, arena);
    if (const dds_return_t rc = dds_write(handle_, &c); rc < 0) throw DdsError("writing to '" + topic_name_ + "'", rc);
  }

  std::string topic_name_;
  dds_entity_t handle_;
  bool loans_ = false;  // samples are lent by Cyclone (shared memory), see the constructor
};

}  // namespace exg::dds
