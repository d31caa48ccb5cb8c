#pragma once

#include <string>

#include "floorscan/core/point_cloud.h"
#include "floorscan/model/floor_plan.h"
#include "floorscan/plan/options.h"

namespace floorscan::plan {

// The whole `floorscan plan`: reads `input`, finds storeys, walls, rooms and openings, and writes
// plan.json, options.json, the drawings (plan.svg/png/pdf, plan.dxf) and with options.debug the
// debug/ folder into `out_dir` (created if needed). Everything is written to a staging folder
// first and moved into place only when all outputs exist, so a failure leaves no partial set.
// Throws InputError for unusable files and ProcessingError when no plan can be made (no floor,
// no walls, no closed room).
model::FloorPlan run_plan(const std::string& input, const std::string& out_dir,
                          const PlanOptions& options = {});

// The plan of a cloud already in metres with z roughly up (tests, benchmarks, other front ends);
// the same steps after reading, no files written. frame.rotation is the levelling alone, and
// frame.origin_in_input the cloud's origin.
model::FloorPlan plan_from_cloud(PointCloud cloud, const PlanOptions& options = {});

}  // namespace floorscan::plan
