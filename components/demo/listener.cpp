// demo::Listener — while active, counts the Chatter it hears on "input" and
// republishes each message on "heard" with its own count.
#include "runtime/component/registry.hpp"

namespace demo {

using exg::component::CallbackReturn;

class Listener : public exg::component::Component {
 public:
  explicit Listener(const exg::component::ComponentOptions& options) : Component(options) {
    publishes("heard");
    subscribes("input");
    params().declare("log_every", int64_t{10}, "log one line per this many messages (0: never)", 0.0, 1e9);
    live("log_every");  // read for every message
  }

 protected:
  CallbackReturn on_configure() override {
    heard_ = make_writer<exg::msg::Chatter>("heard", exg::dds::QosProfile::sensor);
    return CallbackReturn::SUCCESS;
  }
  CallbackReturn on_activate() override {
    reader_ = make_reader<exg::msg::Chatter>("input", exg::dds::QosProfile::sensor,
                                             [this](const exg::msg::Chatter& m) { hear(m); });
    return CallbackReturn::SUCCESS;
  }
  CallbackReturn on_deactivate() override {
    reader_.reset();
    return CallbackReturn::SUCCESS;
  }
  CallbackReturn on_cleanup() override {
    heard_.reset();
    return CallbackReturn::SUCCESS;
  }
  CallbackReturn on_shutdown() override {
    reader_.reset();
    heard_.reset();
    return CallbackReturn::SUCCESS;
  }

 private:
  void hear(const exg::msg::Chatter& m) {
    ++count_;
    const auto every = param<int64_t>("log_every");
    if (every > 0 && count_ % every == 0) log().info("heard {} messages; last from {}: '{}'", count_, m.sender, m.text);
    exg::msg::Chatter out = m;
    out.count = count_;
    heard_->write(out);
  }

  std::unique_ptr<exg::dds::Writer<exg::msg::Chatter>> heard_;
  std::unique_ptr<exg::dds::Reader<exg::msg::Chatter>> reader_;
  uint64_t count_ = 0;
};

}  // namespace demo

EXG_REGISTER_COMPONENT(demo::Listener, "demo::Listener")
