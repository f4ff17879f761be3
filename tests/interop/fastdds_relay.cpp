// A Fast DDS 2.9 program built from idl/ with fastddsgen: it takes every sample of
// one type from one topic and writes it, as it was read, to another. Between two
// exgrasp participants it shows that Fast DDS reads what exgrasp writes (it has to
// deserialise the sample to write it again) and that exgrasp reads what Fast DDS
// writes. fastdds_interop_test drives it.
//
//   fastdds_relay --type chatter|cloud|heartbeat --from TOPIC --to TOPIC [--domain D]
//                 [--reliable] [--report-acks] [--participant-id N]
//
// Prints "reader matched N" and "writer matched N" as its reader and writer match
// (so that a test writes only once both ends will take it) and "relayed N" after
// each sample. Discovery is unicast on 127.0.0.1, as
// bringup/cyclonedds.xml's is: loopback has no multicast, so the initial peers are
// the well-known unicast ports of participant indices 0..60, the range Cyclone's
// MaxAutoParticipantIndex lets exgrasp's participants take.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include "demoPubSubTypes.h"
#include "simPubSubTypes.h"
#include "systemPubSubTypes.h"

namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastrtps::rtps;

namespace {

volatile std::sig_atomic_t g_stop = 0;

struct Options {
  std::string type, from, to;
  int domain = 0;
  int participant_id = 50;
  bool reliable = false;
  bool report_acks = false;  // after each write, wait for the readers' acknowledgement and say so
};

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr,
               "fastdds_relay: %s\nusage: fastdds_relay --type chatter|cloud|heartbeat --from TOPIC --to TOPIC [--domain D] "
               "[--reliable] [--report-acks] [--participant-id N]\n",
               why);
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  if (const char* d = std::getenv("EXG_DOMAIN")) o.domain = std::atoi(d);
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(("missing value for " + a).c_str());
      return argv[++i];
    };
    if (a == "--type") o.type = value();
    else if (a == "--from") o.from = value();
    else if (a == "--to") o.to = value();
    else if (a == "--domain") o.domain = std::stoi(value());
    else if (a == "--participant-id") o.participant_id = std::stoi(value());
    else if (a == "--reliable") o.reliable = true;
    else if (a == "--report-acks") o.report_acks = true;
    else usage(("unknown argument " + a).c_str());
  }
  if (o.from.empty() || o.to.empty()) usage("--from and --to are required");
  return o;
}

// UDP on loopback only, unicast discovery towards the ports of participant indices
// 0..60 of the domain (RTPS's well-known ports: 7400 + 250 domain + 10 + 2 index).
fdds::DomainParticipantQos participant_qos(const Options& o) {
  fdds::DomainParticipantQos q = fdds::PARTICIPANT_QOS_DEFAULT;
  q.name("fastdds_relay");
  q.wire_protocol().participant_id = o.participant_id;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.emplace_back("127.0.0.1");
  udp->sendBufferSize = udp->receiveBufferSize = 4 << 20;
  q.transport().use_builtin_transports = false;
  q.transport().user_transports.push_back(udp);
  for (int index = 0; index <= 60; ++index) {
    frtps::Locator_t peer;
    frtps::IPLocator::setIPv4(peer, 127, 0, 0, 1);
    peer.port = static_cast<uint32_t>(7400 + 250 * o.domain + 10 + 2 * index);
    q.wire_protocol().builtin.initialPeersList.push_back(peer);
  }
  return q;
}

// Reports matches on stdout, a line each.
struct MatchReporter : fdds::DataReaderListener, fdds::DataWriterListener {
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override {
    std::printf("reader matched %d\n", s.current_count);
    std::fflush(stdout);
  }
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override {
    std::printf("writer matched %d\n", s.current_count);
    std::fflush(stdout);
  }
};

template <class PubSubType>
int relay(fdds::DomainParticipant& participant, const Options& o) {
  using Sample = typename PubSubType::type;
  fdds::TypeSupport type(new PubSubType());
  if (type.register_type(&participant) != ReturnCode_t::RETCODE_OK) usage("could not register the type");
  fdds::Topic* from = participant.create_topic(o.from, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::Topic* to = participant.create_topic(o.to, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (!from || !to) usage("could not create the topics");

  fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
  rq.reliability().kind = o.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  rq.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  rq.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
  wq.reliability().kind = o.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  wq.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  wq.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  // Fast DDS announces what a reliable writer holds every 3 s by default (Cyclone:
  // 100 ms), and repairs a reader's lost fragments only when the reader answers such
  // an announcement: a large sample whose datagrams overflowed the reader's socket
  // buffer would wait seconds. Cyclone's own period, for a relay that keeps pace.
  wq.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100'000'000);
  static MatchReporter matches;
  fdds::DataReader* reader =
      participant.create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT)->create_datareader(from, rq, &matches);
  fdds::DataWriter* writer = participant.create_publisher(fdds::PUBLISHER_QOS_DEFAULT)->create_datawriter(to, wq, &matches);
  if (!reader || !writer) usage("could not create the reader or the writer");
  std::printf("ready: %s -> %s as %s\n", o.from.c_str(), o.to.c_str(), type.get_type_name().c_str());
  std::fflush(stdout);

  Sample sample;
  fdds::SampleInfo info;
  long relayed = 0;
  while (!g_stop) {
    if (!reader->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 200000000))) continue;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (writer->write(&sample) != true) {
        std::fprintf(stderr, "fastdds_relay: write to %s failed\n", o.to.c_str());
        continue;
      }
      std::printf("relayed %ld\n", ++relayed);
      // A reader acknowledges only in answer to a heartbeat, so an acknowledgement
      // says the reader has heard one (the test waits for that: see its sync_with_relay).
      if (o.report_acks && writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0)) == ReturnCode_t::RETCODE_OK)
        std::printf("acknowledged %ld\n", relayed);
      std::fflush(stdout);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  std::signal(SIGINT, [](int) { g_stop = 1; });
  std::signal(SIGTERM, [](int) { g_stop = 1; });
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* participant = factory->create_participant(o.domain, participant_qos(o));
  if (!participant) usage("could not create the participant");
  int rc = 0;
  if (o.type == "chatter") rc = relay<exg::msg::ChatterPubSubType>(*participant, o);
  else if (o.type == "cloud") rc = relay<exg::msg::PointCloudPubSubType>(*participant, o);
  else if (o.type == "heartbeat") rc = relay<exg::msg::HeartbeatPubSubType>(*participant, o);  // a keyed type
  else usage("--type must be chatter, cloud or heartbeat");
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  return rc;
}
