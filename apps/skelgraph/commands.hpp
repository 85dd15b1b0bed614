#pragma once
// Each subcommand registers itself on the CLI11 app. main.cpp only lists them.

#include <CLI/CLI.hpp>

namespace skelgraph::cli {

void registerBuildCommand(CLI::App& app);
void registerTileCommand(CLI::App& app);
void registerGenCommand(CLI::App& app);
void registerReplayCommand(CLI::App& app);
void registerDemoCommand(CLI::App& app);
void registerPlanCommand(CLI::App& app);
void registerEvalCommand(CLI::App& app);
void registerParamsCommand(CLI::App& app);
void registerViewCommand(CLI::App& app);
void registerRenderCommand(CLI::App& app);
void registerExportCommand(CLI::App& app);
void registerInfoCommand(CLI::App& app);

}  // namespace skelgraph::cli
