#include "cli_common.hpp"
#include "commands.hpp"

#include "skelgraph/params.hpp"

#include <iostream>
#include <memory>

namespace skelgraph::cli {

namespace {

struct ParamsArgs {
  std::string preset;
  bool markdown = false;
};

void runParams(const ParamsArgs& args) {
  const SkeletonParams values = args.preset.empty() ? SkeletonParams{} : preset(args.preset);
  const auto texts = paramValuesJson(values);
  const auto& table = paramTable();
  if (args.markdown) {
    // The README's parameter table is this output (tests/test_cli.cpp keeps them in sync).
    std::cout << "| parameter | type | default | allowed | meaning |\n|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < table.size(); ++i) {
      std::cout << "| `" << table[i].name << "` | " << table[i].type << " | " << texts[i].second
                << (table[i].unit.empty() ? "" : " " + table[i].unit) << " | "
                << formatRange(table[i]) << " | " << table[i].doc << " |\n";
    }
    std::cout << "\nPresets:\n\n";
    for (const auto& name : presetNames()) {
      std::cout << "- `" << name << "`: " << presetDescription(name) << "\n";
    }
    return;
  }
  for (std::size_t i = 0; i < table.size(); ++i) {
    std::cout << table[i].name << " = " << texts[i].second
              << (table[i].unit.empty() ? "" : " " + table[i].unit) << "    # "
              << formatRange(table[i]) << ": " << table[i].doc << "\n";
  }
}

}  // namespace

void registerParamsCommand(CLI::App& app) {
  auto args = std::make_shared<ParamsArgs>();
  CLI::App* cmd =
      app.add_subcommand("params",
                         "List every parameter with its value, allowed range and meaning.\n"
                         "Example: skelgraph params --preset indoor_corridor");
  cmd->add_option("--preset", args->preset, "show this preset's values");
  cmd->add_flag("--markdown", args->markdown, "print the README's Markdown table");
  cmd->callback([args] { runParams(*args); });
}

}  // namespace skelgraph::cli
