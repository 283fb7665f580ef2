// docs/artefacts.md must be what the schemas generate (run `make docs`).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "pipeline/io/schema_docs.h"

TEST(SchemaDocs, DocsMatchSchemas) {
  std::ifstream in(std::string(MSK_SOURCE_DIR) + "/docs/artefacts.md");
  ASSERT_TRUE(in) << "docs/artefacts.md missing: run `make docs`";
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), msk::io::ArtefactSchemasMarkdown()) << "docs/artefacts.md is stale: run `make docs`";
}

TEST(SchemaDocs, EveryArtefactKindIsDocumented) {
  const std::string md = msk::io::ArtefactSchemasMarkdown();
  for (const char* kind : {"msk.movements", "msk.activations", "msk.synergies", "msk.trials", "msk.nmf"})
    EXPECT_NE(md.find(std::string("`") + kind + "`"), std::string::npos) << kind;
}
