// vtkDTIParallel.h: run a filter's pipeline pass on real threads.
//
// Debian's ParaView 5.11 ships vtkSMPTools with the Sequential backend selected by default
// (STDThread is built in but must be asked for with VTK_SMP_BACKEND_IN_USE), so a vtkSMPTools::For
// in a plugin runs on one thread unless the user knows about that variable. Each filter of this
// plugin wraps its ProcessRequest in WithThreads: when nobody chose a backend (the variable is
// unset) and the active one is Sequential, the pass runs in a vtkSMPTools::LocalScope with
// STDThread, and everything outside the filter keeps the backend it had. A backend chosen by the
// user (the variable, or vtkSMPTools::SetBackend to something parallel) is left alone.
//
// The whole pass is wrapped, not single For loops, because vtkSMPThreadLocal storage belongs to
// the backend active when it is used: reducing thread-local results after the loop must happen
// under the same backend as the loop.
#pragma once

#include <vtkSMPTools.h>

#include <cstdlib>
#include <cstring>
#include <string>

namespace dtivtk
{
template <typename Work>
auto WithThreads(Work&& work) -> decltype(work())
{
  static const bool userChoseBackend = std::getenv("VTK_SMP_BACKEND_IN_USE") != nullptr;
  if (userChoseBackend || std::strcmp(vtkSMPTools::GetBackend(), "Sequential") != 0)
  {
    return work();
  }
  decltype(work()) result{};
  vtkSMPTools::LocalScope(vtkSMPTools::Config{ std::string("STDThread") }, [&] { result = work(); });
  return result;
}
} // namespace dtivtk

/// Declares the ProcessRequest override of a filter that runs its passes through WithThreads.
#define vtkDTIThreadedProcessRequestMacro()                                                      \
  vtkTypeBool ProcessRequest(                                                                    \
    vtkInformation* request, vtkInformationVector** in, vtkInformationVector* out) override      \
  {                                                                                              \
    return dtivtk::WithThreads([&] { return this->Superclass::ProcessRequest(request, in, out); }); \
  }
