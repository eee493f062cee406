#pragma once

// A policy server on 127.0.0.1 that answers openpi's protocol from a function, in this process:
// what `rsim bench` times the served path against, so the measurement needs no Python and no
// second process. It sends the metadata frame ({}) after the upgrade, then answers each binary
// message with handler(message). One connection at a time, on its own thread.

#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <thread>

namespace rsim::net {

class LoopbackPolicyServer {
 public:
  // The reply (a binary message) to one request. An exception ends that connection.
  using Handler = std::function<std::string(std::span<const std::byte> request)>;

  // Listens on an ephemeral port of 127.0.0.1 and starts serving. Throws ConnectionError when
  // it cannot listen.
  explicit LoopbackPolicyServer(Handler handler);
  // Stops accepting and joins the thread; a connection still open is served until its client
  // closes it, so close clients first.
  ~LoopbackPolicyServer();
  LoopbackPolicyServer(const LoopbackPolicyServer&) = delete;
  LoopbackPolicyServer& operator=(const LoopbackPolicyServer&) = delete;

  int port() const { return port_; }
  std::string url() const { return "ws://127.0.0.1:" + std::to_string(port_); }

 private:
  struct Impl;
  void Serve();

  Handler handler_;
  std::unique_ptr<Impl> impl_;
  int port_ = 0;
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

}  // namespace rsim::net
