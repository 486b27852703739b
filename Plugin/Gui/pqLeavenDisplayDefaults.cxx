#include "pqLeavenDisplayDefaults.h"

#include "pqApplicationCore.h"
#include "pqDataRepresentation.h"
#include "pqPipelineSource.h"
#include "pqRenderView.h"
#include "pqServerManagerModel.h"
#include "vtkDataObject.h"
#include "vtkPVArrayInformation.h"
#include "vtkPVDataInformation.h"
#include "vtkPVDataSetAttributesInformation.h"
#include "vtkSMEnumerationDomain.h"
#include "vtkSMPVRepresentationProxy.h"
#include "vtkSMProperty.h"
#include "vtkSMPropertyHelper.h"
#include "vtkSMProxy.h"
#include "vtkSMTransferFunctionManager.h"
#include "vtkSMTransferFunctionProxy.h"

#include <QPointer>
#include <QTimer>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>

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

/// Colour by the point array \p name (component \p component, -1 magnitude),
/// or solid colour when \p name is nullptr or the output has no such array.
void ColourBy(pqDataRepresentation* representation, const char* name, int component)
{
  vtkSMProxy* proxy = representation->getProxy();
  vtkPVDataInformation* info = representation->getInputDataInformation();
  if (!name || !info || !info->GetPointDataInformation()->GetArrayInformation(name))
  {
    vtkSMPVRepresentationProxy::SetScalarColoring(proxy, nullptr, vtkDataObject::POINT);
    return;
  }
  vtkSMPVRepresentationProxy::SetScalarColoring(proxy, name, vtkDataObject::POINT, component);
  vtkSMPVRepresentationProxy::RescaleTransferFunctionToDataRange(proxy, false, false);
}
}

//------------------------------------------------------------------------------
bool pqLeavenDisplayDefaults::styleFor(const char* xmlName, Style& style)
{
  style = Style();
  if (!xmlName)
  {
    return false;
  }
  if (std::strcmp(xmlName, "LeavenSignedDistanceField") == 0)
  {
    style.ColorArray = "SignedDistance";
    style.SymmetricRange = true;
    return true;
  }
  style.Spheres = true;
  style.ResetCamera = true;
  if (std::strcmp(xmlName, "LeavenSurfaceSampler") == 0)
  {
    // The z component of the normals the output carries for the simulation:
    // it changes with the surface's orientation, so the shape reads even where
    // the lighting is flat, and a patch of flipped normals stands out.
    // (TriangleId only shows the input's cell numbering.)
    style.ColorArray = "Normals";
    style.Component = 2;
    return true;
  }
  if (std::strcmp(xmlName, "LeavenVolumeGridSampler") == 0)
  {
    // Depth below the surface: the layers next to the surface, where the
    // clearance decides, show as bands.
    style.ColorArray = "SignedDistance";
    return true;
  }
  if (std::strcmp(xmlName, "LeavenVolumeBlueNoiseSampler") == 0)
  {
    // Its point arrays (Radius, Spacing) are constant: solid colour.
    return true;
  }
  return false;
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
  QObject::connect(model, &pqServerManagerModel::representationAdded, this,
    &pqLeavenDisplayDefaults::onRepresentationAdded);
}

//------------------------------------------------------------------------------
void pqLeavenDisplayDefaults::shutdown()
{
  pqServerManagerModel* model = pqApplicationCore::instance()->getServerManagerModel();
  QObject::disconnect(model, nullptr, this, nullptr);
}

//------------------------------------------------------------------------------
void pqLeavenDisplayDefaults::onRepresentationAdded(pqRepresentation* added)
{
  auto* representation = qobject_cast<pqDataRepresentation*>(added);
  if (!representation || pqApplicationCore::instance()->isLoadingState())
  {
    return;
  }
  // The view and the input are set right after the registration this signal
  // reports, and the data arrives with the first render: decide then.
  QPointer<pqDataRepresentation> pointer(representation);
  auto connection = std::make_shared<QMetaObject::Connection>();
  *connection = QObject::connect(representation, &pqDataRepresentation::dataUpdated, this,
    [pointer, connection]() {
      QObject::disconnect(*connection);
      // Out of the render that updated the data.
      QTimer::singleShot(0, [pointer]() {
        pqPipelineSource* input = pointer ? pointer->getInput() : nullptr;
        Style style;
        if (input && qobject_cast<pqRenderView*>(pointer->getView()) &&
          std::strcmp(input->getProxy()->GetXMLGroup(), "filters") == 0 &&
          styleFor(input->getProxy()->GetXMLName(), style))
        {
          apply(pointer, style);
        }
      });
    });
}

//------------------------------------------------------------------------------
void pqLeavenDisplayDefaults::apply(pqDataRepresentation* representation, const Style& style)
{
  vtkSMProxy* proxy = representation->getProxy();
  if (style.Spheres)
  {
    ShowAsSpheres(proxy);
  }
  ColourBy(representation, style.ColorArray, style.Component);
  if (style.SymmetricRange && style.ColorArray)
  {
    CentreColourMap(representation, style.ColorArray);
  }
  proxy->UpdateVTKObjects();
  auto* view = qobject_cast<pqRenderView*>(representation->getView());
  if (style.ResetCamera && view)
  {
    view->resetCamera();
  }
  representation->getView()->render();
}
