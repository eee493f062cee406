#include "net/loopback_server.h"

#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "net/msgpack_numpy.h"
#include "net/websocket_client.h"

namespace rsim::net {
namespace {

using std::chrono::milliseconds;

std::span<const std::byte> Bytes(const std::string& s) {
  return {reinterpret_cast<const std::byte*>(s.data()), s.size()};
}

// The protocol as a client sees it: an empty metadata map first, then one reply per request;
// connections are served one after another, and the destructor returns once clients closed.
TEST(LoopbackPolicyServerTest, AnswersEachRequestAfterTheMetadataFrame) {
  int requests = 0;
  LoopbackPolicyServer server([&](std::span<const std::byte> request) {
    ++requests;
    return std::string(reinterpret_cast<const char*>(request.data()), request.size()) + "!";
  });
  ASSERT_GT(server.port(), 0);
  EXPECT_EQ(server.url(), "ws://127.0.0.1:" + std::to_string(server.port()));
  for (int connection = 0; connection < 2; ++connection) {
    WebSocketClient client(ParseWebSocketUrl(server.url()), milliseconds(5000), 1 << 20);
    const WebSocketMessage metadata = client.Receive(milliseconds(5000));
    EXPECT_FALSE(metadata.text);
    const Value map = Decode(Bytes(metadata.payload));
    EXPECT_EQ(map.kind, Value::Kind::kMap);
    EXPECT_TRUE(map.entries.empty());
    client.SendBinary(Bytes("ping"), milliseconds(5000));
    EXPECT_EQ(client.Receive(milliseconds(5000)).payload, "ping!");
    client.Close(milliseconds(500));
  }
  EXPECT_EQ(requests, 2);
}

// A handler that throws ends that connection only; the next one is served.
TEST(LoopbackPolicyServerTest, AHandlerThatThrowsEndsOnlyItsConnection) {
  LoopbackPolicyServer server([](std::span<const std::byte> request) -> std::string {
    if (request.size() == 3) throw std::runtime_error("refused");
    return "ok";
  });
  {
    WebSocketClient client(ParseWebSocketUrl(server.url()), milliseconds(5000), 1 << 20);
    client.Receive(milliseconds(5000));
    client.SendBinary(Bytes("bad"), milliseconds(5000));
    EXPECT_THROW(client.Receive(milliseconds(5000)), ConnectionError);
  }
  WebSocketClient client(ParseWebSocketUrl(server.url()), milliseconds(5000), 1 << 20);
  client.Receive(milliseconds(5000));
  client.SendBinary(Bytes("good"), milliseconds(5000));
  EXPECT_EQ(client.Receive(milliseconds(5000)).payload, "ok");
  client.Close(milliseconds(500));
}

}  // namespace
}  // namespace rsim::net
