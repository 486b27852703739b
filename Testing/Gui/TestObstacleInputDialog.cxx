// The obstacles of a volume sampler in ParaView's GUI (Qt, needs an X server):
// with the mesh selected, creating the filter the way the Filters menu does
// (pqFiltersMenuReaction::createFilter) opens ParaView's input dialog
// (pqChangeInputDialog "SelectInputDialog"), which asks for the Input and the
// Obstacles. The test plays the user's part on the dialog's own widgets (the
// Obstacles radio button, the pipeline view's selection, OK or Cancel) and
// checks:
// - the dialog offers both ports, the mesh pre-selected as Input, and lets
//   several obstacles be selected;
// - OK with an obstacle gives a filter whose Input is the mesh and whose
//   Obstacles is the obstacle, and that runs (the field data counts it);
// - OK with no obstacle gives a filter that runs without one;
// - Cancel creates no filter;
// - Sampling Quality's optional Mesh is asked for the same way;
// - with the mesh and the obstacle both selected, the Filters menu disables the
//   volume samplers (their Input takes one mesh): the user selects the mesh.
//
// Usage: TestObstacleInputDialog <path to Leaven.so>

#include "pqActiveObjects.h"
#include "pqChangeInputDialog.h"
#include "pqFiltersMenuReaction.h"
#include "pqFlatTreeView.h"
#include "pqObjectBuilder.h"
#include "pqPVApplicationCore.h"
#include "pqPipelineModel.h"
#include "pqPipelineSource.h"
#include "pqPluginManager.h"
#include "pqProxyGroupMenuManager.h"
#include "pqServer.h"
#include "pqServerResource.h"
#include "vtkPVArrayInformation.h"
#include "vtkPVDataInformation.h"
#include "vtkPVDataSetAttributesInformation.h"
#include "vtkSMPropertyHelper.h"
#include "vtkSMSourceProxy.h"

#include <QAction>
#include <QApplication>
#include <QItemSelectionModel>
#include <QMenu>
#include <QRadioButton>
#include <QTimer>

#include <cstdlib>
#include <functional>
#include <iostream>

namespace
{
int Failures = 0;

void Check(bool condition, const char* message)
{
  if (!condition)
  {
    std::cerr << "FAILED: " << message << "\n";
    ++Failures;
  }
}

pqPipelineSource* MakeSphere(pqServer* server, double radius, double x)
{
  pqPipelineSource* sphere = pqApplicationCore::instance()->getObjectBuilder()->createSource(
    "sources", "SphereSource", server);
  vtkSMProxy* proxy = sphere->getProxy();
  vtkSMPropertyHelper(proxy, "Radius").Set(radius);
  const double centre[3] = { x, 0.0, 0.0 };
  vtkSMPropertyHelper(proxy, "Center").Set(centre, 3);
  vtkSMPropertyHelper(proxy, "ThetaResolution").Set(32);
  vtkSMPropertyHelper(proxy, "PhiResolution").Set(16);
  proxy->UpdateVTKObjects();
  vtkSMSourceProxy::SafeDownCast(proxy)->UpdatePipeline();
  sphere->setModifiedState(pqProxy::UNMODIFIED); // as after Apply
  return sphere;
}

/// Selects \p sources in the dialog's pipeline view for the port \p port.
void SelectForPort(pqChangeInputDialog* dialog, const char* port, QList<pqPipelineSource*> sources)
{
  auto* button = dialog->findChild<QRadioButton*>(port);
  Check(button != nullptr, "the dialog has a radio button for the port");
  if (!button)
  {
    return;
  }
  button->setChecked(true);
  auto* view = dialog->findChild<pqFlatTreeView*>("pipelineView");
  auto* model = view ? qobject_cast<pqPipelineModel*>(view->getModel()) : nullptr;
  Check(model != nullptr, "the dialog has its pipeline view");
  if (!model)
  {
    return;
  }
  QItemSelectionModel* selection = view->getSelectionModel();
  selection->clear();
  for (pqPipelineSource* source : sources)
  {
    QModelIndex index = model->getIndexFor(source);
    Check(model->isSelectable(index), "a sphere is selectable for the port");
    selection->select(index, QItemSelectionModel::Select);
  }
}

/// Filters > \p filter with \p mesh selected, \p play answering the modal
/// input dialog from inside its event loop.
pqPipelineSource* CreateWithDialog(pqPipelineSource* mesh,
  std::function<void(pqChangeInputDialog*)> play,
  const char* filter = "LeavenVolumeBlueNoiseSampler")
{
  pqActiveObjects::instance().setActiveSource(mesh);
  bool played = false;
  QTimer poll;
  poll.setInterval(50);
  QObject::connect(&poll, &QTimer::timeout,
    [&]()
    {
      if (auto* dialog = qobject_cast<pqChangeInputDialog*>(QApplication::activeModalWidget()))
      {
        poll.stop();
        played = true;
        play(dialog);
      }
    });
  poll.start();
  pqPipelineSource* created = pqFiltersMenuReaction::createFilter("filters", filter);
  poll.stop();
  Check(played, "creating the filter opens the input dialog");
  return created;
}

/// Runs the sampler (a coarse radius, the mesh in its own units) and returns
/// its field value Obstacles.
double RunAndCountObstacles(pqPipelineSource* filter)
{
  vtkSMProxy* proxy = filter->getProxy();
  vtkSMPropertyHelper(proxy, "Radius").Set(0.1);
  vtkSMPropertyHelper(proxy, "Density").Set(2.0);
  proxy->UpdateVTKObjects();
  auto* source = vtkSMSourceProxy::SafeDownCast(proxy);
  source->UpdatePipeline();
  vtkPVDataInformation* info = source->GetDataInformation();
  Check(info->GetNumberOfPoints() > 100, "the sampler runs");
  vtkPVArrayInformation* obstacles =
    info->GetFieldDataInformation()->GetArrayInformation("Obstacles");
  return obstacles ? obstacles->GetComponentRange(0)[0] : -1.0;
}

void TestWithObstacle(pqPipelineSource* mesh, pqPipelineSource* obstacle)
{
  pqPipelineSource* filter = CreateWithDialog(mesh,
    [&](pqChangeInputDialog* dialog)
    {
      Check(
        dialog->objectName() == "SelectInputDialog", "the dialog is ParaView's SelectInputDialog");
      auto* input = dialog->findChild<QRadioButton*>("Input");
      Check(input && input->isChecked(), "the dialog opens on the Input port");
      Check(
        dialog->selectedInputs().value("Input") == QList<pqOutputPort*>{ mesh->getOutputPort(0) },
        "the selected mesh is the Input");
      SelectForPort(dialog, "Obstacles", { obstacle });
      auto* view = dialog->findChild<pqFlatTreeView*>("pipelineView");
      Check(view && view->getSelectionMode() == pqFlatTreeView::ExtendedSelection,
        "several obstacles can be selected");
      Check(dialog->selectedInputs().value("Obstacles") ==
              QList<pqOutputPort*>{ obstacle->getOutputPort(0) },
        "the obstacle is selected for Obstacles");
      dialog->accept();
    });
  Check(filter != nullptr, "OK creates the filter");
  if (!filter)
  {
    return;
  }
  vtkSMProxy* proxy = filter->getProxy();
  Check(vtkSMPropertyHelper(proxy, "Input").GetAsProxy(0) == mesh->getProxy(), "Input is the mesh");
  vtkSMPropertyHelper obstacles(proxy, "Obstacles");
  Check(obstacles.GetNumberOfElements() == 1 && obstacles.GetAsProxy(0) == obstacle->getProxy(),
    "Obstacles is the obstacle");
  Check(RunAndCountObstacles(filter) == 1.0, "the run counts one obstacle");
  pqApplicationCore::instance()->getObjectBuilder()->destroy(filter);
}

void TestWithoutObstacle(pqPipelineSource* mesh)
{
  pqPipelineSource* filter =
    CreateWithDialog(mesh, [](pqChangeInputDialog* dialog) { dialog->accept(); });
  Check(filter != nullptr, "OK without obstacles creates the filter");
  if (filter)
  {
    Check(vtkSMPropertyHelper(filter->getProxy(), "Obstacles").GetNumberOfElements() == 0,
      "no obstacle connected");
    Check(RunAndCountObstacles(filter) == 0.0, "the run counts no obstacle");
    pqApplicationCore::instance()->getObjectBuilder()->destroy(filter);
  }
}

void TestCancel(pqPipelineSource* mesh)
{
  pqPipelineSource* filter =
    CreateWithDialog(mesh, [](pqChangeInputDialog* dialog) { dialog->reject(); });
  Check(filter == nullptr, "Cancel creates no filter");
}

/// Sampling Quality's optional Mesh port is asked for the same way.
void TestQualityMesh(pqPipelineSource* particles, pqPipelineSource* mesh)
{
  pqPipelineSource* filter = CreateWithDialog(
    particles,
    [&](pqChangeInputDialog* dialog)
    {
      SelectForPort(dialog, "Mesh", { mesh });
      dialog->accept();
    },
    "LeavenSamplingQuality");
  Check(filter != nullptr, "OK creates Sampling Quality");
  if (filter)
  {
    Check(vtkSMPropertyHelper(filter->getProxy(), "Input").GetAsProxy(0) == particles->getProxy() &&
            vtkSMPropertyHelper(filter->getProxy(), "Mesh").GetAsProxy(0) == mesh->getProxy(),
      "Sampling Quality's Input and Mesh");
    pqApplicationCore::instance()->getObjectBuilder()->destroy(filter);
  }
}

/// The Filters menu's state for \p xmlName with the current selection, as
/// the menu shows it (it updates its actions when it is about to show).
bool MenuEnables(
  pqProxyGroupMenuManager* menu, pqFiltersMenuReaction* reaction, const char* xmlName)
{
  QTimer wait; // let the selection change reach the reaction
  wait.setSingleShot(true);
  wait.start(200);
  while (wait.isActive())
  {
    QApplication::processEvents(QEventLoop::AllEvents, 50);
  }
  reaction->updateEnableState(false);
  for (QAction* action : menu->actions())
  {
    vtkSMProxy* prototype = menu->getPrototype(action);
    if (prototype && std::string(prototype->GetXMLName()) == xmlName)
    {
      return action->isEnabled();
    }
  }
  Check(false, "the Filters menu lists the sampler");
  return false;
}

void TestMenu(pqPipelineSource* mesh, pqPipelineSource* obstacle)
{
  QMenu menu;
  auto* manager = new pqProxyGroupMenuManager(&menu, "ParaViewFilters");
  manager->addProxyDefinitionUpdateListener("filters");
  auto* reaction = new pqFiltersMenuReaction(manager);
  pqActiveObjects& active = pqActiveObjects::instance();
  active.setActiveSource(mesh);
  Check(MenuEnables(manager, reaction, "LeavenVolumeBlueNoiseSampler"),
    "with the mesh selected the menu offers the sampler");
  pqProxySelection both;
  both.push_back(mesh);
  both.push_back(obstacle);
  active.setSelection(both, mesh);
  Check(!MenuEnables(manager, reaction, "LeavenVolumeBlueNoiseSampler"),
    "with two sources selected ParaView 5.11 disables the sampler (its Input takes one mesh)");
  active.setActiveSource(mesh);
}
}

int main(int argc, char* argv[])
{
  if (argc < 2)
  {
    std::cerr << "usage: " << argv[0] << " <path to Leaven.so>\n";
    return EXIT_FAILURE;
  }
  // No options for Qt and ParaView (they want argv[argc] == nullptr).
  int qtArgc = 1;
  char* qtArgv[] = { argv[0], nullptr };
  QApplication application(qtArgc, qtArgv);
  pqPVApplicationCore core(qtArgc, qtArgv);
  pqServer* server = core.getObjectBuilder()->createServer(pqServerResource("builtin:"));
  QString error;
  if (!server || core.getPluginManager()->loadExtension(server, argv[1], &error, false) !=
                   pqPluginManager::LOADED)
  {
    std::cerr << "cannot load the plugin: " << error.toStdString() << "\n";
    return EXIT_FAILURE;
  }
  pqPipelineSource* mesh = MakeSphere(server, 2.0, 0.0);
  pqPipelineSource* obstacle = MakeSphere(server, 0.8, 0.0);

  TestWithObstacle(mesh, obstacle);
  TestWithoutObstacle(mesh);
  TestCancel(mesh);
  TestQualityMesh(obstacle, mesh);
  TestMenu(mesh, obstacle);

  if (Failures)
  {
    std::cerr << Failures << " failure(s)\n";
    return EXIT_FAILURE;
  }
  std::cout << "obstacle input dialog test passed\n";
  return EXIT_SUCCESS;
}
