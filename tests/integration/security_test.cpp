// DDS Security end to end, with the real `exg security` tools and real processes:
// keystores and enclaves that hold; a participant without an identity sees and
// reaches nothing of a secured system; a component's permissions refuse a topic it
// does not declare; expired, foreign and tampered credentials are refused with the
// reason (by exgrasp's own check, and by Cyclone's plugins themselves); and a whole
// system (bringup/demo.yaml, a process per component) runs an episode secured.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "exg/msg/types.hpp"
#include "runtime/dds/error.hpp"
#include "runtime/dds/writer.hpp"
#include "runtime/security/keystore.hpp"
#include "tests/integration/exg_cli.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using exg::testing::eventually;

struct Result {
  int rc;
  std::string out;
};

// `exg ARGS` with `env` (VAR=value ...) added to this process's environment.
Result exg(const std::string& env, const std::string& args) {
  auto [rc, out] = exg::testing::run_exg(args, env);
  return {rc, out};
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// One keystore for the whole suite: enclaves for the talker demo's and the full
// system's containers, and the command line's.
class Security : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("exg_security_test_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    keys_ = dir_ / "keys";
    const std::string k = keys_.string();
    for (const std::string& args :
         {"security create-keystore " + k, "security create-enclave " + k + " cli --all-topics",
          "security create-enclave " + k + " --launch " EXG_SOURCE_DIR "/bringup/talker_demo.yaml",
          "security create-enclave " + k + " --launch " EXG_SOURCE_DIR "/bringup/demo.yaml"}) {
      const Result r = exg("", args);
      ASSERT_EQ(r.rc, 0) << args << "\n" << r.out;
    }
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static std::string secured() { return "EXG_SECURITY=" + keys_.string(); }

  static inline fs::path dir_, keys_;
};

TEST_F(Security, EveryContainerGetsWhatItsComponentsDeclareAndNoMore) {
  const Result list = exg("", "security list " + keys_.string());
  EXPECT_EQ(list.rc, 0) << list.out;
  for (const char* e : {"cli: ok", "sim_container: ok", "executive_container: ok", "reposer_mpc_container: ok",
                        "talker_container: ok", "manager_container: ok"})
    EXPECT_NE(list.out.find(e), std::string::npos) << e << "\n" << list.out;

  // The example: the reposer answers propose, and cannot command the sim.
  const std::string reposer = read(keys_ / "enclaves/reposer_mpc_container/permissions.xml");
  EXPECT_NE(reposer.find("<topic>exg/reposer/propose/reply</topic>"), std::string::npos) << reposer;
  EXPECT_EQ(reposer.find("exg/sim/execute"), std::string::npos) << reposer;
  EXPECT_EQ(reposer.find("ground_truth"), std::string::npos) << reposer;
  const std::string executive = read(keys_ / "enclaves/executive_container/permissions.xml");
  EXPECT_NE(executive.find("<topic>exg/sim/execute/request</topic>"), std::string::npos) << executive;
  EXPECT_EQ(executive.find("ground_truth"), std::string::npos) << "no ground truth in decisions";

  const Result unknown = exg("", "security create-enclave " + keys_.string() +
                                     " nosuch --launch " EXG_SOURCE_DIR "/bringup/talker_demo.yaml");
  EXPECT_NE(unknown.rc, 0);
  EXPECT_NE(unknown.out.find("starts no container 'nosuch' (it starts: listener_container, manager_container, "
                             "talker_container)"),
            std::string::npos)
      << unknown.out;
  const Result unsaid = exg("", "security create-enclave " + keys_.string() + " someone");
  EXPECT_NE(unsaid.rc, 0);
  EXPECT_NE(unsaid.out.find("say what the enclave may use"), std::string::npos) << unsaid.out;
}

TEST_F(Security, AParticipantWithoutAnIdentitySeesAndReachesNothing) {
  setenv("EXG_SECURITY", keys_.c_str(), 1);
  exg::testing::Launch launch(EXG_SOURCE_DIR "/bringup/talker_demo.yaml", {"rate_hz:=20"});
  unsetenv("EXG_SECURITY");
  ASSERT_TRUE(launch.started());
  ASSERT_TRUE(eventually([] { return exg(secured(), "lifecycle get listener --timeout 1").out == "active\n"; }, 40s))
      << exg(secured(), "lifecycle list").out;
  const Result heard = exg(secured(), "topic echo exg/chatter --count 1");
  ASSERT_EQ(heard.rc, 0) << heard.out;
  EXPECT_NE(heard.out.find("text: hello"), std::string::npos) << heard.out;

  const Result doctor = exg(secured(), "doctor");
  EXPECT_NE(doctor.out.find("security: on, as enclave 'cli' of keystore " + keys_.string() + "\n"), std::string::npos)
      << doctor.out;
  EXPECT_NE(doctor.out.find("no problems\n"), std::string::npos) << doctor.out;

  // Without an identity: the participants may show (their announcements are not
  // secret), their topics do not, and nothing arrives.
  const Result topics = exg("EXG_SECURITY=", "topic list --wait 3");
  EXPECT_EQ(topics.out.find("exg/"), std::string::npos) << topics.out;
  EXPECT_EQ(topics.out.find("EXG_SECURITY"), std::string::npos) << "it ran, without security: " << topics.out;
  const Result echo = exg("EXG_SECURITY=", "topic echo exg/chatter --count 1 --wait 3");
  EXPECT_NE(echo.rc, 0) << echo.out;
  EXPECT_EQ(echo.out.find("text: hello"), std::string::npos) << echo.out;

  // Its writes reach no one. The listener republishes what it hears with the sender's
  // name: while an outsider and an insider (the command line's enclave) both write to
  // exg/chatter, it hears the insider and never the outsider.
  const auto writer = [](const std::string& security, const std::string& who) {
    return std::make_unique<exg::testing::Background>(
        "/usr/bin/env",
        std::vector<std::string>{"EXG_SECURITY=" + security, EXG_BIN_DIR "/exg", "topic", "pub", "exg/chatter",
                                 "exg::msg::Chatter", "{sender: " + who + ", text: hi}", "--times", "0", "--rate",
                                 "20", "--wait", "0"},
        (dir_ / (who + ".log")).string());
  };
  const auto outsider = writer("", "outsider"), insider = writer(keys_.string(), "insider");
  // Asked until it has heard the insider, whose handshakes may take a while on a loaded
  // machine; everything it heard on the way is checked for the outsider.
  std::string heard_after;
  EXPECT_TRUE(eventually([&] {
    const Result r = exg(secured(), "topic echo exg/listener/heard --count 60");
    heard_after += r.out;
    return r.rc == 0 && r.out.find("sender: insider") != std::string::npos;
  }, 60s)) << heard_after << read(dir_ / "insider.log");
  EXPECT_EQ(heard_after.find("outsider"), std::string::npos) << heard_after;
}

TEST_F(Security, PermissionsRefuseATopicTheComponentDoesNotDeclare) {
  setenv("EXG_SECURITY", keys_.c_str(), 1);
  setenv("EXG_ENCLAVE", "reposer_mpc_container", 1);
  {
    exg::dds::Participant pp("exg/reposer_mpc_container");
    EXPECT_EQ(pp.enclave(), "reposer_mpc_container");
    EXPECT_NO_THROW(exg::dds::Writer<exg::msg::ProposeReply>(pp, "exg/reposer/propose/reply",
                                                             exg::dds::QosProfile::state));
    try {
      exg::dds::Writer<exg::msg::ExecuteRequest> w(pp, "exg/sim/execute/request", exg::dds::QosProfile::command);
      ADD_FAILURE() << "the reposer could write exg/sim/execute/request";
    } catch (const exg::dds::DdsError& e) {
      EXPECT_EQ(e.code(), DDS_RETCODE_NOT_ALLOWED_BY_SECURITY) << e.what();
      EXPECT_NE(std::string(e.what()).find("permissions do not grant this topic"), std::string::npos) << e.what();
    }
  }
  unsetenv("EXG_ENCLAVE");
  unsetenv("EXG_SECURITY");
}

TEST_F(Security, ExpiredForeignAndTamperedCredentialsAreRefusedWithTheReason) {
  // A copy of the suite's keystore, to spoil.
  const fs::path spoilt = dir_ / "spoilt";
  fs::copy(keys_, spoilt, fs::copy_options::recursive);
  const std::string k = spoilt.string();
  ASSERT_EQ(exg("", "security create-enclave " + k + " expired --all-topics --valid-from 2020-01-01 --days 1").rc, 0);
  ASSERT_EQ(exg("", "security create-keystore " + (dir_ / "other").string()).rc, 0);
  ASSERT_EQ(exg("", "security create-enclave " + (dir_ / "other").string() + " foreign --all-topics").rc, 0);
  fs::copy(dir_ / "other/enclaves/foreign", spoilt / "enclaves/foreign");
  ASSERT_EQ(exg("", "security create-enclave " + k + " tampered --publish exg/chatter").rc, 0);
  {
    const fs::path p7s = spoilt / "enclaves/tampered/permissions.p7s";
    std::string text = read(p7s);
    const auto at = text.find("<topic>exg/chatter</topic>");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 26, "<topic>exg/sim/ex*</topic>");  // same length: only the signature tells
    std::ofstream(p7s) << text;
  }

  const std::map<std::string, std::string> reasons{
      {"expired", "its identity certificate (" + k + "/enclaves/expired/cert.pem) expired on 2020-01-02 00:00:00 UTC"},
      {"foreign", "is not signed by the keystore's identity CA (" + k + "/public/identity_ca.cert.pem)"},
      {"tampered", "permissions.p7s is not signed by the keystore's permissions CA"},
      {"nosuch", "no such enclave (" + k + "/enclaves/nosuch): make it with `exg security create-enclave"}};
  for (const auto& [enclave, reason] : reasons) {
    const Result r = exg("EXG_SECURITY=" + k + " EXG_ENCLAVE=" + enclave, "topic list --wait 0.5");
    EXPECT_NE(r.rc, 0) << enclave << ": " << r.out;
    EXPECT_NE(r.out.find("error: EXG_SECURITY: enclave '" + enclave + "' of keystore " + k + ": "), std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find(reason), std::string::npos) << enclave << ": " << r.out;
  }
  const Result list = exg("", "security list " + k);
  EXPECT_NE(list.rc, 0);
  EXPECT_NE(list.out.find("expired: enclave 'expired'"), std::string::npos) << list.out;

  // Cyclone's plugins refuse them too, without exgrasp's check in front (and take a
  // sound one the same way).
  for (const char* enclave : {"cli", "expired", "foreign", "tampered"}) {
    dds_qos_t* qos = dds_create_qos();
    for (const auto& [key, value] : exg::security::participant_properties(spoilt, enclave))
      dds_qset_prop(qos, key.c_str(), value.c_str());
    setenv("EXG_SECURITY", k.c_str(), 1);  // (the fragment that keeps Cyclone 0.10 secure)
    exg::dds::ensure_dds_config();
    const dds_entity_t pp = dds_create_participant(exg::dds::Participant::domain_from_env(), qos, nullptr);
    unsetenv("EXG_SECURITY");
    dds_delete_qos(qos);
    if (std::string(enclave) == "cli") EXPECT_GT(pp, 0) << "Cyclone refused a sound enclave: " << dds_strretcode(pp);
    else EXPECT_LT(pp, 0) << enclave << " was let in by Cyclone";
    if (pp > 0) dds_delete(pp);
  }
}

TEST_F(Security, AWholeSystemRunsAnEpisodeSecured) {
  const fs::path out = dir_ / "secured.jsonl";
  const Result r = exg(secured(), "eval --seed 0 --episodes 1 --reposer mpc --out " + out.string());
  ASSERT_EQ(r.rc, 0) << r.out;
  std::ifstream in(out);
  std::vector<nlohmann::json> episodes;  // the lines after the provenance
  for (std::string line; std::getline(in, line);)
    if (auto j = nlohmann::json::parse(line); j.contains("seed")) episodes.push_back(j);
  ASSERT_EQ(episodes.size(), 1u) << read(out);
  EXPECT_EQ(episodes[0]["seed"], 0);
  EXPECT_EQ(episodes[0]["success"], true) << episodes[0].dump();  // as seed 0 is without security
}

}  // namespace
