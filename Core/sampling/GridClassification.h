#pragma once
/// \file GridClassification.h
/// Deciding the grid sampler's lattice points, brick by brick: inside the
/// domain with the clearance, exactly (the paper's Algorithm 2 with exact
/// distances in place of the field's). Internal to the grid sampler.

#include "domain/VolumeDomain.h"
#include "sampling/GridSurfaces.h"
#include "sampling/VolumeGridSampler.h"
#include "support/Progress.h"

#include <cstdint>
#include <vector>

namespace leaven::grid {

/// Every lattice point by VolumeDomain::contains(): for fields whose sign may jump off the surface.
void classifyPointByPoint(const LatticeLayout& lattice, const VolumeDomain& domain, std::vector<std::uint64_t>& bits,
                          const Progress& progress);

/// Decides every brick into the bitset; with \p distances, also keeps each
/// brick's signed distances (of its passing points, in local order).
void classifyBricks(const LatticeLayout& lattice, const BrickGrid& bricks, const std::vector<Surface>& surfaces,
                    const VolumeDomain& domain, double clearance, double band, bool signOnly,
                    std::vector<std::uint64_t>& bits, std::vector<std::vector<double>>* distances,
                    VolumeGridSamples::Stats& st, const Progress& progress);

} // namespace leaven::grid
