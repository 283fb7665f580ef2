// sha256 (OpenSSL) against published test vectors, provenance of JSON
// sections, and atomic file replacement.
#include <gtest/gtest.h>

#include <fstream>

#include "pipeline/core/atomic_file.h"
#include "pipeline/core/error.h"
#include "pipeline/core/provenance.h"
#include "pipeline/core/require.h"
#include "pipeline/core/sha256.h"
#include "tests/common/temp_dir.h"

namespace msk {
namespace {

TEST(Sha256, FipsTestVectors) {
  // FIPS 180-2 appendix B.1 and the empty message.
  EXPECT_EQ(Sha256OfString("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256OfString(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256OfString("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Sha256, FileEqualsStringAcrossBufferBoundaries) {
  testing::TempDir dir;
  std::string big(200000, 'x');
  for (size_t i = 0; i < big.size(); ++i) big[i] = static_cast<char>('a' + i % 26);
  std::ofstream(dir / "big.bin", std::ios::binary) << big;
  EXPECT_EQ(Sha256OfFile(dir / "big.bin"), Sha256OfString(big));
  EXPECT_THROW(Sha256OfFile(dir / "missing"), InputError);
}

TEST(Provenance, SectionDigestIsCanonical) {
  testing::TempDir dir;
  std::ofstream(dir / "a.json") << R"({"cmc": {"kp": 100, "kv": 20}, "x": 1})";
  std::ofstream(dir / "b.json") << R"({"x": 2,
     "cmc": {"kv": 20,   "kp": 100}})";
  EXPECT_EQ(DescribeInput("e", dir / "a.json", "/cmc").sha256, DescribeInput("e", dir / "b.json", "/cmc").sha256);
  EXPECT_NE(DescribeInput("e", dir / "a.json").sha256, DescribeInput("e", dir / "b.json").sha256);
  EXPECT_THROW(DescribeInput("e", dir / "a.json", "/nope"), InputError);
  const auto inputs = InputsFromJson(InputsToJson({DescribeInput("e", dir / "a.json", "/cmc")}), "f");
  ASSERT_EQ(inputs.size(), 1u);
  EXPECT_EQ(inputs[0].section, "/cmc");
}

TEST(AtomicFile, FailedWriteLeavesTargetUntouchedAndNoTemporary) {
  testing::TempDir dir;
  const std::string target = dir / "out.txt";
  WriteTextAtomically(target, "first");
  EXPECT_THROW(WriteFileAtomically(target,
                                   [](const std::string& tmp) {
                                     std::ofstream(tmp) << "half";
                                     throw NumericalError("died mid-write");
                                   }),
               NumericalError);
  std::ifstream in(target);
  std::string content;
  in >> content;
  EXPECT_EQ(content, "first");
  size_t files = 0;
  for (auto& e : std::filesystem::directory_iterator(dir.path())) files += e.is_regular_file();
  EXPECT_EQ(files, 1u);
}

TEST(AtomicFile, AMissingOrUnwritableDirectoryIsAnInputErrorAndNothingIsCreated) {
  testing::TempDir dir;
  const std::string missing = dir / "no_such_dir/out.txt";
  try {
    WriteTextAtomically(missing, "x");
    ADD_FAILURE() << "wrote into a missing directory";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(dir / "no_such_dir"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "no_such_dir"));
  // /sys accepts no new file, even from root (a chmod 0555 directory does not stop root).
  EXPECT_THROW(RequireWritableOutput("/sys/out.h5"), InputError);
  EXPECT_NO_THROW(RequireWritableOutput(dir / "out.h5"));
  EXPECT_TRUE(std::filesystem::is_empty(dir.path())) << "the probe file is removed";
}

}  // namespace
}  // namespace msk
