#include "floorscan/sensor/verdict.h"

#include <gtest/gtest.h>

#include <cmath>

#include "floorscan/sensor/compare.h"
#include "floorscan/sensor/report.h"

namespace floorscan::sensor {
namespace {

DistanceFacts facts(double d, double noisy, double acc, double fill, double rms) {
    return {d, noisy, acc, fill, rms};
}

TEST(Verdict, PerDistanceTestsAgainstTheirThresholds) {
    Thresholds t;
    DistanceVerdict ok = judge_distance(facts(1000, 5, -1.5, 95, 0.4), t);
    EXPECT_TRUE(ok.pass);
    ASSERT_EQ(ok.tests.size(), 4u);
    EXPECT_EQ(ok.tests[1].value, 1.5);  // |accuracy|
    DistanceVerdict noisy = judge_distance(facts(2000, 30, 0.1, 95, 0.4), t);
    EXPECT_FALSE(noisy.pass);
    EXPECT_FALSE(noisy.tests[0].pass);
    EXPECT_NEAR(noisy.tests[0].miss, 0.5, 1e-12);  // 30 % against 20 %
    DistanceVerdict empty = judge_distance(facts(4500, NAN, NAN, 0, NAN), t);
    EXPECT_FALSE(empty.pass);
    EXPECT_FALSE(empty.tests[0].measured);
    EXPECT_TRUE(empty.tests[2].measured);
    EXPECT_NEAR(empty.tests[2].miss, 1.0, 1e-12);  // fill 0 against >= 80 %
}

TEST(Verdict, UsableRangeIncludesTheNoiseTestAndTheSummaryTakesTheWorstDistance) {
    SensorFacts f;
    f.sensor = "d435";
    for (double d = 500; d <= 4000; d += 500) {
        // Noisy from 1750 mm on, as a D435 at 60 frames: accuracy and fill alone would pass.
        f.distances.push_back(facts(d, d >= 1750 ? 100 : 0, 0.5, 99, 0.3));
    }
    f.distances[7].fill_pct = 10;  // 4000 mm: beyond the working range, ignored by the tests
    Summary s = summarize_sensor(f, Thresholds{});
    EXPECT_EQ(s.usable_min_mm, 500);
    EXPECT_EQ(s.usable_max_mm, 1500);
    ASSERT_EQ(s.tests.size(), 7u);
    EXPECT_EQ(s.tests[0].key, "noise");
    EXPECT_EQ(s.tests[0].value, 100);
    EXPECT_EQ(s.tests[0].detail, "worst at 2000 mm");
    EXPECT_TRUE(s.tests[2].pass);  // fill: the 4000 mm distance lies beyond 3000 mm
    EXPECT_EQ(s.tests[4].key, "usable_range");
    EXPECT_FALSE(s.tests[4].pass);
    EXPECT_NEAR(s.tests[4].miss, 0.5, 1e-12);
    EXPECT_FALSE(s.tests[5].measured);
    EXPECT_FALSE(s.tests[6].measured);
    EXPECT_FALSE(s.pass);
    EXPECT_EQ(s.failed, 2);
    EXPECT_EQ(s.not_measured, 2);
    EXPECT_NEAR(s.total_miss, 4.0 + 0.5, 1e-12);
    EXPECT_NE(s.explanation.find("misses by 400 %"), std::string::npos) << s.explanation;
    EXPECT_NE(s.explanation.find("not measured: distance resolution, room modelling"),
              std::string::npos)
        << s.explanation;
}

TEST(Verdict, ResolutionWithAMissingObjectFailsAndRoomErrorsAreTested) {
    SensorFacts f;
    f.distances = {facts(1000, 0, 0.1, 99, 0.2), facts(3000, 0, 0.1, 99, 0.2)};
    f.resolution = ResolutionFacts{1500, 1.2, 0.1, 5, 1};
    f.room = RoomFacts{"r1", 0.4, 0.017};
    Summary s = summarize_sensor(f, Thresholds{});
    EXPECT_FALSE(s.tests[5].pass);
    EXPECT_NE(s.tests[5].detail.find("1 of 5 objects not seen"), std::string::npos);
    EXPECT_TRUE(s.tests[6].pass);
    EXPECT_FALSE(s.pass);
    f.resolution->missing = 0;
    s = summarize_sensor(f, Thresholds{});
    EXPECT_TRUE(s.pass);
    EXPECT_EQ(s.explanation, "meets every threshold");
}

// metrics.json carries what compare needs: the summary it recomputes equals the report's.
TEST(Verdict, CompareRecomputesTheSummaryFromMetricsJson) {
    SensorReport r;
    r.sensor = "k";
    for (double d : {1000.0, 2000.0, 3000.0}) {
        DistanceMetrics m;
        m.distance_mm = d;
        m.noisy_pixels_pct = d / 100;
        m.z_accuracy_pct = 0.5;
        m.fill_rate_pct = 97;
        m.plane_fit_rms_pct = 0.3;
        m.random_error_mm = 1 + d * d * 1e-6;
        r.distances.push_back(m);
    }
    r.room = RoomResult{"plan.json", "", "r1", "", {}};
    r.room->check.max_abs_error_pct = 1.5;
    summarize(r, AnalysisOptions{});
    CompareRow row = summarize_metrics(report_json(r, AnalysisOptions{}), "m.json", Thresholds{});
    ASSERT_EQ(row.summary.tests.size(), r.summary.tests.size());
    for (std::size_t i = 0; i < r.summary.tests.size(); ++i) {
        EXPECT_EQ(row.summary.tests[i].pass, r.summary.tests[i].pass) << i;
        EXPECT_EQ(row.summary.tests[i].measured, r.summary.tests[i].measured) << i;
        if (std::isfinite(r.summary.tests[i].value)) {
            EXPECT_NEAR(row.summary.tests[i].value, r.summary.tests[i].value, 1e-12) << i;
        }
    }
    EXPECT_NEAR(row.sigma_at_3m_mm, 10.0, 1e-6);
    EXPECT_FALSE(row.summary.tests[6].pass);  // room 1.5 % against 1 %
}

}  // namespace
}  // namespace floorscan::sensor
