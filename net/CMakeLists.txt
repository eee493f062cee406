# rsim::net — what a client of a policy server needs: a WebSocket client with a deadline on every
# operation (Boost.Beast) and openpi's msgpack-numpy messages (msgpack-cxx), bounded for bytes
# from the network; and a loopback server answering that protocol from a function, which rsim
# bench times the served path against. Depends on rsim::core only; policies use it.
add_library(rsim_net
  loopback_server.cc
  msgpack_numpy.cc
  websocket_client.cc
)
add_library(rsim::net ALIAS rsim_net)
rsim_target_defaults(rsim_net)
target_link_libraries(rsim_net PUBLIC rsim::core PRIVATE Boost::headers msgpackc-cxx
                                      Threads::Threads)
