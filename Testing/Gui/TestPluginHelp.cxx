// The plugin's help in ParaView's GUI (Qt, needs an X server): loading the
// plugin registers its compiled help with the GUI's help engine, the way the
// paraview application does it (pqPluginDocumentationBehavior), and the page
// the help button (?) opens for each filter is there, with every property's
// documentation in it.
//
// Usage: TestPluginHelp <path to Leaven.so>

#include "pqObjectBuilder.h"
#include "pqPVApplicationCore.h"
#include "pqPluginDocumentationBehavior.h"
#include "pqPluginManager.h"
#include "pqServer.h"
#include "pqServerResource.h"
#include "vtkSMDocumentation.h"
#include "vtkSMProperty.h"
#include "vtkSMPropertyIterator.h"
#include "vtkSMProxy.h"
#include "vtkSMSessionProxyManager.h"
#include "vtkSmartPointer.h"

#include <QApplication>
#include <QHelpEngine>
#include <QUrl>

#include <cstdlib>
#include <iostream>

namespace
{
int Failures = 0;

void Check(bool condition, const std::string& message)
{
  if (!condition)
  {
    std::cerr << "FAILED: " << message << "\n";
    ++Failures;
  }
}

/// The help page of the filter \p name: what pqHelpReaction::showProxyHelp looks up.
void CheckPage(QHelpEngine* engine, pqServer* server, const std::string& name)
{
  const QString page = QString("filters.%1.html").arg(name.c_str());
  QByteArray html;
  for (const QString& ns : engine->registeredDocumentations())
  {
    const QUrl url(QString("qthelp://%1/Leaven/%2").arg(ns, page));
    if (engine->findFile(url).isValid())
    {
      html = engine->fileData(url);
    }
  }
  Check(!html.isEmpty(), "no help page for " + name);
  vtkSMProxy* prototype = server->proxyManager()->GetPrototypeProxy("filters", name.c_str());
  Check(prototype != nullptr, "no proxy " + name);
  if (html.isEmpty() || !prototype)
  {
    return;
  }
  Check(html.contains(prototype->GetXMLLabel()), name + ": the page has no title");
  const QString text = QString::fromUtf8(html).simplified();
  vtkSmartPointer<vtkSMPropertyIterator> properties;
  properties.TakeReference(prototype->NewPropertyIterator());
  for (properties->Begin(); !properties->IsAtEnd(); properties->Next())
  {
    // Each property's row: its name, then its documentation.
    const std::string key = properties->GetKey();
    vtkSMDocumentation* documentation = properties->GetProperty()->GetDocumentation();
    const QString description =
      documentation ? QString(documentation->GetDescription()).simplified() : QString();
    Check(!description.isEmpty(), name + (": no documentation for " + key));
    Check(
      text.contains(QString("<th>%1</th> <td> %2").arg(key.c_str(), description.toHtmlEscaped())),
      name + (": the help page has no row for " + key + " with its documentation"));
  }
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
  new pqPluginDocumentationBehavior(core.helpEngine());
  pqServer* server = core.getObjectBuilder()->createServer(pqServerResource("builtin:"));
  QString error;
  if (!server || core.getPluginManager()->loadExtension(server, argv[1], &error, false) !=
                   pqPluginManager::LOADED)
  {
    std::cerr << "cannot load the plugin: " << error.toStdString() << "\n";
    return EXIT_FAILURE;
  }
  QApplication::processEvents();
  for (const char* name : { "LeavenSurfaceSampler", "LeavenSignedDistanceField",
         "LeavenVolumeGridSampler", "LeavenVolumeBlueNoiseSampler" })
  {
    CheckPage(core.helpEngine(), server, name);
  }
  if (Failures)
  {
    std::cerr << Failures << " failure(s)\n";
    return EXIT_FAILURE;
  }
  std::cout << "plugin help test passed\n";
  return EXIT_SUCCESS;
}
