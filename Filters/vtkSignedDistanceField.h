/**
 * @class   vtkSignedDistanceField
 * @brief   the hp-adaptive signed distance field of a triangle mesh, resampled on an image
 *
 * vtkSignedDistanceField builds the core's leaven::SignedDistanceField (an
 * octree of polynomial leaves fitted to exact distances, negative inside; see
 * Core/sdf/SignedDistanceField.h) for the input mesh, prepared as set by the
 * vtkLeavenAlgorithm properties (NormalizeMesh, Scale), and samples it on a
 * vtkImageData, so that the field the volume samplers work on, and its cost,
 * can be looked at.
 *
 * The image covers the field's padded box: the prepared mesh's bounding box
 * grown by Padding times its longest side on every side. Its cells are cubes
 * (in the prepared frame) with Resolution cells along the box's longest side;
 * the other axes get as many cells as it takes to cover the box, and the
 * image is centred on the box.
 *
 * Output: a vtkImageData with the point arrays
 * - "SignedDistance" (double, the active scalars): the field's value, negative
 *   inside (outside with Invert);
 * - "Gradient" (double, 3 components, the active vectors): the derivative of
 *   SignedDistance with respect to the image's coordinates (about unit length
 *   away from the medial axis).
 * With OutputFrame INPUT_UNITS the image's origin and spacing map back to the
 * input's coordinates; the values are then in input units when the map is
 * uniform (no Scale, or the same factor on every axis), and stay in the
 * prepared frame's unit otherwise (field data "DistanceUnit" says which).
 * Field data records every parameter, the preparation and the field's
 * statistics: leaf count, degree histogram (leaves per degree 0..maximum),
 * coefficient count, memory, depth reached, build time, sign method and
 * suspect-triangle count, among others (see the README).
 *
 * The field is cached (leaven::filters::FieldCache): it is built again only
 * when the input changes (its MTime, and then only if the prepared mesh is
 * not the same), the preparation changes, or a field option (Tolerance,
 * MaximumDepth, MaximumDegree, Padding) changes; not when Resolution, Invert,
 * OutputFrame or NumberOfThreads do. GetFieldBuildCount() counts the builds.
 *
 * An input without any triangle gives an empty output and a warning; invalid
 * parameters (a non-positive Scale, for instance) are reported as errors.
 * Progress is reported as ProgressEvent; setting AbortExecute stops the run at
 * the next report with an empty output (clear it before the next run).
 *
 * The image extent is announced in RequestInformation() from the mesh's
 * bounds (the cached field's, or the input's: on a fresh pipeline the input
 * is brought up to date first, so that slices and contours downstream see
 * the true extent before the first update); when RequestData() finds another
 * extent (an input changed in between), it corrects the output's
 * WHOLE_EXTENT and UPDATE_EXTENT.
 */

#ifndef vtkSignedDistanceField_h
#define vtkSignedDistanceField_h

#include "LeavenFiltersModule.h" // for export macro
#include "vtkLeavenAlgorithm.h"

#include <memory> // for std::unique_ptr

class vtkDataSet;
class vtkImageData;

#ifndef __VTK_WRAP__
namespace leaven
{
struct SdfOptions;
namespace filters
{
class FieldCache;
}
}
#endif

class LEAVENFILTERS_EXPORT vtkSignedDistanceField : public vtkLeavenAlgorithm
{
public:
  static vtkSignedDistanceField* New();
  vtkTypeMacro(vtkSignedDistanceField, vtkLeavenAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * Number of image cells along the longest side of the padded box; the
   * cells are cubes in the prepared frame, in [1, 1000000] (else an error);
   * an image above MemoryLimit is an error too. Default 64 (65 points).
   */
  vtkSetMacro(Resolution, int);
  vtkGetMacro(Resolution, int);
  ///@}

  ///@{
  /**
   * Target error of the field, relative to the mesh's bounding-box diagonal,
   * in (0, 1] (else an error). A tiny value refines until MemoryLimit or the
   * depth and degree limits stop it (field data SdfBudgetReached, and a
   * warning). Default 1e-3 (leaven::SdfOptions).
   */
  vtkSetMacro(Tolerance, double);
  vtkGetMacro(Tolerance, double);
  ///@}

  ///@{
  /**
   * Octree depth limit (the root cells are depth 0), in [0, 16] (else an
   * error). Default 10.
   */
  vtkSetMacro(MaximumDepth, int);
  vtkGetMacro(MaximumDepth, int);
  ///@}

  ///@{
  /**
   * Polynomial degree limit per octree leaf, in [1, 10] (else an error).
   * Default 6.
   */
  vtkSetMacro(MaximumDegree, int);
  vtkGetMacro(MaximumDegree, int);
  ///@}

  ///@{
  /**
   * Growth of the mesh's bounding box on each side, relative to its longest
   * side: the region the field covers and the image shows (finite, >= 0,
   * else an error). Default 0.1.
   */
  vtkSetMacro(Padding, double);
  vtkGetMacro(Padding, double);
  ///@}

  ///@{
  /**
   * Flip the sign: the outside becomes negative (and the gradient turns
   * around). Does not rebuild the field. Default off.
   */
  vtkSetMacro(Invert, vtkTypeBool);
  vtkGetMacro(Invert, vtkTypeBool);
  vtkBooleanMacro(Invert, vtkTypeBool);
  ///@}

  ///@{
  /**
   * Number of threads; 0 (default) uses all available ones. Does not change
   * the output. More than are available: as many as are, with a warning;
   * negative: an error.
   */
  vtkSetMacro(NumberOfThreads, int);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  ///@{
  /// The image.
  vtkImageData* GetOutput();
  vtkImageData* GetOutput(int port);
  ///@}

  /**
   * Signed distance fields this filter has built; the cache keeps it
   * unchanged while only Resolution, Invert, OutputFrame or NumberOfThreads
   * change.
   */
  vtkIdType GetFieldBuildCount();

  /**
   * Signed distance fields built in this process by anyone
   * (leaven::SignedDistanceField::buildCount()).
   */
  static vtkIdType GetProcessFieldBuildCount();

protected:
  vtkSignedDistanceField();
  ~vtkSignedDistanceField() override;

  /// A vtkImageData.
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  /// Announces the image's extent, origin and spacing.
  /// The part of \p wholeExtent the pipeline asks for (its UPDATE_EXTENT,
  /// clipped), or all of it.
  static void RequestedSubExtent(
    vtkInformation* outInfo, const int wholeExtent[6], int subExtent[6]);

  /// The input mesh for the image's extent: the current input, or, on a
  /// fresh pipeline, the input brought up to date first.
  vtkDataSet* GetInputForExtent(vtkInformationVector** inputVector);

  int RequestInformation(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;
  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

#ifndef __VTK_WRAP__
  /// The core field options these properties stand for.
  leaven::SdfOptions MakeOptions();
#endif

  /// False when RequestData() is sure to give an empty output or an error:
  /// no input, no polygon, an invalid option, or a field build that failed
  /// with the same input and options (RequestInformation() then announces an
  /// empty extent).
  bool MayProduceImage(vtkDataSet* input);

  int Resolution;
  double Tolerance;
  int MaximumDepth;
  int MaximumDegree;
  double Padding;
  vtkTypeBool Invert;
  int NumberOfThreads;

private:
  vtkSignedDistanceField(const vtkSignedDistanceField&) = delete;
  void operator=(const vtkSignedDistanceField&) = delete;

#ifndef __VTK_WRAP__
  std::unique_ptr<leaven::filters::FieldCache> Cache;
#endif
};

#endif
