// demo::Talker — publishes a Chatter message at a fixed rate while active.
#include "runtime/component/registry.hpp"

namespace demo {

using exg::component::CallbackReturn;

class Talker : public exg::component::Component {
 public:
  explicit Talker(const exg::component::ComponentOptions& options) : Component(options) {
    publishes("chatter");
    params().declare("rate_hz", 10.0, "messages per second while active", 0.1, 1000.0);
    params().declare("text", std::string("hello"), "text of every message");
    live("rate_hz", [this] {
      if (state() == exg::component::State::ACTIVE) start_timer();
    });
    live("text");  // read for every message
  }

 protected:
  CallbackReturn on_configure() override {
    writer_ = make_writer<exg::msg::Chatter>("chatter", exg::dds::QosProfile::sensor);
    return CallbackReturn::SUCCESS;
  }
  CallbackReturn on_activate() override {
    start_timer();
    return CallbackReturn::SUCCESS;
  }
  CallbackReturn on_deactivate() override {
    executor().remove(timer_);
    timer_ = 0;
    return CallbackReturn::SUCCESS;
  }
  CallbackReturn on_cleanup() override {
    writer_.reset();
    return CallbackReturn::SUCCESS;
  }
  CallbackReturn on_shutdown() override {
    if (timer_) executor().remove(timer_);
    timer_ = 0;
    writer_.reset();
    return CallbackReturn::SUCCESS;
  }

 private:
  // (Re)starts the timer at the current rate_hz.
  void start_timer() {
    if (timer_) executor().remove(timer_);
    const auto period = std::chrono::duration<double>(1.0 / param<double>("rate_hz"));
    timer_ = executor().add_timer(std::chrono::duration_cast<std::chrono::nanoseconds>(period), [this] { speak(); });
  }
  void speak() {
    exg::msg::Chatter msg;
    msg.header.stamp = exg::component::now_msg_time();
    msg.header.frame_id = "none";
    msg.count = ++count_;
    msg.sender = full_name();
    msg.text = param<std::string>("text");
    writer_->write(msg);
  }

  std::unique_ptr<exg::dds::Writer<exg::msg::Chatter>> writer_;
  uint64_t timer_ = 0;
  uint64_t count_ = 0;
};

}  // namespace demo

EXG_REGISTER_COMPONENT(demo::Talker, "demo::Talker")
