#include "floorscan/rooms/rooms.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "floorscan/core/error.h"

namespace floorscan::rooms {
namespace {

using walls::Direction;
using walls::Face;
using walls::Raster;

const std::vector<Direction> kAxes = {{0.0, 0.5}, {M_PI / 2, 0.5}};

// The face along the segment a-b whose free side is `normal` (axis-aligned here).
Face face(const Vec2d& a, const Vec2d& b, const Vec2d& normal) {
    Face f;
    f.direction = std::abs(normal.x()) > 0.5 ? 0 : 1;
    f.normal = normal;
    f.offset = normal.dot(a);
    f.s_min = std::min(f.s_of(a), f.s_of(b));
    f.s_max = std::max(f.s_of(a), f.s_of(b));
    f.observed_fraction = f.band_coverage = 1;
    return f;
}

Raster empty_free() { return Raster(Vec2d(-4, -4), Vec2d(16, 8), 0.05, CV_8U); }

void fill(Raster& free, double x0, double y0, double x1, double y1) {
    cv::rectangle(free.image, free.pixel_of({x0, y0}), free.pixel_of({x1, y1}), cv::Scalar(255),
                  cv::FILLED);
}

// Three faces of a room [0, ...] x [0, y1] seen from inside: the wall at x = 0 and the two long
// walls, which end at x = long_end.
std::vector<Face> box_faces(double y1, double long_end) {
    return {face({0, 0}, {0, y1}, {1, 0}), face({0, 0}, {long_end, 0}, {0, 1}),
            face({0, y1}, {long_end, y1}, {0, -1})};
}

TEST(Rooms, ClosedRoomSnapsToItsFaces) {
    auto faces = box_faces(4, 5);
    faces.push_back(face({5, 0}, {5, 4}, {-1, 0}));
    Raster free = empty_free();
    fill(free, 0.1, 0.1, 4.9, 3.9);
    RoomSegmentation seg = segment_rooms(faces, kAxes, free, RoomOptions{});
    ASSERT_EQ(seg.rooms.size(), 1u);
    EXPECT_NEAR(seg.rooms[0].length_m, 5.0, 0.01);
    EXPECT_NEAR(seg.rooms[0].width_m, 4.0, 0.01);
    EXPECT_NEAR(seg.rooms[0].area_m2, 20.0, 0.1);
}

// A long room seen from near one end: the long walls are seen for 6 of their 9 m, the far wall
// only in its middle, the floor to 7 m. The open side moves out onto the far wall.
TEST(Rooms, OpenSideReachesASparselySeenFarWall) {
    auto faces = box_faces(4, 6);
    faces.push_back(face({9, 1.2}, {9, 2.8}, {-1, 0}));
    Raster free = empty_free();
    fill(free, 0.1, 0.1, 7.0, 3.9);
    RoomSegmentation seg = segment_rooms(faces, kAxes, free, RoomOptions{});
    ASSERT_EQ(seg.rooms.size(), 1u);
    EXPECT_NEAR(seg.rooms[0].length_m, 9.0, 0.05);
    EXPECT_NEAR(seg.rooms[0].width_m, 4.0, 0.05);
}

// The long room again, but a wall stands where the floor ends: its near face was seen only beside a
// doorway, its far face (from the next room) in full. The side must not jump over that wall to
// the face beyond.
TEST(Rooms, OpenSideNeverExtendsThroughAWall) {
    auto faces = box_faces(4, 6);
    faces.push_back(face({7.05, 1.5}, {7.05, 2.3}, {-1, 0}));
    faces.push_back(face({7.17, 0}, {7.17, 4}, {1, 0}));
    faces.push_back(face({9, 1.2}, {9, 2.8}, {-1, 0}));
    Raster free = empty_free();
    fill(free, 0.1, 0.1, 7.0, 3.9);
    RoomSegmentation seg = segment_rooms(faces, kAxes, free, RoomOptions{});
    ASSERT_EQ(seg.rooms.size(), 1u);
    EXPECT_NEAR(seg.rooms[0].length_m, 7.05, 0.1);
    EXPECT_NEAR(seg.rooms[0].width_m, 4.0, 0.05);
}

// Floor seen through the gap past a wall's end (and through its openings) does not widen the
// room: the side moves in onto the wall that runs along most of it.
TEST(Rooms, OpenSideStopsAtTheWallTheFloorLeaksPast) {
    auto faces = box_faces(4, 4.5);
    faces.push_back(face({6, 0}, {6, 4}, {-1, 0}));
    Raster free = empty_free();
    fill(free, 0.1, 0.1, 5.9, 3.9);
    fill(free, 3.0, -2.0, 5.9, 0.0);
    RoomSegmentation seg = segment_rooms(faces, kAxes, free, RoomOptions{});
    ASSERT_GE(seg.rooms.size(), 1u);
    EXPECT_NEAR(seg.rooms[0].width_m, 4.0, 0.05);
    EXPECT_NEAR(seg.rooms[0].length_m, 6.0, 0.05);
}

// From a single position, an open space beside the scanner's room is a glimpse through an
// opening: it is kept without a viewpoint and dropped with one.
TEST(Rooms, SinglePositionScanKeepsOnlyItsOwnOpenSpace) {
    auto faces = box_faces(4, 4.5);
    faces.push_back(face({6, 0}, {6, 4}, {-1, 0}));
    faces.push_back(face({10, 0}, {10, 3}, {1, 0}));
    faces.push_back(face({10, 0}, {12, 0}, {0, 1}));
    Raster free = empty_free();
    fill(free, 0.1, 0.1, 5.9, 3.9);
    fill(free, 3.0, -2.0, 5.9, 0.0);
    fill(free, 10.1, 0.1, 14.0, 3.0);
    RoomSegmentation all = segment_rooms(faces, kAxes, free, RoomOptions{});
    ASSERT_EQ(all.rooms.size(), 2u);
    const Vec2d viewpoint(3, 2);
    RoomSegmentation own = segment_rooms(faces, kAxes, free, RoomOptions{}, &viewpoint);
    ASSERT_EQ(own.rooms.size(), 1u);
    EXPECT_NEAR(own.rooms[0].length_m, 6.0, 0.05);
}

TEST(Rooms, OptionsAreValidated) {
    RoomOptions options;
    options.open_side_clip = 0;
    EXPECT_THROW(options.validate(), UsageError);
}

}  // namespace
}  // namespace floorscan::rooms
