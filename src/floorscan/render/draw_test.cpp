#include "floorscan/render/draw.h"

#include <cairo.h>
#include <gtest/gtest.h>

#include "support/sample_plans.h"

namespace floorscan::render {
namespace {

std::vector<DrawnText> drawn_texts(const LevelLayout& layout) {
    cairo_surface_t* surface = cairo_recording_surface_create(CAIRO_CONTENT_COLOR, nullptr);
    cairo_t* cr = cairo_create(surface);
    std::vector<DrawnText> texts;
    draw_level(cr, layout, Vec2::Zero(), &texts);
    EXPECT_EQ(cairo_status(cr), CAIRO_STATUS_SUCCESS);
    cairo_destroy(cr);
    cairo_surface_destroy(surface);
    return texts;
}

TEST(Draw, EveryTextIsLegibleAndOnThePage) {
    TextMeasure measure = cairo_text_measure();
    for (const auto& plan : {test_plans::rectangular_room(), test_plans::l_shaped_room(),
                             test_plans::apartment(30, false)}) {
        LevelLayout layout = layout_level(plan.levels[0], RenderOptions{}, measure);
        auto texts = drawn_texts(layout);
        std::size_t expected = 1 + layout.title_lines.size() + layout.dimensions.size();
        for (const auto& label : layout.room_labels) expected += label.lines.size();
        // Heading, title block, dimension values, room labels and at least the scale bar's ends.
        EXPECT_GE(texts.size(), expected + 2);
        for (const auto& t : texts) {
            EXPECT_GE(t.size_pt, 9) << t.text;
            EXPECT_GT(t.center.x(), 0) << t.text;
            EXPECT_GT(t.center.y(), 0) << t.text;
            EXPECT_LT(t.center.x(), layout.width) << t.text;
            EXPECT_LT(t.center.y(), layout.height) << t.text;
        }
    }
}

TEST(Draw, TextIsMeasuredAsDrawn) {
    TextMeasure measure = cairo_text_measure();
    TextSize small = measure({"3.45", 9, false});
    TextSize big = measure({"3.45", 18, false});
    TextSize bold = measure({"3.45", 9, true});
    EXPECT_GT(small.width, 10);
    EXPECT_NEAR(big.width, 2 * small.width, 0.05 * small.width);  // unhinted: scales linearly
    EXPECT_NEAR(big.height, 2 * small.height, 1e-6);
    EXPECT_GT(bold.width, small.width);
    EXPECT_GT(measure({"Living room", 9, false}).width, small.width);
}

}  // namespace
}  // namespace floorscan::render
