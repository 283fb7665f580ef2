// docs/artefacts.md, generated from the artefact schema tables (so the docs
// cannot drift from what the writer and reader enforce).
#pragma once

#include <string>

namespace msk::io {

// Markdown describing every artefact kind in schemas/.
std::string ArtefactSchemasMarkdown();

}  // namespace msk::io
