// SnapshotWriter: HDF5 snapshot contents and the XDMF index (sph/io/snapshot_writer.hpp).
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "sph/io/snapshot_writer.hpp"

namespace fs = std::filesystem;
using sph::SnapshotView;
using sph::io::SnapshotWriter;

namespace {

// ---- A minimal XML reader: elements, attributes, text; enough to check well-formedness of
// the XDMF we write (matching tags, quoted attributes) and to walk its tree.
struct XmlNode {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::vector<std::unique_ptr<XmlNode>> children;
  std::string text;
  std::vector<const XmlNode*> all(const std::string& child_name) const {
    std::vector<const XmlNode*> out;
    for (const auto& c : children)
      if (c->name == child_name) out.push_back(c.get());
    return out;
  }
  const XmlNode& one(const std::string& child_name) const {
    const auto found = all(child_name);
    if (found.size() != 1) throw std::runtime_error("expected one <" + child_name + ">");
    return *found.front();
  }
  std::string attr(const std::string& key) const {
    const auto it = attributes.find(key);
    return it == attributes.end() ? "<missing " + key + ">" : it->second;
  }
};

class XmlParser {
 public:
  explicit XmlParser(std::string text) : s_(std::move(text)) {}
  std::unique_ptr<XmlNode> parse() {
    skip_misc();
    auto root = element();
    skip_misc();
    if (i_ != s_.size()) error("content after the root element");
    return root;
  }

 private:
  [[noreturn]] void error(const std::string& what) const {
    throw std::runtime_error("XML error at offset " + std::to_string(i_) + ": " + what);
  }
  bool starts(const char* t) const {
    return s_.compare(i_, std::char_traits<char>::length(t), t) == 0;
  }
  void skip_space() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  void skip_past(const char* end) {
    const std::size_t at = s_.find(end, i_);
    if (at == std::string::npos) error(std::string("unterminated, missing ") + end);
    i_ = at + std::char_traits<char>::length(end);
  }
  void skip_misc() {  // whitespace, <?...?>, <!--...-->
    for (;;) {
      skip_space();
      if (starts("<?")) skip_past("?>");
      else if (starts("<!--")) skip_past("-->");
      else return;
    }
  }
  std::string name() {
    const std::size_t start = i_;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) ||
                              s_[i_] == '_' || s_[i_] == ':' || s_[i_] == '-' || s_[i_] == '.'))
      ++i_;
    if (i_ == start) error("expected a name");
    return s_.substr(start, i_ - start);
  }
  static std::string decode(const std::string& raw) {
    static const std::map<std::string, char> entities = {
        {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
    std::string out;
    for (std::size_t k = 0; k < raw.size(); ++k) {
      bool replaced = false;
      if (raw[k] == '&') {
        for (const auto& [entity, ch] : entities) {
          if (raw.compare(k, entity.size(), entity) == 0) {
            out += ch;
            k += entity.size() - 1;
            replaced = true;
            break;
          }
        }
        if (!replaced) throw std::runtime_error("XML error: bad entity");
      }
      if (!replaced) out += raw[k];
    }
    return out;
  }
  std::unique_ptr<XmlNode> element() {
    if (!starts("<")) error("expected '<'");
    ++i_;
    auto node = std::make_unique<XmlNode>();
    node->name = name();
    for (;;) {
      skip_space();
      if (starts("/>")) {
        i_ += 2;
        return node;
      }
      if (starts(">")) {
        ++i_;
        break;
      }
      const std::string key = name();
      skip_space();
      if (!starts("=")) error("expected '=' after attribute " + key);
      ++i_;
      skip_space();
      if (i_ >= s_.size() || (s_[i_] != '"' && s_[i_] != '\'')) error("unquoted attribute");
      const char quote = s_[i_++];
      const std::size_t end = s_.find(quote, i_);
      if (end == std::string::npos) error("unterminated attribute");
      if (!node->attributes.emplace(key, decode(s_.substr(i_, end - i_))).second)
        error("duplicate attribute " + key);
      i_ = end + 1;
    }
    for (;;) {  // content
      if (i_ >= s_.size()) error("unclosed <" + node->name + ">");
      if (starts("</")) {
        i_ += 2;
        if (name() != node->name) error("mismatched </...> for <" + node->name + ">");
        skip_space();
        if (!starts(">")) error("expected '>'");
        ++i_;
        return node;
      }
      if (starts("<!--")) {
        skip_past("-->");
      } else if (starts("<")) {
        node->children.push_back(element());
      } else {
        const std::size_t end = s_.find('<', i_);
        if (end == std::string::npos) error("unterminated text");
        node->text += decode(s_.substr(i_, end - i_));
        i_ = end;
      }
    }
  }
  std::string s_;
  std::size_t i_ = 0;
};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  const auto e = s.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

// ---- HDF5 reading helpers (C API), with ids closed by type.
class Id {
 public:
  explicit Id(hid_t id) : id_(id) {}
  ~Id() {
    if (id_ < 0) return;
    switch (H5Iget_type(id_)) {
      case H5I_FILE: H5Fclose(id_); break;
      case H5I_DATASET: H5Dclose(id_); break;
      case H5I_DATASPACE: H5Sclose(id_); break;
      case H5I_DATATYPE: H5Tclose(id_); break;
      case H5I_ATTR: H5Aclose(id_); break;
      default: break;
    }
  }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  operator hid_t() const { return id_; }  // NOLINT(google-explicit-constructor)
 private:
  hid_t id_;
};

std::vector<hsize_t> dims_of(hid_t file, const std::string& name) {
  Id ds(H5Dopen2(file, name.c_str(), H5P_DEFAULT));
  if (ds < 0) return {};
  Id space(H5Dget_space(ds));
  std::vector<hsize_t> dims(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  return dims;
}

template <typename T>
std::vector<T> read_all(hid_t file, const std::string& name, hid_t mem_type) {
  Id ds(H5Dopen2(file, name.c_str(), H5P_DEFAULT));
  if (ds < 0) return {};
  Id space(H5Dget_space(ds));
  std::vector<T> out(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  if (!out.empty()) H5Dread(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
  return out;
}

bool stored_type_is(hid_t file, const std::string& name, hid_t type) {
  Id ds(H5Dopen2(file, name.c_str(), H5P_DEFAULT));
  Id t(H5Dget_type(ds));
  return H5Tequal(t, type) > 0;
}

std::string string_attribute(hid_t object, const char* name) {
  Id attr(H5Aopen(object, name, H5P_DEFAULT));
  if (attr < 0) return "<missing>";
  Id type(H5Aget_type(attr));
  char* text = nullptr;
  if (H5Tis_variable_str(type) <= 0 || H5Aread(attr, type, &text) < 0) return "<unreadable>";
  std::string out(text);
  H5free_memory(text);
  return out;
}

template <typename T>
T scalar_attribute(hid_t object, const char* name, hid_t mem_type) {
  T value{};
  Id attr(H5Aopen(object, name, H5P_DEFAULT));
  H5Aread(attr, mem_type, &value);
  return value;
}

// ---- A synthetic particle set with every field filled from its index.
struct Particles {
  explicit Particles(std::size_t n, double offset) {
    for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &rho, &eps}) v->resize(n);
    for (auto& s : sym) s.resize(n);
    kind.resize(n);
    body.resize(n);
    id.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double d = static_cast<double>(i) + offset;
      x[i] = 0.1 * d, y[i] = 0.2 * d, z[i] = -0.3 * d;
      vx[i] = 1 + d, vy[i] = 2 + d, vz[i] = 3 + d;
      rho[i] = 1202 + d, eps[i] = d / 7.0;
      // Sym3 order: xx, yy, zz, xy, yz, xz  ->  components 1, 2, 3, 4, 5, 6 (+100 d).
      for (std::size_t c = 0; c < 6; ++c) sym[c][i] = static_cast<double>(c + 1) + 100 * d;
      kind[i] = static_cast<std::uint8_t>(i % 3);
      body[i] = kind[i] == 2 ? 0 : -1;
      id[i] = 1000 + static_cast<std::int64_t>(i);
    }
  }
  SnapshotView view(double time, std::int64_t step) const {
    SnapshotView v;
    v.time_s = time;
    v.step = step;
    v.count = x.size();
    v.position[0] = x.data(), v.position[1] = y.data(), v.position[2] = z.data();
    v.velocity[0] = vx.data(), v.velocity[1] = vy.data(), v.velocity[2] = vz.data();
    v.density = rho.data();
    for (std::size_t c = 0; c < 6; ++c) v.stress[c] = sym[c].data();
    v.plastic_strain = eps.data();
    v.kind = kind.data();
    v.body_id = body.data();
    v.particle_id = id.data();
    return v;
  }
  std::vector<double> x, y, z, vx, vy, vz, rho, eps;
  std::vector<double> sym[6];
  std::vector<std::uint8_t> kind;
  std::vector<std::int32_t> body;
  std::vector<std::int64_t> id;
};

class SnapshotWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("sph_test_snapshots_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  std::unique_ptr<XmlNode> read_xdmf() const {
    std::ifstream in(dir_ / "snapshots.xdmf");
    return XmlParser({std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()})
        .parse();
  }
  fs::path dir_;
};

// Checks one snapshot file against the particles it was written from.
void expect_snapshot(const fs::path& path, const Particles& p, double time, std::int64_t step) {
  Id file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  ASSERT_GE(file, 0) << path;
  const std::size_t n = p.x.size();
  const hsize_t hn = n;
  EXPECT_EQ(scalar_attribute<double>(file, "time_s", H5T_NATIVE_DOUBLE), time);
  EXPECT_EQ(scalar_attribute<std::int64_t>(file, "step", H5T_NATIVE_INT64), step);
  EXPECT_EQ(scalar_attribute<std::int64_t>(file, "particle_count", H5T_NATIVE_INT64),
            static_cast<std::int64_t>(n));
  EXPECT_EQ(string_attribute(file, "stress_layout"),
            "row-major 3x3: xx xy xz yx yy yz zx zy zz (Pa, tension positive)");

  EXPECT_EQ(dims_of(file, "position"), (std::vector<hsize_t>{hn, 3}));
  EXPECT_EQ(dims_of(file, "velocity"), (std::vector<hsize_t>{hn, 3}));
  EXPECT_EQ(dims_of(file, "stress"), (std::vector<hsize_t>{hn, 9}));
  for (const char* name : {"density", "plastic_strain", "kind", "body_id", "particle_id",
                           "connectivity"})
    EXPECT_EQ(dims_of(file, name), (std::vector<hsize_t>{hn})) << name;
  EXPECT_TRUE(stored_type_is(file, "position", H5T_IEEE_F64LE));
  EXPECT_TRUE(stored_type_is(file, "stress", H5T_IEEE_F64LE));
  EXPECT_TRUE(stored_type_is(file, "kind", H5T_STD_U8LE));
  EXPECT_TRUE(stored_type_is(file, "body_id", H5T_STD_I32LE));
  EXPECT_TRUE(stored_type_is(file, "particle_id", H5T_STD_I64LE));
  EXPECT_TRUE(stored_type_is(file, "connectivity", H5T_STD_I64LE));

  const auto pos = read_all<double>(file, "position", H5T_NATIVE_DOUBLE);
  const auto vel = read_all<double>(file, "velocity", H5T_NATIVE_DOUBLE);
  const auto rho = read_all<double>(file, "density", H5T_NATIVE_DOUBLE);
  const auto stress = read_all<double>(file, "stress", H5T_NATIVE_DOUBLE);
  const auto eps = read_all<double>(file, "plastic_strain", H5T_NATIVE_DOUBLE);
  const auto kind = read_all<std::uint8_t>(file, "kind", H5T_NATIVE_UINT8);
  const auto body = read_all<std::int32_t>(file, "body_id", H5T_NATIVE_INT32);
  const auto id = read_all<std::int64_t>(file, "particle_id", H5T_NATIVE_INT64);
  const auto conn = read_all<std::int64_t>(file, "connectivity", H5T_NATIVE_INT64);
  ASSERT_EQ(stress.size(), 9 * n);
  ASSERT_EQ(pos.size(), 3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(pos[3 * i + 0], p.x[i]);
    EXPECT_EQ(pos[3 * i + 1], p.y[i]);
    EXPECT_EQ(pos[3 * i + 2], p.z[i]);
    EXPECT_EQ(vel[3 * i + 0], p.vx[i]);
    EXPECT_EQ(vel[3 * i + 1], p.vy[i]);
    EXPECT_EQ(vel[3 * i + 2], p.vz[i]);
    EXPECT_EQ(rho[i], p.rho[i]);
    EXPECT_EQ(eps[i], p.eps[i]);
    EXPECT_EQ(kind[i], p.kind[i]);
    EXPECT_EQ(body[i], p.body[i]);
    EXPECT_EQ(id[i], p.id[i]);
    EXPECT_EQ(conn[i], static_cast<std::int64_t>(i));
    // Input xx=1 yy=2 zz=3 xy=4 yz=5 xz=6 (+100 d): row-major xx xy xz / yx yy yz / zx zy zz.
    const double base = p.sym[0][i] - 1;
    const double expected[9] = {1, 4, 6, 4, 2, 5, 6, 5, 3};
    for (std::size_t c = 0; c < 9; ++c)
      EXPECT_EQ(stress[9 * i + c], expected[c] + base) << "particle " << i << " component " << c;
  }
}

}  // namespace

TEST_F(SnapshotWriterTest, TwoSnapshotsOfDifferentSizesRoundTrip) {
  const Particles first(5, 0.0), second(3, 10.0);
  SnapshotWriter writer(dir_.string());
  EXPECT_TRUE(fs::is_directory(dir_ / "snapshots"));
  const std::string p0 = writer.write(first.view(0.0125, 10));
  const std::string p1 = writer.write(second.view(0.1 + 0.2, 20));  // needs all 17 digits
  EXPECT_EQ(p0, (dir_ / "snapshots" / "snapshot_000000.h5").string());
  EXPECT_EQ(p1, (dir_ / "snapshots" / "snapshot_000001.h5").string());
  EXPECT_EQ(writer.snapshot_count(), 2u);
  EXPECT_FALSE(fs::exists(p1 + ".tmp"));
  expect_snapshot(p0, first, 0.0125, 10);
  expect_snapshot(p1, second, 0.1 + 0.2, 20);

  // The XDMF: a temporal collection of two Polyvertex grids pointing at those files.
  const auto xml = read_xdmf();
  ASSERT_EQ(xml->name, "Xdmf");
  EXPECT_EQ(xml->attr("Version"), "3.0");
  const XmlNode& collection = xml->one("Domain").one("Grid");
  EXPECT_EQ(collection.attr("GridType"), "Collection");
  EXPECT_EQ(collection.attr("CollectionType"), "Temporal");
  const auto grids = collection.all("Grid");
  ASSERT_EQ(grids.size(), 2u);
  const std::size_t counts[2] = {5, 3};
  const double times[2] = {0.0125, 0.1 + 0.2};
  for (std::size_t g = 0; g < 2; ++g) {
    const XmlNode& grid = *grids[g];
    const std::string n = std::to_string(counts[g]);
    EXPECT_EQ(grid.attr("GridType"), "Uniform");
    EXPECT_EQ(std::strtod(grid.one("Time").attr("Value").c_str(), nullptr), times[g]);
    const XmlNode& topology = grid.one("Topology");
    EXPECT_EQ(topology.attr("TopologyType"), "Polyvertex");
    EXPECT_EQ(topology.attr("NumberOfElements"), n);
    EXPECT_EQ(trim(topology.one("DataItem").text),
              SnapshotWriter::snapshot_name(g) + ":/connectivity");
    EXPECT_EQ(grid.one("Geometry").attr("GeometryType"), "XYZ");
    EXPECT_EQ(grid.one("Geometry").one("DataItem").attr("Dimensions"), n + " 3");

    std::map<std::string, std::string> attribute_types;
    for (const XmlNode* a : grid.all("Attribute"))
      attribute_types[a->attr("Name")] = a->attr("AttributeType");
    const std::map<std::string, std::string> expected_types = {
        {"velocity", "Vector"}, {"density", "Scalar"},     {"stress", "Tensor"},
        {"plastic_strain", "Scalar"}, {"kind", "Scalar"}, {"body_id", "Scalar"},
        {"particle_id", "Scalar"}};
    EXPECT_EQ(attribute_types, expected_types);

    // Every DataItem names an existing file (relative to the .xdmf) and a dataset whose shape
    // matches the declared Dimensions.
    std::vector<const XmlNode*> items = {&topology.one("DataItem"),
                                         &grid.one("Geometry").one("DataItem")};
    for (const XmlNode* a : grid.all("Attribute")) items.push_back(&a->one("DataItem"));
    for (const XmlNode* item : items) {
      EXPECT_EQ(item->attr("Format"), "HDF");
      const std::string ref = trim(item->text);
      const auto colon = ref.find(":/");
      ASSERT_NE(colon, std::string::npos) << ref;
      const fs::path file_path = dir_ / ref.substr(0, colon);
      ASSERT_TRUE(fs::exists(file_path)) << ref;
      Id file(H5Fopen(file_path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
      const auto dims = dims_of(file, ref.substr(colon + 1));
      std::string declared;
      for (const hsize_t d : dims) declared += (declared.empty() ? "" : " ") + std::to_string(d);
      EXPECT_EQ(item->attr("Dimensions"), declared) << ref;
    }
  }
}

TEST_F(SnapshotWriterTest, OptionalFieldsAreSkipped) {
  const Particles p(4, 0.0);
  SnapshotView v = p.view(1.0, 1);
  for (auto& c : v.velocity) c = nullptr;
  for (auto& c : v.stress) c = nullptr;
  v.density = nullptr;
  v.plastic_strain = nullptr;
  v.body_id = nullptr;
  SnapshotWriter writer(dir_.string());
  const std::string path = writer.write(v);
  Id file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  for (const char* absent : {"velocity", "stress", "density", "plastic_strain", "body_id"})
    EXPECT_EQ(H5Lexists(file, absent, H5P_DEFAULT), 0) << absent;
  for (const char* there : {"position", "kind", "particle_id", "connectivity"})
    EXPECT_GT(H5Lexists(file, there, H5P_DEFAULT), 0) << there;

  const auto xml = read_xdmf();
  const auto grids = xml->one("Domain").one("Grid").all("Grid");
  ASSERT_EQ(grids.size(), 1u);
  std::vector<std::string> names;
  for (const XmlNode* a : grids[0]->all("Attribute")) names.push_back(a->attr("Name"));
  EXPECT_EQ(names, (std::vector<std::string>{"kind", "particle_id"}));
}

TEST_F(SnapshotWriterTest, MissingRequiredFieldsThrow) {
  const Particles p(4, 0.0);
  SnapshotWriter writer(dir_.string());
  SnapshotView no_kind = p.view(0, 0);
  no_kind.kind = nullptr;
  EXPECT_THROW(writer.write(no_kind), std::invalid_argument);
  SnapshotView no_id = p.view(0, 0);
  no_id.particle_id = nullptr;
  EXPECT_THROW(writer.write(no_id), std::invalid_argument);
  SnapshotView no_z = p.view(0, 0);
  no_z.position[2] = nullptr;
  EXPECT_THROW(writer.write(no_z), std::invalid_argument);
  SnapshotView half_stress = p.view(0, 0);
  half_stress.stress[4] = nullptr;
  EXPECT_THROW(writer.write(half_stress), std::invalid_argument);
  EXPECT_EQ(writer.snapshot_count(), 0u);
  EXPECT_TRUE(fs::is_empty(dir_ / "snapshots"));
  EXPECT_FALSE(fs::exists(dir_ / "snapshots.xdmf"));
  // A good one after the failures still gets index 0.
  EXPECT_EQ(writer.write(p.view(0, 0)), (dir_ / "snapshots" / "snapshot_000000.h5").string());
}

// More rows than one staging block (65536): interleaving must stay right across blocks.
TEST_F(SnapshotWriterTest, LargeSnapshotSpansSeveralBlocks) {
  const Particles p(70001, 0.5);
  SnapshotWriter writer(dir_.string());
  const std::string path = writer.write(p.view(2.0, 7));
  expect_snapshot(path, p, 2.0, 7);
}

TEST_F(SnapshotWriterTest, ADecomposedRunsPiecesAreIndexedAsOneSnapshotPerTime) {
  // Three ranks (writers) of one run; rank 2 has no particle at the second snapshot.
  const Particles a0(5, 0.0), a1(3, 10.0), a2(2, 20.0), b0(4, 30.0), b1(6, 40.0), b2(0, 50.0);
  SnapshotWriter w0(dir_.string(), 0, 3), w1(dir_.string(), 1, 3), w2(dir_.string(), 2, 3);
  EXPECT_THROW(w0.write(a0.view(0.0, 0)), std::logic_error);
  const std::string p = w1.write_piece(a1.view(0.5, 7));
  EXPECT_EQ(p, (dir_ / SnapshotWriter::piece_name(0, 1)).string());
  EXPECT_EQ(SnapshotWriter::piece_name(0, 1), "snapshots/snapshot_000000_rank0001.h5");
  w0.write_piece(a0.view(0.5, 7));
  w2.write_piece(a2.view(0.5, 7));
  w0.index_pieces(a0.view(0.5, 7), {5, 3, 2});
  for (SnapshotWriter* w : {&w0, &w1, &w2}) EXPECT_EQ(w->snapshot_count(), 1u);
  w0.write_piece(b0.view(1.5, 9));
  w1.write_piece(b1.view(1.5, 9));
  w2.write_piece(b2.view(1.5, 9));
  w0.index_pieces(b0.view(1.5, 9), {4, 6, 0});
  expect_snapshot(dir_ / SnapshotWriter::piece_name(0, 0), a0, 0.5, 7);
  expect_snapshot(dir_ / SnapshotWriter::piece_name(1, 1), b1, 1.5, 9);
  {
    Id file(H5Fopen((dir_ / SnapshotWriter::piece_name(1, 2)).c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    EXPECT_EQ(scalar_attribute<std::int64_t>(file, "rank", H5T_NATIVE_INT64), 2);
    EXPECT_EQ(scalar_attribute<std::int64_t>(file, "ranks", H5T_NATIVE_INT64), 3);
    EXPECT_EQ(scalar_attribute<std::int64_t>(file, "particle_count", H5T_NATIVE_INT64), 0);
  }
  // The index: a temporal collection of spatial collections, one Uniform grid per rank that has
  // particles, each pointing at its own file.
  const auto xml = read_xdmf();
  const XmlNode& collection = xml->one("Domain").one("Grid");
  EXPECT_EQ(collection.attr("CollectionType"), "Temporal");
  const auto times = collection.all("Grid");
  ASSERT_EQ(times.size(), 2u);
  const std::vector<std::vector<std::size_t>> counts = {{5, 3, 2}, {4, 6}};
  const double time_values[2] = {0.5, 1.5};
  for (std::size_t t = 0; t < 2; ++t) {
    const XmlNode& spatial = *times[t];
    EXPECT_EQ(spatial.attr("GridType"), "Collection");
    EXPECT_EQ(spatial.attr("CollectionType"), "Spatial");
    EXPECT_EQ(std::strtod(spatial.one("Time").attr("Value").c_str(), nullptr), time_values[t]);
    const auto pieces = spatial.all("Grid");
    ASSERT_EQ(pieces.size(), counts[t].size());
    for (std::size_t r = 0; r < pieces.size(); ++r) {
      const XmlNode& grid = *pieces[r];
      EXPECT_EQ(grid.attr("GridType"), "Uniform");
      EXPECT_EQ(grid.one("Topology").attr("NumberOfElements"), std::to_string(counts[t][r]));
      EXPECT_EQ(trim(grid.one("Geometry").one("DataItem").text),
                SnapshotWriter::piece_name(t, static_cast<int>(r)) + ":/position");
      EXPECT_EQ(grid.all("Attribute").size(), 7u);
      EXPECT_TRUE(fs::exists(dir_ / SnapshotWriter::piece_name(t, static_cast<int>(r))));
    }
  }
}
