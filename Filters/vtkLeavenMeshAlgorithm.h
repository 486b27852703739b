/**
 * @class   vtkLeavenMeshAlgorithm
 * @brief   base of the Leaven filters that turn a mesh into particles: a vtkLeavenAlgorithm with a
 * vtkPolyData output
 *
 * The samplers (vtkSurfaceSampler, the volume samplers) read a triangle mesh,
 * prepare it with the shared properties of vtkLeavenAlgorithm (NormalizeMesh,
 * Scale, OutputFrame; see there) and write particles as a vtkPolyData. This
 * class adds the output side of vtkPolyDataAlgorithm (GetOutput(),
 * SetOutput()) to vtkLeavenAlgorithm; everything about the input and its
 * preparation lives in vtkLeavenAlgorithm only.
 *
 * It also holds what every sampler's particles share for a simulator:
 * RestDensity. Every sampler writes a "Volume" point array (the volume each
 * particle stands for, leaven/ParticleVolume.h) and, when RestDensity is
 * positive, "Mass" = RestDensity * Volume.
 */

#ifndef vtkLeavenMeshAlgorithm_h
#define vtkLeavenMeshAlgorithm_h

#include "LeavenFiltersModule.h" // for export macro
#include "vtkLeavenAlgorithm.h"

class vtkPolyData;

class LEAVENFILTERS_EXPORT vtkLeavenMeshAlgorithm : public vtkLeavenAlgorithm
{
public:
  vtkTypeMacro(vtkLeavenMeshAlgorithm, vtkLeavenAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * Rest density rho_0 of the material the particles stand for (mass per
   * volume, in the output's units). When positive, the output has a "Mass"
   * point array, rho_0 times "Volume". 0 (default): none given, no Mass.
   */
  vtkSetClampMacro(RestDensity, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(RestDensity, double);
  ///@}

  ///@{
  /// The particles.
  vtkPolyData* GetOutput();
  vtkPolyData* GetOutput(int port);
  virtual void SetOutput(vtkDataObject* output);
  ///@}

protected:
  vtkLeavenMeshAlgorithm();
  ~vtkLeavenMeshAlgorithm() override;

  /// A vtkPolyData.
  int FillOutputPortInformation(int port, vtkInformation* info) override;

  double RestDensity;

private:
  vtkLeavenMeshAlgorithm(const vtkLeavenMeshAlgorithm&) = delete;
  void operator=(const vtkLeavenMeshAlgorithm&) = delete;
};

#endif
