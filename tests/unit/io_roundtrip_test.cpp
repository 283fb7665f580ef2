// Write → read round trip for every artefact schema in schemas/ (driven by
// the schema itself, so a new schema is covered without new test code).
#include <gtest/gtest.h>

#include <fstream>

#include "pipeline/core/sha256.h"
#include "pipeline/io/artefact_reader.h"
#include "pipeline/io/artefact_writer.h"
#include "pipeline/io/hdf5_store.h"
#include "tests/common/synthetic_artefact.h"
#include "tests/common/temp_dir.h"

namespace msk::io {
namespace {

Provenance TestProvenance(const std::string& input_file) {
  Provenance p;
  p.tool = "io-roundtrip-test";
  p.config = {{"answer", 42}, {"nested", {{"list", {1, 2, 3}}}}};
  p.seed = 12345;
  p.inputs.push_back(DescribeInput("model", input_file));
  return p;
}

class RoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(RoundTrip, EveryDatasetAndAttributeSurvives) {
  testing::TempDir dir;
  const std::string input = dir / "input.json";
  { std::ofstream(input) << "{\"x\": 1}"; }
  const std::string out = dir / (GetParam() + ".h5");
  ArtefactWriter w(GetParam(), out, TestProvenance(input));
  testing::FillArtefact(w, /*samples=*/300, /*numbered=*/3);
  w.Commit();
  ASSERT_TRUE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(out + ".partial"));

  ArtefactReader r(out, GetParam());
  EXPECT_EQ(r.status(), "complete");
  EXPECT_EQ(r.seed(), 12345u);
  EXPECT_EQ(r.config()["nested"]["list"][2], 3);
  ASSERT_EQ(r.inputs().size(), 1u);
  EXPECT_EQ(r.inputs()[0].sha256, Sha256OfFile(input));
  EXPECT_NE(r.created_by().find("io-roundtrip-test"), std::string::npos);

  // Compare with an independent write of the same content, kept in memory.
  ArtefactWriter again(GetParam(), dir / "again.h5", TestProvenance(input));
  testing::FillArtefact(again, 300, 3);
  again.Commit();
  const ArtefactTree a = LoadHdf5(out), b = LoadHdf5(dir / "again.h5");
  ASSERT_EQ(a.datasets().size(), b.datasets().size());
  for (const auto& [path, d] : a.datasets()) {
    const Dataset* e = b.find(path);
    ASSERT_NE(e, nullptr) << path;
    EXPECT_EQ(d.dims, e->dims) << path;
    EXPECT_EQ(d.f64, e->f64) << path;
    EXPECT_EQ(d.i64, e->i64) << path;
    EXPECT_EQ(d.str, e->str) << path;
    EXPECT_EQ(d.units, e->units) << path;
  }
  // Matrices come back with the shape and values they were written with.
  for (const auto& g : r.schema().groups) {
    for (const auto& ds : g.datasets) {
      if (ds.dtype != DType::kFloat64 || ds.dims.size() != 2) continue;
      const std::string parent = g.variable.empty() ? g.path : g.instance_path(testing::SyntheticInstances(g, 3)[0]);
      if (!r.Has(JoinPath(parent, ds.name))) continue;
      const Eigen::MatrixXd m = r.Matrix(JoinPath(parent, ds.name));
      ASSERT_GT(m.size(), 0);
      EXPECT_DOUBLE_EQ(m(m.rows() - 1, m.cols() - 1),
                       testing::SyntheticValue(ds, static_cast<std::uint64_t>(m.size() - 1)));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllSchemas, RoundTrip, ::testing::ValuesIn(ArtefactKinds()),
                         [](const auto& info) { return info.param; });

TEST(RoundTripCoverage, TheDesignArtefactsHaveSchemas) {
  const auto kinds = ArtefactKinds();
  for (const char* k : {"movements", "activations", "synergies", "trials", "nmf"})
    EXPECT_NE(std::find(kinds.begin(), kinds.end(), k), kinds.end()) << k;
}

TEST(Hdf5Store, TimeSeriesAreChunkedAndCompressed) {
  testing::TempDir dir;
  ArtefactTree t;
  Dataset d;
  d.dims = {16, 10000};
  d.f64.assign(160000, 0.25);
  d.units = "1";
  t.put("/x", d);
  SaveHdf5(t, dir / "c.h5");
  // 1.28 MB of doubles; deflate must shrink a constant matrix dramatically.
  EXPECT_LT(std::filesystem::file_size(dir / "c.h5"), 100000u);
  EXPECT_EQ(LoadHdf5(dir / "c.h5").find("/x")->f64, d.f64);
}

}  // namespace
}  // namespace msk::io
