// vtkDTIParallel.h: the plugin's filters run on threads, chosen once, when the plugin loads.
//
// Debian's ParaView 5.11 ships vtkSMPTools with the Sequential backend selected by default
// (STDThread is built in but must be asked for with VTK_SMP_BACKEND_IN_USE), so a
// vtkSMPTools::For in a plugin would run on one thread unless the user knows about that
// variable. When the plugin's filter library is loaded (in the client, pvserver and pvbatch
// alike: a static initializer of vtkDTIParallel.cxx), and nobody chose a backend (the variable is
// unset) and the active one is Sequential, it selects STDThread for the whole process, once.
// A backend chosen by the user, through the variable, is left alone: VTK_SMP_BACKEND_IN_USE=
// Sequential runs everything on one thread. ParaView's own vtkSMPTools filters run threaded too
// from then on, as they would with the variable set.
//
// Once, not per filter pass: switching the backend around each pass (as the plugin did before)
// costs nothing measurable but is global state changed under other filters' feet, and
// vtkSMPThreadLocal storage belongs to the backend active when it is used.
#pragma once

#include "DTIFibersFiltersModule.h" // for export macro

namespace dtivtk
{
/// The backend that the plugin selected when it loaded: "STDThread" when it switched from
/// Sequential, "" when it left the backend alone (the user chose one, or it was parallel).
DTIFIBERSFILTERS_EXPORT const char* BackendSelectedAtLoad();
} // namespace dtivtk
