#include "core/formats/nuscenes/table_io.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

namespace occloop::nuscenes {
namespace {

using ordered_json = nlohmann::ordered_json;

// ---------------------------------------------------------------------------------------------
// One row of a table as the SAX parser saw it: flat fields whose values are scalars or (nested)
// arrays of numbers or strings. Field objects are reused from row to row, so steady-state parsing
// allocates only what the row structs keep.
struct Field {
  enum class Kind { Null, Bool, Int, Float, String, Array, Object };
  std::string key;
  Kind kind = Kind::Null;
  bool boolean = false;
  std::int64_t integer = 0;
  double number = 0.0;
  std::string text;
  std::vector<double> numbers;       // array elements that are numbers (flattened when nested)
  std::vector<std::string> strings;  // array elements that are strings
  std::size_t num_strings = 0;
  bool nested = false;
};

class RowView {
 public:
  RowView(const std::string& table, std::size_t index, const std::vector<Field>& fields, std::size_t count)
      : table_(table), index_(index), fields_(fields), count_(count) {}

  const Field* find(std::string_view key) const {
    for (std::size_t i = 0; i < count_; ++i) {
      if (fields_[i].key == key) return &fields_[i];
    }
    return nullptr;
  }
  const Field& get(std::string_view key) const {
    const Field* f = find(key);
    if (!f) fail(key, "missing field");
    return *f;
  }
  [[noreturn]] void fail(std::string_view key, const std::string& what) const {
    std::string token = "?";
    if (const Field* t = find("token"); t && t->kind == Field::Kind::String) token = t->text;
    throw TableError(table_ + ".json: row " + std::to_string(index_) + " (token " + token + "): " + what + " '" +
                     std::string(key) + "'");
  }

  Token token(std::string_view key) const {
    const Field& f = get(key);
    if (f.kind == Field::Kind::Null) {
      fail(key, "expected a token string (an empty link is \"\"), not null, in field");
    }
    if (f.kind != Field::Kind::String) fail(key, "expected a token string in field");
    auto t = Token::parse(f.text);
    if (!t) fail(key, "'" + f.text + "' is not a token in field");
    return *t;
  }
  std::vector<Token> tokens(std::string_view key) const {
    const Field& f = get(key);
    if (f.kind != Field::Kind::Array || !f.numbers.empty()) fail(key, "expected a list of tokens in field");
    std::vector<Token> out;
    out.reserve(f.num_strings);
    for (std::size_t i = 0; i < f.num_strings; ++i) {
      auto t = Token::parse(f.strings[i]);
      if (!t) fail(key, "'" + f.strings[i] + "' is not a token in field");
      out.push_back(*t);
    }
    return out;
  }
  std::string str(std::string_view key) const {
    const Field& f = get(key);
    if (f.kind != Field::Kind::String) fail(key, "expected a string in field");
    return f.text;
  }
  std::int64_t i64(std::string_view key) const {
    const Field& f = get(key);
    if (f.kind == Field::Kind::Int) return f.integer;
    constexpr double kTwoTo63 = 9223372036854775808.0;  // a float in [-2^63, 2^63) fits int64
    if (f.kind == Field::Kind::Float && std::isfinite(f.number) && f.number >= -kTwoTo63 && f.number < kTwoTo63 &&
        f.number == std::trunc(f.number)) {
      return static_cast<std::int64_t>(f.number);
    }
    fail(key, "expected a 64-bit signed integer in field");
  }
  int i32(std::string_view key) const {
    const std::int64_t v = i64(key);
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
      fail(key, "expected a 32-bit integer in field");
    }
    return static_cast<int>(v);
  }
  bool boolean(std::string_view key) const {
    const Field& f = get(key);
    if (f.kind != Field::Kind::Bool) fail(key, "expected true/false in field");
    return f.boolean;
  }
  template <std::size_t N>
  std::array<double, N> fixed(std::string_view key) const {
    const Field& f = get(key);
    if (f.kind != Field::Kind::Array || f.numbers.size() != N || f.num_strings != 0 || f.nested) {
      fail(key, "expected a list of " + std::to_string(N) + " numbers in field");
    }
    std::array<double, N> out;
    std::copy(f.numbers.begin(), f.numbers.end(), out.begin());
    return out;
  }
  std::vector<double> numbers(std::string_view key) const {
    const Field& f = get(key);
    if (f.kind != Field::Kind::Array || f.num_strings != 0) fail(key, "expected numbers in field");
    return f.numbers;
  }

 private:
  const std::string& table_;
  std::size_t index_;
  const std::vector<Field>& fields_;
  std::size_t count_;
};

// SAX handler: the file is an array of flat objects.
class RowSax {
 public:
  using number_integer_t = std::int64_t;
  using number_unsigned_t = std::uint64_t;
  using number_float_t = double;
  using string_t = std::string;
  using binary_t = nlohmann::json::binary_t;

  RowSax(std::string table, std::function<void(const RowView&)> on_row)
      : table_(std::move(table)), on_row_(std::move(on_row)) {}

  bool null() { return scalar([](Field& f) { f.kind = Field::Kind::Null; }); }
  bool boolean(bool v) {
    return scalar([v](Field& f) {
      f.kind = Field::Kind::Bool;
      f.boolean = v;
    });
  }
  bool number_integer(std::int64_t v) { return numberValue(static_cast<double>(v), v, true); }
  bool number_unsigned(std::uint64_t v) {  // past int64's range: a number, never an integer field
    const bool fits = v <= static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
    return numberValue(static_cast<double>(v), fits ? static_cast<std::int64_t>(v) : 0, fits);
  }
  bool number_float(double v, const std::string&) { return numberValue(v, 0, false); }
  bool string(std::string& v) {
    if (skip_ > 0) return true;
    if (depth_ == 2) {
      Field& f = current();
      f.kind = Field::Kind::String;
      f.text.swap(v);
      return true;
    }
    if (depth_ >= 3) {
      Field& f = current();
      if (f.strings.size() <= f.num_strings) f.strings.emplace_back();
      f.strings[f.num_strings++].swap(v);
      return true;
    }
    return fail("unexpected string outside a row");
  }
  bool binary(binary_t&) { return fail("unexpected binary value"); }
  bool start_object(std::size_t) {
    // An object as a field's value (or a list's item): the field is typed Object.
    if (skip_ == 0 && depth_ >= 2) current().kind = Field::Kind::Object;
    if (skip_ > 0 || depth_ >= 2) {
      ++skip_;  // nested objects are not part of the schema: skipped, their field typed Object
      return true;
    }
    if (depth_ != 1) return fail("expected the table to be a list of objects");
    depth_ = 2;
    used_ = 0;
    return true;
  }
  bool key(std::string& k) {
    if (skip_ > 0) return true;
    for (std::size_t i = 0; i < used_; ++i) {  // a field twice would keep one value silently
      if (fields_[i].key == k) return fail("field '" + k + "' appears twice");
    }
    if (used_ == fields_.size()) fields_.emplace_back();
    Field& f = fields_[used_++];
    f.key.swap(k);
    f.kind = Field::Kind::Null;
    f.numbers.clear();
    f.num_strings = 0;
    f.nested = false;
    return true;
  }
  bool end_object() {
    if (skip_ > 0) {
      --skip_;
      return true;
    }
    depth_ = 1;
    on_row_(RowView(table_, rows_++, fields_, used_));
    return true;
  }
  bool start_array(std::size_t) {
    if (skip_ > 0) {
      ++skip_;
      return true;
    }
    if (depth_ == 0) {
      depth_ = 1;
      return true;
    }
    if (depth_ == 2) {
      current().kind = Field::Kind::Array;
      depth_ = 3;
      return true;
    }
    if (depth_ >= 3) {
      current().nested = true;
      ++depth_;
      return true;
    }
    return fail("unexpected list");
  }
  bool end_array() {
    if (skip_ > 0) {
      --skip_;
      return true;
    }
    if (depth_ >= 3) {
      --depth_;
      if (depth_ == 2) return true;
      return true;
    }
    if (depth_ == 1) depth_ = 0;
    return true;
  }
  bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception& ex) {
    throw TableError(table_ + ".json: JSON syntax error at byte " + std::to_string(position) + " (after row " +
                     std::to_string(rows_) + "): " + ex.what());
  }

  std::size_t rows() const { return rows_; }

 private:
  Field& current() { return fields_[used_ - 1]; }
  template <class F>
  bool scalar(F set) {
    if (skip_ > 0) return true;
    if (depth_ == 2) {
      set(current());
      return true;
    }
    if (depth_ >= 3) return fail("unexpected value type inside a list");
    return fail("unexpected value outside a row");
  }
  bool numberValue(double d, std::int64_t i, bool is_int) {
    if (skip_ > 0) return true;
    if (depth_ == 2) {
      Field& f = current();
      f.kind = is_int ? Field::Kind::Int : Field::Kind::Float;
      f.integer = i;
      f.number = d;
      return true;
    }
    if (depth_ >= 3) {
      current().numbers.push_back(d);
      return true;
    }
    return fail("unexpected number outside a row");
  }
  bool fail(const std::string& what) {
    throw TableError(table_ + ".json: " + what + " (row " + std::to_string(rows_) + ")");
  }

  std::string table_;
  std::function<void(const RowView&)> on_row_;
  std::vector<Field> fields_;
  std::size_t used_ = 0;
  int depth_ = 0;
  int skip_ = 0;
  std::size_t rows_ = 0;
};

// A read-only memory map of a whole file.
class MappedFile {
 public:
  explicit MappedFile(const std::filesystem::path& path) {
    // Non-blocking, so that a FIFO in a table's place is refused instead of waited on.
    fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) throw TableError(path.string() + ": cannot open the table (does the file exist?)");
    struct stat st {};
    if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
      ::close(fd_);
      throw TableError(path.string() +
                       ": not a regular file (a table must be a file, not a folder, FIFO or device)");
    }
    size_ = static_cast<std::size_t>(st.st_size);
    if (size_ > 0) {
      void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd_, 0);
      if (p == MAP_FAILED) {
        ::close(fd_);
        throw TableError(path.string() + ": cannot map the table file");
      }
      data_ = static_cast<const char*>(p);
      ::madvise(p, size_, MADV_SEQUENTIAL);
    }
  }
  ~MappedFile() {
    if (data_) ::munmap(const_cast<char*>(data_), size_);
    if (fd_ >= 0) ::close(fd_);
  }
  const char* begin() const { return data_; }
  const char* end() const { return data_ + size_; }

 private:
  int fd_ = -1;
  const char* data_ = nullptr;
  std::size_t size_ = 0;
};

// ---------------------------------------------------------------------------------------------
// Per-table schema: file name, row reader and row writer.
template <class Row>
struct Schema;

ordered_json tokenJson(const Token& t) { return t.str(); }
ordered_json tokensJson(const std::vector<Token>& ts) {
  ordered_json a = ordered_json::array();
  for (const auto& t : ts) a.push_back(t.str());
  return a;
}
template <std::size_t N>
ordered_json arrayJson(const std::array<double, N>& v) {
  ordered_json a = ordered_json::array();
  for (double x : v) a.push_back(x);
  return a;
}

template <>
struct Schema<Attribute> {
  static constexpr const char* kName = "attribute";
  static Attribute read(const RowView& r) { return {r.token("token"), r.str("name"), r.str("description")}; }
  static ordered_json write(const Attribute& a) {
    return {{"token", tokenJson(a.token)}, {"name", a.name}, {"description", a.description}};
  }
};

template <>
struct Schema<CalibratedSensor> {
  static constexpr const char* kName = "calibrated_sensor";
  static CalibratedSensor read(const RowView& r) {
    CalibratedSensor c;
    c.token = r.token("token");
    c.sensor_token = r.token("sensor_token");
    c.translation = r.fixed<3>("translation");
    c.rotation = r.fixed<4>("rotation");
    c.camera_intrinsic = r.numbers("camera_intrinsic");
    if (!c.camera_intrinsic.empty() && c.camera_intrinsic.size() != 9) {
      r.fail("camera_intrinsic", "expected a 3x3 matrix or [] in field");
    }
    return c;
  }
  static ordered_json write(const CalibratedSensor& c) {
    ordered_json k = ordered_json::array();
    if (!c.camera_intrinsic.empty()) {
      for (int i = 0; i < 3; ++i) {
        k.push_back({c.camera_intrinsic[i * 3], c.camera_intrinsic[i * 3 + 1], c.camera_intrinsic[i * 3 + 2]});
      }
    }
    return {{"token", tokenJson(c.token)},
            {"sensor_token", tokenJson(c.sensor_token)},
            {"translation", arrayJson(c.translation)},
            {"rotation", arrayJson(c.rotation)},
            {"camera_intrinsic", k}};
  }
};

template <>
struct Schema<Category> {
  static constexpr const char* kName = "category";
  static Category read(const RowView& r) {
    Category c{r.token("token"), r.str("name"), r.str("description"), -1};
    if (r.find("index")) c.index = r.i32("index");
    return c;
  }
  static ordered_json write(const Category& c) {
    ordered_json j = {{"token", tokenJson(c.token)}, {"name", c.name}, {"description", c.description}};
    if (c.index >= 0) j["index"] = c.index;
    return j;
  }
};

template <>
struct Schema<EgoPose> {
  static constexpr const char* kName = "ego_pose";
  static EgoPose read(const RowView& r) {
    return {r.token("token"), r.i64("timestamp"), r.fixed<3>("translation"), r.fixed<4>("rotation")};
  }
  static ordered_json write(const EgoPose& e) {
    return {{"token", tokenJson(e.token)},
            {"timestamp", e.timestamp},
            {"rotation", arrayJson(e.rotation)},
            {"translation", arrayJson(e.translation)}};
  }
};

template <>
struct Schema<Instance> {
  static constexpr const char* kName = "instance";
  static Instance read(const RowView& r) {
    return {r.token("token"), r.token("category_token"), r.i32("nbr_annotations"), r.token("first_annotation_token"),
            r.token("last_annotation_token")};
  }
  static ordered_json write(const Instance& i) {
    return {{"token", tokenJson(i.token)},
            {"category_token", tokenJson(i.category_token)},
            {"nbr_annotations", i.nbr_annotations},
            {"first_annotation_token", tokenJson(i.first_annotation_token)},
            {"last_annotation_token", tokenJson(i.last_annotation_token)}};
  }
};

template <>
struct Schema<Log> {
  static constexpr const char* kName = "log";
  static Log read(const RowView& r) {
    return {r.token("token"), r.str("logfile"), r.str("vehicle"), r.str("date_captured"), r.str("location")};
  }
  static ordered_json write(const Log& l) {
    return {{"token", tokenJson(l.token)},
            {"logfile", l.logfile},
            {"vehicle", l.vehicle},
            {"date_captured", l.date_captured},
            {"location", l.location}};
  }
};

template <>
struct Schema<Map> {
  static constexpr const char* kName = "map";
  static Map read(const RowView& r) {
    return {r.token("token"), r.tokens("log_tokens"), r.str("category"), r.str("filename")};
  }
  static ordered_json write(const Map& m) {
    return {{"token", tokenJson(m.token)},
            {"log_tokens", tokensJson(m.log_tokens)},
            {"category", m.category},
            {"filename", m.filename}};
  }
};

template <>
struct Schema<Sample> {
  static constexpr const char* kName = "sample";
  static Sample read(const RowView& r) {
    return {r.token("token"), r.i64("timestamp"), r.token("prev"), r.token("next"), r.token("scene_token")};
  }
  static ordered_json write(const Sample& s) {
    return {{"token", tokenJson(s.token)},
            {"timestamp", s.timestamp},
            {"prev", tokenJson(s.prev)},
            {"next", tokenJson(s.next)},
            {"scene_token", tokenJson(s.scene_token)}};
  }
};

template <>
struct Schema<SampleAnnotation> {
  static constexpr const char* kName = "sample_annotation";
  static SampleAnnotation read(const RowView& r) {
    SampleAnnotation a;
    a.token = r.token("token");
    a.sample_token = r.token("sample_token");
    a.instance_token = r.token("instance_token");
    a.visibility_token = r.token("visibility_token");
    a.attribute_tokens = r.tokens("attribute_tokens");
    a.translation = r.fixed<3>("translation");
    a.size = r.fixed<3>("size");
    a.rotation = r.fixed<4>("rotation");
    a.prev = r.token("prev");
    a.next = r.token("next");
    a.num_lidar_pts = r.i32("num_lidar_pts");
    a.num_radar_pts = r.i32("num_radar_pts");
    return a;
  }
  static ordered_json write(const SampleAnnotation& a) {
    return {{"token", tokenJson(a.token)},
            {"sample_token", tokenJson(a.sample_token)},
            {"instance_token", tokenJson(a.instance_token)},
            {"visibility_token", tokenJson(a.visibility_token)},
            {"attribute_tokens", tokensJson(a.attribute_tokens)},
            {"translation", arrayJson(a.translation)},
            {"size", arrayJson(a.size)},
            {"rotation", arrayJson(a.rotation)},
            {"prev", tokenJson(a.prev)},
            {"next", tokenJson(a.next)},
            {"num_lidar_pts", a.num_lidar_pts},
            {"num_radar_pts", a.num_radar_pts}};
  }
};

template <>
struct Schema<SampleData> {
  static constexpr const char* kName = "sample_data";
  static SampleData read(const RowView& r) {
    SampleData d;
    d.token = r.token("token");
    d.sample_token = r.token("sample_token");
    d.ego_pose_token = r.token("ego_pose_token");
    d.calibrated_sensor_token = r.token("calibrated_sensor_token");
    d.timestamp = r.i64("timestamp");
    d.fileformat = r.str("fileformat");
    d.is_key_frame = r.boolean("is_key_frame");
    d.height = r.i32("height");
    d.width = r.i32("width");
    d.filename = r.str("filename");
    d.prev = r.token("prev");
    d.next = r.token("next");
    return d;
  }
  static ordered_json write(const SampleData& d) {
    return {{"token", tokenJson(d.token)},
            {"sample_token", tokenJson(d.sample_token)},
            {"ego_pose_token", tokenJson(d.ego_pose_token)},
            {"calibrated_sensor_token", tokenJson(d.calibrated_sensor_token)},
            {"timestamp", d.timestamp},
            {"fileformat", d.fileformat},
            {"is_key_frame", d.is_key_frame},
            {"height", d.height},
            {"width", d.width},
            {"filename", d.filename},
            {"prev", tokenJson(d.prev)},
            {"next", tokenJson(d.next)}};
  }
};

template <>
struct Schema<Scene> {
  static constexpr const char* kName = "scene";
  static Scene read(const RowView& r) {
    return {r.token("token"), r.token("log_token"), r.i32("nbr_samples"), r.token("first_sample_token"),
            r.token("last_sample_token"), r.str("name"), r.str("description")};
  }
  static ordered_json write(const Scene& s) {
    return {{"token", tokenJson(s.token)},
            {"log_token", tokenJson(s.log_token)},
            {"nbr_samples", s.nbr_samples},
            {"first_sample_token", tokenJson(s.first_sample_token)},
            {"last_sample_token", tokenJson(s.last_sample_token)},
            {"name", s.name},
            {"description", s.description}};
  }
};

template <>
struct Schema<Sensor> {
  static constexpr const char* kName = "sensor";
  static Sensor read(const RowView& r) { return {r.token("token"), r.str("channel"), r.str("modality")}; }
  static ordered_json write(const Sensor& s) {
    return {{"token", tokenJson(s.token)}, {"channel", s.channel}, {"modality", s.modality}};
  }
};

template <>
struct Schema<Visibility> {
  static constexpr const char* kName = "visibility";
  static Visibility read(const RowView& r) { return {r.token("token"), r.str("level"), r.str("description")}; }
  static ordered_json write(const Visibility& v) {
    return {{"token", tokenJson(v.token)}, {"level", v.level}, {"description", v.description}};
  }
};

template <>
struct Schema<Lidarseg> {
  static constexpr const char* kName = "lidarseg";
  static Lidarseg read(const RowView& r) {
    return {r.token("token"), r.token("sample_data_token"), r.str("filename")};
  }
  static ordered_json write(const Lidarseg& l) {
    return {{"token", tokenJson(l.token)}, {"sample_data_token", tokenJson(l.sample_data_token)},
            {"filename", l.filename}};
  }
};

template <class Row>
std::vector<Row> readTable(const std::filesystem::path& file) {
  MappedFile mapped(file);
  std::vector<Row> rows;
  RowSax sax(Schema<Row>::kName, [&rows](const RowView& r) { rows.push_back(Schema<Row>::read(r)); });
  if (mapped.begin() == nullptr) throw TableError(file.string() + ": empty table file");
  nlohmann::json::sax_parse(mapped.begin(), mapped.end(), &sax);
  rows.shrink_to_fit();
  return rows;
}

template <class Row>
void writeTable(const std::vector<Row>& rows, const std::filesystem::path& dir) {
  TableWriter<Row> w(dir / (std::string(Schema<Row>::kName) + ".json"));
  for (const auto& r : rows) w.write(r);
  w.close();
}

}  // namespace

template <class Row>
TableWriter<Row>::TableWriter(const std::filesystem::path& file) : file_(file), tmp_(file.string() + ".tmp") {
  out_.open(tmp_, std::ios::binary);
  if (!out_) throw TableError(file.string() + ": cannot open for writing");
  out_ << "[";
}

template <class Row>
TableWriter<Row>::~TableWriter() {
  if (!closed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

template <class Row>
void TableWriter<Row>::write(const Row& row) {
  out_ << (first_ ? "\n" : ",\n") << Schema<Row>::write(row).dump(0);
  first_ = false;
}

template <class Row>
void TableWriter<Row>::close() {
  if (closed_) return;
  out_ << "\n]\n";
  out_.close();
  if (!out_) throw TableError(file_.string() + ": write failed");
  std::filesystem::rename(tmp_, file_);
  closed_ = true;
}

template class TableWriter<Attribute>;
template class TableWriter<CalibratedSensor>;
template class TableWriter<Category>;
template class TableWriter<EgoPose>;
template class TableWriter<Instance>;
template class TableWriter<Log>;
template class TableWriter<Map>;
template class TableWriter<Sample>;
template class TableWriter<SampleAnnotation>;
template class TableWriter<SampleData>;
template class TableWriter<Scene>;
template class TableWriter<Sensor>;
template class TableWriter<Visibility>;
template class TableWriter<Lidarseg>;

std::vector<SampleData> readSampleDataTable(const std::filesystem::path& file) { return readTable<SampleData>(file); }
std::vector<SampleAnnotation> readSampleAnnotationTable(const std::filesystem::path& file) {
  return readTable<SampleAnnotation>(file);
}

Tables readTables(const std::filesystem::path& dir, const TableReadOptions& options) {
  if (!std::filesystem::is_directory(dir)) {
    throw TableError(dir.string() + ": no such table folder (expected <dataroot>/<version>, e.g. v1.0-mini)");
  }
  Tables t;
  // Largest first, so the parallel loop finishes together.
  std::vector<std::function<void()>> jobs = {
      [&] { t.sample_data = readTable<SampleData>(dir / "sample_data.json"); },
      [&] { t.ego_pose = readTable<EgoPose>(dir / "ego_pose.json"); },
      [&] { t.sample_annotation = readTable<SampleAnnotation>(dir / "sample_annotation.json"); },
      [&] { t.instance = readTable<Instance>(dir / "instance.json"); },
      [&] { t.sample = readTable<Sample>(dir / "sample.json"); },
      [&] {
        t.attribute = readTable<Attribute>(dir / "attribute.json");
        t.calibrated_sensor = readTable<CalibratedSensor>(dir / "calibrated_sensor.json");
        t.category = readTable<Category>(dir / "category.json");
        t.log = readTable<Log>(dir / "log.json");
        t.map = readTable<Map>(dir / "map.json");
        t.scene = readTable<Scene>(dir / "scene.json");
        t.sensor = readTable<Sensor>(dir / "sensor.json");
        t.visibility = readTable<Visibility>(dir / "visibility.json");
        if (std::filesystem::exists(dir / "lidarseg.json")) t.lidarseg = readTable<Lidarseg>(dir / "lidarseg.json");
      },
  };
  int threads = options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::clamp(threads, 1, static_cast<int>(jobs.size()));
  std::atomic<std::size_t> next{0};
  std::vector<std::exception_ptr> errors(jobs.size());
  auto worker = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < jobs.size();) {
      try {
        jobs[i]();
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  for (auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  return t;
}

void writeTables(const Tables& t, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  writeTable(t.attribute, dir);
  writeTable(t.calibrated_sensor, dir);
  writeTable(t.category, dir);
  writeTable(t.ego_pose, dir);
  writeTable(t.instance, dir);
  writeTable(t.log, dir);
  writeTable(t.map, dir);
  writeTable(t.sample, dir);
  writeTable(t.sample_annotation, dir);
  writeTable(t.sample_data, dir);
  writeTable(t.scene, dir);
  writeTable(t.sensor, dir);
  writeTable(t.visibility, dir);
  if (!t.lidarseg.empty()) writeTable(t.lidarseg, dir);
}

}  // namespace occloop::nuscenes
