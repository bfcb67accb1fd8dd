#include "core/formats/npy.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

template <class T>
void roundTrip(const std::vector<std::size_t>& shape) {
  std::mt19937 rng(3);
  std::size_t n = 1;
  for (auto d : shape) n *= d;
  std::vector<T> values(n);
  for (std::size_t i = 0; i < n; ++i) values[i] = static_cast<T>(std::uniform_int_distribution<int>(-100, 100)(rng));
  const NpyArray a = NpyArray::from(shape, values);
  const NpyArray b = parseNpy(serializeNpy(a), "mem");
  EXPECT_EQ(b.dtype, dtypeOf<T>());
  EXPECT_EQ(b.shape, shape);
  EXPECT_EQ(b.toVector<T>(), values);
}

TEST(Npy, RoundTripsDtypesAndShapes) {
  roundTrip<std::uint8_t>({200, 200, 16});
  roundTrip<std::int8_t>({7});
  roundTrip<std::int16_t>({3, 4});
  roundTrip<std::uint16_t>({2, 2, 2, 2});
  roundTrip<std::int32_t>({0, 2});
  roundTrip<std::uint32_t>({5, 1});
  roundTrip<std::int64_t>({1000, 2});
  roundTrip<std::uint64_t>({3});
  roundTrip<float>({10, 3, 2});
  roundTrip<double>({4, 4});
  roundTrip<bool>({9});
  // A 0-d array (shape ()).
  roundTrip<double>({});
}

TEST(Npy, HeaderIsNumpyCompatible) {
  const auto bytes = serializeNpy(NpyArray::from<float>({2, 3}, std::vector<float>(6, 1.f)));
  const std::size_t header_end = bytes.size() - 6 * 4;
  const std::string text(reinterpret_cast<const char*>(bytes.data()), header_end);
  EXPECT_EQ(text.substr(1, 5), "NUMPY");
  EXPECT_NE(text.find("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }"), std::string::npos);
  EXPECT_EQ(header_end % 64, 0u);  // header padded to a multiple of 64 bytes
  EXPECT_EQ(text.back(), '\n');
}

// An npy file with the given header dictionary and `data_bytes` bytes of data.
std::vector<std::byte> npyWithHeader(std::string header, std::size_t data_bytes) {
  header.append(128 - 10 - header.size() - 1, ' ');
  header.push_back('\n');
  std::vector<std::byte> bytes;
  const unsigned char prefix[] = {0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0, static_cast<unsigned char>(header.size()), 0};
  for (unsigned char c : prefix) bytes.push_back(std::byte(c));
  for (char c : header) bytes.push_back(std::byte(c));
  bytes.resize(bytes.size() + data_bytes);
  return bytes;
}

// A Fortran-ordered big-endian int16 (2, 3) array, as numpy writes np.asfortranarray(a.astype('>i2')).
TEST(Npy, ReadsFortranOrderAndBigEndian) {
  std::vector<std::byte> bytes = npyWithHeader("{'descr': '>i2', 'fortran_order': True, 'shape': (2, 3), }", 0);
  // C-order values 0..5 of a (2,3) array; Fortran order lists columns: 0 3 1 4 2 5.
  for (int v : {0, 3, 1, 4, 2, 5}) {
    bytes.push_back(std::byte(0));
    bytes.push_back(std::byte(v));
  }
  const NpyArray a = parseNpy(bytes, "fortran");
  EXPECT_EQ(a.toVector<int>(), (std::vector<int>{0, 1, 2, 3, 4, 5}));
}

TEST(Npz, RoundTripsCompressedAndStored) {
  testing::TempDir dir;
  NpzArchive in;
  in["semantics"] = NpyArray::from<std::uint8_t>({4, 5}, std::vector<std::uint8_t>(20, 17));
  in["flow"] = NpyArray::from<float>({2, 2}, std::vector<float>{0.5f, -1.f, 2.f, 3.25f});
  for (bool compress : {true, false}) {
    const auto path = dir / (compress ? "c.npz" : "s.npz");
    writeNpz(path, in, compress);
    const NpzArchive out = readNpz(path);
    ASSERT_EQ(out.size(), 2u);
    EXPECT_EQ(out.at("semantics").toVector<int>(), std::vector<int>(20, 17));
    EXPECT_EQ(out.at("flow").toVector<float>(), (std::vector<float>{0.5f, -1.f, 2.f, 3.25f}));
  }
  EXPECT_LT(std::filesystem::file_size(dir / "c.npz"), std::filesystem::file_size(dir / "s.npz"));
  // Same arrays, same bytes.
  writeNpz(dir / "c2.npz", in, true);
  EXPECT_EQ(testing::readText(dir / "c.npz"), testing::readText(dir / "c2.npz"));
}

TEST(Npz, TruncatedArchiveNamesTheFile) {
  testing::TempDir dir;
  NpzArchive in;
  in["semantics"] = NpyArray::from<std::uint8_t>({200, 200, 16}, std::vector<std::uint8_t>(640000, 3));
  writeNpz(dir / "full.npz", in, false);
  const std::string bytes = testing::readText(dir / "full.npz");
  testing::writeText(dir / "cut.npz", bytes.substr(0, bytes.size() / 2));
  OCCLOOP_EXPECT_THROW_WITH(readNpz(dir / "cut.npz"), FormatError, "cut.npz", "truncated or corrupt");
  OCCLOOP_EXPECT_THROW_WITH(readNpz(dir / "absent.npz"), FormatError, "absent.npz", "no such file");
  const auto arr = npzMember(readNpz(dir / "full.npz"), "semantics", dir / "full.npz");
  EXPECT_EQ(arr.size(), 640000u);
  OCCLOOP_EXPECT_THROW_WITH(npzMember(readNpz(dir / "full.npz"), "flow", dir / "full.npz"), FormatError,
                            "no member 'flow'", "semantics");
}

TEST(Npy, TruncatedDataIsAnError) {
  auto bytes = serializeNpy(NpyArray::from<double>({10}, std::vector<double>(10, 1.0)));
  bytes.resize(bytes.size() - 8);
  OCCLOOP_EXPECT_THROW_WITH(parseNpy(bytes, "short.npy"), FormatError, "short.npy", "truncated npy data");
  OCCLOOP_EXPECT_THROW_WITH(parseNpy(std::vector<std::byte>(4), "tiny.npy"), FormatError, "tiny.npy", "bad magic");
}

// Header fields are parsed strictly, and the shape's size is checked (overflow included) before
// anything is allocated.
TEST(Npy, MalformedHeaderFieldsAndOverflowingShapesAreErrors) {
  const auto parse = [](const std::string& header) { return parseNpy(npyWithHeader(header, 64), "h.npy"); };
  OCCLOOP_EXPECT_THROW_WITH(parse("{'descr': '<u1', 'fortran_order': False, 'shape': (4294967296, 4294967296, 16), }"),
                            FormatError, "h.npy", "overflows 64 bits");
  OCCLOOP_EXPECT_THROW_WITH(parse("{'descr': '<u1', 'fortran_order': False, 'shape': (100000, 100000), }"), FormatError,
                            "h.npy", "truncated npy data", "10000000000 bytes");
  OCCLOOP_EXPECT_THROW_WITH(parse("{'descr': '<u1', 'fortran_order': False, 'shape': (6, x), }"), FormatError,
                            "malformed npy shape");
  OCCLOOP_EXPECT_THROW_WITH(parse("{'descr': '<u1', 'fortran_order': False, 'shape': (-6,), }"), FormatError,
                            "malformed npy shape");
  OCCLOOP_EXPECT_THROW_WITH(parse("{'descr': '<fX', 'fortran_order': False, 'shape': (6,), }"), FormatError,
                            "malformed npy dtype '<fX'");
  OCCLOOP_EXPECT_THROW_WITH(parse("{'descr': '<u1', 'fortran_order': Fahse, 'shape': (6,), }"), FormatError,
                            "fortran_order is 'Fahse'");
  EXPECT_EQ(parse("{'descr': '<u1', 'fortran_order': False, 'shape': (8, 8, ), }").size(), 64u);
}

// A member whose bytes do not match its CRC-32 is not read; nor is one that claims more bytes than
// its compressed data can give (nothing that size is allocated).
TEST(Npz, CorruptMembersAreRefusedBeforeTheyAreUsed) {
  testing::TempDir dir;
  NpzArchive in;
  in["labels"] = NpyArray::from<std::uint8_t>({64, 64}, std::vector<std::uint8_t>(4096, 7));
  writeNpz(dir / "stored.npz", in, false);
  std::string bytes = testing::readText(dir / "stored.npz");
  const std::size_t data = bytes.find(std::string(64, '\x07'));
  ASSERT_NE(data, std::string::npos);
  bytes[data + 10] = 9;
  testing::writeText(dir / "crc.npz", bytes);
  OCCLOOP_EXPECT_THROW_WITH(readNpz(dir / "crc.npz"), FormatError, "crc.npz:labels.npy", "CRC");

  writeNpz(dir / "deflated.npz", in, true);
  bytes = testing::readText(dir / "deflated.npz");
  // The member's uncompressed size in its local header (offset 22) and central directory entry
  // (offset 24) set to 4 GiB - 16 (0xfffffff0; all ones would mark a ZIP64 size).
  for (const auto& [signature, offset] : {std::pair{std::string("PK\x03\x04"), 22}, {std::string("PK\x01\x02"), 24}}) {
    const std::size_t at = bytes.find(signature);
    ASSERT_NE(at, std::string::npos);
    bytes[at + offset] = '\xf0';
    for (int k = 1; k < 4; ++k) bytes[at + offset + k] = '\xff';
  }
  testing::writeText(dir / "huge.npz", bytes);
  OCCLOOP_EXPECT_THROW_WITH(readNpz(dir / "huge.npz"), FormatError, "huge.npz", "labels.npy", "claims 4294967280 bytes");
}

// Converting checks every element: a label 259 or 3.7 does not become a uint8, NaN no integer,
// and a NaN or an infinity no float; the error names the array, the element and the value.
TEST(Npy, ConversionsRefuseValuesTheTargetDoesNotHold) {
  const NpyArray wide = NpyArray::from<std::int64_t>({3}, std::vector<std::int64_t>{4, 259, 1});
  OCCLOOP_EXPECT_THROW_WITH(wide.toVector<std::uint8_t>("x.npz:semantics"), FormatError, "x.npz:semantics",
                            "element 1 is 259", "not a uint8 value");
  EXPECT_EQ(wide.toVector<std::int16_t>(), (std::vector<std::int16_t>{4, 259, 1}));
  const NpyArray frac = NpyArray::from<float>({2}, std::vector<float>{2.0f, 3.7f});
  OCCLOOP_EXPECT_THROW_WITH(frac.toVector<std::uint8_t>("labels"), FormatError, "element 1 is 3.7");
  const NpyArray neg = NpyArray::from<std::int8_t>({1}, std::vector<std::int8_t>{-1});
  OCCLOOP_EXPECT_THROW_WITH(neg.toVector<std::uint64_t>(), FormatError, "element 0 is -1");
  const NpyArray big = NpyArray::from<double>({2}, std::vector<double>{9.3e18, std::nan("")});
  OCCLOOP_EXPECT_THROW_WITH(big.toVector<std::int64_t>(), FormatError, "element 0 is 9.3e+18");
  OCCLOOP_EXPECT_THROW_WITH(big.toVector<float>("flow"), FormatError, "flow: element 1 is nan", "finite float32");
  EXPECT_EQ(NpyArray::from<double>({1}, std::vector<double>{-9.2e18}).toVector<std::int64_t>()[0],
            static_cast<std::int64_t>(-9.2e18));
}

}  // namespace
}  // namespace occloop
