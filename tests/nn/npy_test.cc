#include "nn/npy.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "tests/temp_path.h"

namespace rsim::nn {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

// A .npy file's bytes with `dict` as its header (padded to 64 bytes) and `data` after it.
std::string Npy(const std::string& dict, const std::string& data, int major = 1) {
  std::string out = std::string("\x93NUMPY", 6) + static_cast<char>(major) + '\0';
  const std::size_t len_bytes = major == 1 ? 2 : 4;
  std::size_t header = dict.size() + 1;
  header += (64 - (8 + len_bytes + header) % 64) % 64;
  for (std::size_t i = 0; i < len_bytes; ++i) out += static_cast<char>((header >> (8 * i)) & 0xff);
  out += dict;
  out.append(header - dict.size() - 1, ' ');
  out += '\n';
  return out + data;
}

std::string ErrorOf(const std::string& bytes, std::int64_t max_bytes = kMaxNpyBytes) {
  try {
    ParseNpy(bytes, "in.npy", max_bytes);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError";
  return "";
}

TEST(NpyTest, RoundTripsEveryTypeAndRank) {
  const std::vector<Tensor> tensors = {
      Tensor::From<float>({2, 3}, {1.5f, -2, 3, 4, 5, 6}),
      Tensor::From<double>({3}, {1e-300, 2.0, -3.25}),
      Tensor::From<std::int32_t>({}, {-7}),
      Tensor::From<std::int64_t>({2, 1, 2}, {1, -2, 3, std::int64_t{1} << 40}),
      Tensor::From<std::uint8_t>({4}, {0, 1, 200, 255}),
      Tensor::From<bool>({2, 2}, {true, false, false, true}),
      Tensor(DType::kFloat32, {0, 5}),
  };
  for (const Tensor& t : tensors) {
    const std::string bytes = SerializeNpy(t);
    EXPECT_EQ((bytes.size() - t.bytes()) % 64, 0u) << "data starts 64-byte aligned";
    const Tensor back = ParseNpy(bytes, "mem");
    EXPECT_EQ(back.dtype(), t.dtype());
    EXPECT_EQ(back.shape(), t.shape());
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(back.raw()), back.bytes()),
              std::string(reinterpret_cast<const char*>(t.raw()), t.bytes()));
  }
  // through a file
  const std::filesystem::path file =
      std::filesystem::path(rsim::testing::UniqueTempPath("rsim_npy_test").string() + ".npy");
  WriteNpy(file, tensors[0]);
  const Tensor read = ReadNpy(file);
  EXPECT_EQ(read.values<float>()[0], 1.5f);
  std::filesystem::remove(file);
}

TEST(NpyTest, ReadsWhatNumpyWrites) {
  // header spacing and key order exactly as numpy 1.x/2.x write them, versions 1.0 to 3.0
  const std::string data(8, '\0');
  for (int major : {1, 2, 3}) {
    const Tensor t = ParseNpy(
        Npy("{'descr': '<f4', 'fortran_order': False, 'shape': (2,), }", data, major), "np.npy");
    EXPECT_EQ(t.shape(), std::vector<std::int64_t>({2}));
  }
  const Tensor scalar =
      ParseNpy(Npy("{'descr': '<i8', 'fortran_order': False, 'shape': (), }", data), "s.npy");
  EXPECT_EQ(scalar.rank(), 0u);
  // keys in another order, double quotes, no trailing comma
  const Tensor other = ParseNpy(
      Npy("{\"shape\": (1, 2), \"descr\": \"<i4\", \"fortran_order\": False}", data), "o.npy");
  EXPECT_EQ(other.dtype(), DType::kInt32);
}

TEST(NpyTest, RefusesBadPrefixes) {
  EXPECT_THAT(ErrorOf("not a numpy file"),
              AllOf(HasSubstr("in.npy: error: not a .npy file"), HasSubstr("numpy.save")));
  EXPECT_THAT(ErrorOf(std::string("\x93NUMPY\x04\x00", 8) + "xx"),
              AllOf(HasSubstr("unsupported .npy format version; got 4.0"),
                    HasSubstr("expected 1.0, 2.0 or 3.0")));
  EXPECT_THAT(ErrorOf(std::string("\x93NUMPY\x01\x00\xff\x00{", 11)),
              HasSubstr("truncated .npy header; got 1 bytes; expected 255 header bytes"));
  EXPECT_THAT(ErrorOf(std::string("\x93NUMPY\x02\x00\xff\xff\xff\x7f", 12)),
              HasSubstr(".npy header too long"));
}

TEST(NpyTest, NamesEachHeaderProblem) {
  const std::string data(4, '\0');
  EXPECT_THAT(ErrorOf(Npy("{'descr': '<f4', 'fortran_order': False, 'shape': (1,), 'x': 1}", data)),
              AllOf(HasSubstr("unknown header key 'x'"),
                    HasSubstr("expected descr, fortran_order, shape")));
  EXPECT_THAT(ErrorOf(Npy("{'descr': '<f4', 'shape': (1,)}", data)),
              HasSubstr("the header has no 'fortran_order' key"));
  EXPECT_THAT(
      ErrorOf(Npy("{'descr': '<f4', 'descr': '<f4', 'fortran_order': False, 'shape': (1,)}", data)),
      HasSubstr("key 'descr' appears twice"));
  EXPECT_THAT(ErrorOf(Npy("{'descr': '<f4', 'fortran_order': 0, 'shape': (1,)}", data)),
              HasSubstr("'fortran_order' must be True or False"));
  EXPECT_THAT(
      ErrorOf(Npy("{'descr': '<f4', 'fortran_order': False, 'shape': (1)}", data)),
      HasSubstr("a one-dimensional shape needs a trailing comma, as Python writes it: (1,)"));
  EXPECT_THAT(ErrorOf(Npy("{'descr': '<f4', 'fortran_order': False, 'shape': (-1,)}", data)),
              HasSubstr("a shape entry must be a non-negative integer"));
  EXPECT_THAT(ErrorOf(Npy("{'descr': '<f4', 'fortran_order': False, 'shape': [1]}", data)),
              HasSubstr("expected the 'shape' tuple"));
  EXPECT_THAT(ErrorOf(Npy("{'descr': '<f4', 'fortran_order': False, 'shape': (1,)} x", data)),
              HasSubstr("the header must end with spaces and one '\\n' after the dict"));
  EXPECT_THAT(ErrorOf(Npy("{'descr': '<f4, 'fortran_order': False}", data)),
              HasSubstr("expected ',' or '}' after the value of 'descr'; got 'fortran_orde' at "
                        "header offset 17"));
  EXPECT_THAT(
      ErrorOf(Npy("{'descr': '<f4', 'fortran_order': False, 'shape': (99999999999999,)}", data)),
      HasSubstr("shape entry too large"));
}

TEST(NpyTest, RefusesTypesOrdersAndSizes) {
  const std::string four(4, '\0');
  EXPECT_THAT(ErrorOf(Npy("{'descr': '>f4', 'fortran_order': False, 'shape': (1,), }", four)),
              AllOf(HasSubstr("big-endian .npy data is not supported"), HasSubstr("got '>f4'"),
                    HasSubstr("<f4 <f8 <i4 <i8 |u1 |b1")));
  EXPECT_THAT(ErrorOf(Npy("{'descr': '<f2', 'fortran_order': False, 'shape': (2,), }", four)),
              AllOf(HasSubstr("unsupported .npy element type"), HasSubstr("got '<f2'")));
  EXPECT_THAT(ErrorOf(Npy("{'descr': '<f4', 'fortran_order': True, 'shape': (1,), }", four)),
              HasSubstr("Fortran-order .npy arrays are not supported"));
  EXPECT_THAT(ErrorOf(Npy("{'descr': '<f4', 'fortran_order': False, 'shape': (2,), }", four)),
              AllOf(HasSubstr("the .npy data size does not match its header"),
                    HasSubstr("got 4 bytes; expected 8 bytes for '<f4' [2]")));
  EXPECT_THAT(ErrorOf(Npy("{'descr': '<f4', 'fortran_order': False, 'shape': (1,), }",
                          std::string(5, '\0'))),
              HasSubstr("got 5 bytes; expected 4 bytes"));
  EXPECT_THAT(ErrorOf(Npy("{'descr': '|b1', 'fortran_order': False, 'shape': (2,), }",
                          std::string("\x01\x02", 2))),
              HasSubstr("bool element 1 has byte value 2; expected 0 or 1"));
  // the limit is checked against the header before any allocation
  EXPECT_THAT(
      ErrorOf(Npy("{'descr': '<f8', 'fortran_order': False, 'shape': (1000, 1000), }", ""), 1024),
      AllOf(HasSubstr("the .npy array is too large"), HasSubstr("8000000 bytes")));
  EXPECT_THAT(
      ErrorOf(
          Npy("{'descr': '<f8', 'fortran_order': False, 'shape': (2000000000, 2000000000), }", "")),
      HasSubstr("the .npy array has too many elements"));
}

TEST(NpyTest, MissingFile) {
  try {
    ReadNpy("/nonexistent/x.npy");
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/x.npy: error: no such .npy file"));
  }
}

}  // namespace
}  // namespace rsim::nn
