#include "net/msgpack_numpy.h"

#include <cmath>
#include <cstring>
#include <limits>

#include <msgpack.hpp>

namespace rsim::net {
namespace {

struct DTypeInfo {
  std::string_view str;   // NumPy dtype.str
  std::string_view name;  // NumPy dtype.name
  std::size_t size;
};

// The dtypes a policy's observations and actions use. Single-byte types carry "|"; wider ones
// must be little-endian ("<"), as every machine openpi runs on writes them.
constexpr DTypeInfo kDTypes[] = {
    {"|b1", "bool", 1},     {"|u1", "uint8", 1},    {"|i1", "int8", 1},
    {"<i2", "int16", 2},    {"<u2", "uint16", 2},   {"<i4", "int32", 4},
    {"<u4", "uint32", 4},   {"<i8", "int64", 8},    {"<u8", "uint64", 8},
    {"<f2", "float16", 2},  {"<f4", "float32", 4},  {"<f8", "float64", 8},
};

const DTypeInfo* FindDType(std::string_view dtype) {
  for (const DTypeInfo& d : kDTypes) {
    if (d.str == dtype) return &d;
  }
  return nullptr;
}

template <typename T>
double Load(const std::byte* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return static_cast<double>(v);
}

// IEEE half to double: NumPy's float16.
double HalfToDouble(const std::byte* p) {
  std::uint16_t h;
  std::memcpy(&h, p, 2);
  const int sign = (h >> 15) & 1, exponent = (h >> 10) & 0x1f, mantissa = h & 0x3ff;
  double v;
  if (exponent == 0) {
    v = std::ldexp(mantissa, -24);
  } else if (exponent == 31) {
    v = mantissa == 0 ? std::numeric_limits<double>::infinity()
                      : std::numeric_limits<double>::quiet_NaN();
  } else {
    v = std::ldexp(mantissa + 1024, exponent - 25);
  }
  return sign ? -v : v;
}

class Decoder {
 public:
  explicit Decoder(const DecodeLimits& limits) : limits_(limits) {}

  Value Convert(const msgpack::object& o, const std::string& path, std::size_t depth) {
    if (depth > limits_.max_depth) Fail(path, "nested deeper than " + Count(limits_.max_depth));
    Value v;
    switch (o.type) {
      case msgpack::type::NIL:
        return v;
      case msgpack::type::BOOLEAN:
        v.kind = Value::Kind::kBool;
        v.boolean = o.via.boolean;
        return v;
      case msgpack::type::POSITIVE_INTEGER:
        if (o.via.u64 > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
          Fail(path, "an integer above 2^63 - 1");
        }
        v.kind = Value::Kind::kInt;
        v.integer = static_cast<std::int64_t>(o.via.u64);
        return v;
      case msgpack::type::NEGATIVE_INTEGER:
        v.kind = Value::Kind::kInt;
        v.integer = o.via.i64;
        return v;
      case msgpack::type::FLOAT32:
      case msgpack::type::FLOAT64:
        v.kind = Value::Kind::kFloat;
        v.number = o.via.f64;
        return v;
      case msgpack::type::STR:
        v.kind = Value::Kind::kString;
        v.text.assign(o.via.str.ptr, o.via.str.size);
        return v;
      case msgpack::type::BIN:
        v.kind = Value::Kind::kBinary;
        v.text.assign(o.via.bin.ptr, o.via.bin.size);
        return v;
      case msgpack::type::ARRAY:
        v.kind = Value::Kind::kArray;
        v.items.reserve(o.via.array.size);  // bounded by unpack_limit's array count
        for (std::uint32_t i = 0; i < o.via.array.size; ++i) {
          v.items.push_back(Convert(o.via.array.ptr[i], path + "[" + std::to_string(i) + "]",
                                    depth + 1));
        }
        return v;
      case msgpack::type::MAP:
        return ConvertMap(o.via.map, path, depth);
      case msgpack::type::EXT:
        Fail(path, "a MessagePack ext value (type " + std::to_string(o.via.ext.type()) + ")");
    }
    Fail(path, "an unknown MessagePack type");
  }

 private:
  [[noreturn]] static void Fail(const std::string& path, const std::string& what) {
    throw DecodeError((path.empty() ? std::string("message") : path) + ": " + what);
  }
  static std::string Count(std::size_t n) { return std::to_string(n); }

  // A map's key: str, or bin (how msgpack-numpy writes its array keys).
  static bool KeyOf(const msgpack::object& key, std::string& text, bool& binary) {
    if (key.type == msgpack::type::STR) {
      text.assign(key.via.str.ptr, key.via.str.size);
      binary = false;
      return true;
    }
    if (key.type == msgpack::type::BIN) {
      text.assign(key.via.bin.ptr, key.via.bin.size);
      binary = true;
      return true;
    }
    return false;
  }

  Value ConvertMap(const msgpack::object_map& map, const std::string& path, std::size_t depth) {
    // msgpack-numpy marks arrays with the bin key __ndarray__ (a str key of that name is an
    // ordinary entry, as openpi-client's decoder treats it).
    for (std::uint32_t i = 0; i < map.size; ++i) {
      std::string key;
      bool binary = false;
      if (!KeyOf(map.ptr[i].key, key, binary) || !binary) continue;
      if (key == "__ndarray__") return ConvertArray(map, path);
      if (key == "__npgeneric__") return ConvertScalar(map, path, depth);
    }
    Value v;
    v.kind = Value::Kind::kMap;
    v.entries.reserve(map.size);
    for (std::uint32_t i = 0; i < map.size; ++i) {
      std::string key;
      bool binary = false;
      if (!KeyOf(map.ptr[i].key, key, binary)) Fail(path, "a map key that is not a string");
      for (const auto& [seen, unused] : v.entries) {
        if (seen == key) Fail(path, "the key '" + key + "' twice");
      }
      const std::string child = path.empty() ? key : path + "." + key;
      v.entries.push_back({key, Convert(map.ptr[i].val, child, depth + 1)});
    }
    return v;
  }

  // A NumPy scalar: msgpack-numpy writes its value as a plain MessagePack scalar (obj.item()).
  Value ConvertScalar(const msgpack::object_map& map, const std::string& path, std::size_t depth) {
    for (std::uint32_t i = 0; i < map.size; ++i) {
      std::string key;
      bool binary = false;
      if (!KeyOf(map.ptr[i].key, key, binary) || key != "data") continue;
      Value v = Convert(map.ptr[i].val, path, depth + 1);
      if (v.kind != Value::Kind::kBool && v.kind != Value::Kind::kInt &&
          v.kind != Value::Kind::kFloat) {
        Fail(path, "a NumPy scalar whose data is a " + std::string(v.KindName()));
      }
      return v;
    }
    Fail(path.empty() ? "npgeneric" : path, "a NumPy scalar without 'data'");
  }

  Value ConvertArray(const msgpack::object_map& map, const std::string& path) {
    const msgpack::object* data = nullptr;
    const msgpack::object* dtype = nullptr;
    const msgpack::object* shape = nullptr;
    for (std::uint32_t i = 0; i < map.size; ++i) {
      std::string key;
      bool binary = false;
      if (!KeyOf(map.ptr[i].key, key, binary)) continue;
      if (key == "data") data = &map.ptr[i].val;
      if (key == "dtype") dtype = &map.ptr[i].val;
      if (key == "shape") shape = &map.ptr[i].val;
    }
    const std::string where = path.empty() ? "ndarray" : path;
    if (dtype == nullptr || dtype->type != msgpack::type::STR) {
      Fail(where, "an ndarray without a str 'dtype'");
    }
    Value v;
    v.kind = Value::Kind::kNdArray;
    NdArray& a = v.array;
    a.dtype.assign(dtype->via.str.ptr, dtype->via.str.size);
    // A dtype rsim does not compute with (strings, objects, big-endian) still decodes, as a
    // non-numeric array: whether it is acceptable is the caller's question (a reply's actions
    // must be numeric, and the error then names the dtype).
    const std::size_t item = NdArray::ItemSize(a.dtype);
    if (a.dtype.size() > 16) Fail(where, "a dtype name over 16 characters");
    if (shape == nullptr || shape->type != msgpack::type::ARRAY) {
      Fail(where, "an ndarray without a 'shape' array");
    }
    if (shape->via.array.size > 8) Fail(where, "an ndarray of rank above 8");
    for (std::uint32_t i = 0; i < shape->via.array.size; ++i) {
      const msgpack::object& d = shape->via.array.ptr[i];
      if (d.type != msgpack::type::POSITIVE_INTEGER || d.via.u64 > limits_.max_bytes) {
        Fail(where, "shape entry " + std::to_string(i) + " is not a size up to " +
                        std::to_string(limits_.max_bytes));
      }
      a.shape.push_back(static_cast<std::int64_t>(d.via.u64));
    }
    if (data == nullptr || (data->type != msgpack::type::BIN && data->type != msgpack::type::STR)) {
      Fail(where, "an ndarray without 'data' bytes");
    }
    const std::size_t size =
        data->type == msgpack::type::BIN ? data->via.bin.size : data->via.str.size;
    // The element count, with overflow checks, before any copy.
    std::size_t elements = 1;
    for (std::int64_t d : a.shape) {
      const auto n = static_cast<std::size_t>(d);
      if (n != 0 && elements > limits_.max_bytes / n) Fail(where, "a shape too large");
      elements *= n;
    }
    if (item > 0 && (elements > limits_.max_bytes / item || elements * item != size)) {
      Fail(where, "dtype " + a.dtype + " and shape " + a.Describe() + " need " +
                      std::to_string(elements * item) + " bytes; 'data' holds " +
                      std::to_string(size));
    }
    const char* bytes = data->type == msgpack::type::BIN ? data->via.bin.ptr : data->via.str.ptr;
    a.data.resize(size);
    if (size > 0) std::memcpy(a.data.data(), bytes, size);
    return v;
  }

  DecodeLimits limits_;
};

}  // namespace

std::size_t NdArray::ItemSize(std::string_view dtype) {
  const DTypeInfo* d = FindDType(dtype);
  return d == nullptr ? 0 : d->size;
}

std::int64_t NdArray::elements() const {
  std::int64_t n = 1;
  for (std::int64_t d : shape) n *= d;
  return n;
}

std::vector<double> NdArray::ToDoubles() const {
  const std::size_t item = ItemSize(dtype);
  if (item == 0) throw Error("ndarray of dtype '" + dtype + "' is not numeric");
  std::vector<double> out(data.size() / item);
  const std::byte* p = data.data();
  for (std::size_t i = 0; i < out.size(); ++i, p += item) {
    const char kind = dtype[1];
    if (kind == 'f') {
      out[i] = item == 2 ? HalfToDouble(p) : item == 4 ? Load<float>(p) : Load<double>(p);
    } else if (kind == 'b') {
      out[i] = static_cast<double>(std::to_integer<int>(*p) != 0);
    } else if (kind == 'u') {
      out[i] = item == 1   ? Load<std::uint8_t>(p)
               : item == 2 ? Load<std::uint16_t>(p)
               : item == 4 ? Load<std::uint32_t>(p)
                           : Load<std::uint64_t>(p);
    } else {
      out[i] = item == 1   ? Load<std::int8_t>(p)
               : item == 2 ? Load<std::int16_t>(p)
               : item == 4 ? Load<std::int32_t>(p)
                           : Load<std::int64_t>(p);
    }
  }
  return out;
}

std::string NdArray::Describe() const {
  const DTypeInfo* d = FindDType(dtype);
  std::string text = d == nullptr ? dtype : std::string(d->name);
  text += "[";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    text += (i > 0 ? ", " : "") + std::to_string(shape[i]);
  }
  return text + "]";
}

const Value* Value::Find(std::string_view key) const {
  if (kind != Kind::kMap) return nullptr;
  for (const auto& [k, v] : entries) {
    if (k == key) return &v;
  }
  return nullptr;
}

std::string_view Value::KindName() const {
  constexpr std::string_view kNames[] = {"nil",  "bool",  "int", "float",  "str",
                                         "bin",  "array", "map", "ndarray"};
  return kNames[static_cast<int>(kind)];
}

Value Decode(std::span<const std::byte> bytes, const DecodeLimits& limits) {
  const auto* data = reinterpret_cast<const char*>(bytes.data());
  msgpack::object_handle handle;
  std::size_t offset = 0;
  const msgpack::unpack_limit limit(limits.max_entries, limits.max_entries, limits.max_bytes,
                                    limits.max_bytes, 0, limits.max_depth + 1);
  try {
    msgpack::unpack(handle, data, bytes.size(), offset, nullptr, nullptr, limit);
  } catch (const msgpack::insufficient_bytes&) {
    throw DecodeError("message: truncated MessagePack (" + std::to_string(bytes.size()) +
                      " bytes end inside a value)");
  } catch (const msgpack::size_overflow& e) {
    throw DecodeError(std::string("message: over a size limit (") + e.what() + "; limits: " +
                      std::to_string(limits.max_entries) + " entries, " +
                      std::to_string(limits.max_bytes) + " bytes, depth " +
                      std::to_string(limits.max_depth) + ")");
  } catch (const msgpack::unpack_error& e) {
    throw DecodeError(std::string("message: malformed MessagePack (") + e.what() + ")");
  }
  if (offset != bytes.size()) {
    throw DecodeError("message: " + std::to_string(bytes.size() - offset) +
                      " bytes after the first value; expected exactly one value");
  }
  return Decoder(limits).Convert(handle.get(), "", 0);
}

struct MessageWriter::Impl {
  msgpack::sbuffer buffer;
  msgpack::packer<msgpack::sbuffer> packer{&buffer};
};

MessageWriter::MessageWriter() : impl_(new Impl) {}
MessageWriter::~MessageWriter() { delete impl_; }

void MessageWriter::BeginMap(std::size_t entries) {
  impl_->packer.pack_map(static_cast<std::uint32_t>(entries));
}

void MessageWriter::Key(std::string_view key) { String(key); }

void MessageWriter::String(std::string_view text) {
  impl_->packer.pack_str(static_cast<std::uint32_t>(text.size()));
  impl_->packer.pack_str_body(text.data(), static_cast<std::uint32_t>(text.size()));
}

void MessageWriter::Bool(bool value) {
  if (value) {
    impl_->packer.pack_true();
  } else {
    impl_->packer.pack_false();
  }
}

void MessageWriter::Int(std::int64_t value) { impl_->packer.pack_int64(value); }

void MessageWriter::Float(double value) { impl_->packer.pack_double(value); }

void MessageWriter::Array(std::string_view dtype, std::span<const std::int64_t> shape,
                          std::span<const std::byte> data) {
  const std::size_t item = NdArray::ItemSize(dtype);
  std::size_t elements = 1;
  for (std::int64_t d : shape) elements *= static_cast<std::size_t>(d);
  if (item == 0 || elements * item != data.size()) {
    throw Error("MessageWriter::Array: dtype '" + std::string(dtype) + "' over " +
                std::to_string(data.size()) + " bytes does not match the shape");
  }
  auto& p = impl_->packer;
  auto bin_key = [&](std::string_view key) {
    p.pack_bin(static_cast<std::uint32_t>(key.size()));
    p.pack_bin_body(key.data(), static_cast<std::uint32_t>(key.size()));
  };
  p.pack_map(4);
  bin_key("__ndarray__");
  p.pack_true();
  bin_key("data");
  p.pack_bin(static_cast<std::uint32_t>(data.size()));
  p.pack_bin_body(reinterpret_cast<const char*>(data.data()),
                  static_cast<std::uint32_t>(data.size()));
  bin_key("dtype");
  String(dtype);
  bin_key("shape");
  p.pack_array(static_cast<std::uint32_t>(shape.size()));
  for (std::int64_t d : shape) p.pack_int64(d);
}

std::string MessageWriter::Take() {
  std::string out(impl_->buffer.data(), impl_->buffer.size());
  impl_->buffer.clear();
  return out;
}

}  // namespace rsim::net
