#include "floorscan/sim/layout.h"

#include <gtest/gtest.h>

#include <string>

#include "floorscan/core/error.h"
#include "floorscan/model/floor_plan.h"
#include "support/test_support.h"

namespace floorscan::sim {
namespace {

using nlohmann::json;

json small_layout() {
    return json::parse(R"({
      "schema": "floorscan.layout/1",
      "name": "test",
      "capture": {"sensor": "ideal", "points": 5000},
      "levels": [{
        "name": "Ground", "floor_z": 0, "ceiling_z": 2.5,
        "walls": [
          {"id": "a", "start": [0, 0], "end": [4, 0], "thickness": 0.2},
          {"id": "b", "start": [4, 0], "end": [4, 3], "thickness": 0.2},
          {"id": "c", "start": [4, 3], "end": [0, 3], "thickness": 0.2},
          {"id": "d", "start": [0, 3], "end": [0, 0], "thickness": 0.2}
        ],
        "rooms": [{"id": "r", "name": "Room", "outline": [[0, 0], [4, 0], [4, 3], [0, 3]],
                   "ceiling": {"low": 2.2, "high": 2.5, "rise_direction_deg": 90}}],
        "openings": [
          {"id": "door", "type": "door", "wall": "a", "at": 1.0, "width": 0.9, "top": 2.0, "open": false},
          {"id": "win", "type": "window", "wall": "c", "at": 2.0, "width": 1.2, "bottom": 0.9, "top": 2.0}
        ],
        "furniture": [
          {"type": "table", "center": [2, 1.5], "size": [1.2, 0.8, 0.75]},
          {"type": "shelf", "wall": "b", "at": 1.5, "side": "left", "shelves": 3}
        ]
      }]
    })");
}

// The JSON path of the error `j` raises, or "" when it parses.
std::string error_position(const json& j) {
    try {
        parse_layout(j, "layout.json");
    } catch (const FormatError& e) {
        EXPECT_EQ(e.file(), "layout.json");
        return e.position();
    }
    return "";
}

TEST(Layout, ParsesEveryField) {
    Layout l = parse_layout(small_layout(), "layout.json");
    EXPECT_EQ(l.name, "test");
    ASSERT_EQ(l.levels.size(), 1u);
    const LayoutLevel& level = l.levels[0];
    EXPECT_EQ(level.walls.size(), 4u);
    EXPECT_DOUBLE_EQ(level.walls[1].thickness, 0.2);
    ASSERT_EQ(level.rooms.size(), 1u);
    ASSERT_TRUE(level.rooms[0].ceiling.has_value());
    EXPECT_TRUE(level.rooms[0].ceiling->sloped());
    EXPECT_DOUBLE_EQ(level.rooms[0].ceiling->high, 2.5);
    ASSERT_EQ(level.openings.size(), 2u);
    EXPECT_EQ(level.openings[0].kind, OpeningKind::kDoor);
    EXPECT_FALSE(level.openings[0].open);
    EXPECT_EQ(level.openings[1].kind, OpeningKind::kWindow);
    EXPECT_DOUBLE_EQ(level.openings[1].bottom, 0.9);
    ASSERT_EQ(level.furniture.size(), 2u);
    EXPECT_EQ(level.furniture[1].kind, FurnitureKind::kShelf);
    EXPECT_EQ(level.furniture[1].wall, "b");
    EXPECT_EQ(level.furniture[1].shelves, 3);
    EXPECT_EQ(*l.capture.sensor, "ideal");
    EXPECT_EQ(*l.capture.points, 5000u);
}

TEST(Layout, RoundTripsThroughJson) {
    Layout a = parse_layout(small_layout(), "a");
    Layout b = parse_layout(to_json(a), "b");
    EXPECT_EQ(to_json(a).dump(), to_json(b).dump());
}

TEST(Layout, ErrorsNameTheJsonPath) {
    json j = small_layout();
    j["levels"][0]["walls"][2]["thickness"] = -1;
    EXPECT_EQ(error_position(j), "levels[0].walls[2].thickness");

    j = small_layout();
    j["levels"][0]["openings"][1]["wall"] = "nope";
    EXPECT_EQ(error_position(j), "levels[0].openings[1].wall");

    j = small_layout();
    j["levels"][0]["openings"][0]["at"] = 3.9;  // runs past the wall end
    EXPECT_EQ(error_position(j), "levels[0].openings[0].at");

    j = small_layout();
    j["levels"][0]["openings"][1]["at"] = 1.0;
    j["levels"][0]["openings"][1]["wall"] = "a";  // overlaps the door
    EXPECT_EQ(error_position(j), "levels[0].openings[1]");

    j = small_layout();
    j["levels"][0]["rooms"][0]["outline"][2] = json::array({3.0, 2.0});  // edge off every wall
    EXPECT_EQ(error_position(j), "levels[0].rooms[0].outline[1]");

    j = small_layout();
    j["levels"][0]["furniture"][0]["type"] = "piano";
    EXPECT_EQ(error_position(j), "levels[0].furniture[0].type");

    j = small_layout();
    j["levels"][0]["walls"][0]["colour"] = "red";
    EXPECT_EQ(error_position(j), "levels[0].walls[0].colour");

    j = small_layout();
    j["levels"][0]["walls"][0].erase("start");
    EXPECT_EQ(error_position(j), "levels[0].walls[0]");

    j = small_layout();
    j["levels"][0]["walls"][1]["id"] = "a";
    EXPECT_EQ(error_position(j), "levels[0].walls[1].id");

    j = small_layout();
    j["levels"][0]["rooms"][0]["outline"] = json::parse("[[0,0],[4,3],[4,0],[0,3]]");  // bow tie
    EXPECT_NE(error_position(j), "");

    j = small_layout();
    j["schema"] = "floorscan.layout/9";
    EXPECT_EQ(error_position(j), "schema");
}

// Two storeys: a stair up, a void above, an attic ceiling, a hung cupboard, an unscanned room.
json storeys_layout() {
    json j = small_layout();
    json upper = j["levels"][0];
    j["levels"][0]["stairs"] = json::parse(
        R"([{"id": "st", "start": [0.8, 0.6], "direction_deg": 0, "width": 0.9, "length": 2.6,
             "steps": 14}])");
    j["levels"][0]["furniture"].push_back(json::parse(
        R"({"type": "cupboard", "wall": "c", "at": 3.0, "side": "left", "size": [0.8, 0.35, 0.7],
            "elevation": 1.45})"));
    j["levels"][0]["rooms"][0].erase("ceiling");
    upper["name"] = "Upper";
    upper["floor_z"] = 2.8;
    upper["ceiling_z"] = 5.3;
    upper["voids"] = json::parse("[[[3, 2], [3.8, 2], [3.8, 2.8], [3, 2.8]]]");
    upper["rooms"][0]["ceiling"] =
        json::parse(R"({"low": 1.0, "high": 2.5, "rise_direction_deg": 90, "shape": "gable",
                        "cap": 2.3})");
    upper["rooms"][0]["scanned"] = false;
    for (auto& o : upper["openings"]) o["top"] = 0.95;  // under the knee-high eaves
    upper["openings"][1]["bottom"] = 0.5;
    j["levels"].push_back(upper);
    return j;
}

TEST(Layout, StairsVoidsGablesElevationAndUnscannedRoomsRoundTrip) {
    Layout a = parse_layout(storeys_layout(), "a");
    ASSERT_EQ(a.levels.size(), 2u);
    ASSERT_EQ(a.levels[0].stairs.size(), 1u);
    EXPECT_EQ(a.levels[0].stairs[0].steps, 14);
    EXPECT_DOUBLE_EQ(a.levels[0].furniture.back().elevation, 1.45);
    const LayoutCeiling& c = *a.levels[1].rooms[0].ceiling;
    EXPECT_TRUE(c.gable);
    EXPECT_DOUBLE_EQ(c.top(), 2.3);
    EXPECT_FALSE(a.levels[1].rooms[0].scanned);
    ASSERT_EQ(a.levels[1].voids.size(), 1u);
    Layout b = parse_layout(to_json(a), "b");
    EXPECT_EQ(to_json(a).dump(), to_json(b).dump());
    std::vector<Vec2> foot = a.levels[0].stairs[0].footprint();
    EXPECT_NEAR(model::polygon_area(foot), 0.9 * 2.6, 1e-12);
}

TEST(Layout, StairsAndVoidsAreValidated) {
    json j = storeys_layout();
    j["levels"][0]["stairs"][0]["steps"] = 6;  // 47 cm risers
    EXPECT_EQ(error_position(j), "levels[0].stairs[0]");
    j = storeys_layout();
    j["levels"][1]["voids"][0] = json::parse("[[3, 2], [3.8, 2.8], [3.8, 2], [3, 2.8]]");
    EXPECT_EQ(error_position(j), "levels[1].voids[0]");  // not convex
    j = storeys_layout();
    j["levels"][0]["voids"] = j["levels"][1]["voids"];
    EXPECT_EQ(error_position(j), "levels[0].voids[0]");  // no slab under the ground floor
    j = storeys_layout();
    j["levels"][1]["rooms"][0]["ceiling"]["cap"] = 0.9;
    EXPECT_EQ(error_position(j), "levels[1].rooms[0].ceiling.cap");
    j = storeys_layout();
    j["levels"][1]["stairs"] = j["levels"][0]["stairs"];  // the top level has none above
    EXPECT_EQ(error_position(j), "levels[1].stairs[0].rise");
    j = storeys_layout();
    j["levels"][0]["furniture"].back()["elevation"] = -1;
    EXPECT_EQ(error_position(j), "levels[0].furniture[2].elevation");
}

TEST(Layout, LoadReportsFileProblems) {
    std::string dir = floorscan::testing::temp_dir("layout");
    EXPECT_THROW(load_layout(dir + "/missing.json"), InputError);
    floorscan::testing::write_text(dir + "/bad.json", "{\"levels\": [");
    try {
        load_layout(dir + "/bad.json");
        FAIL() << "expected a FormatError";
    } catch (const FormatError& e) {
        EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos);
    }
}

TEST(Layout, TransformMovesEverything) {
    Layout l = parse_layout(small_layout(), "a");
    transform_layout(l, 90, Vec2(10, 0));
    const LayoutWall& a = l.levels[0].walls[0];
    EXPECT_NEAR(a.start.x(), 10, 1e-12);
    EXPECT_NEAR(a.end.x(), 10, 1e-12);
    EXPECT_NEAR(a.end.y(), 4, 1e-12);
    EXPECT_NEAR(l.levels[0].furniture[0].center.x(), 10 - 1.5, 1e-12);
    EXPECT_NEAR(l.levels[0].furniture[0].rotation_deg, 90, 1e-12);
    EXPECT_NEAR(l.levels[0].rooms[0].ceiling->rise_direction_deg, 180, 1e-12);
    validate_layout(l, "a");
}

}  // namespace
}  // namespace floorscan::sim
