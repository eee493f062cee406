// rsim's msgpack-numpy codec (net/msgpack_numpy.h) against bytes openpi-client's own codec wrote
// (tests/testdata/openpi, made by scripts/openpi/make_fixtures.py), and against the malformed
// and oversized messages a network can deliver: each is refused with where and what, without an
// allocation sized by the message's own claims.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <span>
#include <string>
#include <vector>

#include "net/msgpack_numpy.h"

namespace rsim::net {
namespace {

using ::testing::HasSubstr;

std::vector<std::byte> Fixture(const std::string& name) {
  const std::filesystem::path file =
      std::filesystem::path(RSIM_SOURCE_DIR) / "tests/testdata/openpi" / (name + ".msgpack");
  std::ifstream in(file, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_FALSE(bytes.empty()) << file;
  std::vector<std::byte> out(bytes.size());
  std::memcpy(out.data(), bytes.data(), bytes.size());
  return out;
}

std::vector<std::byte> Bytes(std::initializer_list<int> values) {
  std::vector<std::byte> out;
  for (int v : values) out.push_back(static_cast<std::byte>(v));
  return out;
}

std::string DecodeError(const std::vector<std::byte>& bytes, const DecodeLimits& limits = {}) {
  try {
    Decode(bytes, limits);
  } catch (const net::DecodeError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a DecodeError";
  return "";
}

TEST(MsgpackNumpyTest, DecodesAnOpenpiReplyAsItsServerWroteIt) {
  const Value reply = Decode(Fixture("aloha_reply"));
  ASSERT_EQ(reply.kind, Value::Kind::kMap);
  const Value* actions = reply.Find("actions");
  ASSERT_NE(actions, nullptr);
  ASSERT_EQ(actions->kind, Value::Kind::kNdArray);
  EXPECT_EQ(actions->array.Describe(), "float32[50, 14]");
  const std::vector<double> values = actions->array.ToDoubles();
  ASSERT_EQ(values.size(), 700u);
  for (int i = 0; i < 700; ++i) {  // NumPy's float32 arithmetic, step by step
    ASSERT_EQ(values[static_cast<std::size_t>(i)], static_cast<float>(i) / 7.0f - 3.0f) << i;
  }
  const Value* timing = reply.Find("policy_timing");
  ASSERT_NE(timing, nullptr);
  EXPECT_EQ(timing->Find("infer_ms")->number, 12.5);
  EXPECT_EQ(reply.Find("server_timing")->Find("prev_total_ms")->number, 20.25);
}

TEST(MsgpackNumpyTest, DecodesMetadataScalarsBoolsAndNestedMaps) {
  EXPECT_EQ(Decode(Fixture("metadata_empty")).kind, Value::Kind::kMap);
  EXPECT_TRUE(Decode(Fixture("metadata_empty")).entries.empty());
  const Value pose = Decode(Fixture("metadata_reset_pose"));
  EXPECT_THAT(pose.Find("reset_pose")->array.ToDoubles(),
              ::testing::ElementsAre(0.0, -0.96, 1.16, 0.0, -0.3, 0.0));
  const Value scalars = Decode(Fixture("scalars"));
  EXPECT_EQ(scalars.Find("count")->kind, Value::Kind::kInt);
  EXPECT_EQ(scalars.Find("count")->integer, 7);
  EXPECT_EQ(scalars.Find("gain")->number, 0.25);
  EXPECT_TRUE(scalars.Find("flag")->boolean);
  EXPECT_EQ(scalars.Find("mask")->array.Describe(), "bool[3]");
  EXPECT_THAT(scalars.Find("mask")->array.ToDoubles(), ::testing::ElementsAre(1.0, 0.0, 1.0));
  const Value obs = Decode(Fixture("aloha_observation"));
  EXPECT_EQ(obs.Find("images")->Find("cam_high")->array.Describe(), "uint8[3, 4, 5]");
  EXPECT_EQ(obs.Find("prompt")->text, "transfer the cube");
  const std::vector<double> f64 =
      Decode(Fixture("libero_reply_f64")).Find("actions")->array.ToDoubles();
  ASSERT_EQ(f64.size(), 70u);
  EXPECT_EQ(f64.front(), -1.0);
  EXPECT_EQ(f64.back(), 1.0);
}

TEST(MsgpackNumpyTest, NonNumericArraysAndStrKeyedLookalikesAreNotActions) {
  const Value strings = Decode(Fixture("strings_array"));
  EXPECT_EQ(strings.Find("actions")->kind, Value::Kind::kNdArray);
  EXPECT_FALSE(strings.Find("actions")->array.numeric());
  EXPECT_EQ(strings.Find("actions")->array.Describe(), "<U2[2]");
  // openpi's decoder matches the *bin* key __ndarray__; with str keys the map stays a map.
  const Value lookalike = Decode(Fixture("str_key_ndarray"));
  EXPECT_EQ(lookalike.Find("actions")->kind, Value::Kind::kMap);
  EXPECT_NE(lookalike.Find("actions")->Find("__ndarray__"), nullptr);
}

// What rsim sends is what openpi-client sends for the same observation, byte for byte.
TEST(MsgpackNumpyTest, EncodesAnObservationAsOpenpiClientDoes) {
  std::vector<double> state(14);
  for (int i = 0; i < 14; ++i) state[static_cast<std::size_t>(i)] = 0.5 * i;
  std::vector<std::byte> image(60);
  for (int i = 0; i < 60; ++i) image[static_cast<std::size_t>(i)] = static_cast<std::byte>(i);
  MessageWriter w;
  w.BeginMap(3);
  w.Key("state");
  const std::int64_t state_shape[] = {14};
  w.Array("<f8", state_shape, std::as_bytes(std::span<const double>(state)));
  w.Key("images");
  w.BeginMap(1);
  w.Key("cam_high");
  const std::int64_t image_shape[] = {3, 4, 5};
  w.Array("|u1", image_shape, image);
  w.Key("prompt");
  w.String("transfer the cube");
  const std::string ours = w.Take();
  const std::vector<std::byte> theirs = Fixture("aloha_observation");
  ASSERT_EQ(ours.size(), theirs.size());
  EXPECT_EQ(std::memcmp(ours.data(), theirs.data(), ours.size()), 0);
}

TEST(MsgpackNumpyTest, MalformedBytesAreRefusedWithWhereAndWhat) {
  std::vector<std::byte> reply = Fixture("aloha_reply");
  EXPECT_THAT(DecodeError({reply.begin(), reply.begin() + 100}),
              HasSubstr("truncated MessagePack (100 bytes end inside a value)"));
  std::vector<std::byte> trailing = reply;
  trailing.push_back(std::byte{0xc0});
  EXPECT_EQ(DecodeError(trailing),
            "message: 1 bytes after the first value; expected exactly one value");
  // shape [50, 14] -> [51, 14]: the data no longer fills it, found before any copy.
  std::vector<std::byte> reshaped = reply;
  const std::vector<std::byte> shape = Bytes({0x92, 0x32, 0x0e});
  const auto at = std::search(reshaped.begin(), reshaped.end(), shape.begin(), shape.end());
  ASSERT_NE(at, reshaped.end());
  at[1] = std::byte{0x33};
  EXPECT_EQ(DecodeError(reshaped),
            "actions: dtype <f4 and shape float32[51, 14] need 2856 bytes; 'data' holds 2800");
  EXPECT_EQ(DecodeError(Bytes({0x81, 0x01, 0x02})), "message: a map key that is not a string");
  EXPECT_EQ(DecodeError(Bytes({0x82, 0xa1, 'a', 0x01, 0xa1, 'a', 0x02})),
            "message: the key 'a' twice");
  EXPECT_THAT(DecodeError(Bytes({0xc1})), HasSubstr("malformed MessagePack"));
  EXPECT_THAT(DecodeError(Bytes({0xd4, 0x01, 0x00})), HasSubstr("message: "));  // ext
}

TEST(MsgpackNumpyTest, SizesAreBoundedBeforeAnythingIsAllocated) {
  // An array header claiming 2^32 - 1 elements in 5 bytes.
  EXPECT_THAT(DecodeError(Bytes({0xdd, 0xff, 0xff, 0xff, 0xff})), HasSubstr("over a size limit"));
  // A bin header claiming 4 GiB: the parser waits for bytes that are not there, sizing nothing.
  EXPECT_THAT(DecodeError(Bytes({0xc6, 0xff, 0xff, 0xff, 0xff})), HasSubstr("truncated"));
  // Nesting past the depth limit.
  std::vector<std::byte> deep(20, std::byte{0x91});
  deep.push_back(std::byte{0xc0});
  EXPECT_THAT(DecodeError(deep), HasSubstr("over a size limit"));
  DecodeLimits small;
  small.max_bytes = 1000;
  EXPECT_THAT(DecodeError(Fixture("aloha_reply"), small), HasSubstr("over a size limit"));
}

}  // namespace
}  // namespace rsim::net
