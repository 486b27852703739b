/**
 * @file   LeavenCommand.h
 * @brief  a subcommand of `leaven`: one Leaven filter, its options, and the run read -> filter ->
 * write
 *
 * Each subcommand is a Command. Command does what all share: the INPUT
 * argument and -o/--output, --quiet, the checks made before any work (the
 * output's format and folder), reading the mesh with vtkLeavenMeshReader,
 * running the filter with a progress bar, writing with the Leaven writers
 * (vtkLeavenParticleWriter, or vtkLeavenImageWriter for an image), the exit
 * codes and the summary line.
 *
 * FilterCommand<F> adds the filter F, freshly constructed, and an Options<F>
 * binder: an option is declared with the filter's getter and setter, so its
 * default is whatever the filter holds at start-up (the filters take theirs
 * from the core's options: one source of truth), shown in --help, and the
 * value given is set on the filter and read back; a value the filter would
 * clamp is refused with the range the filter accepts.
 *
 * A new subcommand is a FilterCommand<F> subclass with BindOptions() (one
 * line per property) and Describe() (the summary), plus one line in
 * MakeCommands() (LeavenCommands.cxx).
 */

#ifndef LeavenCommand_h
#define LeavenCommand_h

#include "vtkLeavenAlgorithm.h"
#include "vtkNew.h"
#include "vtkSmartPointer.h"

#include <CLI/CLI.hpp>

#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

class vtkAlgorithm;
class vtkAlgorithmOutput;
class vtkDataObject;

namespace leaven
{
namespace cli
{

/// A bad option value: exit code 2, like a parse error.
class UsageError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// The shortest text that reads back as \p value.
std::string FormatNumber(double value);
std::string FormatNumber(long long value);
inline std::string FormatNumber(int value)
{
  return FormatNumber(static_cast<long long>(value));
}
/// 1234567 -> "1,234,567".
std::string FormatCount(long long value);

/// What a filter makes, and so which writer writes it.
enum class OutputKind
{
  Particles, ///< vtkPolyData: vtkLeavenParticleWriter
  Image      ///< vtkImageData: vtkLeavenImageWriter
};

/// Declares the options of one filter instance on one subcommand.
template<class F>
class Options
{
public:
  Options(CLI::App& app, F* filter)
    : App(app)
    , Filter(filter)
  {
  }

  /// A number property; \p typeName says what it is (LENGTH, FACTOR, N, ...).
  template<class Get, class Set>
  CLI::Option* Number(const std::string& names, Get get, Set set, const std::string& typeName,
    const std::string& help)
  {
    using T = ValueOf<Get>;
    auto value = std::make_shared<T>((this->Filter->*get)());
    CLI::Option* option = this->App.add_option(names, *value, help);
    option->type_name(typeName)->default_str(FormatNumber(*value));
    F* filter = this->Filter;
    this->Appliers.push_back(
      [=]()
      {
        if (option->count() == 0)
        {
          return;
        }
        (filter->*set)(*value);
        const T taken = (filter->*get)();
        if (!(taken == *value))
        {
          throw UsageError(OutOfRange(option, filter, get, set));
        }
      });
    return option;
  }

  /// An on/off property: --name turns it on, --no-name off; the help shows the default.
  template<class Get, class Set>
  CLI::Option* Flag(const std::string& name, Get get, Set set, const std::string& help)
  {
    const bool initial = (this->Filter->*get)() != 0;
    auto value = std::make_shared<bool>(initial);
    CLI::Option* option = this->App.add_flag(name + ",!--no-" + name.substr(2), *value, help);
    option->option_text(initial ? "(on)" : "(off)");
    F* filter = this->Filter;
    this->Appliers.push_back(
      [=]()
      {
        if (option->count() > 0)
        {
          (filter->*set)(*value ? 1 : 0);
        }
      });
    return option;
  }

  /// An enumeration property: one of the named \p choices.
  template<class Get, class Set>
  CLI::Option* Choice(const std::string& names, Get get, Set set,
    const std::vector<std::pair<std::string, int>>& choices, const std::string& help)
  {
    auto value = std::make_shared<int>((this->Filter->*get)());
    std::string current;
    std::string known;
    for (const auto& choice : choices)
    {
      known += (known.empty() ? "" : "|") + choice.first;
      if (choice.second == *value && current.empty())
      {
        current = choice.first;
      }
    }
    CLI::Option* option = this->App.add_option(names, *value, help);
    // Names to numbers, case-insensitively; anything else is refused with the list.
    option->transform(CLI::Validator(
      [choices, known](std::string& input) -> std::string
      {
        const std::string lower = CLI::detail::to_lower(input);
        for (const auto& choice : choices)
        {
          if (lower == choice.first)
          {
            input = std::to_string(choice.second);
            return "";
          }
        }
        return "'" + input + "' is not one of " + known;
      },
      "", ""));
    option->option_text(known + "=" + current);
    F* filter = this->Filter;
    this->Appliers.push_back(
      [=]()
      {
        if (option->count() > 0)
        {
          (filter->*set)(*value);
        }
      });
    return option;
  }

  /// Something else to do after parsing (obstacles, vector properties, ...).
  void Then(std::function<void()> apply) { this->Appliers.push_back(std::move(apply)); }

  /// Sets every given value on the filter. \throw UsageError for a value it does not take.
  void Apply()
  {
    for (const auto& apply : this->Appliers)
    {
      apply();
    }
  }

  CLI::App& GetApp() { return this->App; }
  F* GetFilter() { return this->Filter; }

private:
  /// The type a getter of F returns (VTK's getters may or may not be const).
  template<class Get>
  using ValueOf = std::decay_t<decltype((std::declval<F&>().*std::declval<Get>())())>;

  /// "--radius -1: out of range; the accepted range is [1e-09, 1.79769e+308]", the
  /// range found by setting the extremes and reading back what the filter kept.
  template<class Get, class Set>
  static std::string OutOfRange(CLI::Option* option, F* filter, Get get, Set set)
  {
    using T = ValueOf<Get>;
    const std::string given = option->results().empty() ? "" : option->results().front();
    const std::string name =
      option->get_lnames().empty() ? option->get_name() : "--" + option->get_lnames().front();
    (filter->*set)(std::numeric_limits<T>::lowest());
    const T low = (filter->*get)();
    (filter->*set)(std::numeric_limits<T>::max());
    const T high = (filter->*get)();
    if (!(low <= high))
    {
      return name + " " + given + ": not accepted";
    }
    const bool nan = given.find_first_of("nN") != std::string::npos &&
                     given.find_first_of("aA") != std::string::npos;
    if (nan)
    {
      return name + " " + given + ": not a number";
    }
    // VTK's clamps use VTK_DOUBLE_MAX (1e299) or the type's limits as "no bound".
    const bool noLow =
      static_cast<double>(low) <= -1e299 || low == std::numeric_limits<T>::lowest();
    const bool noHigh = static_cast<double>(high) >= 1e299 || high == std::numeric_limits<T>::max();
    const std::string range = noHigh ? "at least " + FormatNumber(low)
                              : noLow
                                ? "at most " + FormatNumber(high)
                                : "in [" + FormatNumber(low) + ", " + FormatNumber(high) + "]";
    return name + " " + given + ": out of range; it must be " + range;
  }

  CLI::App& App;
  F* Filter;
  std::vector<std::function<void()>> Appliers;
};

/// A subcommand: what every one shares.
class Command
{
public:
  virtual ~Command();

  const std::string& GetName() const { return this->Name; }
  /// Adds the subcommand and its options to \p app.
  void Register(CLI::App& app);
  /// True when the user chose this subcommand.
  bool WasChosen() const;
  /// Runs it; returns the exit code (0 success, 1 failure, 2 bad usage, 130 interrupted).
  int Run();

  /// The unit of \p output's lengths in words ("input units", ...), from its field data.
  static std::string LengthUnitOf(vtkDataObject* output);

protected:
  Command(std::string name, std::string description, OutputKind kind);

  /// The filter to run.
  virtual vtkAlgorithm* GetFilter() = 0;
  /// Declares the filter's options on \p app.
  virtual void AddOptions(CLI::App& app) = 0;
  /// Sets the parsed values on the filter. \throw UsageError.
  virtual void ApplyOptions() = 0;
  /// Feeds the filter: the mesh on port 0 (more, e.g. obstacles, in subclasses).
  virtual void ConnectInputs(vtkAlgorithmOutput* mesh);
  /// The result in a few words: "N particles, spacing S (unit)".
  virtual std::string Describe(vtkDataObject* output) = 0;

  /// Reads \p path with vtkLeavenMeshReader. \throw std::runtime_error with the reader's message.
  static vtkSmartPointer<vtkAlgorithm> ReadMesh(
    const std::string& path, bool requireSurface = true);
  /// Whether INPUT must be a surface (a particle file for `quality`).
  virtual bool InputIsSurface() const { return true; }

  /// The options shared by every Leaven filter: --normalize, --scale, --output-frame.
  template<class F>
  static void BindPreparation(Options<F>& options);

private:
  void CheckOutput() const;
  int Execute();

  std::string Name;
  std::string Description;
  OutputKind Kind;
  CLI::App* Sub = nullptr;
  std::string Input;
  std::string Output;
  bool Quiet = false;
};

/// A subcommand running filter F.
template<class F>
class FilterCommand : public Command
{
protected:
  using Command::Command;
  using Filter = F;

  /// Declares F's own options (the preparation ones are declared already).
  virtual void BindOptions(Options<F>& options) = 0;

  vtkAlgorithm* GetFilter() override { return this->TheFilter; }
  F* GetTypedFilter() { return this->TheFilter; }

  void AddOptions(CLI::App& app) override
  {
    this->Binder = std::make_unique<Options<F>>(app, this->TheFilter.GetPointer());
    this->BindOptions(*this->Binder);
    if constexpr (std::is_base_of_v<vtkLeavenAlgorithm, F>)
    {
      BindPreparation(*this->Binder); // a mesh filter's preparation (not Sampling Quality)
    }
  }
  void ApplyOptions() override { this->Binder->Apply(); }

private:
  vtkNew<F> TheFilter;
  std::unique_ptr<Options<F>> Binder;
};

//------------------------------------------------------------------------------
template<class F>
void Command::BindPreparation(Options<F>& options)
{
  using A = vtkLeavenAlgorithm;
  options.Flag("--normalize", &A::GetNormalizeMesh, &A::SetNormalizeMesh,
    "centre the mesh's bounding box and scale its longest side to 1 first; lengths are then "
    "fractions of that side");
  auto scale = std::make_shared<std::vector<double>>();
  F* filter = options.GetFilter();
  const double* s = filter->GetScale();
  CLI::Option* option = options.GetApp().add_option("--scale", *scale,
    "per-axis factors applied after the normalisation: one for all axes, or three (X Y Z); "
    "each > 0");
  option->expected(1, 3)->type_name("X [Y Z]")->default_str(
    s[0] == s[1] && s[1] == s[2]
      ? FormatNumber(s[0])
      : FormatNumber(s[0]) + " " + FormatNumber(s[1]) + " " + FormatNumber(s[2]));
  options.Then(
    [=]()
    {
      if (scale->empty())
      {
        return;
      }
      if (scale->size() == 2)
      {
        throw UsageError("--scale takes one factor or three (X Y Z), not two");
      }
      const std::vector<double>& v = *scale;
      filter->SetScale(v[0], v.size() == 3 ? v[1] : v[0], v.size() == 3 ? v[2] : v[0]);
    });
  options.Choice("--output-frame", &A::GetOutputFrame, &A::SetOutputFrame,
    { { "input", A::INPUT_UNITS }, { "prepared", A::PREPARED } },
    "write the result in the input's coordinates (input) or in the prepared frame "
    "(normalised and scaled)");
  options.Number("--memory-limit", &A::GetMemoryLimit, &A::SetMemoryLimit, "MB",
    "memory the filter may use, in megabytes; above its estimate it stops with an error. 0: "
    "half of the memory this process may use");
}

} // namespace cli
} // namespace leaven

#endif
