// A received sample kept in Cyclone's own buffer and read in place. *b is the
// message's View (exg/msg/traits.hpp): its sequences of numbers, a cloud's points for
// one, are spans over the received bytes, so nothing of them is copied; the rest of
// the message (a header, a few small members) is read into the view. The spans stay
// valid for as long as the Borrowed that holds them, which may be kept past the
// callback (perception keeps the last cloud this way): what is kept is Cyclone's
// reassembled copy of the sample, not its receive buffers, so keeping one holds
// nothing up. Over shared memory (EXG_SHM) what is kept is the chunk the sample came
// in, which belongs to the reader: release it before the Reader it came from (Cyclone
// frees the chunk through the reader's iceoryx subscriber). Move-only.
#pragma once
#include <optional>
#include <utility>

#include "exg/msg/types.hpp"
#include "runtime/dds/cdr_take.hpp"

namespace exg::dds {

template <class T>
class Borrowed {
 public:
  using View = msg::View<T>;

  Borrowed() = default;  // holds nothing: bool(b) is false and *b an empty view
  explicit operator bool() const { return bytes_ && bytes_->size() > 0; }
  const View& operator*() const { return view_; }
  const View* operator->() const { return &view_; }
  void reset() {
    view_ = {};
    bytes_.reset();
  }

  // Views the sample in `bytes`, keeping them (they are moved in). On failure
  // returns why and leaves this as it was; nullptr on success.
  const char* read(ReceivedCdr& bytes) {
    View v;
    msg::CdrReader r = bytes.reader();
    if (!msg::Traits<T>::cdr_read_view(r, v)) return r.error() ? r.error() : "unreadable";
    view_ = std::move(v);
    bytes_.emplace(std::move(bytes));  // the old bytes go only now that nothing views them
    return nullptr;
  }

 private:
  std::optional<ReceivedCdr> bytes_;
  View view_;
};

}  // namespace exg::dds
