#include "net/loopback_server.h"

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>

#include "net/msgpack_numpy.h"
#include "net/websocket_client.h"

namespace rsim::net {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

struct LoopbackPolicyServer::Impl {
  asio::io_context io;
  tcp::acceptor acceptor{io};
};

LoopbackPolicyServer::LoopbackPolicyServer(Handler handler)
    : handler_(std::move(handler)), impl_(std::make_unique<Impl>()) {
  try {
    const tcp::endpoint loopback(asio::ip::make_address("127.0.0.1"), 0);
    impl_->acceptor.open(loopback.protocol());
    impl_->acceptor.bind(loopback);
    impl_->acceptor.listen();
    port_ = impl_->acceptor.local_endpoint().port();
  } catch (const boost::system::system_error& e) {
    throw ConnectionError(std::string("cannot listen on 127.0.0.1: ") + e.what());
  }
  thread_ = std::thread([this] { Serve(); });
}

LoopbackPolicyServer::~LoopbackPolicyServer() {
  stopping_ = true;
  // Wakes the blocking accept: a connection that Serve() sees after `stopping_` and drops.
  try {
    asio::io_context io;
    tcp::socket wake(io);
    wake.connect(impl_->acceptor.local_endpoint());
  } catch (const boost::system::system_error&) {
    // Nothing listens any more: the thread is already on its way out.
  }
  thread_.join();
}

void LoopbackPolicyServer::Serve() {
  MessageWriter metadata;
  metadata.BeginMap(0);
  const std::string metadata_frame = metadata.Take();
  while (!stopping_) {
    tcp::socket socket(impl_->io);
    boost::system::error_code ec;
    impl_->acceptor.accept(socket, ec);
    if (ec || stopping_) break;
    try {
      websocket::stream<tcp::socket> ws(std::move(socket));
      ws.accept();
      ws.binary(true);
      ws.write(asio::buffer(metadata_frame));
      beast::flat_buffer buffer;
      while (true) {
        buffer.clear();
        ws.read(buffer);
        const auto* data = static_cast<const std::byte*>(buffer.data().data());
        ws.write(asio::buffer(handler_({data, buffer.size()})));
      }
    } catch (const std::exception&) {
      // The client closed (each episode closes its connection) or the handler refused: next.
    }
  }
}

}  // namespace rsim::net
