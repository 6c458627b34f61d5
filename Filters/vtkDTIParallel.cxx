#include "vtkDTIParallel.h"

#include <vtkSMPTools.h>

#include <cstdlib>
#include <cstring>

namespace
{
const char* SelectThreads()
{
  if (std::getenv("VTK_SMP_BACKEND_IN_USE") != nullptr)
  {
    return "";
  }
  if (std::strcmp(vtkSMPTools::GetBackend(), "Sequential") != 0)
  {
    return "";
  }
  vtkSMPTools::SetBackend("STDThread");
  return std::strcmp(vtkSMPTools::GetBackend(), "STDThread") == 0 ? "STDThread" : "";
}

// Runs when the library is loaded (vtkDTIParallel.h).
const char* const kSelected = SelectThreads();
} // namespace

namespace dtivtk
{
const char* BackendSelectedAtLoad()
{
  return kSelected;
}
} // namespace dtivtk
