// Runs a component's callbacks on one thread: a DDS waitset for data, a guard
// condition for wake-ups (posted work, shutdown), and timers. Callbacks of one
// executor never run concurrently, so a component needs no locks of its own.
#pragma once
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include <dds/dds.h>

#include "runtime/dds/participant.hpp"

namespace exg::dds {

class Executor {
 public:
  using Callback = std::function<void()>;
  using Clock = std::chrono::steady_clock;

  explicit Executor(Participant& participant);
  ~Executor();  // stops the thread and waits for it
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  // Calls `on_data` on the executor thread whenever `condition` (a read condition)
  // triggers. Returns an id for remove().
  uint64_t add_condition(dds_entity_t condition, Callback on_data);
  // Calls `fn` every `period` on the executor thread, the first time after one period.
  uint64_t add_timer(std::chrono::nanoseconds period, Callback fn);
  // Detaches a condition or timer; after it returns the callback is not running
  // (unless called from the callback itself).
  void remove(uint64_t id);
  // Runs `fn` once on the executor thread, soon.
  void post(Callback fn);

  void start();  // spawns the thread; callbacks only run after this
  void stop();   // idempotent
  bool in_executor_thread() const { return std::this_thread::get_id() == thread_id_.load(); }

  // An exception escaping a callback is passed here (default: logged) instead of
  // killing the thread.
  void set_error_handler(std::function<void(const std::exception&)> handler) { on_error_ = std::move(handler); }

 private:
  struct Timer {
    std::chrono::nanoseconds period;
    Clock::time_point next;
    Callback fn;
  };
  void run();
  void wake();
  void invoke(uint64_t id, const Callback& fn);  // id 0: posted work

  dds_entity_t waitset_;
  dds_entity_t guard_;
  std::thread thread_;
  // Set by the thread itself: thread_ is still being assigned while it starts (TSan).
  std::atomic<std::thread::id> thread_id_{};
  std::mutex mutex_;  // guards everything below; never held while a callback runs
  std::recursive_mutex running_;  // held while a callback runs, so remove() can wait for it
  bool stopping_ = false;
  uint64_t next_id_ = 1;
  std::map<uint64_t, std::pair<dds_entity_t, Callback>> conditions_;
  std::map<uint64_t, Timer> timers_;
  std::vector<Callback> posted_;
  std::function<void(const std::exception&)> on_error_;
};

}  // namespace exg::dds
