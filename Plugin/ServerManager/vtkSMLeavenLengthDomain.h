/**
 * @class   vtkSMLeavenLengthDomain
 * @brief   default for a Leaven length: a fraction of the prepared mesh's longest side, or 0
 * (automatic)
 *
 * The Leaven filters' lengths (the surface sampler's MinimumDistance, the
 * volume samplers' Radius) take 0 to mean automatic: ScaleFactor (0.02 in the
 * XML) times the longest side of the prepared mesh's bounding box, resolved by
 * the filter when it runs (leaven::resolveLength). This domain gives the
 * property that same number as its default when the input's bounds are
 * known, so that the Properties panel shows a real length; when they are not
 * (in pvpython or pvbatch, a source that has not been updated has no data
 * information yet, its bounds are uninitialised), it leaves the property at 0
 * and the filter resolves it. vtkSMBoundsDomain's scaled_extent mode would
 * instead write ScaleFactor times the extent of uninitialised bounds, a
 * negative length the filter rejects.
 *
 * The prepared box is the input's box scaled per axis by Scale and, with
 * NormalizeMesh on, divided by its longest side first (vtkLeavenAlgorithm's
 * preparation): both are optional required properties. The domain's range is
 * [0, ScaleFactor * longest prepared side] when the bounds are known, and
 * [0, unbounded) otherwise.
 *
 * XML (the mode is always scaled_extent; scale_factor defaults to 0.02):
 * \code{.xml}
 * <LeavenLengthDomain name="bounds" scale_factor="0.02">
 *   <RequiredProperties>
 *     <Property name="Input" function="Input" />
 *     <Property name="NormalizeMesh" function="NormalizeMesh" />
 *     <Property name="Scale" function="Scale" />
 *   </RequiredProperties>
 * </LeavenLengthDomain>
 * \endcode
 */

#ifndef vtkSMLeavenLengthDomain_h
#define vtkSMLeavenLengthDomain_h

#include "LeavenServerManagerModule.h" // for export macro
#include "vtkSMBoundsDomain.h"

class LEAVENSERVERMANAGER_EXPORT vtkSMLeavenLengthDomain : public vtkSMBoundsDomain
{
public:
  static vtkSMLeavenLengthDomain* New();
  vtkTypeMacro(vtkSMLeavenLengthDomain, vtkSMBoundsDomain);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * Recompute the range from the required properties' unchecked values.
   */
  void Update(vtkSMProperty* requestingProperty) override;

  /**
   * Set the property to ScaleFactor times the longest prepared side, or to 0
   * (automatic) when the input's bounds are not known or empty. Returns 1.
   */
  int SetDefaultValues(vtkSMProperty* property, bool useUncheckedValues) override;

  /**
   * The longest side of the prepared box for the required properties'
   * unchecked values, or 0 when the input's bounds are not known or empty.
   */
  double ComputeLongestPreparedSide();

protected:
  vtkSMLeavenLengthDomain();
  ~vtkSMLeavenLengthDomain() override;

  int ReadXMLAttributes(vtkSMProperty* property, vtkPVXMLElement* element) override;

private:
  vtkSMLeavenLengthDomain(const vtkSMLeavenLengthDomain&) = delete;
  void operator=(const vtkSMLeavenLengthDomain&) = delete;
};

#endif
