# Leaven::ServerManager: server-manager classes that the plugin's XML names
# (they live on the client, where the proxies are). Built by the top-level
# CMakeLists.txt; paraview_add_plugin wraps them for the client-server
# interpreter through which the XML instantiates them.
set(classes
  vtkSMLeavenLengthDomain)

vtk_module_add_module(Leaven::ServerManager
  CLASSES ${classes})
