// Table-driven: every way an artefact can be wrong gets its own message,
// naming the file and the HDF5 path (docs/design.md §3).
#include <gtest/gtest.h>

#include <fstream>
#include <functional>

#include "pipeline/core/error.h"
#include "pipeline/io/artefact_reader.h"
#include "pipeline/io/artefact_writer.h"
#include "pipeline/io/hdf5_store.h"
#include "tests/common/synthetic_artefact.h"
#include "tests/common/temp_dir.h"

namespace msk::io {
namespace {

struct Case {
  std::string name;
  std::function<void(ArtefactTree&)> corrupt;  // applied to a valid activations file
  std::string field;                           // expected InputError::field()
  std::string message;                         // expected substring of what()
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class ReaderRefuses : public ::testing::TestWithParam<Case> {};

TEST_P(ReaderRefuses, WithItsOwnMessage) {
  testing::TempDir dir;
  const std::string input = dir / "model.json";
  { std::ofstream(input) << "{}"; }
  Provenance p;
  p.tool = "test";
  p.inputs = {DescribeInput("model", input)};
  const std::string file = dir / "activations.h5";
  ArtefactWriter w("activations", file, p);
  testing::FillArtefact(w, 40);
  w.Commit();
  ArtefactTree tree = LoadHdf5(file);
  GetParam().corrupt(tree);
  SaveHdf5(tree, file);
  try {
    ArtefactReader r(file, "activations");
    FAIL() << "accepted a corrupt file";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file);
    EXPECT_EQ(e.field(), GetParam().field) << e.what();
    EXPECT_NE(std::string(e.what()).find(GetParam().message), std::string::npos) << e.what();
  }
}

void SetRoot(ArtefactTree& t, const std::string& name, AttributeValue v) { t.group("/").attributes[name] = v; }

const Case kCases[] = {
    {"WrongSchema", [](ArtefactTree& t) { SetRoot(t, "schema", std::string("msk.movements")); }, "/@schema",
     "is a \"msk.movements\" artefact, expected \"msk.activations\""},
    {"WrongVersion", [](ArtefactTree& t) { SetRoot(t, "schema_version", std::int64_t{99}); }, "/@schema_version",
     "written with schema version 99, this msk reads version 1"},
    {"Partial", [](ArtefactTree& t) { SetRoot(t, "status", std::string("partial")); }, "/@status",
     "unfinished checkpoint"},
    {"MissingDataset",
     [](ArtefactTree& t) {
       ArtefactTree copy;
       for (const auto& [p, g] : t.groups()) copy.group(p).attributes = g.attributes;
       for (const auto& [p, d] : t.datasets())
         if (p != "/movements/theta_x/A") copy.put(p, d);
       t = copy;
     },
     "/movements/theta_x/A", "missing dataset"},
    {"MissingMovement", [](ArtefactTree& t) { t.erase_group("/movements/theta_y"); }, "/movements/theta_y",
     "missing group"},
    {"WrongDims",
     [](ArtefactTree& t) {
       Dataset d = *t.find("/movements/theta_x/q");
       d.dims = {d.dims[0], 4};
       d.f64.resize(d.dims[0] * 4);
       t.put("/movements/theta_x/q", d);
     },
     "/movements/theta_x/q", "n_dof must be 5, found 4"},
    {"InconsistentSamples",
     [](ArtefactTree& t) {
       Dataset d = *t.find("/movements/theta_x/t");
       d.dims = {d.dims[0] + 1};
       d.f64.push_back(1.0);
       t.put("/movements/theta_x/t", d);
     },
     "/movements/theta_x/t", "n_samples = 41 here but 40 in"},
    {"NaN",
     [](ArtefactTree& t) {
       Dataset d = *t.find("/movements/approach/U");
       d.f64[17] = std::nan("");
       t.put("/movements/approach/U", d);
     },
     "/movements/approach/U", "contains NaN at flat index 17"},
    {"Inf",
     [](ArtefactTree& t) {
       Dataset d = *t.find("/movements/approach/q");
       d.f64[3] = INFINITY;
       t.put("/movements/approach/q", d);
     },
     "/movements/approach/q", "contains Inf at flat index 3"},
    {"OutOfRange",
     [](ArtefactTree& t) {
       Dataset d = *t.find("/movements/theta_y/A");
       d.f64[5] = 1.5;
       t.put("/movements/theta_y/A", d);
     },
     "/movements/theta_y/A", "outside [0, 1]"},
    {"WrongDtype",
     [](ArtefactTree& t) {
       Dataset d = *t.find("/muscle_names");
       Dataset f;
       f.dims = d.dims;
       f.f64.assign(d.size(), 1.0);
       f.units = "1";
       t.put("/muscle_names", f);
     },
     "/muscle_names", "dtype float64, expected string"},
    {"WrongUnits",
     [](ArtefactTree& t) {
       Dataset d = *t.find("/movements/theta_x/reserve_torque");
       d.units = "N";
       t.put("/movements/theta_x/reserve_torque", d);
     },
     "/movements/theta_x/reserve_torque", "units \"N\", expected \"N*m\""},
    {"UnknownDataset",
     [](ArtefactTree& t) {
       Dataset d;
       d.f64 = {1.0};
       t.put("/movements/theta_x/extra", d);
     },
     "/movements/theta_x/extra", "dataset not in schema"},
    {"UnknownMovement",
     [](ArtefactTree& t) { t.group("/movements/wiggle"); },
     "/movements/wiggle", "group not in schema"},
    {"MissingRootAttribute", [](ArtefactTree& t) { t.group("/").attributes.erase("seed"); }, "/@seed",
     "missing root attribute"},
};

INSTANTIATE_TEST_SUITE_P(Cases, ReaderRefuses, ::testing::ValuesIn(kCases),
                         [](const auto& info) { return info.param.name; });

TEST(ReaderRefusesFile, MissingFile) {
  try {
    ArtefactReader r("/nonexistent/activations.h5", "activations");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/activations.h5: cannot open file"), std::string::npos);
  }
}

TEST(ReaderRefusesFile, NotHdf5AndTruncated) {
  testing::TempDir dir;
  { std::ofstream(dir / "text.h5") << "hello"; }
  EXPECT_THROW(
      {
        try {
          ArtefactReader r(dir / "text.h5", "activations");
        } catch (const InputError& e) {
          EXPECT_NE(std::string(e.what()).find("not an HDF5 file"), std::string::npos);
          throw;
        }
      },
      InputError);
  Provenance p;
  p.tool = "test";
  ArtefactWriter w("activations", dir / "a.h5", p);
  testing::FillArtefact(w, 400);
  w.Commit();
  const auto size = std::filesystem::file_size(dir / "a.h5");
  std::filesystem::resize_file(dir / "a.h5", size / 2);
  try {
    ArtefactReader r(dir / "a.h5", "activations");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir / "a.h5");
    EXPECT_NE(std::string(e.what()).find("corrupt or truncated"), std::string::npos) << e.what();
  }
}

TEST(ReaderRefusesFile, ChangedInput) {
  testing::TempDir dir;
  const std::string model = dir / "model.json";
  { std::ofstream(model) << "{\"v\": 1}"; }
  Provenance p;
  p.tool = "test";
  p.inputs = {DescribeInput("model", model)};
  ArtefactWriter w("activations", dir / "a.h5", p);
  testing::FillArtefact(w, 10);
  w.Commit();
  EXPECT_NO_THROW(ArtefactReader(dir / "a.h5", "activations"));
  { std::ofstream(model) << "{\"v\": 2}"; }
  try {
    ArtefactReader r(dir / "a.h5", "activations");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "/@inputs");
    EXPECT_NE(std::string(e.what()).find("changed since"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("model"), std::string::npos) << e.what();
  }
  ReadOptions lax;
  lax.verify_inputs = false;
  EXPECT_NO_THROW(ArtefactReader(dir / "a.h5", "activations", lax));
}

TEST(ReaderRefusesFile, ArtefactMadeFromAnotherModel) {
  testing::TempDir dir;
  const std::string a = dir / "a.json", b = dir / "b.json";
  { std::ofstream(a) << "{\"model\": \"a\"}"; }
  { std::ofstream(b) << "{\"model\": \"b\"}"; }
  Provenance p;
  p.tool = "test";
  p.inputs = {DescribeInput("model", a)};
  ArtefactWriter w("activations", dir / "x.h5", p);
  testing::FillArtefact(w, 10);
  w.Commit();
  ArtefactReader r(dir / "x.h5", "activations");
  EXPECT_NO_THROW(r.RequireInput("model", a));
  try {
    r.RequireInput("model", b);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("was made from another model"), std::string::npos) << e.what();
  }
}

TEST(ReaderRefusesFile, SectionDigestIgnoresOtherSections) {
  testing::TempDir dir;
  const std::string exp = dir / "e.json";
  { std::ofstream(exp) << R"({"cmc": {"kp": 100}, "ilc": {"trials": 3}})"; }
  Provenance p;
  p.tool = "test";
  p.inputs = {DescribeInput("experiment", exp, "/cmc")};
  ArtefactWriter w("activations", dir / "x.h5", p);
  testing::FillArtefact(w, 10);
  w.Commit();
  { std::ofstream(exp) << R"({"cmc": {"kp": 100}, "ilc": {"trials": 30}})"; }
  EXPECT_NO_THROW(ArtefactReader(dir / "x.h5", "activations"));
  { std::ofstream(exp) << R"({"cmc": {"kp": 50}, "ilc": {"trials": 30}})"; }
  EXPECT_THROW(ArtefactReader(dir / "x.h5", "activations"), InputError);
}

}  // namespace
}  // namespace msk::io
