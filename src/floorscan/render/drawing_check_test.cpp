#include "floorscan/render/drawing_check.h"

#include <gtest/gtest.h>

#include "floorscan/model/drawing_frame.h"
#include "floorscan/sim/presets.h"
#include "floorscan/sim/scene.h"
#include "support/sample_plans.h"

// The drawing check on the simulator's ground-truth plans: every preset, turned by an odd angle
// (drawn square to the page again), and random apartments of 2 to 9 rooms. The plans `floorscan
// plan` makes of their scans are checked by bench/drawing/run.sh (BENCHMARKS.md).
namespace floorscan::render {
namespace {

std::size_t collisions(model::FloorPlan plan, const std::string& name) {
    model::set_drawing_rotations(plan, "building");
    PlanDrawing drawing = lay_out_plan(plan, RenderOptions{});
    std::size_t n = 0;
    for (const auto& level : drawing.levels) {
        DrawingCheck check = check_drawing(level);
        n += check.count();
        for (const auto& c : check.collisions) ADD_FAILURE() << name << ": " << c;
        EXPECT_GT(check.texts, 0u) << name;
        // Turned square: the longest wall runs along the page.
        double longest = 0, off_axis = 0;
        for (const auto& w : level.walls) {
            for (std::size_t i = 0; i < w.outline.size(); ++i) {
                Vec2 e = w.outline[(i + 1) % w.outline.size()] - w.outline[i];
                if (e.norm() > longest) {
                    longest = e.norm();
                    off_axis = std::min(std::abs(e.x()), std::abs(e.y())) / e.norm();
                }
            }
        }
        EXPECT_LT(off_axis, 1e-6) << name;
    }
    return n;
}

model::FloorPlan ground_truth(sim::Layout layout, double degrees) {
    sim::transform_layout(layout, degrees, Vec2(3.5, -1.25));
    return sim::ground_truth(layout, sim::build_scene(layout));
}

TEST(DrawingCheck, EveryPresetIsClear) {
    for (const auto& preset : sim::preset_list()) {
        SCOPED_TRACE(preset.name);
        EXPECT_EQ(collisions(ground_truth(sim::preset_layout(preset.name), 23), preset.name), 0u);
    }
}

TEST(DrawingCheck, RandomApartmentsAreClear) {
    for (int rooms : {2, 3, 5, 7, 9}) {
        for (std::uint64_t seed : {1, 2, 3}) {
            sim::RandomApartmentOptions options;
            options.rooms = rooms;
            options.seed = seed;
            std::string name =
                "random " + std::to_string(rooms) + " rooms, seed " + std::to_string(seed);
            SCOPED_TRACE(name);
            EXPECT_EQ(collisions(ground_truth(sim::random_apartment(options), 0), name), 0u);
        }
    }
}

// The check sees what it is meant to: a label moved onto a wall, two swings on one spot, a
// dimension line through a room.
TEST(DrawingCheck, FindsPlantedCollisions) {
    LevelLayout l =
        layout_level(test_plans::apartment(0).levels[0], RenderOptions{}, cairo_text_measure());
    ASSERT_EQ(check_drawing(l).count(), 0u);
    LevelLayout label = l;
    label.room_labels[0].center = label.walls[0].outline[0];
    EXPECT_GE(check_drawing(label).count(), 2u);  // on the wall and out of its room
    LevelLayout swings = l;
    swings.openings.push_back(swings.openings[0]);
    EXPECT_GE(check_drawing(swings).count(), 1u);
    LevelLayout through = l;
    ASSERT_FALSE(through.dimensions.empty());
    Box room = bounds(through.rooms[0].polygon);
    through.dimensions[0].line_from = room.min + Vec2(5, 5);
    through.dimensions[0].line_to = room.max - Vec2(5, 5);
    bool found = false;
    for (const auto& c : check_drawing(through).collisions) {
        found = found || c.find("through a room") != std::string::npos;
    }
    EXPECT_TRUE(found);
}

}  // namespace
}  // namespace floorscan::render
