#include "floorscan/cloud/units.h"

#include <gtest/gtest.h>

#include <random>

#include "floorscan/cloud/spacing.h"
#include "floorscan/core/error.h"

namespace floorscan::cloud {
namespace {

// A furnished 5 x 4 x 2.7 m room sampled every `step` metres with 3 mm noise, z up.
PointCloud room(double step, unsigned seed = 1) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> noise(0.0f, 0.003f);
    PointCloud c;
    auto add = [&](double x, double y, double z) {
        c.positions.emplace_back(static_cast<float>(x) + noise(rng),
                                 static_cast<float>(y) + noise(rng),
                                 static_cast<float>(z) + noise(rng));
    };
    const double w = 5, d = 4, h = 2.7;
    for (double x = 0; x <= w; x += step) {
        for (double y = 0; y <= d; y += step) {
            add(x, y, 0);
            add(x, y, h);
            if (x > 1 && x < 2.2 && y > 1 && y < 1.8) add(x, y, 0.75);  // a table top
        }
    }
    for (double z = 0; z <= h; z += step) {
        for (double x = 0; x <= w; x += step) {
            add(x, 0, z);
            if (x < 3 || x > 3.9 || z > 2.05) add(x, d, z);  // a door in this wall
        }
        for (double y = 0; y <= d; y += step) {
            add(0, y, z);
            add(w, y, z);
        }
    }
    return c;
}

PointCloud scaled(PointCloud c, double per_metre) {
    for (auto& p : c.positions) p *= static_cast<float>(per_metre);
    return c;
}

TEST(Units, Scales) {
    EXPECT_DOUBLE_EQ(unit_scale("m"), 1.0);
    EXPECT_DOUBLE_EQ(unit_scale("cm"), 0.01);
    EXPECT_DOUBLE_EQ(unit_scale("mm"), 0.001);
    EXPECT_DOUBLE_EQ(unit_scale("in"), 0.0254);
    EXPECT_DOUBLE_EQ(unit_scale("ft"), 0.3048);
    EXPECT_THROW(unit_scale("furlong"), UsageError);
}

TEST(Units, RoomInEveryUnit) {
    PointCloud base = room(0.04);
    struct Case {
        const char* units;
        double per_metre;
    };
    for (Case c : {Case{"m", 1.0}, Case{"cm", 100.0}, Case{"mm", 1000.0}, Case{"ft", 1 / 0.3048}}) {
        SCOPED_TRACE(c.units);
        PointCloud cloud = scaled(base, c.per_metre);
        double spacing = median_spacing(cloud.positions);
        UnitsGuess g = detect_units(cloud, spacing);
        EXPECT_EQ(g.units, c.units) << g.evidence;
        EXPECT_NEAR(g.scale_to_m * c.per_metre, 1.0, 1e-9);
        EXPECT_NE(g.evidence.find("robust extent"), std::string::npos);
        // Without the spacing the extent alone must still decide.
        EXPECT_EQ(detect_units(cloud, 0).units, c.units);
    }
}

TEST(Units, OriginIsPartOfTheCoordinates) {
    PointCloud c = scaled(room(0.05), 1000.0);
    c.origin = Vec3d(2e6, 3e6, 100.0);
    EXPECT_EQ(detect_units(c, 0).units, "mm");
    Bounds3 rb = robust_bounds(c);
    EXPECT_GT(rb.min.x(), 2e6 - 100);
    EXPECT_LT(rb.max.x(), 2e6 + 5100);
}

TEST(Units, EmptyCloudDefaultsToMetres) {
    PointCloud none;
    UnitsGuess g = detect_units(none, 0);
    EXPECT_EQ(g.units, "m");
    EXPECT_FALSE(g.evidence.empty());
}

}  // namespace
}  // namespace floorscan::cloud
