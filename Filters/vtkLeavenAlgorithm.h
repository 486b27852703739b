/**
 * @class   vtkLeavenAlgorithm
 * @brief   base of every Leaven filter: a triangle-mesh input and the mesh-preparation properties
 *
 * Every Leaven filter reads a surface from its input (any vtkPolyData, or any
 * vtkDataSet whose surface is extracted first), prepares it as the core does
 * (optionally centred and scaled so that the longest bounding-box side is 1,
 * then scaled per axis) and works in that "prepared" frame. This class is the
 * one home of that preparation's properties, which all Leaven filters share
 * and which the ParaView plugin exposes through one shared XML block
 * (Plugin/MeshPreparationProperties.xml):
 *
 * - NormalizeMesh: centre the bounding box and scale its longest side to 1
 *   (off by default: lengths are in the input's units).
 * - Scale: per-axis factors applied after normalisation (all > 0).
 * - OutputFrame: write results in the input's units (default) or in the
 *   prepared frame.
 *
 * Lengths (a minimum distance, a radius) are measured in the prepared frame:
 * with the defaults that is the input's own units, so the output overlays
 * the input; with NormalizeMesh they are fractions of the longest side, the
 * paper's workflow. GetLengthUnitAsString() names the unit.
 *
 * The output type is the subclass's (FillOutputPortInformation()):
 * vtkLeavenMeshAlgorithm is the base of the filters that make particles
 * (vtkPolyData), vtkSignedDistanceField makes a vtkImageData. Like
 * vtkPolyDataAlgorithm, this class forwards the pipeline passes to
 * RequestInformation(), RequestUpdateExtent() and RequestData().
 *
 * Leaven filters need the whole mesh at once (a sampler's distance conditions
 * and a distance field span any split of it), so in a parallel pipeline every
 * process asks its input for the whole dataset; each sampler then produces the
 * particles of its own piece of space (RequestedPiece()).
 *
 * The defaults come from the core (leaven::PreparationOptions); they are
 * assigned in the constructor because the core is a private dependency of
 * this module, so its headers stay out of the public ones. Subclasses set
 * OutputFrame from their own core options.
 */

#ifndef vtkLeavenAlgorithm_h
#define vtkLeavenAlgorithm_h

#include "LeavenFiltersModule.h" // for export macro
#include "vtkAlgorithm.h"

class vtkDataObject;

class LEAVENFILTERS_EXPORT vtkLeavenAlgorithm : public vtkAlgorithm
{
public:
  vtkTypeMacro(vtkLeavenAlgorithm, vtkAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Where the output is expressed.
  enum OutputFrames
  {
    PREPARED = 0,   ///< the normalised and scaled frame the filter's lengths refer to
    INPUT_UNITS = 1 ///< mapped back to the coordinates of the input mesh
  };

  ///@{
  /**
   * Centre the mesh's bounding box at the origin and scale it uniformly so
   * that its longest side is 1 before anything else. Lengths such as a
   * minimum distance are then fractions of that side (the paper's workflow).
   * Default off: lengths are in the input's units.
   */
  vtkSetMacro(NormalizeMesh, vtkTypeBool);
  vtkGetMacro(NormalizeMesh, vtkTypeBool);
  vtkBooleanMacro(NormalizeMesh, vtkTypeBool);
  ///@}

  ///@{
  /**
   * Per-axis scale factors applied after normalisation. Each must be finite
   * and positive; the filter reports an error otherwise. Default (1, 1, 1).
   */
  vtkSetVector3Macro(Scale, double);
  vtkGetVector3Macro(Scale, double);
  ///@}

  ///@{
  /**
   * Map the output back to the input's coordinates (INPUT_UNITS, the default:
   * it overlays the input) or leave it in the prepared frame (PREPARED).
   * Lengths written out are scaled with the points when the map is uniform.
   * Another value is an error when the filter runs.
   */
  vtkSetMacro(OutputFrame, int);
  vtkGetMacro(OutputFrame, int);
  void SetOutputFrameToPrepared() { this->SetOutputFrame(PREPARED); }
  void SetOutputFrameToInputUnits() { this->SetOutputFrame(INPUT_UNITS); }
  const char* GetOutputFrameAsString() const;
  ///@}

  ///@{
  /**
   * Memory the filter may use, in megabytes (10^6 bytes): before allocating
   * its particles, their arrays or its signed distance field it checks its
   * estimate against this and reports an error, with an empty output, above
   * it (a field build stops refining there instead). 0 (default): half of
   * the memory this process may use (the physical memory, the control
   * group's limit or ulimit -v, whichever is smallest). Negative or NaN is an
   * error.
   */
  vtkSetMacro(MemoryLimit, double);
  vtkGetMacro(MemoryLimit, double);
  ///@}

  /**
   * The unit the length properties are measured in: "InputUnits",
   * "ScaledInputUnits" (input units times a Scale other than 1) or
   * "NormalizedLongestSide" (fractions of the longest bounding-box side,
   * then scaled). Recorded as the field "LengthUnit".
   */
  const char* GetLengthUnitAsString() const;

  /// Dispatches the pipeline passes to the Request*() methods below.
  vtkTypeBool ProcessRequest(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

  ///@{
  /// The mesh input (port 0), as vtkPolyDataAlgorithm offers it.
  vtkDataObject* GetInput();
  void SetInputData(vtkDataObject* input);
  void SetInputData(int port, vtkDataObject* input);
  void AddInputData(vtkDataObject* input);
  void AddInputData(int port, vtkDataObject* input);
  ///@}

protected:
  vtkLeavenAlgorithm();
  ~vtkLeavenAlgorithm() override;

  /// Accepts any vtkDataSet; polydata is used as is, others through their surface.
  int FillInputPortInformation(int port, vtkInformation* info) override;

  /// Does nothing: the output's meta-data is the subclass's business.
  virtual int RequestInformation(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector);

  /// Asks the input for the whole dataset, whichever piece is requested downstream.
  virtual int RequestUpdateExtent(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector);

  /// The filter's work.
  virtual int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) = 0;

  /// The piece requested downstream (UPDATE_PIECE_NUMBER of
  /// UPDATE_NUMBER_OF_PIECES; 0 of 1 when the request has none).
  static void RequestedPiece(vtkInformationVector* outputVector, int& piece, int& pieces);

  vtkTypeBool NormalizeMesh;
  double Scale[3];
  int OutputFrame;
  double MemoryLimit = 0.0;

private:
  vtkLeavenAlgorithm(const vtkLeavenAlgorithm&) = delete;
  void operator=(const vtkLeavenAlgorithm&) = delete;
};

#endif
