// msk-inspect and the shared CLI conventions (docs/design.md §5): --help and
// --version, exit codes 0/2, messages naming the file and the field.
#include <gtest/gtest.h>

#include <fstream>

#include "pipeline/core/json_config.h"
#include "pipeline/io/artefact_writer.h"
#include "pipeline/io/hdf5_store.h"
#include "tests/common/run_tool.h"
#include "tests/common/synthetic_artefact.h"
#include "tests/common/temp_dir.h"

namespace msk {
namespace {

const std::string kPaper = std::string(MSK_SOURCE_DIR) + "/datasets/experiments/paper.json";

TEST(Cli, HelpAndVersion) {
  testing::TempDir dir;
  auto help = testing::RunTool("msk-inspect", {"--help"}, dir.path());
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--validate"), std::string::npos);
  auto version = testing::RunTool("msk-inspect", {"--version"}, dir.path());
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_NE(version.out.find("msk-inspect msk "), std::string::npos) << version.out;
  auto unknown = testing::RunTool("msk-inspect", {"--frobnicate", kPaper}, dir.path());
  EXPECT_EQ(unknown.exit_code, 2);
}

TEST(Cli, InspectDescribesAnArtefact) {
  testing::TempDir dir;
  Provenance p;
  p.tool = "test";
  p.inputs = {DescribeInput("experiment", kPaper, "/cmc")};
  p.seed = 5;
  io::ArtefactWriter w("synergies", dir / "s.h5", p);
  testing::FillArtefact(w, 30);
  w.Commit();
  auto r = testing::RunTool("msk-inspect", {dir / "s.h5"}, dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for (const char* expect : {"msk.synergies", "status:   \"complete\"", "/W_C", "[16,2]", "[1]", "min ", "experiment",
                             "valid:   yes"})
    EXPECT_NE(r.out.find(expect), std::string::npos) << expect << "\n" << r.out;
  auto v = testing::RunTool("msk-inspect", {"--validate", dir / "s.h5"}, dir.path());
  EXPECT_EQ(v.exit_code, 0) << v.err;
  auto j = testing::RunTool("msk-inspect", {"--json", dir / "s.h5"}, dir.path());
  EXPECT_EQ(nlohmann::json::parse(j.out)["valid"], true);
}

struct BadCase {
  std::string name;
  std::function<std::string(const testing::TempDir&)> make;  // returns the file to validate
  std::string message;
};
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class InspectValidateRejects : public ::testing::TestWithParam<BadCase> {};

TEST_P(InspectValidateRejects, Exit2NamingFileAndReason) {
  testing::TempDir dir;
  const std::string file = GetParam().make(dir);
  auto r = testing::RunTool("msk-inspect", {"--validate", file}, dir.path());
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(GetParam().message), std::string::npos) << r.err;
}

std::string EditedPaper(const testing::TempDir& d, const std::function<void(nlohmann::json&)>& edit) {
  nlohmann::json doc = ReadJsonFile(kPaper);
  edit(doc);
  std::ofstream(d / "exp.json") << doc.dump();
  return d / "exp.json";
}

std::string CorruptArtefact(const testing::TempDir& d, const std::function<void(io::ArtefactTree&)>& edit) {
  Provenance p;
  p.tool = "test";
  io::ArtefactWriter w("movements", d / "m.h5", p);
  testing::FillArtefact(w, 20);
  w.Commit();
  io::ArtefactTree t = io::LoadHdf5(d / "m.h5");
  edit(t);
  io::SaveHdf5(t, d / "m.h5");
  return d / "m.h5";
}

const BadCase kCases[] = {
    {"Missing", [](const testing::TempDir& d) { return d / "nope.h5"; }, "cannot open file"},
    {"Garbage", [](const testing::TempDir& d) { std::ofstream(d / "g.bin") << "\x01\x02garbage"; return d / "g.bin"; },
     "neither an HDF5 artefact nor a JSON config"},
    {"UnknownKey", [](const testing::TempDir& d) { return EditedPaper(d, [](auto& j) { j["cmc"]["gain"] = 1; }); },
     "/cmc/gain: unknown key"},
    {"OutOfRange", [](const testing::TempDir& d) { return EditedPaper(d, [](auto& j) { j["ilc"]["trials"] = 0; }); },
     "/ilc/trials"},
    {"CrossField",
     [](const testing::TempDir& d) { return EditedPaper(d, [](auto& j) { j["dysfunction_sets"]["2"] = {"FCU"}; }); },
     "/dysfunction_sets/2"},
    {"ArtefactNaN",
     [](const testing::TempDir& d) {
       return CorruptArtefact(d, [](io::ArtefactTree& t) {
         io::Dataset x = *t.find("/movements/theta_x/q_d");
         x.f64[2] = std::nan("");
         t.put("/movements/theta_x/q_d", x);
       });
     },
     "/movements/theta_x/q_d: contains NaN"},
    {"ArtefactWrongDims",
     [](const testing::TempDir& d) {
       return CorruptArtefact(d, [](io::ArtefactTree& t) {
         io::Dataset x = *t.find("/pose_names");
         x.dims = {5};
         x.str.pop_back();
         t.put("/pose_names", x);
       });
     },
     "n_pose must be 6, found 5"},
};

INSTANTIATE_TEST_SUITE_P(Cases, InspectValidateRejects, ::testing::ValuesIn(kCases),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace msk
