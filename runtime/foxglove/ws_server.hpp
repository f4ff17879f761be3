// A server of the Foxglove WebSocket protocol (foxglove.websocket.v1), as Foxglove
// and its ws-protocol clients speak it: serverInfo when a client connects, advertise
// and unadvertise as channels come and go, the client's subscribe and unsubscribe,
// and each message as a binary frame (opcode 1, subscription id, timestamp, payload).
// No DDS in here: the Foxglove bridge component feeds it.
//
// A client that reads slowly, or not at all, never holds up publish(): a message goes
// into each subscription's queue of at most `queue_depth`, the oldest dropped when it
// is full, and the queues are written to a client only while its socket has room.
// The client is told, in a status message, how many of a channel's messages it lost.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

namespace exg::foxglove {

struct ChannelSpec {
  std::string topic;
  std::string encoding;         // of the messages: "cdr", "json"
  std::string schema_name;      // e.g. "exg::msg::Chatter", "foxglove.PointCloud"
  std::string schema;           // the schema's text
  std::string schema_encoding;  // "omgidl", "jsonschema"
};

struct ServerOptions {
  std::string address = "127.0.0.1";
  uint16_t port = 8765;                         // 0: any free port (see Server::port)
  std::string name = "exgrasp";                 // in serverInfo
  std::size_t queue_depth = 8;                  // messages per subscription waiting to be sent
  std::size_t max_buffered_bytes = 4u << 20;    // per client, written but not yet sent by the socket
};

struct ServerStats {
  std::size_t clients = 0;
  uint64_t sent = 0;     // messages written to clients
  uint64_t dropped = 0;  // messages dropped from full queues
};

class Server {
 public:
  // Listening when it returns; `log` gets one line per client that comes or goes.
  // @throws std::runtime_error when the address cannot be bound.
  Server(ServerOptions options, std::function<void(const std::string&)> log);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  uint16_t port() const;  // the port bound

  // Advertised to every client now and to each that connects later; returns its id.
  uint32_t add_channel(ChannelSpec channel);
  // Unadvertised; its subscriptions end.
  void remove_channel(uint32_t channel);
  // Whether any client is subscribed to `channel` (so that work for none is skipped).
  bool subscribed(uint32_t channel) const;
  // Queues `payload` for every subscription to `channel`; never blocks on a client.
  void publish(uint32_t channel, uint64_t timestamp_ns, std::string_view payload);

  ServerStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace exg::foxglove
