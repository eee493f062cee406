#pragma once

// MessagePack messages with NumPy arrays, as openpi's policy servers write and read them
// (openpi-client's msgpack_numpy): an array is a map whose keys are MessagePack *bin* strings,
// {__ndarray__: true, data: raw C-order bytes, dtype: NumPy dtype.str such as "<f4", shape: [..]};
// a NumPy scalar is {__npgeneric__: true, data: its value as a MessagePack scalar, dtype}, which
// decodes as that scalar. Ordinary keys are str.
//
// Decoding runs on bytes from the network, so every size is bounded (DecodeLimits) before memory
// is reserved for it, a numeric array's shape is checked against its data before any copy, and
// trailing bytes are an error. An array of a dtype rsim does not take decodes as non-numeric. The codec is msgpack-cxx (Debian libmsgpack-cxx-dev):
// nlohmann-json's MessagePack reader refuses the bin keys openpi's arrays use.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"

namespace rsim::net {

// A message that is not what the protocol allows: `what` says where ("actions: ...").
class DecodeError : public Error {
 public:
  using Error::Error;
};

struct DecodeLimits {
  std::size_t max_depth = 8;          // maps and arrays nested in each other
  std::size_t max_entries = 4096;     // elements of one map or array
  std::size_t max_bytes = 64u << 20;  // one str, bin or array payload
};

// A NumPy array: dtype.str, shape, C-order bytes.
struct NdArray {
  std::string dtype;  // "|u1", "<f4", "<f8", "|b1", "<i8", ...
  std::vector<std::int64_t> shape;
  std::vector<std::byte> data;

  // Bytes per element of `dtype`, or 0 for a dtype rsim does not take (object, void, complex,
  // big-endian, datetime, strings).
  static std::size_t ItemSize(std::string_view dtype);
  // True for the bool, integer and float dtypes ItemSize knows.
  bool numeric() const { return ItemSize(dtype) > 0; }
  std::int64_t elements() const;
  // Every element as a double. Requires numeric().
  std::vector<double> ToDoubles() const;
  // "float32[50, 14]" (NumPy's name for the dtype, then the shape).
  std::string Describe() const;
};

// A decoded value: what a server's reply or metadata frame holds.
struct Value {
  enum class Kind { kNil, kBool, kInt, kFloat, kString, kBinary, kArray, kMap, kNdArray };
  Kind kind = Kind::kNil;
  bool boolean = false;
  std::int64_t integer = 0;  // kInt (an unsigned value above INT64_MAX is refused)
  double number = 0;         // kFloat
  std::string text;          // kString, kBinary
  std::vector<Value> items;  // kArray
  struct Entry;               // a key and its value (below: Value is complete there)
  std::vector<Entry> entries;  // kMap, in message order
  NdArray array;               // kNdArray

  // The entry `key` of a map, or null (also for a value that is not a map).
  const Value* Find(std::string_view key) const;
  // "map", "ndarray", "str", ...: for messages.
  std::string_view KindName() const;
};

struct Value::Entry {
  std::string key;
  Value value;
};

// Decodes one message that must fill `bytes` exactly. Throws DecodeError naming the problem and
// where it is (the path of keys).
Value Decode(std::span<const std::byte> bytes, const DecodeLimits& limits = {});

// Writes a message as openpi's client does: maps of str keys, arrays in msgpack-numpy form.
class MessageWriter {
 public:
  MessageWriter();
  ~MessageWriter();
  MessageWriter(const MessageWriter&) = delete;
  MessageWriter& operator=(const MessageWriter&) = delete;

  void BeginMap(std::size_t entries);  // then `entries` pairs of Key() and a value
  void Key(std::string_view key);
  void String(std::string_view text);
  void Bool(bool value);
  void Int(std::int64_t value);
  void Float(double value);
  // An array of `dtype` (NdArray::ItemSize must know it) and `shape` over `data`, C order.
  // Throws rsim::Error if the data's size does not match.
  void Array(std::string_view dtype, std::span<const std::int64_t> shape,
             std::span<const std::byte> data);

  // The message so far, and an empty writer.
  std::string Take();

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace rsim::net
