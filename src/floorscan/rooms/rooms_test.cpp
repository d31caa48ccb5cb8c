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

// How many room polygons hold each cell of the raster (CV_32S).
cv::Mat polygon_count(const RoomSegmentation& seg, const Raster& free) {
    cv::Mat count = cv::Mat::zeros(free.rows(), free.cols(), CV_32S);
    for (const auto& room : seg.rooms) {
        std::vector<cv::Point> pts;
        for (const auto& p : room.polygon) pts.push_back(free.pixel_of(p));
        cv::Mat mask = cv::Mat::zeros(free.rows(), free.cols(), CV_8U);
        cv::fillPoly(mask, std::vector<std::vector<cv::Point>>{pts}, cv::Scalar(1));
        cv::Mat as_int;
        mask.convertTo(as_int, CV_32S);
        count += as_int;
    }
    return count;
}

// The share of the seen floor inside some room's polygon (the floor coverage of `eval`).
double covered_share(const RoomSegmentation& seg, const Raster& free) {
    const cv::Mat floor = free.image != 0;
    return cv::countNonZero(floor & (polygon_count(seg, free) > 0)) /
           static_cast<double>(std::max(1, cv::countNonZero(floor)));
}

// The area inside two room polygons, beyond a cell's width of rounding where they meet.
double polygon_overlap_m2(const RoomSegmentation& seg, const Raster& free) {
    cv::Mat twice = polygon_count(seg, free) > 1;
    cv::erode(twice, twice, cv::Mat());
    return cv::countNonZero(twice) * free.cell * free.cell;
}

// An L-shaped room (6 x 3 m and 3 x 2 m, 24 m2) whose south face stops 1.5 m and west face
// 0.4 m short of their corner (a window, a coarse mesh), the floor seen inside only: the corner
// is closed round the unseen stretch, and the room is the L, not the rectangle of its floor.
TEST(Rooms, CornerGapWhereTheFloorIsUnseenIsClosed) {
    std::vector<Face> faces = {face({1.5, 0}, {6, 0}, {0, 1}), face({6, 0}, {6, 3}, {-1, 0}),
                               face({3, 3}, {6, 3}, {0, -1}),  face({3, 3}, {3, 5}, {-1, 0}),
                               face({0, 5}, {3, 5}, {0, -1}),  face({0, 0.4}, {0, 5}, {1, 0})};
    Raster free = empty_free();
    fill(free, 0.1, 0.1, 5.9, 2.9);
    fill(free, 0.1, 2.9, 2.9, 4.9);
    RoomSegmentation seg = segment_rooms(faces, kAxes, free, RoomOptions{});
    ASSERT_EQ(seg.rooms.size(), 1u);
    EXPECT_NEAR(seg.rooms[0].area_m2, 24.0, 0.3);
    // Each corner of the L within 3 cm of a vertex (the closed corner at the origin included).
    for (const Vec2d& corner : {Vec2d(0, 0), Vec2d(6, 0), Vec2d(6, 3), Vec2d(0, 5), Vec2d(3, 5)}) {
        double nearest = 1e9;
        for (const auto& p : seg.rooms[0].polygon) nearest = std::min(nearest, (p - corner).norm());
        EXPECT_LT(nearest, 0.03) << corner.transpose();
    }
    EXPECT_GT(covered_share(seg, free), 0.98);
}

// A 9 x 6 m open-plan space with a 3 m partition stub from the south wall at x = 4.5 (a 3 m
// passage beside it) and a 2 m stretch of the south wall unseen at its west corner: one room of
// 54 m2, not the half on one side of the stub.
TEST(Rooms, OpenPlanWithAStubIsOneRoom) {
    std::vector<Face> faces = {
        face({2, 0}, {9, 0}, {0, 1}),        face({9, 0}, {9, 6}, {-1, 0}),
        face({0, 6}, {9, 6}, {0, -1}),       face({0, 0}, {0, 6}, {1, 0}),
        face({4.45, 0}, {4.45, 3}, {-1, 0}), face({4.55, 0}, {4.55, 3}, {1, 0})};
    Raster free = Raster(Vec2d(-4, -4), Vec2d(13, 10), 0.05, CV_8U);
    fill(free, 0.1, 0.1, 8.9, 5.9);
    cv::rectangle(free.image, free.pixel_of({4.42, 0}), free.pixel_of({4.58, 3.02}), cv::Scalar(0),
                  cv::FILLED);
    RoomSegmentation seg = segment_rooms(faces, kAxes, free, RoomOptions{});
    ASSERT_EQ(seg.rooms.size(), 1u);
    EXPECT_NEAR(seg.rooms[0].area_m2, 54.0, 0.6);
    EXPECT_GT(covered_share(seg, free), 0.98);
}

// Two 4 x 5 m rooms either side of a 10 cm partition that runs 0.3 m short of the seen floor's
// ends; their long walls were never found (knee walls under a sloped roof): the floor is one open
// space round the partition's ends, yet two rooms, one each side, that do not overlap.
TEST(Rooms, PartitionAcrossAnOpenSpaceGivesTwoRooms) {
    std::vector<Face> faces = {face({0, 0}, {0, 5}, {1, 0}), face({8.1, 0}, {8.1, 5}, {-1, 0}),
                               face({4, 0.3}, {4, 4.7}, {-1, 0}),
                               face({4.1, 0.3}, {4.1, 4.7}, {1, 0})};
    Raster free = empty_free();
    fill(free, 0.1, 0.1, 3.95, 4.9);
    fill(free, 4.15, 0.1, 8.0, 4.9);
    fill(free, 3.95, 0.1, 4.15, 0.25);
    fill(free, 3.95, 4.75, 4.15, 4.9);
    RoomSegmentation seg = segment_rooms(faces, kAxes, free, RoomOptions{});
    ASSERT_EQ(seg.rooms.size(), 2u);
    for (const auto& room : seg.rooms) EXPECT_NEAR(room.area_m2, 19.5, 1.0);
    EXPECT_GT(covered_share(seg, free), 0.97);
    EXPECT_LT(polygon_overlap_m2(seg, free), 0.05);
}

// A 10 x 8 m hall whose walls were found only as three 0.5 m fragments (along 4 % of its
// outline): no wall closes a space, but its seen floor is still the storey's room.
TEST(Rooms, HallWithFragmentsOfWallsIsItsSeenFloor) {
    std::vector<Face> faces = {face({0, 3}, {0, 3.5}, {1, 0}), face({4, 8}, {4.5, 8}, {0, -1}),
                               face({10, 2}, {10, 2.5}, {-1, 0})};
    Raster free = Raster(Vec2d(-4, -4), Vec2d(14, 12), 0.05, CV_8U);
    fill(free, 0.1, 0.1, 9.9, 7.9);
    RoomSegmentation seg = segment_rooms(faces, kAxes, free, RoomOptions{});
    ASSERT_EQ(seg.rooms.size(), 1u);
    EXPECT_NEAR(seg.rooms[0].area_m2, 9.8 * 7.8, 1.5);  // the seen floor, 10 cm inside the walls
    EXPECT_GT(covered_share(seg, free), 0.97);
}

// A 6 x 4 m room whose north wall was found as three 1.5 m faces between windows: no face runs
// along half of the north edge by itself, together they do, and the edge snaps to their line.
TEST(Rooms, WallFoundInPiecesStillHoldsTheOutline) {
    std::vector<Face> faces = {
        face({0, 0}, {6, 0}, {0, 1}),        face({6, 0}, {6, 4}, {-1, 0}),
        face({0, 0}, {0, 4}, {1, 0}),        face({0, 4}, {1.5, 4}, {0, -1}),
        face({2.25, 4}, {3.75, 4}, {0, -1}), face({4.5, 4}, {6, 4}, {0, -1})};
    Raster free = empty_free();
    fill(free, 0.15, 0.15, 5.85, 3.8);
    RoomSegmentation seg = segment_rooms(faces, kAxes, free, RoomOptions{});
    ASSERT_EQ(seg.rooms.size(), 1u);
    EXPECT_NEAR(seg.rooms[0].width_m, 4.0, 0.01);
    EXPECT_NEAR(seg.rooms[0].length_m, 6.0, 0.01);
}

TEST(Rooms, OptionsAreValidated) {
    RoomOptions options;
    options.open_side_clip = 0;
    EXPECT_THROW(options.validate(), UsageError);
    options = RoomOptions{};
    options.max_unseen_gap_m = -1;
    EXPECT_THROW(options.validate(), UsageError);
}

}  // namespace
}  // namespace floorscan::rooms
