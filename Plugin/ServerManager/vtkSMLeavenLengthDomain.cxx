#include "vtkSMLeavenLengthDomain.h"

#include "vtkMath.h"
#include "vtkObjectFactory.h"
#include "vtkPVDataInformation.h"
#include "vtkPVXMLElement.h"
#include "vtkSMProperty.h"
#include "vtkSMPropertyHelper.h"
#include "vtkSMUncheckedPropertyHelper.h"

#include <algorithm>
#include <cmath>
#include <vector>

vtkStandardNewMacro(vtkSMLeavenLengthDomain);

//------------------------------------------------------------------------------
vtkSMLeavenLengthDomain::vtkSMLeavenLengthDomain()
{
  this->Mode = vtkSMBoundsDomain::SCALED_EXTENT;
  this->ScaleFactor = 0.02;
  this->DefaultDefaultMode = vtkSMDoubleRangeDomain::MAX;
}

//------------------------------------------------------------------------------
vtkSMLeavenLengthDomain::~vtkSMLeavenLengthDomain() = default;

//------------------------------------------------------------------------------
int vtkSMLeavenLengthDomain::ReadXMLAttributes(vtkSMProperty* property, vtkPVXMLElement* element)
{
  const char* mode = element->GetAttribute("mode");
  if (mode && std::string(mode) != "scaled_extent")
  {
    vtkErrorMacro(
      "LeavenLengthDomain supports only mode=\"scaled_extent\", not \"" << mode << "\"");
    return 0;
  }
  if (!this->Superclass::ReadXMLAttributes(property, element))
  {
    return 0;
  }
  this->Mode = vtkSMBoundsDomain::SCALED_EXTENT;
  this->DefaultDefaultMode = vtkSMDoubleRangeDomain::MAX;
  if (!(this->ScaleFactor > 0.0) || !std::isfinite(this->ScaleFactor))
  {
    vtkErrorMacro("LeavenLengthDomain needs a positive scale_factor, got " << this->ScaleFactor);
    return 0;
  }
  return 1;
}

//------------------------------------------------------------------------------
double vtkSMLeavenLengthDomain::ComputeLongestPreparedSide()
{
  vtkPVDataInformation* info = this->GetInputInformation();
  if (!info)
  {
    return 0.0;
  }
  double bounds[6];
  info->GetBounds(bounds);
  if (!vtkMath::AreBoundsInitialized(bounds))
  {
    return 0.0;
  }
  double extent[3];
  double longestInput = 0.0;
  for (int axis = 0; axis < 3; ++axis)
  {
    extent[axis] = bounds[2 * axis + 1] - bounds[2 * axis];
    longestInput = std::max(longestInput, extent[axis]);
  }
  if (!(longestInput > 0.0) || !std::isfinite(longestInput))
  {
    return 0.0;
  }

  bool normalize = false;
  if (vtkSMProperty* normalizeProperty = this->GetRequiredProperty("NormalizeMesh"))
  {
    vtkSMUncheckedPropertyHelper helper(normalizeProperty);
    normalize = helper.GetNumberOfElements() > 0 && helper.GetAsInt(0) != 0;
  }
  double scale[3] = { 1.0, 1.0, 1.0 };
  if (vtkSMProperty* scaleProperty = this->GetRequiredProperty("Scale"))
  {
    vtkSMUncheckedPropertyHelper helper(scaleProperty);
    for (unsigned int axis = 0; axis < 3 && axis < helper.GetNumberOfElements(); ++axis)
    {
      scale[axis] = helper.GetAsDouble(axis);
    }
  }

  double longest = 0.0;
  for (int axis = 0; axis < 3; ++axis)
  {
    longest = std::max(longest, scale[axis] * extent[axis]);
  }
  if (normalize)
  {
    longest /= longestInput;
  }
  // Non-positive scale factors are an error the filter reports; no default here.
  return (longest > 0.0 && std::isfinite(longest)) ? longest : 0.0;
}

//------------------------------------------------------------------------------
void vtkSMLeavenLengthDomain::Update(vtkSMProperty*)
{
  const double longest = this->ComputeLongestPreparedSide();
  std::vector<vtkEntry> entries;
  if (longest > 0.0)
  {
    entries.emplace_back(0.0, this->ScaleFactor * longest);
  }
  else
  {
    entries.emplace_back(0.0, true, 0.0, false); // only the minimum is known
  }
  this->SetEntries(entries);
}

//------------------------------------------------------------------------------
int vtkSMLeavenLengthDomain::SetDefaultValues(vtkSMProperty* property, bool useUncheckedValues)
{
  if (!property)
  {
    return 0;
  }
  const double longest = this->ComputeLongestPreparedSide();
  vtkSMPropertyHelper helper(property);
  helper.SetUseUnchecked(useUncheckedValues);
  helper.Set(0, longest > 0.0 ? this->ScaleFactor * longest : 0.0);
  return 1;
}

//------------------------------------------------------------------------------
void vtkSMLeavenLengthDomain::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}
