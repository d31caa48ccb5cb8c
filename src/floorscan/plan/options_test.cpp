#include "floorscan/plan/options.h"

#include <gtest/gtest.h>

#include "floorscan/core/error.h"

namespace floorscan::plan {
namespace {

// Options changed from their defaults in every stage, so that a key written but read back into
// the wrong field, or not at all, changes the second file.
PlanOptions every_option_changed() {
    PlanOptions o;
    o.load.units = "cm";
    o.load.up = "+y";
    o.load.mesh_spacing_m = 0.02;
    o.voxel = 0.02;
    o.min_points = 200;
    o.outliers.cell = 0.2;
    o.outliers.min_neighbors = 4;
    o.normals.radius = 0.07;
    o.normals.share_cube = 0.02;
    o.level.max_storey_height = 7;
    o.walls.band_height = 0.5;
    o.walls.rays.test_rays = 5000;
    o.walls.min_above_floor_m = 0.06;
    o.rooms.cell = 0.04;
    o.rooms.ceiling_search_above_m = 0.3;
    o.openings.recess_m = 0.02;
    o.display_units = "cm";
    o.render = false;
    return o;
}

TEST(Options, WriteReadWriteGivesTheSameFile) {
    const nlohmann::json first = to_json(every_option_changed());
    const nlohmann::json second = to_json(options_from_json(first));
    EXPECT_EQ(first, second);
    EXPECT_NE(first, to_json(PlanOptions{}));
}

TEST(Options, KeysCarryTheirUnits) {
    const nlohmann::json j = to_json(PlanOptions{});
    EXPECT_TRUE(j.at("rooms").contains("cell_m"));
    EXPECT_TRUE(j.at("openings").contains("recess_m"));
    EXPECT_TRUE(j.at("normals").contains("share_cube_m"));
    EXPECT_TRUE(j.at("walls").at("rays").contains("voxel_m"));
    EXPECT_DOUBLE_EQ(j.at("voxel_m").get<double>(), 0.015);
}

TEST(Options, EveryOpeningOptionHasAKey) {
    // Every field of OpeningOptions is a double, so the struct's size counts them.
    const nlohmann::json j = to_json(PlanOptions{});
    EXPECT_EQ(j.at("openings").size(), sizeof(rooms::OpeningOptions) / sizeof(double));
}

TEST(Options, AbsentKeysKeepTheirDefaults) {
    const PlanOptions o = options_from_json(nlohmann::json{{"rooms", {{"cell_m", 0.04}}}});
    EXPECT_DOUBLE_EQ(o.rooms.cell, 0.04);
    EXPECT_DOUBLE_EQ(o.rooms.min_area, PlanOptions{}.rooms.min_area);
}

TEST(Options, UnknownKeysAndWrongTypesNameTheKey) {
    try {
        options_from_json(nlohmann::json{{"walls", {{"band_heigth_m", 0.5}}}}, "o.json");
        FAIL() << "an unknown key was accepted";
    } catch (const InputError& e) {
        EXPECT_EQ(e.position(), "walls.band_heigth_m");
        EXPECT_EQ(e.file(), "o.json");
    }
    try {
        options_from_json(nlohmann::json{{"rooms", {{"cell_m", "big"}}}}, "o.json");
        FAIL() << "a string was accepted as a number";
    } catch (const InputError& e) {
        EXPECT_EQ(e.position(), "rooms.cell_m");
    }
    EXPECT_THROW(options_from_json(nlohmann::json::array()), InputError);
}

}  // namespace
}  // namespace floorscan::plan
