#include "vtkLeavenPieceExchange.h"

// Everything is inline in the header; this file makes the private class a pair as the module
// expects.
