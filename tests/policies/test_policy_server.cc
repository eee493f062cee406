// A policy server for the remote-policy tests, speaking openpi's WebSocket protocol with rsim's
// own codec and the same WebSocket library (Boost.Beast). It listens on 127.0.0.1 only, prints
// "port N" on stdout once it accepts, and serves each connection on its own thread until its
// parent kills it. What it replies is chosen by --mode:
//
//   hold            actions [1, dim] float64: the connection's first observed state, as rsim's
//                   in-process `hold` policy answers (one connection per episode)
//   wrong_dim       actions [10, 7] float32 (a LIBERO-sized chunk)
//   flat            actions [dim]: no chunk axis
//   strings         actions of dtype <U4 (not numeric)
//   nan             actions [1, dim] all NaN
//   text_error      a text frame holding a traceback, then close 1011 (openpi's error path)
//   garbage         bytes that are not MessagePack
//   huge            a binary frame of --huge-mb MB
//   die_after N     hold, but after N replies of each connection the socket is dropped
//   describe        a text frame naming each observation key and its type, e.g.
//                   "observation/state float64[14]", then close: what the client sent
//
// Usage: test_policy_server --mode MODE [--count N] [--huge-mb M]

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>

#include "net/msgpack_numpy.h"

namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using rsim::net::MessageWriter;

struct Options {
  std::string mode = "hold";
  int count = 3;
  int huge_mb = 80;
};

std::span<const std::byte> Bytes(const std::string& s) {
  return {reinterpret_cast<const std::byte*>(s.data()), s.size()};
}

std::string Actions(const std::string& dtype, const std::vector<std::int64_t>& shape,
                    const std::vector<std::byte>& data) {
  MessageWriter w;
  w.BeginMap(2);
  w.Key("actions");
  w.Array(dtype, shape, data);
  w.Key("policy_timing");
  w.BeginMap(1);
  w.Key("infer_ms");
  w.Float(0.0);
  return w.Take();
}

template <typename T>
std::vector<std::byte> Raw(const std::vector<T>& values) {
  std::vector<std::byte> out(values.size() * sizeof(T));
  std::memcpy(out.data(), values.data(), out.size());
  return out;
}

// The reply to one observation under `options`, or "" to drop the connection.
std::string Reply(const Options& options, const rsim::net::Value& observation,
                  std::vector<double>& first_state, int replies) {
  const rsim::net::Value* state = observation.Find("state");
  if (state == nullptr || state->kind != rsim::net::Value::Kind::kNdArray) {
    throw std::runtime_error("the observation has no ndarray 'state'");
  }
  if (first_state.empty()) first_state = state->array.ToDoubles();
  const auto dim = static_cast<std::int64_t>(first_state.size());
  const std::string& mode = options.mode;
  if (mode == "hold" || (mode == "die_after" && replies < options.count)) {
    return Actions("<f8", {1, dim}, Raw(first_state));
  }
  if (mode == "die_after") return "";
  if (mode == "wrong_dim") return Actions("<f4", {10, 7}, Raw(std::vector<float>(70, 0.0f)));
  if (mode == "flat") return Actions("<f8", {dim}, Raw(first_state));
  if (mode == "nan") {
    return Actions(
        "<f8", {1, dim},
        Raw(std::vector<double>(first_state.size(), std::numeric_limits<double>::quiet_NaN())));
  }
  if (mode == "strings") {
    // NumPy's <U4 (4 UCS-4 code points per element) as msgpack-numpy writes it. rsim's writer
    // refuses that dtype, so this writes a uint8 array and renames its dtype in the bytes (both
    // names are 3-character str values).
    MessageWriter w;
    w.BeginMap(1);
    w.Key("actions");
    w.Array("|u1", std::vector<std::int64_t>{16}, std::vector<std::byte>(16));
    std::string message = w.Take();
    const std::string from = "|u1", to = "<U4";
    message.replace(message.find(from), from.size(), to);
    // 16 bytes of data for 16 <U4 elements (64 bytes): rsim must refuse the dtype, not the size.
    return message;
  }
  if (mode == "garbage") return std::string("\xc1\xc1\xc1 not msgpack", 16);
  throw std::runtime_error("unknown --mode " + mode);
}

void Serve(tcp::socket socket, Options options) {
  try {
    websocket::stream<tcp::socket> ws(std::move(socket));
    ws.read_message_max(std::size_t{256} << 20);
    ws.accept();
    ws.binary(true);
    MessageWriter metadata;
    metadata.BeginMap(0);
    ws.write(asio::buffer(metadata.Take()));
    std::vector<double> first_state;
    for (int replies = 0;; ++replies) {
      beast::flat_buffer buffer;
      ws.read(buffer);
      const std::string request = beast::buffers_to_string(buffer.data());
      if (options.mode == "describe") {
        std::string keys;
        for (const auto& entry : rsim::net::Decode(Bytes(request)).entries) {
          keys += (keys.empty() ? "" : "; ") + entry.key + " " +
                  (entry.value.kind == rsim::net::Value::Kind::kNdArray
                       ? entry.value.array.Describe()
                       : std::string(entry.value.KindName()));
        }
        ws.text(true);
        ws.write(asio::buffer("KeyError: the test server got " + keys));
        ws.close(websocket::close_reason(websocket::close_code::internal_error));
        return;
      }
      if (options.mode == "text_error") {
        ws.text(true);
        ws.write(
            asio::buffer(std::string("Traceback (most recent call last):\n  File \"serve\"\n"
                                     "ValueError: the test server refuses")));
        ws.close(websocket::close_reason(websocket::close_code::internal_error));
        return;
      }
      if (options.mode == "huge") {
        ws.write(asio::buffer(std::string(static_cast<std::size_t>(options.huge_mb) << 20, 'x')));
        continue;
      }
      const std::string reply =
          Reply(options, rsim::net::Decode(Bytes(request)), first_state, replies);
      if (reply.empty()) return;  // drops the TCP connection without a close frame
      ws.write(asio::buffer(reply));
    }
  } catch (const std::exception&) {
    // The client went away (each episode closes its connection): serve the next one.
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--mode") options.mode = argv[i + 1];
    if (flag == "--count") options.count = std::atoi(argv[i + 1]);
    if (flag == "--huge-mb") options.huge_mb = std::atoi(argv[i + 1]);
  }
  asio::io_context io;
  tcp::acceptor acceptor(io, tcp::endpoint(asio::ip::make_address("127.0.0.1"), 0));
  std::printf("port %d\n", acceptor.local_endpoint().port());
  std::fflush(stdout);
  while (true) {
    tcp::socket socket(io);
    acceptor.accept(socket);
    std::thread(Serve, std::move(socket), options).detach();
  }
}
