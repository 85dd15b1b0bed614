// skelgraph: command-line front end. It parses, calls the library, and reports; every
// command lives in its own cmd_*.cpp.

#include "cli_common.hpp"
#include "commands.hpp"

#include <exception>
#include <iostream>

int main(int argc, char** argv) {
  namespace cli = skelgraph::cli;
  CLI::App app{"skelgraph " SKELGRAPH_VERSION
               ": sparse topological skeleton graphs of 3D free space, and planning on them"};
  app.require_subcommand(1);
  app.set_version_flag("--version", SKELGRAPH_VERSION);
  bool quiet = false, verbose = false;
  app.add_flag("-q,--quiet", quiet, "print nothing but errors");
  app.add_flag("-v,--verbose", verbose, "print more detail (statistics, file reports)");
  app.parse_complete_callback([&] {
    cli::verbosity() = quiet ? cli::Verbosity::Quiet
                             : (verbose ? cli::Verbosity::Verbose : cli::Verbosity::Normal);
  });
  cli::registerBuildCommand(app);
  cli::registerTileCommand(app);
  cli::registerGenCommand(app);
  cli::registerReplayCommand(app);
  cli::registerDemoCommand(app);
  cli::registerPlanCommand(app);
  cli::registerEvalCommand(app);
  cli::registerParamsCommand(app);
  cli::registerViewCommand(app);
  cli::registerRenderCommand(app);
  cli::registerExportCommand(app);
  cli::registerInfoCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "skelgraph: error: " << cli::parseErrorMessage(app, e) << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "skelgraph: error: " << cli::errorMessage(e) << "\n";
    return 2;
  }
  return 0;
}
