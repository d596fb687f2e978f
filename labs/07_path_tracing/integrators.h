// Lab 7's camera loop (given): what turns the three path tracers into images.
#pragma once

#include "light_power.h"
#include "mc/render.h"

#include <memory>

namespace lab7 {

enum class Strategy { Bsdf, Nee, Mis };

/// "bsdf", "nee" or "mis": the names the driver, the grader and the benchmark use.
const char* strategyName(Strategy strategy);

/// The integrator of one strategy for `scene`: pathTraceBsdf(), pathTraceNee() or
/// pathTraceMis() with the scene's lights by power and `maxDepth` bounces (≥ 0). The integrator
/// keeps what it needs of the scene's lights; the scene itself must outlive it.
mc::Integrator makeIntegrator(Strategy strategy, const mc::Scene& scene, int maxDepth);

} // namespace lab7
