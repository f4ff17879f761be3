#include "components/reposer_learned/td3.hpp"

#include <stdexcept>

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "components/reposer_learned/observation.hpp"

namespace exg::reposer_learned {

namespace {

using torch::Tensor;
using torch::nn::Linear;

// Per-point features from a shared MLP, joined with the max-pooled global feature.
// Each feature's factor into the network: lengths in NetworkConfig::length_unit_m.
Tensor input_scale(const NetworkConfig& c) {
  Tensor s = torch::ones({c.features});
  if (c.features == kFeatures)
    for (const int first : {kPositionFeature, kFlowFeature}) s.slice(0, first, first + 3).fill_(1.0 / c.length_unit_m);
  return s;
}

struct EncoderImpl : torch::nn::Module {
  explicit EncoderImpl(const NetworkConfig& c)
      : scale(input_scale(c)),  // not a buffer: rebuilt from the configuration, so older checkpoints load
        local1(register_module("local1", Linear(c.features, c.hidden))),
        local2(register_module("local2", Linear(c.hidden, c.global))),
        joint(register_module("joint", Linear(c.hidden + c.global, c.hidden))) {}
  // [B, N, features] -> [B, N, hidden]
  Tensor forward(const Tensor& x) {
    const Tensor h = torch::relu(local1(x * scale));
    const Tensor g = std::get<0>(torch::relu(local2(h)).max(1, /*keepdim=*/true));
    return torch::relu(joint(torch::cat({h, g.expand({-1, x.size(1), -1})}, 2)));
  }
  Tensor scale;
  Linear local1, local2, joint;
};
TORCH_MODULE(Encoder);

struct ActorImpl : torch::nn::Module {
  explicit ActorImpl(const NetworkConfig& c)
      : encoder(register_module("encoder", Encoder(c))),
        hidden(register_module("hidden", Linear(c.hidden, c.hidden))),
        out(register_module("out", Linear(c.hidden, 3))) {}
  // [B, N, features] -> a motion per point, [B, N, 3] in [-1, 1]
  Tensor forward(const Tensor& x) { return torch::tanh(out(torch::relu(hidden(encoder(x))))); }
  Encoder encoder;
  Linear hidden, out;
};
TORCH_MODULE(Actor);

struct CriticImpl : torch::nn::Module {
  explicit CriticImpl(const NetworkConfig& c)
      : encoder(register_module("encoder", Encoder(c))),
        hidden1(register_module("hidden1", Linear(c.hidden + 3, c.hidden))),
        hidden2(register_module("hidden2", Linear(c.hidden, c.hidden))),
        out(register_module("out", Linear(c.hidden, 1))) {}
  // [B, N, features] and a motion per point [B, N, 3] -> Q per point, [B, N]
  Tensor forward(const Tensor& x, const Tensor& a) {
    const Tensor h = torch::relu(hidden1(torch::cat({encoder(x), a}, 2)));
    return out(torch::relu(hidden2(h))).squeeze(2);
  }
  Encoder encoder;
  Linear hidden1, hidden2, out;
};
TORCH_MODULE(Critic);

Tensor floats(const std::vector<float>& v, torch::IntArrayRef shape) {
  return torch::from_blob(const_cast<float*>(v.data()), shape, torch::kFloat).clone();
}

void copy_parameters(const torch::nn::Module& from, torch::nn::Module& to) {
  torch::NoGradGuard no_grad;
  const auto src = from.parameters();
  auto dst = to.parameters();
  for (std::size_t i = 0; i < src.size(); ++i) dst[i].copy_(src[i]);
}

void follow(const torch::nn::Module& from, torch::nn::Module& to, double tau) {
  torch::NoGradGuard no_grad;
  const auto src = from.parameters();
  auto dst = to.parameters();
  for (std::size_t i = 0; i < src.size(); ++i) dst[i].mul_(1 - tau).add_(src[i], tau);
}

std::vector<Tensor> joined(const std::vector<Tensor>& a, const std::vector<Tensor>& b) {
  std::vector<Tensor> out = a;
  out.insert(out.end(), b.begin(), b.end());
  return out;
}

nlohmann::json to_json(const NetworkConfig& n, const Td3Params& p) {
  return {{"network", {{"features", n.features}, {"hidden", n.hidden}, {"global", n.global}, {"length_unit_m", n.length_unit_m}}},
          {"td3",
           {{"gamma", p.gamma}, {"tau", p.tau}, {"actor_lr", p.actor_lr}, {"critic_lr", p.critic_lr},
            {"policy_noise", p.policy_noise}, {"noise_clip", p.noise_clip}, {"policy_delay", p.policy_delay}, {"actor_start", p.actor_start},
            {"bc_weight", p.bc_weight}, {"actor_q_weight", p.actor_q_weight}, {"margin_weight", p.margin_weight}, {"margin", p.margin},
            {"margin_radius_m", p.margin_radius_m}}}};
}

void check_batch(const Batch& b, const NetworkConfig& n) {
  const auto B = static_cast<std::size_t>(b.size), obs = B * static_cast<std::size_t>(b.points * b.features);
  if (b.size < 1 || b.features != n.features || b.object_points < 1 || b.object_points > b.points ||
      b.obs.size() != obs || b.next_obs.size() != obs || b.point.size() != B || b.action.size() != 3 * B ||
      b.reward.size() != B || b.done.size() != B || b.demo.size() != B)
    throw std::invalid_argument("a TD3 batch's arrays do not match its size, points and features");
  for (const int64_t p : b.point)
    if (p < 0 || p >= b.object_points) throw std::invalid_argument("a TD3 batch acts at a point not on the object");
}

}  // namespace

struct Td3::Impl {
  NetworkConfig net;
  Td3Params p;
  Actor actor{nullptr}, actor_target{nullptr};
  Critic critic1{nullptr}, critic2{nullptr}, critic1_target{nullptr}, critic2_target{nullptr};
  std::unique_ptr<torch::optim::Adam> actor_opt, critic_opt;
  int64_t updates = 0;
  double last_actor_loss = 0;
  std::string metadata;

  Impl(const NetworkConfig& n, const Td3Params& params, uint64_t seed) : net(n), p(params) {
    if (n.features < 1 || n.hidden < 1 || n.global < 1 || !(n.length_unit_m > 0))
      throw std::invalid_argument("network widths and the length unit must be positive");
    torch::manual_seed(seed);
    actor = Actor(n);
    actor_target = Actor(n);
    critic1 = Critic(n);
    critic2 = Critic(n);
    critic1_target = Critic(n);
    critic2_target = Critic(n);
    copy_parameters(*actor, *actor_target);
    copy_parameters(*critic1, *critic1_target);
    copy_parameters(*critic2, *critic2_target);
    actor_opt = std::make_unique<torch::optim::Adam>(actor->parameters(), torch::optim::AdamOptions(p.actor_lr));
    critic_opt = std::make_unique<torch::optim::Adam>(joined(critic1->parameters(), critic2->parameters()),
                                                      torch::optim::AdamOptions(p.critic_lr));
  }

  std::vector<std::pair<std::string, torch::nn::Module*>> modules() {
    return {{"actor", actor.get()},     {"actor_target", actor_target.get()},     {"critic1", critic1.get()},
            {"critic2", critic2.get()}, {"critic1_target", critic1_target.get()}, {"critic2_target", critic2_target.get()}};
  }
};

Td3::Td3(const NetworkConfig& network, const Td3Params& params, uint64_t seed)
    : impl_(std::make_unique<Impl>(network, params, seed)) {}
Td3::~Td3() = default;

const NetworkConfig& Td3::network() const { return impl_->net; }
int64_t Td3::updates() const { return impl_->updates; }
void Td3::set_threads(int threads) { torch::set_num_threads(std::max(1, threads)); }
void Td3::seed(uint64_t seed) { torch::manual_seed(seed); }

PointScores Td3::evaluate(const std::vector<float>& features, int object_points) const {
  const int F = impl_->net.features;
  const auto n = static_cast<int64_t>(features.size() / static_cast<std::size_t>(F));
  if (features.size() % static_cast<std::size_t>(F) != 0 || object_points < 1 || object_points > n)
    throw std::invalid_argument("an observation must have whole points and at least one object point");
  torch::NoGradGuard no_grad;
  const Tensor x = floats(features, {1, n, F});
  const Tensor a = impl_->actor->forward(x);
  const Tensor q = impl_->critic1->forward(x, a).slice(1, 0, object_points).contiguous();
  const Tensor motion = a.slice(1, 0, object_points).contiguous();
  PointScores out;
  out.q.assign(q.data_ptr<float>(), q.data_ptr<float>() + object_points);
  const float* m = motion.data_ptr<float>();
  for (int i = 0; i < object_points; ++i) out.motion.push_back({m[3 * i], m[3 * i + 1], m[3 * i + 2]});
  return out;
}

std::array<std::vector<float>, 2> Td3::q_values(const Batch& b) const {
  check_batch(b, impl_->net);
  torch::NoGradGuard no_grad;
  const int64_t B = b.size, N = b.points;
  const Tensor s = floats(b.obs, {B, N, b.features});
  const Tensor a = floats(b.action, {B, 1, 3}).expand({B, N, 3});
  const Tensor idx = torch::tensor(b.point, torch::kLong).unsqueeze(1);
  std::array<std::vector<float>, 2> out;
  int k = 0;
  for (Critic* c : {&impl_->critic1, &impl_->critic2}) {
    const Tensor q = (*c)->forward(s, a).gather(1, idx).squeeze(1).contiguous();
    out[k++].assign(q.data_ptr<float>(), q.data_ptr<float>() + B);
  }
  return out;
}

UpdateStats Td3::update(const Batch& b) {
  check_batch(b, impl_->net);
  Impl& m = *impl_;
  const int64_t B = b.size, N = b.points, O = b.object_points;
  const Tensor s = floats(b.obs, {B, N, b.features});
  const Tensor s2 = floats(b.next_obs, {B, N, b.features});
  const Tensor a = floats(b.action, {B, 3});
  const Tensor r = floats(b.reward, {B});
  const Tensor done = floats(b.done, {B});
  const Tensor demo = floats(b.demo, {B});
  const Tensor idx = torch::tensor(b.point, torch::kLong).unsqueeze(1);

  // The target: reward plus the discounted value of the next state, the best object
  // point under the smoothed target policy, by the smaller of the twin target critics.
  Tensor y;
  {
    torch::NoGradGuard no_grad;
    Tensor a2 = m.actor_target->forward(s2);
    const Tensor noise = (torch::randn_like(a2) * m.p.policy_noise).clamp(-m.p.noise_clip, m.p.noise_clip);
    a2 = (a2 + noise).clamp(-1, 1);
    const Tensor q2 = torch::min(m.critic1_target->forward(s2, a2), m.critic2_target->forward(s2, a2));
    const Tensor v = std::get<0>(q2.slice(1, 0, O).max(1));
    y = r + m.p.gamma * (1 - done) * v;
  }
  // A point's Q depends on its own motion only: one pass scores the batch's action at
  // its point and, for the margin term, the actor's motion at every other point.
  const bool margin = m.p.margin_weight > 0 && demo.sum().item<float>() > 0;
  Tensor a_all;
  if (margin) {
    torch::NoGradGuard no_grad;
    a_all = m.actor->forward(s).scatter(1, idx.unsqueeze(2).expand({B, 1, 3}), a.unsqueeze(1));
  } else {
    a_all = a.unsqueeze(1).expand({B, N, 3});
  }
  const Tensor q1_all = m.critic1->forward(s, a_all), q2_all = m.critic2->forward(s, a_all);
  const Tensor q1 = q1_all.gather(1, idx).squeeze(1);
  const Tensor q2 = q2_all.gather(1, idx).squeeze(1);
  Tensor critic_loss = torch::mse_loss(q1, y) + torch::mse_loss(q2, y);
  if (margin) {
    const Tensor pos = s.slice(1, 0, O).slice(2, 0, 3);                              // [B, O, 3]
    const Tensor at = pos.gather(1, idx.unsqueeze(2).expand({B, 1, 3}));             // [B, 1, 3]
    const Tensor l = ((pos - at).norm(2, 2) / m.p.margin_radius_m).clamp_max(1) * m.p.margin;  // [B, O]
    auto large_margin = [&](const Tensor& q_all, const Tensor& q_demo) {
      const Tensor best = std::get<0>((q_all.slice(1, 0, O) + l).max(1));
      return ((best - q_demo) * demo).sum() / demo.sum();
    };
    critic_loss = critic_loss + m.p.margin_weight * (large_margin(q1_all, q1) + large_margin(q2_all, q2));
  }
  m.critic_opt->zero_grad();
  critic_loss.backward();
  m.critic_opt->step();
  ++m.updates;

  UpdateStats stats;
  stats.critic_loss = critic_loss.item<double>();
  stats.q_mean = q1.mean().item<double>();
  if (m.updates > m.p.actor_start && m.updates % std::max(1, m.p.policy_delay) == 0) {
    // Every object point's motion is improved, not only the one acted at (HACMan).
    const Tensor pa = m.actor->forward(s);
    const Tensor q = m.critic1->forward(s, pa).slice(1, 0, O);
    Tensor actor_loss = -m.p.actor_q_weight * q.mean();
    if (m.p.bc_weight > 0 && demo.sum().item<float>() > 0) {
      // TD3+BC: Q normalised by its scale, plus the distance to the demonstrated motion.
      const Tensor chosen = pa.gather(1, idx.unsqueeze(2).expand({B, 1, 3})).squeeze(1);
      const Tensor bc = ((chosen - a).pow(2).sum(1) * demo).sum() / demo.sum();
      actor_loss = actor_loss / q.abs().mean().detach().clamp_min(1e-3) + m.p.bc_weight * bc;
    }
    m.actor_opt->zero_grad();
    actor_loss.backward();
    m.actor_opt->step();
    follow(*m.actor, *m.actor_target, m.p.tau);
    follow(*m.critic1, *m.critic1_target, m.p.tau);
    follow(*m.critic2, *m.critic2_target, m.p.tau);
    m.last_actor_loss = actor_loss.item<double>();
    stats.actor_updated = true;
  }
  stats.actor_loss = m.last_actor_loss;
  return stats;
}

const std::string& Td3::metadata() const { return impl_->metadata; }

void Td3::save(const std::string& path, const std::string& metadata) const {
  impl_->metadata = metadata;
  torch::serialize::OutputArchive root;
  root.write("config", c10::IValue(to_json(impl_->net, impl_->p).dump()));
  root.write("metadata", c10::IValue(metadata));
  root.write("updates", torch::tensor(impl_->updates, torch::kLong));
  for (auto& [key, module] : impl_->modules()) {
    torch::serialize::OutputArchive a;
    module->save(a);
    root.write(key, a);
  }
  torch::serialize::OutputArchive actor_opt, critic_opt;
  impl_->actor_opt->save(actor_opt);
  impl_->critic_opt->save(critic_opt);
  root.write("actor_opt", actor_opt);
  root.write("critic_opt", critic_opt);
  root.save_to(path);
}

std::unique_ptr<Td3> Td3::load(const std::string& path, const Td3Params* params) {
  torch::serialize::InputArchive root;
  try {
    root.load_from(path);
  } catch (const c10::Error& e) {
    throw std::runtime_error("cannot read checkpoint '" + path + "': " + e.what_without_backtrace());
  }
  try {
    c10::IValue config;
    root.read("config", config);
    const auto j = nlohmann::json::parse(config.toStringRef());
    NetworkConfig n;
    n.features = j.at("network").at("features");
    n.hidden = j.at("network").at("hidden");
    n.global = j.at("network").at("global");
    n.length_unit_m = j.at("network").value("length_unit_m", 1.0);
    Td3Params p;
    const auto& t = j.at("td3");
    p.gamma = t.at("gamma");
    p.tau = t.at("tau");
    p.actor_lr = t.at("actor_lr");
    p.critic_lr = t.at("critic_lr");
    p.policy_noise = t.at("policy_noise");
    p.noise_clip = t.at("noise_clip");
    p.policy_delay = t.at("policy_delay");
    p.actor_start = t.at("actor_start");
    p.bc_weight = t.at("bc_weight");
    // Checkpoints from before the margin term have none.
    p.margin_weight = t.value("margin_weight", 0.0);
    p.actor_q_weight = t.value("actor_q_weight", 1.0);
    p.margin = t.value("margin", p.margin);
    p.margin_radius_m = t.value("margin_radius_m", p.margin_radius_m);
    auto td3 = std::make_unique<Td3>(n, params ? *params : p, 0);
    c10::IValue metadata;
    root.read("metadata", metadata);
    td3->impl_->metadata = metadata.toStringRef();
    Tensor updates;
    root.read("updates", updates);
    td3->impl_->updates = updates.item<int64_t>();
    for (auto& [key, module] : td3->impl_->modules()) {
      torch::serialize::InputArchive a;
      root.read(key, a);
      module->load(a);
    }
    torch::serialize::InputArchive actor_opt, critic_opt;
    root.read("actor_opt", actor_opt);
    root.read("critic_opt", critic_opt);
    td3->impl_->actor_opt->load(actor_opt);
    td3->impl_->critic_opt->load(critic_opt);
    return td3;
  } catch (const c10::Error& e) {
    throw std::runtime_error("checkpoint '" + path + "' is not a TD3 policy of this shape: " +
                             e.what_without_backtrace());
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("checkpoint '" + path + "' has a bad configuration: " + std::string(e.what()));
  }
}

}  // namespace exg::reposer_learned
