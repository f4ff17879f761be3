// CDR straight to and from the C++ message types: the generated Traits<T>::cdr_write
// and cdr_read (exg/msg/types.hpp) are built from these two. The layout is plain CDR
// of @final types, as Cyclone writes them: each primitive aligned to its size
// relative to the start of the payload (after the 4-byte encapsulation header), at
// most to 8 in XCDR1 and 4 in XCDR2; strings as a length counting the terminating NUL,
// the bytes and the NUL; sequences as a count and the elements (no padding before an
// empty one's elements). Native byte order: runtime/dds reads what Cyclone has
// already validated and put in this machine's order.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace exg::msg {

// Encapsulation identifiers (DDS-XTypes 7.6.3.1.2), big-endian in the first two bytes.
inline constexpr uint16_t kCdrBe = 0x0000, kCdrLe = 0x0001, kCdr2Be = 0x0006, kCdr2Le = 0x0007;

class CdrWriter {
 public:
  // Appends to `out`; `xcdr2` aligns 8-byte values to 4.
  explicit CdrWriter(std::vector<uint8_t>& out, bool xcdr2 = false) : out_(out), start_(out.size()), max_align_(xcdr2 ? 4 : 8) {}

  template <class P>
  void put(P v) {
    static_assert(std::is_arithmetic_v<P> || std::is_enum_v<P>);
    align(sizeof(P));
    const size_t at = grow(sizeof(P));
    std::memcpy(out_.data() + at, &v, sizeof(P));
  }
  void put(bool v) { out_.push_back(v ? 1 : 0); }
  void put(const std::string& s) {
    put(static_cast<uint32_t>(s.size() + 1));
    const size_t at = grow(s.size() + 1);
    std::memcpy(out_.data() + at, s.c_str(), s.size() + 1);
  }
  // `n` primitives in a row (a sequence's or an array's elements).
  template <class P>
  void put_array(const P* p, size_t n) {
    if (n == 0) return;
    align(sizeof(P));
    const size_t at = grow(n * sizeof(P));
    std::memcpy(out_.data() + at, p, n * sizeof(P));
  }
  void put_array(const bool* p, size_t n) {
    for (size_t i = 0; i < n; ++i) put(p[i]);
  }

 private:
  void align(size_t n) {
    n = n < max_align_ ? n : max_align_;
    const size_t pad = (n - (out_.size() - start_) % n) % n;
    out_.resize(out_.size() + pad, 0);
  }
  size_t grow(size_t n) {
    const size_t at = out_.size();
    out_.resize(at + n);
    return at;
  }
  std::vector<uint8_t>& out_;
  size_t start_;
  size_t max_align_;
};

// Reads one payload; every get checks the bounds and fails with a reason instead.
class CdrReader {
 public:
  CdrReader(const uint8_t* payload, size_t size, bool xcdr2 = false)
      : p_(payload), size_(size), max_align_(xcdr2 ? 4 : 8) {}

  template <class P>
  bool get(P& v) {
    static_assert(std::is_arithmetic_v<P>);
    if (!align(sizeof(P)) || !have(sizeof(P))) return false;
    std::memcpy(&v, p_ + pos_, sizeof(P));
    pos_ += sizeof(P);
    return true;
  }
  bool get(bool& v) {
    uint8_t b = 0;
    if (!get(b)) return false;
    if (b > 1) return fail("a boolean that is neither 0 nor 1");
    v = b == 1;
    return true;
  }
  // An enumerator: in [0, count).
  template <class E>
  bool get_enum(E& v, int32_t count) {
    int32_t i = 0;
    if (!get(i)) return false;
    if (i < 0 || i >= count) return fail("an enumerator out of range");
    v = static_cast<E>(i);
    return true;
  }
  bool get(std::string& s) {
    uint32_t n = 0;
    if (!get(n)) return false;
    if (n == 0) return fail("a string without its terminating NUL");
    if (!have(n)) return false;
    if (p_[pos_ + n - 1] != 0) return fail("a string without its terminating NUL");
    s.assign(reinterpret_cast<const char*>(p_ + pos_), n - 1);
    pos_ += n;
    return true;
  }
  // A sequence's count, checked against what is left at `min_element_bytes` each
  // (so a forged count cannot make the reader allocate more than the sample holds).
  bool get_count(uint32_t& n, size_t min_element_bytes) {
    if (!get(n)) return false;
    if (min_element_bytes > 0 && static_cast<uint64_t>(n) * min_element_bytes > size_ - pos_)
      return fail("a sequence longer than the sample");
    return true;
  }
  template <class P>
  bool get_array(P* p, size_t n) {
    if (n == 0) return true;
    if (!align(sizeof(P)) || !have(n * sizeof(P))) return false;
    std::memcpy(p, p_ + pos_, n * sizeof(P));
    pos_ += n * sizeof(P);
    return true;
  }
  bool get_array(bool* p, size_t n) {
    for (size_t i = 0; i < n; ++i)
      if (!get(p[i])) return false;
    return true;
  }
  template <class P>
  bool get_sequence(std::vector<P>& v) {
    uint32_t n = 0;
    if (!get_count(n, sizeof(P))) return false;
    if (n == 0) {
      v.clear();
      return true;
    }
    if (!align(sizeof(P)) || !have(size_t{n} * sizeof(P))) return false;
    v.resize(n);
    std::memcpy(v.data(), p_ + pos_, size_t{n} * sizeof(P));
    pos_ += size_t{n} * sizeof(P);
    return true;
  }
  bool get_sequence(std::vector<bool>& v) {
    uint32_t n = 0;
    if (!get_count(n, 1)) return false;
    v.resize(n);
    for (uint32_t i = 0; i < n; ++i) {
      bool b = false;
      if (!get(b)) return false;
      v[i] = b;
    }
    return true;
  }
  // A sequence read in place: `v` views the payload's bytes (valid while they are),
  // nothing is copied. Cyclone's received samples start their payload 8-aligned, so
  // XCDR1's alignment makes every element aligned in memory too; a payload that is not
  // (XCDR2's 8-byte values at 4) is refused rather than read through a misaligned pointer.
  template <class P>
  bool get_span(std::span<const P>& v) {
    uint32_t n = 0;
    if (!get_count(n, sizeof(P))) return false;
    if (n == 0) {
      v = {};
      return true;
    }
    if (!align(sizeof(P)) || !have(size_t{n} * sizeof(P))) return false;
    const uint8_t* at = p_ + pos_;
    if (reinterpret_cast<uintptr_t>(at) % alignof(P) != 0) return fail("a sequence not aligned in memory for a view");
    v = {reinterpret_cast<const P*>(at), n};
    pos_ += size_t{n} * sizeof(P);
    return true;
  }

  size_t position() const { return pos_; }
  const char* error() const { return error_; }
  bool fail(const char* why) {
    if (!error_) error_ = why;
    return false;
  }

 private:
  bool align(size_t n) {
    n = n < max_align_ ? n : max_align_;
    const size_t pad = (n - pos_ % n) % n;
    if (!have(pad)) return false;
    pos_ += pad;
    return true;
  }
  bool have(size_t n) { return n <= size_ - pos_ ? true : fail("a sample shorter than its type"); }
  const uint8_t* p_;
  size_t size_;
  size_t pos_ = 0;
  size_t max_align_;
  const char* error_ = nullptr;
};

}  // namespace exg::msg
