#include "calibrate/schema.hpp"

#include "calibrate/core/calibration.hpp"
#include "calibrate/experiment/import.hpp"
#include "calibrate/sweep/sweep.hpp"

namespace aggfit {

const SchemaNode& aggfit_schema() {
  static const SchemaNode root =
      schema::extended(engine_schema(), {import_schema_section(), synthetic_schema_section(),
                                         calibration_schema_section(), sweep_schema_section()});
  return root;
}

}  // namespace aggfit
