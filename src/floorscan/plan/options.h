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
    double voxel = 0.015;          // m, downsampling while reading (all later stages work on it)
    std::size_t min_points = 100;  // fewer points after the outliers: nothing to plan
    cloud::OutlierOptions outliers;
    cloud::NormalOptions normals;
    cloud::LevelOptions level;
    walls::WallOptions walls;
    rooms::RoomOptions rooms;
    rooms::OpeningOptions openings;
    cloud::ExtentOptions extent;           // what the plan images cover, and their size limit
    std::string display_units = "m";       // m|cm, lengths in the drawings
    std::string orientation = "building";  // building|scan: drawings square to the walls, or not
    bool render = true;                    // plan.svg/png/pdf, plan.dxf and plan.ifc
    bool debug = false;                    // intermediate clouds and images in OUTDIR/debug
    bool local = false;  // plan.dxf in plan coordinates instead of the input's (site) coordinates
    void validate() const;
};

// options.json: every option of every stage, keys with their units ("cell_m"); read back by
// options_from_json / load_options, it reruns the same plan. Keys absent from the file keep
// their defaults; unknown keys and values of the wrong type are an InputError naming the key.
nlohmann::json to_json(const PlanOptions& options);
PlanOptions options_from_json(const nlohmann::json& json, const std::string& source = "");
PlanOptions load_options(const std::string& path);

}  // namespace floorscan::plan
