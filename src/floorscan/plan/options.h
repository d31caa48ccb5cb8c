#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "floorscan/cloud/extent.h"
#include "floorscan/cloud/level.h"
#include "floorscan/cloud/load.h"
#include "floorscan/cloud/normals.h"
#include "floorscan/cloud/outliers.h"
#include "floorscan/rooms/openings.h"
#include "floorscan/rooms/rooms.h"
#include "floorscan/walls/faces.h"

namespace floorscan::plan {

// Everything `floorscan plan` can be told, one struct per stage; written to options.json.
struct PlanOptions {
    cloud::LoadOptions load;
    double voxel = 0.015;  // m, downsampling while reading (all later stages work on it)
    cloud::OutlierOptions outliers;
    cloud::NormalOptions normals;
    cloud::LevelOptions level;
    walls::WallOptions walls;
    rooms::RoomOptions rooms;
    rooms::OpeningOptions openings;
    cloud::ExtentOptions extent;      // what the plan images cover, and their size limit
    std::string display_units = "m";  // m|cm, lengths in the drawings
    bool render = true;               // plan.svg/png/pdf and plan.dxf
    bool debug = false;               // intermediate clouds and images in OUTDIR/debug
    bool local = false;  // plan.dxf in plan coordinates instead of the input's (site) coordinates
    void validate() const;
};

nlohmann::json to_json(const PlanOptions& options);

}  // namespace floorscan::plan
