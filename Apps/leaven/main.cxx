// leaven: the command-line tool. `leaven surface|grid|bluenoise|sdf|quality INPUT -o OUTPUT
// [options]`; `leaven SUBCOMMAND --help` lists a subcommand's options with their defaults. Exit
// codes: 0 success, 1 failure (input, sampling, output), 2 bad usage, 130 interrupted.

#include "LeavenCommand.h"
#include "LeavenCommands.h"
#include "LeavenDiagnostics.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <string>

#ifndef LEAVEN_VERSION
#define LEAVEN_VERSION "unknown"
#endif

namespace
{
/// CLI11's help, without the "{false}" it writes after a --no-NAME flag.
class HelpFormatter : public CLI::Formatter
{
public:
  std::string make_option_name(const CLI::Option* option, bool positional) const override
  {
    std::string name = CLI::Formatter::make_option_name(option, positional);
    for (auto open = name.find('{'); open != std::string::npos; open = name.find('{'))
    {
      name.erase(open, name.find('}', open) - open + 1);
    }
    return name;
  }
};
} // namespace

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
  auto formatter = std::make_shared<HelpFormatter>();
  formatter->column_width(40);
  app.formatter(formatter);
  app.footer("Run `leaven SUBCOMMAND --help` for a subcommand's options. Exit status: 0 success, "
             "1 failure (nothing written), 2 bad usage, 130 interrupted.");

  std::vector<std::unique_ptr<lc::Command>> commands = lc::MakeCommands();
  for (const auto& command : commands)
  {
    command->Register(app);
  }

  // CLI11 would say "A subcommand is required" for a misspelt one.
  std::string known;
  bool isKnown = false;
  for (const auto& command : commands)
  {
    known += (known.empty() ? "" : ", ") + command->GetName();
    isKnown = isKnown || (argc > 1 && command->GetName() == argv[1]);
  }
  if (argc > 1 && argv[1][0] != '-' && !isKnown)
  {
    std::fprintf(stderr, "leaven: unknown subcommand '%s'; known: %s (see `leaven --help`)\n",
      argv[1], known.c_str());
    return 2;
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
    std::string where = "leaven";
    for (const CLI::App* sub : app.get_subcommands())
    {
      where += " " + sub->get_name();
    }
    std::fprintf(stderr, "%s: %s (see `%s --help`)\n", where.c_str(), e.what(), where.c_str());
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
