// CDR straight to and from the C++ types (exg/msg/cdr.hpp, Traits<T>::cdr_write and
// cdr_read) against idlc's C serialisation, which Cyclone uses for every other
// program: for every type of idl/, with every field set, the bytes are the same, and
// what idlc wrote reads back as the message. Malformed or truncated samples are
// refused with a reason.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <string>

#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include "exg/msg/examples.hpp"
#include "exg/msg/types.hpp"
#include "runtime/dds/participant.hpp"
#include "tests/support/wait.hpp"

namespace {

using namespace exg::msg;

// Cyclone's serialisation (idlc's descriptor, through its C struct) of `v`, the
// encapsulation header and the payload: as a local reader receives it from a writer.
template <class T>
std::vector<uint8_t> idlc_bytes(dds_entity_t participant, const T& v) {
  using Tr = Traits<T>;
  std::string name = std::string("cdr_test/") + Tr::type_name;
  for (auto& ch : name)
    if (ch == ':') ch = '_';  // not allowed in a topic name
  const dds_entity_t topic = dds_create_topic(participant, Tr::descriptor(), name.c_str(), nullptr, nullptr);
  EXPECT_GT(topic, 0);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, nullptr);
  const dds_entity_t writer = dds_create_writer(participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  Arena arena;
  auto c = std::make_unique<typename Tr::C>();
  Tr::to_c(v, *c, arena);
  EXPECT_EQ(dds_write(writer, c.get()), DDS_RETCODE_OK);
  std::vector<uint8_t> bytes;
  ddsi_serdata* sd = nullptr;
  dds_sample_info_t info;
  const bool got = exg::testing::eventually([&] { return dds_takecdr(reader, &sd, 1, &info, DDS_ANY_STATE) == 1; },
                                            std::chrono::seconds(5), std::chrono::milliseconds(1));
  EXPECT_TRUE(got);
  if (got) {
    bytes.resize(ddsi_serdata_size(sd));
    ddsi_serdata_to_ser(sd, 0, bytes.size(), bytes.data());
    ddsi_serdata_unref(sd);
  }
  dds_delete(topic);
  return bytes;
}

template <class T>
void check_type(dds_entity_t participant, const char* name) {
  SCOPED_TRACE(name);
  for (uint32_t seed : {1u, 7u}) {
    auto v = std::make_unique<T>();  // on the heap: the fixed-size bench types are megabytes
    uint32_t k = seed;
    fill_example(*v, k);
    const std::vector<uint8_t> theirs = idlc_bytes(participant, *v);
    ASSERT_GE(theirs.size(), 4u);
    EXPECT_EQ(theirs[0] << 8 | theirs[1], kCdrLe) << "idlc wrote other than XCDR1 little-endian";

    std::vector<uint8_t> ours;
    CdrWriter w(ours);
    Traits<T>::cdr_write(w, *v);
    // Cyclone pads the payload to a multiple of 4 (the header's last byte says by how much).
    const size_t padding = theirs[3] & 3u;
    ASSERT_EQ(ours.size(), theirs.size() - 4 - padding);
    EXPECT_TRUE(std::equal(ours.begin(), ours.end(), theirs.begin() + 4)) << "bytes differ";

    auto back = std::make_unique<T>();
    CdrReader r(theirs.data() + 4, theirs.size() - 4);
    ASSERT_TRUE(Traits<T>::cdr_read(r, *back)) << r.error();
    EXPECT_TRUE(*back == *v) << "idlc's bytes did not read back as the message";

    if constexpr (Viewable<T>) {
      // Viewed in place, as Cyclone hands a received payload over: 8-aligned.
      std::vector<uint64_t> aligned((theirs.size() - 4 + 7) / 8);
      std::memcpy(aligned.data(), theirs.data() + 4, theirs.size() - 4);
      const auto* payload = reinterpret_cast<const uint8_t*>(aligned.data());
      View<T> view;
      CdrReader vr(payload, theirs.size() - 4);
      ASSERT_TRUE(Traits<T>::cdr_read_view(vr, view)) << vr.error();
      EXPECT_TRUE(Traits<T>::message(view) == *v) << "the view of idlc's bytes is not the message";
      EXPECT_TRUE(Traits<T>::message(Traits<T>::view(*v)) == *v) << "the view of a message is not the message";
    }
  }
}

TEST(Cdr, EveryTypeWritesIdlcsBytesAndReadsThemBack) {
  exg::dds::Participant participant("cdr_test");
  const dds_entity_t pp = participant.handle();
  int types = 0;
#define EXG_CHECK_TYPE(T) \
  check_type<T>(pp, #T);  \
  ++types;
  EXG_MSG_FOR_EACH_STRUCT(EXG_CHECK_TYPE)
#undef EXG_CHECK_TYPE
  EXPECT_GT(types, 60);
}

std::vector<uint8_t> payload_of(const PointCloud& c) {
  std::vector<uint8_t> bytes;
  CdrWriter w(bytes);
  Traits<PointCloud>::cdr_write(w, c);
  return bytes;
}

TEST(Cdr, EveryTruncationIsRefusedWithAReason) {
  PointCloud c;
  uint32_t k = 3;
  fill_example(c, k);
  const auto bytes = payload_of(c);
  for (size_t n = 0; n < bytes.size(); ++n) {
    PointCloud back;
    CdrReader r(bytes.data(), n);
    EXPECT_FALSE(Traits<PointCloud>::cdr_read(r, back)) << n << " of " << bytes.size() << " bytes read";
    EXPECT_NE(r.error(), nullptr);
  }
}

TEST(Cdr, AViewPointsIntoThePayloadAndRefusesEveryTruncation) {
  PointCloud c;
  uint32_t k = 3;
  fill_example(c, k);
  const auto bytes = payload_of(c);
  std::vector<uint64_t> aligned((bytes.size() + 7) / 8);
  std::memcpy(aligned.data(), bytes.data(), bytes.size());
  const auto* payload = reinterpret_cast<const uint8_t*>(aligned.data());
  View<PointCloud> view;
  CdrReader r(payload, bytes.size());
  ASSERT_TRUE(Traits<PointCloud>::cdr_read_view(r, view)) << r.error();
  ASSERT_FALSE(view.points.empty());
  const auto* at = reinterpret_cast<const uint8_t*>(view.points.data());
  EXPECT_TRUE(at > payload && at + view.points.size_bytes() <= payload + bytes.size()) << "the points were copied";
  for (size_t n = 0; n < bytes.size(); ++n) {
    View<PointCloud> back;
    CdrReader t(payload, n);
    EXPECT_FALSE(Traits<PointCloud>::cdr_read_view(t, back)) << n << " of " << bytes.size() << " bytes read";
    EXPECT_NE(t.error(), nullptr);
  }
}

TEST(Cdr, AViewOfAMisalignedPayloadIsRefusedNotReadThroughAMisalignedPointer) {
  PointCloud c;
  c.points = {1, 2, 3};
  const auto bytes = payload_of(c);
  std::vector<uint64_t> aligned(bytes.size() / 8 + 2);
  auto* odd = reinterpret_cast<uint8_t*>(aligned.data()) + 1;  // floats at an odd address
  std::memcpy(odd, bytes.data(), bytes.size());
  View<PointCloud> view;
  CdrReader r(odd, bytes.size());
  EXPECT_FALSE(Traits<PointCloud>::cdr_read_view(r, view));
  ASSERT_NE(r.error(), nullptr);
  EXPECT_NE(std::string(r.error()).find("aligned"), std::string::npos) << r.error();
}

TEST(Cdr, ForgedCountsBooleansEnumsAndStringsAreRefused) {
  PointCloud c;
  c.header.frame_id = "world";
  c.points = {1, 2, 3};
  auto bytes = payload_of(c);
  // The points' count (after stamp 8 bytes, frame_id 4 + 6, padding to 4) set huge.
  const size_t count_at = 8 + 4 + 6 + 2;
  bytes[count_at + 3] = 0x40;
  PointCloud back;
  CdrReader r(bytes.data(), bytes.size());
  EXPECT_FALSE(Traits<PointCloud>::cdr_read(r, back));
  EXPECT_STREQ(r.error(), "a sequence longer than the sample");
  EXPECT_LT(back.points.capacity(), 1000u) << "nothing was allocated for the forged count";

  auto unterminated = payload_of(c);
  unterminated[8 + 4 + 5] = 'x';  // frame_id's NUL
  CdrReader u(unterminated.data(), unterminated.size());
  EXPECT_FALSE(Traits<PointCloud>::cdr_read(u, back));
  EXPECT_STREQ(u.error(), "a string without its terminating NUL");

  exg::msg::Heartbeat h;
  h.component = "talker";
  std::vector<uint8_t> hb;
  CdrWriter w(hb);
  Traits<exg::msg::Heartbeat>::cdr_write(w, h);
  const size_t state_at = 4 + 7 + 5 + 8 + 8;  // component, padding to 8, pid, incarnation
  hb[state_at] = 99;
  CdrReader e(hb.data(), hb.size());
  EXPECT_FALSE(Traits<exg::msg::Heartbeat>::cdr_read(e, h));
  EXPECT_STREQ(e.error(), "an enumerator out of range");

  ReplyStatus s;
  std::vector<uint8_t> sb;
  CdrWriter sw(sb);
  Traits<ReplyStatus>::cdr_write(sw, s);
  sb[0] = 2;  // ok: a boolean
  CdrReader b(sb.data(), sb.size());
  EXPECT_FALSE(Traits<ReplyStatus>::cdr_read(b, s));
  EXPECT_STREQ(b.error(), "a boolean that is neither 0 nor 1");
}

}  // namespace
