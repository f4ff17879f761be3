#include "components/reposer_learned/replay.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace exg::reposer_learned {

namespace {

constexpr char kMagic[] = "exgrasp transitions 1\n";

template <typename T>
void put(std::ostream& out, const T* v, std::size_t n) {
  out.write(reinterpret_cast<const char*>(v), static_cast<std::streamsize>(n * sizeof(T)));
}
template <typename T>
void get(std::istream& in, T* v, std::size_t n) {
  in.read(reinterpret_cast<char*>(v), static_cast<std::streamsize>(n * sizeof(T)));
}

}  // namespace

// The header's fields, one list for writing and reading (JSON keys as the members).
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(TransitionFileHeader, points, object_points, features, transitions,
                                   demonstrated_steps, next_episode_seed, seconds, settings)

Replay::Replay(int64_t capacity, double demo_share)
    : capacity_(static_cast<std::size_t>(std::max<int64_t>(1, capacity))), demo_share_(demo_share) {}

void Replay::push(Transition t) {
  if (t.demo > 0) {
    demos_.push_back(std::move(t));
    return;
  }
  if (ring_.size() < capacity_) ring_.push_back(std::move(t));
  else ring_[next_] = std::move(t);
  next_ = (next_ + 1) % capacity_;
}

const Transition& Replay::draw(std::mt19937_64& rng) const {
  if (demo_share_ > 0 && !demos_.empty() && !ring_.empty()) {
    const bool demo = std::uniform_real_distribution<double>(0, 1)(rng) < demo_share_;
    const auto& from = demo ? demos_ : ring_;
    return from[std::uniform_int_distribution<std::size_t>(0, from.size() - 1)(rng)];
  }
  const std::size_t i = std::uniform_int_distribution<std::size_t>(0, size() - 1)(rng);
  return i < demos_.size() ? demos_[i] : ring_[i - demos_.size()];
}

Batch Replay::sample(int size, int points, int object_points, std::mt19937_64& rng) const {
  Batch b;
  b.size = size;
  b.points = points;
  b.object_points = object_points;
  b.features = kFeatures;
  for (int i = 0; i < size; ++i) {
    const Transition& t = draw(rng);
    b.obs.insert(b.obs.end(), t.obs.begin(), t.obs.end());
    b.next_obs.insert(b.next_obs.end(), t.next.begin(), t.next.end());
    b.point.push_back(t.point);
    b.action.insert(b.action.end(), t.action.begin(), t.action.end());
    b.reward.push_back(t.reward);
    b.done.push_back(t.done);
    b.demo.push_back(t.demo);
  }
  return b;
}

std::vector<const Transition*> Replay::all() const {
  std::vector<const Transition*> out;
  for (const auto& t : demos_) out.push_back(&t);
  for (const auto& t : ring_) out.push_back(&t);
  return out;
}

void save_transitions(const std::string& path, const TransitionFileHeader& h,
                      const std::vector<const Transition*>& transitions) {
  const std::size_t floats = static_cast<std::size_t>(h.points) * static_cast<std::size_t>(h.features);
  TransitionFileHeader written = h;
  written.transitions = static_cast<int64_t>(transitions.size());
  const nlohmann::json j = written;
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << kMagic << j.dump() << '\n';
    for (const Transition* t : transitions) {
      if (t->obs.size() != floats || t->next.size() != floats)
        throw std::invalid_argument("a transition's observation does not have the header's points and features");
      put(out, &t->point, 1);
      put(out, t->action.data(), 3);
      put(out, &t->reward, 1);
      put(out, &t->done, 1);
      put(out, &t->demo, 1);
      put(out, t->obs.data(), floats);
      put(out, t->next.data(), floats);
    }
    out.close();  // a full disk may only show when the last bytes go out
    if (!out) throw std::runtime_error("cannot write " + tmp);
  }
  std::filesystem::rename(tmp, path);  // throws, saying why, where it cannot
}

std::vector<Transition> load_transitions(const std::string& path, TransitionFileHeader& h) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read transitions from '" + path + "'");
  std::string magic(sizeof(kMagic) - 1, '\0');
  in.read(magic.data(), static_cast<std::streamsize>(magic.size()));
  std::string line;
  if (magic != kMagic || !std::getline(in, line))
    throw std::runtime_error("'" + path + "' is not a file of exg train's transitions");
  try {
    h = nlohmann::json::parse(line).get<TransitionFileHeader>();
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("'" + path + "' has a bad header: " + std::string(e.what()));
  }
  const std::size_t floats = static_cast<std::size_t>(h.points) * static_cast<std::size_t>(h.features);
  std::vector<Transition> out(static_cast<std::size_t>(h.transitions));
  for (Transition& t : out) {
    get(in, &t.point, 1);
    get(in, t.action.data(), 3);
    get(in, &t.reward, 1);
    get(in, &t.done, 1);
    get(in, &t.demo, 1);
    t.obs.resize(floats);
    t.next.resize(floats);
    get(in, t.obs.data(), floats);
    get(in, t.next.data(), floats);
  }
  if (!in) throw std::runtime_error("'" + path + "' is cut short: fewer transitions than its header says");
  return out;
}

}  // namespace exg::reposer_learned
