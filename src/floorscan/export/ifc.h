#pragma once

#include <string>

#include "floorscan/model/floor_plan.h"

namespace floorscan::exporter {

// How plan.ifc is written (docs/outputs.md, "plan.ifc"). Lengths in metres.
struct IfcOptions {
    double default_wall_thickness_m = 0.10;  // walls whose thickness was not measured (m)
    double default_height_m = 2.5;           // walls and rooms with no height (m)
    // FILE_NAME's time stamp and IfcOwnerHistory's CreationDate. Empty: the Unix epoch, so that
    // the same plan always gives the same file; "now" or an ISO 8601 date-time sets one.
    std::string timestamp;
    std::string project_name = "floorscan plan";
    void validate() const;  // throws UsageError (stage "ifc")
};

// Writes an IFC4 file (ISO 10303-21, DesignTransferView) atomically: IfcProject, IfcSite,
// IfcBuilding, one IfcBuildingStorey per level at its floor elevation; walls as IfcWall with an
// axis and a body extruded from the rectangle of the plan views' wall outline
// (model/wall_outline.h), a material layer set and Qto_WallBaseQuantities; doors and windows as
// IfcOpeningElement voiding their wall, filled by IfcDoor / IfcWindow with their sizes; plain
// openings as an IfcOpeningElement alone; rooms as IfcSpace, the polygon extruded to the ceiling,
// with Qto_SpaceBaseQuantities. GlobalIds derive from the plan's input and each element's level
// and id. Non-finite geometry is left out with a warning. Throws UsageError for bad options and
// OutputError when the file cannot be written.
void write_ifc(const model::FloorPlan& plan, const std::string& path,
               const IfcOptions& options = {});

}  // namespace floorscan::exporter
