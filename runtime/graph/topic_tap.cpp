#include "runtime/graph/topic_tap.hpp"

#include <dds/ddsi/ddsi_serdata.h>

#include "runtime/dds/cdr_take.hpp"
#include "runtime/dds/error.hpp"

namespace exg::graph {

TopicTap::TopicTap(dds::Participant& participant, Wanted wanted, int depth, Warn warn)
    : participant_(participant), wanted_(std::move(wanted)), depth_(depth), warn_(std::move(warn)), graph_(participant) {
  waitset_ = dds::check(dds_create_waitset(participant_.handle()), "creating a waitset");
}

TopicTap::~TopicTap() {
  for (auto& [name, tap] : taps_) release(tap);
  dds_delete(waitset_);
}

void TopicTap::release(Tap& tap) {
  if (tap.condition) dds_waitset_detach(waitset_, tap.condition);
  dds_delete(tap.reader);  // and its read condition
  dds_delete(tap.dds_topic);
}

std::vector<const TappedTopic*> TopicTap::subscribe_new() {
  graph_.update();
  std::vector<const TappedTopic*> added;
  for (const auto& [name, topic] : graph_.topics()) {
    if (taps_.count(name) || skipped_.count(name) || topic.writers.empty() || !wanted_(name)) continue;
    const std::string type_name = topic.writers.front().type;
    const msg::TypeInfo* type = msg::find_type(type_name);
    if (!type) {
      skipped_.insert(name);
      warn_("skipping '" + name + "': its type " + type_name + " is not an exgrasp type, so there is no IDL for it");
      continue;
    }
    Tap tap;
    tap.topic = {name, type, topic.writers.front().qos};
    tap.dds_topic = participant_.topic(name, type->descriptor);
    dds_qos_t* rq = matching_reader_qos(graph_, name, depth_);
    tap.reader = dds_create_reader(participant_.handle(), tap.dds_topic, rq, nullptr);
    dds_delete_qos(rq);
    if (tap.reader < 0) dds_delete(tap.dds_topic);
    dds::check(tap.reader, "creating a reader on '" + name + "'");
    tap.condition = dds_create_readcondition(tap.reader, DDS_ANY_STATE);
    if (tap.condition < 0 || dds_waitset_attach(waitset_, tap.condition, 0) < 0) {
      release(tap);
      throw dds::DdsError("waiting on '" + name + "'", tap.condition < 0 ? tap.condition : DDS_RETCODE_ERROR);
    }
    added.push_back(&taps_.emplace(name, std::move(tap)).first->second.topic);
  }
  return added;
}

std::vector<std::string> TopicTap::forget_gone() {
  const auto topics = graph_.topics();
  std::vector<std::string> gone;
  for (auto it = taps_.begin(); it != taps_.end();) {
    const auto found = topics.find(it->first);
    if (found != topics.end() && !found->second.writers.empty()) {
      ++it;
      continue;
    }
    gone.push_back(it->first);
    release(it->second);
    it = taps_.erase(it);
  }
  return gone;
}

void TopicTap::wait(std::chrono::milliseconds limit) {
  dds_waitset_wait(waitset_, nullptr, 0, std::chrono::duration_cast<std::chrono::nanoseconds>(limit).count());
}

std::size_t TopicTap::take_from(Tap& tap, const Visit& visit) {
  constexpr int kBatch = 64;
  std::size_t taken = 0;
  while (true) {
    ddsi_serdata* samples[kBatch];
    dds_sample_info_t infos[kBatch];
    const dds_return_t n = dds_takecdr(tap.reader, samples, kBatch, infos, DDS_ANY_STATE);
    if (n < 0) throw dds::DdsError("taking serialized samples", n);
    dds_return_t i = 0;
    try {
      for (; i < n; ++i) {
        if (infos[i].valid_data) {
          dds::ReceivedCdr(samples[i]).copy_to(buffer_);  // its payload may be in a shared-memory chunk
          visit(tap.topic, buffer_, infos[i].source_timestamp);
          ++taken;
        }
        ddsi_serdata_unref(samples[i]);
      }
    } catch (...) {
      for (; i < n; ++i) ddsi_serdata_unref(samples[i]);
      throw;
    }
    if (n < kBatch) return taken;
  }
}

std::size_t TopicTap::take(const Visit& visit) {
  std::size_t taken = 0;
  for (auto& [name, tap] : taps_) taken += take_from(tap, visit);
  return taken;
}

bool TopicTap::matched() const {
  const auto topics = graph_.topics();
  for (const auto& [name, tap] : taps_) {
    dds_subscription_matched_status_t st{};
    dds_get_subscription_matched_status(tap.reader, &st);
    const auto it = topics.find(name);
    if (it != topics.end() && st.current_count < it->second.writers.size()) return false;
  }
  return true;
}

std::vector<std::string> TopicTap::topics() const {
  std::vector<std::string> out;
  for (const auto& [name, tap] : taps_) out.push_back(name);
  return out;
}

}  // namespace exg::graph
