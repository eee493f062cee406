#pragma once

// A blocking WebSocket client (RFC 6455) with a deadline on every operation, on Boost.Beast
// (Debian libboost-dev): what a policy server's client needs, binary and text frames of several
// MB, and nothing that can wait forever.

#include <chrono>
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "core/error.h"

namespace rsim::net {

// The server cannot be reached, the connection dropped, or an operation passed its deadline.
class ConnectionError : public Error {
 public:
  using Error::Error;
};

// ws://HOST:PORT[/PATH]. `host` may be a name, an IPv4 address or a bracketed IPv6 one.
struct WebSocketUrl {
  std::string host;
  std::string port;
  std::string path = "/";
  std::string text;  // the URL as given, for messages
};

// Throws InputError naming `url` and the expected form (ws://HOST:PORT[/PATH]; wss:// is not
// supported).
WebSocketUrl ParseWebSocketUrl(std::string_view url);

struct WebSocketMessage {
  bool text = false;  // a text frame (openpi: the server's error) rather than binary
  std::string payload;
};

class WebSocketClient {
 public:
  // Resolves, connects and upgrades within `timeout`. Messages above `max_message_bytes` are
  // refused as they arrive. Throws ConnectionError naming the URL and what failed.
  WebSocketClient(const WebSocketUrl& url, std::chrono::milliseconds timeout,
                  std::size_t max_message_bytes);
  ~WebSocketClient();  // closes without waiting for the server
  WebSocketClient(const WebSocketClient&) = delete;
  WebSocketClient& operator=(const WebSocketClient&) = delete;

  // Sends one binary message. Throws ConnectionError (closed, or past `timeout`).
  void SendBinary(std::span<const std::byte> payload, std::chrono::milliseconds timeout);
  // The next message. Throws ConnectionError when the server closed (with its close code and
  // reason), the message is larger than allowed, or nothing arrived within `timeout`.
  WebSocketMessage Receive(std::chrono::milliseconds timeout);
  // A close handshake, bounded by `timeout`; errors are ignored (the connection ends either way).
  void Close(std::chrono::milliseconds timeout);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rsim::net
