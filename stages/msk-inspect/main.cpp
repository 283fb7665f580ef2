// msk-inspect FILE: prints an artefact's schema, status, provenance and a
// per-dataset summary, or checks a JSON config against its schema.
// --validate: exit 0 when valid, 2 with the reason otherwise.
#include <iostream>

#include "pipeline/core/error.h"
#include "pipeline/core/experiment.h"
#include "pipeline/io/inspect.h"
#include "pipeline/io/schema_docs.h"
#include "stages/common/stage_main.h"

int main(int argc, char** argv) {
  std::string file, schema, stage_config;
  bool validate = false, json = false, schema_docs = false;
  return msk::stage::Main(
      argc, argv, {"msk-inspect", "Describe or validate an msk artefact (HDF5) or config (JSON)"},
      [&](CLI::App& app) {
        app.add_option("FILE", file, "artefact (.h5) or config (.json)");
        app.add_flag("--schema-docs", schema_docs, "print docs/artefacts.md (generated from schemas/)");
        app.add_flag("--validate", validate, "only check: exit 0 if valid, 2 with the reason otherwise");
        app.add_option("--schema", schema, "schema name for a JSON file (default: detect)");
        app.add_flag("--json", json, "print the report as JSON");
        app.add_option("--stage-config", stage_config,
                       "print the experiment sections STAGE reads, as canonical JSON (FILE is an experiment)");
      },
      [&] {
        if (schema_docs) {
          std::cout << msk::io::ArtefactSchemasMarkdown();
          return;
        }
        if (file.empty()) throw msk::InputError("", "FILE", "a file to inspect is required");
        if (!stage_config.empty()) {
          const msk::Experiment e = msk::LoadExperiment(file);
          std::cout << msk::StageConfig(e, stage_config).dump() << "\n";
          return;
        }
        const msk::io::InspectReport report = msk::io::InspectFile(file, schema);
        if (validate) {
          if (!report.problems.empty()) {
            std::string what = "invalid " + (report.schema.empty() ? std::string("file") : report.schema) + ": " +
                               report.problems.front();
            for (size_t i = 1; i < report.problems.size(); ++i) what += "\n  " + report.problems[i];
            throw msk::InputError(file, "", what);
          }
          std::cout << file << ": valid " << report.schema << "\n";
          return;
        }
        if (json) {
          nlohmann::json j = {{"file", report.file}, {"format", report.format}, {"schema", report.schema},
                              {"summary", report.summary}, {"problems", report.problems},
                              {"valid", report.problems.empty()}};
          std::cout << j.dump(2) << "\n";
        } else {
          std::cout << msk::io::FormatReport(report);
        }
      });
}
