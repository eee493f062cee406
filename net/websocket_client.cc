#include "net/websocket_client.h"

#include <algorithm>

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>

namespace rsim::net {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

std::string Milliseconds(std::chrono::milliseconds ms) {
  return std::to_string(ms.count()) + " ms";
}

}  // namespace

WebSocketUrl ParseWebSocketUrl(std::string_view url) {
  const auto bad = [&](const std::string& what) {
    ThrowInputError("policy server URL", what, "ws://HOST:PORT[/PATH], e.g. ws://127.0.0.1:8000",
                    {}, std::string(url));
  };
  constexpr std::string_view kScheme = "ws://";
  if (url.starts_with("wss://")) bad("TLS (wss://) is not supported");
  if (!url.starts_with(kScheme)) bad("not a ws:// URL");
  WebSocketUrl out;
  out.text = std::string(url);
  std::string_view rest = url.substr(kScheme.size());
  const std::size_t slash = rest.find('/');
  if (slash != std::string_view::npos) {
    out.path = std::string(rest.substr(slash));
    rest = rest.substr(0, slash);
  }
  std::size_t colon;
  if (rest.starts_with("[")) {  // [IPv6]:port
    const std::size_t close = rest.find(']');
    if (close == std::string_view::npos) bad("an IPv6 address without its closing ']'");
    out.host = std::string(rest.substr(1, close - 1));
    colon = close + 1 < rest.size() && rest[close + 1] == ':' ? close + 1 : std::string_view::npos;
  } else {
    colon = rest.rfind(':');
    out.host = std::string(rest.substr(0, colon));
  }
  if (out.host.empty()) bad("no host");
  if (colon == std::string_view::npos) bad("no port");
  out.port = std::string(rest.substr(colon + 1));
  if (out.port.empty() || out.port.size() > 5 ||
      out.port.find_first_not_of("0123456789") != std::string::npos ||
      std::stoi(out.port) < 1 || std::stoi(out.port) > 65535) {
    bad("the port is not a number from 1 to 65535");
  }
  return out;
}

struct WebSocketClient::Impl {
  asio::io_context io;
  websocket::stream<tcp::socket> ws{io};
  std::string where;  // "ws://host:port"

  // Runs the asynchronous operation just started until it sets `done` or `timeout` passes; then
  // closes the socket, which completes the operation as aborted, and throws.
  void Await(const bool& done, std::chrono::milliseconds timeout, const std::string& what) {
    io.restart();
    io.run_for(timeout);
    if (done) return;
    beast::error_code ignored;
    ws.next_layer().close(ignored);
    io.restart();
    io.run();
    throw ConnectionError(where + ": " + what + " took longer than " + Milliseconds(timeout));
  }
};

WebSocketClient::WebSocketClient(const WebSocketUrl& url, std::chrono::milliseconds timeout,
                                 std::size_t max_message_bytes)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.where = url.text;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  const auto left = [&] {
    return std::max(std::chrono::milliseconds(1),
                    std::chrono::duration_cast<std::chrono::milliseconds>(
                        deadline - std::chrono::steady_clock::now()));
  };
  tcp::resolver resolver(s.io);
  bool done = false;
  beast::error_code ec;
  tcp::resolver::results_type endpoints;
  resolver.async_resolve(url.host, url.port, [&](beast::error_code e, tcp::resolver::results_type r) {
    ec = e;
    endpoints = std::move(r);
    done = true;
  });
  s.Await(done, left(), "resolving " + url.host);
  if (ec) throw ConnectionError(s.where + ": cannot resolve " + url.host + ": " + ec.message());
  done = false;
  asio::async_connect(s.ws.next_layer(), endpoints, [&](beast::error_code e, const tcp::endpoint&) {
    ec = e;
    done = true;
  });
  s.Await(done, left(), "connecting");
  if (ec) {
    throw ConnectionError(s.where + ": cannot connect: " + ec.message() +
                          " (is the policy server running?)");
  }
  s.ws.next_layer().set_option(tcp::no_delay(true), ec);  // lockstep small messages: no Nagle
  s.ws.read_message_max(max_message_bytes);
  done = false;
  s.ws.async_handshake(url.host + ":" + url.port, url.path, [&](beast::error_code e) {
    ec = e;
    done = true;
  });
  s.Await(done, left(), "the WebSocket upgrade");
  if (ec) throw ConnectionError(s.where + ": the WebSocket upgrade failed: " + ec.message());
  s.ws.binary(true);
}

WebSocketClient::~WebSocketClient() {
  beast::error_code ignored;
  impl_->ws.next_layer().close(ignored);
}

void WebSocketClient::SendBinary(std::span<const std::byte> payload,
                                 std::chrono::milliseconds timeout) {
  Impl& s = *impl_;
  bool done = false;
  beast::error_code ec;
  s.ws.binary(true);
  s.ws.async_write(asio::buffer(payload.data(), payload.size()),
                   [&](beast::error_code e, std::size_t) {
                     ec = e;
                     done = true;
                   });
  s.Await(done, timeout, "sending " + std::to_string(payload.size()) + " bytes");
  if (ec) throw ConnectionError(s.where + ": sending failed: " + ec.message());
}

WebSocketMessage WebSocketClient::Receive(std::chrono::milliseconds timeout) {
  Impl& s = *impl_;
  beast::flat_buffer buffer;
  bool done = false;
  beast::error_code ec;
  s.ws.async_read(buffer, [&](beast::error_code e, std::size_t) {
    ec = e;
    done = true;
  });
  s.Await(done, timeout, "waiting for the server's message");
  if (ec == websocket::error::closed) {
    const websocket::close_reason& why = s.ws.reason();
    throw ConnectionError(s.where + ": the server closed the connection (code " +
                          std::to_string(static_cast<int>(why.code)) +
                          (why.reason.empty() ? "" : ": " + std::string(why.reason.data(), why.reason.size())) +
                          ")");
  }
  if (ec == websocket::error::message_too_big) {
    throw ConnectionError(s.where + ": the server's message is larger than the limit of " +
                          std::to_string(s.ws.read_message_max()) + " bytes");
  }
  if (ec) throw ConnectionError(s.where + ": receiving failed: " + ec.message());
  WebSocketMessage message;
  message.text = s.ws.got_text();
  message.payload = beast::buffers_to_string(buffer.data());
  return message;
}

void WebSocketClient::Close(std::chrono::milliseconds timeout) {
  Impl& s = *impl_;
  bool done = false;
  s.ws.async_close(websocket::close_code::normal, [&](beast::error_code) { done = true; });
  try {
    s.Await(done, timeout, "closing");
  } catch (const ConnectionError&) {
    // The connection ends either way.
  }
}

}  // namespace rsim::net
