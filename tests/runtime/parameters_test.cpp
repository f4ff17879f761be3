#include "runtime/component/parameters.hpp"

#include <gtest/gtest.h>

namespace exg::component {
namespace {

Parameters make() {
  Parameters p;
  p.declare("rate_hz", 10.0, "messages per second", 0.1, 1000.0);
  p.declare("count", int64_t{3}, "how many", 0.0, 10.0);
  p.declare("verbose", false, "log more");
  p.declare("text", std::string("hi"), "what to say");
  p.declare("names", std::vector<std::string>{"a"}, "names");
  return p;
}

std::string error_of(Parameters& p, const std::string& name, const std::string& yaml) {
  try {
    p.set(name, YAML::Load(yaml));
  } catch (const ParamError& e) {
    return e.what();
  }
  return "";
}

TEST(Parameters, DefaultsAndTypedValues) {
  auto p = make();
  EXPECT_DOUBLE_EQ(p.get<double>("rate_hz"), 10.0);
  p.set("rate_hz", YAML::Load("20"));
  p.set("count", YAML::Load("7"));
  p.set("verbose", YAML::Load("true"));
  p.set("names", YAML::Load("[x, y]"));
  EXPECT_DOUBLE_EQ(p.get<double>("rate_hz"), 20.0);
  EXPECT_EQ(p.get<int>("count"), 7);
  EXPECT_TRUE(p.get<bool>("verbose"));
  EXPECT_EQ(p.get<std::vector<std::string>>("names"), (std::vector<std::string>{"x", "y"}));
  EXPECT_EQ(p.names(), (std::vector<std::string>{"rate_hz", "count", "verbose", "text", "names"}));
}

TEST(Parameters, ErrorsNameTheParameterAndWhatIsAllowed) {
  auto p = make();
  EXPECT_EQ(error_of(p, "rate_hz", "5000"), "parameter 'rate_hz' = 5000 is out of range [0.1, 1000]");
  EXPECT_EQ(error_of(p, "count", "-1"), "parameter 'count' = -1 is out of range [0, 10]");
  EXPECT_EQ(error_of(p, "count", "2.5"), "parameter 'count': '2.5' is not an integer");
  EXPECT_EQ(error_of(p, "rate_hz", "fast"), "parameter 'rate_hz': 'fast' is not a number");
  EXPECT_EQ(error_of(p, "verbose", "maybe"), "parameter 'verbose': 'maybe' is not a bool (true or false)");
  EXPECT_EQ(error_of(p, "names", "x"), "parameter 'names': 'x' is not a list of strings");
  EXPECT_EQ(error_of(p, "nope", "1"),
            "unknown parameter 'nope' (declared: rate_hz, count, verbose, text, names)");
  EXPECT_DOUBLE_EQ(p.get<double>("rate_hz"), 10.0) << "a rejected value changes nothing";
}

TEST(Parameters, ChoicesAndDeclarationChecks) {
  Parameters p;
  ParamDecl d{"mode", std::string("fast"), "speed", std::nullopt, std::nullopt, {"fast", "slow"}};
  p.declare(d);
  EXPECT_EQ(error_of(p, "mode", "medium"), "parameter 'mode' = 'medium' is not allowed; one of: fast, slow");
  EXPECT_THROW(p.declare("mode", 1.0, "again"), std::logic_error);
  EXPECT_THROW(p.declare("bad", 5.0, "default out of range", 0.0, 1.0), ParamError);
}

TEST(Parameters, SetAllFromYamlMap) {
  auto p = make();
  p.set_all(YAML::Load("{rate_hz: 2, text: yo}"));
  EXPECT_EQ(p.get<std::string>("text"), "yo");
  EXPECT_THROW(p.set_all(YAML::Load("[1, 2]")), ParamError);
}

}  // namespace
}  // namespace exg::component
