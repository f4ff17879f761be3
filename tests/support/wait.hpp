// Waiting in tests for a condition, with a deadline, instead of sleeping for a
// guessed time: a test is then as quick as the system and fails only when the
// condition never comes.
#pragma once
#include <chrono>
#include <optional>
#include <thread>
#include <utility>

namespace exg::testing {

// True once `p()` holds, checked every `poll`; false when `limit` has passed first.
// The default suits conditions that scan /proc or parse a file; pass less for
// in-process ones where milliseconds matter.
template <class Pred>
bool eventually(Pred p, std::chrono::milliseconds limit,
                std::chrono::milliseconds poll = std::chrono::milliseconds(50)) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (!p()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(poll);
  }
  return true;
}

// The first sample `reader` takes for which `p(sample)` holds, or nullopt after
// `limit`. Every sample taken on the way is dropped, those that came with the match
// in one take() too: a test that needs them reads the reader itself.
// `Reader` is a dds::Reader<T>.
template <class Reader, class Pred>
auto first_sample(Reader& reader, Pred p, std::chrono::milliseconds limit)
    -> std::optional<typename decltype(reader.take())::value_type> {
  std::optional<typename decltype(reader.take())::value_type> found;
  eventually([&] {
    for (auto& s : reader.take())
      if (p(s)) {
        found = std::move(s);
        return true;
      }
    return false;
  }, limit, std::chrono::milliseconds(10));
  return found;
}

// The first sample `reader` takes, whatever it is.
template <class Reader>
auto first_sample(Reader& reader, std::chrono::milliseconds limit) {
  return first_sample(reader, [](const auto&) { return true; }, limit);
}

}  // namespace exg::testing
