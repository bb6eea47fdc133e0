/// @brief sampleSphere: Metropolis–Hastings moves on one fruit's sphere, targeting its exact GP marginal times the
/// sphere prior.
#pragma once

#include "engine/core/random.h"
#include "engine/segmentation/gpis_component.h"
#include "engine/segmentation/shape_prior.h"

namespace pomeseg::segmentation {

/// Proposals made and accepted (for the acceptance rates runs report).
struct ShapeMoves {
  long long proposed = 0;
  long long accepted = 0;
};

/// Moves the component's sphere (c, r) by Metropolis–Hastings with target p(D_k | c, r) p(r) p(c) · [the centre lies
/// behind every part of the component] (the exact GP
/// marginal: only α = L⁻¹ r changes with the sphere, O(n²) per proposal). First an independence proposal from a
/// Laplace-style Gaussian around the sphere fitted to the component's points (computed from its data alone, so the
/// proposal does not depend on the current sphere), then `randomWalkSteps` random-walk proposals with that Gaussian's
/// covariance (scaled by 2.38 / √4). Each is accepted with the Metropolis–Hastings ratio: the chain keeps the
/// posterior of the sphere given the component's parts.
void sampleSphere(GpisComponent& component, const ShapePrior& prior, core::Rng& rng, int randomWalkSteps,
                  ShapeMoves& moves);

}  // namespace pomeseg::segmentation
