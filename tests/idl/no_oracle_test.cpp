// No ground truth in decisions, checked on the IDL itself: nothing a deciding component
// (executive, reposers, perception, grasping, pose reasoner, motion) subscribes to or
// gets as a reply carries the object's identity or true state, in any member of any
// type it reaches. The simulator's oracle lives in GroundTruth, for the evaluator.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

namespace {

// Struct name -> (member name, type names it refers to), from every idl/*.idl.
using Members = std::vector<std::pair<std::string, std::vector<std::string>>>;

std::map<std::string, Members> parse_idl() {
  std::map<std::string, Members> out;
  const std::regex struct_re(R"(struct\s+(\w+)\s*\{([^}]*)\};)");
  const std::regex member_re(R"(([\w<>:,\s]+?)\s+(\w+)\s*(\[\d+\])?\s*;)");
  const std::regex word_re(R"(\w+)");
  for (const auto& f : std::filesystem::directory_iterator(EXG_SOURCE_DIR "/idl")) {
    if (f.path().extension() != ".idl") continue;
    std::ifstream in(f.path());
    std::stringstream text;
    for (std::string l; std::getline(in, l);) text << l.substr(0, l.find("//")) << "\n";
    const std::string idl = text.str();
    for (std::sregex_iterator s(idl.begin(), idl.end(), struct_re), end; s != end; ++s) {
      Members& members = out[(*s)[1]];
      const std::string body = (*s)[2];
      for (std::sregex_iterator m(body.begin(), body.end(), member_re); m != end; ++m) {
        std::vector<std::string> types;
        const std::string type = (*m)[1];
        for (std::sregex_iterator w(type.begin(), type.end(), word_re); w != end; ++w) types.push_back((*w)[0]);
        std::string name = (*m)[2];
        if (name.front() == '_') name.erase(0, 1);  // an escaped identifier (`_header` is `header`)
        members.push_back({name, types});
      }
    }
  }
  return out;
}

// Every struct reachable from `roots`, and every member name on the way ("Type.member").
void reach(const std::map<std::string, Members>& idl, const std::string& type, std::set<std::string>& types,
           std::set<std::string>& members) {
  if (!idl.count(type) || !types.insert(type).second) return;
  for (const auto& [name, refs] : idl.at(type)) {
    members.insert(type + "." + name);
    for (const auto& r : refs) reach(idl, r, types, members);
  }
}

// What the deciding components read: their requests, the replies they get, the
// topics they subscribe to.
const char* const kDecisionInputs[] = {
    // the executive
    "RunEpisodeRequest", "ResetReply", "CaptureReply", "PerceiveReply", "DetectPlanarReply", "Detect6DofReply",
    "ReasonReply", "PlanReply", "ExecuteReply", "ProposeReply", "ManagerEvent",
    // perception, grasping, the pose reasoner, the reposers and motion
    "PointCloud", "PerceiveRequest", "DetectPlanarRequest", "Detect6DofRequest", "ReasonRequest", "ProposeRequest",
    "PlanRequest",
    // what the robot measures
    "RobotState"};

// Names of the object's identity and true state, and of the simulator's contacts.
const char* const kOracleWords[] = {"box_between_pads", "object_between_fingers", "contacts", "geom", "box_mass",
                                    "mass", "friction", "placement", "truth"};

TEST(NoOracle, NothingADecisionReadsCarriesTheObjectsTrueState) {
  const auto idl = parse_idl();
  // The parser sees the oracle where it is, so the check below can fail.
  std::set<std::string> truth_types, truth_members;
  reach(idl, "GroundTruth", truth_types, truth_members);
  ASSERT_TRUE(truth_members.count("GroundTruth.box_between_pads")) << "the IDL parser missed GroundTruth's members";
  ASSERT_TRUE(truth_members.count("GroundTruth.friction"));

  std::set<std::string> types, members;
  for (const char* root : kDecisionInputs) {
    ASSERT_TRUE(idl.count(root)) << root << " is not in idl/";
    reach(idl, root, types, members);
  }
  EXPECT_FALSE(types.count("GroundTruth")) << "a decision input reaches GroundTruth";
  for (const auto& m : members) {
    const std::string name = m.substr(m.find('.') + 1);
    for (const char* word : kOracleWords)
      EXPECT_EQ(name.find(word), std::string::npos) << m << " looks like ground truth ('" << word << "')";
  }
  EXPECT_GT(members.size(), 50u);  // the walk went deep (ObjectEstimate, PlanSegment, ...)
}

}  // namespace
