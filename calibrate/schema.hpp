// The schema of every aggfit config: the engine's (the model, MODEL.md §1-10, and `parallel`)
// with the study sections of the layers above it, each written in its own layer:
// `import` and `synthetic` (calibrate/experiment/experiment_schema.cpp), `calibration`
// (calibrate/core/calibration_schema.cpp) and `sweep` (calibrate/sweep/sweep_schema.cpp).
#pragma once

#include "engine/config/schema.hpp"

namespace aggfit {

// Root section of an aggfit config file, as the `aggfit` commands load it.
const SchemaNode& aggfit_schema();

}  // namespace aggfit
