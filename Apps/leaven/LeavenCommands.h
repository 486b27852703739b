/**
 * @file   LeavenCommands.h
 * @brief  the list of `leaven`'s subcommands
 */

#ifndef LeavenCommands_h
#define LeavenCommands_h

#include <memory>
#include <vector>

namespace leaven
{
namespace cli
{

class Command;

/// One instance of every subcommand, in the order --help lists them.
std::vector<std::unique_ptr<Command>> MakeCommands();

} // namespace cli
} // namespace leaven

#endif
