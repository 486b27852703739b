#pragma once
// Helpers shared by the filters' C++ tests (each test is its own executable
// and includes this once): a CHECK macro that counts failures, a counter of
// the warnings and errors an algorithm emits, field-data readers, and the
// smallest distance between output points.

#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkDataObject.h"
#include "vtkFieldData.h"
#include "vtkMath.h"
#include "vtkNew.h"
#include "vtkObject.h"
#include "vtkPoints.h"
#include "vtkStringArray.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <string>
#include <unordered_map>
#include <vector>

namespace
{

int failures = 0;

#define CHECK(condition, message)                                                                  \
  do                                                                                               \
  {                                                                                                \
    if (!(condition))                                                                              \
    {                                                                                              \
      std::cerr << __FILE__ << ":" << __LINE__ << ": FAILED: " << #condition << ": " << message    \
                << std::endl;                                                                      \
      ++failures;                                                                                  \
    }                                                                                              \
  } while (false)

/// The paper's workflow on a Leaven filter: lengths relative to the normalised
/// box (so an automatic length is 0.02), output in that prepared frame. The
/// defaults (input units) have tests of their own.
template<class Filter>
void UsePaperWorkflow(Filter* filter)
{
  filter->NormalizeMeshOn();
  filter->SetOutputFrameToPrepared();
}

/// Counts the warnings and errors an algorithm emits and keeps the last text.
class MessageCounter
{
public:
  explicit MessageCounter(vtkObject* object)
  {
    this->Callback->SetClientData(this);
    this->Callback->SetCallback(&MessageCounter::OnEvent);
    object->AddObserver(vtkCommand::WarningEvent, this->Callback);
    object->AddObserver(vtkCommand::ErrorEvent, this->Callback);
  }
  void Reset()
  {
    this->Warnings = this->Errors = 0;
    this->Last.clear();
  }
  int Warnings = 0;
  int Errors = 0;
  std::string Last;

private:
  static void OnEvent(vtkObject*, unsigned long event, void* clientData, void* callData)
  {
    auto* self = static_cast<MessageCounter*>(clientData);
    (event == vtkCommand::ErrorEvent ? self->Errors : self->Warnings)++;
    self->Last = callData ? static_cast<const char*>(callData) : "";
  }
  vtkNew<vtkCallbackCommand> Callback;
};

double FieldValue(vtkDataObject* data, const char* name, vtkIdType tuple = 0)
{
  vtkDataArray* array = data->GetFieldData()->GetArray(name);
  return array && array->GetNumberOfTuples() > tuple ? array->GetComponent(tuple, 0) : std::nan("");
}

std::string FieldString(vtkDataObject* data, const char* name)
{
  auto* array = vtkStringArray::SafeDownCast(data->GetFieldData()->GetAbstractArray(name));
  return array && array->GetNumberOfValues() > 0 ? array->GetValue(0) : std::string("<missing>");
}

/// Smallest distance between two points, with a hash grid of cell \p cell (pairs farther than \p
/// cell may be missed).
inline double MinimumSpacing(vtkPoints* points, double cell)
{
  std::unordered_map<long long, std::vector<vtkIdType>> grid;
  auto key = [](long long i, long long j, long long k)
  { return (i * 73856093) ^ (j * 19349663) ^ (k * 83492791); };
  auto cellOf = [cell](const double* p)
  {
    return std::array<long long, 3>{ std::llround(std::floor(p[0] / cell)),
      std::llround(std::floor(p[1] / cell)), std::llround(std::floor(p[2] / cell)) };
  };
  const vtkIdType n = points->GetNumberOfPoints();
  double p[3], q[3];
  for (vtkIdType i = 0; i < n; ++i)
  {
    points->GetPoint(i, p);
    const auto c = cellOf(p);
    grid[key(c[0], c[1], c[2])].push_back(i);
  }
  double best = VTK_DOUBLE_MAX;
  for (vtkIdType i = 0; i < n; ++i)
  {
    points->GetPoint(i, p);
    const auto c = cellOf(p);
    for (long long a = -1; a <= 1; ++a)
      for (long long b = -1; b <= 1; ++b)
        for (long long d = -1; d <= 1; ++d)
        {
          auto it = grid.find(key(c[0] + a, c[1] + b, c[2] + d));
          if (it == grid.end())
            continue;
          for (vtkIdType j : it->second)
          {
            if (j == i)
              continue;
            points->GetPoint(j, q);
            best = std::min(best, std::sqrt(vtkMath::Distance2BetweenPoints(p, q)));
          }
        }
  }
  return best;
}

} // namespace
