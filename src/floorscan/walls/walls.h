#pragma once

#include <vector>

#include "floorscan/model/floor_plan.h"
#include "floorscan/walls/faces.h"

namespace floorscan::walls {

// A wall built from one face or a back-to-back pair of faces.
struct WallFaces {
    model::Wall wall;
    int face_a = -1;  // index into the faces
    int face_b = -1;  // the opposite face, or -1 for a wall seen from one side only
    // Further faces of either side of a paired wall: what other rooms saw of that side, set
    // apart from face_a or face_b by drift.
    std::vector<int> joined;
    // Height of the ceiling the wall meets (the highest along it, m in the levelled frame); 0
    // where unknown (the storey's ceiling).
    double top_z = 0;
};

// Pairs opposite-facing parallel faces min..max_thickness apart (with no free space between
// them, which the faces' free sides already guarantee) into walls with thickness; further faces
// along a paired wall, within merge_distance of one of its faces on the same side, join it. A
// single face becomes a wall whose centre line lies default_thickness/2 behind it, thickness
// unknown. Wall ends near another wall's centre line are extended or trimmed to meet it, as centre
// lines do at corners. Ids are "w1", "w2", ... in order of decreasing length.
std::vector<WallFaces> build_walls(const std::vector<Face>& faces, double height_m,
                                   const WallOptions& options);

}  // namespace floorscan::walls
