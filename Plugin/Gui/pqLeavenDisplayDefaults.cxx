#include "pqLeavenDisplayDefaults.h"

#include "pqApplicationCore.h"
#include "pqDataRepresentation.h"
#include "pqPipelineSource.h"
#include "pqRenderView.h"
#include "pqServerManagerModel.h"
#include "pqView.h"
#include "vtkDataObject.h"
#include "vtkMath.h"
#include "vtkPVArrayInformation.h"
#include "vtkPVDataInformation.h"
#include "vtkPVDataSetAttributesInformation.h"
#include "vtkSMEnumerationDomain.h"
#include "vtkSMPVRepresentationProxy.h"
#include "vtkSMProperty.h"
#include "vtkSMPropertyHelper.h"
#include "vtkSMProxy.h"
#include "vtkSMRenderViewProxy.h"
#include "vtkSMTransferFunctionManager.h"
#include "vtkSMTransferFunctionProxy.h"

#include <QPointer>
#include <QTimer>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>

namespace
{
/// Sets the enumeration property \p name of \p proxy to the entry \p text.
void SetEnumeration(vtkSMProxy* proxy, const char* name, const char* text)
{
  vtkSMProperty* property = proxy->GetProperty(name);
  auto* domain = property ? property->FindDomain<vtkSMEnumerationDomain>() : nullptr;
  if (domain && domain->HasEntryText(text))
  {
    vtkSMPropertyHelper(property).Set(domain->GetEntryValueForText(text));
  }
}

/// Point Gaussian spheres of diameter Spacing (radius GaussianRadius * Spacing).
void ShowAsSpheres(vtkSMProxy* representation)
{
  if (auto* pvRepresentation = vtkSMPVRepresentationProxy::SafeDownCast(representation))
  {
    pvRepresentation->SetRepresentationType("Point Gaussian");
  }
  SetEnumeration(representation, "ShaderPreset", "Sphere");
  vtkSMPropertyHelper(representation, "ScaleByArray").Set(1);
  vtkSMPropertyHelper(representation, "SetScaleArray")
    .SetInputArrayToProcess(vtkDataObject::FIELD_ASSOCIATION_POINTS, "Spacing");
  vtkSMPropertyHelper(representation, "UseScaleFunction").Set(0);
  vtkSMPropertyHelper(representation, "GaussianRadius").Set(0.5);
}

/// The largest |value| of the point array \p name, 0 when it is absent.
double LargestMagnitude(pqDataRepresentation* representation, const char* name)
{
  vtkPVDataInformation* info = representation->getInputDataInformation();
  vtkPVArrayInformation* array =
    info ? info->GetPointDataInformation()->GetArrayInformation(name) : nullptr;
  if (!array || array->GetNumberOfComponents() < 1)
  {
    return 0.0;
  }
  double range[2];
  array->GetComponentRange(0, range);
  const double m = std::max(std::abs(range[0]), std::abs(range[1]));
  return std::isfinite(m) ? m : 0.0;
}

/// Cool to Warm on [-m, m], kept there: the map's automatic rescale is off.
void CentreColourMap(pqDataRepresentation* representation, const char* name)
{
  vtkSMProxy* lut = representation->getLookupTableProxy();
  const double m = LargestMagnitude(representation, name);
  if (!lut || !(m > 0.0))
  {
    return;
  }
  vtkSMTransferFunctionProxy::ApplyPreset(lut, "Cool to Warm", false);
  vtkSMPropertyHelper(lut, "AutomaticRescaleRangeMode").Set(vtkSMTransferFunctionManager::NEVER);
  vtkSMTransferFunctionProxy::RescaleTransferFunction(lut, -m, m, false);
  if (vtkSMProxy* opacity = vtkSMPropertyHelper(lut, "ScalarOpacityFunction", true).GetAsProxy())
  {
    vtkSMTransferFunctionProxy::RescaleTransferFunction(opacity, -m, m, false);
    opacity->UpdateVTKObjects();
  }
  lut->UpdateVTKObjects();
}

/// Whether the output has the point array \p name.
bool HasPointArray(pqDataRepresentation* representation, const char* name)
{
  vtkPVDataInformation* info = representation->getInputDataInformation();
  return name && info && info->GetPointDataInformation()->GetArrayInformation(name);
}

/// Colour by the point array \p name (component \p component, -1 magnitude),
/// or solid colour when \p name is nullptr or the output has no such array.
void ColourBy(pqDataRepresentation* representation, const char* name, int component)
{
  vtkSMProxy* proxy = representation->getProxy();
  if (!HasPointArray(representation, name))
  {
    vtkSMPVRepresentationProxy::SetScalarColoring(proxy, nullptr, vtkDataObject::POINT);
    return;
  }
  vtkSMPVRepresentationProxy::SetScalarColoring(proxy, name, vtkDataObject::POINT, component);
  // A colour map is shared by every output with an array of that name; force
  // false leaves one whose range was locked (the field's centred map) alone.
  vtkSMPVRepresentationProxy::RescaleTransferFunctionToDataRange(proxy, false, /*force=*/false);
}

/// Whether the representation's input has data information with points.
bool HasData(pqDataRepresentation* representation)
{
  vtkPVDataInformation* info = representation->getInputDataInformation();
  double bounds[6];
  if (!info || info->GetNumberOfPoints() == 0)
  {
    return false;
  }
  info->GetBounds(bounds);
  return vtkMath::AreBoundsInitialized(bounds) != 0;
}

/// Points the camera at the output's bounds (the representation may not be
/// visible in the view yet, so the view's own bounds could miss it).
void ResetCameraOnto(pqRenderView* view, pqDataRepresentation* representation)
{
  vtkPVDataInformation* info = representation->getInputDataInformation();
  double bounds[6];
  info->GetBounds(bounds);
  vtkSMRenderViewProxy* viewProxy = view->getRenderViewProxy();
  viewProxy->ResetCamera(bounds);
  const double centre[3] = { 0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]),
    0.5 * (bounds[4] + bounds[5]) };
  vtkSMPropertyHelper(viewProxy, "CenterOfRotation").Set(centre, 3);
  viewProxy->UpdateVTKObjects();
}
}

//------------------------------------------------------------------------------
bool pqLeavenDisplayDefaults::styleFor(const char* xmlName, Style& style)
{
  const std::string name = xmlName ? xmlName : "";
  Style particles;
  particles.Spheres = true;
  particles.ResetCamera = true;
  if (name == "LeavenSignedDistanceField")
  {
    style = Style();
    style.ColorArray = "SignedDistance";
    style.SymmetricRange = true;
  }
  else if (name == "LeavenSurfaceSampler")
  {
    // The z component of the normals the output carries for the simulation:
    // it changes with the surface's orientation, so the shape reads even where
    // the lighting is flat, and a patch of flipped normals stands out.
    // (TriangleId only shows the input's cell numbering.)
    style = particles;
    style.ColorArray = "Normals";
    style.Component = 2;
  }
  else if (name == "LeavenVolumeGridSampler")
  {
    // Depth below the surface, when ComputeSignedDistance is on (else a solid
    // colour): the layers next to the surface, where the clearance decides,
    // show as bands in a cut (Clip, Slice).
    style = particles;
    style.ColorArray = "SignedDistance";
  }
  else if (name == "LeavenVolumeBlueNoiseSampler")
  {
    // The SPH volume of each particle (its Radius and Spacing are constant):
    // where the packing is looser than the interior's, next to the surface
    // and the obstacles, or where Relax evened it out.
    style = particles;
    style.ColorArray = "Volume";
  }
  else if (name == "LeavenSamplingQuality")
  {
    // Its measurement: nearest-neighbour distance over the spacing, below 1
    // where two particles are too close. The particles stay where they were.
    style = particles;
    style.ColorArray = "SpacingRatio";
    style.ResetCamera = false;
  }
  else
  {
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------
pqLeavenDisplayDefaults::pqLeavenDisplayDefaults(QObject* parent)
  : QObject(parent)
{
}

//------------------------------------------------------------------------------
pqLeavenDisplayDefaults::~pqLeavenDisplayDefaults() = default;

//------------------------------------------------------------------------------
void pqLeavenDisplayDefaults::startup()
{
  pqServerManagerModel* model = pqApplicationCore::instance()->getServerManagerModel();
  QObject::connect(
    model, &pqServerManagerModel::viewAdded, this, &pqLeavenDisplayDefaults::watchView);
  for (pqView* view : model->findItems<pqView*>())
  {
    this->watchView(view);
  }
}

//------------------------------------------------------------------------------
void pqLeavenDisplayDefaults::shutdown()
{
  pqServerManagerModel* model = pqApplicationCore::instance()->getServerManagerModel();
  QObject::disconnect(model, nullptr, this, nullptr);
  for (pqView* view : model->findItems<pqView*>())
  {
    QObject::disconnect(view, nullptr, this, nullptr);
  }
}

//------------------------------------------------------------------------------
void pqLeavenDisplayDefaults::watchView(pqView* view)
{
  auto* renderView = qobject_cast<pqRenderView*>(view);
  if (renderView)
  {
    QObject::connect(renderView, &pqView::representationAdded, this,
      [this, renderView](pqRepresentation* added)
      { this->onRepresentationAdded(renderView, added); });
  }
}

//------------------------------------------------------------------------------
void pqLeavenDisplayDefaults::onRepresentationAdded(pqRenderView* view, pqRepresentation* added)
{
  auto* representation = qobject_cast<pqDataRepresentation*>(added);
  pqPipelineSource* input = representation ? representation->getInput() : nullptr;
  Style style;
  if (!input || pqApplicationCore::instance()->isLoadingState() ||
      std::strcmp(input->getProxy()->GetXMLGroup(), "filters") != 0 ||
      !styleFor(input->getProxy()->GetXMLName(), style))
  {
    return;
  }
  // Show() updates the pipeline before it makes the representation, so the
  // output's data information is normally there; if not, wait for the data.
  if (HasData(representation))
  {
    apply(view, representation, style);
    return;
  }
  QPointer<pqDataRepresentation> pointer(representation);
  QPointer<pqRenderView> viewPointer(view);
  auto connection = std::make_shared<QMetaObject::Connection>();
  *connection = QObject::connect(representation, &pqDataRepresentation::dataUpdated, this,
    [pointer, viewPointer, connection, style]()
    {
      QObject::disconnect(*connection);
      // Out of the render that updated the data.
      QTimer::singleShot(0,
        [pointer, viewPointer, style]()
        {
          if (pointer && viewPointer)
          {
            apply(viewPointer, pointer, style);
            viewPointer->render();
          }
        });
    });
}

//------------------------------------------------------------------------------
void pqLeavenDisplayDefaults::apply(
  pqRenderView* view, pqDataRepresentation* representation, const Style& style)
{
  vtkSMProxy* proxy = representation->getProxy();
  if (style.Spheres && HasPointArray(representation, "Spacing")) // Sampling Quality: any points
  {
    ShowAsSpheres(proxy);
  }
  ColourBy(representation, style.ColorArray, style.Component);
  if (style.SymmetricRange && style.ColorArray)
  {
    CentreColourMap(representation, style.ColorArray);
  }
  proxy->UpdateVTKObjects();
  if (style.ResetCamera && HasData(representation)) // an empty output has no bounds
  {
    ResetCameraOnto(view, representation);
  }
}
