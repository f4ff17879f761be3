// What the generated code needs to describe a message type to runtime/dds.
#pragma once
#include <cstddef>
#include <memory>
#include <vector>

#include <dds/dds.h>

namespace exg::msg {

// Owns the temporary C arrays made while converting a C++ message into idlc's C
// struct for writing. Strings and numeric sequences alias the C++ object instead.
class Arena {
 public:
  template <class E>
  E* alloc(std::size_t n) {
    if (n == 0) return nullptr;
    auto block = std::shared_ptr<E[]>(new E[n]());
    E* p = block.get();
    blocks_.push_back(std::move(block));
    return p;
  }

 private:
  std::vector<std::shared_ptr<void>> blocks_;
};

// A sequence converted into a message kept between samples (runtime/dds Reader's
// callback path) reuses its buffer; but one that once held a far larger message gives
// the excess back, so that a single outlier (the cloud of a very large box) does not
// stay the process's memory from then on.
template <class V>
void release_outgrown(V& v) {
  constexpr std::size_t kSlackBytes = 64 * 1024;
  if ((v.capacity() - v.size()) * sizeof(typename V::value_type) > kSlackBytes && v.capacity() > 2 * v.size())
    v.shrink_to_fit();
}

// Specialised by the generated exg/msg/types.hpp for every IDL struct T:
//   using C = <idlc C struct>;  static constexpr const char* type_name;
//   static const dds_topic_descriptor_t* descriptor();
//   static void to_c(const T&, C&, Arena&);  // C aliases T and arena: keep both alive
//   static void from_c(const C&, T&);
//   static void cdr_write(CdrWriter&, const T&);  static bool cdr_read(CdrReader&, T&);
// and, where T has a sequence of numbers (a cloud's points), a View: T with those
// sequences as std::span over bytes owned elsewhere, and
//   static bool cdr_read_view(CdrReader&, View&);  static View view(const T&);
template <class T>
struct Traits;

// Types with no string and no sequence: Cyclone can lend their samples (shared memory).
template <class T>
bool fixed_size() {
  return (Traits<T>::descriptor()->m_flagset & DDS_TOPIC_FIXED_SIZE) != 0;
}

// Types that have a View (runtime/dds hands received ones over as dds::Borrowed<T>).
template <class T>
concept Viewable = requires { typename Traits<T>::View; };
// View<T>: Traits<T>::View, or for a type without one an empty placeholder nothing
// converts to (so that a declaration naming View<T> stays well-formed for every T).
template <class T>
struct NoView {};
template <class T>
struct ViewOf {
  using type = NoView<T>;
};
template <Viewable T>
struct ViewOf<T> {
  using type = typename Traits<T>::View;
};
template <class T>
using View = typename ViewOf<T>::type;

}  // namespace exg::msg
