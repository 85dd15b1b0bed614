#pragma once
// The message helpers under their former name: src/map/occupancy_grid.cpp still includes
// this header and calls them as plan::formatMetres / plan::formatPoint.

#include "core/format.hpp"

namespace skelgraph::plan {

using core::formatMetres;
using core::formatPoint;

}  // namespace skelgraph::plan
