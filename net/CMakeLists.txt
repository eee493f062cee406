# rsim::net — what a client of a policy server needs: a WebSocket client with a deadline on every
# operation (Boost.Beast) and openpi's msgpack-numpy messages (msgpack-cxx), bounded for bytes
# from the network; and a loopback server answering that protocol from a function, which rsim
# bench times the served path against. Depends on rsim::core only; policies use it.
#
# The codec is its own target so that the sanitizer tree's msgpack fuzzer builds it alone: the
# WebSocket sources cost most of the folder's compile time (about 170 s of CPU under ASan).
add_library(rsim_net_codec msgpack_numpy.cc)
add_library(rsim::net_codec ALIAS rsim_net_codec)
rsim_target_defaults(rsim_net_codec)
target_link_libraries(rsim_net_codec PUBLIC rsim::core PRIVATE msgpackc-cxx)

add_library(rsim_net
  loopback_server.cc
  websocket_client.cc
)
add_library(rsim::net ALIAS rsim_net)
rsim_target_defaults(rsim_net)
target_link_libraries(rsim_net PUBLIC rsim::core rsim::net_codec PRIVATE Boost::headers
                                      Threads::Threads)
