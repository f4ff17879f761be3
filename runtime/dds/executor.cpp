#include "runtime/dds/executor.hpp"

#include <spdlog/spdlog.h>

#include "runtime/dds/error.hpp"

namespace exg::dds {

namespace {
constexpr dds_attach_t kGuardAttach = 0;
}

Executor::Executor(Participant& participant) {
  waitset_ = check(dds_create_waitset(participant.handle()), "creating waitset");
  guard_ = check(dds_create_guardcondition(participant.handle()), "creating guard condition");
  check(dds_waitset_attach(waitset_, guard_, kGuardAttach), "attaching guard condition");
  on_error_ = [](const std::exception& e) { spdlog::error("callback failed: {}", e.what()); };
}

Executor::~Executor() {
  stop();
  dds_delete(guard_);
  dds_delete(waitset_);
}

uint64_t Executor::add_condition(dds_entity_t condition, Callback on_data) {
  uint64_t id;
  {
    std::lock_guard lock(mutex_);
    id = next_id_++;
    conditions_[id] = {condition, std::move(on_data)};
  }
  check(dds_waitset_attach(waitset_, condition, static_cast<dds_attach_t>(id)), "attaching read condition");
  return id;
}

uint64_t Executor::add_timer(std::chrono::nanoseconds period, Callback fn) {
  uint64_t id;
  {
    std::lock_guard lock(mutex_);
    id = next_id_++;
    timers_[id] = Timer{period, Clock::now() + period, std::move(fn)};
  }
  wake();
  return id;
}

void Executor::remove(uint64_t id) {
  dds_entity_t condition = 0;
  {
    std::lock_guard lock(mutex_);
    if (auto it = conditions_.find(id); it != conditions_.end()) {
      condition = it->second.first;
      conditions_.erase(it);
    }
    timers_.erase(id);
  }
  if (condition) dds_waitset_detach(waitset_, condition);
  std::lock_guard wait_for_callback(running_);
}

void Executor::post(Callback fn) {
  {
    std::lock_guard lock(mutex_);
    posted_.push_back(std::move(fn));
  }
  wake();
}

void Executor::start() {
  if (!thread_.joinable()) thread_ = std::thread([this] { run(); });
}

void Executor::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake();
  if (thread_.joinable() && !in_executor_thread()) thread_.join();
}

void Executor::wake() { dds_set_guardcondition(guard_, true); }

void Executor::invoke(uint64_t id, const Callback& fn) {
  std::lock_guard running(running_);
  if (id != 0) {  // removed after it was picked up: remove() promised it will not run
    std::lock_guard lock(mutex_);
    if (!conditions_.count(id) && !timers_.count(id)) return;
  }
  try {
    fn();
  } catch (const std::exception& e) {
    on_error_(e);
  }
}

void Executor::run() {
  thread_id_ = std::this_thread::get_id();
  std::vector<dds_attach_t> triggered(64);
  while (true) {
    dds_duration_t timeout = DDS_INFINITY;
    std::vector<Callback> posted;
    {
      std::lock_guard lock(mutex_);
      if (stopping_) return;
      posted.swap(posted_);
      const auto now = Clock::now();
      for (auto& [id, t] : timers_) {
        const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(t.next - now).count();
        timeout = std::min<dds_duration_t>(timeout, std::max<dds_duration_t>(0, left));
      }
    }
    for (auto& fn : posted) invoke(0, fn);
    if (!posted.empty()) continue;  // posted work may have added timers

    const dds_return_t n = dds_waitset_wait(waitset_, triggered.data(), triggered.size(), timeout);
    if (n < 0) {
      spdlog::error("waitset wait failed: {}", dds_strretcode(n));
      return;
    }
    for (dds_return_t i = 0; i < n; ++i) {
      if (triggered[i] == kGuardAttach) {
        bool ignored;
        dds_take_guardcondition(guard_, &ignored);
        continue;
      }
      const auto id = static_cast<uint64_t>(triggered[i]);
      Callback fn;
      {
        std::lock_guard lock(mutex_);
        auto it = conditions_.find(id);
        if (it == conditions_.end()) continue;
        fn = it->second.second;
      }
      invoke(id, fn);
    }
    // Timers that are due.
    std::vector<std::pair<uint64_t, Callback>> due;
    {
      std::lock_guard lock(mutex_);
      const auto now = Clock::now();
      for (auto& [id, t] : timers_) {
        if (t.next <= now) {
          due.emplace_back(id, t.fn);
          // Skip missed periods instead of bursting to catch up.
          while (t.next <= now) t.next += t.period;
        }
      }
    }
    for (auto& [id, fn] : due) invoke(id, fn);
  }
}

}  // namespace exg::dds
