#pragma once

#include "floorscan/cloud/level.h"
#include "floorscan/rooms/rooms.h"
#include "floorscan/walls/storey_walls.h"

namespace floorscan::rooms {

// Step "rooms" of one storey: the free space (floor and ceiling evidence, and a single-position
// scan's rays), the rooms the faces divide it into, and each room's ceiling heights from the
// horizontal points above the wall band. The options follow the walls' sample spacing
// (RoomOptions::for_spacing).
RoomSegmentation segment_storey(const PointCloud& levelled, const cloud::Storey& storey,
                                const walls::PlanExtent& extent, const walls::StoreyWalls& walls,
                                const Vec3d& viewpoint, const RoomOptions& options,
                                const walls::WallOptions& wall_options);

}  // namespace floorscan::rooms
