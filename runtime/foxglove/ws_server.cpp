// Built as C++17: websocketpp 0.8.2 (Debian 12's) does not compile as C++20. Nothing
// of websocketpp's leaves this file.
#define ASIO_STANDALONE
#include "runtime/foxglove/ws_server.hpp"

#include <atomic>
#include <chrono>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

namespace exg::foxglove {

namespace {

using json = nlohmann::json;
using WsServer = websocketpp::server<websocketpp::config::asio>;
using Handle = websocketpp::connection_hdl;

constexpr const char* kSubprotocol = "foxglove.websocket.v1";
constexpr uint8_t kMessageData = 0x01;  // binary opcode, server to client
constexpr auto kPumpEvery = std::chrono::milliseconds(20);
constexpr auto kReportDropsEvery = std::chrono::seconds(1);

enum class Level { info = 0, warning = 1, error = 2 };

void put_le(std::string& out, std::size_t at, uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out[at + i] = static_cast<char>((v >> (8 * i)) & 0xff);
}

json advertisement(uint32_t id, const ChannelSpec& c) {
  return {{"id", id},           {"topic", c.topic},   {"encoding", c.encoding},
          {"schemaName", c.schema_name}, {"schema", c.schema}, {"schemaEncoding", c.schema_encoding}};
}

}  // namespace

struct Server::Impl {
  struct Subscription {
    uint32_t channel = 0;
    std::deque<std::string> queue;  // whole binary frames
    uint64_t dropped = 0, dropped_told = 0;
  };
  struct Client {
    WsServer::connection_ptr connection;
    std::set<uint32_t> advertised;
    std::map<uint32_t, Subscription> subscriptions;  // by the client's subscription id
  };

  ServerOptions options;
  std::function<void(const std::string&)> log;
  WsServer ws;
  std::unique_ptr<asio::steady_timer> timer;
  std::thread thread;
  uint16_t port = 0;

  mutable std::mutex mutex;  // everything below
  std::map<uint32_t, ChannelSpec> channels;
  uint32_t next_channel = 1;
  std::map<Handle, Client, std::owner_less<Handle>> clients;
  uint64_t sent = 0, dropped = 0;
  std::chrono::steady_clock::time_point next_report = std::chrono::steady_clock::now();

  // The io thread's alone: every write to a socket happens there.
  void send_text(Client& c, const json& j) {
    c.connection->send(j.dump(), websocketpp::frame::opcode::text);  // a closed one refuses; it is forgotten soon
  }
  void status(Client& c, Level level, const std::string& message) {
    send_text(c, {{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}});
  }

  // Brings each client's advertised channels up to date (io thread, lock held).
  void sync_channels() {
    for (auto& [handle, c] : clients) {
      json added = json::array(), removed = json::array();
      for (const auto& [id, spec] : channels)
        if (c.advertised.insert(id).second) added.push_back(advertisement(id, spec));
      for (auto it = c.advertised.begin(); it != c.advertised.end();) {
        if (channels.count(*it)) {
          ++it;
          continue;
        }
        removed.push_back(*it);
        for (auto s = c.subscriptions.begin(); s != c.subscriptions.end();)
          s = s->second.channel == *it ? c.subscriptions.erase(s) : std::next(s);
        it = c.advertised.erase(it);
      }
      if (!added.empty()) send_text(c, {{"op", "advertise"}, {"channels", added}});
      if (!removed.empty()) send_text(c, {{"op", "unadvertise"}, {"channelIds", removed}});
    }
  }

  // Writes queued frames while each client's socket has room, one subscription after
  // another so that a busy channel does not starve the rest (io thread, lock held).
  void pump() {
    for (auto& [handle, c] : clients) {
      bool more = true;
      while (more && c.connection->get_buffered_amount() < options.max_buffered_bytes) {
        more = false;
        for (auto& [id, s] : c.subscriptions) {
          if (s.queue.empty()) continue;
          const websocketpp::lib::error_code ec = c.connection->send(s.queue.front(), websocketpp::frame::opcode::binary);
          s.queue.pop_front();
          if (!ec) ++sent;
          more = more || !s.queue.empty();
        }
      }
    }
  }

  void report_drops() {
    for (auto& [handle, c] : clients)
      for (auto& [id, s] : c.subscriptions) {
        if (s.dropped == s.dropped_told) continue;
        const auto channel = channels.find(s.channel);
        status(c, Level::warning,
               "dropped " + std::to_string(s.dropped - s.dropped_told) + " message(s) of " +
                   (channel == channels.end() ? std::string("a channel") : channel->second.topic) + " (subscription " +
                   std::to_string(id) + ", " + std::to_string(s.dropped) +
                   " in all): this client reads slower than they come, and the bridge keeps only the newest " +
                   std::to_string(options.queue_depth));
        s.dropped_told = s.dropped;
      }
  }

  void tick() {
    {
      std::lock_guard lock(mutex);
      pump();
      if (const auto now = std::chrono::steady_clock::now(); now >= next_report) {
        report_drops();
        next_report = now + kReportDropsEvery;
      }
    }
    timer->expires_after(kPumpEvery);
    timer->async_wait([this](const asio::error_code& ec) {
      if (!ec) tick();
    });
  }

  void on_open(Handle h) {
    std::lock_guard lock(mutex);
    Client& c = clients[h];
    c.connection = ws.get_con_from_hdl(h);
    send_text(c, {{"op", "serverInfo"},
                  {"name", options.name},
                  {"capabilities", json::array()},
                  {"supportedEncodings", json::array()},
                  {"metadata", json::object()},
                  {"sessionId", std::to_string(std::chrono::system_clock::now().time_since_epoch().count())}});
    sync_channels();
    log("Foxglove client " + c.connection->get_remote_endpoint() + " connected (" + std::to_string(clients.size()) +
        " now)");
  }

  // Posted, not done here: websocketpp may call this from within a send or close made
  // while the lock is held and the clients are being walked.
  void on_close(Handle h) {
    asio::post(ws.get_io_service(), [this, h] { forget(h); });
  }
  void forget(Handle h) {
    std::lock_guard lock(mutex);
    const auto it = clients.find(h);
    if (it == clients.end()) return;
    const std::string who = it->second.connection->get_remote_endpoint();
    uint64_t lost = 0;
    for (const auto& [id, s] : it->second.subscriptions) lost += s.dropped;
    clients.erase(it);
    log("Foxglove client " + who + " disconnected (" + std::to_string(lost) + " message(s) dropped for it)");
  }

  void on_message(Handle h, WsServer::message_ptr message) {
    std::lock_guard lock(mutex);
    const auto it = clients.find(h);
    if (it == clients.end()) return;
    Client& c = it->second;
    if (message->get_opcode() != websocketpp::frame::opcode::text) {
      status(c, Level::error, "this server takes no binary messages from clients");
      return;
    }
    const json j = json::parse(message->get_payload(), nullptr, false);
    const std::string op = j.is_object() ? j.value("op", "") : "";
    try {
      if (op == "subscribe") {
        for (const auto& s : j.at("subscriptions")) {
          const uint32_t id = s.at("id"), channel = s.at("channelId");
          if (!channels.count(channel))
            status(c, Level::error, "no channel " + std::to_string(channel) + " to subscribe to");
          else if (!c.subscriptions.emplace(id, Subscription{channel, {}, 0, 0}).second)
            status(c, Level::error, "subscription " + std::to_string(id) + " exists already");
        }
      } else if (op == "unsubscribe") {
        for (const auto& id : j.at("subscriptionIds")) c.subscriptions.erase(id.get<uint32_t>());
      } else {
        status(c, Level::warning, "unsupported operation '" + op + "' (this server takes subscribe and unsubscribe)");
      }
    } catch (const json::exception& e) {
      status(c, Level::error, "malformed '" + op + "': " + e.what());
    }
  }

  bool on_validate(Handle h) {
    const WsServer::connection_ptr con = ws.get_con_from_hdl(h);
    for (const auto& p : con->get_requested_subprotocols())
      if (p == kSubprotocol) {
        con->select_subprotocol(kSubprotocol);
        return true;
      }
    return false;  // not a Foxglove client
  }
};

Server::Server(ServerOptions options, std::function<void(const std::string&)> log) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.options = std::move(options);
  s.log = std::move(log);
  s.ws.clear_access_channels(websocketpp::log::alevel::all);
  s.ws.clear_error_channels(websocketpp::log::elevel::all);
  s.ws.init_asio();
  s.ws.set_reuse_addr(true);
  s.ws.set_validate_handler([&s](Handle h) { return s.on_validate(h); });
  s.ws.set_open_handler([&s](Handle h) { s.on_open(h); });
  s.ws.set_close_handler([&s](Handle h) { s.on_close(h); });
  s.ws.set_fail_handler([&s](Handle h) { s.on_close(h); });
  s.ws.set_message_handler([&s](Handle h, WsServer::message_ptr m) { s.on_message(h, m); });
  websocketpp::lib::error_code ec;
  asio::error_code aec;
  const auto address = asio::ip::make_address(s.options.address, aec);
  if (aec) throw std::runtime_error("'" + s.options.address + "' is not an IP address: " + aec.message());
  s.ws.listen(asio::ip::tcp::endpoint(address, s.options.port), ec);
  if (!ec) s.ws.start_accept(ec);
  if (ec)
    throw std::runtime_error("cannot listen on " + s.options.address + ":" + std::to_string(s.options.port) + ": " +
                             ec.message());
  s.port = s.ws.get_local_endpoint(aec).port();
  s.timer = std::make_unique<asio::steady_timer>(s.ws.get_io_service());
  s.tick();
  s.thread = std::thread([&s] { s.ws.run(); });
}

Server::~Server() {
  Impl& s = *impl_;
  asio::post(s.ws.get_io_service(), [&s] {
    websocketpp::lib::error_code ec;
    s.ws.stop_listening(ec);
    std::lock_guard lock(s.mutex);
    for (auto& [h, c] : s.clients) c.connection->close(websocketpp::close::status::going_away, "server stopping", ec);
  });
  // The close handshakes have a moment to finish; then everything stops.
  asio::steady_timer stop(s.ws.get_io_service(), std::chrono::milliseconds(300));
  stop.async_wait([&s](const asio::error_code&) { s.ws.stop(); });
  s.thread.join();
}

uint16_t Server::port() const { return impl_->port; }

uint32_t Server::add_channel(ChannelSpec channel) {
  Impl& s = *impl_;
  uint32_t id;
  {
    std::lock_guard lock(s.mutex);
    id = s.next_channel++;
    s.channels.emplace(id, std::move(channel));
  }
  asio::post(s.ws.get_io_service(), [&s] {
    std::lock_guard lock(s.mutex);
    s.sync_channels();
  });
  return id;
}

void Server::remove_channel(uint32_t channel) {
  Impl& s = *impl_;
  {
    std::lock_guard lock(s.mutex);
    s.channels.erase(channel);
  }
  asio::post(s.ws.get_io_service(), [&s] {
    std::lock_guard lock(s.mutex);
    s.sync_channels();
  });
}

bool Server::subscribed(uint32_t channel) const {
  std::lock_guard lock(impl_->mutex);
  for (const auto& [h, c] : impl_->clients)
    for (const auto& [id, sub] : c.subscriptions)
      if (sub.channel == channel) return true;
  return false;
}

void Server::publish(uint32_t channel, uint64_t timestamp_ns, std::string_view payload) {
  Impl& s = *impl_;
  bool queued = false;
  {
    std::lock_guard lock(s.mutex);
    for (auto& [h, c] : s.clients)
      for (auto& [id, sub] : c.subscriptions) {
        if (sub.channel != channel) continue;
        std::string frame(1 + 4 + 8, '\0');
        frame[0] = static_cast<char>(kMessageData);
        put_le(frame, 1, id, 4);
        put_le(frame, 5, timestamp_ns, 8);
        frame.append(payload);
        sub.queue.push_back(std::move(frame));
        if (sub.queue.size() > s.options.queue_depth) {
          sub.queue.pop_front();
          ++sub.dropped;
          ++s.dropped;
        }
        queued = true;
      }
  }
  if (queued)
    asio::post(s.ws.get_io_service(), [&s] {
      std::lock_guard lock(s.mutex);
      s.pump();
    });
}

ServerStats Server::stats() const {
  std::lock_guard lock(impl_->mutex);
  return {impl_->clients.size(), impl_->sent, impl_->dropped};
}

}  // namespace exg::foxglove
