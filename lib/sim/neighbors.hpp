#pragma once
// Forwarding header: the cell list is part of the geometry component now (docs/architecture.md,
// "Components"). Include geometry/cell_list.hpp; this file goes once lib/sim includes it directly.
#include "geometry/cell_list.hpp"
