// libFuzzer target: the CDR reader of every message type (Traits<T>::cdr_read, what
// runtime/dds deserialises every received sample with). The first byte picks the
// type, the second whether the payload is XCDR2, the rest is the payload. Any input
// is either refused with a reason or read into a message that writes, reads and
// writes again as the same bytes; a crash, an overread or an allocation past the
// sample's size is a bug. Types with a View are also viewed in place (from an 8-aligned
// copy, as Cyclone hands payloads over): the view is refused exactly when the read is
// (or for an element misaligned in memory, which XCDR2 allows) and copies to the same bytes.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "exg/msg/examples.hpp"  // EXG_MSG_FOR_EACH_STRUCT

namespace {

[[noreturn]] void fail(const char* type, const char* what) {
  std::fprintf(stderr, "%s: %s\n", type, what);
  std::abort();
}

// Viewed in place: agrees with cdr_read (`read`, the bytes it wrote back or nullptr).
template <class T>
void check_view(const uint8_t* data, size_t size, bool xcdr2, const std::vector<uint8_t>* read) {
  using Tr = exg::msg::Traits<T>;
  std::vector<uint64_t> aligned(size / 8 + 1);
  if (size > 0) std::memcpy(aligned.data(), data, size);
  exg::msg::CdrReader r(reinterpret_cast<const uint8_t*>(aligned.data()), size, xcdr2);
  exg::msg::View<T> view;
  if (!Tr::cdr_read_view(r, view)) {
    if (!r.error()) fail(Tr::type_name, "view refused without a reason");
    if (read && std::strstr(r.error(), "aligned") == nullptr) fail(Tr::type_name, "view refused what the read took");
    return;
  }
  if (!read) fail(Tr::type_name, "view took what the read refused");
  std::vector<uint8_t> bytes;
  exg::msg::CdrWriter w(bytes, xcdr2);
  Tr::cdr_write(w, Tr::message(view));
  if (bytes != *read) fail(Tr::type_name, "the view does not copy to what was read");
}

template <class T>
void check(const uint8_t* data, size_t size, bool xcdr2) {
  auto v = std::make_unique<T>();  // on the heap: the fixed-size bench types are megabytes
  exg::msg::CdrReader r(data, size, xcdr2);
  if (!exg::msg::Traits<T>::cdr_read(r, *v)) {
    if (!r.error()) {
      std::fprintf(stderr, "%s: refused without a reason\n", exg::msg::Traits<T>::type_name);
      std::abort();
    }
    if constexpr (exg::msg::Viewable<T>) check_view<T>(data, size, xcdr2, nullptr);
    return;
  }
  // Written, read and written again: the same bytes (bytes, not ==, as a NaN read
  // from the input is not equal to itself).
  std::vector<uint8_t> once, twice;
  exg::msg::CdrWriter w(once, xcdr2);
  exg::msg::Traits<T>::cdr_write(w, *v);
  auto back = std::make_unique<T>();
  exg::msg::CdrReader r2(once.data(), once.size(), xcdr2);
  bool same = exg::msg::Traits<T>::cdr_read(r2, *back);
  if (same) {
    exg::msg::CdrWriter w2(twice, xcdr2);
    exg::msg::Traits<T>::cdr_write(w2, *back);
    same = once == twice;
  }
  if (!same) {
    std::fprintf(stderr, "%s: what was read does not write back as itself\n", exg::msg::Traits<T>::type_name);
    std::abort();
  }
  if constexpr (exg::msg::Viewable<T>) check_view<T>(data, size, xcdr2, &once);
}

using Check = void (*)(const uint8_t*, size_t, bool);
#define EXG_FUZZ_ENTRY(T) &check<T>,
const Check kChecks[] = {EXG_MSG_FOR_EACH_STRUCT(EXG_FUZZ_ENTRY)};
#undef EXG_FUZZ_ENTRY

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 2) return 0;
  constexpr size_t kTypes = sizeof(kChecks) / sizeof(kChecks[0]);
  kChecks[data[0] % kTypes](data + 2, size - 2, (data[1] & 1) != 0);
  return 0;
}
