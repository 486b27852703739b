// leaven: the command-line tool. `leaven surface|grid|bluenoise|sdf INPUT -o OUTPUT [options]`;
// `leaven SUBCOMMAND --help` lists a subcommand's options with their defaults.
// Exit codes: 0 success, 1 failure (input, sampling, output), 2 bad usage, 130 interrupted.

#include "LeavenCommand.h"
#include "LeavenCommands.h"
#include "LeavenDiagnostics.h"

#include <CLI/CLI.hpp>

#include <cstdio>

#ifndef LEAVEN_VERSION
#define LEAVEN_VERSION "unknown"
#endif

int main(int argc, char** argv)
{
  namespace lc = leaven::cli;
  lc::Diagnostics::Install();
  lc::InstallInterruptHandlers();

  CLI::App app("Leaven: triangle meshes into particles. The output overlays the input: lengths "
               "are in the input's units unless --normalize is given.",
    "leaven");
  app.set_version_flag("--version", "leaven " LEAVEN_VERSION);
  app.require_subcommand(1, 1);
  app.get_formatter()->column_width(36);
  app.footer("Run `leaven SUBCOMMAND --help` for a subcommand's options. Exit status: 0 success, "
             "1 failure (nothing written), 2 bad usage, 130 interrupted.");

  std::vector<std::unique_ptr<lc::Command>> commands = lc::MakeCommands();
  for (const auto& command : commands)
  {
    command->Register(app);
  }

  try
  {
    app.parse(argc, argv);
  }
  catch (const CLI::CallForHelp& e)
  {
    return app.exit(e);
  }
  catch (const CLI::CallForAllHelp& e)
  {
    return app.exit(e);
  }
  catch (const CLI::CallForVersion& e)
  {
    return app.exit(e);
  }
  catch (const CLI::ParseError& e)
  {
    std::fprintf(stderr, "leaven: %s\nRun `leaven --help` or `leaven SUBCOMMAND --help`.\n",
      e.what());
    return 2;
  }

  for (const auto& command : commands)
  {
    if (command->WasChosen())
    {
      return command->Run();
    }
  }
  return 2; // require_subcommand(1, 1) makes this unreachable
}
