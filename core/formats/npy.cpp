#include "core/formats/npy.hpp"

#include "core/formats/file_io.hpp"

#include <fmt/format.h>
#include <zip.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <memory>
#include <numeric>
#include <sstream>
#include <string_view>

namespace occloop {
namespace {

struct DTypeInfo {
  DType dtype;
  char kind;  // numpy kind letter
  std::size_t size;
  const char* name;
};

constexpr DTypeInfo kDTypes[] = {
    {DType::Bool, 'b', 1, "bool"},    {DType::U8, 'u', 1, "uint8"},   {DType::I8, 'i', 1, "int8"},
    {DType::U16, 'u', 2, "uint16"},   {DType::I16, 'i', 2, "int16"},  {DType::U32, 'u', 4, "uint32"},
    {DType::I32, 'i', 4, "int32"},    {DType::U64, 'u', 8, "uint64"}, {DType::I64, 'i', 8, "int64"},
    {DType::F32, 'f', 4, "float32"},  {DType::F64, 'f', 8, "float64"},
};

const DTypeInfo& info(DType d) {
  for (const auto& i : kDTypes) {
    if (i.dtype == d) return i;
  }
  throw std::logic_error("npy: unknown dtype");
}

// Value of `key` in the header dict text, up to the next top-level comma or brace.
std::string headerField(const std::string& header, const std::string& key, const std::string& what) {
  const std::string quoted1 = "'" + key + "'", quoted2 = "\"" + key + "\"";
  std::size_t pos = header.find(quoted1);
  if (pos == std::string::npos) pos = header.find(quoted2);
  if (pos == std::string::npos) throw FormatError(what + ": npy header has no '" + key + "': " + header);
  pos = header.find(':', pos);
  if (pos == std::string::npos) throw FormatError(what + ": malformed npy header: " + header);
  ++pos;
  while (pos < header.size() && header[pos] == ' ') ++pos;
  if (pos < header.size() && header[pos] == '(') {
    const std::size_t end = header.find(')', pos);
    if (end == std::string::npos) throw FormatError(what + ": malformed npy shape: " + header);
    return header.substr(pos, end - pos + 1);
  }
  std::size_t end = pos;
  while (end < header.size() && header[end] != ',' && header[end] != '}') ++end;
  std::string v = header.substr(pos, end - pos);
  while (!v.empty() && v.back() == ' ') v.pop_back();
  return v;
}

void byteSwap(std::vector<std::byte>& data, std::size_t item) {
  if (item == 1) return;
  for (std::size_t i = 0; i + item <= data.size(); i += item) std::reverse(data.begin() + i, data.begin() + i + item);
}

// Reorders Fortran-ordered elements into C order.
std::vector<std::byte> fortranToC(const std::vector<std::byte>& src, const std::vector<std::size_t>& shape,
                                  std::size_t item) {
  const std::size_t n = src.size() / item;
  std::vector<std::byte> dst(src.size());
  const std::size_t nd = shape.size();
  std::vector<std::size_t> fstride(nd, 1);
  for (std::size_t d = 1; d < nd; ++d) fstride[d] = fstride[d - 1] * shape[d - 1];
  std::vector<std::size_t> idx(nd, 0);
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t f = 0;
    for (std::size_t d = 0; d < nd; ++d) f += idx[d] * fstride[d];
    std::memcpy(dst.data() + c * item, src.data() + f * item, item);
    for (std::size_t d = nd; d-- > 0;) {
      if (++idx[d] < shape[d]) break;
      idx[d] = 0;
    }
  }
  return dst;
}

std::string zipErrorString(int code) {
  zip_error_t err;
  zip_error_init_with_code(&err, code);
  std::string s = zip_error_strerror(&err);
  zip_error_fini(&err);
  return s;
}

}  // namespace

std::size_t itemSize(DType dtype) { return info(dtype).size; }

std::string toString(DType dtype) {
  const auto& i = info(dtype);
  return std::string(i.size == 1 ? "|" : "<") + i.kind + std::to_string(i.size);
}

std::string typeName(DType dtype) { return info(dtype).name; }

namespace npy_detail {

void throwUnrepresentable(const std::string& what, std::size_t element, const std::string& value,
                          const std::string& target) {
  throw FormatError(what + ": element " + std::to_string(element) + " is " + value + ", which is not a " +
                    (target == "float32" || target == "float64" ? "finite " + target : target) + " value");
}

}  // namespace npy_detail

std::size_t NpyArray::size() const {
  return std::accumulate(shape.begin(), shape.end(), std::size_t{1}, std::multiplies<>());
}

std::string NpyArray::describe() const {
  std::ostringstream s;
  s << info(dtype).name << " (";
  for (std::size_t i = 0; i < shape.size(); ++i) s << (i ? ", " : "") << shape[i];
  if (shape.size() == 1) s << ",";
  s << ")";
  return s.str();
}

namespace {

// The header's shape, a Python tuple of non-negative integers: "(6, 4)", "(6,)", "()".
std::vector<std::size_t> parseShape(const std::string& text, const std::string& what) {
  constexpr std::size_t kMaxDims = 32;  // numpy's own limit
  const auto bad = [&] { return FormatError(what + ": malformed npy shape '" + text + "'"); };
  if (text.size() < 2 || text.front() != '(' || text.back() != ')') throw bad();
  std::vector<std::size_t> shape;
  std::istringstream in(text.substr(1, text.size() - 2));
  for (std::string item; std::getline(in, item, ',');) {
    const auto first = item.find_first_not_of(' '), last = item.find_last_not_of(' ');
    if (first == std::string::npos) {  // only after the last dimension: "(6,)"
      if (in.peek() != EOF || shape.empty()) throw bad();
      continue;
    }
    const std::string digits = item.substr(first, last - first + 1);
    if (digits.size() > 19 || digits.find_first_not_of("0123456789") != std::string::npos) throw bad();
    shape.push_back(std::stoull(digits));
    if (shape.size() > kMaxDims) throw bad();
  }
  return shape;
}

// The data's byte count (shape product x item size), checked for overflow and against the bytes
// the file has after its header, before anything is allocated.
std::size_t checkedByteCount(const std::vector<std::size_t>& shape, std::size_t item, std::size_t available,
                             const std::string& what) {
  std::size_t n = item;
  for (std::size_t d : shape) {
    if (__builtin_mul_overflow(n, d, &n)) throw FormatError(what + ": npy shape's size overflows 64 bits");
  }
  if (n > available) {
    std::ostringstream dims;
    for (std::size_t i = 0; i < shape.size(); ++i) dims << (i ? ", " : "") << shape[i];
    throw FormatError(what + ": truncated npy data: shape (" + dims.str() + ") needs " + std::to_string(n) +
                      " bytes, file has " + std::to_string(available));
  }
  return n;
}

}  // namespace

NpyArray parseNpy(std::span<const std::byte> bytes, const std::string& what) {
  static const unsigned char kMagic[] = {0x93, 'N', 'U', 'M', 'P', 'Y'};
  if (bytes.size() < 10 || std::memcmp(bytes.data(), kMagic, 6) != 0) {
    throw FormatError(what + ": not an npy array (bad magic, " + std::to_string(bytes.size()) + " bytes)");
  }
  const auto major = static_cast<unsigned>(bytes[6]);
  std::size_t header_len = 0, offset = 0;
  if (major == 1) {
    header_len = static_cast<std::size_t>(bytes[8]) | (static_cast<std::size_t>(bytes[9]) << 8);
    offset = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) throw FormatError(what + ": truncated npy header");
    header_len = 0;
    for (int i = 0; i < 4; ++i) header_len |= static_cast<std::size_t>(bytes[8 + i]) << (8 * i);
    offset = 12;
  } else {
    throw FormatError(what + ": unsupported npy format version " + std::to_string(major));
  }
  if (offset + header_len > bytes.size()) throw FormatError(what + ": truncated npy header");
  const std::string header(reinterpret_cast<const char*>(bytes.data()) + offset, header_len);
  offset += header_len;

  std::string descr = headerField(header, "descr", what);
  if (descr.size() < 4 || (descr.front() != '\'' && descr.front() != '"')) {
    throw FormatError(what + ": unsupported npy dtype " + descr + " (structured arrays are not supported)");
  }
  descr = descr.substr(1, descr.size() - 2);
  const char order = descr[0];
  const char kind = descr[1];
  const std::string size_text = descr.substr(2);
  if (std::string_view("<>|=").find(order) == std::string_view::npos || size_text.empty() || size_text.size() > 2 ||
      size_text.find_first_not_of("0123456789") != std::string::npos) {
    throw FormatError(what + ": malformed npy dtype '" + descr + "'");
  }
  const std::size_t size = std::stoul(size_text);
  NpyArray array;
  bool found = false;
  for (const auto& i : kDTypes) {
    if (i.kind == kind && i.size == size) {
      array.dtype = i.dtype;
      found = true;
    }
  }
  if (!found) throw FormatError(what + ": unsupported npy dtype '" + descr + "'");

  const std::string fortran = headerField(header, "fortran_order", what);
  if (fortran != "True" && fortran != "False") throw FormatError(what + ": npy fortran_order is '" + fortran + "'");
  const bool fortran_order = fortran == "True";
  array.shape = parseShape(headerField(header, "shape", what), what);
  const std::size_t nbytes = checkedByteCount(array.shape, size, bytes.size() - offset, what);
  array.data.assign(bytes.begin() + offset, bytes.begin() + offset + nbytes);
  if (order == '>') byteSwap(array.data, size);
  if (fortran_order && array.shape.size() > 1) array.data = fortranToC(array.data, array.shape, size);
  return array;
}

std::vector<std::byte> serializeNpy(const NpyArray& array) {
  if (array.data.size() != array.size() * itemSize(array.dtype)) {
    throw std::invalid_argument("npy: data size does not match shape " + array.describe());
  }
  std::ostringstream h;
  h << "{'descr': '" << toString(array.dtype) << "', 'fortran_order': False, 'shape': (";
  for (std::size_t i = 0; i < array.shape.size(); ++i) h << (i ? ", " : "") << array.shape[i];
  if (array.shape.size() == 1) h << ",";
  h << "), }";
  std::string header = h.str();
  // Version 1.0: magic(6) + version(2) + len(2) + header, padded with spaces to 64 bytes, '\n' last.
  const std::size_t unpadded = 10 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header.push_back('\n');
  std::vector<std::byte> out;
  out.reserve(10 + header.size() + array.data.size());
  const unsigned char prefix[] = {0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0,
                                  static_cast<unsigned char>(header.size() & 0xff),
                                  static_cast<unsigned char>(header.size() >> 8)};
  for (unsigned char c : prefix) out.push_back(static_cast<std::byte>(c));
  for (char c : header) out.push_back(static_cast<std::byte>(c));
  out.insert(out.end(), array.data.begin(), array.data.end());
  return out;
}

NpyArray readNpy(const std::filesystem::path& path) {
  const auto bytes = readFileBytes(path);
  return parseNpy(std::as_bytes(std::span<const char>(bytes)), path.string());
}

void writeNpy(const std::filesystem::path& path, const NpyArray& array) {
  const auto bytes = serializeNpy(array);
  writeFileAtomically(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

namespace {

// A member's recorded size, checked before anything is allocated: at most kMaxNpzMemberBytes, and
// no more than its compressed bytes can give (DEFLATE expands at most 1032-fold; a stored member is
// its compressed size).
void checkMemberSize(const zip_stat_t& st, const std::string& what) {
  constexpr zip_uint64_t kDeflateMaxRatio = 1032;
  if (!(st.valid & ZIP_STAT_SIZE) || !(st.valid & ZIP_STAT_COMP_SIZE)) throw FormatError(what + ": member without sizes");
  if (st.size > kMaxNpzMemberBytes) {
    throw FormatError(fmt::format("{}: member of {} bytes, allowed at most {}", what, st.size, kMaxNpzMemberBytes));
  }
  const bool stored = (st.valid & ZIP_STAT_COMP_METHOD) && st.comp_method == ZIP_CM_STORE;
  const zip_uint64_t most = stored ? st.comp_size : st.comp_size * kDeflateMaxRatio + 64;
  if (st.size > most) {
    throw FormatError(fmt::format("{}: member claims {} bytes from {} compressed (corrupt archive)", what, st.size,
                                  st.comp_size));
  }
}

}  // namespace

NpzArchive readNpz(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw FormatError(path.string() + ": no such file");
  requireRegularFileIfPresent(path);
  int code = 0;
  zip_t* za = zip_open(path.c_str(), ZIP_RDONLY | ZIP_CHECKCONS, &code);
  if (!za) {
    throw FormatError(path.string() + ": not a readable npz/zip archive (" + zipErrorString(code) +
                      "; truncated or corrupt?)");
  }
  std::unique_ptr<zip_t, decltype(&zip_discard)> guard(za, &zip_discard);
  NpzArchive out;
  const zip_int64_t n = zip_get_num_entries(za, 0);
  for (zip_int64_t i = 0; i < n; ++i) {
    zip_stat_t st;
    zip_stat_init(&st);
    if (zip_stat_index(za, i, 0, &st) != 0) {
      throw FormatError(path.string() + ": cannot read entry " + std::to_string(i) + ": " + zip_strerror(za));
    }
    std::string name = st.name;
    const std::string what = path.string() + ":" + name;
    checkMemberSize(st, what);
    zip_file_t* zf = zip_fopen_index(za, i, 0);
    if (!zf) throw FormatError(what + ": cannot open member: " + zip_strerror(za));
    std::vector<std::byte> bytes(st.size);
    const zip_int64_t got = zip_fread(zf, bytes.data(), st.size);
    // Reading on to the end makes libzip compare the member's CRC-32 with the one it records.
    std::byte past = {};
    const zip_int64_t end = got < 0 ? 0 : zip_fread(zf, &past, 1);
    std::string err = got < 0 || end < 0 ? zip_file_strerror(zf) : "";
    zip_fclose(zf);
    if (got < 0 || end != 0 || static_cast<zip_uint64_t>(got) != st.size) {
      throw FormatError(what + ": truncated or corrupt member (" + (err.empty() ? "not the size it records" : err) + ")");
    }
    if (name.size() > 4 && name.substr(name.size() - 4) == ".npy") name.resize(name.size() - 4);
    out.emplace(name, parseNpy(bytes, what));
  }
  return out;
}

void writeNpz(const std::filesystem::path& path, const NpzArchive& arrays, bool compress) {
  int code = 0;
  zip_t* za = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &code);
  if (!za) throw FormatError(path.string() + ": cannot create npz (" + zipErrorString(code) + ")");
  std::vector<std::vector<std::byte>> buffers;  // must live until zip_close
  buffers.reserve(arrays.size());
  for (const auto& [name, array] : arrays) {
    buffers.push_back(serializeNpy(array));
    auto& buf = buffers.back();
    zip_source_t* src = zip_source_buffer(za, buf.data(), buf.size(), 0);
    const std::string member = name + ".npy";
    zip_int64_t idx = src ? zip_file_add(za, member.c_str(), src, ZIP_FL_OVERWRITE) : -1;
    if (idx < 0) {
      if (src) zip_source_free(src);
      const std::string err = zip_strerror(za);
      zip_discard(za);
      throw FormatError(path.string() + ": cannot add " + member + ": " + err);
    }
    zip_set_file_compression(za, static_cast<zip_uint64_t>(idx), compress ? ZIP_CM_DEFLATE : ZIP_CM_STORE, 0);
    // Fixed modification time, so the same arrays give byte-identical archives.
    zip_file_set_dostime(za, static_cast<zip_uint64_t>(idx), 0, (1 << 5) | 1 | ((2020 - 1980) << 9), 0);
  }
  if (zip_close(za) != 0) {
    const std::string err = zip_strerror(za);
    zip_discard(za);
    throw FormatError(path.string() + ": cannot write npz: " + err);
  }
}

const NpyArray& npzMember(const NpzArchive& npz, const std::string& name, const std::filesystem::path& path) {
  auto it = npz.find(name);
  if (it == npz.end()) {
    std::string present;
    for (const auto& [k, v] : npz) present += (present.empty() ? "" : ", ") + k;
    throw FormatError(path.string() + ": npz has no member '" + name + "' (members: " + present + ")");
  }
  return it->second;
}

}  // namespace occloop
