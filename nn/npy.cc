#include "nn/npy.h"

#include <bit>
#include <cstring>
#include <fstream>
#include <optional>
#include <vector>

namespace rsim::nn {
namespace {

static_assert(std::endian::native == std::endian::little,
              ".npy data is read in place; rsim assumes a little-endian host");

constexpr char kMagic[] = "\x93NUMPY";
constexpr std::size_t kMagicSize = 6;
constexpr std::size_t kMaxRank = 32;  // NumPy's own limit (NPY_MAXDIMS)
constexpr std::size_t kMaxHeaderBytes = 1 << 16;

struct Descr {
  const char* text;
  DType dtype;
};
constexpr Descr kDescrs[] = {{"<f4", DType::kFloat32}, {"<f8", DType::kFloat64},
                             {"<i4", DType::kInt32},   {"<i8", DType::kInt64},
                             {"|u1", DType::kUInt8},   {"|b1", DType::kBool}};

[[noreturn]] void Fail(const std::string& origin, std::string what, std::string expected = {},
                       std::string got = {}) {
  ThrowInputError(origin, std::move(what), std::move(expected), {}, std::move(got));
}

// A strict reader of the Python dict literal NumPy writes as the header.
class HeaderParser {
 public:
  HeaderParser(std::string_view text, const std::string& origin) : text_(text), origin_(origin) {}

  void Parse(std::string& descr, bool& fortran, std::vector<std::int64_t>& shape) {
    bool have_descr = false, have_fortran = false, have_shape = false;
    SkipSpace();
    Expect('{', "the header dict's opening '{'");
    while (true) {
      SkipSpace();
      if (Peek() == '}') {
        ++pos_;
        break;
      }
      const std::string key = String("a quoted key");
      SkipSpace();
      Expect(':', "':' after key '" + key + "'");
      SkipSpace();
      if (key == "descr") {
        if (have_descr) Problem("key 'descr' appears twice");
        descr = String("the 'descr' string, e.g. '<f4'");
        have_descr = true;
      } else if (key == "fortran_order") {
        if (have_fortran) Problem("key 'fortran_order' appears twice");
        fortran = Bool();
        have_fortran = true;
      } else if (key == "shape") {
        if (have_shape) Problem("key 'shape' appears twice");
        Shape(shape);
        have_shape = true;
      } else {
        Problem("unknown header key '" + key + "'", "descr, fortran_order, shape");
      }
      SkipSpace();
      if (Peek() == ',') {
        ++pos_;
        continue;
      }
      if (Peek() == '}') continue;
      Problem("expected ',' or '}' after the value of '" + key + "'", {}, Here());
    }
    // padding: spaces, then one newline at the very end
    while (pos_ < text_.size() && text_[pos_] == ' ') ++pos_;
    if (pos_ + 1 != text_.size() || text_[pos_] != '\n') {
      Problem("the header must end with spaces and one '\\n' after the dict", {}, Here());
    }
    if (!have_descr) Problem("the header has no 'descr' key");
    if (!have_fortran) Problem("the header has no 'fortran_order' key");
    if (!have_shape) Problem("the header has no 'shape' key");
  }

 private:
  [[noreturn]] void Problem(std::string what, std::string expected = {}, std::string got = {}) {
    Fail(origin_, "bad .npy header: " + what, std::move(expected), std::move(got));
  }
  char Peek() const { return pos_ < text_.size() ? text_[pos_] : '\0'; }
  std::string Here() const {
    if (pos_ >= text_.size()) return "the end of the header";
    return "'" + std::string(text_.substr(pos_, 12)) + "' at header offset " + std::to_string(pos_);
  }
  void SkipSpace() {
    while (pos_ < text_.size() && text_[pos_] == ' ') ++pos_;
  }
  void Expect(char c, const std::string& what) {
    if (Peek() != c) Problem("expected " + what, {}, Here());
    ++pos_;
  }
  std::string String(const std::string& what) {
    const char quote = Peek();
    if (quote != '\'' && quote != '"') Problem("expected " + what, {}, Here());
    const std::size_t end = text_.find(quote, pos_ + 1);
    if (end == std::string_view::npos) Problem("unterminated string", {}, Here());
    std::string value(text_.substr(pos_ + 1, end - pos_ - 1));
    if (value.find('\\') != std::string::npos) Problem("escapes in strings are not supported");
    pos_ = end + 1;
    return value;
  }
  bool Bool() {
    if (text_.compare(pos_, 4, "True") == 0) {
      pos_ += 4;
      return true;
    }
    if (text_.compare(pos_, 5, "False") == 0) {
      pos_ += 5;
      return false;
    }
    Problem("'fortran_order' must be True or False", {}, Here());
  }
  void Shape(std::vector<std::int64_t>& shape) {
    shape.clear();
    Expect('(', "the 'shape' tuple, e.g. (2, 3)");
    bool trailing_comma = false;
    while (true) {
      SkipSpace();
      if (Peek() == ')') {
        ++pos_;
        break;
      }
      if (Peek() < '0' || Peek() > '9') {
        Problem("a shape entry must be a non-negative integer", {}, Here());
      }
      std::int64_t value = 0;
      while (Peek() >= '0' && Peek() <= '9') {
        const int digit = Peek() - '0';
        if (value > (kMaxTensorElements - digit) / 10) {
          Problem("shape entry too large", "at most " + std::to_string(kMaxTensorElements), Here());
        }
        value = value * 10 + digit;
        ++pos_;
      }
      shape.push_back(value);
      if (shape.size() > kMaxRank) {
        Problem("more than " + std::to_string(kMaxRank) + " dimensions");
      }
      SkipSpace();
      trailing_comma = false;
      if (Peek() == ',') {
        ++pos_;
        trailing_comma = true;
        continue;
      }
      if (Peek() != ')') Problem("expected ',' or ')' in the shape tuple", {}, Here());
    }
    if (shape.size() == 1 && !trailing_comma) {
      Problem("a one-dimensional shape needs a trailing comma, as Python writes it: (" +
              std::to_string(shape[0]) + ",)");
    }
  }

  std::string_view text_;
  const std::string& origin_;
  std::size_t pos_ = 0;
};

}  // namespace

Tensor ParseNpy(std::string_view bytes, const std::string& origin, std::int64_t max_bytes) {
  if (bytes.size() < kMagicSize + 2 || std::memcmp(bytes.data(), kMagic, kMagicSize) != 0) {
    Fail(origin, "not a .npy file (no \\x93NUMPY magic)", "a file written by numpy.save");
  }
  const int major = static_cast<unsigned char>(bytes[6]);
  const int minor = static_cast<unsigned char>(bytes[7]);
  if ((major != 1 && major != 2 && major != 3) || minor != 0) {
    Fail(origin, "unsupported .npy format version", "1.0, 2.0 or 3.0",
         std::to_string(major) + "." + std::to_string(minor));
  }
  const std::size_t len_bytes = major == 1 ? 2 : 4;
  const std::size_t prefix = kMagicSize + 2 + len_bytes;
  if (bytes.size() < prefix) Fail(origin, "truncated .npy header");
  std::size_t header_len = 0;
  for (std::size_t i = 0; i < len_bytes; ++i) {
    header_len |= static_cast<std::size_t>(static_cast<unsigned char>(bytes[8 + i])) << (8 * i);
  }
  if (header_len > kMaxHeaderBytes) {
    Fail(origin, ".npy header too long", "at most " + std::to_string(kMaxHeaderBytes) + " bytes",
         std::to_string(header_len) + " bytes");
  }
  if (bytes.size() - prefix < header_len) {
    Fail(origin, "truncated .npy header",
         std::to_string(header_len) + " header bytes after the prefix",
         std::to_string(bytes.size() - prefix) + " bytes");
  }
  const std::string_view header = bytes.substr(prefix, header_len);
  std::string descr;
  bool fortran = false;
  std::vector<std::int64_t> shape;
  HeaderParser(header, origin).Parse(descr, fortran, shape);

  std::optional<DType> dtype;
  std::string known;
  for (const Descr& d : kDescrs) {
    if (descr == d.text) dtype = d.dtype;
    known += (known.empty() ? "" : " ") + std::string(d.text);
  }
  if (!dtype) {
    const bool big_endian = !descr.empty() && descr[0] == '>';
    Fail(origin,
         big_endian ? "big-endian .npy data is not supported (save it little-endian)"
                    : "unsupported .npy element type",
         "one of " + known, "'" + descr + "'");
  }
  if (fortran) {
    Fail(origin, "Fortran-order .npy arrays are not supported",
         "fortran_order False (numpy.ascontiguousarray before numpy.save)");
  }
  // size check before any allocation, without overflow: each dim is <= kMaxTensorElements
  std::int64_t count = 1;
  bool empty = false;
  for (std::int64_t d : shape) empty = empty || d == 0;
  if (!empty) {
    for (std::int64_t d : shape) {
      if (d > kMaxTensorElements / count) {
        Fail(origin, "the .npy array has too many elements",
             "at most " + std::to_string(kMaxTensorElements), ShapeString(shape));
      }
      count *= d;
    }
  } else {
    count = 0;
  }
  const std::int64_t data_bytes = count * static_cast<std::int64_t>(DTypeSize(*dtype));
  if (data_bytes > max_bytes) {
    Fail(origin, "the .npy array is too large",
         "at most " + std::to_string(max_bytes) + " bytes of data",
         std::to_string(data_bytes) + " bytes for shape " + ShapeString(shape));
  }
  const std::size_t available = bytes.size() - prefix - header_len;
  if (available != static_cast<std::size_t>(data_bytes)) {
    Fail(origin, "the .npy data size does not match its header",
         std::to_string(data_bytes) + " bytes for '" + descr + "' " + ShapeString(shape),
         std::to_string(available) + " bytes");
  }
  Tensor tensor(*dtype, shape);
  const char* data = bytes.data() + prefix + header_len;
  if (*dtype == DType::kBool) {
    bool* out = tensor.data<bool>();
    for (std::int64_t i = 0; i < count; ++i) {
      const unsigned char b = static_cast<unsigned char>(data[i]);
      if (b > 1) {
        Fail(origin, "bool element " + std::to_string(i) + " has byte value " + std::to_string(b),
             "0 or 1");
      }
      out[i] = b == 1;
    }
  } else if (data_bytes > 0) {
    std::memcpy(tensor.raw(), data, static_cast<std::size_t>(data_bytes));
  }
  return tensor;
}

Tensor ReadNpy(const std::filesystem::path& file, std::int64_t max_bytes) {
  const std::string origin = file.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    Fail(origin, "no such .npy file", "a file written by numpy.save");
  }
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (ec) Fail(origin, "cannot read the file size: " + ec.message());
  const std::uintmax_t limit =
      static_cast<std::uintmax_t>(max_bytes) + kMagicSize + 6 + kMaxHeaderBytes;
  if (size > limit) {
    Fail(origin, "the .npy file is too large", "at most " + std::to_string(limit) + " bytes",
         std::to_string(size) + " bytes");
  }
  std::ifstream in(file, std::ios::binary);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!in) Fail(origin, "cannot read the .npy file");
  return ParseNpy(bytes, origin, max_bytes);
}

std::string SerializeNpy(const Tensor& tensor) {
  const char* descr = "";
  for (const Descr& d : kDescrs) {
    if (d.dtype == tensor.dtype()) descr = d.text;
  }
  std::string dict = std::string("{'descr': '") + descr + "', 'fortran_order': False, 'shape': (";
  for (std::size_t i = 0; i < tensor.rank(); ++i) {
    dict += std::to_string(tensor.dim(i));
    if (tensor.rank() == 1 || i + 1 < tensor.rank()) dict += tensor.rank() == 1 ? "," : ", ";
  }
  dict += "), }";
  // pad so the data starts at a multiple of 64 bytes, as NumPy does
  const bool v2 = dict.size() + 1 + kMagicSize + 4 > 65535;
  const std::size_t prefix = kMagicSize + 2 + (v2 ? 4 : 2);
  std::size_t header_len = dict.size() + 1;
  header_len += (64 - (prefix + header_len) % 64) % 64;
  std::string out(kMagic, kMagicSize);
  out += static_cast<char>(v2 ? 2 : 1);
  out += '\0';
  for (std::size_t i = 0; i < (v2 ? 4u : 2u); ++i) {
    out += static_cast<char>((header_len >> (8 * i)) & 0xff);
  }
  out += dict;
  out.append(header_len - dict.size() - 1, ' ');
  out += '\n';
  out.append(reinterpret_cast<const char*>(tensor.raw()), tensor.bytes());
  return out;
}

void WriteNpy(const std::filesystem::path& file, const Tensor& tensor) {
  const std::string bytes = SerializeNpy(tensor);
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw Error(file.string() + ": cannot write the .npy file");
}

}  // namespace rsim::nn
