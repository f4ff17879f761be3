// The generated C++ types: conversion to idlc's C structs, YAML, and the registry.
#include <gtest/gtest.h>

#include "exg/msg/type_registry.hpp"
#include "exg/msg/types.hpp"
#include "exg/msg/yaml.hpp"
#include "runtime/dds/reader.hpp"
#include "runtime/dds/writer.hpp"
#include "tests/support/wait.hpp"

namespace {

using namespace exg::msg;

ListComponentsReply sample() {
  ListComponentsReply m;
  m.id = {"client-1", 42};
  m.status = {false, "no such thing"};
  m.container = "c";
  m.components = {{"a", "demo::Talker", LifecycleStateId::ACTIVE}, {"ns/b", "demo::Listener", LifecycleStateId::INACTIVE}};
  return m;
}

TEST(Types, CRoundTrip) {
  const auto m = sample();
  Arena arena;
  Traits<ListComponentsReply>::C c;
  Traits<ListComponentsReply>::to_c(m, c, arena);
  EXPECT_EQ(c.components._length, 2u);
  EXPECT_STREQ(c.components._buffer[1].full_name, "ns/b");
  ListComponentsReply back;
  Traits<ListComponentsReply>::from_c(c, back);
  EXPECT_EQ(back, m);
}

// A message converted into one kept between samples reuses its buffers, but gives
// back what a far larger message once needed.
TEST(Types, ConversionKeepsLikeSizedBuffersAndReleasesOutgrownOnes) {
  auto convert = [](const PointCloud& m, PointCloud& into) {
    Arena arena;
    Traits<PointCloud>::C c;
    Traits<PointCloud>::to_c(m, c, arena);
    Traits<PointCloud>::from_c(c, into);
  };
  PointCloud big, usual, kept;
  big.points.assign(3 * 200000, 1.0f);
  usual.points.assign(3 * 50000, 2.0f);
  convert(big, kept);
  EXPECT_GE(kept.points.capacity(), big.points.size());
  convert(usual, kept);
  EXPECT_EQ(kept.points, usual.points);
  EXPECT_LT(kept.points.capacity(), 2 * usual.points.size()) << "the outlier's buffer went back";
  const float* buffer = kept.points.data();
  usual.points.pop_back();
  convert(usual, kept);
  EXPECT_EQ(kept.points.data(), buffer) << "a like-sized message reuses the buffer";
}

TEST(Types, ThroughDds) {
  exg::dds::Participant pp("types_test");
  exg::dds::Writer<ListComponentsReply> w(pp, "exg/test/types", exg::dds::QosProfile::state);
  exg::dds::Reader<ListComponentsReply> r(pp, "exg/test/types", exg::dds::QosProfile::state);
  w.write(sample());
  const auto got = exg::testing::first_sample(r, std::chrono::seconds(2));
  ASSERT_TRUE(got);
  EXPECT_EQ(*got, sample());
}

TEST(Types, YamlRoundTripWithEnumNames) {
  const YAML::Node n = YAML::convert<ListComponentsReply>::encode(sample());
  EXPECT_EQ(n["components"][0]["state"].as<std::string>(), "ACTIVE");
  ListComponentsReply back;
  YAML::convert<ListComponentsReply>::decode(YAML::Load(YAML::Dump(n)), back);
  EXPECT_EQ(back, sample());
}

std::string decode_error(const std::string& yaml) {
  try {
    ChangeStateRequest v;
    YAML::convert<ChangeStateRequest>::decode(YAML::Load(yaml), v);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(Types, YamlErrorsSayWhereAndWhat) {
  EXPECT_EQ(decode_error("{transition: ACTIVATE, colour: red}"),
            "line 1, column 24: unknown field 'colour' in exg::msg::ChangeStateRequest (fields: id, transition, requester)");
  EXPECT_EQ(decode_error("transition: EXPLODE"),
            "line 1, column 13: 'EXPLODE' is not a exg::msg::Transition (one of: CONFIGURE, CLEANUP, ACTIVATE, "
            "DEACTIVATE, SHUTDOWN)");
  EXPECT_EQ(decode_error("id: {seq: lots}"), "line 1, column 11: 'lots' is not a valid integer");
}

TEST(Types, RegistryKnowsEveryTypeByDdsName) {
  const TypeInfo* t = find_type("exg::msg::Chatter");
  ASSERT_NE(t, nullptr);
  EXPECT_STREQ(t->descriptor->m_typename, "exg::msg::Chatter");
  EXPECT_EQ(find_type("exg::msg::Nope"), nullptr);
  for (const auto& info : all_types()) EXPECT_EQ(info.name, info.descriptor->m_typename);
}

TEST(Types, RegistryWritesYamlThatTypedReadersReceive) {
  exg::dds::Participant pp("types_test");
  exg::dds::Reader<Chatter> r(pp, "exg/test/yaml_pub", exg::dds::QosProfile::state);
  exg::dds::Writer<Chatter> w(pp, "exg/test/yaml_pub", exg::dds::QosProfile::state);
  EXPECT_EQ(find_type("exg::msg::Chatter")->write_yaml(w.handle(), YAML::Load("{count: 3, text: hey}")), DDS_RETCODE_OK);
  const auto got = exg::testing::first_sample(r, std::chrono::seconds(2));
  ASSERT_TRUE(got);
  EXPECT_EQ(got->count, 3u);
  EXPECT_EQ(got->text, "hey");
  EXPECT_THROW(find_type("exg::msg::Chatter")->write_yaml(w.handle(), YAML::Load("{cont: 3}")), std::runtime_error);
}

TEST(Types, OctetsPrintAsNumbers) {
  Time t{-3, 7};
  const YAML::Node n = YAML::convert<Time>::encode(t);
  EXPECT_EQ(n["sec"].as<int>(), -3);
  EXPECT_EQ(n["nanosec"].as<unsigned>(), 7u);
}

}  // namespace
